"""The Newton–Euler stepper (message type ``stepper``): one equation of the recursion at a time."""

from __future__ import annotations

import logging

import numpy as np

from app.dynamics.validate import StateError
from app.notation import QUANTITIES

from .. import service
from ..state import State, parse_message, parse_overlays
from .base import Mode, error

log = logging.getLogger("robodyn.sessions")

#: one colour per quantity of the recursion, from the notation table (sent with each reply)
QUANTITY_COLOURS = {k: q.colour for k, q in QUANTITIES.items()}


def _key(state: State) -> bytes:
    """The inputs of the recursion as bytes: equal keys, equal equations."""
    zero = np.zeros(3)
    parts = (
        state.q,
        state.qd,
        state.qdd,
        zero if state.gravity is None else state.gravity,
        zero if state.f_N is None else state.f_N,
        zero if state.n_N is None else state.n_N,
    )
    return b"".join(np.asarray(x, dtype=float).tobytes() for x in parts)


class Stepper(Mode):
    """``stepper`` → ``stepper``: the state plus ``step`` (index into the equations; None = off).

    Replies with the current equation (and the whole list when the state changed) and draws it: the
    link being computed highlighted, the vector as an arrow at its anchor, the earlier results of the
    same pass faint. The equations of the last state are cached (``rnea(equations=True)``)."""

    kind = "stepper"

    def __init__(self, session):
        super().__init__(session)
        self.step: int | None = None  # the equation shown; None while the stepper is off
        self._key: bytes | None = None
        self._ne: dict | None = None

    @property
    def hides_torque_arcs(self) -> bool:
        return self.step is not None

    def handle(self, msg: dict) -> dict:
        seq = msg.get("seq")
        s = self.session
        try:
            state = parse_message(s.robot, msg)
            parse_overlays(msg)
            step = msg.get("step")
            key = _key(state)
            changed = key != self._key
            if changed:
                self._ne = service.rnea(s.robot, state, equations=True)
                self._key = key
            eqs = self._ne["equations"]
            if step is not None and (
                isinstance(step, bool) or not isinstance(step, int) or not 0 <= step < len(eqs)
            ):
                raise StateError(f"step must be an integer in [0, {len(eqs) - 1}]")
            self.step = step
        except StateError as exc:
            return error(seq, exc)
        reply = {
            "type": "stepper",
            "seq": seq,
            "step": step,
            "count": len(eqs),
            "summary": self._ne["summary"],
            "colours": QUANTITY_COLOURS,
        }
        if changed or msg.get("full"):
            reply.update(
                {"equations": eqs, "tau": self._ne["tau"], "lecture_example": self._ne.get("lecture_example")}
            )
        return reply

    def draw(self) -> None:
        self.session.render()  # torque arcs off while stepping, back on when the stepper ends
        self.redraw(clear=True)

    def redraw(self, clear: bool = False) -> None:
        """Draw the current equation in the viewer (or clear it when the stepper is off)."""
        from app.viewer.stepper_view import draw_step

        s = self.session
        with s.lock:
            scene, client = s.scene, s.client
            if scene is None or client is None or (self.step is None and not clear):
                return
            try:
                with client.atomic():
                    if self.step is None or self._ne is None:
                        scene.clear_vectors()
                        scene.set_highlight(None)
                    else:
                        draw_step(scene, s.robot, self._ne["equations"], self.step)
                client.flush()
            except Exception:
                log.exception("stepper drawing failed for session %s", s.sid)
