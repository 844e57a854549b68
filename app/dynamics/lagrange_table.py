"""The input of the symbolic Lagrange derivation: a robot's DH table and inertials as exact sympy numbers.

Per joint i = 1 … n (standard DH, lengths in m, angles in rad): the DH matrix ⁱ⁻¹A_i with entries in the
ring of :mod:`.trig_ring` (cos/sin of θ_i + θ_offset,i as a :class:`~.trig_ring.TrigPair`; for a prismatic
joint d_i + θ_i), the mass m_i (kg), ⁱu_Ci (m, in {i}), ᶜⁱI (kg·m², axes of {i}) and the armature (kg·m²
or kg); last ⁰g (m/s², in {0}). Numbers become exact rationals (angles multiples of π/12 where they are).

Optional symbolic parameters (``symbolic=True``): non-zero link lengths a_i, constant offsets d_i and
masses m_i become symbols, as does the magnitude g of gravity (its direction stays the robot's); a
centre-of-mass coordinate that is a simple fraction of a_i (x) or d_i (z) is written with that symbol
(the lecture's two-link arm: ¹u_C1 = −a_1/2·¹e_x1). Inertia tensors stay numbers.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import sympy as sp

from .chain import Robot
from .trig_ring import TrigPair, exact, quarter_turn, simple_ratio


@dataclass
class DhTable:
    """The DH table and inertials as exact sympy numbers (or parameter symbols)."""

    params: dict[sp.Symbol, float]
    pairs: list[TrigPair]
    joint_gens: list[tuple]
    prismatic_gens: list[sp.Symbol]
    rows: list[dict]


def read_dh_table(robot: Robot, th: tuple[sp.Symbol, ...], gravity: np.ndarray, symbolic: bool) -> DhTable:
    """The DH rows of ``robot`` with the joint variables ``th`` (θ_i, rad or m), the robot's inertials and
    ⁰g (``gravity`` in the root frame, m/s², turned into {0}); ``symbolic`` makes parameters symbols."""
    params: dict[sp.Symbol, float] = {}
    pairs: list[TrigPair] = []
    joint_gens: list[tuple] = []
    prismatic: list[sp.Symbol] = []

    def param(name: str, value: float) -> sp.Expr:
        if symbolic and value != 0.0:
            s = sp.Symbol(name, positive=value > 0, real=True)
            params[s] = float(value)
            return s
        return exact(value)

    def const_angle(name: str, angle: sp.Expr) -> tuple:
        cs = quarter_turn(angle)
        if cs is not None:
            return cs
        p = TrigPair(sp.Dummy(f"c{name}"), sp.Dummy(f"s{name}"), angle)
        pairs.append(p)
        return p.c, p.s

    rows = []
    for i, (row, joint, link) in enumerate(zip(robot.dh, robot.joints, robot.links, strict=True)):
        k = i + 1
        a = param(f"a{k}", row["a"])
        ca, sa = const_angle(f"alpha{k}", exact(row["alpha"], angle=True))
        if joint.type == "revolute":
            p = TrigPair(sp.Dummy(f"c{k}"), sp.Dummy(f"s{k}"), th[i] + exact(row["theta"], angle=True))
            pairs.append(p)
            joint_gens.append(("rev", p.c, p.s))
            ct, st = p.c, p.s
            d = param(f"d{k}", row["d"])
        else:
            ct, st = const_angle(f"theta{k}", exact(row["theta"], angle=True))
            joint_gens.append(("pri", th[i]))
            prismatic.append(th[i])
            d = th[i] + exact(row["d"])
        # ⁱu_Ci, with a_i / d_i symbols where the coordinate is a simple fraction of them
        refs = {0: (a, row["a"]), 2: (d if joint.type == "revolute" else None, row["d"])}
        u_c = []
        for kk, c in enumerate(np.asarray(link.u_c, dtype=float)):
            expr = exact(c)
            sym, ref_val = refs.get(kk, (None, 0.0))
            if symbolic and isinstance(sym, sp.Symbol):
                ratio = simple_ratio(float(c), ref_val)
                if ratio is not None:
                    expr = ratio * sym
            u_c.append(expr)
        I_c = [[exact(x) for x in r] for r in np.asarray(link.I_c, dtype=float)]
        arm = float(robot.armature[i])
        rows.append(
            {
                "A": [
                    [ct, -st * ca, st * sa, a * ct],
                    [st, ct * ca, -ct * sa, a * st],
                    [0, sa, ca, d],
                    [0, 0, 0, 1],
                ],
                "m": param(f"m{k}", link.mass),
                "u_c": u_c,
                "I_c": I_c,
                "revolute": joint.type == "revolute",
                "armature": param(f"I_a{k}", arm) if arm else sp.Integer(0),
                "reach": _reach(joint, a, d, exact(row["alpha"], angle=True), u_c, row["d"]),
            }
        )
    # ⁰g: symbolic magnitude g times the robot's direction (or just the numbers)
    g0 = robot.T_base[:3, :3].T @ np.asarray(gravity, dtype=float)
    g_norm = float(np.linalg.norm(g0))
    if symbolic and g_norm > 0:
        g_sym = param("g", g_norm)
        g_vec = [exact(c / g_norm) * g_sym for c in g0]
    else:
        g_vec = [exact(c) for c in g0]
    rows.append({"gravity": g_vec})
    return DhTable(params, pairs, joint_gens, prismatic, rows)


def _reach(joint, a, d, alpha: sp.Expr, u_c, d0: float) -> tuple[sp.Expr, sp.Expr]:
    """Bounds for e_pot,ref (m): (|origin i−1 → origin i|, |origin i−1 → C_i|), both for every θ.

    In frame {i} the step from origin i−1 to origin i is (a_i, d_i·sin α_i, d_i·cos α_i) and to C_i that
    plus ⁱu_Ci; a revolute joint only turns these vectors about ᶦ⁻¹e_z, so their lengths do not depend on
    θ_i. For a prismatic joint d_i runs over the joint's range: its largest |d_i| bounds the length."""
    ca, sa = sp.cos(alpha), sp.sin(alpha)
    if joint.type == "revolute":
        step = [a, d * sa, d * ca]
        to_c = [step[0] + u_c[0], step[1] + u_c[1], step[2] + u_c[2]]
        norm = lambda v: sp.sqrt(sum((x**2 for x in v), sp.Integer(0)))  # noqa: E731
        return norm(step), norm(to_c)
    d_max = exact(max(abs(joint.lower + d0), abs(joint.upper + d0)))
    base = [a + u_c[0], u_c[1], u_c[2]]
    step = sp.sqrt(a**2 + d_max**2)
    return step, sp.sqrt(sum((x**2 for x in base), sp.Integer(0))) + d_max
