"""Per-student sessions: one browser tab = one robot, one state, one pinocchio Data, one viser scene.

The lab websocket feeds messages in; each message type is answered by its mode (:mod:`app.api.modes`);
for slider states the newest wins (older queued ones are skipped). The numbers
go back to the page first, then the session's viser client is updated inside ``client.atomic()``
followed by ``client.flush()`` (without the flush every update waits for viser's batching window).
"""

from __future__ import annotations

import logging
import secrets
import threading
import time
from typing import Any

import numpy as np

from app.dynamics.chain import Robot
from app.dynamics.decomposition import Workspace
from app.notation import PART_ORDER

from .modes import MODES, Mode
from .state import State

log = logging.getLogger("robodyn.sessions")


class Session:
    """State of one browser tab: what the lab modes share. Each mode of :data:`~app.api.modes.MODES`
    keeps its own state in ``modes[kind]``. Methods may be called from worker threads; a lock
    serialises them."""

    def __init__(self, sid: str, robot: Robot, owner: str = ""):
        self.sid = sid
        self.robot = robot
        #: the secret of the tab that created the session (its socket, viewer and DELETE need it)
        self.token = secrets.token_urlsafe(18)
        self.owner = owner  # the client address that created it (sessions per address are bounded)
        self.viewers = 0  # open viewer sockets through the proxy (at most one)
        self.socket_generation = 0  # the newest lab socket's number: older ones close themselves
        self.work = Workspace(robot)  # the session's pinocchio model + data (not a websocket)
        self.lock = threading.RLock()
        self.client: Any = None  # the viser client showing this session
        self.scene: Any = None  # its RobotScene
        self.last: dict | None = None  # the last good (state, overlays, result) the 3D view shows
        self.touched = time.monotonic()
        self.connections = 0
        self.modes: dict[str, Mode] = {kind: cls(self) for kind, cls in MODES.items()}
        #: the 3D view's camera (a preset name or {position, look_at, up}) and arc scale mode, kept across
        #: viewer reconnects (set by /api/sessions/{sid}/view, app/api/viewer_host.py)
        self.view: dict = {"camera": None, "scale": "part", "aspect": None}

    def handle(self, kind: str, msg: dict) -> dict:
        """Answer one websocket message of type ``kind`` with its mode; returns the reply."""
        with self.lock:
            reply = self.modes[kind].handle(msg)
        self.touched = time.monotonic()
        return reply

    def token_ok(self, token: str | None) -> bool:
        """Whether ``token`` is this session's secret (constant-time comparison)."""
        return token is not None and secrets.compare_digest(token.encode(), self.token.encode())

    def ticking(self) -> bool:
        """Whether a mode advances with the clock now (a playing simulation)."""
        return any(getattr(m, "playing", False) for m in self.modes.values())

    def tick(self, wall_seconds: float) -> list[dict]:
        """Let every mode advance with the wall clock; the messages they push."""
        with self.lock:
            out = [m.tick(wall_seconds) for m in self.modes.values()]
        return [x for x in out if x is not None]

    def show(self, state: State, overlays: dict, result: dict) -> None:
        """Remember what the 3D view should show next (drawn by :meth:`render`)."""
        with self.lock:
            self.last = {"state": state, "overlays": overlays, "result": result}

    # -- viewer ---------------------------------------------------------------------------------------
    def attach(self, client) -> None:
        """A viser client for this session connected: build its scene and show the current state."""
        from app.viewer.camera import apply_view
        from app.viewer.scene import RobotScene

        with self.lock:
            self.detach()
            self.client = client
            try:
                client.gui.configure_theme(show_logo=False, show_share_button=False)
                client.gui.main_panel.minimize()  # the lab page has its own controls
            except Exception:  # pragma: no cover - cosmetic
                log.debug("configure_theme failed", exc_info=True)
            self.scene = RobotScene(client.scene, self.robot, scale=self.view["scale"])
        self.render()
        for mode in self.modes.values():  # e.g. a deep link into the stepper: its arrows too
            mode.redraw()
        try:
            if not apply_view(client, self.robot, self.view["camera"], self.scene.extent_points()):
                log.warning("viewer camera of session %s: the client did not report its camera", self.sid)
        except Exception:  # the client may have gone; the view is cosmetic
            log.debug("camera setup failed", exc_info=True)

    def detach(self, client=None) -> None:
        with self.lock:
            if client is not None and client is not self.client:
                return
            if self.scene is not None:
                try:
                    self.scene.remove()
                except Exception:  # the client may be gone already
                    log.debug("scene.remove failed", exc_info=True)
            self.scene = None
            self.client = None

    def render(self) -> None:
        """Draw the last good state in this session's viewer (if one is connected)."""
        with self.lock:
            scene, client, last = self.scene, self.client, self.last
            if scene is None or client is None:
                return
            if last is None:
                q = self.default_q()
                parts = {k: np.zeros(self.robot.dof) for k in PART_ORDER}
                overlays = {"parts": [], "frames": False, "vectors": False}
            else:
                q = last["state"].q
                r = last["result"]
                parts = {"total": r["tau"], **{k: r[k] for k in PART_ORDER[1:]}}
                overlays = last["overlays"]
                if any(m.hides_torque_arcs for m in self.modes.values()):  # e.g. the stepper's arrows
                    overlays = {**overlays, "parts": []}
            try:
                with client.atomic():
                    scene.update(q, parts, overlays)
                client.flush()
            except Exception:
                log.exception("viewer update failed for session %s", self.sid)

    def default_q(self) -> np.ndarray:
        """The robot's first named pose (zeros if it has none): where a new session starts."""
        poses = self.robot.poses
        return np.asarray(next(iter(poses.values())) if poses else np.zeros(self.robot.dof))

    def scene_snapshot(self) -> dict:
        with self.lock:
            if self.scene is None:
                return {"connected": False}
            return {"connected": True, **self.scene.snapshot()}


class SessionManager:
    """All sessions of this process; bounded in number, and per client address (``per_client``). A
    session ends ``idle_seconds`` after its creation, its last message or its lab websocket closing
    (whichever is latest) while no socket or viewer holds it (the page reconnects within 5 s, and a
    page whose session is gone opens a new one): :meth:`expire` runs on every create and every
    ``REAP_SECONDS`` from the app's lifespan."""

    #: how often the app's lifespan task calls :meth:`expire` (s)
    REAP_SECONDS = 10.0

    def __init__(self, max_sessions: int = 500, idle_seconds: float = 60.0, per_client: int = 20):
        self._sessions: dict[str, Session] = {}
        self._lock = threading.Lock()
        self.max_sessions = max_sessions
        self.idle_seconds = idle_seconds
        self.per_client = per_client

    def create(self, robot: Robot, owner: str = "") -> Session:
        """A new session of ``owner`` (a client address); OverflowError when this server or this
        client has too many open."""
        self.expire()
        with self._lock:
            if len(self._sessions) >= self.max_sessions:
                raise OverflowError("too many open sessions; close a tab or try again later")
            mine = sum(1 for s in self._sessions.values() if s.owner == owner)
            if mine >= self.per_client:
                raise OverflowError(
                    f"your address has {mine} open lab sessions (at most {self.per_client}); close a tab"
                )
            sid = secrets.token_urlsafe(12)
            s = self._sessions[sid] = Session(sid, robot, owner)
            return s

    def get(self, sid: str) -> Session | None:
        with self._lock:
            return self._sessions.get(sid)

    def remove(self, sid: str) -> bool:
        with self._lock:
            s = self._sessions.pop(sid, None)
        if s is not None:
            s.detach()
        return s is not None

    def expire(self, now: float | None = None) -> int:
        """End the idle sessions (see the class docstring); returns how many ended."""
        now = time.monotonic() if now is None else now
        with self._lock:
            stale = [
                k
                for k, s in self._sessions.items()
                if s.connections == 0
                and s.viewers == 0
                and s.client is None
                and now - s.touched > self.idle_seconds
            ]
            gone = [self._sessions.pop(k) for k in stale]
        for s in gone:
            s.detach()
        if gone:
            log.info("%d idle session(s) ended", len(gone))
        return len(gone)

    def __len__(self) -> int:
        return len(self._sessions)
