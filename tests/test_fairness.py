"""Fairness between students (issue 12, findings 1, 2, 3, 5, 7, 8): one tab must not stall or take over
the others. Each test names its finding; none of them is a timed benchmark (those are in bench/)."""

from __future__ import annotations

import asyncio
import json
import logging
import os
import socket
import threading
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import numpy as np
import pytest
import uvicorn
import websockets
from fastapi.testclient import TestClient
from starlette.websockets import WebSocketDisconnect

from app.api import create_app, routes_methods
from app.api.sessions import Session, SessionManager
from app.api.settings import Settings
from app.cli import WS_MAX_BYTES, uvicorn_options
from app.dynamics import limits
from app.dynamics.library import builtin_robot
from app.dynamics.urdf import example_robot_data_share, robot_from_urdf

SHARE = example_robot_data_share()


@pytest.fixture(scope="module")
def client():
    with TestClient(create_app(Settings(viewer=False))) as c:
        yield c


def receive(ws, *kinds):
    while True:
        msg = json.loads(ws.receive_text())
        if msg["type"] in (*kinds, "error"):
            return msg


# --- finding 2: one tab stalls everyone -----------------------------------------------------------------


@pytest.mark.parametrize(("field", "value"), [("dt", 1e-5), ("speed", 4)])
def test_the_attack_settings_are_refused(client, field, value):
    info = client.post("/api/sessions", json={"robot": "panda"}).json()
    with client.websocket_connect(info["ws"]) as ws:
        ws.send_text(json.dumps({"type": "sim", "seq": 1, "action": "configure", field: value}))
        reply = receive(ws, "sim")
        assert (
            reply["type"] == "error"
            and field in reply["detail"]
            and "outside the allowed range" in reply["detail"]
        )
        ws.send_text(json.dumps({"type": "sim", "seq": 2, "action": "configure"}))
        assert receive(ws, "sim")["type"] == "sim"
        ws.send_text(json.dumps({"type": "sim", "seq": 3, "action": "update", field: value}))
        assert receive(ws, "sim")["type"] == "error"


def test_a_simulation_frame_is_cpu_capped():
    """Panda at the UI's own worst setting (dt 0.5 ms, 2×) over a stalled 0.1 s frame is 400 RK4
    steps (≈ 20 ms of CPU): the frame stops at the budget instead and the run falls behind."""
    session = Session("s", builtin_robot("panda"))
    sim = session.modes["sim"]
    sim.handle({"type": "sim", "action": "configure", "dt": limits.DT_MIN, "speed": limits.SPEED_MAX})
    sim.handle({"type": "sim", "action": "start"})
    sim.tick(0.01)  # warm-up
    t0 = time.thread_time()
    frame = sim.tick(limits.MAX_FRAME_SECONDS)
    spent = time.thread_time() - t0
    assert frame["type"] == "sim_frame"
    assert spent < limits.MAX_FRAME_CPU_SECONDS + 0.006, f"{spent * 1e3:.1f} ms of CPU in one frame"


def test_simulation_work_runs_off_the_event_loop(client, monkeypatch):
    """The state mode (≈ 20 µs) is answered on the event loop; the simulation's commands and frames run
    in the bounded worker threads."""
    from app.api.modes import LiveLab, SimMode

    threads: dict[str, set] = {"state": set(), "sim": set(), "tick": set()}
    for cls, key in ((LiveLab, "state"), (SimMode, "sim")):
        orig = cls.handle

        def spy(self, msg, _orig=orig, _key=key):
            threads[_key].add(threading.get_ident())
            return _orig(self, msg)

        monkeypatch.setattr(cls, "handle", spy)
    orig_tick = SimMode.tick

    def tick_spy(self, wall):
        threads["tick"].add(threading.get_ident())
        return orig_tick(self, wall)

    monkeypatch.setattr(SimMode, "tick", tick_spy)
    info = client.post("/api/sessions", json={"robot": "pendulum"}).json()
    with client.websocket_connect(info["ws"]) as ws:
        ws.send_text(json.dumps({"type": "state", "seq": 1, "q": [0.1], "qd": [0], "qdd": [0]}))
        receive(ws, "dynamics")
        ws.send_text(json.dumps({"type": "sim", "seq": 2, "action": "start"}))
        receive(ws, "sim")
        receive(ws, "sim_frame")
        ws.send_text(json.dumps({"type": "sim", "seq": 3, "action": "stop"}))
        receive(ws, "sim")
    assert threads["state"] and threads["sim"] and threads["tick"]
    loop_thread = next(iter(threads["state"]))
    assert loop_thread not in threads["sim"] | threads["tick"]


# --- finding 3: sessions per client, reclaimed on a timer -----------------------------------------------


def test_sessions_per_client_address_are_bounded():
    app = create_app(Settings(viewer=False, max_sessions_per_client=5))
    with (
        TestClient(app, client=("10.0.0.1", 5000)) as attacker,
        TestClient(app, client=("10.0.0.2", 5000)) as b,
    ):
        codes = [attacker.post("/api/sessions", json={"robot": "pendulum"}).status_code for _ in range(8)]
        assert codes == [201] * 5 + [429] * 3
        r = attacker.post("/api/sessions", json={"robot": "pendulum"})
        assert "at most 5" in r.json()["detail"]
        assert b.post("/api/sessions", json={"robot": "pendulum"}).status_code == 201, "others still get in"


def test_idle_sessions_are_reclaimed_by_the_timer(monkeypatch):
    monkeypatch.setattr(SessionManager, "REAP_SECONDS", 0.05)
    app = create_app(Settings(viewer=False))
    with TestClient(app) as c:
        app.state.sessions.idle_seconds = 0.1
        info = c.post("/api/sessions", json={"robot": "pendulum"}).json()
        with c.websocket_connect(info["ws"]):
            time.sleep(0.3)
            assert app.state.sessions.get(info["session"]) is not None, "an open socket keeps it"
        for _ in range(100):  # reclaimed without another create
            if app.state.sessions.get(info["session"]) is None:
                break
            time.sleep(0.02)
        assert app.state.sessions.get(info["session"]) is None


def test_a_closed_socket_frees_its_session_within_minutes():
    assert SessionManager().idle_seconds <= 120 and SessionManager.REAP_SECONDS <= 15


# --- finding 8: a session belongs to its tab ------------------------------------------------------------


def test_a_session_id_alone_opens_nothing(client):
    info = client.post("/api/sessions", json={"robot": "pendulum"}).json()
    sid, token = info["session"], info["token"]
    assert info["ws"] == f"/api/sessions/{sid}/ws?token={token}"
    for path in (f"/api/sessions/{sid}/ws", f"/api/sessions/{sid}/ws?token=wrong"):
        with pytest.raises(WebSocketDisconnect) as err:
            with client.websocket_connect(path) as ws:
                ws.receive_text()
        assert err.value.code == 4403
    assert client.delete(f"/api/sessions/{sid}").status_code == 403
    assert client.delete(f"/api/sessions/{sid}?token=wrong").status_code == 403
    assert client.delete(f"/api/sessions/{sid}", headers={"x-session-token": token}).status_code == 204
    assert client.delete(f"/api/sessions/{sid}?token={token}").status_code == 404


def test_one_lab_socket_per_session(client):
    """Never two sockets computing for one session: a newer socket of the tab (it has the token; a
    reconnect the server has not noticed the need of) replaces the older one, which is closed."""
    info = client.post("/api/sessions", json={"robot": "pendulum"}).json()
    session = client.app.state.sessions.get(info["session"])
    with client.websocket_connect(info["ws"]) as old:
        old.send_text(json.dumps({"type": "state", "seq": 1, "q": [0.1], "qd": [0], "qdd": [0]}))
        assert receive(old, "dynamics")["seq"] == 1
        with client.websocket_connect(info["ws"]) as new:
            with pytest.raises(WebSocketDisconnect) as err:
                for _ in range(100):
                    old.receive_text()
            assert err.value.code == 4409
            new.send_text(json.dumps({"type": "state", "seq": 2, "q": [0.1], "qd": [0], "qdd": [0]}))
            assert receive(new, "dynamics")["seq"] == 2
            for _ in range(100):
                if session.connections == 1:
                    break
                time.sleep(0.01)
            assert session.connections == 1


def test_deleting_a_session_closes_its_socket(client):
    info = client.post("/api/sessions", json={"robot": "pendulum"}).json()
    with client.websocket_connect(info["ws"]) as ws:
        ws.send_text(json.dumps({"type": "sim", "seq": 1, "action": "start"}))
        receive(ws, "sim")
        assert client.delete(f"/api/sessions/{info['session']}?token={info['token']}").status_code == 204
        with pytest.raises(WebSocketDisconnect) as err:
            for _ in range(200):  # frames already on their way, then the close
                ws.receive_text()
        assert err.value.code == 4410


def test_a_binary_frame_gets_an_error_message_not_a_traceback(client, caplog):
    info = client.post("/api/sessions", json={"robot": "pendulum"}).json()
    with caplog.at_level(logging.WARNING), client.websocket_connect(info["ws"]) as ws:
        ws.send_bytes(b"\x00\x01 binary" * 100)
        reply = receive(ws, "dynamics")
        assert reply["type"] == "error" and "binary frames" in reply["detail"]
        ws.send_text(json.dumps({"type": "state", "seq": 5, "q": [0.1], "qd": [0], "qdd": [0]}))
        assert receive(ws, "dynamics")["seq"] == 5, "the socket stays usable"
    assert not [r for r in caplog.records if r.levelno >= logging.ERROR or r.exc_info]


# --- finding 7: the frame limit is the server's, before buffering ---------------------------------------


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def test_oversized_frames_are_refused_by_the_server_before_buffering():
    import argparse

    args = argparse.Namespace(host="127.0.0.1", port=_free_port(), log_level="critical")
    opts = uvicorn_options(args)
    assert opts["ws_max_size"] == WS_MAX_BYTES <= 1 << 20
    app = create_app(Settings(viewer=False))
    server = uvicorn.Server(uvicorn.Config(app, **opts, lifespan="on"))
    thread = threading.Thread(target=server.run, daemon=True)
    thread.start()
    try:
        for _ in range(200):
            if server.started:
                break
            time.sleep(0.02)
        base = f"127.0.0.1:{args.port}"

        async def attack():
            import httpx

            async with httpx.AsyncClient() as h:
                info = (await h.post(f"http://{base}/api/sessions", json={"robot": "pendulum"})).json()
            async with websockets.connect(f"ws://{base}{info['ws']}", max_size=None) as ws:
                await ws.send("x" * 70_000)  # above the lab's 64 KB, below the server's limit: a message
                assert "larger than" in json.loads(await ws.recv())["detail"]
                await ws.send("x" * (4 * WS_MAX_BYTES))
                with pytest.raises(websockets.exceptions.ConnectionClosed) as err:
                    await asyncio.wait_for(ws.recv(), 5)
                return err.value.rcvd.code if err.value.rcvd else None

        # in a thread of its own: the browser tests' sync Playwright keeps an event loop running in this one
        with ThreadPoolExecutor(1) as pool:
            code = pool.submit(asyncio.run, attack()).result(timeout=30)
        assert code == 1009  # "message too big", from the server's protocol layer
    finally:
        server.should_exit = True
        thread.join(10)


# --- finding 5: Lagrange in a process pool, one new derivation per client, cached by definition --------


def _dh_two_link(mass: float) -> dict:
    link = {
        "joint": "revolute",
        "a": 0.5,
        "alpha": 0.0,
        "d": 0.0,
        "mass": mass,
        "com": [-0.25, 0.0, 0.0],
        "inertia": [[0.01, 0, 0], [0, 0.01, 0], [0, 0, 0.01]],
    }
    return {"dh": {"name": "two links", "links": [{**link, "name": "l1"}, {**link, "name": "l2"}]}}


def test_lagrange_runs_in_a_process_pool_one_new_definition_per_client(client):
    mass = 1.0 + (os.getpid() % 1000) / 1000  # a definition no earlier run derived
    ids = [client.post("/api/robots", json=_dh_two_link(mass)).json()["id"] for _ in range(2)]
    state = {"q": [0.1, 0.2], "qd": [0.0, 0.0], "qdd": [0.0, 0.0]}
    with ThreadPoolExecutor(2) as pool:
        futures = [pool.submit(client.post, f"/api/robots/{rid}/lagrange", json=state) for rid in ids]
        codes = sorted(f.result().status_code for f in futures)
    assert codes == [200, 429], "a second new derivation of the same client waits its turn"
    assert all(p is None or all(pid != os.getpid() for pid in p._processes) for p in routes_methods._pools)
    assert any(p is not None and p._processes for p in routes_methods._pools), "derived in another process"
    t0 = time.perf_counter()
    again = [client.post(f"/api/robots/{rid}/lagrange", json=state) for rid in ids]
    assert [r.status_code for r in again] == [200, 200]
    assert time.perf_counter() - t0 < 2.0, "the same definition under a new id is cached"
    assert np.allclose(again[0].json()["tau"], again[1].json()["tau"])


# --- finding 1: one mesh referenced many times costs one load -------------------------------------------


def test_a_mesh_referenced_many_times_is_loaded_once():
    from app.viewer.geometry import _load_mesh_file, robot_pieces

    mesh = "package://example-robot-data/robots/panda_description/meshes/visual/link0.dae"
    vis = f'<visual><geometry><mesh filename="{mesh}"/></geometry></visual>'
    xml = (Path(__file__).parent / "fixtures" / "urdf" / "rx_ry_rz.urdf").read_text()
    many = xml.replace('<link name="l1">', '<link name="l1">' + vis * 25)
    assert len(many) < 5000  # a few KB, as in the finding
    t0 = time.perf_counter()
    robot_from_urdf(
        "one", xml=xml.replace('<link name="l1">', '<link name="l1">' + vis), package_dirs=[str(SHARE)]
    )
    one = time.perf_counter() - t0
    t0 = time.perf_counter()
    robot = robot_from_urdf("many", xml=many, package_dirs=[str(SHARE)])
    t_many = time.perf_counter() - t0
    assert robot.visual_model.ngeoms == 25
    assert t_many < 5 * one + 1.0, f"25 references took {t_many:.2f} s, one {one:.2f} s"
    before = _load_mesh_file.cache_info().misses
    pieces = robot_pieces(robot)
    assert _load_mesh_file.cache_info().misses - before <= 1, "the viewer decodes the file once"
    assert len({id(p.mesh) for p in pieces if p.role == "mesh"}) == 1, "and shares it between the pieces"


def test_one_offline_export_at_a_time():
    """An HTML export costs seconds of CPU (meshcat's static HTML): while one is being made, another
    request gets 429 with a message instead of queueing behind it; afterwards exports work again."""
    from app.api import routes_export

    with TestClient(create_app(Settings(viewer=False))) as client:
        body = {"q": [0.1, 0.2], "qd": [0.0, 0.0], "qdd": [0.0, 0.0]}
        assert routes_export._slots.acquire(blocking=False)  # an export "in flight"
        try:
            r = client.post("/api/robots/lecture-2link/export/html?kind=state", json=body)
            assert r.status_code == 429 and "another export" in r.json()["detail"]
        finally:
            routes_export._slots.release()
        r = client.post("/api/robots/lecture-2link/export/html?kind=state", json=body)
        assert r.status_code == 200 and "<html" in r.text.lower()
