"""``POST /api/robots/{id}/export/html``: the lab's offline export, one self-contained HTML file.

meshcat's static HTML (:mod:`app.viewer.meshcat_export`; no meshcat server is started: the scene is
recorded in-process): ``kind=state`` the robot with its torque-part arcs and frames at the state,
``kind=walk`` the Newton–Euler steps at that state as an animation, ``kind=sim`` a simulation run from
(q, q̇) under zero torque or gravity compensation for ``duration`` s. The file opens in any browser
with no server and no internet (for a learning platform or slides).
"""

from __future__ import annotations

import threading
from typing import Annotated, Literal

from fastapi import APIRouter, HTTPException, Query
from fastapi.responses import HTMLResponse
from pydantic import ConfigDict, Field

from app.dynamics.control import torque_source
from app.dynamics.simulate import simulate

from .responses import errors
from .routes_robots import Registry, RobotId, _state
from .schemas import StateRequest

router = APIRouter(prefix="/api/robots", tags=["export"])

#: the longest simulation run an export integrates (s) and its time step bounds (s)
MAX_EXPORT_SECONDS = 10.0
#: exports at once in this process (one costs 1–3 s of CPU and 30–40 MB for Panda): a student asking for
#: more gets 429 instead of slowing down the others' sliders
MAX_CONCURRENT_EXPORTS = 1
_slots = threading.BoundedSemaphore(MAX_CONCURRENT_EXPORTS)


class ExportRequest(StateRequest):
    """A joint state (as for ``/dynamics``) and, for ``kind=sim``, the run."""

    model_config = ConfigDict(extra="forbid")
    duration: float = Field(2.0, gt=0.0, le=MAX_EXPORT_SECONDS, description="length of the run, s")
    dt: float = Field(2e-3, ge=1e-4, le=1e-2, description="time step of the run, s")
    torque: Literal["zero", "gravity"] = Field("zero", description="the drives' torque during the run")


@router.post(
    "/{robot_id}/export/html",
    response_class=HTMLResponse,
    responses=errors(404, 413, 422, 429),
    summary="One offline HTML file (meshcat): the state, a Newton–Euler walk or a simulation run",
)
def export_html(
    robot_id: RobotId,
    body: ExportRequest,
    registry: Registry,
    kind: Annotated[Literal["state", "walk", "sim"], Query()] = "state",
):
    robot = registry.get(robot_id)
    if not _slots.acquire(blocking=False):
        raise HTTPException(429, "another export is being made right now; try again in a few seconds")
    try:
        return _export(robot, body, kind)
    finally:
        _slots.release()


def _export(robot, body: ExportRequest, kind: str) -> HTMLResponse:
    from app.viewer.meshcat_export import export_html as render

    st = _state(robot, body)
    state = {"q": st.q, "qd": st.qd, "qdd": st.qdd, "f_N": st.f_N, "n_N": st.n_N}
    opts = {"gravity": st.gravity, "friction": st.friction}
    if kind == "sim":
        run = simulate(
            robot,
            st.q,
            st.qd,
            body.duration,
            dt=body.dt,
            torque=torque_source(body.torque, robot.dof),
            every=max(1, round(body.duration / body.dt / 120)),
            **opts,
        )
        html = render(robot, trajectory=run, **opts)
    else:
        html = render(robot, state=state, walk=kind == "walk", **opts)
    name = f"{robot.id}-{kind}.html"
    return HTMLResponse(html, headers={"content-disposition": f'attachment; filename="{name}"'})
