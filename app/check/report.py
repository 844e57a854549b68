"""What every exercise check shares: the report, running the student's function in its own process
(:mod:`.runner`, with a timeout), the comparison tolerance and the number formatting of messages.

>>> _fmt([1.0, 2.5e-9, -3.0]), _fmt(0.125)
('[ 1.,  0., -3.]', '0.125')
>>> _differs([1.0, 2.0], [1.0, 2.0 + 1e-9]), _differs([1.0], [1.0, 2.0]), _differs("x", 1.0)
(False, True, True)
"""

from __future__ import annotations

import json
import subprocess
import sys
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

#: The script that imports the student's file and calls its function (stdlib + numpy only).
RUNNER = Path(__file__).resolve().parent / "runner.py"
#: Relative tolerance of every comparison (of the largest |expected| entry, at least 1).
RTOL = 1e-6


@dataclass
class Report:
    """The outcome of one exercise check: passed, how many cases, a message, where it failed (and a
    link into the lab's stepper at that step, for Newton–Euler)."""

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
    """Call ``function(**kwargs)`` from ``path`` for every kwargs in ``calls``, in a separate process
    (``python -I app/check/runner.py``; protocol in :mod:`.runner`). A result is a value or
    ``{"__error__": text}``; raises :class:`CheckError` if the file cannot be run at all."""
    if isinstance(path, InProcess):  # a function from a notebook: the same calls, in this process
        return path.run(function, calls)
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


class InProcess:
    """Student functions given as Python objects (``{name: callable}``), called in this process with
    the runner's conversions (lists of numbers → numpy arrays in, numpy → lists out), so that a
    check of a notebook's function reports exactly what the CLI reports for the same code."""

    def __init__(self, functions: dict):
        self.functions = dict(functions)

    def run(self, function: str, calls: list[dict]) -> list:
        from .runner import _to_arrays, _to_json

        fn = self.functions.get(function)
        if not callable(fn):
            raise CheckError(f"the file has no function {function}()")
        results = []
        for kwargs in calls:
            try:
                results.append(_to_json(fn(**_to_arrays(json.loads(json.dumps(kwargs))))))
            except NotImplementedError:
                results.append({"__error__": "NotImplementedError: the function is not implemented yet"})
            except Exception as exc:
                results.append({"__error__": _short_error(exc)})
        return results


def _short_error(exc: BaseException) -> str:
    """'TypeError: … (line N: code)' at the deepest frame outside app/ (the student's code)."""
    import traceback

    app_dir = str(Path(__file__).resolve().parents[1])
    frames = [f for f in traceback.extract_tb(exc.__traceback__) if not f.filename.startswith(app_dir)]
    where = f" (line {frames[-1].lineno}: {frames[-1].line})" if frames and frames[-1].line else ""
    return f"{type(exc).__name__}: {exc}{where}"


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


def _args_text(kwargs: dict) -> str:
    return ", ".join(f"{k}={_fmt(v)}" for k, v in kwargs.items())
