"""Numbers for display in lesson text and in LaTeX, per language (German: decimal comma).

Every displayed number is rounded to ``digits`` significant digits (default 4); trailing zeros are
dropped, ``−0`` never appears, and very large or small magnitudes get a power of ten.
"""

from __future__ import annotations

import math

import numpy as np

from .units import unit_tex, unit_text

MINUS = "\u2212"


def _plain(x: float, digits: int) -> tuple[str, int | None]:
    """(mantissa text with '.' as decimal point, exponent or None)."""
    if x == 0 or not math.isfinite(x):
        return ("0" if x == 0 else str(x)), None
    a = abs(x)
    if a < 5 * 10.0 ** (-12):
        return "0", None
    exp = math.floor(math.log10(a))
    if -4 <= exp < 9:
        decimals = max(digits - 1 - exp, 0)
        s = f"{x:.{decimals}f}"
        if "." in s:
            s = s.rstrip("0").rstrip(".")
        if s in ("-0", ""):
            s = "0"
        return s, None
    m = x / 10.0**exp
    s = f"{m:.{max(digits - 1, 0)}f}".rstrip("0").rstrip(".")
    if s in ("10", "-10"):  # rounding carried over
        s, exp = ("1" if s == "10" else "-1"), exp + 1
    return s, exp


def num_text(x: float, lang: str = "en", digits: int = 4) -> str:
    """``-1234.5`` → ``−1235`` (4 digits); ``0.5`` → ``0,5`` in German."""
    s, exp = _plain(float(x), digits)
    if lang == "de":
        s = s.replace(".", ",")
    s = s.replace("-", MINUS)
    if exp is not None:
        s += f"·10^{exp}".replace("-", MINUS)
    return s


def num_tex(x: float, lang: str = "en", digits: int = 4) -> str:
    s, exp = _plain(float(x), digits)
    if lang == "de":
        s = s.replace(".", "{,}")
    if exp is not None:
        s += rf"\cdot 10^{{{exp}}}"
    return s


def int_text(n: int) -> str:
    return str(int(n)).replace("-", MINUS)


def value_text(v, lang: str = "en", digits: int = 4, unit: str = "") -> str:
    """A scalar, vector or matrix as plain text: ``(1,5; 0; −2)`` for vectors (German ``;`` separator)."""
    a = np.asarray(v, dtype=float)
    sep = "; " if lang == "de" else ", "
    if a.ndim == 0:
        s = num_text(float(a), lang, digits)
    elif a.ndim == 1:
        s = "(" + sep.join(num_text(float(x), lang, digits) for x in a) + ")"
    else:
        s = "[" + " | ".join(sep.join(num_text(float(x), lang, digits) for x in row) for row in a) + "]"
    u = unit_text(unit)
    if not u:
        return s
    return s + ("" if u == "°" else "\u2009") + u


def value_tex(v, lang: str = "en", digits: int = 4, unit: str = "", row: bool = False) -> str:
    """A scalar, column vector (pmatrix; ``row`` = an inline tuple) or matrix (bmatrix) in LaTeX, with
    ``\\,\\mathrm{unit}``."""
    a = np.asarray(v, dtype=float)
    if a.ndim == 0:
        s = num_tex(float(a), lang, digits)
    elif a.ndim == 1 and row:
        sep = r";\ " if lang == "de" else r",\ "
        s = r"\left(" + sep.join(num_tex(float(x), lang, digits) for x in a) + r"\right)"
    elif a.ndim == 1:
        s = r"\begin{pmatrix}" + r" \\ ".join(num_tex(float(x), lang, digits) for x in a) + r"\end{pmatrix}"
    else:
        rows = [" & ".join(num_tex(float(x), lang, digits) for x in row) for row in a]
        s = r"\begin{bmatrix}" + r" \\ ".join(rows) + r"\end{bmatrix}"
    if unit:
        s += (r"\," if unit != "deg" else "") + rf"\mathrm{{{unit_tex(unit)}}}"
    return s
