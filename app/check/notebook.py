"""``check(exercise, function)``: the programming-exercise checks for a function defined in a notebook.

The same checks as ``python -m app check`` (the same seeded cases, comparisons and messages: the
student's function is called in this process through :class:`.report.InProcess` with the runner's
conversions), so the notebook names the same first wrong step and quantity as the command line, with
the same link into the lab's stepper. :meth:`Result.view` draws the student's vectors next to the
reference ones in meshcat (:mod:`app.viewer.meshcat_view`), at the case that failed.

``function``: the function itself (its exercise's name, e.g. ``newton_euler``), or a mapping of names
to functions (``globals()`` of the notebook works), or a module. The cuboid exercise needs both
``cuboid_inertia_corner`` and ``cuboid_inertia_center``.

>>> import numpy as np
>>> def steiner(I_c, m, u_c):
...     return I_c + m * (u_c @ u_c * np.eye(3) - np.outer(u_c, u_c))
>>> check("steiner", steiner, cases=3)
PASS steiner: all 3 cases agree with app.dynamics.inertia.steiner
>>> check("steiner", lambda I_c, m, u_c: I_c + m * (u_c @ u_c) * np.eye(3), cases=3).passed
False
"""

from __future__ import annotations

import html
from collections.abc import Mapping
from dataclasses import dataclass
from types import ModuleType

import numpy as np

from app.notation import FORWARD

from . import EXERCISES
from .report import CheckError, InProcess, Report

#: the functions each exercise calls (as in the skeletons of exercises/)
FUNCTIONS: dict[str, tuple[str, ...]] = {
    "cuboid": ("cuboid_inertia_corner", "cuboid_inertia_center"),
    "steiner": ("steiner",),
    "forward-step": ("forward_step",),
    "newton-euler": ("newton_euler",),
}
LAB = "http://127.0.0.1:8000"  # where `make run` serves the lab
YOURS = "#222222"  # the colour of the student's vectors in the view


def _functions(exercise: str, function) -> dict:
    names = FUNCTIONS[exercise]
    if isinstance(function, Mapping):
        return {k: function[k] for k in names if k in function}
    if isinstance(function, ModuleType):
        return {k: getattr(function, k) for k in names if hasattr(function, k)}
    if callable(function):
        if len(names) > 1:
            name = getattr(function, "__name__", "")
            missing = [k for k in names if k != name]
            raise CheckError(
                f"the {exercise} exercise needs {' and '.join(names)}: pass a dict of both "
                f"(or globals()); missing {', '.join(missing)}"
            )
        return {names[0]: function}
    raise CheckError(f"expected a function, a dict of functions or a module, got {type(function).__name__}")


@dataclass
class Result:
    """A check's report (``passed``, ``cases``, ``message``, ``where``, ``stepper``) in a notebook:
    printed as the CLI prints it, shown as HTML with the stepper link, :meth:`view` in meshcat."""

    report: Report
    functions: dict
    seed: int
    cases: int

    def __getattr__(self, name):
        return getattr(self.__dict__["report"], name)

    @property
    def stepper_url(self) -> str | None:
        return LAB + self.report.stepper if self.report.stepper else None

    def __repr__(self) -> str:
        rep = self.report
        text = f"{'PASS' if rep.passed else 'FAIL'} {rep.exercise}: {rep.message}"
        if rep.stepper:
            text += f"\n  open the stepper there: {self.stepper_url}"
        return text

    def _repr_html_(self) -> str:
        rep = self.report
        colour = "#1a7f37" if rep.passed else "#cf222e"
        url = self.stepper_url
        link = f' — <a href="{html.escape(url)}" target="_blank">open the stepper there</a>' if url else ""
        return (
            f'<div><b style="color:{colour}">{"PASS" if rep.passed else "FAIL"}</b> {rep.exercise}: '
            f"<pre style='display:inline;white-space:pre-wrap'>{html.escape(rep.message)}</pre>"
            f"{link}</div>"
        )

    def failing_case(self):
        """(robot, q, q̇, q̈, f_N, link or None) of the Newton–Euler case that failed, or None."""
        from .newton_euler import _cases_ne

        rep = self.report
        if rep.passed or rep.exercise not in ("newton-euler", "forward-step") or not rep.where.get("robot"):
            return None
        cases = _cases_ne(np.random.default_rng(self.seed), self.cases)
        if rep.exercise == "newton-euler":
            robot, q, qd, qdd, f_N = cases[rep.cases - 1]
            return robot, q, qd, qdd, f_N, None
        count = 0
        for robot, q, qd, qdd, f_N in cases:
            if count + robot.dof >= rep.cases:
                return robot, q, qd, qdd, f_N, rep.cases - count
            count += robot.dof
        return None

    def student_arrays(self) -> dict | None:
        """The student's vectors at the failing case as {key: (n, 3)} (forward rows = links 1 … n;
        ``f``, ``n`` rows = i = 0 … n-1), from their function; None if there is no such case."""
        from app.dynamics.newton_euler import base_acceleration, newton_euler

        from .newton_euler import _links_table

        case = self.failing_case()
        if case is None:
            return None
        robot, q, qd, qdd, f_N, _ = case
        n = robot.dof
        fn = InProcess(self.functions)
        out = {k: np.full((n, 3), np.nan) for k in (*FORWARD, "f", "n")}
        if self.report.exercise == "newton-euler":
            g0 = robot.T_base[:3, :3].T @ robot.gravity
            call = {"links": _links_table(robot), "q": q.tolist(), "qd": qd.tolist(), "qdd": qdd.tolist()}
            call |= {"g0": g0.tolist(), "f_N": None if f_N is None else f_N.tolist(), "n_N": None}
            got = fn.run("newton_euler", [call])[0]
            rows = (
                [*(got.get("forward") or []), *(got.get("backward") or [])] if isinstance(got, dict) else []
            )
            for r, rec in enumerate(rows[: 2 * n]):
                keys = FORWARD if r < n else ("f", "n")
                for k in keys:
                    if isinstance(rec, dict) and np.shape(rec.get(k)) == (3,):
                        out[k][r % n] = rec[k]
            return out
        tr = newton_euler(robot, q, qd, qdd)
        vd0 = base_acceleration(robot, None)
        for p in range(n):
            prev = tr.forward[p - 1] if p else np.array([np.zeros(3), np.zeros(3), vd0, *[np.zeros(3)] * 3])
            link = robot.links[p]
            call = {
                "joint": robot.joints[p].type,
                "R": tr.R_i_ip1[p].tolist(),
                "u_next": tr.u_next[p].tolist(),
            }
            call |= {"e_z": robot.joints[p].axis.tolist(), "qd": float(qd[p]), "qdd": float(qdd[p])}
            call |= {"omega": prev[0].tolist(), "omegad": prev[1].tolist(), "vd": prev[2].tolist()}
            call |= {"u_c": link.u_c.tolist(), "m": float(link.mass), "I_c": link.I_c.tolist()}
            got = fn.run("forward_step", [call])[0]
            for k in FORWARD:
                if isinstance(got, dict) and np.shape(got.get(k)) == (3,):
                    out[k][p] = got[k]
        return out

    def view(self, *, live: bool = False, quantities=None):
        """meshcat: the reference vectors (the notation's colours) and the student's (dark grey) of
        ``quantities`` (default: the one that failed) at the failing case; None if it passed."""
        from app.dynamics.newton_euler import newton_euler
        from app.viewer.meshcat_view import show

        case = self.failing_case()
        if case is None:
            return None
        robot, q, qd, qdd, f_N, _ = case
        tr = newton_euler(robot, q, qd, qdd, f_N=f_N)
        ref = {k: tr.forward[:, j] for j, k in enumerate(FORWARD)}
        ref |= {"f": tr.backward[:-1, 0], "n": tr.backward[:-1, 1]}
        qty = self.report.where.get("quantity")
        chosen = tuple(quantities or ([qty] if qty in ref else ["omega"]))
        mine = self.student_arrays() or {}
        v = show(robot, {"q": q, "qd": qd, "qdd": qdd}, live=live)
        v.trace_vectors(ref, q, prefix="reference", quantities=chosen)
        v.trace_vectors({k: np.nan_to_num(a) for k, a in mine.items()}, q, prefix="yours", colour=YOURS,
                        quantities=chosen, ref=ref)  # fmt: skip
        return v


def check(exercise: str, function, *, seed: int = 0, cases: int = 10) -> Result:
    """Check ``function`` (see the module docstring) as ``python -m app check exercise`` would."""
    if exercise not in EXERCISES:
        raise KeyError(f"no exercise '{exercise}'; choose one of {', '.join(sorted(EXERCISES))}")
    funcs = _functions(exercise, function)
    cases = max(1, int(cases))
    try:
        rep = EXERCISES[exercise](InProcess(funcs), np.random.default_rng(seed), cases, 0.0)
    except CheckError as exc:
        rep = Report(exercise, passed=False, message=str(exc))
    return Result(rep, funcs, seed, cases)
