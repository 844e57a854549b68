"""The live lab (message type ``state``): τ and its parts at the state the sliders show."""

from __future__ import annotations

import time

from app.dynamics.validate import StateError

from .. import service
from ..state import parse_message, parse_overlays
from .base import Mode, error


class LiveLab(Mode):
    """``state`` → ``dynamics``: the numbers of ``POST /api/robots/{id}/dynamics`` for the session's
    robot (the same function), then the 3D view shows the state with the chosen overlays."""

    kind = "state"

    def handle(self, msg: dict) -> dict:
        seq = msg.get("seq")
        t0 = time.perf_counter()
        s = self.session
        try:
            state = parse_message(s.robot, msg)
            overlays = parse_overlays(msg)
            result = service.dynamics(s.robot, state, s.work)
        except StateError as exc:
            return error(seq, exc)
        s.show(state, overlays, result)
        return {"type": "dynamics", "seq": seq, **result, "server_ms": (time.perf_counter() - t0) * 1e3}
