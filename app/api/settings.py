"""Settings of the server, in one place."""

from __future__ import annotations

from pydantic import BaseModel, Field


class Settings(BaseModel):
    """Server settings; ``host`` stays on loopback unless the lecturer says otherwise."""

    host: str = "127.0.0.1"
    port: int = Field(8000, ge=0, le=65535)
    #: extra origins allowed to open the websockets (the server's own origin is always allowed)
    allowed_origins: list[str] = []
    max_body_bytes: int = 4_000_000
    max_sessions: int = 500
    max_user_robots: int = 200
    #: where user robots last (app/api/store.py: SQLite + their files); None: a temporary folder removed
    #: at exit (tests); ``python -m app serve`` uses ``--data DIR``, default the user's data folder
    data_dir: str | None = None
    #: start the in-process viser server (tests of the pure HTTP API can switch it off)
    viewer: bool = True
    #: course mode: pages, API and sockets need the course key (app/api/access.py); None = decide by
    #: ``host`` (bound beyond loopback → course mode) or the env var ROBODYN_COURSE_MODE=1
    course: bool | None = None
    #: the course key students enter once (None: ROBODYN_COURSE_KEY, else generated at start)
    course_key: str | None = None
    #: the lecturer's key for uploads to the shared library (None: ROBODYN_LECTURER_KEY, else generated)
    lecturer_key: str | None = None
    #: Host header names this server answers to besides loopback ("lab.example.edu", "10.0.0.5:8000");
    #: in course mode also the bound host itself
    allowed_hosts: list[str] = []
    #: open lab sessions per client address
    max_sessions_per_client: int = 20
