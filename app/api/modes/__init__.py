"""The lab's modes on the server: one handler per websocket message ``type``, registered in :data:`MODES`.

Each mode is a small class with its own state (the stepper's step and cached equations, the
simulation's run and speed); the :class:`~app.api.sessions.Session` keeps only what they share (robot,
pinocchio workspace, the last drawn state, the viewer attachment). The socket worker
(``routes_sessions.lab_socket``) looks a message's type up here and calls ``handle`` — a new mode is one
more class in this table. docs/LAB_PROTOCOL.md has the messages, docs/DECISIONS.md the reasons.
"""

from __future__ import annotations

from .base import Mode
from .live import LiveLab
from .sim import SimMode
from .stepper import Stepper

#: message type → the mode that answers it (in the order the worker serves pending messages)
MODES: dict[str, type[Mode]] = {m.kind: m for m in (LiveLab, Stepper, SimMode)}

__all__ = ["MODES", "LiveLab", "Mode", "SimMode", "Stepper"]
