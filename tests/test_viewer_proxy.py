"""The viser proxy: one origin, origin check, subprotocol through, share-URL requests dropped."""

from __future__ import annotations

import time

import msgspec
import pytest
import viser
from fastapi.testclient import TestClient
from starlette.websockets import WebSocketDisconnect
from viser._messages import ShareUrlRequest, ViewerCameraMessage

from app.api import create_app
from app.api.settings import Settings
from app.api.viewer_host import forward_allowed


def test_forward_allowed():
    enc = msgspec.msgpack.encode
    assert forward_allowed(enc({"type": "ViewerCameraMessage", "position": [0, 0, 1]}))
    assert not forward_allowed(enc({"type": "ShareUrlRequest"}))
    assert not forward_allowed(enc({"type": "ShareUrlDisconnect"}))
    assert not forward_allowed(b"\xff\x00 not msgpack")
    assert not forward_allowed(enc([1, 2, 3]))


@pytest.fixture(scope="module")
def client():
    with TestClient(create_app(Settings(viewer=True))) as c:
        yield c


def test_viewer_page_and_socket_through_the_proxy(client):
    info = client.post("/api/sessions", json={"robot": "lecture-2link"}).json()
    sid, token = info["session"], info["token"]
    assert info["viewer"] == f"/viser/s/{sid}/{token}/"
    page = client.get(info["viewer"])
    assert page.status_code == 200 and "<html" in page.text.lower()
    assert client.get("/viser/s/nope/").status_code == 404
    proto = f"viser-v{viser.__version__}"
    with client.websocket_connect(f"/viser/s/{sid}/{token}", subprotocols=[proto]) as ws:
        assert ws.accepted_subprotocol == proto
        first = ws.receive_bytes()  # viser talks to us through the proxy (its own framing)
        assert len(first) > 0
        # viser counts a client as connected once it reports its camera: this must pass the proxy
        camera = ViewerCameraMessage(
            wxyz=(1.0, 0.0, 0.0, 0.0),
            position=(3.0, 0.0, 1.0),
            fov=1.0,
            near=0.01,
            far=100.0,
            image_height=480,
            image_width=640,
            look_at=(0.0, 0.0, 0.0),
            up_direction=(0.0, 0.0, 1.0),
        )
        ws.send_bytes(
            msgspec.msgpack.encode({"type": "ViewerCameraMessage", **camera.as_serializable_dict()})
        )
        for _ in range(100):
            if client.get(f"/api/sessions/{sid}/scene").json().get("connected"):
                break
            time.sleep(0.05)
        assert client.get(f"/api/sessions/{sid}/scene").json()["connected"] is True
        seen = []
        infra = client.app.state.viewer.server._websock_server
        infra.register_handler(ShareUrlRequest, lambda client_id, msg: seen.append(msg))
        infra.register_handler(ViewerCameraMessage, lambda client_id, msg: seen.append(msg))
        ws.send_bytes(msgspec.msgpack.encode({"type": "ShareUrlRequest"}))  # dropped: no public tunnel
        ws.send_bytes(
            msgspec.msgpack.encode({"type": "ViewerCameraMessage", **camera.as_serializable_dict()})
        )
        for _ in range(100):
            if seen:
                break
            time.sleep(0.02)
        assert [type(m).__name__ for m in seen] == ["ViewerCameraMessage"]


def test_foreign_origin_is_refused(client):
    info = client.post("/api/sessions", json={"robot": "lecture-2link"}).json()
    sid, token = info["session"], info["token"]
    for path in (f"/viser/s/{sid}/{token}", info["ws"]):
        with pytest.raises(WebSocketDisconnect) as err:
            with client.websocket_connect(path, headers={"origin": "http://evil.example"}) as ws:
                ws.receive_bytes()
        assert err.value.code == 4403


def test_unknown_session_socket_is_refused(client):
    with pytest.raises(WebSocketDisconnect) as err:
        with client.websocket_connect("/api/sessions/nope/ws") as ws:
            ws.receive_text()
    assert err.value.code == 4404


def test_viewer_takeover_is_impossible(client):
    """Finding 8: a session id alone does not open its viewer, and a second viewer is refused while the
    owner's is open (the owner's view keeps its updates)."""
    info = client.post("/api/sessions", json={"robot": "lecture-2link"}).json()
    sid, token = info["session"], info["token"]
    assert client.get(f"/viser/s/{sid}/").status_code == 403
    assert client.get(f"/viser/s/{sid}/?token=wrong").status_code == 403
    assert client.get(f"/viser/s/{sid}/wrong/").status_code == 403
    proto = f"viser-v{viser.__version__}"
    for bad in (f"/viser/s/{sid}", f"/viser/s/{sid}?token=wrong", f"/viser/s/{sid}/wrong"):
        with pytest.raises(WebSocketDisconnect) as err:
            with client.websocket_connect(bad, subprotocols=[proto]) as ws:
                ws.receive_bytes()
        assert err.value.code == 4403
    with client.websocket_connect(f"/viser/s/{sid}/{token}", subprotocols=[proto]) as ws:
        assert ws.receive_bytes()
        with pytest.raises(WebSocketDisconnect) as err:
            with client.websocket_connect(f"/viser/s/{sid}/{token}", subprotocols=[proto]) as ws2:
                ws2.receive_bytes()
        assert err.value.code == 4409
    s = client.app.state.sessions.get(sid)
    for _ in range(100):  # the owner's viewer closed: a new one may connect
        if s.viewers == 0:
            break
        time.sleep(0.02)
    assert s.viewers == 0
