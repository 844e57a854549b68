"""``python -m app check <exercise> <file.py>``: check a programming exercise from ``exercises/``.

The student's file is imported in a separate Python process (``app/lessons/check_runner.py``, with a
timeout), its function is called on seeded random inputs, and the results are compared with
:mod:`app.dynamics`. Exercises:

* ``cuboid`` — ``cuboid_inertia_corner(m, w, l, h)`` and ``cuboid_inertia_center(m, w, l, h)``
* ``steiner`` — ``steiner(I_c, m, u_c)``
* ``forward-step`` — ``forward_step(...)``: one step of the forward pass (link i → i+1)
* ``newton-euler`` — ``newton_euler(links, q, qd, qdd, g0, f_N, n_N)``: the whole recursion

For Newton–Euler the report names the first step and quantity that differs, in the lecture's order
(e.g. "forward pass, link 2, ²ω̇_2: expected … got …"), with a link into the lab's stepper there.
Exit status: 0 all passed, 1 a check failed, 2 the command was used wrongly.
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

RUNNER = Path(__file__).resolve().parent / "lessons" / "check_runner.py"
SUP = str.maketrans("0123456789", "⁰¹²³⁴⁵⁶⁷⁸⁹")
SYMBOL = {
    "omega": "ω",
    "omegad": "ω̇",
    "vd": "v̇",
    "vd_c": "v̇_C",
    "f_c": "f_C",
    "n_c": "n_C",
    "f": "f",
    "n": "n",
}
FORWARD = ("omega", "omegad", "vd", "vd_c", "f_c", "n_c")
RTOL = 1e-6


@dataclass
class Report:
    exercise: str
    passed: bool = True
    cases: int = 0
    message: str = ""
    where: dict = field(default_factory=dict)
    stepper: str | None = None

    def as_dict(self) -> dict:
        return {
            "exercise": self.exercise,
            "passed": self.passed,
            "cases": self.cases,
            "message": self.message,
            "where": self.where,
            "stepper": self.stepper,
        }


class CheckError(Exception):
    """The student's file could not be run (import error, missing function, timeout)."""


def run_student(path: Path, function: str, calls: list[dict], timeout: float) -> list:
    """Call ``function(**kwargs)`` from ``path`` for every kwargs in ``calls``, in a separate process."""
    req = json.dumps({"file": str(path), "function": function, "calls": calls})
    try:
        proc = subprocess.run(
            [sys.executable, "-I", str(RUNNER)],
            input=req,
            capture_output=True,
            text=True,
            timeout=timeout,
            check=False,
        )
    except subprocess.TimeoutExpired:
        raise CheckError(f"{function}() did not finish within {timeout:g} s (an endless loop?)") from None
    try:
        out = json.loads(proc.stdout)
    except json.JSONDecodeError:
        tail = (proc.stderr or proc.stdout).strip().splitlines()[-3:]
        raise CheckError("the file could not be run: " + " | ".join(tail)) from None
    if not out.get("ok"):
        raise CheckError(out.get("error", "unknown error"))
    return out["results"]


def sym(qty: str, i: int) -> str:
    """²ω̇_2, ²v̇_C2, ¹f_1, τ_2 (i = frame / link index as in the lecture)."""
    if qty == "tau":
        return f"τ_{i + 1}"
    s = SYMBOL[qty]
    if s.endswith("_C"):
        return f"{str(i).translate(SUP)}{s}{i}"
    return f"{str(i).translate(SUP)}{s}_{i}"


def _fmt(v) -> str:
    a = np.asarray(v, dtype=float)
    if a.ndim == 0:
        return f"{float(a):.6g}"
    return np.array2string(a, precision=5, suppress_small=True, separator=", ").replace("\n", "")


def _differs(got, expected) -> bool:
    try:
        g = np.asarray(got, dtype=float)
    except (TypeError, ValueError):
        return True
    e = np.asarray(expected, dtype=float)
    if g.shape != e.shape:
        return True
    scale = max(1.0, float(np.abs(e).max(initial=0.0)))
    return not bool(np.all(np.abs(g - e) <= RTOL * scale))


def _error_of(result) -> str | None:
    return result.get("__error__") if isinstance(result, dict) else None


# --- inertia exercises ----------------------------------------------------------------------------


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


def _args_text(kwargs: dict) -> str:
    return ", ".join(f"{k}={_fmt(v)}" for k, v in kwargs.items())


def check_cuboid(path: Path, rng, n: int, timeout: float) -> Report:
    from app.dynamics import inertia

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


def _random_tensor(rng, inertia) -> np.ndarray:
    I = inertia.cuboid_inertia_center(
        float(rng.uniform(0.5, 10)), *(float(x) for x in rng.uniform(0.1, 2, 3))
    )
    A = rng.normal(size=(3, 3))
    Q, _ = np.linalg.qr(A)
    return Q @ I @ Q.T


def check_steiner(path: Path, rng, n: int, timeout: float) -> Report:
    from app.dynamics import inertia

    rep = Report("steiner")
    cases = [
        {
            "I_c": _random_tensor(rng, inertia).tolist(),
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


# --- Newton–Euler exercises ---------------------------------------------------------------------------

NE_ROBOTS = ("lecture-2link", "planar-3r", "puma560", "stanford-arm", "scara")


def _random_state(robot, rng) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    lo = np.maximum(robot.lower, -np.pi)
    hi = np.minimum(robot.upper, np.pi)
    return rng.uniform(lo, hi), rng.normal(size=robot.dof), rng.normal(size=robot.dof)


def _links_table(robot) -> list[dict]:
    return [
        {
            "joint": j.type,
            "a": float(row["a"]),
            "alpha": float(row["alpha"]),
            "d": float(row["d"]),
            "theta": float(row["theta"]),
            "mass": float(lk.mass),
            "com": np.asarray(lk.u_c, float).tolist(),
            "inertia": np.asarray(lk.I_c, float).tolist(),
        }
        for j, lk, row in zip(robot.joints, robot.links, robot.dh, strict=True)
    ]


def _lab_link(robot, q, qd, qdd, step: str, f_N=None) -> str:
    from app.lessons.placeholders import lab_url

    st = {"q": q, "qd": qd, "qdd": qdd, "gravity": None, "friction": None, "f_N": f_N, "n_N": None}
    return lab_url(robot, st, extra={"mode": "ne", "step": step})


def _cases_ne(rng, n: int):
    """(robot, q, qd, qdd, f_N) — the first robot is the lecture's arm, later ones are spatial."""
    from app.dynamics.library import builtin_robot

    out = []
    for k in range(n):
        robot = builtin_robot(NE_ROBOTS[k % len(NE_ROBOTS)])
        q, qd, qdd = _random_state(robot, rng)
        f_N = rng.normal(size=3) if k >= len(NE_ROBOTS) else None
        out.append((robot, q, qd, qdd, f_N))
    return out


def check_forward_step(path: Path, rng, n: int, timeout: float) -> Report:
    from app.dynamics.newton_euler import base_acceleration, newton_euler

    rep = Report("forward-step")
    calls, meta = [], []
    for robot, q, qd, qdd, _ in _cases_ne(rng, n):
        tr = newton_euler(robot, q, qd, qdd)
        vd0 = base_acceleration(robot, None)
        for p in range(robot.dof):
            prev = tr.forward[p - 1] if p else np.array([np.zeros(3), np.zeros(3), vd0, *[np.zeros(3)] * 3])
            link = robot.links[p]
            calls.append(
                {
                    "joint": robot.joints[p].type,
                    "R": tr.R[p].tolist(),
                    "u_next": tr.u_next[p].tolist(),
                    "e_z": robot.joints[p].axis.tolist(),
                    "qd": float(qd[p]),
                    "qdd": float(qdd[p]),
                    "omega": prev[0].tolist(),
                    "omegad": prev[1].tolist(),
                    "vd": prev[2].tolist(),
                    "u_c": link.u_c.tolist(),
                    "m": float(link.mass),
                    "I_c": link.I_c.tolist(),
                }
            )
            meta.append((robot, q, qd, qdd, p, tr.forward[p]))
    results = run_student(path, "forward_step", calls, timeout)
    for (robot, q, qd, qdd, p, expected), got in zip(meta, results, strict=True):
        rep.cases += 1
        i = p + 1
        err = _error_of(got)
        if err or not isinstance(got, dict):
            rep.passed = False
            rep.message = f"{robot.id}, link {i}: " + (err or "forward_step must return a dict")
            rep.where = {"robot": robot.id, "link": i}
            return rep
        for k, qty in enumerate(FORWARD):
            if qty not in got or _differs(got[qty], expected[k]):
                rep.passed = False
                step = f"forward.{qty}.{i}"
                rep.where = {"robot": robot.id, "pass": "forward", "link": i, "quantity": qty, "step": step}
                rep.message = (
                    f"{robot.id} ({robot.joints[p].type} joint {i}), forward step to link {i}, "
                    f"{sym(qty, i)}: expected {_fmt(expected[k])} got "
                    f"{_fmt(got[qty]) if qty in got else 'nothing (key missing)'}"
                )
                rep.stepper = _lab_link(robot, q, qd, qdd, step)
                return rep
    rep.message = f"all {rep.cases} steps agree with app.dynamics.newton_euler"
    return rep


def check_newton_euler(path: Path, rng, n: int, timeout: float) -> Report:
    from app.dynamics.newton_euler import newton_euler

    rep = Report("newton-euler")
    cases = _cases_ne(rng, n)
    calls = []
    for robot, q, qd, qdd, f_N in cases:
        g0 = robot.T_base[:3, :3].T @ robot.gravity
        calls.append(
            {
                "links": _links_table(robot),
                "q": q.tolist(),
                "qd": qd.tolist(),
                "qdd": qdd.tolist(),
                "g0": g0.tolist(),
                "f_N": None if f_N is None else f_N.tolist(),
                "n_N": None,
            }
        )
    results = run_student(path, "newton_euler", calls, timeout)
    for (robot, q, qd, qdd, f_N), got in zip(cases, results, strict=True):
        rep.cases += 1
        tr = newton_euler(robot, q, qd, qdd, f_N=f_N)
        where = f"{robot.id} at q = {_fmt(q)}, q̇ = {_fmt(qd)}, q̈ = {_fmt(qdd)}" + (
            f", f_N = {_fmt(f_N)}" if f_N is not None else ""
        )
        err = _error_of(got)
        if err or not isinstance(got, dict):
            rep.passed = False
            rep.message = f"{where}: " + (err or "newton_euler must return a dict")
            rep.where = {"robot": robot.id}
            return rep
        problem = _first_ne_difference(robot, tr, got)
        if problem:
            pas, i, qty, exp, val = problem
            rep.passed = False
            step = f"{pas}.{qty}.{i}"
            label = "forward pass, link" if pas == "forward" else "backward pass, i ="
            rep.message = f"{label} {i}, {sym(qty, i)}: expected {_fmt(exp)} got {val}\n  ({where})"
            rep.where = {
                "robot": robot.id,
                "pass": pas,
                "index": i,
                "quantity": qty,
                "step": step,
                "q": q.tolist(),
                "qd": qd.tolist(),
                "qdd": qdd.tolist(),
            }
            rep.stepper = _lab_link(robot, q, qd, qdd, step, f_N)
            return rep
    rep.message = f"all {rep.cases} cases agree with app.dynamics.newton_euler, step by step"
    return rep


def _first_ne_difference(robot, tr, got: dict):
    """(pass, index, quantity, expected, got-text) of the first differing quantity, lecture order."""
    n = robot.dof
    fwd = got.get("forward")
    if not isinstance(fwd, list) or len(fwd) != n:
        return (
            "forward",
            1,
            "omega",
            tr.forward[0, 0],
            f"'forward' must be a list of {n} dicts (links 1 … {n})",
        )
    for i in range(1, n + 1):
        rec = fwd[i - 1] if isinstance(fwd[i - 1], dict) else {}
        for k, qty in enumerate(FORWARD):
            if qty not in rec:
                return ("forward", i, qty, tr.forward[i - 1, k], "nothing (key missing)")
            if _differs(rec[qty], tr.forward[i - 1, k]):
                return ("forward", i, qty, tr.forward[i - 1, k], _fmt(rec[qty]))
    bwd = got.get("backward")
    if not isinstance(bwd, list) or len(bwd) != n:
        return (
            "backward",
            n - 1,
            "f",
            tr.backward[n - 1, 0],
            f"'backward' must be a list of {n} dicts (backward[i] = f_i, n_i for i = 0 … {n - 1})",
        )
    tau = got.get("tau")
    for i in range(n - 1, -1, -1):
        rec = bwd[i] if isinstance(bwd[i], dict) else {}
        for k, qty in enumerate(("f", "n")):
            if qty not in rec:
                return ("backward", i, qty, tr.backward[i, k], "nothing (key missing)")
            if _differs(rec[qty], tr.backward[i, k]):
                return ("backward", i, qty, tr.backward[i, k], _fmt(rec[qty]))
        t = None if not isinstance(tau, list) or len(tau) != n else tau[i]
        if t is None or _differs(t, tr.tau[i]):
            return ("backward", i, "tau", tr.tau[i], "nothing" if t is None else _fmt(t))
    return None


EXERCISES: dict[str, Callable[[Path, np.random.Generator, int, float], Report]] = {
    "cuboid": check_cuboid,
    "steiner": check_steiner,
    "forward-step": check_forward_step,
    "newton-euler": check_newton_euler,
}


def check(exercise: str, path: Path, *, seed: int = 0, cases: int = 10, timeout: float = 20.0) -> Report:
    """Run one exercise's checks; raises :class:`CheckError` if the file cannot be run."""
    if exercise not in EXERCISES:
        raise KeyError(exercise)
    return EXERCISES[exercise](path, np.random.default_rng(seed), cases, timeout)


def main(argv: list[str] | None = None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    if argv[:1] == ["check"]:
        argv = argv[1:]
    parser = argparse.ArgumentParser(
        prog="python -m app check", description="Check a programming exercise against app.dynamics."
    )
    parser.add_argument("exercise", choices=sorted(EXERCISES), help="which exercise")
    parser.add_argument("file", type=Path, help="your solution, e.g. exercises/newton_euler.py")
    parser.add_argument("--seed", type=int, default=0, help="seed of the random test inputs (default 0)")
    parser.add_argument("--cases", type=int, default=10, help="number of random cases (default 10)")
    parser.add_argument("--timeout", type=float, default=20.0, help="seconds before giving up (default 20)")
    parser.add_argument("--json", action="store_true", help="print the report as JSON")
    try:
        args = parser.parse_args(argv)
    except SystemExit as exc:
        return 2 if exc.code else 0
    if not args.file.is_file():
        print(f"no such file: {args.file}", file=sys.stderr)
        return 2
    try:
        rep = check(args.exercise, args.file, seed=args.seed, cases=max(1, args.cases), timeout=args.timeout)
    except CheckError as exc:
        rep = Report(args.exercise, passed=False, message=str(exc))
    if args.json:
        print(json.dumps(rep.as_dict(), ensure_ascii=False))
    else:
        print(f"{'PASS' if rep.passed else 'FAIL'} {rep.exercise}: {rep.message}")
        if rep.stepper:
            print(f"  open the stepper there: http://127.0.0.1:8000{rep.stepper}")
    return 0 if rep.passed else 1


if __name__ == "__main__":
    sys.exit(main())
