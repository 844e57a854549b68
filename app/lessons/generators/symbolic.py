"""Lessons 7 and 8, formulas by hand: the lecture's two-link arm in closed form — an entry of M(θ₂),
n_k(θ, θ̇), g_k(θ), τ_k, the Lagrange step d/dt ∂l/∂θ̇_k and ¹v̇₁ / ¹v̇_C1 — as symbolic answers.

The references come from :func:`app.dynamics.lagrange.derive` with ``symbolic=True`` (m_i in kg, a_i in
m, g in m/s², θ in rad, θ̇ in rad/s, θ̈ in rad/s²; M in kg·m², n, g, τ in N·m); ¹v̇₁ (m/s², in frame {1})
from the slide's forward recursion written with sympy. Which entry or joint is asked is drawn from the
seed. Mistakes are the typical wrong formulas, each with its own message.
"""

from __future__ import annotations

from functools import cache

import sympy as sp

from app.dynamics.lagrange import derive
from app.dynamics.library import builtin_robot

from ..exercise_types import ExerciseError, Instance, Mistake
from ..placeholder_spec import Quantity
from ..symbolic.check import latex
from ..symbolic.names import symbol
from .common import add_field

#: every name the two-link answers may use (θ_i, θ̇_i, θ̈_i, m_i, a_i, g)
NAMES = ("theta1", "theta2", "dtheta1", "dtheta2", "ddtheta1", "ddtheta2", "m1", "m2", "a1", "a2", "g")


@cache
def _model():
    """The lecture arm's Lagrange model with symbolic m_i, a_i, g: (M, n, g, τ, e_kin) in the canonical
    symbols of :mod:`..symbolic.names` (derived once per process, ~2 s)."""
    model = derive(builtin_robot("lecture-2link"), symbolic=True)
    swap = {s: symbol(str(s)) for e in (model.M, model.tau, model.e_kin) for s in e.free_symbols}
    return tuple(x.xreplace(swap) for x in (model.M, model.n, model.g, model.tau, model.e_kin))


@cache
def _lagrange_step(k: int) -> tuple[sp.Expr, sp.Expr, sp.Expr]:
    """(∂l/∂θ̇_k, d/dt ∂l/∂θ̇_k, its part Σ_j ∂p/∂θ̇_j·θ̈_j alone) for joint k (0-based)."""
    e_kin = _model()[4]
    th, dth, ddth = _sym("theta1", "theta2"), _sym("dtheta1", "dtheta2"), _sym("ddtheta1", "ddtheta2")
    p = sp.diff(e_kin, dth[k])  # ∂l/∂θ̇_k = ∂e_kin/∂θ̇_k (e_pot does not depend on θ̇)
    through_theta = sum(sp.diff(p, th[j]) * dth[j] for j in range(2))
    through_rate = sp.expand(sum(sp.diff(p, dth[j]) * ddth[j] for j in range(2)))
    return p, sp.expand(through_theta + through_rate), through_rate


def _pick(rng, params: dict, key: str, choices: list):
    if key in params:
        value = params[key]
        if value not in choices:
            raise ExerciseError(f"{key} must be one of {choices}, got {value!r}")
        return value
    return choices[int(rng.integers(len(choices)))]


def _field(inst: Instance, key: str, label: str, ref: sp.Expr, names=NAMES):
    f = add_field(inst, key, label, "one", ref, unit="", rtol=0.0, atol=0.0, symbols=tuple(names))
    f.worked = f"{label} = {latex(ref)}"
    return f


def _sym(*names):
    return [symbol(n) for n in names]


def mass_matrix_entry(inst: Instance, rng, params: dict) -> None:
    """One entry of M(θ₂) (kg·m²) of the lecture arm: params entry = "11" | "12" | "22" (else drawn)."""
    entry = _pick(rng, params, "entry", ["11", "12", "22"])
    i, j = int(entry[0]) - 1, int(entry[1]) - 1
    ref = _model()[0][i, j]
    inst.vars["entry"] = Quantity(f"M_{{{entry}}}", kind="tex")
    f = _field(inst, "answer", f"M_{{{entry}}}", ref)
    m1, m2, a1, a2, th2 = _sym("m1", "m2", "a1", "a2", "theta2")
    if entry == "11":  # the masses at the ends instead of the middles
        f.mistakes.append(
            Mistake(m1 * a1**2 + m2 * (a1**2 + 2 * a1 * a2 * sp.cos(th2) + a2**2), "mis.sym.middle")
        )
    if entry in ("11", "12"):  # cos θ₂ term forgotten
        f.mistakes.append(Mistake(ref.subs(sp.cos(th2), 0), "mis.sym.mass_cos"))
    if entry == "22":
        f.mistakes.append(Mistake(m2 * a2**2, "mis.sym.middle"))


def coriolis_entry(inst: Instance, rng, params: dict) -> None:
    """n_k(θ, θ̇) (N·m), the centrifugal and Coriolis torque of joint k: params joint (else drawn)."""
    k = int(_pick(rng, params, "joint", [1, 2])) - 1
    ref = _model()[1][k]
    inst.vars["k"] = Quantity(k + 1, kind="int")
    f = _field(inst, "answer", rf"n_{{{k + 1}}}(\vec\theta, \dot{{\vec\theta}})", ref)
    dth1, dth2 = _sym("dtheta1", "dtheta2")
    if k == 0:
        cor = sp.expand(ref).coeff(dth1 * dth2)  # the Coriolis term θ̇₁θ̇₂ …
        f.mistakes.append(Mistake(sp.expand(ref - 2 * cor * dth1 * dth2), "mis.sym.coriolis_sign"))
        f.mistakes.append(Mistake(sp.expand(ref - cor * dth1 * dth2 / 2), "mis.sym.coriolis_factor"))


def gravity_entry(inst: Instance, rng, params: dict) -> None:
    """g_k(θ) (N·m), the gravity torque of joint k (y₀ up, ⁰g = −g·e_y0): params joint (else drawn)."""
    k = int(_pick(rng, params, "joint", [1, 2])) - 1
    ref = _model()[2][k]
    inst.vars["k"] = Quantity(k + 1, kind="int")
    f = _field(inst, "answer", rf"g_{{{k + 1}}}(\vec\theta)", ref)
    th1, th2, m2, a1, g = _sym("theta1", "theta2", "m2", "a1", "g")
    swapped = ref.xreplace({sp.cos(th1): sp.sin(th1), sp.cos(th1 + th2): sp.sin(th1 + th2)})
    f.mistakes.append(Mistake(swapped, "mis.sym.gravity_epot"))
    if k == 0:
        f.mistakes.append(Mistake(sp.expand(ref - m2 * a1 * g * sp.cos(th1)), "mis.sym.gravity_m2"))


def tau_closed_form(inst: Instance, rng, params: dict) -> None:
    """τ_k in closed form (N·m): M(θ)θ̈ + n(θ, θ̇) + g(θ) of joint k: params joint (else drawn)."""
    _, n, gv, tau, _ = _model()
    k = int(_pick(rng, params, "joint", [1, 2])) - 1
    ref = tau[k]
    inst.vars["k"] = Quantity(k + 1, kind="int")
    f = _field(inst, "answer", rf"\tau_{{{k + 1}}}", ref)
    g = symbol("g")
    f.mistakes.append(Mistake(ref.subs(g, 0), "mis.sym.tau_no_gravity"))
    f.mistakes.append(Mistake(sp.expand(ref - 2 * gv[k]), "mis.sym.tau_gravity_sign"))
    f.mistakes.append(Mistake(sp.expand(ref - n[k]), "mis.sym.tau_no_coriolis"))


def lagrange_step(inst: Instance, rng, params: dict) -> None:
    """d/dt ∂l/∂θ̇_k (N·m) of the lecture arm, l = e_kin − e_pot: params joint (else drawn)."""
    k = int(_pick(rng, params, "joint", [1, 2])) - 1
    p, ref, through_rate = _lagrange_step(k)
    inst.vars["k"] = Quantity(k + 1, kind="int")
    inst.vars["p"] = Quantity(latex(sp.factor_terms(p)), kind="tex")
    label = rf"\frac{{d}}{{dt}}\frac{{\partial l}}{{\partial\dot\theta_{{{k + 1}}}}}"
    f = _field(inst, "answer", label, ref)
    f.mistakes.append(Mistake(through_rate, "mis.sym.ddt_chain"))
    f.mistakes.append(Mistake(p, "mis.sym.ddt_missing"))


@cache
def _vd1(point: str) -> tuple[sp.Matrix, sp.Matrix, sp.Matrix, sp.Matrix]:
    """(¹v̇ at ``point``, without gravity, with gravity flipped, at the origin) in frame {1} (m/s²)."""
    th1, dth1, ddth1, a1, g = _sym("theta1", "dtheta1", "ddtheta1", "a1", "g")
    c, s = sp.cos(th1), sp.sin(th1)
    R10 = sp.Matrix([[c, s, 0], [-s, c, 0], [0, 0, 1]])  # ¹₀R
    w = sp.Matrix([0, 0, dth1])  # ⁰ω₁ = ¹ω₁ (rotation about z)
    wd = sp.Matrix([0, 0, ddth1])
    u1 = sp.Matrix([a1 * c, a1 * s, 0])  # ⁰u₁
    vd0 = sp.Matrix([0, g, 0])  # ⁰v̇₀ = g·⁰e_y0

    def vd1(grav):  # cos² + sin² = 1, done by hand (trigsimp takes seconds)
        v = R10 * (grav + wd.cross(u1) + w.cross(w.cross(u1)))
        return v.applyfunc(lambda x: sp.expand(sp.expand(x).subs(s**2, 1 - c**2)))

    uc = sp.Matrix([-a1 / 2, 0, 0])  # ¹u_C1 (the mass in the middle of the segment)
    offset = wd.cross(uc) + w.cross(w.cross(uc)) if point == "centre" else sp.zeros(3, 1)
    at_origin = vd1(vd0)
    return at_origin + offset, vd1(sp.zeros(3, 1)) + offset, vd1(-vd0) + offset, at_origin


def base_acceleration_link1(inst: Instance, rng, params: dict) -> None:
    """¹v̇₁ or ¹v̇_C1 (m/s², in frame {1}) of the lecture arm from the slide's forward step, with
    ⁰v̇₀ = g·⁰e_y0: params point = "origin" | "centre" (else drawn). Fields x, y, z."""
    point = _pick(rng, params, "point", ["origin", "centre"])
    ref, no_g, flipped, at_origin = _vd1(point)
    label = r"{}^1\dot{\vec v}_{1}" if point == "origin" else r"{}^1\dot{\vec v}_{C_1}"
    inst.vars["what"] = Quantity(label, kind="tex")
    names = ("theta1", "dtheta1", "ddtheta1", "a1", "g")
    for n, axis in enumerate("xyz"):
        f = _field(inst, axis, rf"{label}\big|_{axis}", ref[n], names)
        f.mistakes.append(Mistake(no_g[n], "mis.no_gravity"))
        f.mistakes.append(Mistake(flipped[n], "mis.gravity_sign"))
        if point == "centre" and axis != "z":
            f.mistakes.append(Mistake(at_origin[n], "mis.sym.centre_origin"))
