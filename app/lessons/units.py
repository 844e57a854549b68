"""Numbers with units, as students type them: ``1,5``, ``-0.25e-3``, ``1500 N·mm``, ``pi/6``, ``30°``.

Every unit belongs to one family (torque, force, angle, …) and has a factor to SI: the value in SI is
``number · factor``. A family's first unit is its SI unit. Spellings are normalised first (``Nm``,
``N m``, ``N*m``, ``N.m`` → ``N·m``; ``s^2``, ``s2`` → ``s²``; ``°``, ``grad`` → ``deg``).
"""

from __future__ import annotations

import ast
import math
import operator
import re

#: family → {unit: factor to SI}; the first entry of each family is the SI unit.
FAMILIES: dict[str, dict[str, float]] = {
    "torque": {"N·m": 1.0, "N·mm": 1e-3, "kN·m": 1e3},
    "force": {"N": 1.0, "kN": 1e3, "mN": 1e-3},
    "length": {"m": 1.0, "cm": 1e-2, "mm": 1e-3},
    "velocity": {"m/s": 1.0, "mm/s": 1e-3},
    "acceleration": {"m/s²": 1.0, "cm/s²": 1e-2, "mm/s²": 1e-3},
    "angle": {"rad": 1.0, "deg": math.pi / 180.0},
    "angular_velocity": {"rad/s": 1.0, "deg/s": math.pi / 180.0},
    "angular_acceleration": {"rad/s²": 1.0, "deg/s²": math.pi / 180.0},
    "inertia": {"kg·m²": 1.0, "kg·cm²": 1e-4, "kg·mm²": 1e-6, "g·cm²": 1e-7},
    "energy": {"J": 1.0, "mJ": 1e-3, "kJ": 1e3},
    "mass": {"kg": 1.0, "g": 1e-3},
    "one": {"": 1.0},
}

#: unit → LaTeX (inside \mathrm{})
_TEX = {
    "N·m": r"N\,m",
    "N·mm": r"N\,mm",
    "kN·m": r"kN\,m",
    "m/s²": r"m/s^2",
    "cm/s²": r"cm/s^2",
    "mm/s²": r"mm/s^2",
    "rad/s²": r"rad/s^2",
    "deg/s²": r"{}^{\circ}/s^2",
    "deg/s": r"{}^{\circ}/s",
    "deg": r"{}^{\circ}",
    "kg·m²": r"kg\,m^2",
    "kg·cm²": r"kg\,cm^2",
    "kg·mm²": r"kg\,mm^2",
    "g·cm²": r"g\,cm^2",
}


class AnswerError(ValueError):
    """An answer that cannot be read; ``key`` names the message (de/en in :mod:`.ui`), ``params`` fill it."""

    def __init__(self, key: str, **params):
        super().__init__(key, params)
        self.key = key
        self.params = params


def family_of(unit: str) -> str:
    """The family a (normalised) unit belongs to; ``KeyError`` if unknown."""
    for fam, units in FAMILIES.items():
        if unit in units:
            return fam
    raise KeyError(unit)


def si_unit(family: str) -> str:
    return next(iter(FAMILIES[family]))


def factor(unit: str) -> float:
    return FAMILIES[family_of(unit)][unit]


def unit_tex(unit: str) -> str:
    if not unit:
        return ""
    return _TEX.get(unit, unit.replace("·", r"\,").replace("²", "^2"))


def unit_text(unit: str) -> str:
    return "°" if unit == "deg" else unit.replace("deg/", "°/")


_SEP = re.compile(r"(?<=[A-Za-z])\s*[*⋅•.· ]\s*(?=[A-Za-z])")
_ALIASES = {
    "Nm": "N·m",
    "Nmm": "N·mm",
    "kNm": "kN·m",
    "kgm²": "kg·m²",
    "kgcm²": "kg·cm²",
    "kgmm²": "kg·mm²",
    "gcm²": "g·cm²",
    "°": "deg",
    "grad": "deg",
    "Grad": "deg",
    "degree": "deg",
    "degrees": "deg",
    "°/s": "deg/s",
    "°/s²": "deg/s²",
    "grad/s": "deg/s",
    "grad/s²": "deg/s²",
    "Joule": "J",
}


def normalise_unit(text: str) -> str:
    """A unit as typed → the canonical spelling used in :data:`FAMILIES` (unknown units pass through)."""
    s = text.strip()
    s = s.replace("^2", "²").replace("**2", "²").replace("\u00b2", "²")
    s = re.sub(r"(?<=[a-z])2$", "²", s)  # m/s2, kgm2
    s = _SEP.sub("·", s)
    s = s.replace(" ", "")
    compact = s.replace("·", "")
    return _ALIASES.get(s) or _ALIASES.get(compact) or s


_ALL_ALIASES = sorted(
    {
        *(u for units in FAMILIES.values() for u in units if u),
        *_ALIASES,
        "N m",
        "N*m",
        "N mm",
        "N*mm",
        "kg m²",
        "kg*m^2",
        "kg m^2",
        "m/s^2",
        "m/s2",
        "rad/s^2",
        "rad/s2",
        "deg/s^2",
        "deg/s2",
        "kgm^2",
        "kg·m^2",
        "mm/s^2",
        "cm/s^2",
        "°/s^2",
    },
    key=len,
    reverse=True,
)


# --- numbers -------------------------------------------------------------------------------------

_BINOPS = {
    ast.Add: operator.add,
    ast.Sub: operator.sub,
    ast.Mult: operator.mul,
    ast.Div: operator.truediv,
    ast.Pow: operator.pow,
}
_NAMES = {"pi": math.pi, "π": math.pi, "e": math.e}
_FUNCS = {"sqrt": math.sqrt}


def _eval(node) -> float:
    if isinstance(node, ast.Expression):
        return _eval(node.body)
    if (
        isinstance(node, ast.Constant)
        and isinstance(node.value, (int, float))
        and not isinstance(node.value, bool)
    ):
        return float(node.value)
    if isinstance(node, ast.UnaryOp) and isinstance(node.op, (ast.UAdd, ast.USub)):
        v = _eval(node.operand)
        return -v if isinstance(node.op, ast.USub) else v
    if isinstance(node, ast.BinOp) and type(node.op) in _BINOPS:
        a, b = _eval(node.left), _eval(node.right)
        if isinstance(node.op, ast.Pow) and abs(b) > 64:
            raise ValueError("exponent too large")
        return _BINOPS[type(node.op)](a, b)
    if isinstance(node, ast.Name) and node.id in _NAMES:
        return _NAMES[node.id]
    if (
        isinstance(node, ast.Call)
        and isinstance(node.func, ast.Name)
        and node.func.id in _FUNCS
        and len(node.args) == 1
        and not node.keywords
    ):
        return _FUNCS[node.func.id](_eval(node.args[0]))
    raise ValueError("not a number")


def parse_number(text: str) -> float:
    """A number as typed: decimal comma or point, ``−``, ``1.5e-3``, ``1,5·10^-3``, ``pi/6``, ``sqrt(2)/2``.

    Raises :class:`AnswerError` (``answer.not_a_number``) for anything else.
    """
    raw = str(text).strip()
    if not raw or len(raw) > 80:
        raise AnswerError("answer.empty" if not raw else "answer.not_a_number", text=raw[:20])
    s = raw.replace("\u2212", "-").replace("\u2009", "").replace("\u00a0", "")
    s = s.replace("π", "pi")
    if "," in s and "." not in s:
        s = s.replace(",", ".")
    s = re.sub(r"\s*[·×*]\s*10\s*\^\s*\(?([+-]?\d+)\)?", r"e\1", s)  # 1.5·10^-3
    s = s.replace("^", "**").replace("·", "*").replace("×", "*")
    try:
        v = _eval(ast.parse(s, mode="eval"))
    except (SyntaxError, ValueError, ZeroDivisionError, OverflowError, TypeError, RecursionError):
        raise AnswerError("answer.not_a_number", text=raw[:20]) from None
    if not math.isfinite(v):
        raise AnswerError("answer.not_a_number", text=raw[:20])
    return v


def split_unit(text: str) -> tuple[str, str | None]:
    """Split ``"1500 N·mm"`` → ``("1500", "N·mm")``; a trailing unit is recognised from a known list."""
    s = str(text).strip()
    for alias in _ALL_ALIASES:
        if not s.endswith(alias):
            continue
        rest = s[: len(s) - len(alias)]
        head = rest.rstrip()
        # "pi rad" (separated) is fine; "2pim" is not read as "2pi" + "m"
        if head and (not head[-1].isalpha() or len(rest) > len(head)):
            return head, normalise_unit(alias)
    return s, None


def to_si(text: str, unit: str | None, family: str) -> tuple[float, str]:
    """The value in SI of a typed number with an optional unit inside the text and a selected ``unit``.

    A unit typed into the text wins over the selected one. Raises :class:`AnswerError` for a number
    that cannot be read or a unit of the wrong family (``answer.wrong_family``).
    """
    head, typed = split_unit(text)
    chosen = typed or (normalise_unit(unit) if unit else si_unit(family))
    if family == "one":
        chosen = ""
    units = FAMILIES[family]
    if chosen not in units:
        raise AnswerError("answer.wrong_family", unit=chosen, allowed=", ".join(unit_text(u) for u in units))
    return parse_number(head) * units[chosen], chosen
