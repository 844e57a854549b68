"""The geometry of the viewer's overlays, as numpy arrays: torque arcs and arrows, frames, the u vectors.

No viser here (nor any other drawing library): :mod:`app.viewer.scene` turns these arrays into viser
nodes, and a notebook view (meshcat, matplotlib) can draw the same arrays. Every point and direction
is in the world frame (the robot's root frame, m) unless a name says "local" (then: in pinocchio's
joint frame, the node the piece hangs on). Torques are N·m (revolute joints), forces N (prismatic).

Torque overlays (lecture eq. 8.1 parts):

* revolute joint i: an arc about the joint axis, centred at the origin of frame {i-1}, starting at the
  direction of x_i (projected into the plane normal to the axis); swept angle = 90°·τ/s_τ (s_τ: the
  part's scale, N·m per quarter turn), signed by the right-hand rule about the axis, saturated at
  :data:`MAX_ANGLE` = 270° (never a full circle: a saturated arc ends in an enlarged arrowhead with two
  ticks before it);
* prismatic joint i: an arrow parallel to the axis, starting next to the origin of frame {i-1};
  length = ℓ_ref·f/s_f (ℓ_ref = 0.2·size, m; s_f: N per ℓ_ref), saturated at :data:`PRISMATIC_MAX`·ℓ_ref;
* each part has its own radius (the total outermost), the same for every joint, and its own dash
  pattern (notation.json ``dash``, in units of :data:`DASH_UNIT`·size of arc length): with the
  colour-blind-safe colours a second cue that tells the parts apart.

Scales (:func:`part_scales`), switchable per scene:

* ``"part"`` (default): each part its own scale, the smallest 1-2-5 number with which the part's largest
  |value| sweeps at most 240° (:mod:`app.viewer.scales`) (so at least 96°): Coriolis 0.8 N·m next to 19 N·m
  of gravity is as readable as the gravity; non-zero values below that get at least the arc of
  1.5 arrowheads (:func:`min_angles`), so that no non-zero part vanishes;
* ``"common"``: one scale for all parts, from τ_ref (f_ref), the largest gravity torque (force) of the
  robot over its named poses and a few seeded random poses (:func:`torque_references`): the heaviest
  static load sweeps about half a turn; parts compare by arc length, and the legend shows the scale bar.

Use: ``layout = OverlayLayout.from_robot(robot)`` once; per state, with pinocchio's joint poses oMi as
``R`` (n+1, 3, 3) and ``t`` (n+1, 3): ``axes = joint_axes(layout, R, t)``,
``arcs = torque_arcs(layout, axes, {"gravity": g, …}, shown={"gravity"})`` and
``arc_segments(layout, axes, arcs, rows)`` for the line segments of the parts ``rows``.

>>> import math
>>> MAX_ANGLE == math.radians(270.0), SEGMENTS_PER_JOINT
(True, 42)
>>> (quat_z_to(np.array([[0.0, 0.0, 1.0], [1.0, 0.0, 0.0]])) + 0.0).round(4).tolist()  # wxyz
[[1.0, 0.0, 0.0, 0.0], [0.7071, 0.0, 0.7071, 0.0]]
>>> bases, direction, head = arrow_geometry(np.zeros((1, 3)), np.array([[0.0, 0.0, 0.5]]), head_length=0.1)
>>> bases.tolist(), head.tolist()
([[0.0, 0.0, 0.4]], [0.1])
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np

from app.dynamics.chain import Robot
from app.notation import DASHES, PART_ORDER, PARTS

from .scales import QUARTER, Scales, part_scales

ARC_SEGMENTS = 40  # segments per arc (shaft): shorter than a dash unit even on the longest arc
SEGMENTS_PER_JOINT = ARC_SEGMENTS + 2  # + two saturation ticks
MAX_ANGLE = math.radians(270.0)  # rad, the longest arc (saturated beyond)
PRISMATIC_MAX = 2.5  # saturation length in units of ℓ_ref
DASH_UNIT = 0.0275  # one unit of the dash patterns (2.5 × the arcs' thickness), in units of the size
#: the saturated arrowheads are drawn this much larger than the normal ones (besides the two ticks)
SATURATED_HEAD = 1.6


def robot_size(robot: Robot) -> float:
    """A characteristic length of the robot (m): the summed lengths of the fixed offsets F_i plus the
    largest prismatic stroke, at least 0.1 m. The viewer scales its shapes and overlays by it."""
    length = float(np.sum(np.linalg.norm(robot.F[:, :3, 3], axis=1)))
    for j in robot.joints:
        if j.type == "prismatic":
            length += max(abs(j.lower), abs(j.upper))
    return max(length, 0.1)


def quat_z_to(d: np.ndarray) -> np.ndarray:
    """Quaternions (w, x, y, z) that turn e_z onto the unit vectors ``d`` (N, 3)."""
    d = np.asarray(d, dtype=float)
    q = np.empty((len(d), 4))
    q[:, 0] = 1.0 + d[:, 2]
    q[:, 1] = -d[:, 1]
    q[:, 2] = d[:, 0]
    q[:, 3] = 0.0
    flip = q[:, 0] < 1e-9  # d = −e_z: half a turn about x
    q[flip] = (0.0, 1.0, 0.0, 0.0)
    return q / np.linalg.norm(q, axis=1, keepdims=True)


def perpendicular(axis: np.ndarray, hints: Iterable[np.ndarray]) -> np.ndarray:
    """The first hint projected into the plane normal to the unit vector ``axis`` that is not (nearly)
    parallel to it, normalised (e_x, then e_y, if no hint will do)."""
    for h in [*hints, np.array([1.0, 0.0, 0.0]), np.array([0.0, 1.0, 0.0])]:
        v = h - (h @ axis) * axis
        norm = np.linalg.norm(v)
        if norm > 0.2:
            return v / norm
    raise AssertionError("unreachable: x or y is never parallel to a unit axis")


def arrow_geometry(starts: np.ndarray, vectors: np.ndarray, head_length: float):
    """Arrows from ``starts`` (N, 3) along ``vectors`` (N, 3), m: (shaft ends = head bases (N, 3), unit
    directions (N, 3; e_z for zero vectors), head lengths (N,): ``head_length``, shorter for short arrows).
    The head's tip is at ``starts + vectors``."""
    length = np.linalg.norm(vectors, axis=1)
    safe = np.where(length > 1e-12, length, 1.0)
    direction = np.where(length[:, None] > 1e-12, vectors / safe[:, None], np.array([0.0, 0.0, 1.0]))
    head = np.minimum(length, head_length)
    bases = starts + vectors - direction * head[:, None]
    return bases, direction, head


def torque_references(robot: Robot) -> tuple[float, float]:
    """τ_ref (N·m), f_ref (N): the largest |gravity torque| of a revolute (|force| of a prismatic) joint
    over the named poses, the zero pose and 16 seeded random poses (pinocchio's g(q)); for a robot
    without such joints or load, 9.81·m_total·size/2 and 9.81·m_total."""
    import pinocchio as pin  # only here: the rest of the module is numpy

    model = robot.pin_model
    data = model.createData()
    lo = np.maximum(robot.lower, -math.pi)
    hi = np.minimum(robot.upper, math.pi)
    rng = np.random.default_rng(0)
    poses = [np.asarray(p, dtype=float) for p in robot.poses.values()]
    poses += [np.clip(np.zeros(robot.dof), lo, hi)] + [rng.uniform(lo, hi) for _ in range(16)]
    g = np.array([np.abs(pin.computeGeneralizedGravity(model, data, q)) for q in poses])
    pri = np.asarray(robot.is_prismatic, dtype=bool)
    rev = ~pri
    total_mass = sum(lk.mass for lk in robot.links) or 1.0
    t_ref = float(g[:, rev].max()) if rev.any() else 0.0
    f_ref = float(g[:, pri].max()) if pri.any() else 0.0
    if t_ref < 1e-6:
        t_ref = 9.81 * total_mass * 0.5 * robot_size(robot)
    if f_ref < 1e-6:
        f_ref = 9.81 * total_mass
    return t_ref, f_ref


@dataclass(frozen=True)
class OverlayLayout:
    """What the overlays of one robot need that does not change with the state (lengths in m).

    Per joint i = 1 … n (row i-1): ``prismatic``; ``axis_local`` (the joint axis in joint frame i);
    ``e1_local`` (where an arc starts: x_i projected normal to the axis, in joint frame i);
    ``origin_local`` (the origin of frame {i-1} in joint frame i-1: pinocchio's jointPlacement_i);
    ``F`` (4×4, frame {i} in joint frame i); ``u_c_local`` (C_i in joint frame i). Per part (in
    :data:`app.notation.PART_ORDER`, total first): ``radii``. Sizes: ``thickness`` of the arcs,
    ``head_radius``/``head_length`` of the cones; ``torque_ref`` (N·m), ``force_ref`` (N) and
    ``prismatic_ref_length`` ℓ_ref (m) scale the values.
    """

    n: int
    size: float
    prismatic: np.ndarray
    axis_local: np.ndarray
    e1_local: np.ndarray
    origin_local: np.ndarray
    F: np.ndarray
    u_c_local: np.ndarray
    T_base: np.ndarray
    torque_ref: float
    force_ref: float
    prismatic_ref_length: float
    radii: np.ndarray
    thickness: float
    head_radius: float
    head_length: float

    @classmethod
    def from_robot(cls, robot: Robot, torque_ref: float | None = None, force_ref: float | None = None):
        """The layout of ``robot`` (which needs its pinocchio model); ``torque_ref``/``force_ref``
        override :func:`torque_references` when given (and non-zero)."""
        if robot.pin_model is None:
            raise ValueError(f"robot '{robot.id}' has no pinocchio model")
        n, L = robot.dof, robot_size(robot)
        F = np.asarray(robot.F, dtype=float)
        axis = np.array([np.asarray(j.axis, dtype=float) for j in robot.joints])
        e1 = np.array([perpendicular(axis[i], (F[i, :3, 0], F[i, :3, 1], F[i, :3, 3])) for i in range(n)])
        placements = robot.pin_model.jointPlacements
        t_ref, f_ref = (None, None) if torque_ref and force_ref else torque_references(robot)
        P = len(PART_ORDER)
        return cls(
            n=n,
            size=L,
            prismatic=np.asarray(robot.is_prismatic, dtype=bool).copy(),
            axis_local=axis,
            e1_local=e1,
            origin_local=np.array([placements[i].translation for i in range(1, n + 1)]),
            F=F,
            u_c_local=np.array([F[i, :3, :3] @ robot.links[i].u_c + F[i, :3, 3] for i in range(n)]),
            T_base=np.asarray(robot.T_base, dtype=float),
            torque_ref=float(torque_ref) if torque_ref else t_ref,
            force_ref=float(force_ref) if force_ref else f_ref,
            prismatic_ref_length=0.2 * L,
            radii=np.array([0.085 * L + 0.026 * L * (P - 1 - k) for k in range(P)]),  # total outermost
            thickness=0.011 * L,
            head_radius=0.021 * L,
            head_length=0.042 * L,
        )


class JointAxes(NamedTuple):
    """Joint i's axis in the world at one state (row i-1, i = 1 … n): ``centre`` the origin of frame
    {i-1} (m), ``axis`` the unit joint axis, ``e1`` where arcs start, ``e2`` = axis × e1."""

    centre: np.ndarray
    axis: np.ndarray
    e1: np.ndarray
    e2: np.ndarray


def joint_axes(layout: OverlayLayout, R: np.ndarray, t: np.ndarray) -> JointAxes:
    """The joint axes from pinocchio's joint poses oMi (``R`` (n+1, 3, 3), ``t`` (n+1, 3), world)."""
    centre = np.einsum("nij,nj->ni", R[:-1], layout.origin_local) + t[:-1]
    axis = np.einsum("nij,nj->ni", R[1:], layout.axis_local)
    e1 = np.einsum("nij,nj->ni", R[1:], layout.e1_local)
    return JointAxes(centre, axis, e1, np.cross(axis, e1))


class TorqueArcs(NamedTuple):
    """The torque overlays at one state, shape (P, n) per part (PART_ORDER) and joint unless noted.

    ``values`` (N·m or N; 0 where missing), ``have`` (P,) and ``visible`` (P,: given and switched on),
    ``angle`` (signed rad, revolute), ``length`` (signed m, prismatic), ``saturated``, ``sign`` (±1),
    ``end`` (P, n, 3: where the arrowhead's base sits, m), ``tangent`` (P, n, 3: the head's unit
    direction), ``head_scale`` (the cone's scale: 0 … 1 in steps of 1/8, :data:`SATURATED_HEAD` when
    saturated; 0 for hidden parts), ``scales`` (:class:`Scales` the angles were drawn with).
    """

    values: np.ndarray
    have: np.ndarray
    visible: np.ndarray
    angle: np.ndarray
    length: np.ndarray
    saturated: np.ndarray
    sign: np.ndarray
    end: np.ndarray
    tangent: np.ndarray
    head_scale: np.ndarray
    scales: Scales


def min_angles(layout: OverlayLayout) -> np.ndarray:
    """(P,) rad: the least arc of a non-zero value in "part" mode, 1.5 arrowheads long on the part's ring
    (at most 60°); a prismatic arrow's least length is 1.5 arrowheads."""
    return np.minimum(1.5 * layout.head_length / layout.radii, math.radians(60.0))


def torque_arcs(
    layout: OverlayLayout,
    axes: JointAxes,
    values: Mapping[str, np.ndarray],
    shown: Iterable[str],
    mode: str = "part",
) -> TorqueArcs:
    """Angles, lengths, saturation and arrowheads of every part in ``values`` ({part: n values}),
    scaled as ``mode`` says (:func:`part_scales`)."""
    n, centre, axis, e1, e2 = layout.n, *axes
    shown = set(shown)
    v = np.array([values.get(p, np.zeros(n)) for p in PART_ORDER])  # (P, n)
    have = np.array([p in values for p in PART_ORDER])
    visible = np.array([p in shown for p in PART_ORDER]) & have
    scales = part_scales(layout, v, mode)
    t_scale = np.where(scales.torque > 0, scales.torque, 1.0)[:, None]
    f_scale = np.where(scales.force > 0, scales.force, 1.0)[:, None]
    raw_angle = QUARTER * v / t_scale
    ref_len = layout.prismatic_ref_length
    raw_len = ref_len * v / f_scale
    if mode == "part":  # no non-zero value vanishes: at least the arc (shaft) of 1.5 arrowheads
        nonzero = np.abs(v) > np.maximum(1e-9, 1e-3 * np.where(layout.prismatic, f_scale, t_scale))
        least = min_angles(layout)[:, None]
        raw_angle = np.where(nonzero, np.sign(v) * np.maximum(np.abs(raw_angle), least), raw_angle)
        least_len = 1.5 * layout.head_length
        raw_len = np.where(nonzero, np.sign(v) * np.maximum(np.abs(raw_len), least_len), raw_len)
    angle = np.clip(raw_angle, -MAX_ANGLE, MAX_ANGLE)
    length = np.clip(raw_len, -PRISMATIC_MAX * ref_len, PRISMATIC_MAX * ref_len)
    prismatic = layout.prismatic
    saturated = np.where(prismatic, np.abs(raw_len) > PRISMATIC_MAX * ref_len, np.abs(raw_angle) > MAX_ANGLE)
    radius = layout.radii[:, None]  # (P, 1)
    sign = np.where(v >= 0.0, 1.0, -1.0)
    cos, sin = np.cos(angle)[..., None], np.sin(angle)[..., None]
    pri = prismatic[None, :, None]
    end = np.where(
        pri,
        centre + radius[..., None] * e1 + length[..., None] * axis,
        centre + radius[..., None] * (cos * e1 + sin * e2),
    )  # (P, n, 3)
    tangent = sign[..., None] * np.where(pri, axis, cos * e2 - sin * e1)
    # heads shrink with short arcs/shafts instead of piling up as beads at near-zero torques (in steps
    # of 1/8, so that a viewer need only resend the scales when a step changes); saturated: enlarged
    drawn = np.where(prismatic, np.abs(length), np.abs(angle) * radius)
    head = np.round(8.0 * np.clip(drawn / layout.head_length, 0.0, 1.0)) / 8.0
    head = np.where(saturated, SATURATED_HEAD, head) * visible[:, None]
    return TorqueArcs(v, have, visible, angle, length, saturated, sign, end, tangent, head, scales)


_DASH_SAMPLES = 240  # the patterns as lookup tables over one period each


def _dash_tables() -> tuple[np.ndarray, np.ndarray]:
    """(P,) periods (dash units) and (P, _DASH_SAMPLES) on/off tables of the parts' patterns."""
    periods = np.ones(len(PART_ORDER))
    tables = np.ones((len(PART_ORDER), _DASH_SAMPLES), dtype=bool)
    for k, part in enumerate(PART_ORDER):
        pattern = DASHES.get(part, ())
        if pattern:
            edges = np.cumsum(pattern)
            periods[k] = edges[-1]
            phase = (np.arange(_DASH_SAMPLES) + 0.5) / _DASH_SAMPLES * edges[-1]
            tables[k] = np.searchsorted(edges, phase, side="right") % 2 == 0  # even slots: dashes
    return periods, tables


_DASH_PERIOD, _DASH_TABLE = _dash_tables()


def dash_on(layout: OverlayLayout, rows: np.ndarray, drawn: np.ndarray) -> np.ndarray:
    """(V, n, ARC_SEGMENTS) bool: which segments of the arcs (shafts) of the parts ``rows`` are drawn,
    by each part's dash pattern (:data:`app.notation.DASHES`) over the arc length at the segment's
    middle; ``drawn`` (V, n): the arcs' lengths (m)."""
    s = drawn[..., None] * ((np.arange(ARC_SEGMENTS) + 0.5) / (ARC_SEGMENTS * DASH_UNIT * layout.size))
    period = _DASH_PERIOD[rows][:, None, None]
    idx = (np.mod(s, period) * (_DASH_SAMPLES / period)).astype(np.intp)
    np.minimum(idx, _DASH_SAMPLES - 1, out=idx)
    return _DASH_TABLE[rows[:, None, None], idx]


_S = np.linspace(0.0, 1.0, ARC_SEGMENTS + 1)


def arc_segments(layout: OverlayLayout, axes: JointAxes, arcs: TorqueArcs, rows: np.ndarray) -> np.ndarray:
    """Line segments (len(rows), n·SEGMENTS_PER_JOINT, 2, 3) of the parts ``rows`` (indices into
    PART_ORDER): per joint the arc (or the prismatic shaft) in ARC_SEGMENTS pieces, then two saturation
    ticks. Unused segments (ticks unless saturated; arcs too short to read) collapse onto the joint's
    origin, inside its housing or link mesh."""
    n, K, V = layout.n, ARC_SEGMENTS, len(rows)
    centre, axis, e1, e2 = axes
    r = layout.radii[rows][:, None, None, None]  # (V, 1, 1, 1)
    theta = (arcs.angle[rows][:, :, None] * _S)[..., None]  # (V, n, K+1, 1)
    pts = centre[None, :, None] + r * (np.cos(theta) * e1[None, :, None] + np.sin(theta) * e2[None, :, None])
    pri = np.flatnonzero(layout.prismatic)
    if pri.size:  # shafts parallel to the axis, beside the origin of {i-1}
        stroke = (arcs.length[rows][:, pri, None] * _S)[..., None]
        pts[:, pri] = (centre[None, pri, None] + r * e1[None, pri, None]) + stroke * axis[None, pri, None]
    segs = np.empty((V, n, SEGMENTS_PER_JOINT, 2, 3))
    segs[:, :, :K, 0] = pts[:, :, :-1]
    segs[:, :, :K, 1] = pts[:, :, 1:]
    segs[:, :, K:] = centre[None, :, None, None, :]  # (a zero-length segment still shows as a dot)
    sat = arcs.saturated[rows]
    if sat.any():
        _ticks(layout, segs, rows, sat, axes, arcs)
    drawn = np.where(layout.prismatic, np.abs(arcs.length[rows]), np.abs(arcs.angle[rows]) * r[:, :, 0, 0])
    gaps = ~dash_on(layout, rows, drawn)  # (V, n, K): the gaps of the dash patterns
    np.copyto(segs[:, :, :K], centre[None, :, None, None, :], where=gaps[..., None, None])
    tiny = drawn < 0.25 * layout.head_length
    if tiny.any():
        segs[tiny] = np.broadcast_to(centre[None], (V, n, 3))[tiny][:, None, None, :]
    return segs.reshape(V, -1, 2, 3)


def _ticks(layout: OverlayLayout, segs, rows, sat, axes: JointAxes, arcs: TorqueArcs) -> None:
    """Two short bars across the arc (shaft) just behind the arrowhead of every saturated entry."""
    K, half = ARC_SEGMENTS, 0.7 * layout.head_radius
    centre, _, e1, e2 = axes
    v_idx, j_idx = np.nonzero(sat)
    part = rows[v_idx]
    r = layout.radii[part][:, None]
    pri = layout.prismatic[j_idx][:, None]
    for k, back in enumerate((SATURATED_HEAD + 0.3, SATURATED_HEAD + 0.9)):
        gap = back * layout.head_length
        th = (arcs.angle[part, j_idx] - arcs.sign[part, j_idx] * gap / r[:, 0])[:, None]
        radial = np.cos(th) * e1[j_idx] + np.sin(th) * e2[j_idx]
        pos = np.where(
            pri, arcs.end[part, j_idx] - arcs.tangent[part, j_idx] * gap, centre[j_idx] + r * radial
        )
        across = np.where(pri, e1[j_idx], radial)
        segs[v_idx, j_idx, K + k, 0] = pos - half * across
        segs[v_idx, j_idx, K + k, 1] = pos + half * across


def arc_rows(layout: OverlayLayout, axes: JointAxes, arcs: TorqueArcs) -> dict[str, list[dict]]:
    """The overlays as plain JSON-ready data: ``rows[part][i]`` for joint i (0-based) with ``type``,
    ``centre`` (origin of frame {i}, 1-based {i-1}), ``axis``, ``start_direction``, ``radius``, ``value``
    (None if not given), ``saturated``, ``end``, ``colour``, ``dash``, ``scale`` (N·m per 90° of arc, or
    N per ℓ_ref), ``head_scale``, ``drawn_length`` (m of arc or shaft) and ``angle`` (rad) or ``length`` (m).
    """
    out: dict[str, list[dict]] = {}
    for k, part in enumerate(PART_ORDER):
        rows = []
        for i in range(layout.n):
            pri = bool(layout.prismatic[i])
            drawn = abs(arcs.length[k, i]) if pri else abs(arcs.angle[k, i]) * layout.radii[k]
            row = {
                "joint": i,
                "type": "prismatic" if layout.prismatic[i] else "revolute",
                "centre": axes.centre[i].tolist(),
                "axis": axes.axis[i].tolist(),
                "start_direction": axes.e1[i].tolist(),
                "radius": float(layout.radii[k]),
                "value": float(arcs.values[k, i]) if arcs.have[k] else None,
                "saturated": bool(arcs.saturated[k, i]),
                "end": arcs.end[k, i].tolist(),
                "colour": PARTS[part].colour,
                "dash": list(DASHES.get(part, ())),
                "scale": float(arcs.scales.force[k] if pri else arcs.scales.torque[k]),
                "head_scale": float(arcs.head_scale[k, i]),
                "drawn_length": float(drawn),
            }
            if layout.prismatic[i]:
                row["length"] = float(arcs.length[k, i])
            else:
                row["angle"] = float(arcs.angle[k, i])
            rows.append(row)
        out[part] = rows
    return out


# ------------------------------------------------------------------------------ frames and u vectors


def origins_and_coms(layout: OverlayLayout, R: np.ndarray, t: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """World origins of the lecture frames {0} … {n} (n+1, 3) and centres of mass C_1 … C_n (n, 3)."""
    origins = np.empty((layout.n + 1, 3))
    origins[0] = layout.T_base[:3, 3]
    origins[1:] = np.einsum("nij,nj->ni", R[1:], layout.F[:, :3, 3]) + t[1:]
    coms = np.einsum("nij,nj->ni", R[1:], layout.u_c_local) + t[1:]
    return origins, coms


def link_vectors(layout: OverlayLayout) -> list[tuple[int, list[tuple[str, int]], np.ndarray, np.ndarray]]:
    """The u vectors fixed in joint frame i (i = 1 … n): ``(i, [(kind, index), …], starts, vectors)``
    (local, m). ⁱ⁻¹u_i (kind ``u_next``, index i-1) from the origin of {i-1} to that of {i}, when joint
    i is revolute (its joint frame keeps the origin of {i-1}); ⁱu_Ci (``u_c``, index i) from the origin
    of {i} to C_i. ⁱ⁻¹u_i across a prismatic joint moves in joint frame i: :func:`origins_and_coms`."""
    out = []
    for i in range(1, layout.n + 1):
        items, starts, vecs = [], [], []
        o = layout.F[i - 1, :3, 3]
        if not layout.prismatic[i - 1]:
            items.append(("u_next", i - 1))
            starts.append(np.zeros(3))
            vecs.append(o)
        items.append(("u_c", i))
        starts.append(o)
        vecs.append(layout.u_c_local[i - 1] - o)
        out.append((i, items, np.array(starts), np.array(vecs)))
    return out


def u_label_positions(layout: OverlayLayout) -> tuple[np.ndarray, np.ndarray]:
    """Where the labels of ⁱu_{i+1} and ⁱ⁺¹u_C(i+1) sit in joint frame i+1 (row i = 0 … n-1, m): the middle
    of ⁱu_{i+1} (its tip, origin i+1, across a prismatic joint) and the middle of ⁱ⁺¹u_C(i+1)."""
    o = layout.F[:, :3, 3]
    u_next = np.where(layout.prismatic[:, None], o, 0.5 * o)
    return u_next, 0.5 * (o + layout.u_c_local)


def frame_label_texts(layout: OverlayLayout, size: float) -> list[str]:
    """The labels of the lecture frames {0} … {n}: "{i}", but frames whose origins coincide in every
    pose (ⁱu_{i+1} = 0 across a revolute joint, as at a spherical wrist) share one label "{4} {5} {6}"
    on the first of them (the others get none), so that the labels do not lie on top of each other.

    ``size``: the robot's size (m); origins closer than 1e-6 of it count as one.
    """
    n = len(layout.prismatic)
    o = layout.F[:, :3, 3]
    same_as_next = [
        (not bool(layout.prismatic[i])) and float(np.linalg.norm(o[i])) < 1e-6 * size for i in range(n)
    ]
    texts = [f"{{{i}}}" for i in range(n + 1)]
    i = 0
    while i <= n:
        j = i
        while j < n and same_as_next[j]:
            j += 1
        if j > i:
            texts[i] = " ".join(f"{{{k}}}" for k in range(i, j + 1))
            for k in range(i + 1, j + 1):
                texts[k] = ""
        i = j + 1
    return texts
