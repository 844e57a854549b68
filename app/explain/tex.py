"""LaTeX for numbers, vectors, matrices and the lecture's indexed symbols (used by the equation records
and the exports of :mod:`app.explain`).

>>> fmt(0.5), fmt(-1e-14), fmt(12345.678), fmt(2.5e-7)
('0.5', '0', '1.235\\\\cdot 10^{4}', '2.5\\\\cdot 10^{-7}')
>>> coef(-0.8), coef(2.0)
('(-0.8)', '2')
>>> tex_vec([1.0, 0.0, -2.0])
'\\\\begin{pmatrix}1\\\\\\\\ 0\\\\\\\\ -2\\\\end{pmatrix}'
>>> sym(r"\\vec\\omega", 1, 2), rot(2, 1)
('{}^{1}\\\\vec\\\\omega_{2}', '{}^{2}_{1}R')
"""

from __future__ import annotations

import numpy as np


def fmt(x: float) -> str:
    """A number for display: 4 significant digits, no '-0', powers of ten as ``\\cdot 10^{k}``."""
    if abs(x) < 5e-13:
        return "0"
    s = f"{x:.4g}"
    if "e" in s:
        m, e = s.split("e")
        return rf"{m}\cdot 10^{{{int(e)}}}"
    return s


def coef(x: float) -> str:
    """A scalar factor in a product: negative values in parentheses ("+ (-0.8)\\,e", not "+ -0.8\\,e")."""
    s = fmt(float(x))
    return f"({s})" if s.startswith("-") else s


def tex_vec(v) -> str:
    """A column vector as a ``pmatrix``."""
    return r"\begin{pmatrix}" + r"\\ ".join(fmt(float(x)) for x in v) + r"\end{pmatrix}"


def tex_mat(M) -> str:
    """A matrix as a ``bmatrix``."""
    rows = [" & ".join(fmt(float(x)) for x in row) for row in np.asarray(M)]
    return r"\begin{bmatrix}" + r"\\ ".join(rows) + r"\end{bmatrix}"


def tex_val(v) -> str:
    """A scalar, vector or matrix."""
    a = np.asarray(v, dtype=float)
    if a.ndim == 0:
        return fmt(float(a))
    if a.ndim == 1:
        return tex_vec(a)
    return tex_mat(a)


def sym(name: str, frame, sub) -> str:
    """ᶠname_sub in LaTeX: ``name`` expressed in frame ``frame`` (None: no frame), with subscript ``sub``."""
    pre = f"{{}}^{{{frame}}}" if frame is not None else ""
    return f"{pre}{name}_{{{sub}}}"


def rot(to, frm) -> str:
    """ᵗᵒ_ᶠʳᵒᵐR: the rotation that takes coordinates in {frm} to {to}."""
    return f"{{}}^{{{to}}}_{{{frm}}}R"
