"""The one parser of a joint state: the HTTP routes and every lab websocket mode go through it.

:func:`parse_state` checks lengths, finiteness and ranges (bounds from :mod:`app.dynamics.limits`);
:func:`parse_message` reads the same fields from a websocket message, where gravity and friction are
switched on and off (``gravity_on``, ``friction_on``) instead of given, and adds the overlays.
Failures raise :class:`~app.dynamics.validate.StateError` with a message naming the field (the HTTP
layer turns it into 422 ``{"detail": …}``, the websocket into an ``error`` message).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from app.dynamics import limits
from app.dynamics.chain import Robot
from app.dynamics.validate import StateError, check_vector
from app.notation import DEFAULT_PARTS, PART_ORDER


@dataclass(frozen=True)
class State:
    """A validated joint state and its options (SI units; gravity in the root frame, None = the
    robot's own; friction the diagonal of R, None = the robot's own; tool load f_N, n_N in frame {n})."""

    q: np.ndarray
    qd: np.ndarray
    qdd: np.ndarray
    gravity: np.ndarray | None = None
    friction: np.ndarray | None = None
    f_N: np.ndarray | None = None
    n_N: np.ndarray | None = None


def _vec(name, value, n, bound):
    return check_vector(name, value, n, lower=-bound, upper=bound)


def parse_state(
    robot: Robot,
    q,
    qd,
    qdd=None,
    *,
    gravity=None,
    friction=None,
    tool_load=None,
    need_qdd: bool = True,
) -> State:
    """Check lengths, finiteness and ranges; raise :class:`StateError` with a message on bad input.

    Without ``need_qdd`` q̈ is not read (zero): the direct problem and the simulation compute it."""
    n = robot.dof
    tol = limits.LIMIT_TOL
    q = check_vector("q", q, n, lower=robot.lower - tol, upper=robot.upper + tol)
    qd = _vec("qd", qd, n, limits.MAX_QD)
    qdd_v = _vec("qdd", qdd, n, limits.MAX_QDD) if need_qdd else np.zeros(n)
    g = None if gravity is None else _vec("gravity", gravity, 3, limits.MAX_GRAVITY)
    R = None
    if friction is not None:
        R = check_vector("friction", friction, n, lower=0.0, upper=limits.MAX_FRICTION)
    f_N = n_N = None
    if tool_load is not None:
        if not isinstance(tool_load, Mapping):
            raise StateError("tool_load must be an object with 'force' and 'moment'")
        f_N = _vec("tool_load.force", tool_load.get("force", [0, 0, 0]), 3, limits.MAX_LOAD)
        n_N = _vec("tool_load.moment", tool_load.get("moment", [0, 0, 0]), 3, limits.MAX_LOAD)
    return State(q, qd, qdd_v, g, R, f_N, n_N)


def switches(robot: Robot, msg: Mapping) -> tuple[list[float] | None, list[float] | None]:
    """(gravity, friction) of a websocket message: None (the robot's own) or zero when switched off."""
    gravity = None if msg.get("gravity_on", True) else [0.0, 0.0, 0.0]
    friction = None if msg.get("friction_on", True) else [0.0] * robot.dof
    return gravity, friction


def parse_message(
    robot: Robot, msg: Mapping, *, need_qdd: bool = True, defaults: Mapping | None = None
) -> State:
    """The state of a lab websocket message (``q``, ``qd``, ``qdd``, ``gravity_on``, ``friction_on``,
    ``tool_load``); fields missing from ``msg`` are taken from ``defaults`` when given."""
    src = {**(defaults or {}), **msg}
    gravity, friction = switches(robot, src)
    return parse_state(
        robot,
        src.get("q"),
        src.get("qd"),
        src.get("qdd"),
        gravity=gravity,
        friction=friction,
        tool_load=src.get("tool_load"),
        need_qdd=need_qdd,
    )


def parse_overlays(msg: Mapping) -> dict:
    """What the 3D view draws: ``overlays`` {parts (from the notation's PART_ORDER), frames, vectors,
    label_scale (optional: the size of the 3D view's labels, × normal, in [LABEL_SCALE_MIN, MAX])}."""
    ov = msg.get("overlays") or {}
    if not isinstance(ov, Mapping):
        raise StateError("overlays must be an object")
    parts = ov.get("parts", list(DEFAULT_PARTS))
    if not isinstance(parts, list) or not all(isinstance(p, str) and p in PART_ORDER for p in parts):
        raise StateError(f"overlays.parts must be a list drawn from {list(PART_ORDER)}")
    return {
        "parts": parts,
        "frames": bool(ov.get("frames", False)),
        "vectors": bool(ov.get("vectors", False)),
        "label_scale": limits.check_range(
            "overlays.label_scale", ov.get("label_scale", 1.0), limits.LABEL_SCALE_MIN, limits.LABEL_SCALE_MAX
        ),
    }
