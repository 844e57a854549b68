"""The simulation at the joint limits (app/dynamics/joint_stops.py): end stops, wrapped angles, and
the run the lab used to lose (q₂ = 630°, Panda q₃ = 1506°) now stays inside every robot's limits."""

from __future__ import annotations

import numpy as np
import pytest

from app.dynamics.joint_stops import enforce
from app.dynamics.library import builtin_robot, robot_ids
from app.dynamics.simulate import Simulation
from app.dynamics.validate import SimulationError


def start(robot):
    """The first named pose (the lab's default), at rest."""
    return np.asarray(next(iter(robot.poses.values())), dtype=float)


@pytest.mark.parametrize("rid", robot_ids())
def test_stop_keeps_every_robot_inside_its_limits(rid):
    robot = builtin_robot(rid)
    sim = Simulation(robot, start(robot), None, dt=2e-3, method="semi-implicit-euler", limits="stop")
    seen_low, seen_high = np.full(robot.dof, np.inf), np.full(robot.dof, -np.inf)
    for _ in range(60):  # 3 s under zero torque: the arm falls onto its stops
        st = sim.step(25)
        seen_low, seen_high = np.minimum(seen_low, st.q), np.maximum(seen_high, st.q)
    assert np.all(seen_low >= robot.lower) and np.all(seen_high <= robot.upper), (seen_low, seen_high)
    assert np.all(np.isfinite(sim.state.qd))


def test_without_limits_the_run_leaves_them():
    """The fault this fixes: under zero torque the two-link arm swings past ±π within seconds."""
    robot = builtin_robot("lecture-2link")
    sim = Simulation(robot, [0.0, 0.0], None, dt=1e-3)
    q = np.array([sim.step(100).q for _ in range(100)])
    assert np.any(np.abs(q) > np.pi), "the free arm turns over"


def test_a_stop_books_the_kinetic_energy_it_takes():
    """The balance e_kin + e_pot + lost − work stays flat across the stops (RK4, planar 3R falling)."""
    robot = builtin_robot("planar-3r")
    sim = Simulation(robot, start(robot), None, dt=1e-3, limits="stop", friction=[0.0] * robot.dof)
    e0 = sim.energies().balance
    hits = 0
    for _ in range(200):
        sim.step(10)
        hits += int(sim.at_limit.any())
    e = sim.energies()
    scale = max(1.0, abs(e.kinetic) + abs(e.potential))
    assert abs(e.balance - e0) < 1e-6 * scale, (e.balance, e0)
    assert hits > 0, "the run reached a stop"
    assert sim.limits == "stop"


def test_wrap_keeps_full_turn_angles_in_their_range():
    robot = builtin_robot("lecture-2link")  # limits ±π: a full turn, so both joints wrap
    sim = Simulation(robot, [0.0, 0.0], None, dt=1e-3, limits="wrap")
    for _ in range(100):
        q = sim.step(100).q
        assert np.all(q >= -np.pi) and np.all(q < np.pi)
    assert not sim.at_limit.any()


def test_wrap_stops_a_joint_whose_range_is_less_than_a_turn():
    lo, hi, rev = np.array([-1.0, -0.5]), np.array([1.0, 0.5]), np.array([True, False])
    r = enforce("wrap", lo, hi, rev, np.array([7.0, 0.9]), np.array([1.0, 1.0]))
    assert r.q.tolist() == [1.0, 0.5] and r.qd.tolist() == [0.0, 0.0] and r.at_limit.all()
    r = enforce("stop", lo, hi, rev, np.array([-1.0, 0.0]), np.array([0.5, 0.0]))
    assert r.qd.tolist() == [0.5, 0.0], "leaving the stop inwards keeps its velocity"


def test_bad_limits_mode_is_refused():
    robot = builtin_robot("pendulum")
    with pytest.raises(SimulationError, match="limits must be one of"):
        Simulation(robot, limits="bounce")
    sim = Simulation(robot)
    with pytest.raises(SimulationError, match="limits must be one of"):
        sim.update(limits="bounce")
    sim.update(limits="wrap")
    assert sim.limits == "wrap"
