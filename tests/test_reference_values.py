"""Published reference values for Peter Corke's Puma 560 model at his nominal pose qn.

Sources of the numbers (both print Corke's model with his parameters, standard DH, SI units):

* Robotics Toolbox for Python, ``tests/test_DHRobot.py`` (github.com/petercorke/robotics-toolbox-python):
  ``test_gravload``, ``test_inertia`` and ``test_itorque`` for ``rtb.models.DH.Puma560()`` at ``puma.qn``,
  printed to 4 decimals (the toolbox asserts them with ``decimal=4``).
* RTSX, the Scilab port of Corke's toolbox, online help of ``inertia``
  (scilab.ninja/rtsx/online-help/inertia/): ``M = inertia(p560, q_n)``, printed to 7 decimals.

Corke's ``inertia`` includes the reflected motor inertia Jm·G² on the diagonal, so it is compared with the
robot loaded with ``motor=True``; ``gravload`` does not depend on it. Corke's ``rne`` adds the whole motor
model: the rotor inertia Jm·G²·q̈, the viscous friction B·G²·q̇ and the Coulomb friction |G|·Tc (Tc⁺ for
q̇ > 0, Tc⁻ for q̇ < 0, all at the motor side; his ``Link.friction``). The app models the first two
(``motor=True``), not Coulomb friction, so his published ``rne`` values (``test_rne``) are compared with
our τ plus |G|·Tc⁺ added here, and the rigid model (no motor) is compared with the values the issue
quotes for it.

Tolerance: half a unit in the last printed digit (0.5·10⁻⁴ resp. 0.5·10⁻⁷), plus 10⁻¹² for rounding.
Each value is checked against pinocchio (:func:`decompose`) and against the lecture's recursion
(:func:`decompose_teaching`, :func:`newton_euler`).
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from app.dynamics.decomposition import decompose, decompose_teaching
from app.dynamics.library import builtin_robot
from app.dynamics.newton_euler import newton_euler

#: Corke's qn = [0, pi/4, pi, 0, pi/4, 0] exactly as he defines it (q3 = +pi).
QN = np.array([0.0, np.pi / 4, np.pi, 0.0, np.pi / 4, 0.0])
ZERO = np.zeros(6)

#: RTB-Python tests/test_DHRobot.py, test_gravload: puma.gravload(puma.qn), N·m.
GRAVLOAD_QN = np.array([-0.0000, 31.6399, 6.0351, 0.0000, 0.0283, 0.0])
#: RTB-Python tests/test_DHRobot.py, test_inertia: puma.inertia(puma.qn), kg·m² (motor inertia included).
INERTIA_QN_4 = np.array(
    [
        [3.6594, -0.4044, 0.1006, -0.0025, 0.0000, -0.0000],
        [-0.4044, 4.4137, 0.3509, 0.0000, 0.0024, 0.0000],
        [0.1006, 0.3509, 0.9378, 0.0000, 0.0015, 0.0000],
        [-0.0025, 0.0000, 0.0000, 0.1925, 0.0000, 0.0000],
        [0.0000, 0.0024, 0.0015, 0.0000, 0.1713, 0.0000],
        [-0.0000, 0.0000, 0.0000, 0.0000, 0.0000, 0.1941],
    ]
)
#: RTSX online help, inertia: M = inertia(p560, q_n), kg·m², 7 decimals (the full matrix as printed).
INERTIA_QN_7 = np.array(
    [
        [3.6593754, -0.4043612, 0.1006136, -0.0025170, 0.0, 0.0],
        [-0.4043612, 4.4137419, 0.3508907, 0.0, 0.0023595, 0.0],
        [0.1006136, 0.3508907, 0.9378416, 0.0, 0.0014802, 0.0],
        [-0.0025170, 0.0, 0.0, 0.1925317, 0.0, 0.0000283],
        [0.0, 0.0023595, 0.0014802, 0.0, 0.1713485, 0.0],
        [0.0, 0.0, 0.0, 0.0000283, 0.0, 0.1941045],
    ]
)
#: RTB-Python tests/test_DHRobot.py, test_itorque: puma.itorque(qn, qdd) = M(qn)·qdd, N·m.
ITORQUE_QDD = np.array([1.0, 2.0, 3.0, 1.0, 2.0, 3.0])
ITORQUE_QN = np.array([3.1500, 9.4805, 3.6189, 0.1901, 0.3519, 0.5823])

#: RTB-Python tests/test_DHRobot.py, test_rne: puma.rne(qn, qd, qdd[, grav, fext]) with the motor model
#: (rotor inertia, viscous and Coulomb friction), N·m; printed to 4 … 6 significant digits.
ONES = np.ones(6)
RNE_QN = {
    "qd0_qdd1": (ZERO, ONES, None, [3.35311, 36.0025, 7.42596, 0.190043, 0.203441, 0.194133]),
    "qd1_qdd1": (ONES, ONES, None, [32.4952, 60.867, 17.7436, 1.45452, 1.29911, 0.713781]),
    "qd1_qdd0": (ONES, ZERO, None, [29.1421, 56.5044, 16.3528, 1.26448, 1.12392, 0.519648]),
    "qd1_qdd1_no_gravity": (ONES, ONES, np.zeros(3), [32.4952, 29.2271, 11.7085, 1.45452, 1.27086, 0.713781]),
}
#: rne(qn, 1, 1) of the rigid model (no motor inertia, no friction), as issue 10 quotes it (4 decimals).
#: Recomputed here: pinocchio and the recursion give (1.17801, 35.46061, 6.09706, 0.00048, 0.03511,
#: 0.00022), so the quoted values are those of the rigid model; Corke's own rne(qn, 1, 1) above is larger
#: by the motor model (Jm·G² on joint 2 alone is 2.32 N·m, B·G² 9.50 N·m, |G|·Tc⁺ 13.58 N·m).
RNE_QN_RIGID = np.array([1.1780, 35.4606, 6.0971, 0.0005, 0.0351, 0.0002])
#: Corke's motor-side Coulomb friction Tc⁺ and gear ratios G (robots/puma560/robot.toml [links.motor])
TC_PLUS = np.array([0.395, 0.126, 0.132, 11.2e-3, 9.26e-3, 3.96e-3])
GEAR = np.array([-62.6111, 107.815, -53.7063, 76.0364, 71.923, 76.686])

TOL_4 = 0.5e-4 + 1e-12
TOL_7 = 0.5e-7 + 1e-12


@pytest.fixture(scope="module")
def puma():
    return builtin_robot("puma560")


@pytest.fixture(scope="module")
def puma_motor():
    return builtin_robot("puma560", motor=True)


@pytest.mark.parametrize("q", [QN, "stored"], ids=["corke_qn", "stored_qn"])
def test_gravload_at_qn(puma, q):
    """g(qn): Corke's gravload, from pinocchio and from the recursion τ(q, 0, 0)."""
    q = puma.poses["qn"] if isinstance(q, str) else q
    for g in (
        decompose(puma, q, ZERO, ZERO).gravity,
        decompose_teaching(puma, q, ZERO, ZERO).gravity,
        newton_euler(puma, q, ZERO, ZERO).tau,
    ):
        np.testing.assert_allclose(g, GRAVLOAD_QN, rtol=0, atol=TOL_4)


def test_gravload_does_not_depend_on_the_motor_model(puma_motor):
    np.testing.assert_allclose(decompose(puma_motor, QN, ZERO, ZERO).gravity, GRAVLOAD_QN, rtol=0, atol=TOL_4)


@pytest.mark.parametrize(
    ("reference", "tol"), [(INERTIA_QN_4, TOL_4), (INERTIA_QN_7, TOL_7)], ids=["rtb", "rtsx"]
)
def test_inertia_matrix_at_qn_with_motor_inertia(puma_motor, reference, tol):
    M_pin = decompose(puma_motor, QN, ZERO, ZERO).mass_matrix
    M_ne = decompose_teaching(puma_motor, QN, ZERO, ZERO).mass_matrix
    np.testing.assert_allclose(M_pin, reference, rtol=0, atol=tol)
    np.testing.assert_allclose(M_ne, reference, rtol=0, atol=tol)


def test_motor_inertia_is_what_separates_the_two_models(puma, puma_motor):
    """Without the motor model M(qn) differs from Corke's exactly by diag(Jm·G²)."""
    Jm = np.array([200e-6, 200e-6, 200e-6, 33e-6, 33e-6, 33e-6])
    G = np.array([-62.6111, 107.815, -53.7063, 76.0364, 71.923, 76.686])
    M = decompose(puma, QN, ZERO, ZERO).mass_matrix
    np.testing.assert_allclose(M + np.diag(Jm * G**2), INERTIA_QN_7, rtol=0, atol=TOL_7)


def test_itorque_at_qn(puma_motor):
    """M(qn)·q̈ (Corke's itorque): the recursion without gravity and velocity, and pinocchio's rnea."""
    tau_ne = newton_euler(puma_motor, QN, ZERO, ITORQUE_QDD, gravity=np.zeros(3)).tau
    model = pin.Model(puma_motor.pin_model)
    model.gravity.linear = np.zeros(3)
    tau_pin = pin.rnea(model, model.createData(), QN, ZERO, ITORQUE_QDD)
    np.testing.assert_allclose(tau_ne, ITORQUE_QN, rtol=0, atol=TOL_4)
    np.testing.assert_allclose(tau_pin, ITORQUE_QN, rtol=0, atol=TOL_4)


# Corke's published inertia tensors (I = [Ixx, Iyy, Izz], products zero) of the three links whose tensors
# robots/puma560/robot.toml re-expresses so that the loader accepts them (see its README).
CORKE_TENSORS = {0: (0.0, 0.35, 0.0), 1: (0.13, 0.524, 0.539), 2: (0.066, 0.086, 0.0125)}


def corke_exact_model(robot) -> pin.Model:
    """A pinocchio model with Corke's own tensors for links 1–3, built like app.dynamics.pin_model does
    (the link's tensor, given in frame {i}, is moved into pinocchio's joint frame i by F_i)."""
    model = pin.Model(robot.pin_model)
    for i, diag in CORKE_TENSORS.items():
        link = robot.links[i]
        F = robot.F[i]
        com = F[:3, :3] @ link.u_c + F[:3, 3]
        I = F[:3, :3] @ np.diag(diag) @ F[:3, :3].T
        model.inertias[i + 1] = pin.Inertia(link.mass, com, I)
    return model


@pytest.mark.parametrize("motor", [False, True])
def test_re_expressed_tensors_leave_the_dynamics_unchanged(motor):
    """τ of the shipped model equals τ of Corke's exact table at seeded random states."""
    robot = builtin_robot("puma560", motor=motor)
    exact = corke_exact_model(robot)
    rng = np.random.default_rng(560)
    for _ in range(10):
        q = rng.uniform(robot.lower, robot.upper)
        qd, qdd = rng.uniform(-3.0, 3.0, (2, 6))
        tau_exact = pin.rnea(exact, exact.createData(), q, qd, qdd)
        tau_ne = newton_euler(robot, q, qd, qdd).tau
        np.testing.assert_allclose(tau_ne, tau_exact, rtol=0, atol=1e-9 * max(1.0, np.abs(tau_exact).max()))
    # and the difference is not vacuous: the tensors themselves do differ
    assert not np.allclose(exact.inertias[3].inertia, robot.pin_model.inertias[3].inertia)


def test_rne_at_qn_of_the_rigid_model(puma):
    """rne(qn, 1, 1) without the motor model (and without friction): pinocchio and the recursion give the
    values issue 10 quotes, also at Corke's q3 = +π, which the API accepts with a warning."""
    for q in (QN, puma.poses["qn"]):
        d = decompose(puma, q, ONES, ONES)
        np.testing.assert_allclose(d.friction, ZERO, atol=0)
        np.testing.assert_allclose(d.tau, RNE_QN_RIGID, rtol=0, atol=TOL_4)
        np.testing.assert_allclose(newton_euler(puma, q, ONES, ONES).tau, RNE_QN_RIGID, rtol=0, atol=TOL_4)


@pytest.mark.parametrize("case", list(RNE_QN))
def test_corke_rne_at_qn_is_our_motor_model_plus_coulomb_friction(puma_motor, case):
    """Corke's published rne(qn, …) = our τ with the motor model (Jm·G², B·G²) + |G|·Tc⁺ where q̇ > 0.

    His values are printed to 6 significant digits (60.867: 5), so the tolerance is 1.5e-4 (his own
    ``decimal=4``) on the larger numbers."""
    qd, qdd, gravity, ref = RNE_QN[case]
    tau = decompose(puma_motor, QN, qd, qdd, gravity=gravity).tau
    coulomb = np.where(qd > 0, np.abs(GEAR) * TC_PLUS, 0.0)
    np.testing.assert_allclose(tau + coulomb, ref, rtol=0, atol=1.5e-4)
    if not qd.any():
        return
    # and the rigid model is far from it: the motor model is what his rne adds
    rigid = decompose(builtin_robot("puma560"), QN, qd, qdd, gravity=gravity).tau
    assert np.abs(rigid - np.asarray(ref)).max() > 1.0


def test_corke_rne_with_an_end_effector_wrench(puma):
    """rne(qn, 0, 0, fext=[1, 2, 3, 1, 2, 3]) (test_rne's t5): the wrench on the end effector in
    frame {6} is the app's tool load f_N, n_N (no motor term enters at q̇ = q̈ = 0)."""
    tau = decompose(puma, QN, ZERO, ZERO, f_N=np.array([1.0, 2, 3]), n_N=np.array([1.0, 2, 3])).tau
    ref = [0.642756, 29.0866, 4.70321, 2.82843, -1.97175, 3]
    np.testing.assert_allclose(tau, ref, rtol=0, atol=1.5e-4)
