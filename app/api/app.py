"""``create_app()``: the FastAPI application (API, pages, viser proxy) with viser started in its lifespan."""

from __future__ import annotations

import logging
import sys
from contextlib import asynccontextmanager
from pathlib import Path

import anyio
from fastapi import FastAPI, Request
from fastapi.exceptions import RequestValidationError
from fastapi.responses import FileResponse, JSONResponse
from fastapi.staticfiles import StaticFiles
from starlette.exceptions import HTTPException as StarletteHTTPException

from app.dynamics.chain import ModelError
from app.dynamics.validate import StateError

from . import access as access_mod
from . import (
    docs,
    routes_export,
    routes_lessons,
    routes_methods,
    routes_robots,
    routes_sessions,
    routes_trajectory,
    uploads,
)
from .json import JSON
from .registry import RobotRegistry, UnknownRobot
from .routes_view import router as view_router
from .security import Guard
from .sessions import SessionManager
from .settings import Settings
from .store import RobotStore
from .viewer_host import ViewerHost, make_router

log = logging.getLogger("robodyn")

ROOT = Path(__file__).resolve().parents[2]
STATIC = ROOT / "static"


class BodyLimit:
    """ASGI middleware: refuse request bodies over ``limit`` bytes with 413 (also without Content-Length)."""

    def __init__(self, app, limit: int, upload_limit: int | None = None):
        self.app = app
        self.limit = limit
        #: a robot description package (POST /api/robots as a zip or a form) may be this large
        self.upload_limit = upload_limit or limit

    async def __call__(self, scope, receive, send):
        if scope["type"] != "http":
            return await self.app(scope, receive, send)
        headers = dict(scope.get("headers", []))
        limit = self.limit
        if scope.get("method") == "POST" and scope.get("path") == "/api/robots":
            ctype = headers.get(b"content-type", b"").split(b";")[0].strip().lower()
            if ctype.startswith(b"multipart/") or ctype in uploads.ZIP_TYPES_B:
                limit = self.upload_limit
        v = headers.get(b"content-length", b"")
        if v.isdigit() and int(v) > limit:
            return await _send_json(send, 413, f"request body larger than {limit} bytes")
        seen = 0

        async def limited_receive():
            nonlocal seen
            msg = await receive()
            if msg["type"] == "http.request":
                seen += len(msg.get("body", b""))
                if seen > limit:
                    raise _TooLarge()
            return msg

        try:
            await self.app(scope, limited_receive, send)
        except _TooLarge:
            await _send_json(send, 413, f"request body larger than {limit} bytes")


class _TooLarge(Exception):
    pass


async def _send_json(send, status: int, detail: str) -> None:
    import orjson

    body = orjson.dumps({"detail": detail})
    await send(
        {
            "type": "http.response.start",
            "status": status,
            "headers": [(b"content-type", b"application/json"), (b"content-length", str(len(body)).encode())],
        }
    )
    await send({"type": "http.response.body", "body": body})


def _validation_message(exc: RequestValidationError) -> str:
    msgs = []
    for err in exc.errors()[:5]:
        loc = ".".join(str(p) for p in err.get("loc", ()) if p != "body")
        msgs.append(f"{loc}: {err.get('msg')}" if loc else str(err.get("msg")))
    return "; ".join(msgs) or "invalid request"


async def _reap(sessions: SessionManager) -> None:
    """End idle sessions every ``REAP_SECONDS`` (docs/LAB_PROTOCOL.md: 10 min after the socket closed)."""
    while True:
        await anyio.sleep(sessions.REAP_SECONDS)
        sessions.expire()


def create_app(settings: Settings | None = None) -> FastAPI:
    settings = settings or Settings()
    sessions = SessionManager(settings.max_sessions, per_client=settings.max_sessions_per_client)
    access = access_mod.Access.from_settings(settings)
    host = ViewerHost(sessions)

    @asynccontextmanager
    async def lifespan(app: FastAPI):
        # the event loop answers every slider move; let it take the GIL back from the drawing
        # thread within 1 ms instead of the default 5 ms
        sys.setswitchinterval(0.001)
        if settings.viewer:
            host.start()
        try:
            async with anyio.create_task_group() as tg:
                tg.start_soon(_reap, sessions)
                yield
                tg.cancel_scope.cancel()
        finally:
            host.stop()

    app = FastAPI(
        title="RoboDyn Lab",
        docs_url=None,  # /docs is app/api/docs.py: Swagger UI from static/vendor/, not a CDN
        redoc_url=None,
        version="0.1.0",
        description="Dynamics of robot manipulators, live: τ = M(q)q̈ + n(q,q̇) + g(q) + Rq̇, "
        "the lecture's Newton–Euler with its trace, and the direct problem. SI units.",
        lifespan=lifespan,
        # responses are validated against each route's response_model, then written by orjson
        default_response_class=JSON,
    )
    app.state.settings = settings
    app.state.registry = RobotRegistry(settings.max_user_robots, RobotStore(settings.data_dir))
    app.state.sessions = sessions
    app.state.viewer = host
    app.state.access = access

    @app.exception_handler(UnknownRobot)
    async def unknown_robot(_: Request, exc: UnknownRobot):
        return JSONResponse({"detail": str(exc)}, status_code=404)

    async def unprocessable(_: Request, exc: Exception):  # a bad model or state: say what was wrong
        return JSONResponse({"detail": str(exc)}, status_code=422)

    app.add_exception_handler(ModelError, unprocessable)
    app.add_exception_handler(StateError, unprocessable)

    @app.exception_handler(RequestValidationError)
    async def bad_request(_: Request, exc: RequestValidationError):
        return JSONResponse({"detail": _validation_message(exc)}, status_code=422)

    @app.exception_handler(StarletteHTTPException)
    async def http_error(_: Request, exc: StarletteHTTPException):
        if exc.status_code == 400 and exc.detail == "There was an error parsing the body":
            # FastAPI's answer to a body that is not UTF-8 JSON: a bad request like any other (422)
            return JSONResponse({"detail": "the request body is not valid JSON (UTF-8)"}, 422)
        return JSONResponse({"detail": exc.detail}, status_code=exc.status_code)

    @app.exception_handler(Exception)
    async def internal(_: Request, exc: Exception):  # never a stack trace to the client
        log.exception("unhandled error")
        return JSONResponse({"detail": "internal error; the server log has the details"}, 500)

    app.include_router(docs.router)
    app.include_router(view_router)
    app.include_router(routes_robots.router)
    app.include_router(routes_export.router)
    app.include_router(routes_sessions.router)
    app.include_router(routes_methods.router)
    app.include_router(routes_trajectory.router)
    app.include_router(routes_lessons.router)
    app.include_router(make_router(host, settings.allowed_origins))
    app.include_router(access_mod.make_router(access))

    @app.get("/", include_in_schema=False)
    def start_page():
        return FileResponse(STATIC / "index.html")

    @app.get("/lab/{robot_id}", include_in_schema=False)
    def lab_page(robot_id: str):
        return FileResponse(STATIC / "lab.html")

    @app.get("/compare", include_in_schema=False)
    def compare_page():
        return FileResponse(STATIC / "compare.html")

    app.mount("/static", StaticFiles(directory=STATIC), name="static")
    app.add_middleware(BodyLimit, limit=settings.max_body_bytes, upload_limit=uploads.MAX_UPLOAD_BODY)
    # outermost: Host/Origin checks, the course key and the security headers (app/api/security.py)
    hosts = [*settings.allowed_hosts, *([settings.host] if access.course else [])]
    app.add_middleware(Guard, access=access, allowed_hosts=hosts, allowed_origins=settings.allowed_origins)
    return app
