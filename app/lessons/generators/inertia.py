"""Lessons 3 and 5, one rigid body: the lecture's cuboid (ᴬI about corner A, ᶜI about the centre C, kg·m²),
Steiner's theorem, principal axes of a plate, and Euler's equation n_C = ᶜI·ω̇ + ω × ᶜI·ω (N·m).
"""

from __future__ import annotations

import numpy as np

from app.dynamics import inertia

from ..exercise_types import Instance, Mistake
from ..kinematics import euler_moment
from ..placeholder_spec import Quantity
from .common import add_field, grid


def _cuboid(rng):
    m = float(grid(rng, 1, 12, 1))
    w, l, h = (float(x) for x in rng.choice(np.arange(1, 11) / 10, size=3, replace=False))
    return m, w, l, h


def _cuboid_vars(inst: Instance, m, w, l, h) -> None:
    inst.vars.update(
        {"m": Quantity(m, "kg"), "w": Quantity(w, "m"), "l": Quantity(l, "m"), "h": Quantity(h, "m")}
    )
    inst.vars["I_corner"] = Quantity(inertia.cuboid_inertia_corner(m, w, l, h), "kg·m²")
    inst.vars["I_center"] = Quantity(inertia.cuboid_inertia_center(m, w, l, h), "kg·m²")
    inst.vars["u_c"] = Quantity(np.array([w, l, h]) / 2, "m")


def cuboid_tensor(inst: Instance, rng, params: dict) -> None:
    """ᴬI of the lecture's cuboid about its corner (``where = corner``) or ᶜI about its centre."""
    m, w, l, h = _cuboid(rng)
    _cuboid_vars(inst, m, w, l, h)
    corner = inertia.cuboid_inertia_corner(m, w, l, h)
    center = inertia.cuboid_inertia_center(m, w, l, h)
    if params.get("where", "corner") == "corner":
        f = add_field(inst, "answer", r"{}^A I", "inertia", corner)
        flipped = corner.copy()
        flipped[~np.eye(3, dtype=bool)] *= -1
        f.mistakes += [Mistake(flipped, "mis.product_sign"), Mistake(center, "mis.center_vs_corner")]
    else:
        f = add_field(inst, "answer", r"{}^C I", "inertia", center)
        f.mistakes.append(Mistake(corner, "mis.center_vs_corner"))


def cuboid_entry(inst: Instance, rng, params: dict) -> None:
    """One entry of the cuboid's tensor: where = corner|center, entry = xx|yy|zz|xy|xz|yz (for off-diagonal
    entries the *product of inertia* ᴬi_xy = ∭ x y dm is asked, i.e. minus the tensor entry)."""
    m, w, l, h = _cuboid(rng)
    _cuboid_vars(inst, m, w, l, h)
    where = params.get("where", "corner")
    I = (inertia.cuboid_inertia_corner if where == "corner" else inertia.cuboid_inertia_center)(m, w, l, h)
    e = params.get("entry", "xx")
    idx = {"x": 0, "y": 1, "z": 2}
    value = float(I[idx[e[0]], idx[e[1]]])
    if e[0] != e[1]:
        value = -value
    pre = "A" if where == "corner" else "C"
    inst.vars["answer_ref"] = Quantity(value, "kg·m²")
    f = add_field(inst, "answer", rf"{{}}^{pre} i_{{{e}}}", "inertia", value)
    other = (inertia.cuboid_inertia_center if where == "corner" else inertia.cuboid_inertia_corner)(
        m, w, l, h
    )
    o = float(other[idx[e[0]], idx[e[1]]]) * (-1 if e[0] != e[1] else 1)
    if abs(o - value) > 1e-12:
        f.mistakes.append(Mistake(o, "mis.center_vs_corner"))


def steiner_tensor(inst: Instance, rng, params: dict) -> None:
    """Satz von Steiner in matrix form: ᴬI = ᶜI + m(ᴬu_Cᵀᴬu_C·E₃ − ᴬu_C·ᴬu_Cᵀ), for a cuboid's ᶜI and a
    random ᴬu_C."""
    m, w, l, h = _cuboid(rng)
    _cuboid_vars(inst, m, w, l, h)
    I_c = inertia.cuboid_inertia_center(m, w, l, h)
    u = grid(rng, -1, 1, 0.1, size=3)
    if np.count_nonzero(u) < 2:
        u[:2] = [0.3, -0.2]
    inst.vars["u"] = Quantity(u, "m")
    inst.vars["utu"] = Quantity(float(u @ u), "m")
    inst.vars["uuT"] = Quantity(np.outer(u, u), "")
    I_a = inertia.steiner(I_c, m, u)
    inst.vars["answer_ref"] = Quantity(I_a, "kg·m²")
    f = add_field(inst, "answer", r"{}^A I", "inertia", I_a)
    f.mistakes += [
        Mistake(I_c + m * float(u @ u) * np.eye(3), "mis.outer_missing"),
        Mistake(I_c + m * (float(u @ u) * np.eye(3) + np.outer(u, u)), "mis.outer_sign"),
        Mistake(I_c - m * (float(u @ u) * np.eye(3) - np.outer(u, u)), "mis.steiner_direction"),
    ]


def principal_plate(inst: Instance, rng, params: dict) -> None:
    """Principal axes of a thin plate in the x-y plane: the angle φ ∈ (−45°, 45°] from x_A to the nearest
    principal axis (answer in deg or rad) and the principal moments (ascending)."""
    a = float(grid(rng, 1, 8, 0.5))
    c = float(grid(rng, 1, 8, 0.5))
    b = float(grid(rng, -3, 3, 0.5, nonzero=True))
    I = np.array([[a, -b, 0.0], [-b, c, 0.0], [0.0, 0.0, a + c]])
    moments, R = inertia.principal_axes(I)
    angles = []
    for k in range(3):
        ax = R[:, k]
        if abs(ax[2]) > 0.5:
            continue
        ang = np.arctan2(ax[1], ax[0])
        ang = (ang + np.pi / 2) % np.pi - np.pi / 2  # an axis, not a direction: (−90°, 90°]
        angles.append(ang)
    phi = min(angles, key=abs)
    if abs(abs(phi) - np.pi / 4) < 1e-9:
        phi = abs(phi)
    inst.vars.update(
        {
            "I": Quantity(I, "kg·m²"),
            "ixx": Quantity(a, "kg·m²"),
            "iyy": Quantity(c, "kg·m²"),
            "ixy": Quantity(b, "kg·m²"),
            # the entry of ᴬI (minus the product integral ∫xy dm): tan 2φ = 2·I_xy/(i_xx − i_yy)
            "ixy_entry": Quantity(-b, "kg·m²"),
            "moments": Quantity(moments, "kg·m²"),
            "R": Quantity(R, ""),
            "phi": Quantity(float(phi), "rad"),
        }
    )
    f = add_field(inst, "phi", r"\varphi", "angle", float(phi), unit="deg", atol=np.radians(0.5), rtol=0.01)
    other = phi - np.sign(phi or 1) * np.pi / 2
    f.mistakes += [Mistake(other, "mis.other_axis"), Mistake(-phi, "mis.product_sign")]
    add_field(inst, "moments", r"(I_1, I_2, I_3)", "inertia", moments, unit="kg·m²")


def euler_cuboid(inst: Instance, rng, params: dict) -> None:
    """n_C = ᶜI·ω̇ + ω × ᶜI·ω for the lecture's cuboid (axes through C along its edges)."""
    m, w, l, h = _cuboid(rng)
    _cuboid_vars(inst, m, w, l, h)
    I = inertia.cuboid_inertia_center(m, w, l, h)
    omega = grid(rng, -3, 3, 1, size=3)
    if np.count_nonzero(omega) < 2:
        omega[:2] = [2.0, -1.0]
    omegad = grid(rng, -2, 2, 1, size=3) if params.get("omegad", True) else np.zeros(3)
    n_c = euler_moment(I, omega, omegad)
    Iw = I @ omega
    inst.vars.update(
        {
            "omega": Quantity(omega, "rad/s"),
            "omegad": Quantity(omegad, "rad/s²"),
            "I": Quantity(I, "kg·m²"),
            "Iw": Quantity(Iw, ""),
            "Iwd": Quantity(I @ omegad, "N·m"),
            "gyro": Quantity(np.cross(omega, Iw), "N·m"),
            "n_c": Quantity(n_c, "N·m"),
        }
    )
    f = add_field(inst, "answer", r"\vec n_C", "torque", n_c)
    f.mistakes += [
        Mistake(I @ omegad, "mis.gyro_missing"),
        Mistake(I @ omegad + np.cross(Iw, omega), "mis.cross_order"),
    ]
