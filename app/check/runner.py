"""Runs a student's function in its own process (started by :func:`app.check.report.run_student`);
stdlib + numpy only (it runs as a script, with `python -I`, and imports nothing of the app).

Protocol: one JSON object on stdin ``{"file": path, "function": name, "calls": [{kwargs}, …]}``; one JSON
object on stdout ``{"ok": true, "results": [value | {"__error__": text}, …]}`` or
``{"ok": false, "error": text}`` when the file cannot be imported or has no such function. Lists of
numbers in the arguments arrive as numpy arrays; numpy results are sent back as lists.
"""

from __future__ import annotations

import importlib.util
import json
import sys
import traceback
from pathlib import Path

import numpy as np


def _to_arrays(x):
    if isinstance(x, dict):
        return {k: _to_arrays(v) for k, v in x.items()}
    if isinstance(x, list):
        if x and all(isinstance(v, dict) for v in x):
            return [_to_arrays(v) for v in x]
        try:
            a = np.array(x, dtype=float)
        except (TypeError, ValueError):
            return [_to_arrays(v) for v in x]
        return a
    return x


def _to_json(x):
    if isinstance(x, dict):
        return {str(k): _to_json(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [_to_json(v) for v in x]
    if isinstance(x, np.ndarray):
        return x.astype(float).tolist()
    if isinstance(x, (np.floating, np.integer)):
        return float(x)
    if isinstance(x, (int, float)) and not isinstance(x, bool):
        return float(x)
    if x is None or isinstance(x, (str, bool)):
        return x
    return {"__error__": f"returned an object of type {type(x).__name__}, expected numbers or arrays"}


def _short_traceback(exc: BaseException, path: str) -> str:
    frames = [f for f in traceback.extract_tb(exc.__traceback__) if f.filename == path]
    where = f" (line {frames[-1].lineno}: {frames[-1].line})" if frames else ""
    return f"{type(exc).__name__}: {exc}{where}"


def main() -> int:
    req = json.load(sys.stdin)
    path = str(Path(req["file"]).resolve())
    sys.path.insert(0, str(Path(path).parent))
    try:
        spec = importlib.util.spec_from_file_location("student_solution", path)
        if spec is None or spec.loader is None:
            raise ImportError(f"cannot import {path}")
        module = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(module)
    except BaseException as exc:  # the student's module may raise anything while importing
        json.dump(
            {"ok": False, "error": f"importing the file failed: {_short_traceback(exc, path)}"}, sys.stdout
        )
        return 0
    fn = getattr(module, req["function"], None)
    if not callable(fn):
        json.dump({"ok": False, "error": f"the file has no function {req['function']}()"}, sys.stdout)
        return 0
    results = []
    for kwargs in req["calls"]:
        try:
            results.append(_to_json(fn(**_to_arrays(kwargs))))
        except NotImplementedError:
            results.append({"__error__": "NotImplementedError: the function is not implemented yet"})
        except Exception as exc:
            results.append({"__error__": _short_traceback(exc, path)})
    json.dump({"ok": True, "results": results}, sys.stdout)
    return 0


if __name__ == "__main__":
    sys.exit(main())
