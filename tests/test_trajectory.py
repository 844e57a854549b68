"""The inverse problem over a motion: cubic/quintic/sine samples, τ(t) against pinocchio, the route."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest
from fastapi.testclient import TestClient

from app.api import create_app
from app.api.settings import Settings
from app.dynamics import trajectory as traj
from app.dynamics.library import builtin_robot
from app.dynamics.validate import StateError

Q0 = np.array([0.2, -0.5])
Q1 = np.array([1.1, 0.7])


@pytest.fixture(scope="module")
def client():
    with TestClient(create_app(Settings(viewer=False))) as c:
        yield c


@pytest.mark.parametrize("kind", ["cubic", "quintic"])
def test_point_to_point_boundary_conditions_exactly(kind):
    tr = traj.point_to_point(Q0, Q1, 1.6, 17, kind)
    assert np.array_equal(tr.q[0], Q0) and np.array_equal(tr.q[-1], Q1)
    assert np.array_equal(tr.qd[0], [0, 0]) and np.array_equal(tr.qd[-1], [0, 0])
    assert tr.t[0] == 0.0 and tr.t[-1] == 1.6 and len(tr.t) == 17
    if kind == "quintic":
        assert np.array_equal(tr.qdd[0], [0, 0]) and np.array_equal(tr.qdd[-1], [0, 0])
    else:  # a cubic starts and stops with a jump in acceleration: ±6Δq/T²
        assert np.allclose(tr.qdd[0], 6 * (Q1 - Q0) / 1.6**2)
        assert np.allclose(tr.qdd[-1], -6 * (Q1 - Q0) / 1.6**2)
    # halfway: half the way, at the largest speed (cubic 1.5Δq/T, quintic 1.875Δq/T)
    assert np.allclose(tr.q[8], (Q0 + Q1) / 2)
    assert np.allclose(tr.qd[8], {"cubic": 1.5, "quintic": 1.875}[kind] * (Q1 - Q0) / 1.6)


@pytest.mark.parametrize("kind", ["cubic", "quintic", "sine"])
def test_derivatives_against_finite_differences(kind):
    N, T = 2000, 2.0
    if kind == "sine":
        tr = traj.sine(Q0, [0.3, 0.1], [0.8, 1.5], [0.2, -1.0], T, N)
    else:
        tr = traj.point_to_point(Q0, Q1, T, N, kind)
    h = T / (N - 1)
    qd_fd = (tr.q[2:] - tr.q[:-2]) / (2 * h)
    qdd_fd = (tr.qd[2:] - tr.qd[:-2]) / (2 * h)
    # central differences err by h²/6·|third derivative| (< 2e-5 for q̇, < 2e-4 for q̈ here)
    assert np.max(np.abs(qd_fd - tr.qd[1:-1])) < 5e-5
    assert np.max(np.abs(qdd_fd - tr.qdd[1:-1])) < 5e-4
    assert np.max(np.abs(tr.qdd)) > 0.5  # not trivially zero


def test_sine_is_the_formula():
    tr = traj.sine(Q0, [0.3, 0.1], [0.8, 1.5], [0.2, -1.0], 1.0, 5)
    t = 0.75
    assert np.allclose(
        tr.q[3], Q0 + np.array([0.3, 0.1]) * np.sin(2 * np.pi * np.array([0.8, 1.5]) * t + [0.2, -1.0])
    )


@pytest.mark.parametrize("rid", ["lecture-2link", "panda"])
def test_tau_is_rnea_plus_friction_at_every_sample(rid):
    robot = builtin_robot(rid)
    n = robot.dof
    q0 = 0.5 * (robot.lower + robot.upper)
    q1 = q0 + 0.3
    tr = traj.point_to_point(q0, q1, 0.8, 25, "quintic")
    prof = traj.inverse_dynamics(robot, tr)
    model = pin.Model(robot.pin_model)
    data = model.createData()
    for k in range(25):
        ref = pin.rnea(model, data, tr.q[k], tr.qd[k], tr.qdd[k]) + robot.friction * tr.qd[k]
        assert np.allclose(prof.tau[k], ref, atol=1e-9, rtol=1e-9), k
        parts = sum(prof.parts[p][k] for p in traj.PARTS)
        assert np.allclose(parts, prof.tau[k], atol=1e-9)
    assert prof.tau.shape == (25, n)


def test_peak_detection():
    robot = builtin_robot("lecture-2link")
    tr = traj.point_to_point(Q0, Q1, 0.5, 101, "cubic")
    prof = traj.inverse_dynamics(robot, tr)
    pk = traj.peaks(robot, prof)
    for i, p in enumerate(pk):
        k = int(np.argmax(np.abs(prof.tau[:, i])))
        assert p["joint"] == i + 1 and p["tau"] == prof.tau[k, i] and p["t"] == tr.t[k]
        assert p["limit"] == robot.joints[i].effort
        assert p["over"] == (abs(p["tau"]) > p["limit"])
        assert p["parts"]["inertial"] == np.abs(prof.parts["inertial"][:, i]).max()
    # halving T: the inertial part (M q̈, q̈ ∝ 1/T²) grows by 4 exactly, Coriolis (∝ q̇² ∝ 1/T²) by 4
    fast = traj.peaks(robot, traj.inverse_dynamics(robot, traj.point_to_point(Q0, Q1, 0.25, 101, "cubic")))
    for a, b in zip(pk, fast, strict=True):
        assert b["parts"]["inertial"] / a["parts"]["inertial"] == pytest.approx(4, rel=0.02)


def test_route_matches_the_core(client):
    body = {"kind": "quintic", "q0": Q0.tolist(), "q1": Q1.tolist(), "duration": 1.2, "samples": 61}
    r = client.post("/api/robots/lecture-2link/trajectory", json=body)
    assert r.status_code == 200, r.text
    d = r.json()
    robot = builtin_robot("lecture-2link")
    prof = traj.inverse_dynamics(robot, traj.point_to_point(Q0, Q1, 1.2, 61, "quintic"))
    assert len(d["t"]) == 61 and len(d["tau"]) == 2 and len(d["tau"][0]) == 61
    assert np.allclose(np.array(d["tau"]).T, prof.tau)
    assert np.allclose(np.array(d["gravity"]).T, prof.parts["gravity"])
    assert [p["tau"] for p in d["peaks"]] == [p["tau"] for p in traj.peaks(robot, prof)]
    s = client.post(
        "/api/robots/lecture-2link/trajectory",
        json={"kind": "sine", "q0": [0, 0], "amplitude": [0.5, 0.2], "frequency": [1, 2], "duration": 1},
    )
    assert s.status_code == 200 and s.json()["kind"] == "sine" and len(s.json()["t"]) == 201
    off = client.post("/api/robots/lecture-2link/trajectory", json={**body, "gravity": [0, 0, 0]}).json()
    assert np.abs(off["gravity"]).max() == 0


@pytest.mark.parametrize(
    "patch, words",
    [
        ({"duration": 0}, "duration"),
        ({"duration": 61}, "duration"),
        ({"duration": -1}, "duration"),
        ({"samples": 2001}, "samples"),
        ({"samples": 1}, "samples"),
        ({"q1": [1.0]}, "q1"),
        ({"q0": [1e9, 0]}, "joint 1"),
        ({"q1": None}, "q1"),
        ({"kind": "spline"}, "kind"),
        ({"amplitude": [1, 1]}, "amplitude"),
        ({"friction": [-1, 0]}, "friction"),
        ({"duration": 1e-4, "q1": [900, 900]}, "duration"),
    ],
)
def test_bad_input_is_422(client, patch, words):
    body = {"kind": "cubic", "q0": [0, 0], "q1": [1, 1], "duration": 1.0, **patch}
    r = client.post("/api/robots/lecture-2link/trajectory", json=body)
    assert r.status_code == 422, r.text
    assert words in r.json()["detail"]


@pytest.mark.parametrize(
    "patch, words",
    [
        ({"frequency": [1]}, "frequency"),
        ({"frequency": [-1, 0]}, "frequency"),
        ({"frequency": [51, 0]}, "frequency"),
        ({"amplitude": None}, "amplitude"),
        ({"q1": [0, 0]}, "q1"),
        ({"amplitude": [float("nan"), 0]}, ""),
    ],
)
def test_bad_sine_is_422(client, patch, words):
    body = {"kind": "sine", "q0": [0, 0], "amplitude": [1, 1], "frequency": [1, 1], "duration": 1.0, **patch}
    r = client.post(
        "/api/robots/lecture-2link/trajectory",
        content=__import__("json").dumps(body),
        headers={"content-type": "application/json"},
    )
    assert r.status_code == 422, r.text
    assert words in r.json()["detail"]


def test_core_refuses_bad_timing():
    with pytest.raises(StateError, match="samples"):
        traj.point_to_point(Q0, Q1, 1.0, 2.5)
    with pytest.raises(StateError, match="duration"):
        traj.point_to_point(Q0, Q1, float("inf"), 10)


def _exercise(eid: str, seed: str):
    from app.lessons import content, exercises

    return exercises.make_instance(content.get_lesson("dynamic-model").exercise(eid), seed)


def _check(inst, values: dict, lang="en"):
    from app.lessons import exercises

    answer = {k: {"value": repr(float(v)), "unit": ""} for k, v in values.items()}
    return exercises.check(inst, answer, attempts=1, give_up=False, lang=lang)


@pytest.mark.parametrize("seed", ["1", "matr-42", "x"])
def test_half_time_exercise_factors_and_mistakes(seed):
    inst = _exercise("trajectory-half-time", seed)
    ref = {f.key: float(f.reference) for f in inst.fields}
    # same path, T/2: M q̈ and n grow by 4 (θ̈ ∝ 1/T², θ̇² ∝ 1/T²), g stays
    assert ref == pytest.approx({"inertial": 4.0, "coriolis": 4.0, "gravity": 1.0}, rel=1e-9)
    assert _check(inst, {"inertial": 4, "coriolis": 4, "gravity": 1})["correct"]
    r = _check(inst, {"inertial": 2, "coriolis": 4, "gravity": 1})
    assert not r["correct"] and "1/T²" in r["fields"]["inertial"]["message"]
    r = _check(inst, {"inertial": 4, "coriolis": 4, "gravity": 4}, lang="de")
    assert not r["correct"] and "Stellung" in r["fields"]["gravity"]["message"]
    assert "mode=traj" in inst.solution_link and "from=sliders" in inst.solution_link


def test_peak_exercise_is_the_lab_link_s_peak(client):
    inst = _exercise("trajectory-peak", "4711")
    link = inst.solution_link
    from urllib.parse import parse_qs, urlsplit

    qs = {k: v[0] for k, v in parse_qs(urlsplit(link).query).items()}
    assert qs["mode"] == "traj" and qs["move"] == "quintic" and qs["from"] == "sliders"
    robot = builtin_robot("lecture-2link")
    body = {
        "kind": "quintic",
        "q0": [float(x) for x in qs["q"].split(",")],
        "q1": robot.poses[qs["to"]].tolist(),
        "duration": float(qs["dur"]),
        "samples": int(qs["n"]),
    }
    peaks = client.post("/api/robots/lecture-2link/trajectory", json=body).json()["peaks"]
    # the link writes q with fewer digits: the same peak to ~1e-7
    assert float(inst.fields[0].reference) == pytest.approx(abs(peaks[0]["tau"]), rel=1e-6)
    gravity_only = peaks[0]["parts"]["gravity"]
    r = _check(inst, {"answer": gravity_only}, lang="en")
    assert not r["correct"] and "gravity torque alone" in r["fields"]["answer"]["message"]
