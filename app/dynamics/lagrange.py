"""Symbolic Lagrange dynamics (sympy) for standard-DH robots with at most three joints.

The lecture ("Robotermodellierung IV", Methode nach Lagrange)::

    τ_i = d/dt ∂l/∂θ̇_i − ∂l/∂θ_i,      l(θ, θ̇) = e_kin(θ, θ̇) − e_pot(θ)
    e_kin = Σ_i e_kin,i,   e_kin,i = ½ m_i ⁰v_Ciᵀ ⁰v_Ci  +  ½ ⁱω_iᵀ ᶜⁱI ⁱω_i      (linear + rotational part)
    e_kin = ½ θ̇ᵀ M(θ) θ̇
    e_pot = Σ_i e_pot,i,   e_pot,i = −m_i ⁰gᵀ ⁰u_Ci                                (e_pot,ref,i = 0 here)

and the equation of motion in the lecture's form (8.1), without friction::

    τ = M(θ)·θ̈ + n(θ, θ̇) + g(θ),   n = C(θ, θ̇)·θ̇,   g = ∂e_pot/∂θ
    C_ij = Σ_k Γ_ijk θ̇_k,   Γ_ijk = ½ (∂M_ij/∂θ_k + ∂M_ik/∂θ_j − ∂M_jk/∂θ_i)    (Christoffel symbols)

(The slide writes "Für die Bewegungsgleichung mit Drehmoment-Vektor Q gilt" — the Q is a stray
symbol; the vector on both sides is τ.)

Frames and units: ⁰u_Ci is the centre of mass of link i in the base frame {0} (m), ⁰v_Ci = d/dt ⁰u_Ci
(m/s, in {0}), ⁱω_i the angular velocity of link i in its own DH frame {i} (rad/s), ᶜⁱI the inertia
tensor about the centre of mass with the axes of {i} (kg·m²), ⁰g the gravitational acceleration in {0}
(m/s²). Energies in J, τ in N·m (revolute) or N (prismatic). The joint variable θ_i is an angle (rad)
for a revolute joint and a length along ⁱ⁻¹e_z (m) for a prismatic one (the lecture: "Drehwinkel oder
Translationsweg").

How it is derived (numbers in, θ, θ̇, θ̈ as symbols): the DH table's numbers become exact rationals
(and multiples of π for angles), ⁰T_i is the product of the DH matrices, ⁰v_Ci = J_v,i θ̇ with
J_v,i = ∂⁰u_Ci/∂θ and ⁱω_i = J_ω,i θ̇ (J_ω,i: column j is ⁱe_z(j-1) for revolute joints j ≤ i), so
e_kin,i = ½ θ̇ᵀ(m_i J_v,iᵀJ_v,i + J_ω,iᵀ ᶜⁱI J_ω,i)θ̇. τ is computed literally from the Euler–Lagrange
equation above (d/dt by the chain rule, Σ_j ∂/∂θ_j·θ̇_j + ∂/∂θ̇_j·θ̈_j); M, C, n, g separately; the
tests check τ = Mθ̈ + n + g against the Newton–Euler recursion and pinocchio.

Simplification: the derivation runs in the polynomial ring Q[cos θ_i, sin θ_i, …, θ̇, θ̈] modulo
cos² + sin² = 1 (every DH quantity is a polynomial in these), whose normal form is canonical, so all
cancellations happen exactly and fast; for display each coefficient of the polynomial in θ̇, θ̈ gets
its common monomial factor pulled out and, where joints have parallel axes, sympy's ``TR10i``
(c_1c_2 − s_1s_2 → c_12). A general ``trigsimp`` is not used: with it a spatial 3-joint arm took
~20–90 s; this way the first derivation of a 3-joint robot (lambdify included) takes ~0.2–0.7 s.

Optional symbolic parameters (``symbolic=True``): non-zero link lengths a_i, constant offsets d_i and
masses m_i become symbols, as does the magnitude g of gravity (its direction stays the robot's); a
centre-of-mass coordinate that is a simple fraction of a_i (x) or d_i (z) is written with that symbol
(the lecture's two-link arm: ¹u_C1 = −a_1/2·¹e_x1). Inertia tensors stay numbers.

Joint armature (reflected rotor inertia, zero unless a motor model is on) is added to M's diagonal,
as in :func:`.newton_euler.newton_euler` and pinocchio's crba. Friction Rθ̇ is not part of the
Lagrangian (add it yourself, see :mod:`.decomposition`).
"""

from __future__ import annotations

import math
import threading
import time
from collections import OrderedDict
from collections.abc import Sequence
from dataclasses import dataclass, field
from fractions import Fraction

import numpy as np
import sympy as sp
from sympy.simplify.fu import TR10i

from .chain import ModelError, Robot

#: The largest robot the symbolic derivation accepts (the expressions grow like O(n⁴)).
MAX_SYMBOLIC_DOF = 3


class LagrangeUnsupported(ModelError):
    """The symbolic Lagrange derivation cannot be done for this robot (too many joints, or not DH)."""


@dataclass(frozen=True)
class LinkTerms:
    """Link i's share of the Lagrangian (i = 1 … n), as sympy expressions.

    ``u_c``: ⁰u_Ci (m, in {0}); ``omega``: ⁱω_i (rad/s, in {i}); ``J_v``: ∂⁰u_Ci/∂θ (3×n);
    ``J_omega``: ⁱω_i = J_omega·θ̇ (3×n); ``e_kin_lin`` = ½ m ⁰v_Ciᵀ⁰v_Ci, ``e_kin_rot`` =
    ½ ⁱω_iᵀ ᶜⁱI ⁱω_i, ``e_pot`` = −m ⁰gᵀ⁰u_Ci (J).
    """

    u_c: sp.Matrix
    omega: sp.Matrix
    J_v: sp.Matrix
    J_omega: sp.Matrix
    e_kin_lin: sp.Expr
    e_kin_rot: sp.Expr
    e_pot: sp.Expr

    @property
    def e_kin(self) -> sp.Expr:
        return self.e_kin_lin + self.e_kin_rot


@dataclass(frozen=True)
class LagrangeEvaluation:
    """The derived model evaluated at one state (numpy arrays; N·m or N; M in kg·m², kg·m, kg)."""

    tau: np.ndarray
    mass_matrix: np.ndarray
    coriolis_matrix: np.ndarray
    coriolis: np.ndarray
    gravity: np.ndarray
    e_kin: float
    e_pot: float


@dataclass(frozen=True)
class LagrangeModel:
    """The symbolic equations of motion of one robot (see the module docstring for the notation).

    ``theta``, ``dtheta``, ``ddtheta``: the state symbols θ_i, θ̇_i, θ̈_i (sympy names ``theta1``,
    ``dtheta1``, ``ddtheta1``, …); ``params``: symbolic parameters and their robot values
    (empty unless ``symbolic=True``). ``M`` (n×n), ``C`` (n×n), ``n``, ``g``, ``tau`` (n×1).
    """

    robot_id: str
    dof: int
    theta: tuple[sp.Symbol, ...]
    dtheta: tuple[sp.Symbol, ...]
    ddtheta: tuple[sp.Symbol, ...]
    params: dict[sp.Symbol, float]
    links: tuple[LinkTerms, ...]
    e_kin: sp.Expr
    e_pot: sp.Expr
    M: sp.Matrix
    C: sp.Matrix
    n: sp.Matrix
    g: sp.Matrix
    tau: sp.Matrix
    derivation_seconds: float
    _numeric: object = field(default=None, repr=False, compare=False)
    _text: dict = field(default_factory=dict, repr=False, compare=False)  # latex/str, made once

    # -- output -------------------------------------------------------------------------------
    def expressions(self) -> dict[str, sp.Basic]:
        """Every expression by key: e_kin, e_pot, M, C, n, g, tau and per link
        e_kin_lin_i, e_kin_rot_i, e_kin_i, e_pot_i, u_c_i (⁰u_Ci), omega_i (ⁱω_i), i = 1 … n."""
        out: dict[str, sp.Basic] = {
            "e_kin": self.e_kin, "e_pot": self.e_pot, "M": self.M, "C": self.C,
            "n": self.n, "g": self.g, "tau": self.tau,
        }
        for i, lk in enumerate(self.links, start=1):
            out[f"e_kin_lin_{i}"] = lk.e_kin_lin
            out[f"e_kin_rot_{i}"] = lk.e_kin_rot
            out[f"e_kin_{i}"] = lk.e_kin
            out[f"e_pot_{i}"] = lk.e_pot
            out[f"u_c_{i}"] = lk.u_c
            out[f"omega_{i}"] = lk.omega
        return out

    def latex(self, *, short_trig: bool = True) -> dict[str, str]:
        """LaTeX of :meth:`expressions` (θ̇ as ``\\dot{\\theta}_{i}``). ``short_trig`` writes the
        lecture's shorthand c_i = cos θ_i, s_i = sin θ_i, c_12 = cos(θ_1 + θ_2). Made once per model
        (a spatial 3-joint arm's LaTeX takes about a second)."""
        key = ("latex", short_trig)
        if key not in self._text:
            names = self._latex_names()
            out = {}
            for name, expr in self.expressions().items():
                e = _short_trig(expr, self.theta) if short_trig else expr
                out[name] = sp.latex(e, symbol_names=names)
            self._text[key] = out
        return dict(self._text[key])

    def sympy_strings(self) -> dict[str, str]:
        """``str()`` of :meth:`expressions` (parseable by ``sympy.sympify``; names as in the docstring)."""
        if "str" not in self._text:
            self._text["str"] = {k: str(v) for k, v in self.expressions().items()}
        return dict(self._text["str"])

    def _latex_names(self) -> dict[sp.Symbol, str]:
        names = {}
        for i, (t, dt, ddt) in enumerate(zip(self.theta, self.dtheta, self.ddtheta, strict=True), 1):
            names[t] = rf"\theta_{{{i}}}"
            names[dt] = rf"\dot{{\theta}}_{{{i}}}"
            names[ddt] = rf"\ddot{{\theta}}_{{{i}}}"
        return names

    # -- numbers ------------------------------------------------------------------------------
    def evaluate(
        self,
        q: Sequence[float],
        qd: Sequence[float],
        qdd: Sequence[float] | None = None,
        params: dict[str, float] | None = None,
    ) -> LagrangeEvaluation:
        """The expressions at a state (q in rad or m, q̇, q̈), by ``lambdify`` with numpy.

        ``params`` overrides symbolic parameter values by name (``{"m1": 2.0}``); ignored unless the
        model was derived with ``symbolic=True``.
        """
        n = self.dof
        q = np.asarray(q, dtype=float).reshape(n)
        qd = np.asarray(qd, dtype=float).reshape(n)
        qdd = np.zeros(n) if qdd is None else np.asarray(qdd, dtype=float).reshape(n)
        values = {str(s): v for s, v in self.params.items()}
        if params:
            unknown = set(params) - set(values)
            if unknown:
                raise ValueError(f"unknown parameters {sorted(unknown)}; this model has {sorted(values)}")
            values.update({k: float(v) for k, v in params.items()})
        p = [values[str(s)] for s in self.params]
        M, C, nv, g, tau, ek, ep = self._numeric(q, qd, qdd, p)
        return LagrangeEvaluation(
            tau=np.asarray(tau, dtype=float).reshape(n),
            mass_matrix=np.asarray(M, dtype=float).reshape(n, n),
            coriolis_matrix=np.asarray(C, dtype=float).reshape(n, n),
            coriolis=np.asarray(nv, dtype=float).reshape(n),
            gravity=np.asarray(g, dtype=float).reshape(n),
            e_kin=float(ek),
            e_pot=float(ep),
        )


# ---------------------------------------------------------------------------------------------
# exact numbers


def _exact(x: float, *, angle: bool = False) -> sp.Expr:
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


def _simple_ratio(x: float, ref: float) -> sp.Rational | None:
    """x / ref as a fraction with a denominator ≤ 12, if it is one (and ref ≠ 0)."""
    if ref == 0 or x == 0:
        return None
    fr = Fraction(x / ref).limit_denominator(12)
    if abs(float(fr) * ref - x) <= 1e-12 * max(1.0, abs(x)):
        return sp.Rational(fr.numerator, fr.denominator)
    return None


# ---------------------------------------------------------------------------------------------
# the polynomial ring the derivation runs in


@dataclass
class _TrigPair:
    """cos/sin of one angle as two ring generators, with what they stand for."""

    c: sp.Symbol
    s: sp.Symbol
    angle: sp.Expr


class _Algebra:
    """Q[c_i, s_i of the joint angles, θ_i of prismatic joints, c/s of constant DH angles, parameters,
    θ̇, θ̈] modulo c² + s² = 1 for every angle.

    Every quantity of the derivation is a polynomial in these generators: the DH matrices are, and
    products, sums and ∂/∂θ_i (= c_i ∂/∂s_i − s_i ∂/∂c_i for a revolute joint) keep it so. The
    normal form (each s of degree ≤ 1) is canonical, so cancellations are exact and cheap.
    """

    def __init__(self, gens: list[sp.Symbol], pairs: list[_TrigPair], joint_gens: list[tuple],
                 combine_angles: bool):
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
        in the ring, where it is cheap, and the rest through :func:`_display`."""
        if len(p) > 1:
            monom = tuple(min(col) for col in zip(*p.keys(), strict=True))
            if any(monom):
                rest = self.ring.from_dict(
                    {tuple(a - b for a, b in zip(m, monom, strict=True)): c for m, c in p.items()})
                factor = self.ring.from_dict({monom: self.ring.domain.one}).as_expr().xreplace(self._subs)
                return factor * _display(rest.as_expr().xreplace(self._subs), self.combine_angles)
        return _display(p.as_expr().xreplace(self._subs), self.combine_angles)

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


def _display(expr: sp.Expr, combine_angles: bool = True) -> sp.Expr:
    """With ``combine_angles``, sums of products turned back into angle sums (c_1c_2 − s_1s_2 →
    cos(θ_1 + θ_2), sympy's ``TR10i``) for coefficients of up to :data:`DISPLAY_MAX_TERMS` terms.
    Angle sums only arise between joints with parallel axes, so the derivation asks for them only
    then. (A full ``trigsimp`` per coefficient costs ~20 s for a spatial 3-joint arm; the reduced
    polynomial form is already canonical, so this is cosmetics.)"""
    if combine_angles and expr.has(sp.sin, sp.cos) and len(sp.Add.make_args(expr)) <= DISPLAY_MAX_TERMS:
        return TR10i(expr)
    return expr


def _short_trig(expr: sp.Basic, theta: Sequence[sp.Symbol]) -> sp.Basic:
    """cos(θ_1 + θ_2) → c_{12}, sin θ_3 → s_{3} (the lecture's shorthand), where the argument is a
    sum of distinct joint variables with coefficient 1."""
    index = {t: i for i, t in enumerate(theta, start=1)}
    repl = {}
    for f in expr.atoms(sp.sin, sp.cos):
        terms = sp.Add.make_args(f.args[0])
        if all(t in index for t in terms) and len(set(terms)) == len(terms):
            sub = "".join(str(index[t]) for t in sorted(terms, key=index.get))
            name = ("c" if isinstance(f, sp.cos) else "s") + "_{" + sub + "}"
            repl[f] = sp.Symbol(name)
    return expr.xreplace(repl) if repl else expr


# ---------------------------------------------------------------------------------------------
# derivation


def _check_robot(robot: Robot) -> None:
    if robot.source != "dh" or not robot.dh:
        raise LagrangeUnsupported(
            f"robot '{robot.id}' is a {robot.source.upper()} robot; the symbolic Lagrange derivation "
            "needs a standard-DH table (use Newton–Euler or the pinocchio decomposition for it)"
        )
    if robot.dof > MAX_SYMBOLIC_DOF:
        raise LagrangeUnsupported(
            f"robot '{robot.id}' has {robot.dof} joints; the symbolic Lagrange derivation is limited to "
            f"{MAX_SYMBOLIC_DOF} joints (its expressions grow like O(n⁴)); use Newton–Euler instead"
        )
    for i, joint in enumerate(robot.joints, start=1):
        if not np.allclose(joint.axis, [0.0, 0.0, 1.0]):
            raise LagrangeUnsupported(f"joint {i} of '{robot.id}' does not move along ⁱ⁻¹e_z (not DH)")


def _quarter_turn(angle: sp.Expr) -> tuple[sp.Integer, sp.Integer] | None:
    """(cos, sin) of an angle that is a multiple of π/2, else None."""
    k = angle / (sp.pi / 2)
    if k.is_Integer:
        return sp.cos(angle), sp.sin(angle)
    return None


@dataclass
class _Table:
    """The DH table and inertials as exact sympy numbers (or parameter symbols)."""

    params: dict[sp.Symbol, float]
    pairs: list[_TrigPair]
    joint_gens: list[tuple]
    prismatic_gens: list[sp.Symbol]
    rows: list[dict]


def _read_table(robot: Robot, th: tuple[sp.Symbol, ...], gravity: np.ndarray, symbolic: bool) -> _Table:
    params: dict[sp.Symbol, float] = {}
    pairs: list[_TrigPair] = []
    joint_gens: list[tuple] = []
    prismatic: list[sp.Symbol] = []

    def param(name: str, value: float) -> sp.Expr:
        if symbolic and value != 0.0:
            s = sp.Symbol(name, positive=value > 0, real=True)
            params[s] = float(value)
            return s
        return _exact(value)

    def const_angle(name: str, angle: sp.Expr) -> tuple:
        cs = _quarter_turn(angle)
        if cs is not None:
            return cs
        p = _TrigPair(sp.Dummy(f"c{name}"), sp.Dummy(f"s{name}"), angle)
        pairs.append(p)
        return p.c, p.s

    rows = []
    for i, (row, joint, link) in enumerate(zip(robot.dh, robot.joints, robot.links, strict=True)):
        k = i + 1
        a = param(f"a{k}", row["a"])
        ca, sa = const_angle(f"alpha{k}", _exact(row["alpha"], angle=True))
        if joint.type == "revolute":
            p = _TrigPair(sp.Dummy(f"c{k}"), sp.Dummy(f"s{k}"), th[i] + _exact(row["theta"], angle=True))
            pairs.append(p)
            joint_gens.append(("rev", p.c, p.s))
            ct, st = p.c, p.s
            d = param(f"d{k}", row["d"])
        else:
            ct, st = const_angle(f"theta{k}", _exact(row["theta"], angle=True))
            joint_gens.append(("pri", th[i]))
            prismatic.append(th[i])
            d = th[i] + _exact(row["d"])
        # ⁱu_Ci, with a_i / d_i symbols where the coordinate is a simple fraction of them
        refs = {0: (a, row["a"]), 2: (d if joint.type == "revolute" else None, row["d"])}
        u_c = []
        for kk, c in enumerate(np.asarray(link.u_c, dtype=float)):
            expr = _exact(c)
            sym, ref_val = refs.get(kk, (None, 0.0))
            if symbolic and isinstance(sym, sp.Symbol):
                ratio = _simple_ratio(float(c), ref_val)
                if ratio is not None:
                    expr = ratio * sym
            u_c.append(expr)
        I_c = [[_exact(x) for x in r] for r in np.asarray(link.I_c, dtype=float)]
        arm = float(robot.armature[i])
        rows.append({
            "A": [[ct, -st * ca, st * sa, a * ct],
                  [st, ct * ca, -ct * sa, a * st],
                  [0, sa, ca, d],
                  [0, 0, 0, 1]],
            "m": param(f"m{k}", link.mass),
            "u_c": u_c,
            "I_c": I_c,
            "revolute": joint.type == "revolute",
            "armature": param(f"I_a{k}", arm) if arm else sp.Integer(0),
        })
    # ⁰g: symbolic magnitude g times the robot's direction (or just the numbers)
    g0 = robot.T_base[:3, :3].T @ np.asarray(gravity, dtype=float)
    g_norm = float(np.linalg.norm(g0))
    if symbolic and g_norm > 0:
        g_sym = param("g", g_norm)
        g_vec = [_exact(c / g_norm) * g_sym for c in g0]
    else:
        g_vec = [_exact(c) for c in g0]
    rows.append({"gravity": g_vec})
    return _Table(params, pairs, joint_gens, prismatic, rows)


def _derive(robot: Robot, gravity: np.ndarray, symbolic: bool) -> LagrangeModel:
    t0 = time.perf_counter()
    n = robot.dof
    th = tuple(sp.Symbol(f"theta{i}", real=True) for i in range(1, n + 1))
    dth = tuple(sp.Symbol(f"dtheta{i}", real=True) for i in range(1, n + 1))
    ddth = tuple(sp.Symbol(f"ddtheta{i}", real=True) for i in range(1, n + 1))
    table = _read_table(robot, th, gravity, symbolic)
    trig = [s for p in table.pairs for s in (p.c, p.s)]
    gens = [*trig, *table.prismatic_gens, *table.params, *dth, *ddth]
    # joints i, i+1 with parallel axes (α_i = 0 or π) are where c_i c_j − s_i s_j = c_ij appears
    parallel = any(abs(math.sin(row["alpha"])) < 1e-12 for row in robot.dh[:-1])
    alg = _Algebra(gens, table.pairs, table.joint_gens, combine_angles=parallel)
    ring = alg.ring

    def el(x):  # a sympy number/symbol expression as a ring element
        return ring.from_expr(sp.sympify(x)) if not sp.sympify(x).is_Rational else ring(x)

    E = alg.elem
    qd = [E[s] for s in dth]
    qdd = [E[s] for s in ddth]
    g_vec = [el(x) for x in table.rows[-1]["gravity"]]
    half = ring(sp.Rational(1, 2))

    T = [[ring(int(r == c)) for c in range(4)] for r in range(4)]
    z_cols: list[list] = []  # ⁰e_z(j-1) for revolute j, zero for prismatic j
    M = [[ring.zero] * n for _ in range(n)]
    lag_kin = ring.zero
    link_polys = []
    for i in range(n):
        row = table.rows[i]
        z_cols.append([T[r][2] for r in range(3)] if row["revolute"] else [ring.zero] * 3)
        T = alg.matmul(T, [[el(x) for x in r] for r in row["A"]])
        m = el(row["m"])
        u_local = [el(x) for x in row["u_c"]]
        u_c = [alg.reduce(sum((T[r][k] * u_local[k] for k in range(3)), T[r][3])) for r in range(3)]
        J_v = [[alg.d_theta(u_c[r], j) for j in range(n)] for r in range(3)]
        # ⁱω_i = ⁰R_iᵀ Σ_j θ̇_j ⁰e_z(j-1): J_ω,i column j = ⁰R_iᵀ ⁰e_z(j-1) (j ≤ i, revolute)
        J_w = [[alg.reduce(sum((T[k][r] * z_cols[j][k] for k in range(3)), ring.zero)) if j <= i
                else ring.zero for j in range(n)] for r in range(3)]
        I_c = [[el(x) for x in r] for r in row["I_c"]]
        v_c = [sum((J_v[r][j] * qd[j] for j in range(n)), ring.zero) for r in range(3)]
        omega = [sum((J_w[r][j] * qd[j] for j in range(n)), ring.zero) for r in range(3)]
        e_lin = alg.reduce(half * m * sum((v * v for v in v_c), ring.zero))
        I_w = [sum((I_c[r][k] * omega[k] for k in range(3)), ring.zero) for r in range(3)]
        e_rot = alg.reduce(half * sum((omega[r] * I_w[r] for r in range(3)), ring.zero))
        e_pot = alg.reduce(-m * sum((g_vec[r] * u_c[r] for r in range(3)), ring.zero))
        for j in range(n):
            for k in range(n):
                lin = sum((J_v[r][j] * J_v[r][k] for r in range(3)), ring.zero) * m
                rot = sum((J_w[r][j] * I_c[r][s] * J_w[s][k] for r in range(3) for s in range(3)),
                          ring.zero)
                M[j][k] = alg.reduce(M[j][k] + lin + rot)
        lag_kin += e_lin + e_rot
        link_polys.append((u_c, omega, J_v, J_w, e_lin, e_rot, e_pot))
    for i in range(n):
        arm = el(table.rows[i]["armature"])
        M[i][i] += arm
        lag_kin += half * arm * qd[i] ** 2
    e_pot = sum((lp[6] for lp in link_polys), ring.zero)
    e_kin = alg.reduce(half * sum((qd[j] * M[j][k] * qd[k] for j in range(n) for k in range(n)),
                                  ring.zero))
    g = [alg.d_theta(e_pot, i) for i in range(n)]
    dM = [[[alg.d_theta(M[i][j], k) for k in range(n)] for j in range(n)] for i in range(n)]
    C = [[alg.reduce(half * sum(((dM[i][j][k] + dM[i][k][j] - dM[j][k][i]) * qd[k] for k in range(n)),
                                ring.zero)) for j in range(n)] for i in range(n)]
    nvec = [alg.reduce(sum((C[i][j] * qd[j] for j in range(n)), ring.zero)) for i in range(n)]
    # τ = d/dt ∂l/∂θ̇ − ∂l/∂θ, literally, from the per-link energies (d/dt by the chain rule)
    lag = lag_kin - e_pot
    tau = []
    for i in range(n):
        p_i = lag.diff(qd[i])
        ddt = sum((alg.d_theta(p_i, j) * qd[j] + p_i.diff(qd[j]) * qdd[j] for j in range(n)), ring.zero)
        tau.append(alg.reduce(ddt - alg.d_theta(lag, i)))

    # back to sympy expressions (simplified for display, grouped in θ̇, θ̈)
    vel = (*ddth, *dth)

    def mat(rows_, group=(), simplify=True):
        return sp.Matrix([[alg.to_expr(x, group, simplify=simplify) for x in r] for r in rows_])

    links = []
    for u_c, omega, J_v, J_w, e_lin, e_rot, e_pot_i in link_polys:
        links.append(LinkTerms(
            u_c=mat([[x] for x in u_c]),
            omega=mat([[x] for x in omega], dth),
            J_v=mat(J_v, simplify=False),
            J_omega=mat(J_w, simplify=False),
            e_kin_lin=alg.to_expr(e_lin, dth),
            e_kin_rot=alg.to_expr(e_rot, dth),
            e_pot=alg.to_expr(e_pot_i),
        ))
    M_e = mat(M)
    C_e = mat(C, dth)
    n_e = mat([[x] for x in nvec], dth)
    g_e = mat([[x] for x in g])
    tau_e = mat([[x] for x in tau], vel)
    e_kin_e = alg.to_expr(e_kin, dth)
    e_pot_e = alg.to_expr(e_pot)
    params = dict(table.params)
    fn = sp.lambdify(
        [list(th), list(dth), list(ddth), list(params)],
        [M_e, C_e, n_e, g_e, tau_e, e_kin_e, e_pot_e],
        modules="numpy",
        cse=True,
    )
    return LagrangeModel(
        robot_id=robot.id, dof=n, theta=th, dtheta=dth, ddtheta=ddth, params=params,
        links=tuple(links), e_kin=e_kin_e, e_pot=e_pot_e, M=M_e, C=C_e, n=n_e, g=g_e, tau=tau_e,
        derivation_seconds=time.perf_counter() - t0, _numeric=fn,
    )


# ---------------------------------------------------------------------------------------------
# cache and public entry points


def _fingerprint(robot: Robot, gravity: np.ndarray, symbolic: bool) -> tuple:
    """Everything the derivation depends on (so that a user robot reusing an id is derived anew)."""
    rows = tuple((r["joint"], r["a"], r["alpha"], r["d"], r["theta"]) for r in robot.dh or ())
    inertials = tuple(
        (lk.mass, *np.asarray(lk.u_c, float).tolist(), *np.asarray(lk.I_c, float).ravel().tolist())
        for lk in robot.links
    )
    return (robot.id, rows, inertials, tuple(robot.armature.tolist()),
            tuple(robot.T_base.ravel().tolist()), tuple(np.asarray(gravity, float).tolist()), symbolic)


class _Cache:
    """Derived models by fingerprint (LRU, bounded); one lock per key so a slow derivation of one
    robot does not block the others and is done once."""

    def __init__(self, size: int = 32):
        self._size = size
        self._items: OrderedDict[tuple, LagrangeModel] = OrderedDict()
        self._locks: dict[tuple, threading.Lock] = {}
        self._lock = threading.Lock()

    def get(self, key: tuple, build) -> LagrangeModel:
        with self._lock:
            if key in self._items:
                self._items.move_to_end(key)
                return self._items[key]
            key_lock = self._locks.setdefault(key, threading.Lock())
        with key_lock:
            with self._lock:
                if key in self._items:
                    return self._items[key]
            model = build()
            with self._lock:
                self._items[key] = model
                self._locks.pop(key, None)
                while len(self._items) > self._size:
                    self._items.popitem(last=False)
            return model

    def clear(self) -> None:
        with self._lock:
            self._items.clear()


_CACHE = _Cache()


def check_supported(robot: Robot) -> None:
    """Raise :class:`LagrangeUnsupported` (a ValueError) unless ``robot`` is a DH robot with ≤ 3 joints."""
    _check_robot(robot)


def derive(robot: Robot, *, gravity: Sequence[float] | None = None, symbolic: bool = False,
           cache: bool = True) -> LagrangeModel:
    """The symbolic Lagrange model of ``robot`` (cached per robot id, parameters and gravity).

    ``gravity``: gravitational acceleration in the root frame (m/s²; default the robot's own).
    ``symbolic=True`` keeps a_i, d_i, m_i and g as symbols (see the module docstring).
    Raises :class:`LagrangeUnsupported` for URDF robots and robots with more than three joints.
    """
    _check_robot(robot)
    g = robot.gravity if gravity is None else np.asarray(gravity, dtype=float)
    if g.shape != (3,) or not np.all(np.isfinite(g)):
        raise ValueError(f"gravity must be 3 finite numbers (m/s²), got {gravity!r}")
    if not cache:
        return _derive(robot, g, symbolic)
    return _CACHE.get(_fingerprint(robot, g, symbolic), lambda: _derive(robot, g, symbolic))


def lagrange(robot: Robot, q: Sequence[float], qd: Sequence[float], qdd: Sequence[float], *,
             symbolic: bool = False, short_trig: bool = True) -> dict:
    """The ``/lagrange`` response: ``tau``, ``mass_matrix``, ``coriolis`` (n = Cθ̇), ``gravity`` (g(θ))
    at the state (numpy arrays, N·m or N), the Christoffel matrix ``coriolis_matrix``, the energies
    ``e_kin``/``e_pot`` (J), ``latex`` (keys e_kin, e_pot, M, C, n, g, tau and per-link parts) and
    ``sympy`` (the same as sympy strings)."""
    model = derive(robot, symbolic=symbolic)
    ev = model.evaluate(q, qd, qdd)
    return {
        "tau": ev.tau,
        "mass_matrix": ev.mass_matrix,
        "coriolis": ev.coriolis,
        "gravity": ev.gravity,
        "coriolis_matrix": ev.coriolis_matrix,
        "e_kin": ev.e_kin,
        "e_pot": ev.e_pot,
        "latex": model.latex(short_trig=short_trig),
        "sympy": model.sympy_strings(),
        "derivation_seconds": model.derivation_seconds,
    }
