"""Operation counts: counted on real runs, reproducible, of the right growth, and from code that is right.

The counted Newton–Euler run must give the compiled kernel's τ, the counted Uicker–Kahn Lagrange run
pinocchio's rnea τ; Newton–Euler counts are linear in n (second difference 0), Lagrange counts a
polynomial of degree four (fourth difference constant and positive, fifth difference 0).
"""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin
import pytest

from app.dynamics import newton_euler as ne
from app.dynamics import opcounts
from app.dynamics.counting import Counted, Tally, counted_array
from app.dynamics.dh import robot_from_dh
from app.dynamics.library import builtin_robot
from app.dynamics.newton_euler import newton_euler, newton_euler_tau
from app.dynamics.opcounts import (
    NE_COUNTS_PER_JOINT,
    count_lagrange,
    count_newton_euler,
    lagrange_uicker_kahn,
    lecture_lagrange,
    lecture_newton_euler,
    newton_euler_counts,
    opcount_table,
    spatial_arm,
)

RPR = {
    "id": "test-rpr",
    "gravity": [0.0, 0.0, -9.81],
    "links": [
        {
            "joint": "revolute",
            "a": 0.1,
            "alpha": -math.pi / 2,
            "d": 0.5,
            "mass": 3.0,
            "com": [0.0, 0.1, 0.0],
            "inertia": [[0.05, 0, 0], [0, 0.04, 0], [0, 0, 0.03]],
        },
        {
            "joint": "prismatic",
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
            "mass": 1.0,
            "com": [-0.1, 0.0, 0.0],
            "inertia": [[0.001, 0, 0], [0, 0.004, 0], [0, 0, 0.004]],
        },
    ],
}


def state(n: int, seed: int):
    rng = np.random.default_rng(seed)
    return rng.uniform(-1.0, 1.0, (3, n))


def counts(fn, n: int, seed: int = 0) -> tuple[int, int]:
    robot = spatial_arm(n)
    run = fn(robot, *state(n, seed))
    return run.tally.mul, run.tally.add


def test_counting_scalar_counts_what_numpy_does():
    t = Tally()
    A = counted_array(np.arange(16.0).reshape(4, 4), t)
    B = counted_array(np.ones((4, 4)), t)
    P = A @ B
    assert (t.mul, t.add) == (64, 48)
    assert float(P[3, 3]) == 12.0 + 13.0 + 14.0 + 15.0
    t.mul = t.add = 0
    (A * B).sum()
    assert (t.mul, t.add) == (16, 15)
    x = Counted(2.0, t)
    y = 3.0 - x * 4.0 + (-x)  # one mul, two adds, a free negation
    assert float(y) == -7.0 and (t.mul, t.add) == (17, 17)


@pytest.mark.parametrize("n", [1, 2, 3, 6])  # n = 1 … 12: see the table's "check" below
def test_counted_runs_give_the_right_tau(n):
    robot = spatial_arm(n)
    q, qd, qdd = state(n, 5)
    tau_pin = pin.rnea(robot.pin_model, robot.pin_model.createData(), q, qd, qdd)
    ne = count_newton_euler(robot, q, qd, qdd)
    np.testing.assert_allclose(ne.tau, newton_euler_tau(robot, q, qd, qdd), rtol=0, atol=1e-12)
    la = count_lagrange(robot, q, qd, qdd)
    np.testing.assert_allclose(la.tau, tau_pin, rtol=1e-11, atol=1e-11)
    # the same code on plain floats
    np.testing.assert_allclose(lagrange_uicker_kahn(robot, q, qd, qdd), la.tau, rtol=0, atol=1e-12)


@pytest.mark.parametrize(
    "robot",
    [
        pytest.param(lambda: builtin_robot("lecture-2link"), id="lecture-2link"),
        pytest.param(lambda: robot_from_dh(RPR), id="rpr-prismatic"),
        pytest.param(lambda: builtin_robot("scara"), id="scara"),
        pytest.param(lambda: builtin_robot("puma560"), id="puma560"),
    ],
)
def test_uicker_kahn_lagrange_equals_pinocchio_on_library_robots(robot):
    try:
        robot = robot()
    except KeyError as exc:  # a library robot not (yet) in robots/
        pytest.skip(f"robot {exc} not in the library")
    data = robot.pin_model.createData()
    rng = np.random.default_rng(3)
    for _ in range(3):
        q = rng.uniform(np.maximum(robot.lower, -2), np.minimum(robot.upper, 2))
        qd, qdd = rng.normal(size=(2, robot.dof))
        np.testing.assert_allclose(
            lagrange_uicker_kahn(robot, q, qd, qdd),
            pin.rnea(robot.pin_model, data, q, qd, qdd),
            rtol=1e-10,
            atol=1e-10,
        )
        np.testing.assert_allclose(
            count_newton_euler(robot, q, qd, qdd).tau,
            newton_euler_tau(robot, q, qd, qdd) - robot.armature * qdd,
            rtol=0,
            atol=1e-12,
        )


# --- the counting contract (opcounts module docstring) ------------------------------------------------


def test_the_counted_code_is_the_kernel_itself():
    """Not a copy: the counted function runs the compiled kernel's own Python code object."""
    counted = opcounts._counting_kernel()
    assert counted.__code__ is ne._kernel.py_func.__code__
    assert counted.__globals__["_cross"] is ne._cross.py_func


@pytest.mark.parametrize(
    "robot",
    [
        pytest.param(lambda: spatial_arm(4), id="spatial-4r"),
        pytest.param(lambda: robot_from_dh(RPR), id="rpr-prismatic"),
        pytest.param(lambda: builtin_robot("stanford-arm"), id="stanford-arm"),
        pytest.param(lambda: builtin_robot("puma560"), id="puma560"),
    ],
)
def test_counted_run_and_kernel_agree_and_counts_are_as_stated(robot):
    try:
        robot = robot()
    except KeyError as exc:
        pytest.skip(f"robot {exc} not in the library")
    rng = np.random.default_rng(11)
    for _ in range(3):
        q = rng.uniform(np.maximum(robot.lower, -2), np.minimum(robot.upper, 2))
        qd, qdd = rng.normal(size=(2, robot.dof))
        g = rng.normal(size=3) * 5
        run = count_newton_euler(robot, q, qd, qdd, gravity=g)
        compiled = newton_euler(robot, q, qd, qdd, gravity=g)
        for name in ("forward", "backward", "R_i_ip1", "u_next"):
            np.testing.assert_allclose(
                getattr(run.trace, name), getattr(compiled, name), rtol=0, atol=1e-12, err_msg=name
            )
        np.testing.assert_allclose(run.tau, compiled.tau - robot.armature * qdd, rtol=0, atol=1e-12)
        stated = newton_euler_counts(robot)
        assert (run.tally.mul, run.tally.add, run.tally.trig, run.tally.div) == (
            stated["mul"],
            stated["add"],
            stated["trig"],
            0,
        )


def test_stated_counts_are_exact_functions_of_n():
    rev = NE_COUNTS_PER_JOINT["revolute"]
    for n in range(1, 7):
        run = count_newton_euler(spatial_arm(n), *state(n, n))
        assert (run.tally.mul, run.tally.add, run.tally.trig) == (
            rev["mul"] * n,
            rev["add"] * n,
            rev["trig"] * n,
        )


def test_counts_are_reproducible_and_value_independent():
    for n in (1, 3, 5):
        for fn in (count_newton_euler, count_lagrange):
            assert counts(fn, n, seed=0) == counts(fn, n, seed=0) == counts(fn, n, seed=7)


def test_newton_euler_counts_are_linear():
    mul, add = np.array([counts(count_newton_euler, n) for n in range(1, 9)]).T
    assert np.all(np.diff(mul, 2) == 0) and np.all(np.diff(add, 2) == 0)
    assert np.diff(mul)[0] > 0 and np.diff(add)[0] > 0


def test_lagrange_counts_grow_like_n4():
    mul, add = np.array([counts(count_lagrange, n) for n in range(1, 8)]).T
    for c in (mul, add):
        d4 = np.diff(c, 4)
        assert np.all(d4 == d4[0]) and d4[0] > 0  # degree exactly four
        assert np.all(np.diff(c, 5) == 0)


def test_lecture_formulas_and_the_factor_100_at_six_joints():
    assert lecture_newton_euler(6) == {"mul": 657, "add": 544}
    assert lecture_lagrange(6) == {"mul": 66394, "add": 51456}
    assert lecture_lagrange(1) == {"mul": 214, "add": 166}
    # "Für typische Roboter (n = 6) ist das Newton-Euler-Verfahren 100× effizienter"
    assert lecture_lagrange(6)["mul"] / lecture_newton_euler(6)["mul"] == pytest.approx(101, abs=1)


def test_table_rows_follow_the_api_contract():
    rows = opcount_table(12)
    assert [r["n"] for r in rows] == list(range(1, 13))
    for r in rows:
        for key in ("newton_euler", "lagrange"):
            assert set(r[key]) == {"mul", "add"} and all(isinstance(v, int) for v in r[key].values())
            assert set(r["lecture"][key]) == {"mul", "add"}
            assert r["seconds"][key] > 0
        assert r["lecture"]["newton_euler"] == lecture_newton_euler(r["n"])
        assert r["check"]["lagrange_vs_pinocchio"] < 1e-10
        assert r["check"]["newton_euler_vs_kernel"] < 1e-12
    # the lecture's point holds for the app's own implementations too
    six = rows[5]
    assert six["lagrange"]["mul"] > 20 * six["newton_euler"]["mul"]
    assert opcount_table(3) == rows[:3]  # cached rows
