"""Checking one symbolic answer: parse (:mod:`.parser`), compare with the reference term by term
(:mod:`.canonical`), and say what differs in the student's language — "your M₁₂ lacks the term with
cos θ₂", "the sign of the term with θ̇₁θ̇₂ sin θ₂ is wrong", "a factor ½ too much".

A field of a symbolic exercise (:class:`~app.lessons.exercise_types.Field`) holds the reference as a
sympy expression in the canonical symbols (:mod:`.names`), the names it allows (``symbols``) and
typical mistakes as sympy expressions with their message.

>>> from ..exercise_types import Field
>>> from .names import symbol
>>> import sympy as sp
>>> f = Field("M12", "M_{12}", "one", "", reference=symbol("a1") * sp.cos(symbol("theta2")) / 2 + 1,
...           symbols=("theta2", "a1"))
>>> check_field(f, "1 + a1 c2 / 2", "en")
(True, '')
>>> check_field(f, "1", "en")[1]
'Your \\\\(M_{12}\\\\) lacks the term with \\\\(\\\\cos \\\\theta_{2}\\\\).'
"""

from __future__ import annotations

from collections.abc import Mapping

import sympy as sp

from .. import ui
from ..exercise_types import Field, Text
from ..units import AnswerError
from .canonical import Key, difference, numerically_equal, terms
from .names import is_canonical, symbol, tex
from .parser import parse

MAX_MESSAGES = 2


def _split(names) -> tuple[list[sp.Symbol], list[sp.Symbol]]:
    angles = [symbol(n) for n in names if n.startswith("theta")]
    motion = [symbol(n) for n in names if n.startswith(("dtheta", "ddtheta"))]
    return angles, motion


def _expr(x) -> sp.Expr:
    """A reference or mistake (a sympy expression made by a generator, or a plain number) as sympy."""
    if isinstance(x, sp.Basic):
        return x
    if isinstance(x, int | float):
        return sp.Number(x)
    raise TypeError(f"a symbolic reference must be a sympy expression, got {type(x).__name__}")


def field_symbols(f: Field) -> tuple[str, ...]:
    """The names the field allows: its own list, or the reference's free symbols."""
    return f.symbols or tuple(sorted(str(s) for s in _expr(f.reference).free_symbols))


def equal(a: sp.Expr, b: sp.Expr, names) -> bool:
    """a ≡ b: the canonical terms agree (exactly) and so do the values at random points."""
    angles, motion = _split(names)
    ta, tb = terms(a, angles, motion), terms(b, angles, motion)
    syms = sorted(a.free_symbols | b.free_symbols, key=str)
    if ta is not None and tb is not None:
        return not difference(ta, tb) and numerically_equal(a, b, syms)
    return numerically_equal(a, b, syms, points=6)


def term_tex(key: Key, names) -> str:
    """The TeX of a term without its coefficient: θ̇₁θ̇₂ sin θ₂, cos(θ₁ + θ₂), θ̈₁ …"""
    harmonic, k, mono = key
    parts = []
    for name, p in mono:
        parts.append(tex(name) + (f"^{{{p}}}" if p != 1 else ""))
    if harmonic != "1":
        angles = [n for n in names if n.startswith("theta")]
        arg = ""
        for name, c in zip(angles, k, strict=False):
            if not c:
                continue
            sign = "-" if c < 0 else ("+" if arg else "")
            mag = "" if abs(c) == 1 else str(abs(c))
            arg += f"{sign}{mag}{tex(name)}"
        single = sum(1 for c in k if c) == 1
        wrapped = " " + arg if single else r"\left(" + arg + r"\right)"
        parts.append("\\" + harmonic + wrapped)
    return r"\,".join(parts)


def _phrase(key: Key, names, lang: str, case: str) -> str:
    constant = key[0] == "1" and not key[2]
    if lang == "de":
        if constant:
            return "der konstante Term" if case == "nom" else "dem konstanten Term"
        return ("der Term mit " if case == "nom" else "dem Term mit ") + rf"\({term_tex(key, names)}\)"
    return "the constant term" if constant else rf"the term with \({term_tex(key, names)}\)"


def _factor_text(r: sp.Rational) -> str:
    special = {sp.Rational(1, 2): "½", sp.Rational(1, 4): "¼", sp.Rational(3, 4): "¾"}
    if r in special:
        return special[r]
    return str(r) if r.is_Rational else rf"\({sp.latex(r)}\)"


def _messages(diff, f: Field, names, lang: str) -> str:
    out = []
    label = f.label_tex
    for what, key, detail in diff[:MAX_MESSAGES]:
        nom, dat = _phrase(key, names, lang, "nom"), _phrase(key, names, lang, "dat")
        msg = ui.t(
            f"fb.sym.{what}",
            lang,
            field=label,
            term=nom,
            term_dat=dat,
            factor=_factor_text(detail) if what == "factor" else "",
        )
        out.append(msg)
    if len(diff) > MAX_MESSAGES:
        out.append(ui.t("fb.sym.more", lang, n=len(diff) - MAX_MESSAGES))
    return " ".join(out)


def read(f: Field, raw) -> sp.Expr:
    """The student's expression for field ``f`` from the page's ``{"value": text}``."""
    if isinstance(raw, Mapping):
        raw = raw.get("value")
    if not isinstance(raw, str):
        raise AnswerError("answer.bad")
    return parse(raw, field_symbols(f)).expr


def check_field(f: Field, raw, lang: str) -> tuple[bool, str]:
    """(correct, message) for one symbolic field; raises AnswerError for text outside the grammar."""
    names = field_symbols(f)
    s = read(f, raw)
    r = _expr(f.reference)
    angles, motion = _split(names)
    ts, tr = terms(s, angles, motion), terms(r, angles, motion)
    syms = sorted(s.free_symbols | r.free_symbols, key=str)
    if ts is not None and tr is not None:
        diff = difference(ts, tr)
        if not diff and numerically_equal(s, r, syms):
            return True, ""
    elif numerically_equal(s, r, syms, points=6):
        return True, ""
    else:
        diff = None

    def same(other: sp.Expr) -> bool:  # s ≡ other, with the student's terms computed once
        to = terms(other, angles, motion)
        both = sorted(s.free_symbols | other.free_symbols, key=str)
        if ts is not None and to is not None:
            return not difference(ts, to) and numerically_equal(s, other, both)
        return numerically_equal(s, other, both, points=6)

    for m in f.mistakes:
        if same(_expr(m.value)):
            return False, m.message.get(lang) if isinstance(m.message, Text) else ui.t(m.message, lang)
    if r != 0 and same(-r):
        return False, ui.t("fb.sym.sign_all", lang)
    if diff:
        return False, _messages(diff, f, names, lang)
    return False, ui.t("fb.sym.not_equal", lang)


def latex(expr: sp.Expr) -> str:
    """The expression in LaTeX with the lecture's symbols (θ̇₁ as ``\\dot{\\theta}_{1}``)."""
    names = {s: tex(str(s)) for s in expr.free_symbols if is_canonical(str(s))}
    return sp.latex(expr, symbol_names=names)


def preview(text: str, names) -> str:
    """The LaTeX of the student's text as the parser reads it (for the live preview)."""
    bad = [n for n in names if not is_canonical(n)]
    if bad:
        raise AnswerError("answer.bad")
    return latex(parse(text, tuple(names)).expr)


def plain(expr: sp.Expr) -> str:
    """The expression in the parser's own grammar (``a1**2*m2/4 + …``), re-readable by :func:`parse`."""
    return sp.sstr(expr)
