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
        ws.send_text(
            json.dumps(
                {
                    "type": "sim",
                    "seq": 1,
                    "action": "configure",
                    "q": [0.3],
                    "qd": [0.0],
                    "source": {"kind": "zero"},
                    "dt": 0.001,
                    "friction_on": False,
                }
            )
        )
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
        ws.send_text(
            json.dumps(
                {
                    "type": "sim",
                    "seq": 1,
                    "action": "configure",
                    "q": [0.3, 0.2, -0.1],
                    "qd": [0, 0, 0],
                    "source": {"kind": "gravity"},
                }
            )
        )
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


def balance(frame):
    """e_kin + e_pot + E_R − W (J): constant along an exact solution, whatever the drives do."""
    e = frame["energies"]
    return e["kinetic"] + e["potential"] + e["friction_loss"] - e["work_in"]


def send(ws, seq, **msg):
    ws.send_text(json.dumps({"type": "sim", "seq": seq, **msg}))
    return receive(ws, "sim")


def test_update_keeps_the_clock_and_the_energies(client):
    """``update`` changes the gains, dt and method of the running simulation: t, q, q̇ and the booked
    energies go on, and the balance e_kin + e_pot + E_R − W stays where it was."""
    info = client.post("/api/sessions", json={"robot": "planar-3r"}).json()
    pd = {"kind": "pd", "params": {"q_target": [0.8, -0.6, 0.4], "kp": 20, "kd": 2}}
    with client.websocket_connect(info["ws"]) as ws:
        first = send(ws, 1, action="configure", q=[0.0, 0.0, 0.0], qd=[0.0, 0.0, 0.0], source=pd, dt=0.001)
        assert first["t"] == 0 and first["energies"]["work_in"] == 0
        assert send(ws, 2, action="start")["playing"] is True
        before = [receive(ws, "sim_frame") for _ in range(5)]
        stiff = {"kind": "pd", "params": {"q_target": [0.8, -0.6, 0.4], "kp": 80, "kd": 6}}
        upd = send(ws, 3, action="update", source=stiff, dt=0.0005, method="rk4")
        assert upd["type"] == "sim", upd
        assert upd["playing"] is True, "update leaves playing as it was"
        after = [receive(ws, "sim_frame") for _ in range(5)]
        paused = send(ws, 4, action="pause")
        # while paused: update changes nothing of the state, and does not start the run
        same = send(ws, 5, action="update", source=pd)
    last = before[-1]
    assert upd["t"] >= last["t"] > 0, "the clock goes on"
    assert upd["energies"]["work_in"] >= last["energies"]["work_in"] > 0
    assert upd["energies"]["friction_loss"] >= last["energies"]["friction_loss"] > 0
    ts = [f["t"] for f in (*before, upd, *after, paused)]
    assert all(b >= a for a, b in itertools.pairwise(ts)) and after[-1]["t"] > upd["t"]
    assert same["playing"] is False and same["t"] == paused["t"] and same["q"] == paused["q"]
    assert same["energies"]["work_in"] == paused["energies"]["work_in"]
    # the new gains act: τ_applied differs at the same state
    assert not np.allclose(same["tau_applied"], paused["tau_applied"])
    # RK4's error (∝ dt⁴) is made in the first steps, where the PD torque jumps; from then on the
    # balance holds to ~1e-9 of the work, across the update as well
    scale = max(abs(f["energies"]["work_in"]) for f in after)
    for f in (*before, upd, *after, paused, same):
        assert abs(balance(f) - balance(first)) < 1e-5 * scale, (f["t"], balance(f))
    for f in (upd, *after, paused, same):
        assert abs(balance(f) - balance(last)) < 1e-7 * scale, (f["t"], balance(f), balance(last))


def test_configure_starts_a_new_run(client):
    info = client.post("/api/sessions", json={"robot": "pendulum"}).json()
    with client.websocket_connect(info["ws"]) as ws:
        send(ws, 1, action="configure", q=[0.3], qd=[0.0])
        send(ws, 2, action="start")
        receive(ws, "sim_frame")
        f = receive(ws, "sim_frame")
        again = send(ws, 3, action="configure", q=[0.3], qd=[0.0])
    assert f["t"] > 0
    assert again["t"] == 0 and again["playing"] is False
    assert again["energies"]["friction_loss"] == 0 and again["energies"]["work_in"] == 0


@pytest.mark.parametrize(
    ("msg", "message"),
    [
        ({"dt": 0.5}, "dt = 0.5 s is outside the allowed range"),
        ({"speed": 5}, "speed = 5.0 is outside the allowed range"),
        ({"method": "leapfrog"}, "method must be"),
        ({"source": {"kind": "pd", "params": {"q_target": [0.1, 0.2]}}}, "q_target"),
        ({"overlays": {"parts": ["magic"]}}, "overlays.parts"),
    ],
)
def test_bad_updates_change_nothing(client, msg, message):
    info = client.post("/api/sessions", json={"robot": "pendulum"}).json()
    with client.websocket_connect(info["ws"]) as ws:
        first = send(ws, 1, action="configure", q=[0.3], qd=[0.0], dt=0.002)
        r = send(ws, 2, action="update", **msg)
        ok = send(ws, 3, action="update")
    assert r["type"] == "error" and message in r["detail"], r
    assert ok["type"] == "sim" and ok["q"] == first["q"] and ok["t"] == 0


def test_update_before_configure_is_an_error(client):
    info = client.post("/api/sessions", json={"robot": "pendulum"}).json()
    with client.websocket_connect(info["ws"]) as ws:
        r = send(ws, 1, action="update", dt=0.001)
    assert r["type"] == "error" and "configure" in r["detail"]
