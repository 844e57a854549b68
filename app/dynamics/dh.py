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
    [links.motor]                                                    # optional (Corke's motor data)
    Jm = 200e-6; G = -62.6111; B = 1.48e-3                           # kg·m², 1, N·m·s/rad (motor side)
    [poses]
    home = [0.0, 0.0]

Peter Corke's names (Robotics Toolbox ``DHLink``) are accepted as he writes them: ``m`` (mass), ``r``
(com), ``I`` (inertia: 3×3, Ixx Iyy Izz, or Ixx Iyy Izz Ixy Iyz Ixz), ``qlim`` = [lower, upper],
``offset`` (added to the joint variable), ``sigma`` (0 revolute, 1 prismatic), and the motor data
``Jm``, ``G``, ``B``, ``Tc`` on the link itself. ``mdh`` (modified DH) and ``flip`` are refused.
"""

from __future__ import annotations

import math
from collections.abc import Mapping

import numpy as np

from . import limits
from .chain import Joint, Link, ModelError, Robot, rot_x, rot_z, transform
from .pin_model import build_pin_model
from .validate import MAX_DOF, check_inertia, check_mass

#: the lecture's keys of a link row, and Peter Corke's names for the same quantities (Robotics Toolbox,
#: ``DHLink``: theta, d, a, alpha, offset, sigma, mdh, flip, qlim, m, r, I, Jm, G, B, Tc), accepted as he
#: writes them
_LINK_KEYS = {
    "name",
    "joint",
    "a",
    "alpha",
    "alpha_deg",
    "d",
    "theta",
    "theta_deg",
    "offset",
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
    # Corke's names
    "sigma",
    "mdh",
    "flip",
    "qlim",
    "m",
    "r",
    "I",
    "Jm",
    "G",
    "B",
    "Tc",
}
#: Corke's name → the lecture's key it stands for (giving both is refused)
_ALIASES = {"m": "mass", "r": "com", "I": "inertia"}
_MOTOR_KEYS = ("Jm", "G", "B", "Tc")


def _num(where: str, key: str, value, default=None, bound: float | None = None, unit: str = "") -> float:
    if value is None:
        if default is None:
            raise ModelError(f"{where}: '{key}' is missing")
        return float(default)
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise ModelError(f"{where}: '{key}' must be a number, got {value!r}")
    v = float(value)
    if not math.isfinite(v):
        raise ModelError(f"{where}: '{key}' is not finite ({v})")
    if bound is not None and abs(v) > bound:
        u = f" {unit}" if unit else ""
        raise ModelError(f"{where}: '{key}' = {v:g}{u} is too large (at most {bound:g}{u} in magnitude)")
    return v


def _positive(where: str, key: str, value, default: float, bound: float) -> float:
    v = _num(where, key, value, default, bound)
    if not v > 0:
        raise ModelError(f"{where}: '{key}' must be > 0, got {v:g}")
    return v


def _vec3(where: str, key: str, value, default=(0.0, 0.0, 0.0), bound: float | None = None) -> np.ndarray:
    if value is None:
        value = default
    if isinstance(value, (str, bytes, Mapping)):
        raise ModelError(f"{where}: '{key}' must be 3 numbers, got {value!r}")
    try:
        v = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise ModelError(f"{where}: '{key}' must be 3 numbers") from None
    if v.shape != (3,) or not np.all(np.isfinite(v)):
        raise ModelError(f"{where}: '{key}' must be 3 finite numbers, got {value!r}")
    if bound is not None and np.abs(v).max() > bound:
        raise ModelError(f"{where}: '{key}' is too large (each entry at most {bound:g} in magnitude)")
    return v


def inertia_tensor(where: str, value) -> np.ndarray:
    """The inertia tensor about the centre of mass (kg·m²) from a 3×3 array, the 3 principal moments
    (Ixx, Iyy, Izz) or Corke's 6-vector (Ixx, Iyy, Izz, Ixy, Iyz, Ixz).

    >>> inertia_tensor("link", [1, 2, 3, 0.1, 0.2, 0.3]).tolist()
    [[1.0, 0.1, 0.3], [0.1, 2.0, 0.2], [0.3, 0.2, 3.0]]
    """
    if value is None:
        return np.zeros((3, 3))
    if isinstance(value, (str, bytes, Mapping)):
        raise ModelError(f"{where}: 'inertia' must be a 3×3 array, 3 or 6 numbers, got {value!r}")
    try:
        v = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise ModelError(f"{where}: 'inertia' must be a 3×3 array, 3 or 6 numbers (kg·m²)") from None
    if not np.all(np.isfinite(v)):
        raise ModelError(f"{where}: 'inertia' contains NaN or infinity")
    if np.abs(v).max(initial=0.0) > limits.MAX_INERTIA:
        raise ModelError(
            f"{where}: 'inertia' is too large (each entry at most {limits.MAX_INERTIA:g} kg·m² in magnitude)"
        )
    if v.shape == (3, 3):
        return v
    if v.shape == (3,):
        return np.diag(v)
    if v.shape == (6,):
        ixx, iyy, izz, ixy, iyz, ixz = v
        return np.array([[ixx, ixy, ixz], [ixy, iyy, iyz], [ixz, iyz, izz]])
    raise ModelError(
        f"{where}: 'inertia' must be 3×3, 3 numbers (Ixx, Iyy, Izz) or Corke's 6 "
        f"(Ixx, Iyy, Izz, Ixy, Iyz, Ixz), got shape {v.shape}"
    )


def _canonical(where: str, row: Mapping) -> dict:
    """The row with Corke's names mapped onto the lecture's keys (m → mass, r → com, I → inertia,
    qlim → lower/upper, sigma → joint; Jm, G, B, Tc → a motor table); refuses what it cannot model."""
    out = dict(row)
    for corke, key in _ALIASES.items():
        if corke in out:
            if key in out:
                raise ModelError(f"{where}: give either '{corke}' or '{key}', not both")
            out[key] = out.pop(corke)
    if "qlim" in out:
        if "lower" in out or "upper" in out:
            raise ModelError(f"{where}: give either 'qlim' or 'lower'/'upper', not both")
        qlim = out.pop("qlim")
        if isinstance(qlim, (str, bytes, Mapping)) or not hasattr(qlim, "__len__") or len(qlim) != 2:
            raise ModelError(f"{where}: 'qlim' must be [lower, upper], got {qlim!r}")
        out["lower"], out["upper"] = qlim
    if "sigma" in out:
        sigma = out.pop("sigma")
        if sigma not in (0, 1) or isinstance(sigma, bool):
            raise ModelError(f"{where}: 'sigma' must be 0 (revolute) or 1 (prismatic), got {sigma!r}")
        jtype = "prismatic" if sigma == 1 else "revolute"
        if out.get("joint", jtype) != jtype:
            raise ModelError(f"{where}: 'sigma' = {sigma} contradicts joint = {out['joint']!r}")
        out["joint"] = jtype
    if out.pop("mdh", False):
        raise ModelError(f"{where}: modified DH (mdh) is not supported; give the table in standard DH")
    if out.pop("flip", False):
        raise ModelError(f"{where}: 'flip' (a joint that turns backwards) is not supported")
    direct = {k: out.pop(k) for k in _MOTOR_KEYS if k in out}
    if direct:
        if "motor" in out:
            raise ModelError(
                f"{where}: give the motor data either as a [links.motor] table or as Jm, G, B, Tc"
            )
        out["motor"] = direct
    return out


def _motor(where: str, motor_row) -> tuple[float, float, list[str]]:
    """(reflected inertia Jm·G² in kg·m², viscous friction B·G², warnings) of a ``[links.motor]`` table
    {Jm kg·m², G, B N·m·s/rad, Tc N·m} (motor side, Corke's convention)."""
    if not isinstance(motor_row, Mapping):
        raise ModelError(f"{where}: 'motor' must be a table with Jm, G, B (and Tc)")
    unknown = set(motor_row) - set(_MOTOR_KEYS)
    if unknown:
        raise ModelError(f"{where}: unknown motor keys {sorted(unknown)} (Jm, G, B, Tc)")
    G = _num(where, "motor.G", motor_row.get("G"), 1.0, limits.MAX_GEAR)
    if G == 0:
        raise ModelError(f"{where}: the gear ratio motor.G must not be 0")
    Jm = _num(where, "motor.Jm", motor_row.get("Jm"), 0.0, limits.MAX_MOTOR_INERTIA)
    B = motor_row.get("B")
    if isinstance(B, (list, tuple)) and len(B) == 2 and B[0] == B[1]:
        B = B[0]
    if isinstance(B, (list, tuple)):
        raise ModelError(f"{where}: motor.B must be one number (different B⁺, B⁻ are not modelled)")
    B = _num(where, "motor.B", B, 0.0, limits.MAX_FRICTION)
    if Jm < 0 or B < 0:
        raise ModelError(f"{where}: motor.Jm and motor.B must be ≥ 0")
    notes = []
    if motor_row.get("Tc") is not None:
        notes.append(f"{where}: Coulomb friction Tc is not modelled (only the viscous B·G²)")
    return Jm * G * G, B * G * G, notes


def dh_fixed_transform(joint: str, a: float, alpha: float, d: float, theta: float) -> np.ndarray:
    """F_i: the part of ⁱ⁻¹_iT that does not depend on q_i (see module docstring)."""
    return transform(rot_z(theta), [0.0, 0.0, d]) @ transform(rot_x(alpha), [a, 0.0, 0.0])


def _poses(table: Mapping, n: int, lo: np.ndarray, hi: np.ndarray) -> dict[str, np.ndarray]:
    """The named poses: ``[poses]`` name = [q_1 … q_n] inside the joint limits (they are slider presets)."""
    poses = {"zero": np.zeros(n)} if np.all((lo <= 0) & (hi >= 0)) else {}
    given = table.get("poses")
    if given is None:
        given = {}
    if not isinstance(given, Mapping):
        raise ModelError("'poses' must be a table of named poses, name = [q_1, …, q_n] (rad or m)")
    for key, val in given.items():
        if isinstance(val, (str, bytes, Mapping)) or not isinstance(val, (list, tuple)):
            raise ModelError(f"pose '{key}' must be a list of {n} numbers")
        if len(val) != n or any(isinstance(x, bool) or not isinstance(x, (int, float)) for x in val):
            raise ModelError(f"pose '{key}' must be a list of {n} numbers, got {list(val)!r}")
        q = np.asarray(val, dtype=float)
        if not np.all(np.isfinite(q)):
            raise ModelError(f"pose '{key}' must have {n} finite entries")
        out = np.flatnonzero((q < lo - 1e-9) | (q > hi + 1e-9))
        if out.size:
            k = int(out[0])
            raise ModelError(
                f"pose '{key}': joint {k + 1} at {q[k]:.6g} is outside the joint limits "
                f"[{lo[k]:.6g}, {hi[k]:.6g}]"
            )
        poses[str(key)] = q
    if not poses:
        poses["middle"] = 0.5 * (lo + hi)
    return poses


def robot_from_dh(table: Mapping, *, robot_id: str | None = None, motor: bool | None = None) -> Robot:
    """Build a :class:`Robot` (and its pinocchio model) from a DH table mapping.

    Rows use the lecture's keys or Corke's names (``m``, ``r``, ``I`` as a 3×3 array, 3 principal
    moments or his 6-vector Ixx Iyy Izz Ixy Iyz Ixz, ``qlim``, ``offset``, ``sigma``, ``Jm``, ``G``,
    ``B``, ``Tc``). Every number is bounded (:mod:`.limits`), so a typo fails here, not at the first
    /dynamics.

    The motor model: for links with motor data (a ``[links.motor]`` table or Corke's Jm, G, B) it adds
    the reflected motor inertia Jm·G² to M's diagonal and the motor's viscous friction B·G² to R
    (Corke's Puma 560 data). Coulomb friction Tc is not modelled: the robot's ``warnings`` say so.
    ``motor``: True/False switch it on/off; None (a user's table) takes the table's ``motor`` key,
    default on where motor data are given. Off with motor data present, a note says they are not used.
    Notes and warnings go to ``robot.meta["notes"]``/``["warnings"]`` (shown in the lab).
    """
    if not isinstance(table, Mapping):
        raise ModelError("a DH table must be a mapping with a 'links' list")
    rid = str(robot_id or table.get("id") or "dh-robot")
    rows = table.get("links")
    if not isinstance(rows, list) or not rows:
        raise ModelError("the DH table has no 'links' (expected a list with one entry per joint)")
    if len(rows) > MAX_DOF:
        raise ModelError(f"the DH table has {len(rows)} links; at most {MAX_DOF} are supported")
    if motor is None:
        motor = table.get("motor", True)
        if not isinstance(motor, bool):
            raise ModelError(f"'motor' must be true or false, got {motor!r}")
    joints, links, F, dh_rows = [], [], [], []
    notes: list[str] = []
    warnings: list[str] = []
    motor_used = motor_given = False
    for i, raw in enumerate(rows, start=1):
        if not isinstance(raw, Mapping):
            raise ModelError(f"link {i}: each entry of 'links' must be a table of DH parameters")
        name = str(raw.get("name") or f"link{i}")
        where = f"link '{name}' (row {i})"
        unknown = set(raw) - _LINK_KEYS
        if unknown:
            raise ModelError(f"{where}: unknown keys {sorted(unknown)}")
        row = _canonical(where, raw)
        jtype = row.get("joint", "revolute")
        if jtype not in ("revolute", "prismatic"):
            raise ModelError(f"{where}: unsupported joint type {jtype!r} (revolute or prismatic)")
        L = limits.MAX_LENGTH
        a = _num(where, "a", row.get("a"), 0.0, L, "m")
        alpha = (
            math.radians(_num(where, "alpha_deg", row["alpha_deg"], bound=1e4))
            if "alpha_deg" in row
            else _num(where, "alpha", row.get("alpha"), 0.0, limits.MAX_Q, "rad")
        )
        d = _num(where, "d", row.get("d"), 0.0, L, "m")
        theta = (
            math.radians(_num(where, "theta_deg", row["theta_deg"], bound=1e4))
            if "theta_deg" in row
            else _num(where, "theta", row.get("theta"), 0.0, limits.MAX_Q, "rad")
        )
        # Corke's offset is added to the joint variable: θ_i = q_i + offset, or d_i = q_i + offset
        offset = _num(where, "offset", row.get("offset"), 0.0, L if jtype == "prismatic" else limits.MAX_Q)
        if jtype == "revolute":
            theta += offset
        else:
            d += offset
        default_range = math.pi if jtype == "revolute" else 1.0
        q_bound, q_unit = (L, "m") if jtype == "prismatic" else (limits.MAX_Q, "rad")
        lower = _num(where, "lower", row.get("lower"), -default_range, q_bound, q_unit)
        upper = _num(where, "upper", row.get("upper"), default_range, q_bound, q_unit)
        if not lower < upper:
            raise ModelError(f"{where}: joint limits need lower < upper, got [{lower}, {upper}]")
        massless = bool(row.get("massless", False))
        mass = check_mass(name, row.get("mass"), massless)
        if mass > limits.MAX_MASS:
            raise ModelError(f"{where}: mass = {mass:g} kg is too large (at most {limits.MAX_MASS:g} kg)")
        if massless and mass > 0:
            # a positive mass is a real body: every check applies
            warnings.append(f"{where}: marked massless but has a mass of {mass:g} kg; treated as a body")
            massless = False
        I_c = check_inertia(name, inertia_tensor(where, row.get("inertia")), massless, mass)
        u_c = _vec3(where, "com", row.get("com"), bound=L)
        friction = _num(where, "friction", row.get("friction"), 0.0, limits.MAX_FRICTION)
        if friction < 0:
            raise ModelError(f"{where}: viscous friction must be ≥ 0, got {friction}")
        armature = 0.0
        motor_row = row.get("motor")
        if motor_row is not None:
            reflected, viscous, motor_notes = _motor(where, motor_row)
            motor_given = True
            if motor:
                armature, motor_used = reflected, True
                friction += viscous
                warnings.extend(motor_notes)
        joints.append(
            Joint(
                name=f"joint{i}",
                type=jtype,
                axis=np.array([0.0, 0.0, 1.0]),
                lower=lower,
                upper=upper,
                velocity=_positive(where, "velocity", row.get("velocity"), 10.0, limits.MAX_JOINT_RATE),
                effort=_positive(where, "effort", row.get("effort"), 1000.0, limits.MAX_EFFORT),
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
    poses = _poses(table, n, lo, hi)
    gravity = _vec3("robot", "gravity", table.get("gravity"), (0.0, 0.0, -9.81), limits.MAX_GRAVITY)
    if motor_used:
        notes.append("motor model on: the reflected rotor inertia Jm·G² is in M(q), the viscous B·G² in R")
    elif motor_given:
        notes.append("motor data given but not used (motor model off): rigid-body dynamics only")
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
        meta={"motor": motor_used, "notes": notes, "warnings": warnings},
    )
    robot.pin_model = build_pin_model(robot)
    return robot
