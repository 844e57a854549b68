"""The simulation (message type ``sim``): the direct problem, integrated live with the wall clock.

Actions: ``configure`` starts a new run (t = 0, energies 0) from its q, q̇; ``update`` changes settings
of the current run in place (t, q, q̇, friction_loss and work_in go on; playing stays as it was);
``start``, ``pause``, ``reset`` (t = 0 at the given or the configured start), ``stop``. Bounds on dt and
speed: :mod:`app.dynamics.limits`. ``limits`` says what a joint does at its limits: ``"stop"`` (the
default: an end stop; frames say which joints rest on one in ``at_limit``) or ``"wrap"`` (full-turn
revolute angles wrapped, other joints stop), so the lab's state after a run is always inside the limits.
"""

from __future__ import annotations

import time

import numpy as np

from app.dynamics import limits
from app.dynamics.control import torque_source
from app.dynamics.simulate import KEEP, Simulation
from app.dynamics.validate import SimulationError, StateError

from .. import service
from ..state import State, parse_message, parse_overlays, switches
from .base import Mode, error

ACTIONS = ("configure", "update", "start", "pause", "reset", "stop")
#: the settings ``update`` may change (any subset)
UPDATABLE = ("source", "dt", "method", "speed", "gravity_on", "friction_on", "overlays", "limits")
#: what the lab offers at the joint limits (the core's "off" would leave the limits: not offered)
LIMIT_MODES = ("stop", "wrap")


def _source(msg: dict, dof: int):
    src = msg.get("source") or {"kind": "zero"}
    if not isinstance(src, dict):
        raise StateError("source must be an object {kind, params}")
    params = src.get("params") or {}
    if not isinstance(params, dict):
        raise StateError("source.params must be an object")
    return torque_source(str(src.get("kind")), dof, **params)


def _limits(msg: dict) -> str:
    mode = msg.get("limits", "stop")
    if mode not in LIMIT_MODES:
        raise StateError(f"limits must be one of {LIMIT_MODES} (stop at the joint limits or wrap angles)")
    return mode


def _method(msg: dict) -> str:
    method = msg.get("method", "rk4")
    if not isinstance(method, str):
        raise StateError("method must be 'rk4' or 'semi-implicit-euler'")
    return method


class SimMode(Mode):
    """One session's simulation run: the :class:`~app.dynamics.simulate.Simulation`, whether it plays,
    its speed (× real time), and the gravity, friction and overlays it is drawn with."""

    kind = "sim"
    ordered = True
    #: answered in the socket's bounded worker threads, never on the event loop (routes_sessions)
    offload = True
    #: steps integrated between two looks at the frame's CPU budget
    CHUNK = 16

    def __init__(self, session):
        super().__init__(session)
        self.sim: Simulation | None = None
        self.playing = False
        self.speed = limits.SPEED_DEFAULT
        self.gravity: list[float] | None = None  # None = the robot's own (root frame, m/s²)
        self.friction: list[float] | None = None  # None = the robot's own
        self.overlays: dict = parse_overlays({})

    def handle(self, msg: dict) -> dict:
        seq, action = msg.get("seq"), msg.get("action")
        try:
            if action not in ACTIONS:
                raise StateError("action must be configure, update, start, pause, reset or stop")
            if action == "configure" or (action in ("start", "reset") and self.sim is None):
                self._configure(msg)
            elif action == "update":
                self._update(msg)
            if action == "start":
                self.playing = True
            elif action == "pause":
                self.playing = False
            elif action == "reset":
                self._reset(msg)
            elif action == "stop":
                self.sim, self.playing = None, False
                return {"type": "sim", "seq": seq, "playing": False, "stopped": True}
            return {"type": "sim", "seq": seq, "playing": self.playing, **self.frame()}
        except (StateError, SimulationError, TypeError, ValueError) as exc:
            self.playing = False
            return error(seq, exc)

    def _configure(self, msg: dict) -> None:
        """A new run at t = 0 (energies 0) from the message's q, q̇ (default: the first pose, rest)."""
        s = self.session
        n = s.robot.dof
        state = parse_message(s.robot, msg, need_qdd=False, defaults={"q": s.default_q(), "qd": np.zeros(n)})
        dt = limits.check_range("dt", msg.get("dt", limits.DT_DEFAULT), limits.DT_MIN, limits.DT_MAX, "s")
        speed = limits.check_range(
            "speed", msg.get("speed", limits.SPEED_DEFAULT), limits.SPEED_MIN, limits.SPEED_MAX
        )
        overlays = parse_overlays(msg)
        gravity, friction = switches(s.robot, msg)
        self.sim = Simulation(
            s.robot,
            state.q,
            state.qd,
            dt=dt,
            method=_method(msg),
            torque=_source(msg, n),
            gravity=gravity,
            friction=friction,
            limits=_limits(msg),
        )
        self.speed, self.gravity, self.friction, self.overlays = speed, gravity, friction, overlays
        self.playing = False

    def _update(self, msg: dict) -> None:
        """Change the given settings of the current run; t, q, q̇ and the energies go on."""
        if self.sim is None:
            raise StateError("update needs a simulation run: send action 'configure' first")
        s = self.session
        changes: dict = {}
        if "dt" in msg:
            changes["dt"] = limits.check_range("dt", msg["dt"], limits.DT_MIN, limits.DT_MAX, "s")
        if "method" in msg:
            changes["method"] = _method(msg)
        if "source" in msg:
            changes["torque"] = _source(msg, s.robot.dof)
        if "limits" in msg:
            changes["limits"] = _limits(msg)
        speed = self.speed
        if "speed" in msg:
            speed = limits.check_range("speed", msg["speed"], limits.SPEED_MIN, limits.SPEED_MAX)
        overlays = parse_overlays(msg) if "overlays" in msg else self.overlays
        gravity, friction = switches(
            s.robot, {"gravity_on": self.gravity is None, "friction_on": self.friction is None, **msg}
        )
        if "gravity_on" in msg:
            changes["gravity"] = gravity
        if "friction_on" in msg:
            changes["friction"] = friction
        self.sim.update(**{"gravity": KEEP, "friction": KEEP, **changes})
        self.speed, self.gravity, self.friction, self.overlays = speed, gravity, friction, overlays

    def _reset(self, msg: dict) -> None:
        """Back to t = 0 (energies 0) at the message's q, q̇; a missing one is zero (Simulation.reset)."""
        s = self.session
        q, qd = msg.get("q"), msg.get("qd")
        # the given values pass the one parser; a missing one is checked as the current state
        st = self.sim.state
        state = parse_message(
            s.robot, {"q": st.q if q is None else q, "qd": st.qd if qd is None else qd}, need_qdd=False
        )
        self.sim.reset(None if q is None else state.q, None if qd is None else state.qd)
        self.playing = False

    def tick(self, wall_seconds: float) -> dict | None:
        """While playing: advance by ``speed × wall_seconds`` (at most MAX_FRAME_SECONDS of wall time and
        MAX_FRAME_CPU_SECONDS of this thread's CPU: a costly run falls behind real time instead)."""
        if self.sim is None or not self.playing:
            return None
        try:
            self.advance(min(wall_seconds, limits.MAX_FRAME_SECONDS) * self.speed)
            return {"type": "sim_frame", "playing": True, **self.frame()}
        except (SimulationError, FloatingPointError, ValueError) as exc:
            self.playing = False
            return {"type": "error", "seq": None, "detail": f"simulation stopped: {exc}"}

    def advance(self, duration: float) -> int:
        """Integrate ``duration`` s of simulated time, in chunks, until done or out of the frame's CPU
        budget; returns the steps taken."""
        steps = round(float(duration) / self.sim.dt)
        t0, done = time.thread_time(), 0
        while done < steps:
            n = min(self.CHUNK, steps - done)
            self.sim.step(n)
            done += n
            if time.thread_time() - t0 > limits.MAX_FRAME_CPU_SECONDS:
                break
        return done

    def frame(self) -> dict:
        """Time, state, the torque parts and the energies of the run; the 3D view shows its state."""
        s = self.session
        st = self.sim.state
        if not (np.all(np.isfinite(st.q)) and np.all(np.isfinite(st.qd))):
            raise ValueError("the state is no longer finite (step too large?)")
        parts = service.dynamics(
            s.robot,
            State(
                st.q,
                st.qd,
                st.qdd,
                None if self.gravity is None else np.asarray(self.gravity),
                None if self.friction is None else np.asarray(self.friction),
            ),
            s.work,
        )
        e = self.sim.energies()
        s.show(State(st.q, st.qd, st.qdd), self.overlays, parts)
        return {
            "t": st.t,
            "q": st.q,
            "qd": st.qd,
            "qdd": st.qdd,
            "tau_applied": st.tau,
            "limits": self.sim.limits,
            "at_limit": [bool(x) for x in self.sim.at_limit],
            "parts": {k: parts[k] for k in ("inertial", "coriolis", "gravity", "friction")},
            "energies": {
                "kinetic": e.kinetic,
                "potential": e.potential,
                "total": e.total,
                "friction_loss": e.friction_loss,
                "work_in": e.work_in,
            },
        }
