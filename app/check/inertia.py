"""Checks of the inertia exercises against :mod:`app.dynamics.inertia`: ``cuboid`` (ᴬI about the corner,
ᶜI about the centre) and ``steiner`` (Steiner's theorem in matrix form), with hints for the two
classic mistakes of each (sign of the products of inertia, the wrong point; uᵀu instead of u·uᵀ)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from app.dynamics import inertia

from .report import Report, _args_text, _differs, _error_of, _fmt, run_student


def _cuboid_cases(rng, n: int) -> list[dict]:
    return [
        {
            "m": float(rng.uniform(0.5, 20)),
            "w": float(rng.uniform(0.05, 2)),
            "l": float(rng.uniform(0.05, 2)),
            "h": float(rng.uniform(0.05, 2)),
        }
        for _ in range(n)
    ]


def check_cuboid(path: Path, rng, n: int, timeout: float) -> Report:
    """``cuboid_inertia_corner(m, w, l, h)`` and ``cuboid_inertia_center(m, w, l, h)`` (kg, m → kg·m²)."""
    rep = Report("cuboid")
    cases = _cuboid_cases(rng, n)
    for fname, ref, other in (
        ("cuboid_inertia_corner", inertia.cuboid_inertia_corner, inertia.cuboid_inertia_center),
        ("cuboid_inertia_center", inertia.cuboid_inertia_center, inertia.cuboid_inertia_corner),
    ):
        results = run_student(path, fname, cases, timeout)
        for kw, got in zip(cases, results, strict=True):
            rep.cases += 1
            err = _error_of(got)
            expected = ref(**kw)
            if err or _differs(got, expected):
                rep.passed = False
                hint = ""
                if not err:
                    g = np.asarray(got, dtype=float)
                    flipped = expected * np.where(np.eye(3, dtype=bool), 1.0, -1.0)
                    if g.shape == (3, 3) and not _differs(g, flipped):
                        hint = " Hint: the tensor holds the products of inertia with a minus sign (−i_xy)."
                    elif g.shape == (3, 3) and not _differs(g, other(**kw)):
                        hint = " Hint: this is the tensor about the other point (corner A vs centre C)."
                rep.message = (
                    f"{fname}({_args_text(kw)}): "
                    + (err if err else f"expected {_fmt(expected)} got {_fmt(got)}.")
                    + hint
                )
                rep.where = {"function": fname, "args": kw}
                return rep
    rep.message = f"all {rep.cases} cases agree with app.dynamics.inertia"
    return rep


def _random_tensor(rng) -> np.ndarray:
    I = inertia.cuboid_inertia_center(
        float(rng.uniform(0.5, 10)), *(float(x) for x in rng.uniform(0.1, 2, 3))
    )
    A = rng.normal(size=(3, 3))
    Q, _ = np.linalg.qr(A)
    return Q @ I @ Q.T


def check_steiner(path: Path, rng, n: int, timeout: float) -> Report:
    """``steiner(I_c, m, u_c)``: ᴬI = ᶜI + m(uᵀu·E − u·uᵀ) (kg·m², kg, m)."""
    rep = Report("steiner")
    cases = [
        {
            "I_c": _random_tensor(rng).tolist(),
            "m": float(rng.uniform(0.5, 10)),
            "u_c": rng.uniform(-1, 1, 3).tolist(),
        }
        for _ in range(n)
    ]
    results = run_student(path, "steiner", cases, timeout)
    for kw, got in zip(cases, results, strict=True):
        rep.cases += 1
        err = _error_of(got)
        expected = inertia.steiner(kw["I_c"], kw["m"], kw["u_c"])
        if err or _differs(got, expected):
            rep.passed = False
            u = np.asarray(kw["u_c"])
            hint = ""
            if not err and not _differs(got, np.asarray(kw["I_c"]) + kw["m"] * float(u @ u) * np.eye(3)):
                hint = " Hint: the outer product u·uᵀ is missing (the slide misprints it as uᵀu)."
            rep.message = (
                "steiner(I_c, m, u_c) with "
                + _args_text(kw)
                + ": "
                + (err if err else f"expected {_fmt(expected)} got {_fmt(got)}.")
                + hint
            )
            rep.where = {"function": "steiner", "args": kw}
            return rep
    rep.message = f"all {rep.cases} cases agree with app.dynamics.inertia.steiner"
    return rep
