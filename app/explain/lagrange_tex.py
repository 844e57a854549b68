"""The symbolic Lagrange model shown: LaTeX in the lecture's notation, sympy strings, the /lagrange reply.

:mod:`app.dynamics.lagrange` derives the expressions (sympy, θ_i as ``theta1`` …); this module writes
them as the lecture does: θ̇_i as ``\\dot{\\theta}_{i}`` and, with ``short_trig``, the shorthand
c_i = cos θ_i, s_i = sin θ_i, c_12 = cos(θ_1 + θ_2). Units as in the core: τ in N·m (revolute) or N
(prismatic), M in kg·m², kg·m or kg, energies in J. Texts are made once per model (a spatial 3-joint
arm's LaTeX takes about a second) and kept as long as the model lives.

>>> import sympy as sp
>>> t1, t2, t3 = sp.symbols("theta1 theta2 theta3")
>>> short_trig(sp.cos(t1 + t2) * sp.sin(t3) + sp.cos(2 * t1), (t1, t2, t3))
c_{12}*s_{3} + cos(2*theta1)
"""

from __future__ import annotations

import threading
import weakref
from collections.abc import Sequence

import sympy as sp

from app.dynamics.chain import Robot
from app.dynamics.lagrange import LagrangeModel, derive

_TEXT: dict[int, dict] = {}  # id(model) → {("latex", short_trig) | "str": {key: text}}
_TEXT_LOCK = threading.Lock()


def short_trig(expr: sp.Basic, theta: Sequence[sp.Symbol]) -> sp.Basic:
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


def latex_names(model: LagrangeModel) -> dict[sp.Symbol, str]:
    """TeX of the state symbols: θ_i, θ̇_i, θ̈_i."""
    names = {}
    for i, (t, dt, ddt) in enumerate(zip(model.theta, model.dtheta, model.ddtheta, strict=True), 1):
        names[t] = rf"\theta_{{{i}}}"
        names[dt] = rf"\dot{{\theta}}_{{{i}}}"
        names[ddt] = rf"\ddot{{\theta}}_{{{i}}}"
    return names


def _memo(model: LagrangeModel, key, make) -> dict[str, str]:
    with _TEXT_LOCK:
        texts = _TEXT.get(id(model))
        if texts is None:
            texts = _TEXT[id(model)] = {}
            weakref.finalize(model, _TEXT.pop, id(model), None)
        if key in texts:
            return dict(texts[key])
    out = make()  # outside the lock: a slow LaTeX of one model does not hold up the others
    with _TEXT_LOCK:
        texts.setdefault(key, out)
    return dict(out)


def latex(model: LagrangeModel, *, short: bool = True) -> dict[str, str]:
    """LaTeX of :meth:`~app.dynamics.lagrange.LagrangeModel.expressions` (keys e_kin, e_pot, M, C, n, g,
    tau and per link e_kin_lin_i, e_kin_rot_i, e_kin_i, e_pot_i, u_c_i, omega_i); ``short`` writes the
    lecture's c_i, s_i, c_12."""

    def make() -> dict[str, str]:
        names = latex_names(model)
        return {
            key: sp.latex(short_trig(expr, model.theta) if short else expr, symbol_names=names)
            for key, expr in model.expressions().items()
        }

    return _memo(model, ("latex", short), make)


def sympy_strings(model: LagrangeModel) -> dict[str, str]:
    """``str()`` of the expressions (parseable by ``sympy.sympify``; symbols ``theta1``, ``dtheta1``, …)."""
    return _memo(model, "str", lambda: {k: str(v) for k, v in model.expressions().items()})


def lagrange(
    robot: Robot,
    q: Sequence[float],
    qd: Sequence[float],
    qdd: Sequence[float],
    *,
    symbolic: bool = False,
    short_trig: bool = True,
) -> dict:
    """The ``/lagrange`` response: ``tau``, ``mass_matrix``, ``coriolis`` (n = Cθ̇), ``gravity`` (g(θ))
    at the state (numpy arrays, N·m or N), the Christoffel matrix ``coriolis_matrix``, the energies
    ``e_kin``/``e_pot`` (J), ``latex`` (keys e_kin, e_pot, M, C, n, g, tau and per-link parts),
    ``sympy`` (the same as sympy strings) and ``derivation_seconds``."""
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
        "latex": latex(model, short=short_trig),
        "sympy": sympy_strings(model),
        "derivation_seconds": model.derivation_seconds,
    }
