"""The symbolic Lagrange model against the oracles: pinocchio and the lecture's Newton–Euler recursion.

At seeded random states on a planar robot (lecture-2link, pendulum, planar-3r), a robot with a
prismatic joint and motor armature (RPR, below) and a spatial 3R arm with odd angle offsets and full
inertia tensors: τ(θ, θ̇, θ̈) equals newton_euler and pin.rnea; M, n, g, C, e_kin, e_pot equal
pinocchio's crba, nonLinearEffects, computeGeneralizedGravity, the recursion's Christoffel matrix and
pinocchio's energies. For lecture-2link the symbolic τ equals the closed form of the 2R arm with point
masses in the middle of each link, written out independently below.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pinocchio as pin
import pytest
import sympy as sp

from app.dynamics.decomposition import coriolis_matrix_teaching
from app.dynamics.dh import robot_from_dh
from app.dynamics.lagrange import MAX_SYMBOLIC_DOF, LagrangeUnsupported, derive
from app.dynamics.library import builtin_robot
from app.dynamics.newton_euler import newton_euler_tau
from app.explain.lagrange_tex import lagrange, latex

RPR_TABLE = {
    "id": "test-rpr",
    "gravity": [0.0, 0.0, -9.81],
    "links": [
        {
            "joint": "revolute",
            "a": 0.0,
            "alpha": -math.pi / 2,
            "d": 0.5,
            "mass": 3.0,
            "com": [0.0, 0.1, 0.0],
            "inertia": [[0.05, 0, 0], [0, 0.04, 0], [0, 0, 0.03]],
            "motor": {"Jm": 2e-4, "G": 30.0, "B": 0.0},
        },
        {
            "joint": "prismatic",
            "a": 0.0,
            "alpha": math.pi / 2,
            "d": 0.2,
            "theta": math.pi / 2,
            "lower": 0.0,
            "upper": 0.8,
            "mass": 2.0,
            "com": [0.0, 0.0, -0.25],
            "inertia": [[0.03, 0.002, 0], [0.002, 0.03, 0], [0, 0, 0.004]],
        },
        {
            "joint": "revolute",
            "a": 0.2,
            "alpha": 0.0,
            "d": 0.0,
            "mass": 1.0,
            "com": [-0.1, 0.0, 0.0],
            "inertia": [[0.001, 0, 0], [0, 0.004, 0], [0, 0, 0.004]],
        },
    ],
}


def spatial_3r():
    """Odd offsets (θ = 0.1, 0.2 rad, α = ±90°, 0.3 rad), COM off the axes, full inertia tensors."""
    links = []
    for i in range(3):
        links.append(
            {
                "joint": "revolute",
                "a": 0.3 + 0.05 * i,
                "alpha": [math.pi / 2, -math.pi / 2, 0.3][i],
                "d": 0.1 * (i + 1),
                "theta": 0.1 * i,
                "mass": 2.0 - 0.3 * i,
                "com": [-0.12, 0.02 * (i + 1), 0.03],
                "inertia": [[0.02, 0.001, -0.002], [0.001, 0.03, 0.0015], [-0.002, 0.0015, 0.025]],
            }
        )
    return robot_from_dh({"id": "test-spatial-3r", "links": links, "gravity": [0.3, -0.4, -9.7]})


ROBOTS = {
    "lecture-2link": lambda: builtin_robot("lecture-2link"),
    "pendulum": lambda: builtin_robot("pendulum"),
    "planar-3r": lambda: builtin_robot("planar-3r"),
    "rpr-prismatic-armature": lambda: robot_from_dh(RPR_TABLE, motor=True),
    "spatial-3r": spatial_3r,
}


@pytest.fixture(scope="module", params=list(ROBOTS))
def case(request):
    robot = ROBOTS[request.param]()
    return robot, derive(robot)


def states(robot, seed: int, count: int = 5):
    rng = np.random.default_rng(seed)
    for _ in range(count):
        q = rng.uniform(np.maximum(robot.lower, -3.0), np.minimum(robot.upper, 3.0))
        yield q, rng.normal(size=robot.dof), rng.normal(size=robot.dof)


def close(a, b, tol=1e-10):
    a, b = np.asarray(a, float), np.asarray(b, float)
    assert a.shape == b.shape
    scale = max(1.0, float(np.abs(b).max(initial=0.0)))
    err = float(np.abs(a - b).max(initial=0.0))
    assert err <= tol * scale, f"max error {err:.3e} (scale {scale:.3g})"


def test_tau_equals_newton_euler_and_rnea(case):
    robot, model = case
    data = robot.pin_model.createData()
    for q, qd, qdd in states(robot, 11):
        tau = model.evaluate(q, qd, qdd).tau
        close(tau, newton_euler_tau(robot, q, qd, qdd))
        close(tau, pin.rnea(robot.pin_model, data, q, qd, qdd))


def test_parts_equal_pinocchio(case):
    robot, model = case
    m = robot.pin_model
    data = m.createData()
    q0 = np.zeros(robot.dof)
    ref_pot = model.evaluate(q0, q0).e_pot - pin.computePotentialEnergy(m, data, q0)
    for q, qd, qdd in states(robot, 12):
        ev = model.evaluate(q, qd, qdd)
        M = pin.crba(m, data, q)
        M = np.triu(M) + np.triu(M, 1).T
        g = pin.computeGeneralizedGravity(m, data, q)
        close(ev.mass_matrix, M)
        close(ev.gravity, g)
        close(ev.coriolis, pin.nonLinearEffects(m, data, q, qd) - g)
        close(ev.coriolis_matrix @ qd, ev.coriolis)
        close(ev.coriolis_matrix, coriolis_matrix_teaching(robot, q, qd))  # Christoffel form
        close(ev.mass_matrix @ qdd + ev.coriolis + ev.gravity, ev.tau)
        close(ev.e_kin, pin.computeKineticEnergy(m, data, q, qd))
        close(ev.e_kin, 0.5 * qd @ M @ qd)
        # e_pot differs from pinocchio's −Σ m gᵀc only by the constant e_pot,ref (see the next test)
        close(ev.e_pot - ref_pot, pin.computePotentialEnergy(m, data, q))


def test_potential_energy_is_never_negative(case):
    """The slide: e_pot,ref,i is a constant such that e_pot,i ≥ 0 — at every state, for every link, and
    for a planar arm 0 where its centres of mass are lowest (θ₁ = −90°, the rest stretched)."""
    robot, model = case
    f_links = [sp.lambdify(model.theta, lk.e_pot) for lk in model.links]
    rng = np.random.default_rng(15)
    lo = np.array([max(j.lower, -10.0) for j in robot.joints])
    hi = np.array([min(j.upper, 10.0) for j in robot.joints])
    for _ in range(200):
        q = rng.uniform(lo, hi)
        assert all(float(f(*q)) >= -1e-12 for f in f_links), q
        assert model.evaluate(q, np.zeros(robot.dof)).e_pot >= -1e-12
    if robot.id in ("lecture-2link", "pendulum", "planar-3r"):
        q_low = np.zeros(robot.dof)
        q_low[0] = -np.pi / 2
        assert abs(model.evaluate(q_low, np.zeros(robot.dof)).e_pot) < 1e-12


def test_mass_matrix_symmetric_positive_definite(case):
    robot, model = case
    for q, qd, qdd in states(robot, 13, count=20):
        M = model.evaluate(q, qd, qdd).mass_matrix
        assert np.array_equal(M, M.T) or np.abs(M - M.T).max() < 1e-14
        assert np.linalg.eigvalsh(M).min() > 0.0


def test_link_energies_add_up(case):
    """Σ_i (½ m v_Cᵀv_C + ½ ωᵀ ᶜI ω) + armature = e_kin = ½θ̇ᵀMθ̇, and Σ e_pot,i = e_pot."""
    robot, model = case
    ths = [*model.theta, *model.dtheta]
    parts = sum((lk.e_kin for lk in model.links), sp.Integer(0))
    parts += sum(
        (sp.Rational(1, 2) * float(a) * v**2 for a, v in zip(robot.armature, model.dtheta, strict=True)),
        sp.Integer(0),
    )
    f_parts = sp.lambdify(ths, parts)
    f_pot = sp.lambdify(model.theta, sum((lk.e_pot for lk in model.links), sp.Integer(0)))
    for q, qd, qdd in states(robot, 14):
        ev = model.evaluate(q, qd, qdd)
        close(f_parts(*q, *qd), ev.e_kin)
        close(f_pot(*q), ev.e_pot)


def test_rotational_part_vanishes_for_point_masses():
    model = derive(builtin_robot("lecture-2link"))
    assert all(lk.e_kin_rot == 0 for lk in model.links)


def test_lecture_2link_equals_closed_form():
    """2R arm, point masses m1, m2 in the middle of each link, y0 up (⁰g = −g·⁰e_y0)."""
    model = derive(builtin_robot("lecture-2link"), symbolic=True)
    sym = {str(s): s for s in model.params}
    assert set(sym) == {"a1", "a2", "m1", "m2", "g"}
    a1, a2, m1, m2, g = (sym[k] for k in ("a1", "a2", "m1", "m2", "g"))
    t1, t2 = model.theta
    d1, d2 = model.dtheta
    dd1, dd2 = model.ddtheta
    c1, c2, s2, c12 = sp.cos(t1), sp.cos(t2), sp.sin(t2), sp.cos(t1 + t2)
    M11 = m1 * a1**2 / 4 + m2 * (a1**2 + a2**2 / 4 + a1 * a2 * c2)
    M12 = m2 * (a2**2 / 4 + a1 * a2 * c2 / 2)
    M22 = m2 * a2**2 / 4
    h = m2 * a1 * a2 * s2 / 2
    tau1 = (
        M11 * dd1
        + M12 * dd2
        - 2 * h * d1 * d2
        - h * d2**2
        + (m1 * a1 / 2 + m2 * a1) * g * c1
        + m2 * a2 / 2 * g * c12
    )
    tau2 = M12 * dd1 + M22 * dd2 + h * d1**2 + m2 * a2 / 2 * g * c12
    for got, want in zip(model.tau, (tau1, tau2), strict=True):
        assert sp.simplify(sp.expand_trig(got - want)) == 0
    assert sp.simplify(model.M - sp.Matrix([[M11, M12], [M12, M22]])) == sp.zeros(2, 2)
    # numbers: at the robot's own parameters and at others
    robot = builtin_robot("lecture-2link")
    f = sp.lambdify([a1, a2, m1, m2, g, t1, t2, d1, d2, dd1, dd2], [tau1, tau2])
    for q, qd, qdd in states(robot, 15):
        close(model.evaluate(q, qd, qdd).tau, f(1.0, 1.0, 1.0, 1.0, 9.81, *q, *qd, *qdd))
        close(model.evaluate(q, qd, qdd).tau, newton_euler_tau(robot, q, qd, qdd))
        p = {"a1": 0.7, "a2": 0.4, "m1": 2.5, "m2": 0.8, "g": 1.62}
        close(model.evaluate(q, qd, qdd, params=p).tau, f(0.7, 0.4, 2.5, 0.8, 1.62, *q, *qd, *qdd))


def test_latex_and_sympy_output():
    robot = builtin_robot("planar-3r")
    out = lagrange(robot, [0.1, 0.2, 0.3], [0.0, 0.5, -0.5], [1.0, 0.0, 0.0])
    for key in ("e_kin", "e_pot", "M", "C", "n", "g", "tau"):
        assert out["latex"][key] and out["sympy"][key]
    for i in (1, 2, 3):
        for key in (f"e_kin_lin_{i}", f"e_kin_rot_{i}", f"e_pot_{i}", f"u_c_{i}", f"omega_{i}"):
            assert key in out["latex"]
    assert r"\dot{\theta}_{1}" in out["latex"]["e_kin"]
    assert "s_{12}" in out["latex"]["e_pot"] and "c_{12}" in out["latex"]["tau"]  # lecture shorthand
    # sympy strings parse back to the same numbers
    model = derive(robot)
    names = {str(s): s for s in (*model.theta, *model.dtheta, *model.ddtheta)}
    tau = sp.Matrix(sp.sympify(out["sympy"]["tau"], locals=names))
    f = sp.lambdify([*model.theta, *model.dtheta, *model.ddtheta], tau)
    close(np.asarray(f(0.1, 0.2, 0.3, 0.0, 0.5, -0.5, 1.0, 0.0, 0.0), float).ravel(), out["tau"])
    close(out["tau"], newton_euler_tau(robot, [0.1, 0.2, 0.3], [0.0, 0.5, -0.5], [1.0, 0.0, 0.0]))


def test_too_large_and_urdf_robots_are_refused():
    big = robot_from_dh({"id": "test-4r", "links": [{"a": 0.3, "mass": 1.0}] * (MAX_SYMBOLIC_DOF + 1)})
    with pytest.raises(LagrangeUnsupported, match=r"4 joints.*limited to 3") as exc:
        derive(big)
    assert isinstance(exc.value, ValueError)
    urdf_like = dataclasses.replace(builtin_robot("lecture-2link"), source="urdf", dh=None)
    with pytest.raises(LagrangeUnsupported, match="URDF"):
        derive(urdf_like)


def test_cache_per_robot_and_parameters():
    robot = builtin_robot("pendulum")
    assert derive(robot) is derive(robot)
    table = {
        "id": "pendulum",
        "gravity": [0.0, -9.81, 0.0],
        "links": [{"a": 1.0, "mass": 2.0, "com": [-0.5, 0, 0]}],
    }
    heavier = robot_from_dh(table)  # same id, other mass: derived anew
    assert derive(heavier) is not derive(robot)
    close(derive(heavier).evaluate([0.3], [0.0], [0.0]).tau, newton_euler_tau(heavier, [0.3], [0], [0]))


def test_three_joint_derivation_takes_a_few_seconds():
    """Measured on the spatial 3R arm (the worst case here: no planar shortcuts, odd angles, full
    inertia tensors): 0.2–0.7 s on the development machine (2 cores, loaded); the bound is "a few
    seconds" with room for a slow CI box."""
    model = derive(spatial_3r())  # the first derivation (or the cached one of the fixture above)
    assert model.derivation_seconds < 5.0, f"{model.derivation_seconds:.2f} s"


def test_latex_is_made_once_per_model_and_short_trig_is_optional():
    model = derive(builtin_robot("planar-3r"))
    first = latex(model)
    first["M"] = "changed by the caller"
    again = latex(model)
    assert again["M"] != "changed by the caller"  # callers get copies of the memo
    assert again == latex(model)
    long = latex(model, short=False)
    assert "c_{12}" not in long["tau"] and r"\cos{\left(\theta_{1} + \theta_{2} \right)}" in long["tau"]
    assert set(long) == set(again) == set(model.expressions())


def test_symbolic_table_writes_the_com_as_a_fraction_of_the_link_length():
    """The lecture's two-link arm: ¹u_C1 = −a_1/2·¹e_x1, and the parameters carry the robot's values."""
    model = derive(builtin_robot("lecture-2link"), symbolic=True)
    names = {str(s): v for s, v in model.params.items()}
    assert names == {"a1": 1.0, "a2": 1.0, "m1": 1.0, "m2": 1.0, "g": 9.81}
    a1 = next(s for s in model.params if str(s) == "a1")
    theta1 = model.theta[0]
    assert sp.simplify(model.links[0].u_c[0] - a1 / 2 * sp.cos(theta1)) == 0
