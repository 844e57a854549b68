"""``POST /api/robots/{id}/trajectory``: the inverse problem over a motion (lecture eq. 8.1 along q(t)).

A cubic or quintic move between two poses, or a sine per joint (:mod:`app.dynamics.trajectory`),
sampled at ``samples`` ≤ MAX_TRAJ_SAMPLES times over ``duration`` ∈ (0, MAX_TRAJ_DURATION] s; τ(t) and
its parts at every sample from pinocchio, and per joint the peak |τ| against the effort limit. Every
pose and per-joint vector is checked by the one state parser (:mod:`app.api.state`). The route is a
sync ``def``: FastAPI runs it in its threadpool (2000 samples of a 7-joint robot: some 0.1 s).
"""

from __future__ import annotations

from typing import Annotated, Literal

import numpy as np
from fastapi import APIRouter
from pydantic import BaseModel, ConfigDict, Field

from app.dynamics import limits
from app.dynamics import trajectory as traj
from app.dynamics.validate import StateError

from .responses import TrajectoryResponse, errors
from .routes_robots import Registry, RobotId
from .schemas import Vec, Vec3
from .state import joint_vector, limit_warnings, parse_state

router = APIRouter(prefix="/api/robots", tags=["robots"])


class TrajectoryRequest(BaseModel):
    """cubic/quintic: ``q0`` → ``q1``; sine: ``q0`` + ``amplitude``·sin(2π·``frequency``·t + ``phase``)."""

    model_config = ConfigDict(extra="forbid")
    kind: Literal["cubic", "quintic", "sine"] = "quintic"
    q0: Vec = Field(description="start pose (cubic/quintic) or centre (sine), rad or m")
    q1: Vec | None = Field(None, description="end pose (cubic/quintic), rad or m")
    amplitude: Vec | None = Field(None, description="sine: A_i, rad or m")
    frequency: Vec | None = Field(None, description="sine: f_i, Hz")
    phase: Vec | None = Field(None, description="sine: φ_i, rad (default 0)")
    duration: float = Field(description="T, s, in (0, 60]")
    samples: Annotated[int, Field(ge=2, le=limits.MAX_TRAJ_SAMPLES)] = 201
    gravity: Vec3 | None = Field(None, description="gravitational acceleration in frame {0}, m/s²")
    friction: Vec | None = Field(None, description="diagonal of R (viscous friction)")


def _columns(a: np.ndarray) -> list[list[float]]:
    """(N, n) samples → n lists (one per joint) of N values."""
    return a.T.tolist()


@router.post(
    "/{robot_id}/trajectory",
    response_model=TrajectoryResponse,
    response_model_exclude_unset=True,
    responses=errors(404, 413, 422),
    summary="τ(t) and its parts along a cubic, quintic or sine trajectory; peak torques vs. limits",
)
def trajectory(robot_id: RobotId, body: TrajectoryRequest, registry: Registry):
    """Arrays are per joint: ``q[i][k]`` is joint i+1 at ``t[k]`` (SI units; τ in N·m or N)."""
    robot = registry.get(robot_id)
    n = robot.dof
    zero = [0.0] * n
    T, N = traj.check_timing(body.duration, body.samples)
    # the one state parser: q0 with the robot's gravity/friction options
    start = parse_state(robot, body.q0, zero, zero, gravity=body.gravity, friction=body.friction)
    if body.kind == "sine":
        if body.q1 is not None:
            raise StateError("a sine takes amplitude, frequency and phase, not q1")
        A = joint_vector(robot, "amplitude", body.amplitude, limits.MAX_Q)
        f = joint_vector(robot, "frequency", body.frequency, limits.MAX_TRAJ_FREQUENCY, lower=0.0)
        phi = joint_vector(robot, "phase", body.phase if body.phase is not None else zero, 100.0)
        tr = traj.sine(start.q, A, f, phi, T, N)
    else:
        if body.amplitude is not None or body.frequency is not None or body.phase is not None:
            raise StateError(f"a {body.kind} move takes q0 and q1, not amplitude/frequency/phase")
        q1 = joint_vector(robot, "q1", body.q1, limits.MAX_Q)
        tr = traj.point_to_point(start.q, q1, T, N, body.kind)
    profile = traj.inverse_dynamics(robot, tr, gravity=start.gravity, friction=start.friction)
    warnings = sorted({w for q in (tr.q.min(axis=0), tr.q.max(axis=0)) for w in limit_warnings(robot, q)})
    out = {
        "robot": robot.id,
        "kind": tr.kind,
        "duration": T,
        "t": tr.t.tolist(),
        "q": _columns(tr.q),
        "qd": _columns(tr.qd),
        "qdd": _columns(tr.qdd),
        "tau": _columns(profile.tau),
        **{p: _columns(profile.parts[p]) for p in traj.PARTS},
        "peaks": traj.peaks(robot, profile),
    }
    if warnings:
        out["warnings"] = warnings
    return out
