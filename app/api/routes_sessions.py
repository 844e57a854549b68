"""``/api/sessions``: one per browser tab, and the lab websocket (docs/LAB_PROTOCOL.md)."""

from __future__ import annotations

import time

import anyio
import orjson
from anyio import to_thread
from fastapi import APIRouter, HTTPException, Request, WebSocket, WebSocketDisconnect

from .json import JSON, dumps
from .registry import robot_detail
from .schemas import SessionCreate, SessionInfo
from .viewer_host import origin_allowed

router = APIRouter(prefix="/api/sessions", tags=["sessions"])

MAX_MESSAGE_BYTES = 64_000
KINDS = ("state", "stepper", "sim")
#: at most ~30 updates of a session's 3D view per second; the numbers are answered at once regardless
DRAW_INTERVAL = 1 / 30
#: one thread draws for all sessions: viser calls are Python work under the GIL, and one drawing
#: thread competing with the event loop keeps the numbers fast; more threads only thrash the GIL
DRAW_LIMITER = anyio.CapacityLimiter(1)


@router.post("", status_code=201, response_model=SessionInfo, summary="Open a lab session")
def create_session(body: SessionCreate, request: Request):
    robot = request.app.state.registry.get(body.robot)
    try:
        s = request.app.state.sessions.create(robot)
    except OverflowError as exc:
        raise HTTPException(429, str(exc)) from None
    return JSON(
        {"session": s.sid, "robot": robot_detail(robot), "viewer": f"/viser/s/{s.sid}/",
         "ws": f"/api/sessions/{s.sid}/ws"},
        status_code=201,
    )


@router.delete("/{sid}", status_code=204, summary="Close a lab session")
def delete_session(sid: str, request: Request):
    if not request.app.state.sessions.remove(sid):
        raise HTTPException(404, f"unknown session '{sid}'")


@router.get("/{sid}/scene", summary="The viewer's overlay state (for tests and tools)")
def scene(sid: str, request: Request):
    s = request.app.state.sessions.get(sid)
    if s is None:
        raise HTTPException(404, f"unknown session '{sid}'")
    return JSON(s.scene_snapshot())


@router.websocket("/{sid}/ws")
async def lab_socket(ws: WebSocket, sid: str):
    app = ws.app
    session = app.state.sessions.get(sid)
    if session is None:
        await ws.close(code=4404, reason="unknown session")
        return
    if not origin_allowed(ws.headers, app.state.settings.allowed_origins):
        await ws.close(code=4403, reason="origin not allowed")
        return
    await ws.accept()
    session.connections += 1
    latest: dict = {}
    wake = anyio.Event()

    async def reader(tg):
        nonlocal wake
        try:
            while True:
                text = await ws.receive_text()
                try:
                    if len(text) > MAX_MESSAGE_BYTES:
                        raise ValueError(f"message larger than {MAX_MESSAGE_BYTES} bytes")
                    msg = orjson.loads(text)
                    if not isinstance(msg, dict) or msg.get("type") not in KINDS:
                        raise ValueError("expected a JSON object with type 'state', 'stepper' or 'sim'")
                except (orjson.JSONDecodeError, ValueError) as exc:
                    detail = (f"the message is not valid JSON ({exc})" if isinstance(
                        exc, orjson.JSONDecodeError) else str(exc))
                    await ws.send_text(dumps({"type": "error", "seq": None, "detail": detail}).decode())
                    continue
                if msg["type"] == "sim":  # commands are kept in order, none dropped
                    latest.setdefault("sim", []).append(msg)
                else:  # newest state wins: an unprocessed older one is overwritten
                    latest[msg["type"]] = msg
                wake.set()
        except WebSocketDisconnect:
            pass
        finally:
            tg.cancel_scope.cancel()

    async def send(reply: dict) -> None:
        await ws.send_text(dumps(reply).decode())

    draws: dict = {}  # what the 3D view still has to show: {"state": True, "stepper": True}
    draw_wake = anyio.Event()

    def request_draw(kind: str) -> None:
        if session.scene is not None:
            draws[kind] = True
            draw_wake.set()

    async def drawer():
        """Updates the 3D view at most every DRAW_INTERVAL s, always with the newest state; the numbers
        never wait for it (viser calls cost ~1–2 ms of this process's time per update)."""
        nonlocal draw_wake
        while True:
            await draw_wake.wait()
            draw_wake = anyio.Event()
            t0 = time.perf_counter()
            if draws.pop("state", False):
                await to_thread.run_sync(session.render, limiter=DRAW_LIMITER)
            if draws.pop("stepper", False):
                await to_thread.run_sync(session.render_stepper, limiter=DRAW_LIMITER)
            await anyio.sleep(max(0.0, DRAW_INTERVAL - (time.perf_counter() - t0)))

    async def simulator():
        """While a simulation plays: advance it with the wall clock, ~30 frames per second."""
        last = time.perf_counter()
        while True:
            await anyio.sleep(1 / 30)
            now = time.perf_counter()
            frame = session.advance_sim(now - last)
            last = now
            if frame is None:
                continue
            try:
                await send(frame)
            except (WebSocketDisconnect, RuntimeError):
                return
            request_draw("state")

    async def worker():
        nonlocal wake
        while True:
            await wake.wait()
            wake = anyio.Event()
            for kind in KINDS:
                msg = latest.pop(kind, None)
                if msg is None:
                    continue
                if kind == "sim":
                    for command in msg:
                        await send(session.handle_sim(command))
                    request_draw("state")
                    continue
                # the dynamics take ~20 µs: computed right here, answered at once
                handle = session.handle_state if kind == "state" else session.handle_stepper
                reply = handle(msg)
                try:
                    await send(reply)
                except (WebSocketDisconnect, RuntimeError):  # the tab went away mid-update
                    return
                if reply["type"] != "error":
                    request_draw(kind)

    try:
        async with anyio.create_task_group() as tg:
            tg.start_soon(reader, tg)
            tg.start_soon(worker)
            tg.start_soon(simulator)
            tg.start_soon(drawer)
    finally:
        session.connections -= 1
