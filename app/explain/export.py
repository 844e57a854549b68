"""The Newton–Euler trace as files: CSV (and back), JSON and a LaTeX table for exercise sheets.

Input is the API's step records (:attr:`app.dynamics.newton_euler.Trace.steps`); quantity keys, units
and TeX symbols come from :mod:`app.notation`.

>>> steps = [{"pass": "forward", "index": 1, "joint": "revolute",
...           "quantities": {"omega": [0.0, 0.0, 1.5]}},
...          {"pass": "backward", "index": 0, "joint": "prismatic", "quantities": {"tau": 2.0}}]
>>> print(to_csv(steps), end="")
pass,index,quantity,frame,unit,x,y,z
forward,1,omega,1,rad/s,0.0,0.0,1.5
backward,0,tau,,N,2.0,,
>>> from_csv(to_csv(steps))[1]
{'pass': 'backward', 'index': 0, 'quantities': {'tau': 2.0}}
>>> print(to_latex(steps).splitlines()[5])
forward & 1 & ${}^{1}\\vec\\omega_{1}$ & rad/s & $0$ & $0$ & $1.5$ \\\\
"""

from __future__ import annotations

import csv
import io
import json

import numpy as np

from app.notation import BACKWARD, FORWARD, QUANTITIES, symbol_tex, unit

from .tex import fmt

CSV_FIELDS = ("pass", "index", "quantity", "frame", "unit", "x", "y", "z")


def trace_units() -> dict[str, str]:
    """The SI unit of every vector of the trace (the ``units`` of a ``/rnea`` reply; τ has none here, its
    unit depends on the joint: N·m or N).

    >>> trace_units()["vd_c"], "tau" in trace_units()
    ('m/s²', False)
    """
    return {k: unit(k) for k in (*FORWARD, *BACKWARD) if not QUANTITIES[k].scalar}


def export_rows(steps: list[dict]) -> list[dict]:
    """The API's step records flattened to one row per quantity (vectors as x, y, z; τ in x)."""
    rows = []
    for s in steps:
        for name, val in s["quantities"].items():
            v = np.atleast_1d(np.asarray(val, dtype=float))
            rows.append(
                {
                    "pass": s["pass"],
                    "index": s["index"],
                    "quantity": name,
                    "frame": "" if name == "tau" else s["index"],
                    "unit": unit(name, prismatic=s.get("joint") == "prismatic"),
                    "x": repr(float(v[0])),
                    "y": repr(float(v[1])) if v.size > 1 else "",
                    "z": repr(float(v[2])) if v.size > 2 else "",
                }
            )
    return rows


def to_csv(steps: list[dict]) -> str:
    """One row per quantity: pass, index, quantity key, frame, SI unit, x, y, z."""
    buf = io.StringIO()
    w = csv.DictWriter(buf, fieldnames=CSV_FIELDS, lineterminator="\n")
    w.writeheader()
    w.writerows(export_rows(steps))
    return buf.getvalue()


def from_csv(text: str) -> list[dict]:
    """Parse :func:`to_csv` output back into step records (for round-trip checks and tools)."""
    steps: dict[tuple, dict] = {}
    for row in csv.DictReader(io.StringIO(text)):
        key = (row["pass"], int(row["index"]))
        s = steps.setdefault(key, {"pass": row["pass"], "index": int(row["index"]), "quantities": {}})
        vals = [float(row[c]) for c in ("x", "y", "z") if row[c] != ""]
        s["quantities"][row["quantity"]] = vals[0] if row["quantity"] == "tau" else vals
    return list(steps.values())


def to_json(steps: list[dict], tau) -> str:
    """``{"tau": [...], "steps": [...]}``, indented."""
    return json.dumps({"tau": np.asarray(tau, dtype=float).tolist(), "steps": steps}, indent=1)


def to_latex(steps: list[dict], robot_name: str = "") -> str:
    """A LaTeX ``tabular`` of the whole trace (for exercise sheets); values to 4 significant digits."""
    lines = [
        "% Newton-Euler trace" + (f" for {robot_name}" if robot_name else "") + " (RoboDyn Lab)",
        r"\begin{tabular}{llllrrr}",
        r"\hline",
        r"pass & $i$ & quantity & unit & $x$ & $y$ & $z$ \\",
        r"\hline",
    ]
    for r in export_rows(steps):
        idx = int(r["index"])
        symbol = f"${symbol_tex(r['quantity'], idx)}$"
        vals = [fmt(float(r[c])) if r[c] else "" for c in ("x", "y", "z")]
        unit_tex = r["unit"].replace("²", r"$^2$").replace("·", r"$\cdot$")
        cells = " & ".join(f"${v}$" if v else "" for v in vals)
        lines.append(f"{r['pass']} & {idx} & {symbol} & {unit_tex} & {cells}" + r" \\")
    lines += [r"\hline", r"\end{tabular}", ""]
    return "\n".join(lines)
