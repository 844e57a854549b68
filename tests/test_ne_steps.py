"""The stepper's equation records: order, content, inputs that reproduce the result, exports."""

from __future__ import annotations

import json

import numpy as np
import pytest

from app.dynamics.dh import robot_from_dh
from app.dynamics.library import builtin_robot
from app.dynamics.newton_euler import newton_euler
from app.explain.equations import explain, lecture_example_symbols
from app.explain.export import from_csv, to_csv, to_json, to_latex

from .conftest import assert_close, random_state

FORWARD = ["omega", "omegad", "vd", "vd_c", "f_c", "n_c"]
BACKWARD = ["f", "n", "tau"]


def rpr_robot():
    """A DH robot with a prismatic middle joint (revolute – prismatic – revolute)."""
    I = [[0.02, 0, 0], [0, 0.03, 0], [0, 0, 0.04]]
    return robot_from_dh(
        {
            "id": "rpr",
            "links": [
                {
                    "joint": "revolute",
                    "d": 0.4,
                    "alpha": -1.5707963267948966,
                    "mass": 3,
                    "com": [0, 0.1, 0],
                    "inertia": I,
                },
                {
                    "joint": "prismatic",
                    "theta": 0.3,
                    "alpha": 1.5707963267948966,
                    "lower": 0.1,
                    "upper": 0.8,
                    "mass": 2,
                    "com": [0, 0, -0.2],
                    "inertia": I,
                },
                {"joint": "revolute", "a": 0.3, "mass": 1, "com": [-0.1, 0, 0], "inertia": I},
            ],
        }
    )


ROBOTS = {
    "revolute only (DH)": lambda: builtin_robot("lecture-2link"),
    "with a prismatic joint (DH)": rpr_robot,
    "URDF": lambda: builtin_robot("panda"),
}


@pytest.fixture(params=list(ROBOTS), ids=list(ROBOTS))
def case(request):
    robot = ROBOTS[request.param]()
    q, qd, qdd = random_state(robot, 11)
    trace = newton_euler(robot, q, qd, qdd)
    return robot, q, qd, qdd, trace, explain(robot, trace, q, qd, qdd)


def test_the_steps_are_those_of_the_lecture_in_order(case):
    robot, *_, recs = case
    n = robot.dof
    expected = [("forward", i, k) for i in range(1, n + 1) for k in FORWARD]
    expected += [("backward", i, k) for i in range(n - 1, -1, -1) for k in BACKWARD]
    assert [(r["pass"], r["index"], r["quantity"]) for r in recs] == expected
    for r in recs:
        assert r["id"] == f"{r['pass']}.{r['quantity']}"
        assert r["latex"] and r["latex_numbers"] and r["inputs"]
        assert r["result"]["unit"] in ("rad/s", "rad/s²", "m/s²", "N", "N·m")
        assert r["anchor"] in ("origin", "com")
        assert len(r["anchor_world"]) == 3


def test_results_equal_the_trace(case):
    _robot, _q, _qd, _qdd, trace, recs = case
    for r in recs:
        i = r["index"]
        if r["pass"] == "forward":
            assert_close(r["result"]["value"], trace.forward[i - 1, FORWARD.index(r["quantity"])], rtol=0)
        elif r["quantity"] == "tau":
            assert_close(r["result"]["value"], trace.tau[i], rtol=0)
        else:
            assert_close(r["result"]["value"], trace.backward[i, BACKWARD.index(r["quantity"])], rtol=0)


def _inputs(r):
    return [np.asarray(x["value"]) for x in r["inputs"]]


def test_inputs_reproduce_each_result(case):
    """Recompute every equation from the inputs it shows, so the page never shows wrong inputs."""
    _robot, *_, recs = case
    X = np.cross
    for r in recs:
        v, kind, joint = _inputs(r), r["quantity"], r["joint"]
        if r["pass"] == "forward":
            if kind == "omega":
                out = v[0] @ (v[1] + v[2] * v[3]) if joint == "revolute" else v[0] @ v[1]
            elif kind == "omegad":
                out = (
                    v[0] @ (v[1] + v[2] * v[5] + X(v[3], v[4] * v[5])) if joint == "revolute" else v[0] @ v[1]
                )
            elif kind == "vd":
                if joint == "revolute":
                    R, vd, wd, w, u = v
                    out = R @ (vd + X(wd, u) + X(w, X(w, u)))
                else:
                    R, vd, dd, wd, w, u, d, e = v
                    out = R @ (vd + dd * e + X(wd, u) + X(w, X(w, u)) + 2 * X(w, d * e))
            elif kind == "vd_c":
                out = v[0] + X(v[1], v[3]) + X(v[2], X(v[2], v[3]))
            elif kind == "f_c":
                out = v[0] * v[1]
            else:
                out = v[0] @ v[1] + X(v[2], v[0] @ v[2])
        else:
            if kind == "f":
                out = v[0] + v[1] @ v[2]
            elif kind == "n":
                Nc, R, n1, uc, Fc, u, f1 = v
                out = Nc + R @ n1 + X(uc, Fc) + X(u, R @ f1)
            else:
                out = v[0] @ v[1]
        assert_close(out, r["result"]["value"], what=r["id"])


def test_arrows_are_drawn_where_the_lecture_puts_them(case):
    robot, q, *_, recs = case
    from app.dynamics.chain import frame_poses

    T = frame_poses(robot, q)
    for r in recs:
        i = r["index"]
        if r["anchor"] == "origin":
            assert_close(r["anchor_world"], T[i][:3, 3], rtol=0)
        else:
            assert_close(r["anchor_world"], T[i][:3, :3] @ robot.links[i - 1].u_c + T[i][:3, 3])
        if r["vector_world"] is not None and r["quantity"] != "tau":
            assert_close(r["vector_world"], T[i][:3, :3] @ np.asarray(r["result"]["value"]))


def test_prismatic_and_revolute_forms():
    robot = rpr_robot()
    q, qd, qdd = random_state(robot, 3)
    recs = explain(robot, newton_euler(robot, q, qd, qdd), q, qd, qdd)
    vd = {r["index"]: r for r in recs if r["id"] == "forward.vd"}
    assert r"\ddot d_{2}" in vd[2]["latex"] and r"2\," in vd[2]["latex"]
    assert r"\ddot d" not in vd[1]["latex"]
    assert "simplification" in vd[1]  # the revolute simplification the lecture names
    wd = {r["index"]: r for r in recs if r["id"] == "forward.omegad"}
    assert "simplification" in wd[2] and r"\ddot\theta" not in wd[2]["latex"]
    tau = {r["index"]: r for r in recs if r["id"] == "backward.tau"}
    assert r"{}^{1}\vec f_{1}^{T}" in tau[1]["latex"]  # τ_2 = ¹f_1ᵀ e_z for the prismatic joint
    n_rec = next(r for r in recs if r["id"] == "backward.n")
    assert "slide_note" in n_rec


def test_lecture_example_symbols_match_the_trace():
    robot = builtin_robot("lecture-2link")
    q, qd, qdd = np.array([0.4, -0.2]), np.array([1.5, 0.3]), np.array([-0.7, 0.2])
    trace = newton_euler(robot, q, qd, qdd)
    ex = lecture_example_symbols(robot, q, qd, qdd)
    assert_close(ex["vd_1"]["value"], trace.forward[0, 2])
    assert_close(ex["vd_c1"]["value"], trace.forward[0, 3])
    assert lecture_example_symbols(builtin_robot("panda"), np.zeros(7), np.zeros(7), np.zeros(7)) is None


def test_exports_round_trip(case):
    robot, _q, _qd, _qdd, trace, _ = case
    steps = trace.steps
    back = from_csv(to_csv(steps))
    assert [(s["pass"], s["index"]) for s in back] == [(s["pass"], s["index"]) for s in steps]
    for a, b in zip(back, steps, strict=True):
        for k, val in b["quantities"].items():
            assert_close(a["quantities"][k], val, rtol=0, what=k)
    j = json.loads(to_json(steps, trace.tau))
    assert j["steps"] == json.loads(json.dumps(steps))
    tex = to_latex(steps, robot.name)
    assert tex.count(r"\\") == 1 + sum(len(s["quantities"]) for s in steps)
    assert r"\begin{tabular}" in tex and r"\end{tabular}" in tex
