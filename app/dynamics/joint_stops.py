"""What a simulation does at a joint's limits (the lab's switch): stop there, or wrap a revolute angle.

* ``"stop"`` — an end stop: a joint that would pass ``lower``/``upper`` (rad or m) is set back onto the
  limit and its velocity towards the outside is set to zero (an inelastic stop; the energy this
  takes is booked as lost by the simulation, like friction).
* ``"wrap"`` — a revolute joint whose range spans a full turn (upper − lower ≥ 2π, or unlimited) is
  wrapped into [lower, lower + 2π) (the same pose: every quantity of the robot is 2π-periodic in it);
  any other joint stops as above.
* ``"off"`` — neither: the state may leave the limits (the plain equation of motion).

>>> import numpy as np
>>> lo, hi = np.array([-1.0, -np.pi]), np.array([1.0, np.pi])
>>> r = enforce("stop", lo, hi, np.array([True, True]), np.array([1.2, 0.0]), np.array([2.0, 1.0]))
>>> r.q.tolist(), r.qd.tolist(), r.at_limit.tolist()
([1.0, 0.0], [0.0, 1.0], [True, False])
>>> r = enforce("wrap", lo, hi, np.array([True, True]), np.array([0.0, 4.0]), np.array([0.0, 1.0]))
>>> round(float(r.q[1]), 6), r.qd.tolist(), r.at_limit.tolist()
(-2.283185, [0.0, 1.0], [False, False])
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import numpy as np

from .validate import SimulationError

LimitMode = Literal["stop", "wrap", "off"]
LIMIT_MODES: tuple[str, ...] = ("stop", "wrap", "off")
TWO_PI = 2.0 * np.pi


@dataclass(frozen=True)
class Stopped:
    """θ, θ̇ after the limits (rad or m, rad/s or m/s); ``at_limit``: the joints resting on a stop."""

    q: np.ndarray
    qd: np.ndarray
    at_limit: np.ndarray
    changed_qd: bool


def check_mode(mode) -> str:
    if mode not in LIMIT_MODES:
        raise SimulationError(f"limits must be one of {LIMIT_MODES}, got {mode!r}")
    return mode


def wrappable(lower: np.ndarray, upper: np.ndarray, revolute: np.ndarray) -> np.ndarray:
    """The joints ``"wrap"`` wraps: revolute with a range of at least one full turn (or unlimited)."""
    span = np.where(np.isfinite(lower) & np.isfinite(upper), upper - lower, np.inf)
    return revolute & (span >= TWO_PI - 1e-9)


def enforce(
    mode: str, lower: np.ndarray, upper: np.ndarray, revolute: np.ndarray, q: np.ndarray, qd: np.ndarray
) -> Stopped:
    """Apply ``mode`` to the state (θ, θ̇); ``revolute`` marks the revolute joints (bool per joint)."""
    q, qd = np.array(q, dtype=float), np.array(qd, dtype=float)
    none = np.zeros(q.shape, dtype=bool)
    if mode == "off":
        return Stopped(q, qd, none, False)
    stops = np.ones(q.shape, dtype=bool)
    if mode == "wrap":
        wrap = wrappable(lower, upper, revolute)
        base = np.where(np.isfinite(lower), lower, -np.pi)
        q[wrap] = base[wrap] + np.mod(q[wrap] - base[wrap], TWO_PI)
        stops = ~wrap
    low = stops & (q <= lower)
    high = stops & (q >= upper)
    q = np.where(low, lower, np.where(high, upper, q))
    outward = (low & (qd < 0)) | (high & (qd > 0))
    if outward.any():
        qd = np.where(outward, 0.0, qd)
    return Stopped(q, qd, low | high, bool(outward.any()))
