"""The guard in front of every request and websocket: Host check, Origin check, course key, headers.

* **Host.** The ``Host`` header must name this server: loopback names always (plus ``testserver``,
  the name Starlette's test client sends, which no DNS resolves to an attacker), the names of
  ``Settings.allowed_hosts``, in course mode the bound address. Anything else (DNS rebinding:
  ``Host: evil.example``) gets 421 on HTTP and close code 4403 on a websocket.
* **Origin.** A websocket or a state-changing request (POST, PUT, PATCH, DELETE) that carries an
  ``Origin`` must come from this server's own origin (or ``Settings.allowed_origins``): 403 / 4403.
* **Course key** (:mod:`app.api.access`): without it a page redirects (303) to ``/join``, the API
  answers 401, a websocket is closed with 4401; lecturer-only routes answer 403.
* **Headers** on every HTTP response: Content-Security-Policy (no inline scripts on the app's pages;
  styles may be inline: KaTeX writes ``style`` attributes), X-Content-Type-Options: nosniff,
  frame-ancestors 'self' (and X-Frame-Options: SAMEORIGIN), Referrer-Policy: same-origin.

>>> hostname("Lab.Example.edu:8000"), hostname("[::1]:8000"), hostname("127.0.0.1")
('lab.example.edu', '::1', '127.0.0.1')
"""

from __future__ import annotations

from urllib.parse import quote, urlsplit

import orjson

from .access import LECTURER_ONLY, OPEN_PATHS, Access

LOOPBACK_NAMES = frozenset({"localhost", "127.0.0.1", "::1", "testserver"})

#: on this machine the lab loads its 3D viewer from the other loopback name (127.0.0.1 <-> localhost,
#: static/js/lab.js: its own renderer process), so the two loopback names may frame each other
LOOPBACK_SOURCES = "http://localhost:* http://127.0.0.1:* https://localhost:* https://127.0.0.1:*"
#: the app's own pages: scripts only from files of this origin
APP_CSP = (
    "default-src 'self'; script-src 'self'; style-src 'self' 'unsafe-inline'; "
    "img-src 'self' data: blob:; font-src 'self' data:; connect-src 'self'; "
    f"frame-src 'self' {LOOPBACK_SOURCES}; "
    "worker-src 'self' blob:; object-src 'none'; base-uri 'self'; form-action 'self'; frame-ancestors 'self'"
)
#: viser's client is one HTML file with its bundle inline (decoded and run by an inline loader); it
#: instantiates WebAssembly and evaluates strings (checked in chromium: without 'unsafe-eval' it throws)
VIEWER_CSP = (
    "default-src 'self'; script-src 'self' 'unsafe-inline' 'unsafe-eval' blob: data:; "
    "style-src 'self' 'unsafe-inline'; img-src 'self' data: blob:; font-src 'self' data:; "
    "connect-src 'self' data: blob:; worker-src 'self' blob: data:; object-src 'none'; base-uri 'self'; "
    f"frame-ancestors 'self' {LOOPBACK_SOURCES}"
)
#: /docs: the vendored Swagger UI with its inline start script (static/vendor/swagger-ui)
DOCS_CSP = (
    "default-src 'self'; script-src 'self' 'unsafe-inline'; style-src 'self' 'unsafe-inline'; "
    "img-src 'self' data:; worker-src 'self' blob:; object-src 'none'; frame-ancestors 'self'"
)
_UNSAFE = {"POST", "PUT", "PATCH", "DELETE"}


def hostname(host: str) -> str:
    """The lower-case host name of a ``Host`` header value (port and IPv6 brackets stripped)."""
    h = host.strip().lower()
    if h.startswith("["):
        return h[1 : h.find("]")] if "]" in h else h
    return h.rsplit(":", 1)[0] if h.count(":") == 1 else h


def csp_for(path: str) -> str:
    if path.startswith("/viser/"):
        return VIEWER_CSP
    if path.startswith(("/docs", "/redoc")):
        return DOCS_CSP
    return APP_CSP


class Guard:
    """ASGI middleware: the checks and headers of the module docstring, before any route runs."""

    def __init__(self, app, access: Access, allowed_hosts: list[str], allowed_origins: list[str]):
        self.app = app
        self.access = access
        self.hosts = LOOPBACK_NAMES | {hostname(h) for h in allowed_hosts if h}
        self.origins = set(allowed_origins)

    def host_ok(self, host: str) -> bool:
        return hostname(host) in self.hosts

    def origin_ok(self, origin: str, host: str) -> bool:
        return urlsplit(origin).netloc.lower() == host.lower() or origin in self.origins

    async def __call__(self, scope, receive, send):
        kind = scope["type"]
        if kind not in ("http", "websocket"):
            return await self.app(scope, receive, send)
        headers = {k.decode("latin-1").lower(): v.decode("latin-1") for k, v in scope.get("headers", [])}
        path = scope.get("path", "")
        root = scope.get("root_path", "")
        if root and path.startswith(root):
            path = path[len(root) :] or "/"
        host = headers.get("host", "")
        refusal = None
        if not self.host_ok(host):
            refusal = (421, 4403, f"the Host header '{host[:80]}' is not a name of this server")
        elif "origin" in headers and (kind == "websocket" or scope.get("method") in _UNSAFE):
            if not self.origin_ok(headers["origin"], host):
                refusal = (403, 4403, "origin not allowed")
        if refusal is None and self.access.course and not path.startswith(OPEN_PATHS):
            if not self.access.allows(headers, "student"):
                if (
                    kind == "http"
                    and scope.get("method") == "GET"
                    and not path.startswith(("/api/", "/openapi"))
                ):
                    return await _redirect(send, f"{root}/join?next={quote(root + path)}")
                refusal = (401, 4401, "this server needs the course key: enter it on /join")
            elif (scope.get("method"), path) in LECTURER_ONLY and not self.access.allows(headers, "lecturer"):
                refusal = (403, 4403, LECTURER_ONLY[(scope["method"], path)])
        if refusal is not None:
            status, code, detail = refusal
            if kind == "websocket":
                await receive()  # websocket.connect
                return await send({"type": "websocket.close", "code": code, "reason": detail[:120]})
            return await _send_json(send, status, detail, path)
        if kind == "websocket":
            return await self.app(scope, receive, send)

        async def send_with_headers(msg):
            if msg["type"] == "http.response.start":
                msg = {**msg, "headers": _with_security_headers(list(msg.get("headers", [])), path)}
            await send(msg)

        return await self.app(scope, receive, send_with_headers)


def _with_security_headers(headers: list, path: str) -> list:
    have = {k.lower() for k, _ in headers}
    for k, v in (
        (b"content-security-policy", csp_for(path).encode()),
        (b"x-content-type-options", b"nosniff"),
        (b"x-frame-options", b"SAMEORIGIN"),
        (b"referrer-policy", b"same-origin"),
    ):
        if k == b"x-frame-options" and path.startswith("/viser/"):
            continue  # framed by the other loopback name: frame-ancestors says who may
        if k not in have:
            headers.append((k, v))
    return headers


async def _send_json(send, status: int, detail: str, path: str) -> None:
    body = orjson.dumps({"detail": detail})
    headers = [(b"content-type", b"application/json"), (b"content-length", str(len(body)).encode())]
    await send(
        {"type": "http.response.start", "status": status, "headers": _with_security_headers(headers, path)}
    )
    await send({"type": "http.response.body", "body": body})


async def _redirect(send, location: str) -> None:
    headers = [(b"location", location.encode()), (b"content-length", b"0")]
    await send(
        {"type": "http.response.start", "status": 303, "headers": _with_security_headers(headers, "/")}
    )
    await send({"type": "http.response.body", "body": b""})
