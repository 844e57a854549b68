"""Comparing a student's formula with the reference, term by term.

Both expressions are brought into one canonical form, a sum of *terms*: a coefficient (numbers and
the parameters m_i, a_i, g) times a monomial in the velocities and accelerations θ̇_i, θ̈_i times one
trigonometric harmonic 1, cos(k·θ) or sin(k·θ) with an integer vector k (first non-zero entry > 0).
Every polynomial in cos θ_i, sin θ_i has exactly one such form (cos θ_i = (z_i + z_i⁻¹)/2,
sin θ_i = (z_i − z_i⁻¹)/2i with z_i = e^{iθ_i}, expanded as a Laurent polynomial), so
cos(θ_1 + θ_2), cos θ_1 cos θ_2 − sin θ_1 sin θ_2 and 1 − 2 sin² θ_2 + … all meet there: this is
the trig simplification, exact and without ``trigsimp``. Two formulas are equal iff their terms are.

Where a formula has no such form (a tangent, a root of an angle, a division by a sum), equality is
decided numerically at random points (:func:`numerically_equal`), which also guards the exact answer.

>>> from .names import symbol
>>> import sympy as sp
>>> t1, t2 = symbol("theta1"), symbol("theta2")
>>> terms(sp.cos(t1) * sp.cos(t2) - sp.sin(t1) * sp.sin(t2), (t1, t2), ())
{('cos', (1, 1), ()): 1}
"""

from __future__ import annotations

import random
from collections.abc import Sequence

import sympy as sp

Key = tuple[str, tuple[int, ...], tuple[tuple[str, int], ...]]


def _linear(arg: sp.Expr, angles: Sequence[sp.Symbol]) -> tuple[tuple[int, ...], sp.Expr] | None:
    """arg = Σ k_i θ_i + c with integer k_i and a constant c, or None."""
    arg = sp.expand(arg)
    ks = []
    rest = arg
    for th in angles:
        k = arg.coeff(th)
        if not k.is_Integer:
            return None
        ks.append(int(k))
        rest = rest - k * th
    rest = sp.expand(rest)
    if rest.free_symbols:
        return None
    return tuple(ks), rest


def terms(
    expr: sp.Expr, angles: Sequence[sp.Symbol], motion: Sequence[sp.Symbol]
) -> dict[Key, sp.Expr] | None:
    """The canonical terms of ``expr`` {(harmonic, k, motion monomial): coefficient}, or None where
    ``expr`` has no such form. ``angles``: θ_i; ``motion``: θ̇_i, θ̈_i (generators of the monomials)."""
    zs = [sp.Dummy(f"z{k}") for k in range(len(angles))]
    repl = {}
    for f in expr.atoms(sp.sin, sp.cos, sp.tan):
        lin = _linear(f.args[0], angles)
        if lin is None:
            if f.args[0].free_symbols & set(angles):
                return None
            continue  # a constant such as cos(1): a coefficient
        ks, c = lin
        zk = sp.Mul(*[z**k for z, k in zip(zs, ks, strict=True)])
        e_plus = (sp.cos(c) + sp.I * sp.sin(c)) * zk
        e_minus = (sp.cos(c) - sp.I * sp.sin(c)) / zk
        if f.func is sp.cos:
            repl[f] = (e_plus + e_minus) / 2
        elif f.func is sp.sin:
            repl[f] = (e_plus - e_minus) / (2 * sp.I)
        else:
            return None  # tan: a quotient, no polynomial form
    e = sp.expand(expr.xreplace(repl))
    gens = [*zs, *motion, *angles]
    out: dict[tuple, sp.Expr] = {}
    for term in sp.Add.make_args(e):
        coeff, dep = term.as_independent(*gens, as_Add=False)
        powers = dep.as_powers_dict() if dep != 1 else {}
        if any(not (p.is_Integer) for p in powers.values()) or any(b not in gens for b in powers):
            return None  # a root or a quotient of a sum of state variables
        k = tuple(int(powers.get(z, 0)) for z in zs)
        mono = tuple(sorted((str(s), int(powers[s])) for s in powers if s not in zs))
        if any(p < 0 for _, p in mono):
            return None
        out[(k, mono)] = out.get((k, mono), 0) + coeff
    result: dict[Key, sp.Expr] = {}
    for (k, mono), a in out.items():
        if not any(k):
            _add(result, ("1", k, mono), a)
            continue
        first = next(x for x in k if x)
        if first < 0:
            continue  # taken with its partner
        neg = tuple(-x for x in k)
        b = out.get((neg, mono), 0)
        _add(result, ("cos", k, mono), a + b)
        _add(result, ("sin", k, mono), sp.I * (a - b))
    for (k, mono), b in out.items():  # a negative harmonic without its positive partner
        if any(k) and next(x for x in k if x) < 0 and (tuple(-x for x in k), mono) not in out:
            pos = tuple(-x for x in k)
            _add(result, ("cos", pos, mono), b)
            _add(result, ("sin", pos, mono), -sp.I * b)
    return result


def _add(d: dict, key, value) -> None:
    v = sp.expand(d.get(key, 0) + value)
    if v == 0:
        d.pop(key, None)
    else:
        d[key] = v


def difference(student: dict[Key, sp.Expr], reference: dict[Key, sp.Expr]) -> list[tuple[str, Key, object]]:
    """What differs, term by term: (what, key, detail) with what = missing | extra | sign | factor |
    coefficient; ``factor`` carries student/reference (a number). Sorted: missing and sign first."""
    out = []
    for key, r in reference.items():
        s = student.get(key)
        if s is None:
            out.append(("missing", key, None))
            continue
        if sp.expand(s - r) == 0:
            continue
        ratio = sp.cancel(s / r)
        if ratio == -1:
            out.append(("sign", key, None))
        elif ratio.is_Number:
            out.append(("factor", key, ratio))
        else:
            out.append(("coefficient", key, None))
    for key in student:
        if key not in reference:
            out.append(("extra", key, None))
    rank = {"missing": 0, "sign": 1, "factor": 2, "coefficient": 3, "extra": 4}
    return sorted(out, key=lambda x: rank[x[0]])


def numerically_equal(
    a: sp.Expr, b: sp.Expr, symbols: Sequence[sp.Symbol], *, points: int = 4, seed: int = 1
) -> bool:
    """a = b at ``points`` random points (θ_i, θ̇_i, θ̈_i in (−2, 2), the positive parameters m_i, a_i, g
    in (0.5, 2)), to 1e-9 relative, with 30 digits; the guard beside the exact comparison."""
    rng = random.Random(seed)
    for _ in range(points):
        vals = {}
        for s in symbols:
            lo, hi = (0.5, 2.0) if s.is_positive else (-2.0, 2.0)
            vals[s] = sp.Float(rng.uniform(lo, hi), 30)
        try:
            x = complex(a.xreplace(vals).evalf(30))
            y = complex(b.xreplace(vals).evalf(30))
        except (TypeError, ValueError, ZeroDivisionError):
            return False
        if abs(x - y) > 1e-9 * max(1.0, abs(x), abs(y)):
            return False
    return True
