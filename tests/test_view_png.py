"""GET /api/sessions/{sid}/view.png without a browser: the errors, and the PNG encoding of a render."""

from __future__ import annotations

import io

import imageio.v3 as iio
import numpy as np
import pytest
from fastapi.testclient import TestClient

from app.api import create_app
from app.api.routes_view import png_bytes
from app.api.settings import Settings


@pytest.fixture(scope="module")
def client():
    with TestClient(create_app(Settings(viewer=False))) as c:
        yield c


def test_png_bytes_puts_transparency_on_white():
    rgba = np.zeros((4, 6, 4), dtype=np.uint8)
    rgba[..., 0] = 200
    rgba[:2, :, 3] = 255  # top half opaque red-ish, bottom half transparent
    back = iio.imread(io.BytesIO(png_bytes(rgba)), extension=".png")
    assert back.shape == (4, 6, 3)
    assert back[0, 0].tolist() == [200, 0, 0]
    assert back[3, 0].tolist() == [255, 255, 255]
    with pytest.raises(ValueError, match="expected an"):
        png_bytes(np.zeros((4, 4)))


def test_view_png_errors(client):
    assert client.get("/api/sessions/nope/view.png").status_code == 404
    s = client.post("/api/sessions", json={"robot": "pendulum"}).json()
    assert client.get(f"/api/sessions/{s['session']}/view.png?token=wrong").status_code == 403
    r = client.get(f"/api/sessions/{s['session']}/view.png?token={s['token']}")
    assert r.status_code == 409 and "no 3D view" in r.json()["detail"]
    assert client.get(f"/api/sessions/{s['session']}/view.png?token={s['token']}&width=10").status_code == 422
