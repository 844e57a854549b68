"""The one parser of a joint state: the HTTP routes and every lab websocket mode go through it.

:func:`parse_state` checks lengths, finiteness and sanity bounds (from :mod:`app.dynamics.limits`);
:func:`parse_message` reads the same fields from a websocket message, where gravity and friction are
switched on and off (``gravity_on``, ``friction_on``) instead of given, and adds the overlays.
Failures raise :class:`~app.dynamics.validate.StateError` with a message naming the joint as the page
does (joint 1 … n) or the vector component (x, y, z); the HTTP layer turns it into 422
``{"detail": …}``, the websocket into an ``error`` message.

The joint limits bound the sliders, not the dynamics: a state beyond them is computed, and
:attr:`State.warnings` says which joint is outside its range (the replies carry them as ``warnings``).

>>> from app.dynamics.library import builtin_robot
>>> puma = builtin_robot("puma560")
>>> parse_state(puma, [0, 0.7854, 3.1416, 0, 0.7854, 0], [0] * 6, [0] * 6).warnings
("joint 3: q = 3.1416 rad is outside the joint's range [-3.927, 0.7854] rad",)
>>> parse_state(puma, [0, 0, 5000, 0, 0, 0], [0] * 6, [0] * 6)
Traceback (most recent call last):
...
app.dynamics.validate.StateError: joint 3: q = 5000 rad is outside the allowed range [-1000, 1000] rad
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from app.dynamics import limits
from app.dynamics.chain import Robot
from app.dynamics.validate import StateError, as_vector
from app.notation import DEFAULT_PARTS, PART_ORDER

AXES = "xyz"


@dataclass(frozen=True)
class State:
    """A validated joint state and its options (SI units; gravity in the root frame, None = the
    robot's own; friction the diagonal of R, None = the robot's own; tool load f_N, n_N in frame {n}).

    ``warnings``: the joints whose q lies outside their range (the state is used all the same)."""

    q: np.ndarray
    qd: np.ndarray
    qdd: np.ndarray
    gravity: np.ndarray | None = None
    friction: np.ndarray | None = None
    f_N: np.ndarray | None = None
    n_N: np.ndarray | None = None
    warnings: tuple[str, ...] = ()


def _check(v: np.ndarray, label, lower: float, upper: float) -> np.ndarray:
    """Every entry finite and in [lower, upper]; ``label(k)`` = (where, name, unit) of entry k."""
    for k, x in enumerate(v):
        where, name, unit = label(k)
        u = f" {unit}" if unit else ""
        if not np.isfinite(x):
            raise StateError(f"{where}: {name} is not a finite number (NaN or infinity)")
        if not lower <= x <= upper:
            raise StateError(
                f"{where}: {name} = {x:.6g}{u} is outside the allowed range [{lower:.6g}, {upper:.6g}]{u}"
            )
    return v


def joint_vector(robot: Robot, name: str, value, bound: float, *, lower: float | None = None) -> np.ndarray:
    """A per-joint vector (``q``, ``qd``, ``qdd``, ``friction``, ``tau``) within ±bound (or
    [lower, bound]); messages count joints as the page does, 1 … n, with the joint's unit."""
    v = as_vector(name, value, robot.dof)
    units = limits.JOINT_UNITS.get(name, ("", ""))
    prismatic = robot.is_prismatic
    label = lambda k: (f"joint {k + 1}", name, units[int(prismatic[k])])  # noqa: E731
    return _check(v, label, -bound if lower is None else lower, bound)


def vector3(name: str, value, bound: float, unit: str) -> np.ndarray:
    """A 3-vector (gravity, tool load) within ±bound; messages name the component x, y, z."""
    return _check(as_vector(name, value, 3), lambda k: (name, AXES[k], unit), -bound, bound)


def limit_warnings(robot: Robot, q: np.ndarray) -> tuple[str, ...]:
    """One sentence per joint whose q lies outside [lower, upper] (beyond LIMIT_TOL)."""
    tol = limits.LIMIT_TOL
    out = []
    for k in np.flatnonzero((q < robot.lower - tol) | (q > robot.upper + tol)):
        u = limits.JOINT_UNITS["q"][int(robot.is_prismatic[k])]
        lo, hi = robot.lower[k], robot.upper[k]
        out.append(f"joint {k + 1}: q = {q[k]:.5g} {u} is outside the joint's range [{lo:.4g}, {hi:.4g}] {u}")
    return tuple(out)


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
    """Check lengths, finiteness and sanity bounds; raise :class:`StateError` with a message on bad
    input. A q beyond the joint limits is kept, with a warning (:func:`limit_warnings`).

    Without ``need_qdd`` q̈ is not read (zero): the direct problem and the simulation compute it."""
    n = robot.dof
    q = joint_vector(robot, "q", q, limits.MAX_Q)
    qd = joint_vector(robot, "qd", qd, limits.MAX_QD)
    qdd_v = joint_vector(robot, "qdd", qdd, limits.MAX_QDD) if need_qdd else np.zeros(n)
    g = None if gravity is None else vector3("gravity", gravity, limits.MAX_GRAVITY, "m/s²")
    R = None
    if friction is not None:
        R = joint_vector(robot, "friction", friction, limits.MAX_FRICTION, lower=0.0)
    f_N = n_N = None
    if tool_load is not None:
        if not isinstance(tool_load, Mapping):
            raise StateError("tool_load must be an object with 'force' and 'moment'")
        f_N = vector3("tool_load.force", tool_load.get("force", [0, 0, 0]), limits.MAX_LOAD, "N")
        n_N = vector3("tool_load.moment", tool_load.get("moment", [0, 0, 0]), limits.MAX_LOAD, "N·m")
    return State(q, qd, qdd_v, g, R, f_N, n_N, limit_warnings(robot, q))


def parse_torque(robot: Robot, tau) -> np.ndarray:
    """τ for the direct problem: one finite number per joint within ±MAX_TAU (N·m or N)."""
    return joint_vector(robot, "tau", tau, limits.MAX_TAU)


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
