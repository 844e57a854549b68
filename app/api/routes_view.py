"""``GET /api/sessions/{sid}/view.png``: the session's 3D view as a PNG, for slides and handouts.

The viewer is viser's client page on its own origin (the lab page cannot read its canvas), so the
server asks that session's viser client to render a frame (viser's ``ClientHandle.get_render``) and
sends it back, composited on white. A download, not part of the JSON API (not in the OpenAPI schema).
"""

from __future__ import annotations

import io

import numpy as np
from fastapi import APIRouter, Header, HTTPException, Query, Request
from fastapi.responses import Response

router = APIRouter()

#: seconds to wait for the browser's frame (software WebGL on a busy machine is slow)
RENDER_TIMEOUT = 15.0


def png_bytes(rgba: np.ndarray) -> bytes:
    """An (H, W, 3|4) uint8 image as PNG bytes; transparent pixels become white (slides, print)."""
    import imageio.v3 as iio  # viser's own dependency (it decodes the renders with it)

    img = np.asarray(rgba)
    if img.ndim != 3 or img.shape[2] not in (3, 4):
        raise ValueError(f"expected an (H, W, 3|4) image, got shape {img.shape}")
    if img.shape[2] == 4:
        a = img[..., 3:4].astype(float) / 255.0
        img = (img[..., :3].astype(float) * a + 255.0 * (1.0 - a)).round().astype(np.uint8)
    buf = io.BytesIO()
    iio.imwrite(buf, img, extension=".png")
    return buf.getvalue()


@router.get("/api/sessions/{sid}/view.png", include_in_schema=False)
def view_png(
    sid: str,
    request: Request,
    width: int = Query(1600, ge=64, le=3840, description="px"),
    height: int = Query(900, ge=64, le=2160, description="px"),
    token: str | None = Query(None, max_length=100),
    x_session_token: str | None = Header(None, max_length=100),
) -> Response:
    """The 3D view of session ``sid`` as drawn now (robot, torque arcs, frames), ``width`` × ``height`` px."""
    session = request.app.state.sessions.get(sid)
    if session is None:
        raise HTTPException(404, f"unknown session '{sid}'")
    if not session.token_ok(token or x_session_token):
        raise HTTPException(403, "this session belongs to another tab (its token is missing or wrong)")
    client = getattr(session, "client", None)
    if client is None:
        raise HTTPException(409, "no 3D view is connected to this session (is the viewer open?)")
    try:
        frame = client.get_render(height, width, transport_format="png", timeout=RENDER_TIMEOUT)
    except TimeoutError:
        raise HTTPException(504, "the 3D view did not send a frame in time; try again") from None
    except Exception as exc:  # the viewer went away while rendering
        raise HTTPException(409, f"the 3D view could not render: {exc}") from None
    return Response(
        png_bytes(frame),
        media_type="image/png",
        headers={
            "Content-Disposition": 'attachment; filename="robodyn-3d-view.png"',
            "Cache-Control": "no-store",
        },
    )
