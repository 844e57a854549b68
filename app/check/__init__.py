"""``python -m app check <exercise> <file.py>``: check a programming exercise from ``exercises/``.

The student's file is imported in a separate Python process (:mod:`.runner`, with a timeout), its
function is called on seeded random inputs, and the results are compared with :mod:`app.dynamics`.
Exercises (one module per group):

* ``cuboid`` — ``cuboid_inertia_corner(m, w, l, h)`` and ``cuboid_inertia_center(m, w, l, h)``
  (:mod:`.inertia`)
* ``steiner`` — ``steiner(I_c, m, u_c)`` (:mod:`.inertia`)
* ``forward-step`` — ``forward_step(...)``: one step of the forward pass (link i → i+1)
  (:mod:`.newton_euler`)
* ``newton-euler`` — ``newton_euler(links, q, qd, qdd, g0, f_N, n_N)``: the whole recursion
  (:mod:`.newton_euler`)

For Newton–Euler the report names the first step and quantity that differs, in the lecture's order
(e.g. "forward pass, link 2, ²ω̇₂: expected … got …"), with a link into the lab's stepper there.
Exit status: 0 all passed, 1 a check failed, 2 the command was used wrongly.

>>> sorted(EXERCISES)
['cuboid', 'forward-step', 'newton-euler', 'steiner']
>>> main(["no-such-exercise", "x.py"])  # doctest: +ELLIPSIS
2
"""

from __future__ import annotations

import argparse
import json
import sys
from collections.abc import Callable
from pathlib import Path

import numpy as np

from .inertia import check_cuboid, check_steiner
from .newton_euler import check_forward_step, check_newton_euler
from .report import CheckError, Report

__all__ = ["EXERCISES", "CheckError", "Report", "check", "main"]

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
