"""The in-process viser server and the websocket proxy that puts it on the app's own origin.

viser listens on 127.0.0.1 on a free port only; browsers reach it through ``/viser/s/{session}``:
the proxy checks the Origin header, passes the ``viser-v<version>`` subprotocol through, and drops
the client's share-URL requests (they would open a public tunnel). The session id travels in the
websocket path, and on connect the viser client is attached to that session's scene.
"""

from __future__ import annotations

import contextlib
import io
import logging
import threading
from importlib.resources import files
from urllib.parse import urlsplit

import anyio
import msgspec
import viser
import websockets
from fastapi import APIRouter, Request, WebSocket, WebSocketDisconnect
from fastapi.responses import HTMLResponse, JSONResponse

from .sessions import SessionManager

log = logging.getLogger("robodyn.viewer")

#: client → server message types that must never reach viser (public share tunnel)
BLOCKED_MESSAGES = {"ShareUrlRequest", "ShareUrlDisconnect"}


def forward_allowed(data: bytes) -> bool:
    """Whether a client → viser message may pass the proxy: a viser message, not a share-URL request."""
    try:
        kind = msgspec.msgpack.decode(data).get("type")
    except Exception:
        return False
    return isinstance(kind, str) and kind not in BLOCKED_MESSAGES


class ViewerHost:
    """Owns the ViserServer; attaches each viser client to the session named in its websocket path."""

    def __init__(self, sessions: SessionManager):
        self.sessions = sessions
        self.server: viser.ViserServer | None = None
        self._index_html: str | None = None

    def start(self) -> None:
        # viser prints a banner with its own loopback URL; students and lecturers use the app's URL
        # (the viewer is embedded in the lab), so keep that port out of sight
        with contextlib.redirect_stdout(io.StringIO()):
            self.server = viser.ViserServer(host="127.0.0.1", port=0, verbose=False)
        self.server.on_client_connect(self._on_connect)
        self.server.on_client_disconnect(self._on_disconnect)

    def stop(self) -> None:
        if self.server is not None:
            self.server.stop()
            self.server = None

    @property
    def port(self) -> int:
        assert self.server is not None
        return self.server.get_port()

    def index_html(self) -> str:
        if self._index_html is None:
            self._index_html = (files("viser") / "client" / "build" / "index.html").read_text()
        return self._index_html

    def _session_of(self, client) -> str | None:
        conn = self.server._websock_server._live_connections.get(client.client_id)
        path = getattr(getattr(conn, "request", None), "path", "") or ""
        parts = path.split("?")[0].strip("/").split("/")
        return parts[1] if len(parts) == 2 and parts[0] == "s" else None

    def _on_connect(self, client) -> None:
        sid = self._session_of(client)
        session = self.sessions.get(sid) if sid else None
        if session is None:
            log.info("viser client %s without a session (%s)", client.client_id, sid)
            return
        client._robodyn_session = sid
        # building meshes takes a moment; keep viser's event loop free
        threading.Thread(target=session.attach, args=(client,), daemon=True).start()

    def _on_disconnect(self, client) -> None:
        sid = getattr(client, "_robodyn_session", None)
        session = self.sessions.get(sid) if sid else None
        if session is not None:
            session.detach(client)


def origin_allowed(headers, allowed: list[str]) -> bool:
    """The websocket's Origin must be this server's own origin (or an explicitly allowed one)."""
    origin = headers.get("origin")
    if origin is None:  # non-browser clients (tests, tools) send none
        return True
    host = headers.get("host", "")
    o = urlsplit(origin)
    return o.netloc == host or origin in allowed


def make_router(host: ViewerHost, allowed_origins: list[str]) -> APIRouter:
    router = APIRouter(tags=["viewer"], include_in_schema=False)

    @router.get("/viser/s/{sid}/", response_class=HTMLResponse)
    def viewer_page(sid: str, request: Request):
        if host.server is None:
            return JSONResponse({"detail": "the 3D viewer is switched off on this server"}, 503)
        if host.sessions.get(sid) is None:
            return JSONResponse({"detail": f"unknown session '{sid}'"}, 404)
        return HTMLResponse(host.index_html())

    @router.websocket("/viser/s/{sid}")
    async def viewer_socket(ws: WebSocket, sid: str):
        if host.server is None or host.sessions.get(sid) is None:
            await ws.close(code=4404, reason="unknown session")
            return
        if not origin_allowed(ws.headers, allowed_origins):
            await ws.close(code=4403, reason="origin not allowed")
            return
        requested = ws.scope.get("subprotocols") or []
        proto = next((p for p in requested if p.startswith("viser-v")), None)
        try:
            upstream = await websockets.connect(
                f"ws://127.0.0.1:{host.port}/s/{sid}",
                subprotocols=[proto] if proto else None,
                max_size=None,
                compression=None,
                open_timeout=10,
            )
        except (OSError, websockets.exceptions.WebSocketException):
            await ws.close(code=1011, reason="viewer unavailable")
            return
        await ws.accept(subprotocol=proto)

        async def client_to_viser(tg):
            try:
                while True:
                    msg = await ws.receive()
                    if msg["type"] == "websocket.disconnect":
                        return
                    data = msg.get("bytes")
                    if data is not None and forward_allowed(data):
                        await upstream.send(data)
            except (WebSocketDisconnect, websockets.exceptions.ConnectionClosed):
                pass
            finally:
                tg.cancel_scope.cancel()

        async def viser_to_client(tg):
            try:
                async for data in upstream:
                    if isinstance(data, bytes):
                        await ws.send_bytes(data)
                    else:
                        await ws.send_text(data)
            except (WebSocketDisconnect, RuntimeError, websockets.exceptions.ConnectionClosed):
                pass
            finally:
                tg.cancel_scope.cancel()

        try:
            async with anyio.create_task_group() as tg:
                tg.start_soon(client_to_viser, tg)
                tg.start_soon(viser_to_client, tg)
        finally:
            with anyio.CancelScope(shield=True):
                await upstream.close()
                try:
                    await ws.close()
                except (RuntimeError, WebSocketDisconnect):  # the browser closed it already
                    pass

    return router
