"""A safe parser for the formulas students type: a tokenizer and a recursive-descent parser of its own
small grammar that builds sympy expressions from an allow-list — never ``eval``, ``exec``,
``sympify`` or ``parse_expr`` on the student's text.

Grammar (``expr`` is the start)::

    expr    := term (("+" | "-") term)*
    term    := unary (("*" | "/" | <nothing>) unary)*      # "2 a1 m2" and "2a1" multiply
    unary   := ("+" | "-") unary | power
    power   := primary ("^" | "**") unary                  # right-associative: 2^3^2 = 2^9
             | primary
    primary := number | name | "(" expr ")"
             | func ["^" number] ( "(" expr ")" | [number] name )   # sin(θ1+θ2), cos θ2, cos 2θ2, sin^2 θ1
    func    := sin | cos | tan | sqrt

Numbers: ``0.5``, ``0,5``, ``1e-3``, fractions by ``/``; ``pi`` (π). Names: the canonical names the
exercise allows (see :mod:`.names`: θ1 / theta1 / th1 / q1 / theta_1, θ̇1 / dtheta1 / thetadot1 / qd1, …,
m1, a1, g) and the lecture's shorthands c1, s2, c12; a run of names without spaces (``a1a2``) is split
into them. ``·`` ``⋅`` ``×`` mean ``*``, ``−`` is ``-``, ``²`` ``³`` are powers, subscript digits are
digits, a LaTeX backslash before a name is ignored (``\\theta_{1}``, ``\\dot\\theta_1``).

Limits, each refused with a message (:class:`~app.lessons.units.AnswerError` with a ui key): at most
:data:`MAX_CHARS` characters, :data:`MAX_DEPTH` nested levels, integer or half-integer exponents with
|e| ≤ :data:`MAX_EXPONENT`, numbers below 10^:data:`MAX_LOG10`, and an expanded size of at most
:data:`MAX_TERMS` terms (an upper bound computed while parsing, before sympy expands anything), so
that the sympy work afterwards is bounded.

>>> parse("m2*(a1^2 + a1 a2 cos θ₂)", ("theta2", "m2", "a1", "a2")).expr
m2*(a1**2 + a1*a2*cos(theta2))
>>> parse("1/2 m2 a2² + θ̇1", ("dtheta1", "m2", "a2")).expr
a2**2*m2/2 + dtheta1
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass
from fractions import Fraction

import sympy as sp

from ..units import AnswerError
from .names import lookup_table, plain

MAX_CHARS = 2000
MAX_DEPTH = 50
MAX_EXPONENT = 10
MAX_LOG10 = 30
MAX_TERMS = 400
MAX_TOKENS = 800

FUNCS = {"sin": sp.sin, "cos": sp.cos, "tan": sp.tan, "sqrt": sp.sqrt}

_SUBSCRIPTS = str.maketrans("₀₁₂₃₄₅₆₇₈₉", "0123456789")
_REPLACE = [
    ("\u2212", "-"),
    ("\u2013", "-"),
    ("·", "*"),
    ("⋅", "*"),
    ("×", "*"),
    ("÷", "/"),
    ("²", "^2"),
    ("³", "^3"),
    ("π", " pi "),
    ("\u00a0", " "),
]
_LATEX = [
    (re.compile(r"\\ddot\s*\{?\s*\\?(theta|θ)\s*\}?"), "ddtheta"),
    (re.compile(r"\\dot\s*\{?\s*\\?(theta|θ)\s*\}?"), "dtheta"),
    (re.compile(r"\\(cdot|times)"), "*"),
    (re.compile(r"\\(left|right)\b"), ""),
    (re.compile(r"\\(?=[A-Za-z])"), " "),
]
_SUB = re.compile(r"_(?:\{\s*(\d+)\s*\}|(\d+))")  # theta_{12} → theta12
_COMMA = re.compile(r"(?<=\d),(?=\d)")  # decimal comma
_TOKEN = re.compile(
    r"\s*(?:(?P<num>\d+(?:\.\d*)?(?:[eE][+-]?\d+)?|\.\d+)"
    r"|(?P<name>[A-Za-zα-ωϑ][A-Za-z0-9α-ωϑ\u0307\u0308]*)"
    r"|(?P<op>\*\*|[-+*/^()]))"
)


@dataclass(frozen=True)
class Parsed:
    """A parsed answer: the sympy expression and an upper bound of its size when expanded (terms)."""

    expr: sp.Expr
    terms: int


@dataclass
class _Node:
    expr: sp.Expr
    terms: int


def normalise(text: str) -> str:
    """The text with Unicode and LaTeX spellings replaced (see the module docstring)."""
    s = text.translate(_SUBSCRIPTS)
    for a, b in _REPLACE:
        s = s.replace(a, b)
    for rx, b in _LATEX:
        s = rx.sub(b, s)
    s = _SUB.sub(lambda m: m.group(1) or m.group(2), s)
    return _COMMA.sub(".", s)


def tokenize(text: str) -> list[tuple[str, str, int]]:
    """(kind, text, position) for every token; kind is num, name or op."""
    out = []
    pos = 0
    n = len(text)
    while pos < n:
        if text[pos].isspace():
            pos += 1
            continue
        m = _TOKEN.match(text, pos)
        if not m or m.end() == pos:
            raise AnswerError("sym.char", char=_show(text[pos]), pos=pos + 1)
        kind = m.lastgroup
        out.append((kind, m.group(kind), m.start(kind)))
        if len(out) > MAX_TOKENS:
            raise AnswerError("sym.too_long", n=MAX_CHARS)
        pos = m.end()
    return out


def _show(s: str) -> str:
    """A fragment of the student's text for a message (plain text: whoever puts it into HTML escapes it,
    as :func:`app.lessons.exercises.check` does)."""
    return "".join(c if c.isprintable() and not 0xD800 <= ord(c) <= 0xDFFF else "\ufffd" for c in s[:20])


def _log10(r: sp.Rational) -> float:
    """|log10 |r|| of a rational, from its digits (no float: r may be far beyond 1e308)."""
    p, q = abs(int(r.p)), int(r.q)
    return abs((len(str(p)) - len(str(q))) + math.log10(int(str(p)[:15]) / int(str(q)[:15]) + 1e-300))


def _multinomial(t: int, e: int) -> int:
    """Terms of (t-term sum)^e expanded (an upper bound), capped."""
    if t <= 1:
        return 1
    if e > 40:
        return MAX_TERMS + 1
    return math.comb(t + e - 1, e)


class _Parser:
    def __init__(self, tokens, table: dict[str, sp.Expr], allowed_plain: str):
        self.toks = tokens
        self.i = 0
        self.table = table
        self.allowed = allowed_plain
        self.depth = 0

    # -- helpers -------------------------------------------------------------------------------
    def peek(self):
        return self.toks[self.i] if self.i < len(self.toks) else (None, None, -1)

    def take(self):
        t = self.peek()
        self.i += 1
        return t

    def expect(self, op: str):
        kind, text, pos = self.take()
        if kind != "op" or text != op:
            if kind is None:
                raise AnswerError("sym.missing_paren" if op == ")" else "sym.end")
            raise AnswerError("sym.unexpected", token=_show(text), pos=pos + 1)

    def enter(self):
        self.depth += 1
        if self.depth > MAX_DEPTH:
            raise AnswerError("sym.too_deep", n=MAX_DEPTH)

    @staticmethod
    def check(node: _Node) -> _Node:
        if node.terms > MAX_TERMS:
            raise AnswerError("sym.too_big", n=MAX_TERMS)
        if node.expr.has(sp.zoo, sp.nan, sp.oo, -sp.oo):
            raise AnswerError("sym.division_by_zero")
        return node

    def starts_primary(self) -> bool:
        kind, text, _ = self.peek()
        return kind in ("num", "name") or (kind == "op" and text == "(")

    # -- grammar -------------------------------------------------------------------------------
    def expr(self) -> _Node:
        self.enter()
        node = self.term()
        while True:
            kind, text, _ = self.peek()
            if kind == "op" and text in "+-":
                self.take()
                rhs = self.term()
                node = self.check(
                    _Node(
                        node.expr + rhs.expr if text == "+" else node.expr - rhs.expr, node.terms + rhs.terms
                    )
                )
            else:
                break
        self.depth -= 1
        return node

    def term(self) -> _Node:
        node = self.unary()
        while True:
            kind, text, _ = self.peek()
            if kind == "op" and text in ("*", "/"):
                self.take()
                rhs = self.unary()
                if text == "/" and rhs.expr == 0:
                    raise AnswerError("sym.division_by_zero")
                e = node.expr * rhs.expr if text == "*" else node.expr / rhs.expr
            elif self.starts_primary():
                rhs = self.unary()
                e = node.expr * rhs.expr
            else:
                break
            node = self.check(_Node(e, node.terms * rhs.terms))
        return node

    def unary(self) -> _Node:
        kind, text, _ = self.peek()
        if kind == "op" and text in "+-":
            self.take()
            self.enter()
            node = self.unary()
            self.depth -= 1
            return _Node(-node.expr, node.terms) if text == "-" else node
        return self.power()

    def power(self) -> _Node:
        base = self.primary()
        kind, text, _ = self.peek()
        if kind == "op" and text in ("^", "**"):
            self.take()
            self.enter()
            exp = self.unary()
            self.depth -= 1
            return self.pow(base, exp.expr)
        return base

    def pow(self, base: _Node, e: sp.Expr) -> _Node:
        if not e.is_Rational:
            raise AnswerError("sym.exponent", n=MAX_EXPONENT)
        if abs(e) > MAX_EXPONENT or e.q > 2:
            raise AnswerError("sym.exponent", n=MAX_EXPONENT)
        b = base.expr
        if b.is_Rational and b != 0 and _log10(b) * abs(float(e)) > MAX_LOG10:
            raise AnswerError("sym.number_big")
        if b == 0 and e < 0:
            raise AnswerError("sym.division_by_zero")
        k = abs(int(e.p))
        return self.check(_Node(b**e, _multinomial(base.terms, k)))

    def primary(self) -> _Node:
        kind, text, pos = self.take()
        if kind is None:
            raise AnswerError("sym.end")
        if kind == "num":
            return _Node(self.number(text), 1)
        if kind == "op":
            if text == "(":
                node = self.expr()
                self.expect(")")
                return node
            raise AnswerError("sym.unexpected", token=_show(text), pos=pos + 1)
        if text in FUNCS or text.lower() in FUNCS:
            return self.call(FUNCS[text.lower()])
        if text == "pi":
            return _Node(sp.pi, 1)
        return self.name(text, pos)

    def number(self, text: str) -> sp.Expr:
        if len(text) > 24:
            raise AnswerError("sym.number_big")
        _, _, exp = text.lower().partition("e")
        if exp and abs(int(exp)) > MAX_LOG10:
            raise AnswerError("sym.number_big")
        f = Fraction(text)
        if f and abs(len(str(f.numerator)) - len(str(f.denominator))) > MAX_LOG10:
            raise AnswerError("sym.number_big")
        return sp.Rational(f.numerator, f.denominator)

    def name(self, text: str, pos: int) -> _Node:
        for t in (text, text.lower()):
            if t in self.table:
                e = self.table[t]
                return _Node(e, 2 if e.func in (sp.sin, sp.cos) and e.args[0].is_Add else 1)
        parts = self.split(text)
        if parts is None:
            raise AnswerError("sym.unknown_name", name=_show(text), allowed=self.allowed)
        # a1a2 → the tokens a1 a2 (so that m2a2^2 is m2·a2², as written)
        self.toks[self.i - 1 : self.i] = [("name", p, pos) for p in parts]
        self.i -= 1
        return self.primary()

    def split(self, text: str) -> list[str] | None:
        """``a1a2`` → [a1, a2]: the longest known names from the left, or None."""
        out, k = [], 0
        keys = sorted(self.table, key=len, reverse=True)
        while k < len(text):
            hit = next((n for n in keys if text.startswith(n, k)), None)
            if hit is None:
                return None
            out.append(hit)
            k += len(hit)
        return out

    def call(self, fn) -> _Node:
        power = None
        kind, text, _ = self.peek()
        if kind == "op" and text in ("^", "**"):  # sin^2(x) = (sin x)^2
            self.take()
            k2, t2, _ = self.take()
            if k2 != "num":
                raise AnswerError("sym.exponent", n=MAX_EXPONENT)
            power = self.number(t2)
        kind, text, _ = self.peek()
        if kind == "op" and text == "(":
            self.take()
            arg = self.expr()
            self.expect(")")
        elif kind in ("num", "name"):  # cos θ2, cos 2θ2
            arg = self.primary()
            if kind == "num" and self.peek()[0] == "name":
                arg = _Node(arg.expr * self.primary().expr, 1)
        else:
            raise AnswerError("sym.func_arg", func=fn.__name__)
        if fn is sp.sqrt:
            node = self.pow(arg, sp.Rational(1, 2))
        else:
            node = self.check(_Node(fn(arg.expr), 2))
        return self.pow(node, power) if power is not None else node


def parse(text: str, allowed: tuple[str, ...]) -> Parsed:
    """The student's ``text`` as a sympy expression in the canonical symbols ``allowed`` (names of
    :mod:`.names`); raises :class:`~app.lessons.units.AnswerError` (ui key ``sym.*``) for anything
    outside the grammar or the limits."""
    if not isinstance(text, str):
        raise AnswerError("answer.bad")
    if len(text) > MAX_CHARS:
        raise AnswerError("sym.too_long", n=MAX_CHARS)
    if not text.strip():
        raise AnswerError("answer.empty")
    tokens = tokenize(normalise(text))
    p = _Parser(tokens, lookup_table(tuple(allowed)), ", ".join(plain(a) for a in allowed))
    try:
        node = p.expr()
    except RecursionError:
        raise AnswerError("sym.too_deep", n=MAX_DEPTH) from None
    if p.i < len(tokens):
        _, text_, pos = tokens[p.i]
        raise AnswerError(
            "sym.extra_paren" if text_ == ")" else "sym.unexpected", token=_show(text_), pos=pos + 1
        )
    return Parsed(node.expr, node.terms)
