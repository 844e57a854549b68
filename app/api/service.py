"""Between the HTTP layer and the dynamics core: validated states in, plain numbers out.

The page (over the lab websocket) and the HTTP API call the same functions here, so the numbers a
student sees and the numbers the API returns come from one code path.
"""

from __future__ import annotations

import numpy as np

from app.dynamics.chain import Robot
from app.dynamics.decomposition import Workspace, decompose, workspace
from app.dynamics.newton_euler import newton_euler
from app.dynamics.simulate import forward_dynamics
from app.dynamics.validate import StateError
from app.explain import export
from app.explain.equations import explain, lecture_example_symbols

from .state import State, parse_state, parse_torque


def dynamics(robot: Robot, state: State, work: Workspace | None = None) -> dict:
    """τ and its parts (eq. 8.1) and M(q) at ``state``: the ``/dynamics`` response, as numpy arrays.

    ``work``: a pinocchio workspace to reuse (a session's own; a fresh one otherwise)."""
    d = decompose(
        robot,
        state.q,
        state.qd,
        state.qdd,
        gravity=state.gravity,
        friction=state.friction,
        f_N=state.f_N,
        n_N=state.n_N,
        ws=work or workspace(robot),
    )
    out = d.as_dict()
    _check_finite(out)
    return _warn(out, state)


def _trace(robot: Robot, state: State):
    trace = newton_euler(
        robot, state.q, state.qd, state.qdd, gravity=state.gravity, f_N=state.f_N, n_N=state.n_N
    )
    _check_finite({"tau": trace.tau})
    return trace


def rnea(robot: Robot, state: State, *, equations: bool = False) -> dict:
    """The teaching Newton–Euler: τ (without friction, as the recursion has none) and its steps.

    With ``equations``: every equation of both passes (LaTeX, numbers, inputs, where to draw it), the
    summary τ(recursion) vs τ(pinocchio), and for the lecture's two-link arm the slide's symbolic
    results."""
    trace = _trace(robot, state)
    out = {
        "tau": trace.tau,
        "steps": trace.steps,
        "units": export.trace_units(),
        "frames": "dh" if robot.source == "dh" else "urdf-joint-axis",
    }
    _warn(out, state)
    if equations:
        out["equations"] = explain(
            robot, trace, state.q, state.qd, state.qdd, gravity=state.gravity, f_N=state.f_N, n_N=state.n_N
        )
        tau_pin = pinocchio_tau(robot, state)
        out["summary"] = {
            "tau_recursion": trace.tau,
            "tau_pinocchio": tau_pin,
            "difference": trace.tau - tau_pin,
            "max_abs_difference": float(np.abs(trace.tau - tau_pin).max()),
        }
        example = lecture_example_symbols(robot, state.q, state.qd, state.qdd, state.gravity)
        if example is not None:
            out["lecture_example"] = example
    return out


def pinocchio_tau(robot: Robot, state: State) -> np.ndarray:
    """pinocchio's τ for the same inputs as the recursion (rnea, plus the tool load's share)."""
    d = decompose(
        robot,
        state.q,
        state.qd,
        state.qdd,
        gravity=state.gravity,
        friction=np.zeros(robot.dof),
        f_N=state.f_N,
        n_N=state.n_N,
    )
    return d.tau


def rnea_export(robot: Robot, state: State, fmt: str) -> tuple[str, str]:
    """The trace as ``csv``, ``json`` or ``latex`` text; returns (text, media type)."""
    trace = _trace(robot, state)
    if fmt == "csv":
        return export.to_csv(trace.steps), "text/csv"
    if fmt == "json":
        return export.to_json(trace.steps, trace.tau), "application/json"
    if fmt == "latex":
        return export.to_latex(trace.steps, robot.name), "application/x-latex"
    raise StateError(f"unknown export format '{fmt}' (csv, json or latex)")


def forward(robot: Robot, q, qd, tau, *, gravity=None, friction=None) -> dict:
    """The direct problem: q̈ from q, q̇, τ (with friction Rq̇)."""
    state = parse_state(robot, q, qd, need_qdd=False, gravity=gravity, friction=friction)
    tau_v = parse_torque(robot, tau)
    qdd = forward_dynamics(robot, state.q, state.qd, tau_v, gravity=state.gravity, friction=state.friction)
    _check_finite({"qdd": qdd})
    return _warn({"qdd": qdd}, state)


def _warn(out: dict, state: State) -> dict:
    """Add ``warnings`` (joints outside their range) to a reply, only where there are any."""
    if state.warnings:
        out["warnings"] = list(state.warnings)
    return out


def _check_finite(values: dict) -> None:
    for key, val in values.items():
        if not np.all(np.isfinite(np.asarray(val, dtype=float))):
            raise StateError(f"the result '{key}' is not finite at this state (singular model?)")
