"""The in-process viser server and the websocket proxy that puts it on the app's own origin.

viser listens on 127.0.0.1 on a free port only; browsers reach it through ``/viser/s/{session}``:
the proxy checks the Origin header, passes the ``viser-v<version>`` subprotocol through, and drops
the client's share-URL requests (they would open a public tunnel). The session id travels in the
websocket path, and on connect the viser client is attached to that session's scene.

The client page is viser's own, with :data:`CHROME_CSS` added: the lab has its own controls, so viser's
chrome (its control panel with "Connected", "Dev Settings" and the socket URL, and its notifications
such as "Software WebGL rendering detected") is hidden; it is English only and shows the session id.

``/api/sessions/{sid}/view`` (GET, POST) reads and sets the view: the camera (a preset that frames the
robot, or an explicit one) and the arcs' scale mode (docs/LAB_PROTOCOL.md, "The 3D view").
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
from fastapi import APIRouter, HTTPException, Request, WebSocket, WebSocketDisconnect
from fastapi.responses import HTMLResponse, JSONResponse
from pydantic import BaseModel, ConfigDict

from app.notation import PART_ORDER
from app.viewer import camera as cam
from app.viewer.scales import SCALE_MODES, scale_rows

from .sessions import SessionManager

log = logging.getLogger("robodyn.viewer")

#: added to viser's client page: its chrome out of sight (the lab page has its own controls and status)
CHROME_CSS = """<style id="robodyn-viewer">
.mantine-Notifications-root, [data-floating-window], [data-testid="floating-panel"] {
  display: none !important;
}
html, body { background: #ffffff; }
</style>"""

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
            page = (files("viser") / "client" / "build" / "index.html").read_text()
            self._index_html = page.replace("</head>", CHROME_CSS + "</head>", 1)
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
        client.camera.on_update(lambda camera: self._camera_moved(session, client))
        # building meshes takes a moment; keep viser's event loop free
        threading.Thread(target=session.attach, args=(client,), daemon=True).start()

    def _camera_moved(self, session, client) -> None:
        """The pane changed its aspect ratio (e.g. presentation mode): frame the preset again."""
        view = session.view
        aspect, shown = float(client.camera.aspect), view.get("aspect")
        if session.client is not client or not isinstance(view.get("camera") or "iso", str):
            return
        if not shown:  # the pane's aspect when the viewer connected (framed with it)
            view["aspect"] = aspect
            return
        if abs(aspect - shown) > 0.03 * shown:
            threading.Thread(target=frame_view, args=(session,), daemon=True).start()

    def _on_disconnect(self, client) -> None:
        sid = getattr(client, "_robodyn_session", None)
        session = self.sessions.get(sid) if sid else None
        if session is not None:
            session.detach(client)


def frame_view(session) -> dict | None:
    """Point the session's viewer camera as ``session.view["camera"]`` says (a preset framed on the
    robot as drawn now, or an explicit view); returns the client's camera, None without a viewer."""
    with session.lock:
        client, scene = session.client, session.scene
        if client is None or scene is None:
            return None
        points = scene.extent_points()
    cam.apply_view(client, session.robot, session.view["camera"], points)
    session.view["aspect"] = float(client.camera.aspect)
    return cam.client_view(client)


class ViewRequest(BaseModel):
    """``camera``: a preset (iso, front, side, top), "fit" (the current preset framed again) or
    {position, look_at, up} (root frame, m); ``scale``: "part" or "common"."""

    model_config = ConfigDict(extra="forbid")
    camera: str | dict[str, list[float]] | None = None
    scale: str | None = None


def view_info(session) -> dict:
    """The view of a session: camera as set and as the client reports it, scale mode and scales."""
    spec = session.view["camera"]
    client = session.client
    out = {
        "preset": spec if isinstance(spec, str) or spec is None else None,
        "camera": spec if isinstance(spec, dict) else None,
        "scale": session.view["scale"],
        "presets": list(cam.PRESETS),
        "client": None,
        "scales": None,
        "drawn": None,
    }
    if out["preset"] is None and out["camera"] is None:
        out["preset"] = cam.DEFAULT_PRESET
    if client is not None:
        try:
            out["client"] = cam.client_view(client)
        except Exception:  # the client has not reported its camera yet
            out["client"] = None
    scene = session.scene
    if scene is not None and scene._arcs is not None:
        arcs = scene._arcs[1]
        out["scales"] = scale_rows(arcs)
        out["drawn"] = [p for k, p in enumerate(PART_ORDER) if arcs.visible[k]]  # the arcs shown now
    return out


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

    # the session's token is a path segment: viser's client opens its websocket at its page's path
    # (without the query), so /viser/s/{sid}/{token}/ → WS /viser/s/{sid}/{token}; ?token= also works
    @router.get("/viser/s/{sid}/", response_class=HTMLResponse)
    @router.get("/viser/s/{sid}/{token}/", response_class=HTMLResponse)
    def viewer_page(sid: str, request: Request, token: str | None = None):
        if host.server is None:
            return JSONResponse({"detail": "the 3D viewer is switched off on this server"}, 503)
        session = host.sessions.get(sid)
        if session is None:
            return JSONResponse({"detail": f"unknown session '{sid}'"}, 404)
        if not session.token_ok(token or request.query_params.get("token")):
            return JSONResponse(
                {"detail": "this session's viewer needs its token (the session's viewer URL)"}, 403
            )
        return HTMLResponse(host.index_html())

    def session_or_404(sid: str, request: Request):
        """The session, if the request carries its token (?token=, as the session's viewer URL)."""
        s = host.sessions.get(sid)
        if s is None:
            raise HTTPException(404, f"unknown session '{sid}'")
        if not s.token_ok(request.query_params.get("token")):
            raise HTTPException(403, "this session's view needs its token (the session's viewer URL)")
        return s

    @router.get("/api/sessions/{sid}/view")
    def get_view(sid: str, request: Request):
        return view_info(session_or_404(sid, request))

    @router.post("/api/sessions/{sid}/view")
    def set_view(sid: str, body: ViewRequest, request: Request):
        s = session_or_404(sid, request)
        if body.scale is not None and body.scale not in SCALE_MODES:
            raise HTTPException(422, f"scale must be one of {list(SCALE_MODES)}, not {body.scale!r}")
        spec = s.view["camera"]
        if body.camera is not None:
            try:
                parsed = cam.parse_view(body.camera)
            except ValueError as exc:
                raise HTTPException(422, str(exc)) from None
            if body.camera == "fit":
                parsed = spec if isinstance(spec, str) else cam.DEFAULT_PRESET
            spec = parsed if isinstance(parsed, str) else {k: v.tolist() for k, v in parsed.items()}
        s.view["camera"] = spec
        if body.scale is not None and body.scale != s.view["scale"]:
            s.view["scale"] = body.scale
            with s.lock:
                if s.scene is not None and s.client is not None:
                    with s.client.atomic():
                        s.scene.set_scale_mode(body.scale)
                    s.client.flush()
        if body.camera is not None:
            try:
                frame_view(s)
            except Exception:  # the viewer went away meanwhile; the setting stays for its next connect
                log.debug("camera update failed", exc_info=True)
        return view_info(s)

    @router.websocket("/viser/s/{sid}")
    @router.websocket("/viser/s/{sid}/{token}")
    async def viewer_socket(ws: WebSocket, sid: str, token: str | None = None):
        session = host.sessions.get(sid) if host.server is not None else None
        if session is None:
            await ws.close(code=4404, reason="unknown session")
            return
        if not origin_allowed(ws.headers, allowed_origins):
            await ws.close(code=4403, reason="origin not allowed")
            return
        if not session.token_ok(token or ws.query_params.get("token")):
            await ws.close(code=4403, reason="this session's viewer needs its token")
            return
        if session.viewers > 0:  # no takeover: the owner's viewer keeps its updates
            await ws.close(code=4409, reason="this session's viewer is already open")
            return
        session.viewers += 1
        try:
            await _relay(ws, sid, session)
        finally:
            session.viewers -= 1

    async def _relay(ws: WebSocket, sid: str, session) -> None:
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
