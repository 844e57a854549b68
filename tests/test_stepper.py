"""The Newton–Euler stepper: the lab websocket's ``stepper`` messages and the 3D arrows they draw."""

from __future__ import annotations

import json

import numpy as np
import pytest
import viser
from fastapi.testclient import TestClient

from app.api import create_app
from app.api.settings import Settings
from app.dynamics.library import builtin_robot
from app.dynamics.newton_euler import newton_euler
from app.explain.equations import explain
from app.notation import QUANTITIES
from app.viewer.scene import RobotScene
from app.viewer.stepper_view import draw_step, label_text

from .conftest import assert_close

STATE = {"q": [0.4, 0.9], "qd": [1.0, -0.5], "qdd": [0.3, 0.2]}


@pytest.fixture(scope="module")
def client():
    with TestClient(create_app(Settings(viewer=False))) as c:
        yield c


def test_stepper_messages(client):
    info = client.post("/api/sessions", json={"robot": "lecture-2link"}).json()
    with client.websocket_connect(info["ws"]) as ws:
        ws.send_text(json.dumps({"type": "stepper", "seq": 1, **STATE, "step": 0}))
        r = json.loads(ws.receive_text())
        assert r["type"] == "stepper" and r["count"] == 18 and len(r["equations"]) == 18
        assert r["summary"]["max_abs_difference"] < 1e-12
        assert r["lecture_example"]["vd_1"]["latex"]
        ws.send_text(json.dumps({"type": "stepper", "seq": 2, **STATE, "step": 5}))
        r2 = json.loads(ws.receive_text())
        assert r2["step"] == 5 and "equations" not in r2  # same state: the list is not resent
        ws.send_text(json.dumps({"type": "stepper", "seq": 3, **STATE, "q": [0.1, 0.9], "step": 5}))
        r3 = json.loads(ws.receive_text())
        assert r3["equations"][2]["result"]["value"] != r["equations"][2]["result"]["value"]
        ws.send_text(json.dumps({"type": "stepper", "seq": 4, **STATE, "step": 99}))
        err = json.loads(ws.receive_text())
        assert err["type"] == "error" and "step must be an integer in [0, 17]" in err["detail"]


@pytest.fixture(scope="module")
def server():
    srv = viser.ViserServer(host="127.0.0.1", port=0, verbose=False)
    yield srv
    srv.stop()


@pytest.mark.parametrize("rid", ["lecture-2link", "stanford-arm", "panda"])
def test_draw_step_puts_the_arrow_at_the_anchor_along_the_vector(server, rid):
    robot = builtin_robot(rid)
    rng = np.random.default_rng(1)
    q = rng.uniform(robot.lower, robot.upper)
    qd, qdd = rng.normal(size=robot.dof), rng.normal(size=robot.dof)
    eqs = explain(robot, newton_euler(robot, q, qd, qdd), q, qd, qdd)
    scene = RobotScene(server.scene, robot, root=f"/test-{rid}")
    try:
        for step in (2, 3, len(eqs) - 2):
            drawn = draw_step(scene, robot, eqs, step)
            snap = scene.snapshot()
            cur = snap["trace"][f"step-{step}"]
            eq = eqs[step]
            assert_close(cur["origin"], eq["anchor_world"], what="anchor")
            v, w = np.asarray(cur["vector"]), np.asarray(eq["vector_world"])
            if np.linalg.norm(w) > 1e-9:
                assert v @ w / (np.linalg.norm(v) * np.linalg.norm(w)) > 1 - 1e-9, "same direction"
            assert cur["colour"] == QUANTITIES[eq["quantity"]].colour
            assert cur["label"] == label_text(eq)
            # earlier results of the same pass are kept, faint; nothing of the other pass
            earlier = [k for k, e in enumerate(eqs) if e["pass"] == eq["pass"] and k < step]
            assert {f"step-{k}" for k in earlier} | {f"step-{step}"} == set(drawn)
            for k in earlier:
                assert snap["trace"][f"step-{k}"]["colour"] != QUANTITIES[eqs[k]["quantity"]].colour
            link = eq["index"] if eq["pass"] == "forward" else eq["index"] + 1
            assert snap["highlight"] is None or snap["highlight"]["link"] == link
    finally:
        scene.remove()
