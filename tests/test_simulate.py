"""Direct dynamics and the simulation against pinocchio, the lecture's recursion and exact solutions.

Bounds stated here:
* energy: friction off, τ = 0, RK4 with dt = 1 ms for 2 s: |e(t) − e(0)| < 1e-6 · max e_kin along
  the run (the energy that is exchanged), for lecture-2link, planar-3r and a spatial 3R arm;
* with friction: e_kin + e_pot + ∫θ̇ᵀRθ̇ dt − ∫τᵀθ̇ dt stays constant to the same bound;
* gravity compensation: the arm stays within 1e-9 rad of its start for 1 s;
* RK4 (dt = 1 ms) against an independent RK4 written here on pin.aba with dt = 0.1 ms: 1e-8 relative
  to max(1, |x|∞) for θ and θ̇ after 0.5 s (θ̇ reaches ~11 rad/s); semi-implicit Euler converges with
  order one;
* computed torque: the error follows e(t) = (e0 + (ė0 + ω e0) t)·exp(−ω t) (K_p = ω², K_d = 2ω).
"""

from __future__ import annotations

import itertools
import math

import numpy as np
import pinocchio as pin
import pytest

from app.dynamics.control import (
    ComputedTorque,
    ConstantTorque,
    GravityCompensation,
    PDGravityCompensation,
    torque_source,
)
from app.dynamics.decomposition import decompose
from app.dynamics.dh import robot_from_dh
from app.dynamics.library import builtin_robot
from app.dynamics.newton_euler import newton_euler_tau
from app.dynamics.simulate import (
    Plant,
    Simulation,
    forward_dynamics,
    forward_dynamics_teaching,
    potential_energy_teaching,
)
from app.dynamics.validate import SimulationError

RPR_MOTOR = {
    "id": "test-rpr-motor",
    "gravity": [0.0, 0.0, -9.81],
    "links": [
        {
            "joint": "revolute",
            "a": 0.1,
            "alpha": -math.pi / 2,
            "d": 0.5,
            "mass": 3.0,
            "friction": 0.2,
            "com": [0.0, 0.1, 0.0],
            "inertia": [[0.05, 0, 0], [0, 0.04, 0], [0, 0, 0.03]],
            "motor": {"Jm": 2e-4, "G": 30.0, "B": 1e-4},
        },
        {
            "joint": "prismatic",
            "alpha": math.pi / 2,
            "d": 0.2,
            "theta": math.pi / 2,
            "lower": 0.0,
            "upper": 0.8,
            "mass": 2.0,
            "friction": 1.0,
            "com": [0.0, 0.0, -0.25],
            "inertia": [[0.03, 0.002, 0], [0.002, 0.03, 0], [0, 0, 0.004]],
        },
        {
            "joint": "revolute",
            "a": 0.2,
            "mass": 1.0,
            "com": [-0.1, 0.0, 0.0],
            "inertia": [[0.001, 0, 0], [0, 0.004, 0], [0, 0, 0.004]],
            "motor": {"Jm": 1e-4, "G": 20.0, "B": 0.0},
        },
    ],
}


def spatial_3r():
    links = [
        {
            "a": 0.3 + 0.05 * i,
            "alpha": [math.pi / 2, -math.pi / 2, 0.0][i],
            "d": 0.1,
            "mass": 1.5,
            "com": [-0.12, 0.02, 0.03],
            "inertia": [[0.02, 0.001, 0.0], [0.001, 0.03, 0.0], [0.0, 0.0, 0.025]],
        }
        for i in range(3)
    ]
    return robot_from_dh({"id": "test-spatial-3r", "links": links, "gravity": [0.0, 0.0, -9.81]})


def rpr_motor():
    return robot_from_dh(RPR_MOTOR, motor=True)


def random_states(robot, seed, count=5):
    rng = np.random.default_rng(seed)
    for _ in range(count):
        q = rng.uniform(np.maximum(robot.lower, -3.0), np.minimum(robot.upper, 3.0))
        yield q, rng.normal(size=robot.dof), rng.normal(size=robot.dof) * 3


ROBOTS = {
    "lecture-2link": lambda: builtin_robot("lecture-2link"),
    "planar-3r": lambda: builtin_robot("planar-3r"),
    "spatial-3r": spatial_3r,
    "rpr-motor": rpr_motor,
}


@pytest.mark.parametrize("name", list(ROBOTS))
def test_forward_dynamics_inverts_the_equation_of_motion(name):
    """aba(τ − Rq̇), the Newton–Euler twin and a direct solve agree, and τ(q, q̇, q̈_fd) gives τ back."""
    robot = ROBOTS[name]()
    assert robot.friction.any() or name in ("lecture-2link", "spatial-3r")
    for q, qd, tau in random_states(robot, 21):
        qdd = forward_dynamics(robot, q, qd, tau)
        np.testing.assert_allclose(forward_dynamics_teaching(robot, q, qd, tau), qdd, rtol=1e-9, atol=1e-9)
        d = decompose(robot, q, qd, np.zeros(robot.dof))
        np.testing.assert_allclose(
            np.linalg.solve(d.mass_matrix, tau - d.coriolis - d.gravity - d.friction),
            qdd,
            rtol=1e-9,
            atol=1e-9,
        )
        back = newton_euler_tau(robot, q, qd, qdd) + robot.friction * qd
        np.testing.assert_allclose(back, tau, rtol=1e-9, atol=1e-9)
        np.testing.assert_allclose(decompose(robot, q, qd, qdd).tau, tau, rtol=1e-9, atol=1e-9)


def test_armature_and_friction_are_counted_once():
    robot = rpr_motor()
    assert robot.armature.any() and robot.friction.any()
    q, qd, tau = np.array([0.3, 0.4, -0.2]), np.array([0.5, -0.2, 1.0]), np.array([1.0, 5.0, 0.1])
    model = pin.Model(robot.pin_model)
    data = model.createData()
    M = pin.crba(model, data, q)
    M = np.triu(M) + np.triu(M, 1).T
    nle = pin.nonLinearEffects(model, data, q, qd)
    expected = np.linalg.solve(M, tau - nle - robot.friction * qd)
    np.testing.assert_allclose(forward_dynamics(robot, q, qd, tau), expected, rtol=1e-12, atol=1e-12)
    # other friction and gravity given per call
    g = np.array([0.0, 0.0, -1.62])
    R = np.array([0.0, 3.0, 0.5])
    np.testing.assert_allclose(
        forward_dynamics(robot, q, qd, tau, gravity=g, friction=R),
        forward_dynamics_teaching(robot, q, qd, tau, gravity=g, friction=R),
        rtol=1e-9,
        atol=1e-9,
    )


@pytest.mark.parametrize("name", ["lecture-2link", "planar-3r", "spatial-3r"])
def test_energy_is_conserved_without_friction(name):
    robot = ROBOTS[name]()
    q0 = np.linspace(0.4, -0.3, robot.dof)
    sim = Simulation(robot, q0, np.zeros(robot.dof), dt=1e-3, method="rk4", friction=np.zeros(robot.dof))
    tr = sim.run(2.0, every=10)
    assert tr.t[-1] == pytest.approx(2.0)
    scale = tr.kinetic.max()
    assert scale > 1.0  # the arm really swings
    drift = np.abs(tr.total - tr.total[0]).max()
    assert drift < 1e-6 * scale, f"energy drift {drift:.3e} J of {scale:.3g} J"
    assert tr.friction_loss[-1] == 0.0 and tr.work_in[-1] == 0.0


def test_energy_balance_with_friction_and_torque():
    robot = builtin_robot("planar-3r")
    assert robot.friction.all()
    sim = Simulation(
        robot, [0.3, 0.5, -0.2], [1.0, 0.0, 0.0], dt=1e-3, torque=ConstantTorque(np.array([2.0, -1.0, 0.5]))
    )
    tr = sim.run(2.0, every=10)
    balance = tr.total + tr.friction_loss - tr.work_in
    assert tr.friction_loss[-1] > 0.1
    assert np.all(np.diff(tr.friction_loss) >= 0)
    assert np.abs(balance - balance[0]).max() < 1e-6 * tr.kinetic.max()
    # constant τ: its work is τᵀ(q(T) − q(0)) exactly
    np.testing.assert_allclose(tr.work_in[-1], np.array([2.0, -1.0, 0.5]) @ (tr.q[-1] - tr.q[0]), rtol=1e-9)


@pytest.mark.parametrize("name", list(ROBOTS))
def test_gravity_compensation_keeps_the_arm_still(name):
    robot = ROBOTS[name]()
    q0 = np.clip(np.array([0.4, 0.3, -0.5][: robot.dof]), robot.lower, robot.upper)
    sim = Simulation(robot, q0, dt=1e-3, torque=GravityCompensation())
    s = sim.advance(1.0)
    assert np.abs(s.q - q0).max() < 1e-9 and np.abs(s.qd).max() < 1e-9
    # without it the arm falls
    free = Simulation(robot, q0, dt=1e-3)
    assert np.abs(free.advance(0.2).q - q0).max() > 1e-3


def _rk4_reference(robot, q, qd, T, h):
    """An independent integrator: classical RK4 written out here on pinocchio's aba (τ = 0)."""
    model = pin.Model(robot.pin_model)
    data = model.createData()
    R = robot.friction

    def f(q, v):
        return v, pin.aba(model, data, q, v, -R * v).copy()

    for _ in range(round(T / h)):
        k1 = f(q, qd)
        k2 = f(q + h / 2 * k1[0], qd + h / 2 * k1[1])
        k3 = f(q + h / 2 * k2[0], qd + h / 2 * k2[1])
        k4 = f(q + h * k3[0], qd + h * k3[1])
        q = q + h / 6 * (k1[0] + 2 * k2[0] + 2 * k3[0] + k4[0])
        qd = qd + h / 6 * (k1[1] + 2 * k2[1] + 2 * k3[1] + k4[1])
    return q, qd


def test_rk4_matches_an_independent_integration():
    robot = builtin_robot("planar-3r")
    q0, qd0 = np.array([0.3, 0.5, -0.2]), np.array([1.0, -0.5, 0.0])
    q_ref, qd_ref = _rk4_reference(robot, q0, qd0, 0.5, 1e-4)
    s = Simulation(robot, q0, qd0, dt=1e-3, method="rk4").advance(0.5)
    assert s.t == pytest.approx(0.5)
    assert np.abs(s.q - q_ref).max() < 1e-8 * max(1.0, np.abs(q_ref).max())
    assert np.abs(s.qd - qd_ref).max() < 1e-8 * max(1.0, np.abs(qd_ref).max())
    # the Newton–Euler twin integrates to the same trajectory
    t = Simulation(robot, q0, qd0, dt=1e-3, method="rk4", dynamics="teaching").advance(0.5)
    assert np.abs(t.q - s.q).max() < 1e-10


def test_semi_implicit_euler_converges_with_order_one():
    robot = builtin_robot("lecture-2link")
    q0, qd0 = np.array([0.3, 0.5]), np.zeros(2)
    q_ref, _ = _rk4_reference(robot, q0, qd0, 0.4, 1e-4)
    errs = [
        np.abs(Simulation(robot, q0, qd0, dt=dt, method="semi-implicit-euler").advance(0.4).q - q_ref).max()
        for dt in (2e-3, 1e-3, 5e-4)
    ]
    assert errs[0] > errs[1] > errs[2]
    for a, b in itertools.pairwise(errs):
        assert 1.6 < a / b < 2.5, errs


def test_computed_torque_follows_the_exact_error_dynamics():
    robot = builtin_robot("planar-3r")  # with friction, which the controller compensates
    w = 5.0
    q0, qd0 = np.array([0.0, 0.5, -0.5]), np.array([0.5, 0.0, -1.0])
    target = np.array([1.0, -0.2, 0.4])
    sim = Simulation(
        robot, q0, qd0, dt=1e-3, torque=ComputedTorque(target, w * w * np.ones(3), 2 * w * np.ones(3))
    )
    e0, ed0 = target - q0, -qd0
    for _ in range(4):
        s = sim.advance(0.25)
        e = (e0 + (ed0 + w * e0) * s.t) * math.exp(-w * s.t)
        assert np.abs((target - s.q) - e).max() < 1e-8


def test_pd_with_gravity_compensation_reaches_the_target():
    robot = builtin_robot("lecture-2link")
    target = np.array([0.8, -0.6])
    sim = Simulation(robot, [0.0, 0.0], dt=2e-3, torque=torque_source("pd", 2, q_target=target, kp=60, kd=15))
    s = sim.advance(4.0)
    assert np.abs(s.q - target).max() < 1e-3 and np.abs(s.qd).max() < 1e-2
    assert isinstance(sim.torque, PDGravityCompensation)


@pytest.mark.parametrize("name", list(ROBOTS))
def test_energies_match_pinocchio_and_the_lecture_frames(name):
    robot = ROBOTS[name]()
    plant = Plant(robot)
    teaching = Plant(robot, dynamics="teaching")
    model = robot.pin_model
    data = model.createData()
    for q, qd, _ in random_states(robot, 23):
        ep = plant.potential_energy(q)
        assert ep == pytest.approx(pin.computePotentialEnergy(model, data, q), abs=1e-12)
        assert potential_energy_teaching(robot, q) == pytest.approx(ep, abs=1e-9)
        assert teaching.potential_energy(q) == pytest.approx(ep, abs=1e-9)
        assert plant.kinetic_energy(q, qd) == pytest.approx(
            pin.computeKineticEnergy(model, data, q, qd), rel=1e-12
        )


def test_torque_sources_and_settings():
    robot = builtin_robot("lecture-2link")
    plant = Plant(robot)
    q, qd = np.array([0.2, 0.3]), np.array([0.1, -0.1])
    assert np.all(torque_source("zero", 2)(0.0, q, qd, plant) == 0)
    np.testing.assert_allclose(
        torque_source("gravity", 2)(0.0, q, qd, plant),
        newton_euler_tau(robot, q, np.zeros(2), np.zeros(2)),
        atol=1e-12,
    )
    np.testing.assert_allclose(torque_source("constant", 2, tau=[1, 2])(0.0, q, qd, plant), [1, 2])
    ct = torque_source("computed-torque", 2, q_target=q)
    np.testing.assert_allclose(
        forward_dynamics(robot, q, np.zeros(2), ct(0.0, q, np.zeros(2), plant)), 0.0, atol=1e-12
    )
    for bad in (dict(dt=0.0), dict(dt=1.0), dict(method="euler-explicit")):
        with pytest.raises(SimulationError):
            Simulation(robot, **bad)
    with pytest.raises(ValueError, match="unknown torque source"):
        torque_source("magic", 2)
    with pytest.raises(ValueError, match="q_target"):
        torque_source("pd", 2, q_target=[0.0])
    sim = Simulation(robot, [0.1, 0.1])
    sim.dt, sim.method = 5e-4, "semi-implicit-euler"
    assert sim.step(4).t == pytest.approx(2e-3)
    assert sim.reset().t == 0.0
