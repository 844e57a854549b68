"""The teaching Newton–Euler against pinocchio (the oracle) and against the lecture's closed forms."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from app.dynamics.chain import joint_transform
from app.dynamics.decomposition import (
    coriolis_matrix,
    coriolis_matrix_teaching,
    decompose,
    decompose_teaching,
    mass_matrix,
)
from app.dynamics.dh import robot_from_dh
from app.dynamics.library import builtin_robot
from app.dynamics.newton_euler import Trace, newton_euler, newton_euler_tau
from app.notation import BACKWARD, FORWARD

from .conftest import assert_close, random_state

SEEDS = range(5)


@pytest.mark.parametrize("seed", SEEDS)
def test_tau_equals_pinocchio_rnea(robot, seed):
    q, qd, qdd = random_state(robot, seed)
    model = robot.pin_model
    data = model.createData()
    assert_close(newton_euler(robot, q, qd, qdd).tau, pin.rnea(model, data, q, qd, qdd), what="τ")


@pytest.mark.parametrize("seed", SEEDS)
def test_decomposition_teaching_equals_pinocchio(robot, seed):
    q, qd, qdd = random_state(robot, seed)
    model = robot.pin_model
    data = model.createData()
    fast = decompose(robot, q, qd, qdd)
    slow = decompose_teaching(robot, q, qd, qdd)
    for key in ("tau", "inertial", "coriolis", "gravity", "friction", "mass_matrix"):
        assert_close(getattr(slow, key), getattr(fast, key), what=key)
    # and each part against pinocchio's own algorithm for it
    M = pin.crba(model, data, q)
    M = np.triu(M) + np.triu(M, 1).T
    assert_close(slow.mass_matrix, M, what="M vs crba")
    g = pin.computeGeneralizedGravity(model, data, q)
    assert_close(slow.gravity, g, what="g vs computeGeneralizedGravity")
    nle = pin.nonLinearEffects(model, data, q, qd)
    assert_close(slow.coriolis + slow.gravity, nle, what="n + g vs nonLinearEffects")
    assert_close(slow.tau, pin.rnea(model, data, q, qd, qdd) + robot.friction * qd, what="τ + Rq̇")


@pytest.mark.parametrize("seed", SEEDS)
def test_trace_equals_pinocchio_kinematics(robot, seed):
    """ⁱω_i, ⁱω̇_i, ⁱv̇_i, ⁱv̇_Ci, ⁱf_Ci, ⁱn_Ci and ⁱf_i, ⁱn_i equal pinocchio's, in the same frames."""
    q, qd, qdd = random_state(robot, seed)
    model = robot.pin_model
    data = model.createData()
    trace = newton_euler(robot, q, qd, qdd)
    pin.forwardKinematics(model, data, q, qd, qdd)  # v, a (without gravity)
    pin.updateFramePlacements(model, data)
    rdata = model.createData()
    pin.rnea(model, rdata, q, qd, qdd)  # a_gf (with gravity) and the joint forces f
    g = robot.gravity
    for i in range(1, robot.dof + 1):
        fid = model.getFrameId(f"frame_{i}")
        cid = model.getFrameId(f"com_{i}")
        R_i = data.oMf[fid].rotation
        omega, omegad, vd, vd_c, f_c, n_c = trace.forward[i - 1]
        assert_close(omega, pin.getFrameVelocity(model, data, fid, pin.LOCAL).angular, what=f"ω_{i}")
        assert_close(omegad, pin.getFrameAcceleration(model, data, fid, pin.LOCAL).angular, what=f"ω̇_{i}")
        # gravity as base acceleration: pinocchio's data.a excludes it, the lecture's v̇ includes it
        a_cl = pin.getFrameClassicalAcceleration(model, data, fid, pin.LOCAL).linear
        assert_close(vd, a_cl - R_i.T @ g, what=f"v̇_{i}")
        a_com = pin.getFrameClassicalAcceleration(model, data, cid, pin.LOCAL).linear
        assert_close(vd_c, a_com - R_i.T @ g, what=f"v̇_C{i}")
        # Newton and Euler from pinocchio's spatial algebra, moved to the centre of mass
        Y = model.inertias[i]
        f_body = Y * rdata.a_gf[i] + rdata.v[i].cross(Y * rdata.v[i])
        X_com = model.frames[cid].placement
        f_at_com = X_com.actInv(f_body)
        assert_close(f_c, f_at_com.linear, what=f"f_C{i}")
        assert_close(n_c, f_at_com.angular, what=f"n_C{i}")
    for i in range(robot.dof):
        # data.f[i+1]: force of link i on link i+1 in joint frame i+1 = {i} moved by J_{i+1}(q_{i+1})
        X = pin.SE3(joint_transform(robot.joints[i], q[i]))
        f_i = X.act(rdata.f[i + 1])
        assert_close(trace.backward[i, 0], f_i.linear, what=f"f_{i}")
        assert_close(trace.backward[i, 1], f_i.angular, what=f"n_{i}")


def test_trace_is_named_and_its_geometry_is_pinocchios(robot):
    """A NamedTuple of arrays; ⁱ_{i+1}R and ⁱu_{i+1} are the relative placement of pinocchio's frames."""
    q, qd, qdd = random_state(robot, 1)
    trace = newton_euler(robot, q, qd, qdd)
    assert isinstance(trace, Trace) and isinstance(trace, tuple)
    assert trace._fields == ("tau", "forward", "backward", "R_i_ip1", "u_next", "prismatic")
    n = robot.dof
    assert trace.forward.shape == (n, len(FORWARD), 3) and trace.backward.shape == (n + 1, 2, 3)
    assert trace.R_i_ip1.shape == (n, 3, 3) and trace.u_next.shape == (n, 3)
    model = robot.pin_model
    data = model.createData()
    pin.framesForwardKinematics(model, data, q)
    for i in range(n):
        X = data.oMf[model.getFrameId(f"frame_{i}")].actInv(data.oMf[model.getFrameId(f"frame_{i + 1}")])
        assert_close(trace.R_i_ip1[i], X.rotation, what=f"{i}_{i + 1}R")
        assert_close(trace.u_next[i], X.translation, what=f"{i}u_{i + 1}")
    assert trace.prismatic.tolist() == [j.type == "prismatic" for j in robot.joints]


def test_trace_steps_follow_the_api_structure(robot):
    q, qd, qdd = random_state(robot, 0)
    steps = newton_euler(robot, q, qd, qdd).steps
    n = robot.dof
    assert [s["index"] for s in steps if s["pass"] == "forward"] == list(range(1, n + 1))
    assert [s["index"] for s in steps if s["pass"] == "backward"] == list(range(n - 1, -1, -1))
    for s in steps:
        keys = FORWARD if s["pass"] == "forward" else BACKWARD
        assert tuple(s["quantities"]) == keys
    tau = [s["quantities"]["tau"] for s in steps if s["pass"] == "backward"][::-1]
    assert_close(tau, newton_euler(robot, q, qd, qdd).tau, rtol=0)


# --- the lecture's worked example ------------------------------------------------------------------


def lecture_two_link(a1=1.0, a2=1.0, m1=1.0, m2=1.0):
    row = {"joint": "revolute", "alpha": 0.0, "d": 0.0, "inertia": np.zeros((3, 3)).tolist()}
    return robot_from_dh(
        {
            "id": "two-link-test",
            "gravity": [0.0, -9.81, 0.0],
            "links": [
                {**row, "a": a1, "mass": m1, "com": [-a1 / 2, 0.0, 0.0]},
                {**row, "a": a2, "mass": m2, "com": [-a2 / 2, 0.0, 0.0]},
            ],
        }
    )


def closed_form_tau(q, qd, qdd, a1, a2, m1, m2, g=9.81):
    """2R arm, point masses at the link middles, y0 up (any textbook; independent of the recursion)."""
    l1, l2 = a1 / 2, a2 / 2
    c2, s2 = np.cos(q[1]), np.sin(q[1])
    M11 = m1 * l1**2 + m2 * (a1**2 + l2**2 + 2 * a1 * l2 * c2)
    M12 = m2 * (l2**2 + a1 * l2 * c2)
    M22 = m2 * l2**2
    h = m2 * a1 * l2 * s2
    g1 = (m1 * l1 + m2 * a1) * g * np.cos(q[0]) + m2 * l2 * g * np.cos(q[0] + q[1])
    g2 = m2 * l2 * g * np.cos(q[0] + q[1])
    tau1 = M11 * qdd[0] + M12 * qdd[1] - h * (2 * qd[0] * qd[1] + qd[1] ** 2) + g1
    tau2 = M12 * qdd[0] + M22 * qdd[1] + h * qd[0] ** 2 + g2
    return np.array([tau1, tau2])


@pytest.mark.parametrize("seed", range(8))
def test_lecture_example_first_link_matches_the_slides(seed):
    """¹ω_1, ¹ω̇_1, ¹v̇_1, ¹v̇_C1 as on the slides "Methode nach Newton-Euler: Beispiel"."""
    rng = np.random.default_rng(seed)
    a1, a2, m1, m2 = rng.uniform(0.3, 2.0, size=4)
    g = 9.81
    robot = lecture_two_link(a1, a2, m1, m2)
    q, qd, qdd = rng.uniform(-3, 3, 2), rng.normal(size=2), rng.normal(size=2)
    omega, omegad, vd, vd_c, f_c, n_c = newton_euler(robot, q, qd, qdd).forward[0]
    s1, c1 = np.sin(q[0]), np.cos(q[0])
    assert_close(omega, [0, 0, qd[0]], what="¹ω_1")
    assert_close(omegad, [0, 0, qdd[0]], what="¹ω̇_1")
    assert_close(vd, [s1 * g - qd[0] ** 2 * a1, c1 * g + qdd[0] * a1, 0], what="¹v̇_1")
    assert_close(vd_c, [s1 * g - qd[0] ** 2 * a1 / 2, c1 * g + qdd[0] * a1 / 2, 0], what="¹v̇_C1")
    assert_close(f_c, m1 * vd_c, what="¹f_C1 = m1·¹v̇_C1")
    assert_close(n_c, [0, 0, 0], what="n_C1 = 0 (point mass)")


@pytest.mark.parametrize("seed", range(8))
def test_lecture_example_tau_matches_the_closed_form(seed):
    rng = np.random.default_rng(100 + seed)
    a1, a2, m1, m2 = rng.uniform(0.3, 2.0, size=4)
    robot = lecture_two_link(a1, a2, m1, m2)
    q, qd, qdd = rng.uniform(-3, 3, 2), rng.normal(size=2), rng.normal(size=2)
    assert_close(newton_euler(robot, q, qd, qdd).tau, closed_form_tau(q, qd, qdd, a1, a2, m1, m2))


def test_builtin_lecture_robot_is_the_slide_example():
    robot = builtin_robot("lecture-2link")
    q, qd, qdd = np.array([0.3, -0.7]), np.array([1.1, 0.4]), np.array([-0.5, 2.0])
    assert_close(newton_euler(robot, q, qd, qdd).tau, closed_form_tau(q, qd, qdd, 1, 1, 1, 1))


# --- identities that hold for any correct implementation ----------------------------------------


@pytest.mark.parametrize("seed", range(3))
def test_identities(robot, seed):
    q, qd, qdd = random_state(robot, seed)
    n = robot.dof
    zero = np.zeros(n)
    g = newton_euler_tau(robot, q, zero, zero)
    assert_close(g, decompose(robot, q, zero, zero).gravity, what="τ(q,0,0) = g(q)")
    M = mass_matrix(robot, q)
    for k in range(n):
        e = np.zeros(n)
        e[k] = 1.0
        assert_close(newton_euler_tau(robot, q, zero, e) - g, M[:, k], what=f"M[:,{k}]")
    assert_close(M, M.T, rtol=0, what="M symmetric")
    assert np.linalg.eigvalsh(M).min() > 0, "M positive definite"
    # τ affine in q̈: τ(a + b) − τ(b) = M·a
    t1 = newton_euler_tau(robot, q, qd, qdd)
    t2 = newton_euler_tau(robot, q, qd, 2 * qdd)
    assert_close(t2 - t1, M @ qdd, what="τ affine in q̈")


@pytest.mark.parametrize("seed", range(3))
def test_mdot_minus_2c_is_skew_symmetric(robot, seed):
    q, qd, _ = random_state(robot, seed)
    C = coriolis_matrix_teaching(robot, q, qd)
    assert_close(C, coriolis_matrix(robot, q, qd), what="C teaching vs pinocchio")
    assert_close(C @ qd, decompose(robot, q, qd, np.zeros(robot.dof)).coriolis, what="C·q̇ = n")
    h = 1e-6
    # Ṁ = Σ_k ∂M/∂q_k q̇_k by a central difference along q̇
    Mdot = (mass_matrix(robot, q + h * qd) - mass_matrix(robot, q - h * qd)) / (2 * h)
    S = Mdot - 2 * C
    assert_close(S + S.T, np.zeros_like(S), rtol=1e-6, what="Ṁ − 2C skew-symmetric")


@pytest.mark.parametrize("seed", range(3))
def test_tool_load(robot, seed):
    q, qd, qdd = random_state(robot, seed)
    rng = np.random.default_rng(seed)
    f_N, n_N = rng.normal(size=3) * 10, rng.normal(size=3)
    fast = decompose(robot, q, qd, qdd, f_N=f_N, n_N=n_N)
    slow = decompose_teaching(robot, q, qd, qdd, f_N=f_N, n_N=n_N)
    assert_close(slow.tool, fast.tool, what="tool share")
    assert_close(slow.tau, fast.tau, what="τ with tool load")
    assert np.abs(fast.tool).max() > 0
    # pinocchio with the load as an external force on the last body (it acts *on* the robot: −f)
    model = robot.pin_model
    data = model.createData()
    fext = [pin.Force.Zero() for _ in range(model.njoints)]
    Xn = model.frames[model.getFrameId(f"frame_{robot.dof}")].placement
    fext[robot.dof] = Xn.act(pin.Force(-f_N, -n_N))
    tau_pin = pin.rnea(model, data, q, qd, qdd, fext) + robot.friction * qd
    assert_close(fast.tau, tau_pin, what="τ vs rnea with fext")


def test_gravity_override_and_zero_gravity(robot):
    q, _, _ = random_state(robot, 7)
    zero = np.zeros(robot.dof)
    assert_close(newton_euler_tau(robot, q, zero, zero, gravity=[0, 0, 0]), zero, what="no gravity")
    g2 = newton_euler_tau(robot, q, zero, zero, gravity=2 * robot.gravity)
    assert_close(g2, 2 * newton_euler_tau(robot, q, zero, zero), what="g linear in gravity")
