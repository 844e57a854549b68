"""Robots from a standard-DH table (the lecture's convention, Kap. VII/VIII).

Joint i turns about (revolute) or slides along (prismatic) ⁱ⁻¹e_z(i-1); frame {i} sits at the distal end
of link i. ``ⁱ⁻¹_iT = Rot_z(θ_i)·Trans_z(d_i)·Trans_x(a_i)·Rot_x(α_i)`` with θ_i = q_i + θ_offset
(revolute) or d_i = q_i + d_offset (prismatic).

A table is a mapping (read from ``robots/<id>/robot.toml`` or sent to ``POST /api/robots``)::

    id = "lecture-2link"; name = "..."; gravity = [0, -9.81, 0]      # m/s², in frame {0}
    [[links]]
    joint = "revolute"; a = 1.0; alpha = 0.0; d = 0.0; theta = 0.0   # m, rad
    lower = -3.14; upper = 3.14                                      # rad or m
    mass = 1.0; com = [-0.5, 0, 0]                                   # kg; ⁱu_Ci in {i}, m
    inertia = [[0,0,0],[0,0,0],[0,0,0]]                              # about the COM, kg·m²
    friction = 0.0                                                   # R_ii
    [poses]
    home = [0.0, 0.0]
"""

from __future__ import annotations

import math
from collections.abc import Mapping

import numpy as np

from .chain import Joint, Link, ModelError, Robot, rot_x, rot_z, transform
from .pin_model import build_pin_model
from .validate import MAX_DOF, check_inertia, check_mass

_LINK_KEYS = {
    "name",
    "joint",
    "a",
    "alpha",
    "alpha_deg",
    "d",
    "theta",
    "theta_deg",
    "lower",
    "upper",
    "velocity",
    "effort",
    "mass",
    "massless",
    "com",
    "inertia",
    "friction",
    "motor",
    "shape",
}


def _num(where: str, key: str, value, default=None) -> float:
    if value is None:
        if default is None:
            raise ModelError(f"{where}: '{key}' is missing")
        return float(default)
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise ModelError(f"{where}: '{key}' must be a number, got {value!r}")
    v = float(value)
    if not math.isfinite(v):
        raise ModelError(f"{where}: '{key}' is not finite ({v})")
    return v


def _vec3(where: str, key: str, value, default=(0.0, 0.0, 0.0)) -> np.ndarray:
    if value is None:
        value = default
    try:
        v = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise ModelError(f"{where}: '{key}' must be 3 numbers") from None
    if v.shape != (3,) or not np.all(np.isfinite(v)):
        raise ModelError(f"{where}: '{key}' must be 3 finite numbers, got {value!r}")
    return v


def dh_fixed_transform(joint: str, a: float, alpha: float, d: float, theta: float) -> np.ndarray:
    """F_i: the part of ⁱ⁻¹_iT that does not depend on q_i (see module docstring)."""
    return transform(rot_z(theta), [0.0, 0.0, d]) @ transform(rot_x(alpha), [a, 0.0, 0.0])


def robot_from_dh(table: Mapping, *, robot_id: str | None = None, motor: bool = False) -> Robot:
    """Build a :class:`Robot` (and its pinocchio model) from a DH table mapping.

    ``motor=True`` adds the reflected motor inertia Jm·G² to M's diagonal and the motor's viscous
    friction B·G² to R, for links that give a ``[links.motor]`` table (Corke's Puma 560 data).
    """
    if not isinstance(table, Mapping):
        raise ModelError("a DH table must be a mapping with a 'links' list")
    rid = str(robot_id or table.get("id") or "dh-robot")
    rows = table.get("links")
    if not isinstance(rows, list) or not rows:
        raise ModelError("the DH table has no 'links' (expected a list with one entry per joint)")
    if len(rows) > MAX_DOF:
        raise ModelError(f"the DH table has {len(rows)} links; at most {MAX_DOF} are supported")
    joints, links, F, dh_rows = [], [], [], []
    for i, row in enumerate(rows, start=1):
        if not isinstance(row, Mapping):
            raise ModelError(f"link {i}: each entry of 'links' must be a table of DH parameters")
        name = str(row.get("name") or f"link{i}")
        where = f"link '{name}' (row {i})"
        unknown = set(row) - _LINK_KEYS
        if unknown:
            raise ModelError(f"{where}: unknown keys {sorted(unknown)}")
        jtype = row.get("joint", "revolute")
        if jtype not in ("revolute", "prismatic"):
            raise ModelError(f"{where}: unsupported joint type {jtype!r} (revolute or prismatic)")
        a = _num(where, "a", row.get("a"), 0.0)
        alpha = (
            math.radians(_num(where, "alpha_deg", row["alpha_deg"]))
            if "alpha_deg" in row
            else _num(where, "alpha", row.get("alpha"), 0.0)
        )
        d = _num(where, "d", row.get("d"), 0.0)
        theta = (
            math.radians(_num(where, "theta_deg", row["theta_deg"]))
            if "theta_deg" in row
            else _num(where, "theta", row.get("theta"), 0.0)
        )
        default_range = math.pi if jtype == "revolute" else 1.0
        lower = _num(where, "lower", row.get("lower"), -default_range)
        upper = _num(where, "upper", row.get("upper"), default_range)
        if not lower < upper:
            raise ModelError(f"{where}: joint limits need lower < upper, got [{lower}, {upper}]")
        massless = bool(row.get("massless", False))
        mass = check_mass(name, row.get("mass"), massless)
        I_c = check_inertia(name, row.get("inertia", np.zeros((3, 3))), massless)
        u_c = _vec3(where, "com", row.get("com"))
        friction = _num(where, "friction", row.get("friction"), 0.0)
        if friction < 0:
            raise ModelError(f"{where}: viscous friction must be ≥ 0, got {friction}")
        armature = 0.0
        motor_row = row.get("motor")
        if motor and isinstance(motor_row, Mapping):
            G = _num(where, "motor.G", motor_row.get("G"), 1.0)
            armature = _num(where, "motor.Jm", motor_row.get("Jm"), 0.0) * G * G
            friction += _num(where, "motor.B", motor_row.get("B"), 0.0) * G * G
        joints.append(
            Joint(
                name=f"joint{i}",
                type=jtype,
                axis=np.array([0.0, 0.0, 1.0]),
                lower=lower,
                upper=upper,
                velocity=_num(where, "velocity", row.get("velocity"), 10.0),
                effort=_num(where, "effort", row.get("effort"), 1000.0),
                friction=friction,
                armature=armature,
            )
        )
        links.append(Link(name=name, mass=mass, u_c=u_c, I_c=I_c, massless=massless))
        F.append(dh_fixed_transform(jtype, a, alpha, d, theta))
        dh_rows.append(
            {"joint": jtype, "a": a, "alpha": alpha, "d": d, "theta": theta, "shape": row.get("shape")}
        )
    n = len(joints)
    lo = np.array([j.lower for j in joints])
    hi = np.array([j.upper for j in joints])
    poses = {"zero": np.zeros(n)} if np.all((lo <= 0) & (hi >= 0)) else {}
    for key, val in dict(table.get("poses") or {}).items():
        q = np.asarray(val, dtype=float)
        if q.shape != (n,) or not np.all(np.isfinite(q)):
            raise ModelError(f"pose '{key}' must have {n} finite entries")
        if np.any(q < lo - 1e-9) or np.any(q > hi + 1e-9):
            raise ModelError(f"pose '{key}' is outside the joint limits")
        poses[str(key)] = q
    if not poses:
        poses["middle"] = 0.5 * (lo + hi)
    gravity = _vec3("robot", "gravity", table.get("gravity"), (0.0, 0.0, -9.81))
    desc = table.get("description") or {}
    robot = Robot(
        id=rid,
        name=str(table.get("name") or rid),
        source="dh",
        joints=tuple(joints),
        links=tuple(links),
        F=np.array(F),
        T_base=np.eye(4),
        gravity=gravity,
        poses=poses,
        description={k: str(v) for k, v in desc.items()} if isinstance(desc, Mapping) else {},
        dh=dh_rows,
        meta={"motor": motor},
    )
    robot.pin_model = build_pin_model(robot)
    return robot
