"""What every lab mode offers the socket worker (see :data:`app.api.modes.MODES`)."""

from __future__ import annotations

from typing import TYPE_CHECKING, ClassVar

if TYPE_CHECKING:
    from app.api.sessions import Session


class Mode:
    """One lab mode of one session. Subclasses set ``kind`` (the message type they answer) and
    implement :meth:`handle`; the session's lock is held while ``handle`` and ``tick`` run.

    ``ordered``: False — only the newest pending message counts (slider states: latest value wins);
    True — every message is handled, in order (commands such as start/pause)."""

    kind: ClassVar[str]
    ordered: ClassVar[bool] = False

    def __init__(self, session: Session):
        self.session = session

    def handle(self, msg: dict) -> dict:
        """Answer one message of this mode's type: the reply to send (``type`` "error" on bad input)."""
        raise NotImplementedError

    def tick(self, wall_seconds: float) -> dict | None:
        """Called ~30×/s while the socket is open: a message to push (or None)."""
        return None

    @property
    def hides_torque_arcs(self) -> bool:
        """Whether the 3D view should leave out the torque arcs while this mode draws its own."""
        return False

    def draw(self) -> None:
        """Bring the 3D view up to date after a reply (runs in the drawing thread)."""
        self.session.render()

    def redraw(self) -> None:
        """A viewer (re)connected: draw whatever this mode adds to the robot (default nothing)."""


def error(seq, exc: Exception) -> dict:
    """The ``error`` reply to a message that could not be used."""
    return {"type": "error", "seq": seq, "detail": str(exc)}
