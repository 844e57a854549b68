"""The names a symbolic answer may use: joint angles θ_i (rad), velocities θ̇_i (rad/s), accelerations
θ̈_i (rad/s²), the parameters m_i (kg), a_i (m) and g (m/s²), with every spelling students type.

A canonical name (``theta1``, ``dtheta1``, ``ddtheta1``, ``m1``, ``a1``, ``g``) is the name of the sympy
symbol that :mod:`app.dynamics.lagrange` uses; :func:`aliases` lists its other spellings, :func:`tex`
its LaTeX. Shorthands of the lecture: ``c1``, ``s2``, ``c12`` (= cos θ_1, sin θ_2, cos(θ_1 + θ_2)).

>>> aliases("dtheta2")[:4]
['dtheta2', 'θ̇2', 'dθ2', 'thetadot2']
>>> tex("ddtheta1"), tex("m2")
('\\\\ddot{\\\\theta}_{1}', 'm_{2}')
"""

from __future__ import annotations

import re
from functools import cache

import sympy as sp

CANONICAL = re.compile(r"^(theta|dtheta|ddtheta|m|a)([1-9])$|^g$")
DOT, DDOT = "\u0307", "\u0308"  # combining dot above, diaeresis: θ̇, θ̈


def is_canonical(name: str) -> bool:
    return bool(CANONICAL.match(name))


@cache
def symbol(name: str) -> sp.Symbol:
    """The sympy symbol of a canonical name; the assumptions are those of :mod:`app.dynamics.lagrange`
    (state variables real, parameters positive)."""
    if not is_canonical(name):
        raise KeyError(name)
    if name[0] in "mag":
        return sp.Symbol(name, positive=True, real=True)
    return sp.Symbol(name, real=True)


def aliases(name: str) -> list[str]:
    """Every accepted spelling of a canonical name (underscores and ``{}`` are removed before lookup,
    subscript digits become digits, so ``theta_1``, ``θ₁``, ``\\theta_{1}`` are all ``theta1``)."""
    m = CANONICAL.match(name)
    if not m or name == "g":
        return [name]
    base, i = m.group(1), m.group(2)
    if base == "theta":
        return [f"theta{i}", f"θ{i}", f"ϑ{i}", f"th{i}", f"q{i}"]
    if base == "dtheta":
        return [
            f"dtheta{i}",
            f"θ{DOT}{i}",
            f"dθ{i}",
            f"thetadot{i}",
            f"theta{i}dot",
            f"thetad{i}",
            f"dth{i}",
            f"thd{i}",
            f"qd{i}",
            f"dq{i}",
            f"qdot{i}",
        ]
    if base == "ddtheta":
        return [
            f"ddtheta{i}",
            f"θ{DDOT}{i}",
            f"ddθ{i}",
            f"thetaddot{i}",
            f"theta{i}ddot",
            f"thetadd{i}",
            f"ddth{i}",
            f"thdd{i}",
            f"qdd{i}",
            f"ddq{i}",
            f"qddot{i}",
        ]
    return [f"{base}{i}"]


def tex(name: str) -> str:
    """The LaTeX of a canonical name (θ̇₁ → ``\\dot{\\theta}_{1}``)."""
    m = CANONICAL.match(name)
    if not m or name == "g":
        return name
    base, i = m.group(1), m.group(2)
    return {
        "theta": rf"\theta_{{{i}}}",
        "dtheta": rf"\dot{{\theta}}_{{{i}}}",
        "ddtheta": rf"\ddot{{\theta}}_{{{i}}}",
    }.get(base, rf"{base}_{{{i}}}")


def plain(name: str) -> str:
    """The Unicode form shown in the help text (θ̇₁)."""
    m = CANONICAL.match(name)
    if not m or name == "g":
        return name
    base, i = m.group(1), m.group(2)
    sub = "₀₁₂₃₄₅₆₇₈₉"[int(i)]
    return {"theta": f"θ{sub}", "dtheta": f"θ{DOT}{sub}", "ddtheta": f"θ{DDOT}{sub}"}.get(
        base, f"{base}{sub}"
    )


def lookup_table(allowed: tuple[str, ...]) -> dict[str, sp.Expr]:
    """Spelling → sympy expression for the canonical names ``allowed`` (and the lecture's shorthands
    c_i, s_i, c_ij, s_ij for the joint angles among them)."""
    table: dict[str, sp.Expr] = {}
    angles = []
    for name in allowed:
        for a in aliases(name):
            table[a] = symbol(name)
        m = CANONICAL.match(name)
        if m and m.group(1) == "theta":
            angles.append((m.group(2), symbol(name)))
    for i, th in angles:
        table[f"c{i}"] = sp.cos(th)
        table[f"s{i}"] = sp.sin(th)
        for j, th2 in angles:
            if int(j) > int(i):
                table[f"c{i}{j}"] = sp.cos(th + th2)
                table[f"s{i}{j}"] = sp.sin(th + th2)
    return table
