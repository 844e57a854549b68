"""Exact numbers and the polynomial ring the symbolic Lagrange derivation runs in (pure sympy).

The ring is Q[c_i, s_i, …, other generators] modulo c_i² + s_i² = 1 for every angle: cos and sin of
each angle are two generators (:class:`TrigPair`), and :meth:`TrigRing.reduce` gives the canonical
normal form (every s of degree ≤ 1), so cancellations in products and sums of DH quantities are
exact and cheap. ∂/∂θ of a revolute joint is c ∂/∂s − s ∂/∂c. :meth:`TrigRing.to_expr` turns a ring
element back into a sympy expression in cos/sin of the angles, tidied for display (:func:`display`).

No robot, frame or unit appears here: :mod:`app.dynamics.lagrange` puts the DH table in
(lengths in m, angles in rad, masses in kg as exact numbers from :func:`exact`).

>>> t = sp.Symbol("t")
>>> c, s = sp.symbols("c s")
>>> ring = TrigRing([c, s], [TrigPair(c, s, t)], [("rev", c, s)], combine_angles=False)
>>> C, S = ring.elem[c], ring.elem[s]
>>> ring.reduce(C**2 + S**2) == ring.ring.one                    # cos² + sin² = 1, exactly
True
>>> ring.to_expr(ring.d_theta(S * C, 0))                        # d/dt (sin t cos t)
2*cos(t)**2 - 1
>>> exact(0.5), exact(math.pi / 2, angle=True), simple_ratio(-0.15, 0.3)
(1/2, pi/2, -1/2)
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from fractions import Fraction

import sympy as sp
from sympy.simplify.fu import TR10i

# ---------------------------------------------------------------------------------------------
# exact numbers


def exact(x: float, *, angle: bool = False) -> sp.Expr:
    """A float as an exact sympy number: a multiple of π/12 for angles, else a short fraction, else
    the float's exact decimal."""
    x = float(x)
    if angle:
        k = x / (math.pi / 12)
        if abs(k - round(k)) < 1e-9:
            return sp.Rational(round(k), 12) * sp.pi
    fr = Fraction(x).limit_denominator(1000)
    if abs(float(fr) - x) <= 1e-12 * max(1.0, abs(x)):
        return sp.Rational(fr.numerator, fr.denominator)
    return sp.Rational(repr(x))


def simple_ratio(x: float, ref: float) -> sp.Rational | None:
    """x / ref as a fraction with a denominator ≤ 12, if it is one (and ref ≠ 0)."""
    if ref == 0 or x == 0:
        return None
    fr = Fraction(x / ref).limit_denominator(12)
    if abs(float(fr) * ref - x) <= 1e-12 * max(1.0, abs(x)):
        return sp.Rational(fr.numerator, fr.denominator)
    return None


@dataclass
class TrigPair:
    """cos/sin of one angle as two ring generators, with what they stand for."""

    c: sp.Symbol
    s: sp.Symbol
    angle: sp.Expr


class TrigRing:
    """Q[c_i, s_i of the joint angles, θ_i of prismatic joints, c/s of constant DH angles, parameters,
    θ̇, θ̈] modulo c² + s² = 1 for every angle.

    Every quantity of the derivation is a polynomial in these generators: the DH matrices are, and
    products, sums and ∂/∂θ_i (= c_i ∂/∂s_i − s_i ∂/∂c_i for a revolute joint) keep it so. The
    normal form (each s of degree ≤ 1) is canonical, so cancellations are exact and cheap.
    """

    def __init__(
        self, gens: list[sp.Symbol], pairs: list[TrigPair], joint_gens: list[tuple], combine_angles: bool
    ):
        self.combine_angles = combine_angles
        self.ring, *elems = sp.ring(gens, sp.QQ)
        self.elem = dict(zip(gens, elems, strict=True))
        index = {g: k for k, g in enumerate(gens)}
        self._pairs = [(index[p.c], index[p.s]) for p in pairs]
        self._subs = {}
        for p in pairs:
            self._subs[p.c] = sp.cos(p.angle)
            self._subs[p.s] = sp.sin(p.angle)
        # ∂/∂θ_i: ("rev", c, s) or ("pri", θ_i)
        self._joint = [(kind, *(self.elem[g] for g in syms)) for kind, *syms in joint_gens]

    def reduce(self, p):
        """The normal form: s^k → s^(k mod 2)·(1 − c²)^(k div 2) for every angle."""
        pairs = self._pairs
        if not any(m[s] >= 2 for m in p for _, s in pairs):
            return p
        out: dict = {}
        stack = list(p.items())
        while stack:
            m, coef = stack.pop()
            for ci, si in pairs:
                if m[si] >= 2:
                    m1 = list(m)
                    m1[si] -= 2
                    m2 = list(m1)
                    m2[ci] += 2
                    stack.append((tuple(m1), coef))
                    stack.append((tuple(m2), -coef))
                    break
            else:
                out[m] = out.get(m, 0) + coef
        return self.ring.from_dict({m: c for m, c in out.items() if c})

    def d_theta(self, p, i: int):
        """∂p/∂θ_i (i = 0-based joint index)."""
        kind, *g = self._joint[i]
        if kind == "rev":
            c, s = g
            return self.reduce(c * p.diff(s) - s * p.diff(c))
        return p.diff(g[0])

    def matmul(self, A: list[list], B: list[list]) -> list[list]:
        zero = self.ring.zero
        return [
            [self.reduce(sum((A[r][k] * B[k][c] for k in range(len(B))), zero)) for c in range(len(B[0]))]
            for r in range(len(A))
        ]

    def _coefficient(self, p) -> sp.Expr:
        """A coefficient for display: its common monomial factor (e.g. m_2 a_1 a_2 s_2) pulled out
        in the ring, where it is cheap, and the rest through :func:`display`."""
        if len(p) > 1:
            monom = tuple(min(col) for col in zip(*p.keys(), strict=True))
            if any(monom):
                rest = self.ring.from_dict(
                    {tuple(a - b for a, b in zip(m, monom, strict=True)): c for m, c in p.items()}
                )
                factor = self.ring.from_dict({monom: self.ring.domain.one}).as_expr().xreplace(self._subs)
                return factor * display(rest.as_expr().xreplace(self._subs), self.combine_angles)
        return display(p.as_expr().xreplace(self._subs), self.combine_angles)

    def to_expr(self, p, group: Sequence[sp.Symbol] = (), *, simplify: bool = True) -> sp.Expr:
        """The sympy expression of p, trig generators replaced by cos/sin of their angles; grouped as
        a polynomial in ``group`` (θ̇, θ̈) whose coefficients are simplified one by one."""
        if not simplify:
            return p.as_expr().xreplace(self._subs)
        if not group:
            return self._coefficient(p)
        gidx = [self.ring.symbols.index(s) for s in group]
        parts: dict[tuple, dict] = {}
        for m, c in p.items():
            key = tuple(m[k] for k in gidx)
            rest = list(m)
            for k in gidx:
                rest[k] = 0
            parts.setdefault(key, {})[tuple(rest)] = c
        out = sp.Integer(0)
        for key in sorted(parts, reverse=True):
            coeff = self._coefficient(self.ring.from_dict(parts[key]))
            mono = sp.Mul(*(s**k for s, k in zip(group, key, strict=True)))
            out += coeff * mono
        return out


#: Coefficients with at most this many terms get ``TR10i`` for display (its cost grows like
#: terms²); bigger ones stay in the reduced product form, which is already canonical.
DISPLAY_MAX_TERMS = 24


def display(expr: sp.Expr, combine_angles: bool = True) -> sp.Expr:
    """With ``combine_angles``, sums of products turned back into angle sums (c_1c_2 − s_1s_2 →
    cos(θ_1 + θ_2), sympy's ``TR10i``) for coefficients of up to :data:`DISPLAY_MAX_TERMS` terms.
    Angle sums only arise between joints with parallel axes, so the derivation asks for them only
    then. (A full ``trigsimp`` per coefficient costs ~20 s for a spatial 3-joint arm; the reduced
    polynomial form is already canonical, so this is cosmetics.)"""
    if combine_angles and expr.has(sp.sin, sp.cos) and len(sp.Add.make_args(expr)) <= DISPLAY_MAX_TERMS:
        return TR10i(expr)
    return expr


def quarter_turn(angle: sp.Expr) -> tuple[sp.Integer, sp.Integer] | None:
    """(cos, sin) of an angle that is a multiple of π/2, else None."""
    k = angle / (sp.pi / 2)
    if k.is_Integer:
        return sp.cos(angle), sp.sin(angle)
    return None
