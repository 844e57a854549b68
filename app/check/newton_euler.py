"""Checks of the Newton–Euler exercises against :mod:`app.dynamics.newton_euler`: ``forward-step`` (one
step of the forward pass) and ``newton-euler`` (the whole recursion). A failure names the first step and
quantity that differs in the lecture's order — symbols and keys from :mod:`app.notation`, e.g.
"forward pass, link 2, ²ω̇₂: expected … got …" — and links into the lab's stepper at that step.

Robots: the lecture's two-link arm first, then spatial ones (PUMA 560, Stanford arm with its prismatic
joint, SCARA); states random within the joint limits, from the given seed.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from app.dynamics.library import builtin_robot
from app.dynamics.newton_euler import base_acceleration, newton_euler
from app.lessons.placeholders import lab_url
from app.notation import BACKWARD, FORWARD, symbol_plain

from .report import Report, _differs, _error_of, _fmt, run_student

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
    """The lab's URL with the stepper open at ``step`` for this state."""
    st = {"q": q, "qd": qd, "qdd": qdd, "gravity": None, "friction": None, "f_N": f_N, "n_N": None}
    return lab_url(robot, st, extra={"mode": "ne", "step": step})


def _cases_ne(rng, n: int):
    """(robot, q, qd, qdd, f_N) — the first robot is the lecture's arm, later ones are spatial."""
    out = []
    for k in range(n):
        robot = builtin_robot(NE_ROBOTS[k % len(NE_ROBOTS)])
        q, qd, qdd = _random_state(robot, rng)
        f_N = rng.normal(size=3) if k >= len(NE_ROBOTS) else None
        out.append((robot, q, qd, qdd, f_N))
    return out


def check_forward_step(path: Path, rng, n: int, timeout: float) -> Report:
    """``forward_step(...)``: one step of the forward pass, link i → i+1, for every link of the cases."""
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
                    "R": tr.R_i_ip1[p].tolist(),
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
                    f"{symbol_plain(qty, i)}: expected {_fmt(expected[k])} got "
                    f"{_fmt(got[qty]) if qty in got else 'nothing (key missing)'}"
                )
                rep.stepper = _lab_link(robot, q, qd, qdd, step)
                return rep
    rep.message = f"all {rep.cases} steps agree with app.dynamics.newton_euler"
    return rep


def check_newton_euler(path: Path, rng, n: int, timeout: float) -> Report:
    """``newton_euler(links, q, qd, qdd, g0, f_N, n_N)``: the whole recursion, compared step by step."""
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
            rep.message = f"{label} {i}, {symbol_plain(qty, i)}: expected {_fmt(exp)} got {val}\n  ({where})"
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
        for k, qty in enumerate(BACKWARD[:2]):  # f, n
            if qty not in rec:
                return ("backward", i, qty, tr.backward[i, k], "nothing (key missing)")
            if _differs(rec[qty], tr.backward[i, k]):
                return ("backward", i, qty, tr.backward[i, k], _fmt(rec[qty]))
        t = None if not isinstance(tau, list) or len(tau) != n else tau[i]
        if t is None or _differs(t, tr.tau[i]):
            return ("backward", i, "tau", tr.tau[i], "nothing" if t is None else _fmt(t))
    return None
