"""Lagrange and the comparison of the methods: ``/api/robots/{id}/lagrange`` and ``/api/opcounts``."""

from __future__ import annotations

from typing import Annotated

from anyio import to_thread
from fastapi import APIRouter, Query

from app.dynamics.opcounts import opcount_table
from app.dynamics.validate import StateError
from app.explain.lagrange_tex import lagrange

from .responses import LagrangeResponse, OpCountRow, errors
from .routes_robots import Registry, RobotId
from .schemas import StateRequest
from .state import parse_state

router = APIRouter(tags=["methods"])


@router.post(
    "/api/robots/{robot_id}/lagrange",
    response_model=LagrangeResponse,
    response_model_exclude_unset=True,
    responses=errors(404, 413, 422),
    summary="Lagrange, symbolic (DH robots with ≤ 3 joints): LaTeX and values at a state",
)
async def lagrange_endpoint(robot_id: RobotId, body: StateRequest, registry: Registry):
    """τ = d/dt ∂l/∂θ̇ − ∂l/∂θ with l = e_kin − e_pot, derived with sympy (cached per robot), evaluated
    at the state. Robots with more than 3 joints or from URDF are refused with 422."""
    robot = registry.get(robot_id)
    if body.gravity is not None or body.friction is not None or body.tool_load is not None:
        raise StateError("/lagrange takes q, qd, qdd only (the robot's own gravity, no friction or load)")
    state = parse_state(robot, body.q, body.qd, body.qdd)
    out = await to_thread.run_sync(lambda: lagrange(robot, state.q, state.qd, state.qdd))
    return out


@router.get(
    "/api/opcounts",
    response_model=list[OpCountRow],
    response_model_exclude_unset=True,
    responses=errors(422),
    summary="Multiplications and additions counted on real runs, n = 1 … n_max",
)
async def opcounts(n_max: Annotated[int, Query(ge=1, le=12)] = 12):
    """Per n: the teaching Newton–Euler and a 4×4-matrix (Uicker–Kahn) Lagrange, counted on real
    runs of the app's own code, next to the lecture's formulas (126n−99 / 106n−92 and
    32n⁴+86n³+171n²+53n−128 / 25n⁴+66n³+129n²+42n−96), with measured run times."""
    rows = await to_thread.run_sync(opcount_table, n_max)
    return rows
