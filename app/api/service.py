"""Between the HTTP layer and the dynamics core: validated states in, plain numbers out.

The page (over the lab websocket) and the HTTP API call the same functions here, so the numbers a
student sees and the numbers the API returns come from one code path.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from app.explain import ne_steps
from app.dynamics.chain import Robot
from app.dynamics.decomposition import Workspace, decompose, workspace
from app.dynamics.newton_euler import UNITS, newton_euler
from app.dynamics.simulate import forward_dynamics
from app.dynamics.validate import StateError, check_vector

#: Bounds on a state that make sense for a teaching robot; beyond them a number is a typo or an attack.
MAX_QD = 1e3  # rad/s or m/s
MAX_QDD = 1e5  # rad/s² or m/s²
MAX_GRAVITY = 1e3  # m/s²
MAX_FRICTION = 1e6  # N·m·s/rad
MAX_LOAD = 1e7  # N or N·m
MAX_TAU = 1e9  # N·m or N
LIMIT_TOL = 1e-6


@dataclass(frozen=True)
class State:
    """A validated joint state and its options (SI units; gravity in the root frame)."""

    q: np.ndarray
    qd: np.ndarray
    qdd: np.ndarray
    gravity: np.ndarray | None = None
    friction: np.ndarray | None = None
    f_N: np.ndarray | None = None
    n_N: np.ndarray | None = None


def _vec(name, value, n, bound):
    return check_vector(name, value, n, lower=-bound, upper=bound)


def parse_state(
    robot: Robot,
    q,
    qd,
    qdd=None,
    *,
    gravity=None,
    friction=None,
    tool_load=None,
    need_qdd: bool = True,
) -> State:
    """Check lengths, finiteness and ranges; raise :class:`StateError` with a message on bad input."""
    n = robot.dof
    q = check_vector("q", q, n, lower=robot.lower - LIMIT_TOL, upper=robot.upper + LIMIT_TOL)
    qd = _vec("qd", qd, n, MAX_QD)
    qdd_v = _vec("qdd", qdd, n, MAX_QDD) if need_qdd else np.zeros(n)
    g = None if gravity is None else _vec("gravity", gravity, 3, MAX_GRAVITY)
    R = None
    if friction is not None:
        R = check_vector("friction", friction, n, lower=0.0, upper=MAX_FRICTION)
    f_N = n_N = None
    if tool_load is not None:
        f_N = _vec("tool_load.force", tool_load.get("force", [0, 0, 0]), 3, MAX_LOAD)
        n_N = _vec("tool_load.moment", tool_load.get("moment", [0, 0, 0]), 3, MAX_LOAD)
    return State(q, qd, qdd_v, g, R, f_N, n_N)


def dynamics(robot: Robot, state: State, ws: Workspace | None = None) -> dict:
    """τ and its parts (eq. 8.1) and M(q) at ``state``: the ``/dynamics`` response, as numpy arrays."""
    d = decompose(
        robot, state.q, state.qd, state.qdd,
        gravity=state.gravity, friction=state.friction, f_N=state.f_N, n_N=state.n_N,
        ws=ws or workspace(robot),
    )
    out = d.as_dict()
    _check_finite(out)
    return out


def _trace(robot: Robot, state: State):
    trace = newton_euler(robot, state.q, state.qd, state.qdd,
                         gravity=state.gravity, f_N=state.f_N, n_N=state.n_N)
    _check_finite({"tau": trace.tau})
    return trace


def rnea(robot: Robot, state: State, *, equations: bool = False) -> dict:
    """The teaching Newton–Euler: τ (without friction, as the recursion has none) and its steps.

    With ``equations``: every equation of both passes (LaTeX, numbers, inputs, where to draw it), the
    summary τ(recursion) vs τ(pinocchio), and for the lecture's two-link arm the slide's symbolic
    results."""
    trace = _trace(robot, state)
    out = {"tau": trace.tau, "steps": trace.steps, "units": UNITS,
           "frames": "dh" if robot.source == "dh" else "urdf-joint-axis"}
    if equations:
        out["equations"] = ne_steps.explain(robot, trace, state.q, state.qd, state.qdd,
                                            gravity=state.gravity, f_N=state.f_N, n_N=state.n_N)
        tau_pin = pinocchio_tau(robot, state)
        out["summary"] = {"tau_recursion": trace.tau, "tau_pinocchio": tau_pin,
                          "difference": trace.tau - tau_pin,
                          "max_abs_difference": float(np.abs(trace.tau - tau_pin).max())}
        example = ne_steps.lecture_example_symbols(robot, state.q, state.qd, state.qdd, state.gravity)
        if example is not None:
            out["lecture_example"] = example
    return out


def pinocchio_tau(robot: Robot, state: State) -> np.ndarray:
    """pinocchio's τ for the same inputs as the recursion (rnea, plus the tool load's share)."""
    d = decompose(robot, state.q, state.qd, state.qdd, gravity=state.gravity,
                  friction=np.zeros(robot.dof), f_N=state.f_N, n_N=state.n_N)
    return d.tau


def rnea_export(robot: Robot, state: State, fmt: str) -> tuple[str, str]:
    """The trace as ``csv``, ``json`` or ``latex`` text; returns (text, media type)."""
    trace = _trace(robot, state)
    if fmt == "csv":
        return ne_steps.to_csv(trace.steps), "text/csv"
    if fmt == "json":
        return ne_steps.to_json(trace.steps, trace.tau), "application/json"
    if fmt == "latex":
        return ne_steps.to_latex(trace.steps, robot.name), "application/x-latex"
    raise StateError(f"unknown export format '{fmt}' (csv, json or latex)")


def forward(robot: Robot, q, qd, tau, *, gravity=None, friction=None) -> dict:
    """The direct problem: q̈ from q, q̇, τ (with friction Rq̇)."""
    n = robot.dof
    state = parse_state(robot, q, qd, need_qdd=False, gravity=gravity, friction=friction)
    tau_v = check_vector("tau", tau, n, lower=-MAX_TAU, upper=MAX_TAU)
    qdd = forward_dynamics(robot, state.q, state.qd, tau_v, gravity=state.gravity,
                           friction=state.friction)
    _check_finite({"qdd": qdd})
    return {"qdd": qdd}


def _check_finite(values: dict) -> None:
    for key, val in values.items():
        if not np.all(np.isfinite(np.asarray(val, dtype=float))):
            raise StateError(f"the result '{key}' is not finite at this state (singular model?)")
