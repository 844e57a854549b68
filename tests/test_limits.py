"""One set of limits: the server's bounds (app/dynamics/limits.py) are the ones the lab offers, the
HTTP routes and the lab websocket refuse the same states with the same words, and idle sessions end."""

from __future__ import annotations

import json
import re
import time
from pathlib import Path

import pytest
from fastapi.testclient import TestClient

from app.api import create_app
from app.api.sessions import SessionManager
from app.api.settings import Settings
from app.dynamics import limits
from app.dynamics.library import builtin_robot
from app.dynamics.simulate import Simulation
from app.dynamics.validate import SimulationError

SETTINGS_JS = Path(__file__).resolve().parents[1] / "static" / "js" / "modes" / "sim" / "settings.js"


def _js_list(name: str) -> list[float]:
    m = re.search(rf"export const {name} = \[([^\]]*)\]", SETTINGS_JS.read_text())
    assert m, f"{name} not found in {SETTINGS_JS}"
    return [float(x) for x in m.group(1).split(",")]


def test_the_lab_offers_exactly_the_servers_range():
    dts, speeds = _js_list("DTS"), _js_list("SPEEDS")
    assert min(dts) == limits.DT_MIN and max(dts) == limits.DT_MAX
    assert min(speeds) == limits.SPEED_MIN and max(speeds) == limits.SPEED_MAX
    assert limits.DT_MIN <= limits.DT_DEFAULT <= limits.DT_MAX


def test_the_integrator_uses_the_same_bounds():
    robot = builtin_robot("pendulum")
    Simulation(robot, dt=limits.DT_MIN)
    Simulation(robot, dt=limits.DT_MAX)
    for dt in (limits.DT_MIN / 2, limits.DT_MAX * 1.01, float("nan"), "fast"):
        with pytest.raises(SimulationError, match="dt"):
            Simulation(robot, dt=dt)


@pytest.fixture(scope="module")
def client():
    with TestClient(create_app(Settings(viewer=False))) as c:
        yield c


@pytest.mark.parametrize(
    ("change", "message", "http"),
    [
        ({"q": [4e3, 0.0]}, "joint 1: q = 4000 rad is outside the allowed range", True),
        ({"qd": [0.0, 2e3]}, "joint 2: qd = 2000 rad/s is outside the allowed range", True),
        ({"q": [0.1]}, "q must have 2 entries", True),
        (
            {"tool_load": {"force": [0, 0, 1e9]}},
            "tool_load.force: z = 1e+09 N is outside the allowed range",
            True,
        ),
        # JSON.stringify(NaN) is null: the socket's parser says so; over HTTP pydantic refuses null first
        ({"qdd": [0.0, None]}, "joint 2: qdd is not a finite number", False),
    ],
)
def test_http_and_websocket_refuse_a_state_with_the_same_words(client, change, message, http):
    state = {"q": [0.1, 0.2], "qd": [0.0, 0.0], "qdd": [0.0, 0.0], **change}
    r = client.post("/api/robots/lecture-2link/dynamics", json=state)
    assert r.status_code == 422
    if http:
        assert message in r.json()["detail"], r.json()
    info = client.post("/api/sessions", json={"robot": "lecture-2link"}).json()
    with client.websocket_connect(info["ws"]) as ws:
        for kind in ("state", "stepper"):
            ws.send_text(json.dumps({"type": kind, "seq": 1, **state}))
            reply = json.loads(ws.receive_text())
            assert reply["type"] == "error" and message in reply["detail"], (kind, reply)


def test_session_reply_carries_the_limits(client):
    info = client.post("/api/sessions", json={"robot": "pendulum"}).json()
    assert info["limits"] == limits.as_dict()


def test_idle_sessions_end_after_the_socket_closed():
    manager = SessionManager(idle_seconds=600.0)
    robot = builtin_robot("pendulum")
    s = manager.create(robot)
    s.connections = 1  # a lab socket is open: never reaped, however long it is quiet
    assert manager.expire(now=time.monotonic() + 3600) == 0 and manager.get(s.sid) is s
    s.connections = 0
    s.touched = time.monotonic()  # the socket just closed
    assert manager.expire(now=time.monotonic() + 599) == 0
    assert manager.expire(now=time.monotonic() + 601) == 1 and manager.get(s.sid) is None


def test_the_socket_closing_starts_the_idle_clock(client):
    info = client.post("/api/sessions", json={"robot": "pendulum"}).json()
    manager = client.app.state.sessions
    s = manager.get(info["session"])
    s.touched -= 10_000  # as if created long ago
    with client.websocket_connect(info["ws"]):
        assert manager.expire(now=time.monotonic() + 1) == 0, "an open socket keeps its session"
    assert s.connections == 0 and time.monotonic() - s.touched < 5
    assert manager.get(info["session"]) is s


def test_the_socket_dispatches_on_the_mode_registry(client):
    """Every message type of app.api.modes.MODES is answered by its mode; any other type is refused
    with the list of types, and the socket stays usable."""
    from app.api.modes import MODES

    assert list(MODES) == ["state", "stepper", "sim"]
    info = client.post("/api/sessions", json={"robot": "pendulum"}).json()
    state = {"q": [0.2], "qd": [0.0], "qdd": [0.0]}
    with client.websocket_connect(info["ws"]) as ws:
        ws.send_text(json.dumps({"type": "magic", "seq": 1}))
        err = json.loads(ws.receive_text())
        ws.send_text(json.dumps({"type": "state", "seq": 2, **state}))
        dyn = json.loads(ws.receive_text())
        ws.send_text(json.dumps({"type": "stepper", "seq": 3, **state, "step": 0}))
        step = json.loads(ws.receive_text())
    assert err["type"] == "error" and "'state', 'stepper', 'sim'" in err["detail"]
    assert dyn["type"] == "dynamics" and dyn["seq"] == 2
    assert step["type"] == "stepper" and step["step"] == 0 and step["colours"]["vd"].startswith("#")
    s = client.app.state.sessions.get(info["session"])
    assert s.modes["stepper"].step == 0 and s.modes["stepper"].hides_torque_arcs
