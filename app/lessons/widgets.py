"""What the lessons' interactive figures show, computed by :mod:`app.dynamics` (the page only draws).

* :func:`cuboid` — the lecture's cuboid: ᴬI about the corner, ᶜI about the centre, Steiner's theorem
  between them, principal moments and axes, the equivalent inertia ellipsoid, and (with ω, ω̇) Euler's
  moment n_C,
* :func:`geometry` — the lecture's two-link arm: ⁱu_{i+1}, ⁱu_Ci and the warning
  ⁱ⁺¹_iR·ⁱu_C{i+1} ≠ ⁱ⁺¹u_C{i+1},
* :func:`mass_matrix` — M(θ), its eigenvalues (all > 0: positive definite) and e_kin,
* :func:`opcounts` — the lecture's operation counts for n = 1 … n_max.

Units: kg, m, kg·m², rad, rad/s, rad/s², N·m, J.
"""

from __future__ import annotations

import numpy as np

from app.dynamics import inertia
from app.dynamics.chain import frame_poses
from app.dynamics.decomposition import mass_matrix as _mass_matrix
from app.dynamics.library import builtin_robot
from app.dynamics.newton_euler import newton_euler

from .kinematics import euler_moment, lecture_operation_counts


def plain(obj):
    """numpy arrays and scalars → lists and floats (for JSON; views such as R.T are not contiguous)."""
    if isinstance(obj, dict):
        return {k: plain(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [plain(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return obj.tolist()
    if isinstance(obj, np.generic):
        return obj.item()
    return obj


def cuboid(m: float, w: float, l: float, h: float, omega=None, omegad=None) -> dict:
    """Tensors of a homogeneous cuboid (edges w, l, h along x, y, z; corner A at the origin)."""
    I_a = inertia.cuboid_inertia_corner(m, w, l, h)
    I_c = inertia.cuboid_inertia_center(m, w, l, h)
    u_c = np.array([w, l, h], dtype=float) / 2
    steiner = inertia.steiner(I_c, m, u_c)
    moments_a, axes_a = inertia.principal_axes(I_a)
    moments_c, axes_c = inertia.principal_axes(I_c)
    ellipsoid = inertia.inertia_ellipsoid(I_c, m)
    out = {
        "I_corner": I_a,
        "I_center": I_c,
        "u_c": u_c,
        "steiner_term": steiner - I_c,
        "steiner": steiner,
        "steiner_difference": float(np.abs(steiner - I_a).max()),
        "principal_corner": {"moments": moments_a, "axes": axes_a},
        "principal_center": {"moments": moments_c, "axes": axes_c},
        "products_corner": {"xy": -I_a[0, 1], "xz": -I_a[0, 2], "yz": -I_a[1, 2]},
        # the equivalent solid ellipsoid (same m and ᶜI), centred at C: semi-axes (m) along the axes columns
        "ellipsoid": {"semi_axes": ellipsoid.semi_axes, "axes": ellipsoid.R},
    }
    if omega is not None:
        w_ = np.asarray(omega, dtype=float)
        wd = np.zeros(3) if omegad is None else np.asarray(omegad, dtype=float)
        out["euler"] = {
            "omega": w_,
            "omegad": wd,
            "I_omega": I_c @ w_,
            "I_omegad": I_c @ wd,
            "gyroscopic": np.cross(w_, I_c @ w_),
            "n_c": euler_moment(I_c, w_, wd),
            "angle_to_L": _angle(w_, I_c @ w_),
        }
    return plain(out)


def _angle(a: np.ndarray, b: np.ndarray) -> float:
    na, nb = float(np.linalg.norm(a)), float(np.linalg.norm(b))
    if na == 0 or nb == 0:
        return 0.0
    return float(np.arccos(np.clip(a @ b / (na * nb), -1.0, 1.0)))


def geometry(q, robot_id: str = "lecture-2link") -> dict:
    """Frames, origins, centres of mass and the lecture's vectors for a planar arm at θ = q.

    Returns per frame {i} its origin and axes in the base frame (for drawing) and, for each link i ≥ 1,
    ⁱ⁻¹u_i (in {i-1}), ⁱu_Ci (in {i}), ⁱ⁻¹u_Ci = ⁱ⁻¹u_i + ⁱ⁻¹_iR·ⁱu_Ci (in {i-1}) and the wrong
    "rotated" vector ⁱ_{i-1}R·ⁱ⁻¹u_Ci (in {i}), which is *not* ⁱu_Ci.
    """
    robot = builtin_robot(robot_id)
    q = np.asarray(q, dtype=float)
    n = robot.dof
    tr = newton_euler(robot, q, np.zeros(n), np.zeros(n), gravity=np.zeros(3))
    T = frame_poses(robot, q)
    links = []
    for i in range(1, n + 1):
        R, u = tr.R_i_ip1[i - 1], tr.u_next[i - 1]
        u_c = robot.links[i - 1].u_c
        u_c_prev = u + R @ u_c
        links.append(
            {
                "i": i,
                "u_next": u,
                "u_c": u_c.copy(),
                "u_c_in_prev": u_c_prev,
                "rotated": R.T @ u_c_prev,
                "R": R,
                "com_world": T[i][:3, :3] @ u_c + T[i][:3, 3],
            }
        )
    return plain(
        {
            "robot": robot.id,
            "q": q,
            "origins": [t[:3, 3] for t in T],
            "axes": [t[:3, :3] for t in T],
            "links": links,
        }
    )


def mass_matrix(q, qd=None, robot_id: str = "lecture-2link") -> dict:
    """M(θ), its eigen-decomposition and, with θ̇, e_kin = ½ θ̇ᵀMθ̇."""
    robot = builtin_robot(robot_id)
    q = np.asarray(q, dtype=float)
    M = _mass_matrix(robot, q)
    vals, vecs = np.linalg.eigh(M)
    out = {
        "robot": robot.id,
        "M": M,
        "eigenvalues": vals,
        "eigenvectors": vecs,
        "positive_definite": bool(vals.min() > 0),
    }
    if qd is not None:
        qd = np.asarray(qd, dtype=float)
        out["qd"] = qd
        out["e_kin"] = 0.5 * float(qd @ M @ qd)
    return plain(out)


def opcounts(n_max: int = 12) -> list[dict]:
    """The lecture's counts for n = 1 … n_max, with the Lagrange/Newton–Euler ratios."""
    rows = []
    for n in range(1, n_max + 1):
        c = lecture_operation_counts(n)
        rows.append(
            {
                "n": n,
                **c,
                "ratio_mul": c["lagrange_mul"] / c["ne_mul"],
                "ratio_add": c["lagrange_add"] / c["ne_add"],
            }
        )
    return rows
