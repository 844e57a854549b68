"""The HTTP API contract of ARCHITECTURE.md, with bad inputs, through FastAPI's TestClient."""

from __future__ import annotations

import json

import numpy as np
import pinocchio as pin
import pytest
from fastapi.testclient import TestClient

from app.api import create_app
from app.api.settings import Settings
from app.dynamics.library import builtin_robot, robot_ids
from app.dynamics.newton_euler import newton_euler

from .conftest import assert_close, random_state


@pytest.fixture(scope="module")
def client():
    with TestClient(create_app(Settings(viewer=False))) as c:
        yield c


def body(robot, seed=0, **extra):
    q, qd, qdd = random_state(robot, seed)
    return {"q": q.tolist(), "qd": qd.tolist(), "qdd": qdd.tolist(), **extra}


def test_list_robots(client):
    r = client.get("/api/robots")
    assert r.status_code == 200
    robots = r.json()
    assert [x["id"] for x in robots] == robot_ids()
    for x in robots:
        assert set(x) >= {"id", "name", "dof", "joints"}
        assert len(x["joints"]) == x["dof"]
        for j in x["joints"]:
            assert j["type"] in ("revolute", "prismatic")
            assert j["lower"] < j["upper"]


def test_get_robot_has_poses(client):
    r = client.get("/api/robots/lecture-2link")
    assert r.status_code == 200
    data = r.json()
    assert data["dof"] == 2 and "elbow" in data["poses"]
    assert data["gravity"] == [0.0, -9.81, 0.0]


@pytest.mark.parametrize("rid", robot_ids())
def test_dynamics_contract(client, rid):
    robot = builtin_robot(rid)
    b = body(robot, 3)
    r = client.post(f"/api/robots/{rid}/dynamics", json=b)
    assert r.status_code == 200, r.text
    d = r.json()
    assert set(d) >= {"tau", "inertial", "coriolis", "gravity", "friction", "mass_matrix"}
    parts = sum(np.array(d[k]) for k in ("inertial", "coriolis", "gravity", "friction", "tool"))
    assert_close(d["tau"], parts, what="τ = sum of parts")
    model = robot.pin_model
    data = model.createData()
    q, qd, qdd = (np.array(b[k]) for k in ("q", "qd", "qdd"))
    assert_close(d["tau"], pin.rnea(model, data, q, qd, qdd) + robot.friction * qd, what="τ vs pinocchio")
    M = np.array(d["mass_matrix"])
    assert M.shape == (robot.dof, robot.dof)
    assert_close(np.array(d["inertial"]), M @ qdd)


def test_gravity_friction_and_tool_load_options(client):
    robot = builtin_robot("lecture-2link")
    b = body(robot, 1, gravity=[0, 0, 0], friction=[0.5, 0.25])
    d = client.post("/api/robots/lecture-2link/dynamics", json=b).json()
    assert_close(d["gravity"], [0, 0], what="no gravity")
    assert_close(d["friction"], np.array([0.5, 0.25]) * np.array(b["qd"]), what="Rq̇")
    b = body(robot, 1, tool_load={"force": [0, -10, 0], "moment": [0, 0, 0]})
    d = client.post("/api/robots/lecture-2link/dynamics", json=b).json()
    assert np.abs(d["tool"]).max() > 1
    assert_close(
        d["tau"], sum(np.array(d[k]) for k in ("inertial", "coriolis", "gravity", "friction", "tool"))
    )


def test_lecture_robot_default_gravity_points_down_y0(client):
    # stretched along x0, at rest: the gravity torque holds both masses (y0 up, g = 9.81)
    d = client.post(
        "/api/robots/lecture-2link/dynamics", json={"q": [0, 0], "qd": [0, 0], "qdd": [0, 0]}
    ).json()
    assert_close(d["gravity"], [9.81 * (1 * 0.5 + 1 * 1.5), 9.81 * 1 * 0.5])  # m1·a1/2 + m2·(a1 + a2/2)


@pytest.mark.parametrize("rid", ["lecture-2link", "panda"])
def test_rnea_contract(client, rid):
    robot = builtin_robot(rid)
    b = body(robot, 2)
    r = client.post(f"/api/robots/{rid}/rnea", json=b)
    assert r.status_code == 200, r.text
    d = r.json()
    n = robot.dof
    fwd = [s for s in d["steps"] if s["pass"] == "forward"]
    bwd = [s for s in d["steps"] if s["pass"] == "backward"]
    assert [s["index"] for s in fwd] == list(range(1, n + 1))
    assert [s["index"] for s in bwd] == list(range(n - 1, -1, -1))
    assert set(fwd[0]["quantities"]) == {"omega", "omegad", "vd", "vd_c", "f_c", "n_c"}
    assert set(bwd[0]["quantities"]) == {"f", "n", "tau"}
    trace = newton_euler(robot, *(np.array(b[k]) for k in ("q", "qd", "qdd")))
    assert_close(d["tau"], trace.tau, rtol=0)
    assert_close([s["quantities"]["tau"] for s in bwd][::-1], trace.tau, rtol=0)
    assert_close(fwd[-1]["quantities"]["vd_c"], trace.forward[-1, 3], rtol=0)


def test_forward_dynamics_inverts_inverse_dynamics(client):
    robot = builtin_robot("panda")
    b = body(robot, 4)
    tau = client.post("/api/robots/panda/dynamics", json=b).json()["tau"]
    r = client.post("/api/robots/panda/forward-dynamics", json={"q": b["q"], "qd": b["qd"], "tau": tau})
    assert r.status_code == 200, r.text
    assert_close(r.json()["qdd"], b["qdd"], rtol=1e-8)


def test_post_dh_robot_then_use_it(client):
    table = {
        "name": "my arm",
        "gravity": [0, -9.81, 0],
        "links": [
            {"joint": "revolute", "a": 0.5, "mass": 2.0, "com": [-0.25, 0, 0]},
            {"joint": "prismatic", "a": 0.0, "alpha": 1.5707963, "mass": 1.0, "lower": 0, "upper": 0.5},
        ],
    }
    r = client.post("/api/robots", json={"dh": table})
    assert r.status_code == 201, r.text
    rid = r.json()["id"]
    assert rid.startswith("user-") and r.json()["joints"][1]["type"] == "prismatic"
    d = client.post(f"/api/robots/{rid}/dynamics", json={"q": [0.3, 0.2], "qd": [0, 0], "qdd": [0, 0]})
    assert d.status_code == 200
    assert client.get(f"/api/robots/{rid}").json()["name"] == "my arm"
    assert rid not in [x["id"] for x in client.get("/api/robots").json()]  # private to its user


def test_post_urdf_robot(client):
    from .test_models import urdf

    r = client.post("/api/robots", json={"urdf": urdf(3)})
    assert r.status_code == 201, r.text
    rid = r.json()["id"]
    d = client.post(f"/api/robots/{rid}/rnea", json={"q": [0.1] * 3, "qd": [0.2] * 3, "qdd": [0] * 3})
    assert d.status_code == 200


# --- bad input: 4xx with a message, never a 500 -------------------------------------------------

BAD_BODIES = [
    ({"q": [0.1], "qd": [0, 0], "qdd": [0, 0]}, "q must have 2 entries"),
    ({"q": [0, 0], "qd": [0, 0, 0], "qdd": [0, 0]}, "qd must have 2 entries"),
    ({"q": [0, 0], "qd": [0, 0]}, "qdd: Field required"),
    ({"q": [0, 9e3], "qd": [0, 0], "qdd": [0, 0]}, "joint 2: q = 9000 rad is outside the allowed range"),
    ({"q": [0, 0], "qd": [1e9, 0], "qdd": [0, 0]}, "joint 1: qd = 1e+09 rad/s"),
    ({"q": [0, 0], "qd": [0, 0], "qdd": [0, 0], "gravity": [0, 0]}, "gravity"),
    ({"q": [0, 0], "qd": [0, 0], "qdd": [0, 0], "friction": [-1, 0]}, "joint 1: friction = -1"),
    ({"q": [0, 0], "qd": [0, 0], "qdd": [0, 0], "tool_load": {"force": [1, 2]}}, "tool_load.force"),
    ({"q": ["a", 0], "qd": [0, 0], "qdd": [0, 0]}, "q.0"),
    ({"q": [0, 0], "qd": [0, 0], "qdd": [0, 0], "extra": 1}, "extra"),
]


@pytest.mark.parametrize(("b", "message"), BAD_BODIES)
def test_bad_state_gives_422_with_message(client, b, message):
    r = client.post("/api/robots/lecture-2link/dynamics", json=b)
    assert r.status_code == 422
    assert message in r.json()["detail"]


# --- states beyond the joint limits: computed, with warnings (issue 10, item 9) -------------------

#: Corke's nominal Puma pose as he writes it: q3 = +π lies beyond the joint's +45°
QN = [0.0, np.pi / 4, np.pi, 0.0, np.pi / 4, 0.0]
QN_WARNING = "joint 3: q = 3.1416 rad is outside the joint's range [-3.927, 0.7854] rad"


def test_corke_qn_is_computed_with_a_warning(client):
    """/dynamics, /rnea and /forward-dynamics answer at qn, say which joint is out, and the numbers
    are those of the same configuration inside the limits (q3 = −π)."""
    puma = builtin_robot("puma560")
    state = {"q": QN, "qd": [1.0] * 6, "qdd": [1.0] * 6}
    inside = {**state, "q": [0.0, np.pi / 4, -np.pi, 0.0, np.pi / 4, 0.0]}
    d = client.post("/api/robots/puma560/dynamics", json=state)
    assert d.status_code == 200, d.text
    assert d.json()["warnings"] == [QN_WARNING]
    ref = client.post("/api/robots/puma560/dynamics", json=inside).json()
    assert "warnings" not in ref, "no warnings field for a state inside the limits"
    assert_close(d.json()["tau"], ref["tau"], rtol=1e-9, what="τ(qn) = τ(q3 = −π)")
    r = client.post("/api/robots/puma560/rnea", json=state)
    assert r.status_code == 200 and r.json()["warnings"] == [QN_WARNING]
    assert_close(r.json()["tau"], newton_euler(puma, np.array(QN), np.ones(6), np.ones(6)).tau, rtol=1e-12)
    f = client.post(
        "/api/robots/puma560/forward-dynamics", json={"q": QN, "qd": [0] * 6, "tau": d.json()["tau"]}
    )
    assert f.status_code == 200 and f.json()["warnings"] == [QN_WARNING]


def test_every_joint_out_of_range_is_named(client):
    d = client.post(
        "/api/robots/lecture-2link/dynamics", json={"q": [7.0, -9.0], "qd": [0, 0], "qdd": [0, 0]}
    )
    assert d.status_code == 200, d.text
    w = d.json()["warnings"]
    assert len(w) == 2 and w[0].startswith("joint 1: q = 7 rad") and w[1].startswith("joint 2: q = -9 rad")
    assert np.all(np.isfinite(d.json()["tau"]))


def test_prismatic_joint_out_of_range_speaks_metres(client):
    scara = builtin_robot("scara")
    k = int(np.flatnonzero(scara.is_prismatic)[0])
    q = [0.0] * scara.dof
    q[k] = scara.upper[k] + 0.5
    d = client.post(
        "/api/robots/scara/dynamics", json={"q": q, "qd": [0] * scara.dof, "qdd": [0] * scara.dof}
    )
    assert d.status_code == 200, d.text
    (w,) = d.json()["warnings"]
    assert w.startswith(f"joint {k + 1}: q = ") and w.endswith(" m"), w


@pytest.mark.parametrize(
    ("change", "message"),
    [
        ({"q": [1e3 + 1, 0]}, "joint 1: q = 1001 rad is outside the allowed range [-1000, 1000] rad"),
        ({"q": [0, -1e9]}, "joint 2: q = -1e+09 rad"),
        ({"qdd": [0, 1e6]}, "joint 2: qdd = 1e+06 rad/s²"),
        ({"q": [0, 0, 0]}, "q must have 2 entries"),
    ],
)
def test_absurd_states_are_still_refused(client, change, message):
    state = {"q": [0.1, 0.2], "qd": [0.0, 0.0], "qdd": [0.0, 0.0], **change}
    for path in ("dynamics", "rnea"):
        r = client.post(f"/api/robots/lecture-2link/{path}", json=state)
        assert r.status_code == 422 and message in r.json()["detail"], r.json()


def test_lab_socket_dynamics_carry_the_warnings(client):
    info = client.post("/api/sessions", json={"robot": "puma560"}).json()
    assert info["limits"]["max_q"] == 1e3
    with client.websocket_connect(info["ws"]) as ws:
        msg = {"type": "state", "seq": 1, "q": QN, "qd": [0] * 6, "qdd": [0] * 6}
        ws.send_text(json.dumps(msg))
        reply = json.loads(ws.receive_text())
        assert reply["type"] == "dynamics" and reply["warnings"] == [QN_WARNING], reply
        ws.send_text(json.dumps({**msg, "seq": 2, "q": [0.0] * 6}))
        reply = json.loads(ws.receive_text())
        assert reply["type"] == "dynamics" and "warnings" not in reply


@pytest.mark.parametrize("literal", ["NaN", "Infinity", "-Infinity"])
def test_nan_and_inf_are_rejected(client, literal):
    text = f'{{"q": [0, {literal}], "qd": [0, 0], "qdd": [0, 0]}}'
    r = client.post(
        "/api/robots/lecture-2link/dynamics", content=text, headers={"content-type": "application/json"}
    )
    assert r.status_code == 422
    assert "not a finite number" in r.json()["detail"]


def test_unknown_robot_is_404(client):
    for path in ("/api/robots/nope", "/api/robots/nope/dynamics", "/api/robots/nope/rnea"):
        r = client.post(path, json={"q": [], "qd": [], "qdd": []}) if "/" in path[12:] else client.get(path)
        assert r.status_code == 404
        assert "unknown robot 'nope'" in r.json()["detail"]
    assert client.get("/api/robots/..%2Fetc").status_code in (404, 422)


def test_oversized_body_is_413(client):
    r = client.post(
        "/api/robots",
        content=b'{"urdf": "' + b"x" * 5_000_000 + b'"}',
        headers={"content-type": "application/json"},
    )
    assert r.status_code == 413
    assert "larger than" in r.json()["detail"]


def test_malformed_json_is_422(client):
    r = client.post(
        "/api/robots/lecture-2link/dynamics",
        content="{not json",
        headers={"content-type": "application/json"},
    )
    assert r.status_code == 422


@pytest.mark.parametrize(
    ("payload", "message"),
    [
        ({"urdf": "<robot"}, "not well-formed"),
        ({"dh": {"links": [{"joint": "revolute", "mass": -1}]}}, "mass must not be negative"),
        ({}, "exactly one of"),
        ({"urdf": "<robot/>", "dh": {}}, "exactly one of"),
    ],
)
def test_bad_robot_definitions_are_422(client, payload, message):
    r = client.post("/api/robots", json=payload)
    assert r.status_code == 422
    assert message in r.json()["detail"]


def test_hostile_urdf_over_http(client):
    from .test_models import BILLION_LAUGHS, EXTERNAL, urdf

    for xml in (BILLION_LAUGHS, EXTERNAL, urdf(400)):
        r = client.post("/api/robots", json={"urdf": xml})
        assert r.status_code == 422, r.text
    r = client.post(
        "/api/robots",
        json={
            "urdf": urdf(
                2,
                visual='<visual><geometry><mesh filename="package://example-robot-data/../../../../etc/passwd"/>'
                "</geometry></visual>",
            )
        },
    )
    # a mesh outside the app's robot folders is never read: the robot loads without it, and says so
    assert r.status_code == 201 and "do not resolve" in r.json()["warnings"][0]
    # the server keeps serving everyone else
    assert client.get("/api/robots").status_code == 200


def test_openapi_docs(client):
    assert client.get("/docs").status_code == 200
    spec = client.get("/openapi.json").json()
    for path in (
        "/api/robots",
        "/api/robots/{robot_id}",
        "/api/robots/{robot_id}/dynamics",
        "/api/robots/{robot_id}/rnea",
        "/api/robots/{robot_id}/forward-dynamics",
    ):
        assert path in spec["paths"]


# --- sessions and the lab websocket ------------------------------------------------------------


def test_session_websocket_matches_dynamics_endpoint(client):
    s = client.post("/api/sessions", json={"robot": "panda"})
    assert s.status_code == 201
    info = s.json()
    robot = builtin_robot("panda")
    b = body(robot, 5)
    with client.websocket_connect(info["ws"]) as ws:
        ws.send_text(json.dumps({"type": "state", "seq": 1, **b, "gravity_on": True, "friction_on": True}))
        reply = json.loads(ws.receive_text())
        assert reply["type"] == "dynamics" and reply["seq"] == 1
        ref = client.post("/api/robots/panda/dynamics", json=b).json()
        for k in ("tau", "inertial", "coriolis", "gravity", "friction", "mass_matrix"):
            assert_close(reply[k], ref[k], rtol=0, what=k)
        ws.send_text(json.dumps({"type": "state", "seq": 2, **b, "q": [9999] * 7}))
        err = json.loads(ws.receive_text())
        assert err["type"] == "error" and err["seq"] == 2 and "outside the allowed range" in err["detail"]
        ws.send_text("not json")
        assert json.loads(ws.receive_text())["type"] == "error"
        ws.send_text(json.dumps({"type": "state", "seq": 3, **b, "gravity_on": False}))
        reply = json.loads(ws.receive_text())
        assert_close(reply["gravity"], np.zeros(7), rtol=0)


def test_sessions_are_independent(client):
    a = client.post("/api/sessions", json={"robot": "lecture-2link"}).json()
    b = client.post("/api/sessions", json={"robot": "lecture-2link"}).json()
    assert a["session"] != b["session"]
    with client.websocket_connect(a["ws"]) as wa, client.websocket_connect(b["ws"]) as wb:
        wa.send_text(json.dumps({"type": "state", "seq": 1, "q": [0.5, 0.5], "qd": [0, 0], "qdd": [0, 0]}))
        wb.send_text(json.dumps({"type": "state", "seq": 1, "q": [-1, 1], "qd": [0, 0], "qdd": [0, 0]}))
        ra, rb = json.loads(wa.receive_text()), json.loads(wb.receive_text())
    assert ra["tau"] != rb["tau"]


def test_unknown_session(client):
    assert client.post("/api/sessions", json={"robot": "nope"}).status_code == 404
    assert client.delete("/api/sessions/nope").status_code == 404


def test_rnea_equations_and_summary(client):
    b = {"q": [0.3, 0.5], "qd": [1.0, -0.5], "qdd": [0.2, 0.1]}
    d = client.post("/api/robots/lecture-2link/rnea?detail=equations", json=b).json()
    assert len(d["equations"]) == 2 * 6 + 2 * 3
    assert d["summary"]["max_abs_difference"] < 1e-12
    assert_close(d["summary"]["tau_pinocchio"], d["tau"])
    assert "vd_1" in d["lecture_example"]
    assert "equations" not in client.post("/api/robots/lecture-2link/rnea", json=b).json()


@pytest.mark.parametrize("fmt", ["csv", "json", "latex"])
def test_rnea_export(client, fmt):
    b = {"q": [0.3, 0.5], "qd": [1.0, -0.5], "qdd": [0.2, 0.1]}
    r = client.post(f"/api/robots/lecture-2link/rnea/export?format={fmt}", json=b)
    assert r.status_code == 200
    assert "attachment" in r.headers["content-disposition"]
    assert len(r.text) > 200
    assert client.post("/api/robots/lecture-2link/rnea/export?format=xml", json=b).status_code == 422


def test_lagrange_endpoint_equals_dynamics(client):
    b = {"q": [0.3, -0.4, 0.8], "qd": [0.5, 1.0, -0.2], "qdd": [0.1, 0.2, 0.3]}
    r = client.post("/api/robots/planar-3r/lagrange", json=b)
    assert r.status_code == 200, r.text
    d = r.json()
    ref = client.post("/api/robots/planar-3r/dynamics", json=b).json()
    assert_close(d["tau"], np.array(ref["tau"]) - np.array(ref["friction"]), rtol=1e-9)
    assert_close(d["mass_matrix"], ref["mass_matrix"])
    assert set(d["latex"]) >= {"e_kin", "e_pot", "M", "n", "g", "tau"}


def test_lagrange_refuses_large_robots(client):
    r = client.post("/api/robots/panda/lagrange", json={"q": [0] * 7, "qd": [0] * 7, "qdd": [0] * 7})
    assert r.status_code == 422 and r.json()["detail"]
    r = client.post(
        "/api/robots/lecture-2link/lagrange",
        json={"q": [0, 0], "qd": [0, 0], "qdd": [0, 0], "gravity": [0, 0, 0]},
    )
    assert r.status_code == 422


def test_opcounts_endpoint(client):
    r = client.get("/api/opcounts?n_max=6")
    assert r.status_code == 200
    rows = r.json()
    assert [x["n"] for x in rows] == list(range(1, 7))
    for x in rows:
        n = x["n"]
        assert x["lecture"]["newton_euler"] == {"mul": 126 * n - 99, "add": 106 * n - 92}
        assert x["lecture"]["lagrange"]["mul"] == 32 * n**4 + 86 * n**3 + 171 * n**2 + 53 * n - 128
        assert x["newton_euler"]["mul"] > 0 and x["lagrange"]["mul"] > 0
    assert rows[-1]["lagrange"]["mul"] / rows[-1]["newton_euler"]["mul"] > 10
    assert client.get("/api/opcounts?n_max=99").status_code == 422
