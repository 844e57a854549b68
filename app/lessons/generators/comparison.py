"""Lesson 9, comparing the methods: the lecture's operation counts for Newton–Euler and Lagrange."""

from __future__ import annotations

from ..exercise_types import Instance, Mistake
from ..kinematics import lecture_operation_counts
from ..placeholder_spec import Quantity
from .common import add_field, grid


def opcount(inst: Instance, rng, params: dict) -> None:
    """The lecture's count: method = ne|lagrange, op = mul|add, for a random n (2 … 12)."""
    n = int(grid(rng, 2, 12, 1))
    counts = lecture_operation_counts(n)
    method, op = params.get("method", "ne"), params.get("op", "mul")
    other = "add" if op == "mul" else "mul"
    inst.vars["n"] = Quantity(n, "", kind="int")
    for k, v in counts.items():
        inst.vars[k] = Quantity(v, "", kind="int")
    f = add_field(
        inst, "answer", rf"N_{{{op}}}", "one", float(counts[f"{method}_{op}"]), unit="", rtol=0.0, atol=0.5
    )
    f.mistakes.append(Mistake(float(counts[f"{method}_{other}"]), "mis.add_mul"))


def opcount_ratio(inst: Instance, rng, params: dict) -> None:
    """How many times more multiplications Lagrange needs than Newton–Euler for a random n (2 … 12)."""
    n = int(grid(rng, 2, 12, 1))
    counts = lecture_operation_counts(n)
    op = params.get("op", "mul")
    inst.vars["n"] = Quantity(n, "", kind="int")
    for k, v in counts.items():
        inst.vars[k] = Quantity(v, "", kind="int")
    ratio = counts[f"lagrange_{op}"] / counts[f"ne_{op}"]
    inst.vars["ratio"] = Quantity(ratio, "", digits=3)
    tol_pct = 2  # stated in the prompt ({{v:tol_pct}} %) and applied by the checker: one number
    inst.vars["tol_pct"] = Quantity(tol_pct, "", kind="int")
    add_field(inst, "answer", r"N_{L}/N_{NE}", "one", ratio, unit="", rtol=tol_pct / 100)
