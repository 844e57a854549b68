"""The polynomial ring of the Lagrange derivation (app.dynamics.trig_ring) against plain sympy.

Random polynomials in c = cos t, s = sin t (and a free generator x): the normal form has no s² and
has the same value as the polynomial; ∂/∂t in the ring equals sympy's derivative of the expression.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
import sympy as sp

from app.dynamics.trig_ring import TrigPair, TrigRing, display, exact, quarter_turn, simple_ratio

t, u, x = sp.symbols("t u x", real=True)
c1, s1, c2, s2 = sp.symbols("c1 s1 c2 s2")


def two_angle_ring(combine: bool = False) -> TrigRing:
    pairs = [TrigPair(c1, s1, t), TrigPair(c2, s2, u)]
    return TrigRing([c1, s1, c2, s2, x], pairs, [("rev", c1, s1), ("rev", c2, s2), ("pri", x)], combine)


def random_poly(ring: TrigRing, rng: np.random.Generator, terms: int = 6):
    E = ring.elem
    p = ring.ring.zero
    for _ in range(terms):
        k = [int(v) for v in rng.integers(0, 4, size=5)]
        coef = sp.Rational(int(rng.integers(-9, 10)), int(rng.integers(1, 5)))
        p += ring.ring(coef) * E[c1] ** k[0] * E[s1] ** k[1] * E[c2] ** k[2] * E[s2] ** k[3] * E[x] ** k[4]
    return p


def value(expr: sp.Expr, tv: float, uv: float, xv: float) -> float:
    return float(expr.subs({t: tv, u: uv, x: xv}))


@pytest.mark.parametrize("seed", range(4))
def test_reduce_is_the_same_function_with_s_of_degree_at_most_one(seed):
    ring = two_angle_ring()
    rng = np.random.default_rng(seed)
    p = random_poly(ring, rng)
    r = ring.reduce(p)
    s_index = [ring.ring.symbols.index(s) for s in (s1, s2)]
    assert all(m[k] <= 1 for m in r for k in s_index)
    for tv, uv, xv in rng.uniform(-3, 3, size=(3, 3)):
        assert value(ring.to_expr(r, simplify=False), tv, uv, xv) == pytest.approx(
            value(ring.to_expr(p, simplify=False), tv, uv, xv), rel=1e-12, abs=1e-12
        )


def test_pythagoras_cancels_exactly():
    ring = two_angle_ring()
    E = ring.elem
    one = ring.reduce((E[c1] ** 2 + E[s1] ** 2) ** 3 * (E[c2] ** 2 + E[s2] ** 2))
    assert one == ring.ring.one


@pytest.mark.parametrize("seed", range(3))
def test_d_theta_is_the_derivative(seed):
    ring = two_angle_ring()
    rng = np.random.default_rng(10 + seed)
    p = ring.reduce(random_poly(ring, rng))
    expr = ring.to_expr(p, simplify=False)
    for j, var in enumerate((t, u, x)):
        got = ring.to_expr(ring.d_theta(p, j), simplify=False)
        want = sp.diff(expr, var)
        for tv, uv, xv in rng.uniform(-3, 3, size=(2, 3)):
            assert value(got, tv, uv, xv) == pytest.approx(value(want, tv, uv, xv), rel=1e-10, abs=1e-10)


def test_matmul_of_rotations_is_the_rotation_of_the_sum():
    ring = two_angle_ring(combine=True)
    E = ring.elem

    def rot(c, s):
        return [[E[c], -E[s]], [E[s], E[c]]]

    R = ring.matmul(rot(c1, s1), rot(c2, s2))
    assert ring.to_expr(R[0][0]) == sp.cos(t + u)  # c1c2 − s1s2 → cos(t + u) (TR10i)
    assert ring.to_expr(R[1][0]) == sp.sin(t + u)


def test_grouping_pulls_out_the_common_factor():
    ring = two_angle_ring()
    E = ring.elem
    p = ring.reduce(3 * E[x] * E[s1] * E[c2] + 6 * E[x] * E[s1] ** 3)
    assert sp.simplify(ring.to_expr(p) - (3 * x * sp.sin(t) * (sp.cos(u) + 2 - 2 * sp.cos(t) ** 2))) == 0
    grouped = ring.to_expr(ring.reduce(E[x] ** 2 * E[c1] + E[x] * E[s1]), group=(x,))
    assert grouped == x**2 * sp.cos(t) + x * sp.sin(t)


def test_display_only_combines_angles_when_asked():
    e = sp.cos(t) * sp.cos(u) - sp.sin(t) * sp.sin(u)
    assert display(e, combine_angles=True) == sp.cos(t + u)
    assert display(e, combine_angles=False) == e


def test_exact_numbers():
    assert exact(math.pi / 2, angle=True) == sp.pi / 2
    assert exact(-math.pi / 12 * 5, angle=True) == -sp.Rational(5, 12) * sp.pi
    assert exact(0.3, angle=True) == sp.Rational(3, 10)  # not a multiple of π/12: a plain fraction
    assert exact(0.25) == sp.Rational(1, 4)
    assert exact(9.81) == sp.Rational(981, 100)
    assert float(exact(math.sqrt(2))) == math.sqrt(2)  # no short fraction: the float's exact decimal
    assert simple_ratio(-0.15, 0.3) == sp.Rational(-1, 2)
    assert simple_ratio(0.1, 0.0) is None and simple_ratio(0.123456, 0.7) is None
    assert quarter_turn(sp.pi) == (-1, 0) and quarter_turn(sp.pi / 3) is None
