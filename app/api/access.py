"""Who may use this server: local mode (loopback, no key) or course mode (the course key, the lecturer key).

Course mode is on when the server is bound beyond loopback (``Settings.host``), when ``Settings.course``
says so, or when the environment variable ``ROBODYN_COURSE_MODE=1`` is set. Then every page, API route
and websocket needs the **course key**: a student enters it once on ``/join`` (or opens the join link
``/join?key=…``) and gets an HttpOnly, SameSite=Strict cookie; tools may send the header
``X-Course-Key`` instead. The **lecturer key** (header ``X-Lecturer-Key`` or the lecturer cookie set by
entering it on ``/join``) is needed for what only the lecturer may do: adding robots to the shared
library (``POST /api/robots``). Keys come from the settings, else from ``ROBODYN_COURSE_KEY`` /
``ROBODYN_LECTURER_KEY``, else they are generated at start (and printed by ``python -m app serve``).

>>> a = Access(course=True, course_key="abcd-efgh", lecturer_key="lect-key1")
>>> a.key_role("abcd-efgh"), a.key_role("lect-key1"), a.key_role("nope")
('student', 'lecturer', None)
>>> a.cookie_ok(a.cookie_value("student"), "student")
True
>>> Access(course=False, course_key="x", lecturer_key="y").allows({}, "student")
True
"""

from __future__ import annotations

import hashlib
import hmac
import ipaddress
import os
import secrets
import threading
import time
from dataclasses import dataclass, field
from http.cookies import SimpleCookie
from pathlib import Path
from urllib.parse import quote

from fastapi import APIRouter, HTTPException, Request
from fastapi.responses import FileResponse, JSONResponse, RedirectResponse
from pydantic import BaseModel, Field

from .settings import Settings

COURSE_COOKIE = "robodyn_course"
LECTURER_COOKIE = "robodyn_lecturer"
COURSE_HEADER = "x-course-key"
LECTURER_HEADER = "x-lecturer-key"
#: letters and digits that cannot be mistaken for one another when read off a projector
_ALPHABET = "abcdefghjkmnpqrstuvwxyz23456789"
#: what only the lecturer may do: (method, path)
LECTURER_ONLY = {("POST", "/api/robots"): "adding a robot to the shared library needs the lecturer key"}
#: paths open without the course key: the join page and what it loads, and the session viewers (they
#: need the session's token, which only a holder of the key got)
OPEN_PATHS = ("/join", "/api/join", "/static/", "/favicon.ico", "/viser/")


def new_key(groups: int = 3) -> str:
    """A random key like ``k7mq-x2vd-9hrt`` (3 groups of 4 from 31 characters: ≈ 59 bits)."""
    return "-".join("".join(secrets.choice(_ALPHABET) for _ in range(4)) for _ in range(groups))


def is_loopback(host: str) -> bool:
    """Whether a bind address or host name is loopback (127.0.0.0/8, ::1, localhost)."""
    h = host.strip("[]").lower()
    if h == "localhost":
        return True
    try:
        return ipaddress.ip_address(h).is_loopback
    except ValueError:
        return False


@dataclass
class Access:
    """The resolved access rules of one app (see the module docstring)."""

    course: bool
    course_key: str
    lecturer_key: str
    #: client address → times of its wrong keys in the last WRONG_WINDOW s (a key set by hand may be
    #: short: guessing is bounded to WRONG_KEYS tries per window and address)
    _wrong: dict[str, list[float]] = field(default_factory=dict, repr=False)
    _wrong_lock: threading.Lock = field(default_factory=threading.Lock, repr=False)
    WRONG_KEYS = 10
    WRONG_WINDOW = 600.0

    def guesses_left(self, client: str, wrong: bool = False) -> bool:
        """Whether ``client`` may try another key (and count this one if ``wrong``)."""
        now = time.monotonic()
        with self._wrong_lock:
            times = [t for t in self._wrong.get(client, []) if now - t < self.WRONG_WINDOW]
            if wrong:
                times.append(now)
            if times:
                self._wrong[client] = times
            else:
                self._wrong.pop(client, None)
            return len(times) < self.WRONG_KEYS

    @classmethod
    def from_settings(cls, settings: Settings) -> Access:
        course = settings.course
        if course is None:
            course = not is_loopback(settings.host) or os.environ.get("ROBODYN_COURSE_MODE") == "1"
        return cls(
            course=bool(course),
            course_key=settings.course_key or os.environ.get("ROBODYN_COURSE_KEY") or new_key(),
            lecturer_key=settings.lecturer_key or os.environ.get("ROBODYN_LECTURER_KEY") or new_key(4),
        )

    def key_role(self, key: str | None) -> str | None:
        """'lecturer' or 'student' for a right key, else None (compared in constant time)."""
        k = (key or "").strip().lower().encode()
        if hmac.compare_digest(k, self.lecturer_key.lower().encode()):
            return "lecturer"
        if hmac.compare_digest(k, self.course_key.lower().encode()):
            return "student"
        return None

    def cookie_value(self, role: str) -> str:
        """The cookie that proves the key of ``role`` (an HMAC of it: the key itself is never stored)."""
        key = self.lecturer_key if role == "lecturer" else self.course_key
        return hmac.new(key.lower().encode(), f"robodyn-{role}".encode(), hashlib.sha256).hexdigest()

    def cookie_ok(self, value: str | None, role: str) -> bool:
        return value is not None and hmac.compare_digest(value.encode(), self.cookie_value(role).encode())

    def allows(self, headers: dict[str, str], role: str) -> bool:
        """Whether a request with these (lower-case) headers holds the key of ``role`` (a lecturer
        holds the student's too). Local mode allows everything."""
        if not self.course:
            return True
        cookies = _cookies(headers.get("cookie", ""))
        if self.cookie_ok(cookies.get(LECTURER_COOKIE), "lecturer"):
            return True
        if self.key_role(headers.get(LECTURER_HEADER)) == "lecturer":
            return True
        if role == "lecturer":
            return False
        return self.cookie_ok(cookies.get(COURSE_COOKIE), "student") or self.key_role(
            headers.get(COURSE_HEADER)
        ) in ("student", "lecturer")

    def set_cookies(self, role: str, secure: bool) -> list[str]:
        """Set-Cookie header values for a right key of ``role``."""
        flags = "; Path=/; HttpOnly; SameSite=Strict; Max-Age=31536000" + ("; Secure" if secure else "")
        out = [f"{COURSE_COOKIE}={self.cookie_value('student')}{flags}"]
        if role == "lecturer":
            out.append(f"{LECTURER_COOKIE}={self.cookie_value('lecturer')}{flags}")
        return out


def _cookies(header: str) -> dict[str, str]:
    jar = SimpleCookie()
    try:
        jar.load(header)
    except Exception:  # a malformed Cookie header counts as none
        return {}
    return {k: m.value for k, m in jar.items()}


# --- the join page and its API --------------------------------------------------------------------------

JOIN_PAGE = Path(__file__).resolve().parents[2] / "static" / "join.html"


class JoinRequest(BaseModel):
    key: str = Field(max_length=200)


def _safe_next(next_path: str) -> str:
    """Only a path of this server (never //other.host or a scheme) may follow the join."""
    return next_path if next_path.startswith("/") and not next_path.startswith(("//", "/\\")) else "/"


def make_router(access: Access) -> APIRouter:
    router = APIRouter(include_in_schema=False)

    @router.get("/join")
    def join_page(request: Request, key: str | None = None, next: str = "/"):
        """The course-key entry page; ``?key=…`` (the join link) sets the cookie and goes on to ``next``."""
        target = _safe_next(next)
        if not access.course:
            return RedirectResponse(target, 303)
        if key is not None:
            client = request.client.host if request.client else ""
            if not access.guesses_left(client):
                raise HTTPException(429, "too many wrong keys from your address; try again in 10 minutes")
            role = access.key_role(key)
            if role is None:
                access.guesses_left(client, wrong=True)
                return RedirectResponse(f"/join?wrong=1&next={quote(target)}", 303)
            resp = RedirectResponse(target, 303)
            for c in access.set_cookies(role, request.url.scheme == "https"):
                resp.headers.append("set-cookie", c)
            return resp
        return FileResponse(JOIN_PAGE)

    @router.post("/api/join")
    def join(body: JoinRequest, request: Request):
        """The key from the join page: 200 {role} with the cookie(s), 403 for a wrong key."""
        if not access.course:
            return JSONResponse({"role": "local"})
        client = request.client.host if request.client else ""
        if not access.guesses_left(client):
            raise HTTPException(429, "too many wrong keys from your address; try again in 10 minutes")
        role = access.key_role(body.key)
        if role is None:
            access.guesses_left(client, wrong=True)
            raise HTTPException(403, "this is not the course key (ask your lecturer)")
        resp = JSONResponse({"role": role})
        for c in access.set_cookies(role, request.url.scheme == "https"):
            resp.headers.append("set-cookie", c)
        return resp

    return router
