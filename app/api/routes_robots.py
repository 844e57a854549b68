"""``/api/robots``: the robot list, user robots, and the dynamics endpoints (ARCHITECTURE.md contract)."""

from __future__ import annotations

from typing import Annotated, Literal

from fastapi import APIRouter, Depends, HTTPException, Path, Query, Request
from fastapi.responses import PlainTextResponse, Response

from app.dynamics.catalog import catalog_list
from app.dynamics.package import TooLarge

from . import service, uploads
from .registry import RobotRegistry, robot_detail, robot_summary
from .responses import (
    CatalogEntry,
    DynamicsResponse,
    ForwardResponse,
    RneaResponse,
    RobotDetail,
    RobotSummary,
    errors,
)
from .schemas import ForwardRequest, StateRequest
from .state import State, parse_state

router = APIRouter(prefix="/api/robots", tags=["robots"])

RobotId = Annotated[str, Path(max_length=100, pattern=r"^[A-Za-z0-9_.-]+$")]


def get_registry(request: Request) -> RobotRegistry:
    return request.app.state.registry


Registry = Annotated[RobotRegistry, Depends(get_registry)]


def _state(robot, body: StateRequest) -> State:
    return parse_state(
        robot,
        body.q,
        body.qd,
        body.qdd,
        gravity=body.gravity,
        friction=body.friction,
        tool_load=body.tool_load.model_dump() if body.tool_load else None,
    )


@router.get(
    "",
    response_model=list[RobotSummary],
    response_model_exclude_unset=True,
    summary="List the built-in robots",
)
def list_robots(registry: Registry):
    return [robot_summary(registry.get(rid)) for rid in registry.builtin_ids]


@router.get(
    "/catalog",
    response_model=list[CatalogEntry],
    summary="More robots: the arms example-robot-data ships (loaded on first use by their id)",
)
def robot_catalog():
    return catalog_list()


@router.get(
    "/{robot_id}",
    response_model=RobotDetail,
    response_model_exclude_unset=True,
    responses=errors(404, 422),
    summary="One robot, with its named poses",
)
def get_robot(robot_id: RobotId, registry: Registry):
    return robot_detail(registry.get(robot_id))


@router.post(
    "",
    status_code=201,
    response_model=RobotDetail,
    response_model_exclude_unset=True,
    responses=errors(400, 413, 422),
    summary="Add a robot: URDF text or a DH table (JSON), or a description package (zip or a folder's files)",
    openapi_extra=uploads.OPENAPI_BODY,
)
async def add_robot(request: Request, registry: Registry):
    """The same definition gives the same id (``user-`` + 12 hex digits of its SHA-256), on any server;
    posting it again answers with the same robot. Uploads: docs/LAB_PROTOCOL.md, "User robots"."""
    try:
        robot = await uploads.robot_from_request(request, registry)
    except TooLarge as exc:
        raise HTTPException(413, str(exc)) from None
    return robot_detail(robot)


@router.get(
    "/{robot_id}/download",
    response_class=Response,
    responses={
        **errors(404, 422),
        200: {
            "content": {
                "application/zip": {"schema": {"type": "string", "format": "binary"}},
                "application/json": {"schema": {"type": "object", "description": '{"dh": …}'}},
            }
        },
    },
    summary="A user robot as one file: a zip (URDF, meshes, manifest) or its DH table as JSON",
)
def download_robot(robot_id: RobotId, registry: Registry):
    content, media, filename = uploads.download(registry, robot_id)
    return Response(
        content, media_type=media, headers={"content-disposition": f'attachment; filename="{filename}"'}
    )


@router.post(
    "/{robot_id}/dynamics",
    response_model=DynamicsResponse,
    response_model_exclude_unset=True,
    responses=errors(404, 413, 422),
    summary="τ = M(q)q̈ + n(q,q̇) + g(q) + Rq̇ (+ tool load) split into its parts, and M(q)",
)
def dynamics(robot_id: RobotId, body: StateRequest, registry: Registry):
    robot = registry.get(robot_id)
    return service.dynamics(robot, _state(robot, body))


@router.post(
    "/{robot_id}/rnea",
    response_model=RneaResponse,
    response_model_exclude_unset=True,
    responses=errors(404, 413, 422),
    summary="The lecture's Newton–Euler: τ and every step of both passes",
)
def rnea(
    robot_id: RobotId,
    body: StateRequest,
    registry: Registry,
    detail: Annotated[Literal["steps", "equations"], Query()] = "steps",
):
    """``detail=equations`` adds every equation (LaTeX, numbers, inputs), the summary against
    pinocchio and, for lecture-2link, the slide's symbolic results."""
    robot = registry.get(robot_id)
    return service.rnea(robot, _state(robot, body), equations=detail == "equations")


@router.post(
    "/{robot_id}/rnea/export",
    summary="The Newton–Euler trace as CSV, JSON or a LaTeX table",
    response_class=PlainTextResponse,
    responses=errors(404, 413, 422),
)
def rnea_export(
    robot_id: RobotId,
    body: StateRequest,
    registry: Registry,
    format: Annotated[Literal["csv", "json", "latex"], Query()] = "csv",
):
    robot = registry.get(robot_id)
    text, media = service.rnea_export(robot, _state(robot, body), format)
    ext = {"csv": "csv", "json": "json", "latex": "tex"}[format]
    return PlainTextResponse(
        text,
        media_type=media,
        headers={"content-disposition": f'attachment; filename="{robot.id}-newton-euler.{ext}"'},
    )


@router.post(
    "/{robot_id}/forward-dynamics",
    response_model=ForwardResponse,
    response_model_exclude_unset=True,
    responses=errors(404, 413, 422),
    summary="The direct problem: q̈ from q, q̇ and τ",
)
def forward_dynamics(robot_id: RobotId, body: ForwardRequest, registry: Registry):
    robot = registry.get(robot_id)
    return service.forward(robot, body.q, body.qd, body.tau, gravity=body.gravity, friction=body.friction)
