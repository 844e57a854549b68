"""The scales of the torque arcs (:mod:`app.viewer.overlays`): one 1-2-5 scale per part, or one common scale.

A scale ``s_τ`` is N·m per quarter turn (90°) of arc for revolute joints, ``s_f`` N per ℓ_ref of arrow for
prismatic ones. ``"part"``: the smallest 1-2-5 number with which the part's largest |value| sweeps at most
:data:`AUTO_ANGLE` (so at least 96°) or :data:`PRISMATIC_AUTO`·ℓ_ref; ``"common"``: τ_ref/2 per 90°
(τ_ref the robot's largest gravity torque) and f_ref per ℓ_ref, the same for every part.

>>> [nice_ceil(x) for x in (0.0, 0.8, 1.0, 1.3, 3.7, 19.0, 0.0041)]
[0.0, 1.0, 1.0, 2.0, 5.0, 20.0, 0.005]
>>> nice_ceil_array(np.array([0.0, 0.8, 3.7, 19.0])).tolist()
[0.0, 1.0, 5.0, 20.0]
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from app.notation import PART_ORDER

QUARTER = 0.5 * math.pi  # the angle of one scale unit s_τ
AUTO_ANGLE = math.radians(240.0)  # "part" scale: the largest |value| of a part sweeps at most this
PRISMATIC_AUTO = 2.0  # "part" scale: the longest prismatic arrow, in units of ℓ_ref
SCALE_MODES = ("part", "common")


def nice_ceil(x: float) -> float:
    """The smallest number 1, 2 or 5 · 10^k that is ≥ ``x`` (0 for x ≤ 0)."""
    if not x > 0.0 or not math.isfinite(x):
        return 0.0
    e = math.floor(math.log10(x))
    for m in (1.0, 2.0, 5.0, 10.0):
        v = m * 10.0**e
        if v >= x * (1.0 - 1e-12):
            return float(f"{v:.12g}")
    return 10.0 ** (e + 1)  # pragma: no cover - unreachable


class Scales(NamedTuple):
    """The scales of the parts (P,) in PART_ORDER: ``torque`` N·m per quarter turn (90°) of arc,
    ``force`` N per ℓ_ref of arrow; ``mode`` "part" or "common"."""

    mode: str
    torque: np.ndarray
    force: np.ndarray


def scale_rows(arcs) -> dict:
    """The scales ``arcs`` (:class:`~app.viewer.overlays.TorqueArcs`) were drawn with, JSON-ready:
    ``{"mode", "parts": {part: {"torque": N·m per 90°, "force": N per ℓ_ref}}}`` (the legend's)."""
    return {
        "mode": arcs.scales.mode,
        "parts": {
            part: {"torque": float(arcs.scales.torque[k]), "force": float(arcs.scales.force[k])}
            for k, part in enumerate(PART_ORDER)
        },
    }


def nice_ceil_array(x: np.ndarray) -> np.ndarray:
    """:func:`nice_ceil` element-wise (0 where x ≤ 0)."""
    x = np.asarray(x, dtype=float)
    pos = x > 0.0
    safe = np.where(pos, x, 1.0)
    p = 10.0 ** np.floor(np.log10(safe))
    m = safe / p * (1.0 - 1e-12)
    nice = np.where(m <= 1.0, 1.0, np.where(m <= 2.0, 2.0, np.where(m <= 5.0, 5.0, 10.0))) * p
    return np.where(pos, nice, 0.0)


def part_scales(layout, v: np.ndarray, mode: str = "part") -> Scales:
    """The scales for the values ``v`` (P, n) of ``layout`` (an :class:`~app.viewer.overlays.OverlayLayout`):
    see the module docstring. In "part" mode a part whose
    values are all zero (or that has no joint of a kind) keeps the common scale."""
    if mode not in SCALE_MODES:
        raise ValueError(f"unknown scale mode {mode!r}; expected one of {list(SCALE_MODES)}")
    P = len(PART_ORDER)
    torque = np.full(P, nice_ceil(0.5 * layout.torque_ref))  # common: τ_ref ≈ half a turn
    force = np.full(P, nice_ceil(layout.force_ref))  # f_ref ≈ ℓ_ref
    if mode == "part":
        a = np.abs(v)
        pri = layout.prismatic
        top_t = np.where(pri, 0.0, a).max(axis=1)
        top_f = np.where(pri, a, 0.0).max(axis=1)
        torque = np.where(top_t > 1e-9, nice_ceil_array(top_t * (QUARTER / AUTO_ANGLE)), torque)
        force = np.where(top_f > 1e-9, nice_ceil_array(top_f / PRISMATIC_AUTO), force)
    return Scales(mode, torque, force)
