"""Per-student sessions: one browser tab = one robot, one state, one pinocchio Data, one viser scene.

The lab websocket feeds states in; the newest state wins (older queued ones are skipped). The numbers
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
from app.dynamics.validate import StateError
from app.viewer.stepper_view import QUANTITY_COLOURS

from . import service

log = logging.getLogger("robodyn.sessions")

ALL_PARTS = ("total", "inertial", "coriolis", "gravity", "friction", "tool")


class Session:
    """State of one browser tab. Methods may be called from worker threads; a lock serialises them."""

    def __init__(self, sid: str, robot: Robot):
        self.sid = sid
        self.robot = robot
        self.ws = Workspace(robot)
        self.lock = threading.RLock()
        self.client: Any = None
        self.scene: Any = None
        self.last: dict | None = None  # the last good (state, overlays, result)
        self.touched = time.monotonic()
        self.connections = 0
        self._ne_key: bytes | None = None
        self._ne: dict | None = None  # cached rnea(equations) of the stepper's state
        self.stepper: dict | None = None  # {"step": k} while the stepper mode is on
        self.sim = None  # app.dynamics.simulate.Simulation while the simulation mode is on
        self.sim_playing = False
        self.sim_speed = 1.0
        self.sim_options: dict = {}

    # -- dynamics -------------------------------------------------------------------------------------
    def handle_state(self, msg: dict) -> dict:
        """Validate a lab ``state`` message, compute the dynamics, update the viewer; return the reply."""
        seq = msg.get("seq")
        t0 = time.perf_counter()
        try:
            state, overlays = self._parse(msg)
            with self.lock:
                result = service.dynamics(self.robot, state, self.ws)
                self.last = {"state": state, "overlays": overlays, "result": result}
        except StateError as exc:
            return {"type": "error", "seq": seq, "detail": str(exc)}
        reply = {"type": "dynamics", "seq": seq, **result,
                 "server_ms": (time.perf_counter() - t0) * 1e3}
        self.touched = time.monotonic()
        return reply

    # -- Newton–Euler stepper ---------------------------------------------------------------------------
    def handle_stepper(self, msg: dict) -> dict:
        """A lab ``stepper`` message: the state plus ``step`` (index into the equations; None = off).

        Replies with the current equation (and the whole list when the state changed) and draws it:
        the link being computed highlighted, the vector as an arrow at its anchor, the earlier results
        of the same pass faint."""
        seq = msg.get("seq")
        try:
            state, _ = self._parse(msg)
            step = msg.get("step")
            with self.lock:
                key = b"".join(np.asarray(x, dtype=float).tobytes() for x in (
                    state.q, state.qd, state.qdd,
                    np.zeros(3) if state.gravity is None else state.gravity,
                    np.zeros(3) if state.f_N is None else state.f_N,
                    np.zeros(3) if state.n_N is None else state.n_N))
                changed = key != self._ne_key
                if changed:
                    self._ne = service.rnea(self.robot, state, equations=True)
                    self._ne_key = key
                eqs = self._ne["equations"]
                if step is None:
                    self.stepper = None
                else:
                    if isinstance(step, bool) or not isinstance(step, int) or not 0 <= step < len(eqs):
                        raise StateError(f"step must be an integer in [0, {len(eqs) - 1}]")
                    self.stepper = {"step": step}
        except StateError as exc:
            return {"type": "error", "seq": seq, "detail": str(exc)}
        reply = {"type": "stepper", "seq": seq, "step": step, "count": len(eqs),
                 "summary": self._ne["summary"], "colours": QUANTITY_COLOURS}
        if changed or msg.get("full"):
            reply.update({"equations": eqs, "tau": self._ne["tau"],
                          "lecture_example": self._ne.get("lecture_example")})
        self.touched = time.monotonic()
        return reply

    def render_stepper(self) -> None:
        """Draw the stepper's current equation in the viewer (or clear it when the stepper is off)."""
        from app.viewer.stepper_view import draw_step

        self.render()  # torque arcs off while stepping, back on when the stepper ends
        with self.lock:
            scene, client = self.scene, self.client
            if scene is None or client is None:
                return
            try:
                with client.atomic():
                    if self.stepper is None or self._ne is None:
                        scene.clear_vectors()
                        scene.set_highlight(None)
                    else:
                        draw_step(scene, self.robot, self._ne["equations"], self.stepper["step"])
                client.flush()
            except Exception:
                log.exception("stepper drawing failed for session %s", self.sid)

    # -- simulation (the direct problem) ----------------------------------------------------------------
    def handle_sim(self, msg: dict) -> dict:
        """A lab ``sim`` message: ``action`` configure | start | pause | reset | stop.

        configure: ``source`` {kind: zero | gravity | pd | computed-torque | constant, params},
        ``dt`` (s), ``method`` (rk4 | semi-implicit-euler), ``speed`` (× real time), ``q``/``qd``
        (start state), ``gravity_on``, ``friction_on``."""
        from app.dynamics.simulate import Simulation, SimulationError, torque_source

        seq, action = msg.get("seq"), msg.get("action")
        try:
            with self.lock:
                if action == "configure" or (action in ("start", "reset") and self.sim is None):
                    n = self.robot.dof
                    state = service.parse_state(self.robot, msg.get("q", self._default_q()),
                                                msg.get("qd", np.zeros(n)), need_qdd=False)
                    src = msg.get("source") or {"kind": "zero"}
                    if not isinstance(src, dict):
                        raise StateError("source must be an object {kind, params}")
                    params = src.get("params") or {}
                    if not isinstance(params, dict):
                        raise StateError("source.params must be an object")
                    dt = float(msg.get("dt", 1e-3))
                    if not 1e-5 <= dt <= 0.02:
                        raise StateError(f"dt = {dt} s is outside [1e-5, 0.02] s")
                    speed = float(msg.get("speed", 1.0))
                    if not 0.01 <= speed <= 4.0:
                        raise StateError(f"speed = {speed} is outside [0.01, 4]")
                    gravity = None if msg.get("gravity_on", True) else [0.0, 0.0, 0.0]
                    friction = None if msg.get("friction_on", True) else [0.0] * n
                    self.sim = Simulation(self.robot, state.q, state.qd, dt=dt,
                                          method=msg.get("method", "rk4"),
                                          torque=torque_source(str(src.get("kind")), n, **params),
                                          gravity=gravity, friction=friction)
                    self.sim_speed = speed
                    self.sim_options = {"gravity": gravity, "friction": friction,
                                        "overlays": self._overlays(msg)}
                    self.sim_playing = False
                if action == "start":
                    self.sim_playing = True
                elif action == "pause":
                    self.sim_playing = False
                elif action == "reset":
                    self.sim.reset(msg.get("q"), msg.get("qd"))
                    self.sim_playing = False
                elif action == "stop":
                    self.sim, self.sim_playing = None, False
                    return {"type": "sim", "seq": seq, "playing": False, "stopped": True}
                elif action != "configure":
                    raise StateError("action must be configure, start, pause, reset or stop")
                return {"type": "sim", "seq": seq, "playing": self.sim_playing, **self.sim_frame()}
        except (StateError, SimulationError, TypeError, ValueError) as exc:
            self.sim_playing = False
            return {"type": "error", "seq": seq, "detail": str(exc)}

    def advance_sim(self, wall_seconds: float) -> dict | None:
        """Advance a playing simulation by ``speed × wall_seconds``; the frame to send (or None)."""
        from app.dynamics.simulate import SimulationError

        with self.lock:
            if self.sim is None or not self.sim_playing:
                return None
            try:
                self.sim.advance(min(wall_seconds, 0.1) * self.sim_speed)
                return {"type": "sim_frame", "playing": True, **self.sim_frame()}
            except (SimulationError, FloatingPointError, ValueError) as exc:
                self.sim_playing = False
                return {"type": "error", "seq": None, "detail": f"simulation stopped: {exc}"}

    def sim_frame(self) -> dict:
        """Time, state, the torque parts and the energies of the simulation, and the view updated."""
        st = self.sim.state
        opts = self.sim_options
        parts = service.dynamics(self.robot, service.State(
            st.q, st.qd, st.qdd, opts.get("gravity"), opts.get("friction")), self.ws)
        if not (np.all(np.isfinite(st.q)) and np.all(np.isfinite(st.qd))):
            raise ValueError("the state is no longer finite (step too large?)")
        e = self.sim.energies()
        self.last = {"state": service.State(st.q, st.qd, st.qdd), "overlays": opts["overlays"],
                     "result": parts}
        return {"t": st.t, "q": st.q, "qd": st.qd, "qdd": st.qdd, "tau_applied": st.tau,
                "parts": {k: parts[k] for k in ("inertial", "coriolis", "gravity", "friction")},
                "energies": {"kinetic": e.kinetic, "potential": e.potential, "total": e.total,
                             "friction_loss": e.friction_loss, "work_in": e.work_in}}

    def _overlays(self, msg: dict) -> dict:
        ov = msg.get("overlays") or {}
        if not isinstance(ov, dict):
            raise StateError("overlays must be an object")
        parts = ov.get("parts", list(ALL_PARTS[:5]))
        if not isinstance(parts, list) or not all(p in ALL_PARTS for p in parts):
            raise StateError(f"overlays.parts must be a list drawn from {list(ALL_PARTS)}")
        return {"parts": parts, "frames": bool(ov.get("frames", False)),
                "vectors": bool(ov.get("vectors", False))}

    def _parse(self, msg: dict) -> tuple[service.State, dict]:
        tool = msg.get("tool_load")
        if tool is not None and not isinstance(tool, dict):
            raise StateError("tool_load must be an object with 'force' and 'moment'")
        gravity = None if msg.get("gravity_on", True) else [0.0, 0.0, 0.0]
        friction = None if msg.get("friction_on", True) else [0.0] * self.robot.dof
        state = service.parse_state(
            self.robot, msg.get("q"), msg.get("qd"), msg.get("qdd"),
            gravity=gravity, friction=friction, tool_load=tool,
        )
        return state, self._overlays(msg)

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
            self.scene = RobotScene(client.scene, self.robot)
        self.render()
        if self.stepper is not None:  # a deep link into the stepper: its arrows too
            self.render_stepper()
        try:
            if not apply_view(client, self.robot):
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
                q = self._default_q()
                parts = {k: np.zeros(self.robot.dof) for k in ALL_PARTS}
                overlays = {"parts": [], "frames": False, "vectors": False}
            else:
                q = last["state"].q
                r = last["result"]
                parts = {"total": r["tau"], **{k: r[k] for k in ALL_PARTS[1:]}}
                overlays = last["overlays"]
                if self.stepper is not None:  # the stepper's arrows, not the torque arcs
                    overlays = {**overlays, "parts": []}
            try:
                with client.atomic():
                    scene.update(q, parts, overlays)
                client.flush()
            except Exception:
                log.exception("viewer update failed for session %s", self.sid)

    def _default_q(self) -> np.ndarray:
        poses = self.robot.poses
        return np.asarray(next(iter(poses.values())) if poses else np.zeros(self.robot.dof))

    def scene_snapshot(self) -> dict:
        with self.lock:
            if self.scene is None:
                return {"connected": False}
            return {"connected": True, **self.scene.snapshot()}


class SessionManager:
    """All sessions of this process; bounded in number, idle ones expire."""

    def __init__(self, max_sessions: int = 500, idle_seconds: float = 600.0):
        self._sessions: dict[str, Session] = {}
        self._lock = threading.Lock()
        self.max_sessions = max_sessions
        self.idle_seconds = idle_seconds

    def create(self, robot: Robot) -> Session:
        with self._lock:
            self._expire()
            if len(self._sessions) >= self.max_sessions:
                raise OverflowError("too many open sessions; close a tab or try again later")
            sid = secrets.token_urlsafe(12)
            s = self._sessions[sid] = Session(sid, robot)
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

    def _expire(self) -> None:
        now = time.monotonic()
        stale = [k for k, s in self._sessions.items()
                 if s.connections == 0 and s.client is None and now - s.touched > self.idle_seconds]
        for k in stale:
            self._sessions.pop(k).detach()

    def __len__(self) -> int:
        return len(self._sessions)
