"""``/api/sessions``: one per browser tab, and the lab websocket (docs/LAB_PROTOCOL.md)."""

from __future__ import annotations

import time

import anyio
import orjson
from anyio import to_thread
from fastapi import APIRouter, Header, HTTPException, Query, Request, WebSocket, WebSocketDisconnect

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
#: simulation work (stepping, its commands) runs in worker threads, at most this many at once for all
#: sessions, never on the event loop; each frame's CPU is capped in app/api/modes/sim.py
SIM_LIMITER = anyio.CapacityLimiter(2)


@router.post(
    "",
    status_code=201,
    response_model=SessionInfo,
    response_model_exclude_unset=True,
    responses=errors(404, 413, 422, 429),
    summary="Open a lab session",
)
def create_session(body: SessionCreate, request: Request):
    """A session of this client (at most ``Settings.max_sessions_per_client`` open per address); its
    ``token`` is in the ``ws`` and ``viewer`` URLs and is needed to DELETE it."""
    robot = request.app.state.registry.get(body.robot)
    try:
        s = request.app.state.sessions.create(robot, owner=request.client.host if request.client else "")
    except OverflowError as exc:
        raise HTTPException(429, str(exc)) from None
    return {
        "session": s.sid,
        "token": s.token,
        "robot": robot_detail(robot),
        "viewer": f"/viser/s/{s.sid}/{s.token}/",
        "ws": f"/api/sessions/{s.sid}/ws?token={s.token}",
        "limits": limits.as_dict(),
    }


@router.delete("/{sid}", status_code=204, responses=errors(403, 404, 422), summary="Close a lab session")
def delete_session(
    sid: str,
    request: Request,
    token: str | None = Query(None, max_length=100, description="the session's token"),
    x_session_token: str | None = Header(None, max_length=100),
):
    sessions = request.app.state.sessions
    s = sessions.get(sid)
    if s is None:
        raise HTTPException(404, f"unknown session '{sid}'")
    if not s.token_ok(token or x_session_token):
        raise HTTPException(403, "this session belongs to another tab (its token is missing or wrong)")
    sessions.remove(sid)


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
    if not session.token_ok(ws.query_params.get("token")):
        await ws.close(code=4403, reason="this session belongs to another tab (token missing or wrong)")
        return
    # one lab socket per session: a newer one of the same tab (it holds the token: e.g. a reconnect
    # after a Wi-Fi drop the server has not noticed yet) replaces the older, which closes with 4409
    session.socket_generation += 1
    generation = session.socket_generation
    session.connections += 1
    try:
        await ws.accept()
    except BaseException:
        session.connections -= 1
        raise
    latest: dict = {}
    wake = anyio.Event()

    async def reader(tg):
        nonlocal wake
        try:
            while True:
                frame = await ws.receive()
                if frame["type"] == "websocket.disconnect":
                    break
                text = frame.get("text")
                try:
                    if text is None:
                        raise ValueError("binary frames are not part of the lab protocol: send JSON text")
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
        except (WebSocketDisconnect, RuntimeError):  # closed (also by the server: the session ended)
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

    async def clock(tg):
        """The modes' wall clock, ~30 ticks per second (a playing simulation pushes its frames)."""
        last = time.perf_counter()
        while True:
            await anyio.sleep(TICK_INTERVAL)
            if app.state.sessions.get(sid) is not session:  # DELETEd: this socket ends with it
                await ws.close(code=4410, reason="the session ended")
                tg.cancel_scope.cancel()
                return
            if session.socket_generation != generation:  # a newer socket of this tab took over
                await ws.close(code=4409, reason="replaced by a newer connection of this tab")
                tg.cancel_scope.cancel()
                return
            now = time.perf_counter()
            if session.ticking():  # a playing simulation steps in a worker thread, CPU-capped per frame
                pushed = await to_thread.run_sync(session.tick, now - last, limiter=SIM_LIMITER)
            else:
                pushed = []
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
                # the dynamics take ~20 µs: computed right here, answered at once; a mode that may
                # cost more (the simulation) runs in the bounded worker threads, and so does any
                # message while this session's simulation plays (its frame holds the session's lock)
                for msg in pending if mode.ordered else [pending]:
                    if getattr(mode, "offload", False) or session.ticking():
                        reply = await to_thread.run_sync(session.handle, kind, msg, limiter=SIM_LIMITER)
                    else:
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
            tg.start_soon(clock, tg)
            tg.start_soon(drawer)
    finally:
        session.connections -= 1
        session.touched = time.monotonic()  # idle from now: ended SessionManager.idle_seconds later
