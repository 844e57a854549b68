"""Lagrange and the comparison of the methods: ``/api/robots/{id}/lagrange`` and ``/api/opcounts``.

The sympy derivation (≈ 6 s for a new 3-joint robot) runs in a small process pool, so that it neither
holds this process's GIL nor takes the threads the other routes use: two single-process pools, a robot
definition always goes to the same one, whose cache (:func:`app.dynamics.lagrange.derive`) then holds
it. Results are cached by the robot's *definition* (DH table, inertias, gravity), not its id: the same
table uploaded again is not derived again. A client has at most one derivation of a new definition in
flight (a second gets 429); evaluating a derived one is not limited.
"""

from __future__ import annotations

import asyncio
import dataclasses
import hashlib
import multiprocessing
import os
import threading
import time
from concurrent.futures import ProcessPoolExecutor
from concurrent.futures.process import BrokenProcessPool
from typing import Annotated

import numpy as np
import orjson
from anyio import to_thread
from fastapi import APIRouter, HTTPException, Query, Request

from app.dynamics.lagrange import check_supported
from app.dynamics.opcounts import opcount_table
from app.dynamics.validate import StateError
from app.explain.lagrange_tex import lagrange

from .responses import LagrangeResponse, OpCountRow, errors
from .routes_robots import Registry, RobotId
from .schemas import StateRequest
from .state import parse_state

router = APIRouter(tags=["methods"])

#: the derivation processes (created on first use; "spawn": this process runs threads)
POOLS = 2
_pools: list[ProcessPoolExecutor | None] = [None] * POOLS
_derived: set[str] = set()  # definitions some pool has derived (its cache holds them)
_in_flight: dict[str, int] = {}  # client address → derivations of new definitions running
_lock = threading.Lock()


def definition_key(robot) -> str:
    """A digest of what the derivation depends on: DH rows, inertias, armature, base, gravity (no id)."""
    links = [
        (lk.mass, np.asarray(lk.u_c, float).tolist(), np.asarray(lk.I_c, float).tolist())
        for lk in robot.links
    ]
    text = orjson.dumps(
        [robot.dh, links, robot.armature.tolist(), robot.T_base.tolist(), robot.gravity.tolist()],
        option=orjson.OPT_SERIALIZE_NUMPY,
    )
    return hashlib.sha256(text).hexdigest()


def _evaluate(robot, q, qd, qdd) -> dict:  # runs in a pool's process
    return lagrange(robot, q, qd, qdd)


def _watch_parent(parent: int) -> None:
    """In a pool's process: end it when the server's process is gone (also after a kill; a clean exit
    of the server ends its pools itself)."""

    def watch():
        while os.getppid() == parent:
            time.sleep(2.0)
        os._exit(0)

    threading.Thread(target=watch, daemon=True).start()


def _pool(index: int) -> ProcessPoolExecutor:
    with _lock:
        pool = _pools[index]
        if pool is None:
            pool = _pools[index] = ProcessPoolExecutor(
                1,
                mp_context=multiprocessing.get_context("spawn"),
                initializer=_watch_parent,
                initargs=(os.getpid(),),
            )
        return pool


async def derive_in_pool(robot, q, qd, qdd, client: str) -> dict:
    """``lagrange(robot, q, qd, qdd)`` in the definition's pool process, with the per-client limit."""
    key = definition_key(robot)
    fresh = key not in _derived
    if fresh:
        with _lock:
            if _in_flight.get(client, 0) >= 1:
                raise HTTPException(429, "a Lagrange derivation of yours is still running; wait for it")
            _in_flight[client] = _in_flight.get(client, 0) + 1
    index = int(key[:8], 16) % POOLS
    try:
        # the same definition under another id (a re-uploaded table) is the same cache entry there
        canonical = dataclasses.replace(robot, id=f"def-{key[:12]}")
        out = await asyncio.wrap_future(_pool(index).submit(_evaluate, canonical, q, qd, qdd))
    except BrokenProcessPool:
        with _lock:
            _pools[index] = None
        raise HTTPException(503, "the derivation process ended unexpectedly; try again") from None
    finally:
        if fresh:
            with _lock:
                _in_flight[client] -= 1
                if not _in_flight[client]:
                    del _in_flight[client]
    _derived.add(key)
    return out


@router.post(
    "/api/robots/{robot_id}/lagrange",
    response_model=LagrangeResponse,
    response_model_exclude_unset=True,
    responses=errors(404, 413, 422, 429),
    summary="Lagrange, symbolic (DH robots with ≤ 3 joints): LaTeX and values at a state",
)
async def lagrange_endpoint(robot_id: RobotId, body: StateRequest, registry: Registry, request: Request):
    """τ = d/dt ∂l/∂θ̇ − ∂l/∂θ with l = e_kin − e_pot, derived with sympy (cached per robot), evaluated
    at the state. Robots with more than 3 joints or from URDF are refused with 422."""
    robot = registry.get(robot_id)
    if body.gravity is not None or body.friction is not None or body.tool_load is not None:
        raise StateError("/lagrange takes q, qd, qdd only (the robot's own gravity, no friction or load)")
    state = parse_state(robot, body.q, body.qd, body.qdd)
    check_supported(robot)  # URDF robots and > 3 joints: refused here, without the pool
    client = request.client.host if request.client else ""
    return await derive_in_pool(robot, state.q, state.qd, state.qdd, client)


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
