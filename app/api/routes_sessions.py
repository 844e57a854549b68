"""``/api/sessions``: one per browser tab, and the lab websocket (docs/LAB_PROTOCOL.md)."""

from __future__ import annotations

import time

import anyio
import orjson
from anyio import to_thread
from fastapi import APIRouter, HTTPException, Request, WebSocket, WebSocketDisconnect

from app.dynamics import limits

from .json import dumps
from .modes import MODES
from .registry import robot_detail
from .responses import SceneSnapshot, SessionInfo, errors
from .schemas import SessionCreate
from .viewer_host import origin_allowed

router = APIRouter(prefix="/api/sessions", tags=["sessions"])

MAX_MESSAGE_BYTES = 64_000
#: the message types the lab websocket takes: one per mode of the registry
KINDS = tuple(MODES)
#: at most ~30 updates of a session's 3D view per second; the numbers are answered at once regardless
DRAW_INTERVAL = 1 / 30
#: one thread draws for all sessions: viser calls are Python work under the GIL, and one drawing
#: thread competing with the event loop keeps the numbers fast; more threads only thrash the GIL
DRAW_LIMITER = anyio.CapacityLimiter(1)
#: the modes' clock: a playing simulation sends ~30 frames per second
TICK_INTERVAL = 1 / 30


@router.post(
    "",
    status_code=201,
    response_model=SessionInfo,
    response_model_exclude_unset=True,
    responses=errors(404, 413, 422, 429),
    summary="Open a lab session",
)
def create_session(body: SessionCreate, request: Request):
    robot = request.app.state.registry.get(body.robot)
    try:
        s = request.app.state.sessions.create(robot)
    except OverflowError as exc:
        raise HTTPException(429, str(exc)) from None
    return {
        "session": s.sid,
        "robot": robot_detail(robot),
        "viewer": f"/viser/s/{s.sid}/",
        "ws": f"/api/sessions/{s.sid}/ws",
        "limits": limits.as_dict(),
    }


@router.delete("/{sid}", status_code=204, responses=errors(404), summary="Close a lab session")
def delete_session(sid: str, request: Request):
    if not request.app.state.sessions.remove(sid):
        raise HTTPException(404, f"unknown session '{sid}'")


@router.get(
    "/{sid}/scene",
    response_model=SceneSnapshot,
    response_model_exclude_unset=True,
    responses=errors(404),
    summary="The viewer's overlay state (for tests and tools)",
)
def scene(sid: str, request: Request):
    s = request.app.state.sessions.get(sid)
    if s is None:
        raise HTTPException(404, f"unknown session '{sid}'")
    return s.scene_snapshot()


@router.websocket("/{sid}/ws")
async def lab_socket(ws: WebSocket, sid: str):
    """One tab's lab socket: a reader queues messages per type (newest wins, or all in order for an
    ``ordered`` mode), a worker answers them through the mode registry, a clock task lets the modes
    push frames, and a drawer brings the 3D view up to date at most every DRAW_INTERVAL s."""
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
                        names = ", ".join(f"'{k}'" for k in KINDS)
                        raise ValueError(f"expected a JSON object with type one of {names}")
                except (orjson.JSONDecodeError, ValueError) as exc:
                    detail = (
                        f"the message is not valid JSON ({exc})"
                        if isinstance(exc, orjson.JSONDecodeError)
                        else str(exc)
                    )
                    await ws.send_text(dumps({"type": "error", "seq": None, "detail": detail}).decode())
                    continue
                if MODES[msg["type"]].ordered:  # commands are kept in order, none dropped
                    latest.setdefault(msg["type"], []).append(msg)
                else:  # newest state wins: an unprocessed older one is overwritten
                    latest[msg["type"]] = msg
                wake.set()
        except WebSocketDisconnect:
            pass
        finally:
            tg.cancel_scope.cancel()

    async def send(reply: dict) -> None:
        await ws.send_text(dumps(reply).decode())

    draws: dict = {}  # the modes whose view is still to be drawn: {"state": True, "stepper": True}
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
            for kind, mode in session.modes.items():
                if draws.pop(kind, False):
                    await to_thread.run_sync(mode.draw, limiter=DRAW_LIMITER)
            await anyio.sleep(max(0.0, DRAW_INTERVAL - (time.perf_counter() - t0)))

    async def clock():
        """The modes' wall clock, ~30 ticks per second (a playing simulation pushes its frames)."""
        last = time.perf_counter()
        while True:
            await anyio.sleep(TICK_INTERVAL)
            now = time.perf_counter()
            pushed = session.tick(now - last)
            last = now
            for frame in pushed:
                try:
                    await send(frame)
                except (WebSocketDisconnect, RuntimeError):
                    return
            if pushed:
                request_draw("sim")

    async def worker():
        nonlocal wake
        while True:
            await wake.wait()
            wake = anyio.Event()
            for kind, mode in session.modes.items():
                pending = latest.pop(kind, None)
                if pending is None:
                    continue
                # the dynamics take ~20 µs: computed right here, answered at once
                for msg in pending if mode.ordered else [pending]:
                    reply = session.handle(kind, msg)
                    try:
                        await send(reply)
                    except (WebSocketDisconnect, RuntimeError):  # the tab went away mid-update
                        return
                    if reply["type"] != "error" or mode.ordered:  # a stopped simulation is drawn too
                        request_draw(kind)

    try:
        async with anyio.create_task_group() as tg:
            tg.start_soon(reader, tg)
            tg.start_soon(worker)
            tg.start_soon(clock)
            tg.start_soon(drawer)
    finally:
        session.connections -= 1
        session.touched = time.monotonic()  # idle from now: ended SessionManager.idle_seconds later
