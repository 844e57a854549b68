"""The lab's simulation mode over the websocket: configure, play, pause, energies, bad input."""

from __future__ import annotations

import itertools
import json
import time

import numpy as np
import pytest
from fastapi.testclient import TestClient

from app.api import create_app
from app.api.settings import Settings


@pytest.fixture(scope="module")
def client():
    with TestClient(create_app(Settings(viewer=False))) as c:
        yield c


def receive(ws, kind):
    while True:
        msg = json.loads(ws.receive_text())
        if msg["type"] in (kind, "error"):
            return msg


def test_pendulum_falls_and_conserves_energy(client):
    info = client.post("/api/sessions", json={"robot": "pendulum"}).json()
    with client.websocket_connect(info["ws"]) as ws:
        ws.send_text(json.dumps({"type": "sim", "seq": 1, "action": "configure", "q": [0.3], "qd": [0.0],
                                 "source": {"kind": "zero"}, "dt": 0.001, "friction_on": False}))
        first = receive(ws, "sim")
        assert first["type"] == "sim" and first["playing"] is False and first["t"] == 0
        ws.send_text(json.dumps({"type": "sim", "seq": 2, "action": "start"}))
        assert receive(ws, "sim")["playing"] is True
        frames = [receive(ws, "sim_frame") for _ in range(6)]
        ws.send_text(json.dumps({"type": "sim", "seq": 3, "action": "pause"}))
        paused = receive(ws, "sim")
    assert paused["playing"] is False
    ts = [f["t"] for f in frames]
    assert all(b > a for a, b in itertools.pairwise(ts)), "time advances"
    assert frames[-1]["q"][0] < 0.3, "the pendulum falls"
    e0 = first["energies"]["total"]
    for f in frames:
        assert abs(f["energies"]["total"] - e0) < 1e-6 * max(1.0, abs(e0))
        assert set(f["parts"]) == {"inertial", "coriolis", "gravity", "friction"}


def test_gravity_compensation_floats(client):
    info = client.post("/api/sessions", json={"robot": "planar-3r"}).json()
    with client.websocket_connect(info["ws"]) as ws:
        ws.send_text(json.dumps({"type": "sim", "seq": 1, "action": "configure", "q": [0.3, 0.2, -0.1],
                                 "qd": [0, 0, 0], "source": {"kind": "gravity"}}))
        receive(ws, "sim")
        ws.send_text(json.dumps({"type": "sim", "seq": 2, "action": "start"}))
        receive(ws, "sim")
        time.sleep(0.3)
        f = receive(ws, "sim_frame")
    assert f["t"] > 0
    assert np.allclose(f["q"], [0.3, 0.2, -0.1], atol=1e-9)


@pytest.mark.parametrize(
    ("msg", "message"),
    [
        ({"action": "configure", "dt": 1.0}, "dt = 1.0 s is outside"),
        ({"action": "configure", "speed": 100}, "speed = 100.0 is outside"),
        ({"action": "configure", "source": {"kind": "magic"}}, "unknown torque source"),
        ({"action": "configure", "q": [None]}, "not a finite number"),  # JSON.stringify(NaN) is null
        ({"action": "dance"}, "action must be"),
    ],
)
def test_bad_sim_messages(client, msg, message):
    info = client.post("/api/sessions", json={"robot": "pendulum"}).json()
    with client.websocket_connect(info["ws"]) as ws:
        ws.send_text(json.dumps({"type": "sim", "seq": 1, **msg}))
        r = receive(ws, "sim")
    assert r["type"] == "error" and message in r["detail"]
