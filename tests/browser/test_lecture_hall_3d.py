"""The 3D view in a lecture hall (issue 11): the robot framed in its pane, the pane's controls, viser's
chrome hidden, every torque part its own visible arc.

What "the robot fills the pane" measures here: a screenshot of the viewer iframe (the lab's own
toolbar and legend hidden for it, the torque arcs switched off with ``parts=``) as rendered by viser
on its plain white background; a row counts as drawn when at least 3 of its pixels differ from the
background by more than 24 in some channel. The drawn rows must span ≥ 50 % of the pane's height, in
the default view as framed on load, for every built-in robot at 1920×1080 (German) and 1366×768
(English). Software WebGL (SwiftShader) draws slowly, so each case waits until the viewer reported its
camera and then until two screenshots 0.8 s apart agree.
"""

from __future__ import annotations

import io
import time
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from .helpers import open_lab, settled

pytestmark = pytest.mark.browser

ROBOTS = sorted(p.name for p in (Path(__file__).resolve().parents[2] / "robots").iterdir() if p.is_dir())
SIZES = {"1920x1080": ((1920, 1080), "de"), "1366x768": ((1366, 768), "en")}
HIDE_OWN = ".view3d-bar, .view3d-legend { visibility: hidden !important; }"


def _view(page, sid: str) -> tuple[int, dict]:
    return page.evaluate(
        """async (sid) => {
             const tok = document.querySelector('#viewer').src.split('/').filter(Boolean).pop();
             const r = await fetch(`/api/sessions/${sid}/view?token=${encodeURIComponent(tok)}`);
             return [r.status, await r.json()]; }""",
        sid,
    )


def wait_camera(page, sid: str, timeout: float = 40.0) -> dict:
    """The /view answer once the viewer is connected, has reported its camera and draws scales."""
    deadline = time.monotonic() + timeout
    while True:
        status, view = _view(page, sid)
        if status == 200 and view.get("client") and view.get("scales"):
            return view
        if time.monotonic() > deadline:
            raise AssertionError(f"the viewer never reported its camera: {status} {view}")
        page.wait_for_timeout(250)


def pane_pixels(page) -> np.ndarray:
    """The viewer iframe's pixels (H, W, 3) as on screen, 3 px in from its edges."""
    box = page.locator("#viewer").bounding_box()
    png = page.screenshot(clip=box, timeout=60_000, animations="disabled")
    img = np.asarray(Image.open(io.BytesIO(png)).convert("RGB"), dtype=np.int16)
    return img[3:-3, 3:-3]  # without the pane's border and rounded corners


def drawn_rows(img: np.ndarray) -> np.ndarray:
    """Rows with at least 3 pixels that differ from the background (the image's corner) by > 24."""
    bg = img[2, 2]
    diff = np.abs(img - bg).max(axis=2) > 24
    return np.flatnonzero(diff.sum(axis=1) >= 3)


def settled_frame(page, timeout: float = 30.0):
    """(image, drawn rows, their span / height) once two screenshots 0.8 s apart agree (software WebGL
    draws the meshes and the camera's move over several slow frames)."""
    deadline = time.monotonic() + timeout
    last = None
    while True:
        page.wait_for_timeout(800)
        img = pane_pixels(page)
        rows = drawn_rows(img)
        span = (rows.max() - rows.min() + 1) / img.shape[0] if rows.size else 0.0
        if rows.size and last is not None and abs(span - last) < 0.01:
            return img, rows, span
        if time.monotonic() > deadline:
            return img, rows, span
        last = span


@pytest.mark.parametrize("size", list(SIZES))
@pytest.mark.parametrize("robot_id", ROBOTS)
def test_the_robot_fills_half_the_pane_height_in_its_default_view(viewer_context, shot, robot_id, size):
    (w, h), lang = SIZES[size]
    page = viewer_context.new_page()
    page.set_viewport_size({"width": w, "height": h})
    open_lab(page, f"/lab/{robot_id}?lang={lang}&parts=")
    sid = settled(page)["session"]
    view = wait_camera(page, sid)
    assert view["preset"] == "iso"
    page.add_style_tag(content=HIDE_OWN)
    img, rows, span = settled_frame(page)
    assert rows.size, f"{robot_id}: nothing drawn"
    path = shot(page, f"{robot_id}-{size}")
    assert span >= 0.5, f"{robot_id} at {size}: the robot spans {span:.0%} of the pane's height ({path})"
    # and it is not cut off: the pane's top and bottom rows are background
    assert rows.min() > 0 and rows.max() < img.shape[0] - 1, f"{robot_id} at {size}: cut off ({path})"
    page.close()


def test_chrome_hidden_controls_and_every_part_visible(viewer_context, api, shot):
    """Panda with q̇, q̈ ≠ 0, friction and a tool load: the scene draws each part as its own arc (per-part
    scales, GET /scene); viser's "Connected", notifications and control panel are not displayed; the
    legend lists the parts with their scales; the presets and the scale switch reach the URL."""
    page = viewer_context.new_page()
    page.set_viewport_size({"width": 1366, "height": 768})
    n = 7
    parts = "total,inertial,coriolis,gravity,friction,tool"
    open_lab(
        page,
        f"/lab/panda?lang=de&qd={','.join(['0.5'] * n)}&qdd={','.join(['1'] * n)}&fr=1"
        f"&fN=5,0,-10&nN=0,0.5,0&parts={parts}",
    )
    sid = settled(page)["session"]
    wait_camera(page, sid)
    status, scene = api("GET", f"/api/sessions/{sid}/scene")
    assert status == 200 and scene["connected"]
    head = scene["parts"]["total"][0]
    for part in parts.split(","):
        rows = scene["parts"][part]
        assert all(r["visible"] for r in rows), part
        assert max(abs(r["angle"]) for r in rows) >= np.radians(96) - 1e-9, part
        for r in rows:
            if abs(r["value"]) > 1e-3 * r["scale"]:
                assert r["drawn_length"] >= 0.05 * head["radius"], (part, r["joint"])
    # viser's chrome: in the DOM, but not displayed
    frame = next(f for f in page.frames if "/viser/" in f.url)
    hidden = frame.evaluate(
        """() => [...document.querySelectorAll('.mantine-Notifications-root, [data-floating-window]')]
                 .map((e) => getComputedStyle(e).display)"""
    )
    assert hidden and set(hidden) == {"none"}
    assert "Connected" not in frame.evaluate("() => document.body.innerText")
    # the legend: one row per part drawn, each with its scale (German number format)
    legend = page.locator(".view3d-legend .view3d-row")
    page.wait_for_function(
        "() => document.querySelectorAll('.view3d-legend .view3d-scale:not(:empty)').length >= 6"
    )
    assert legend.count() == 6
    assert "90° ≙" in legend.nth(4).inner_text() and "N·m" in legend.nth(4).inner_text()
    shot(page, "busy-panda")
    # presets and scale: the URL carries them, the server's view follows
    page.locator('[data-view3d="top"]').click()
    page.wait_for_function("() => new URLSearchParams(location.search).get('cam') === 'top'")
    page.locator('[data-view3d="scale"]').click()
    page.wait_for_function("() => new URLSearchParams(location.search).get('scale') === 'common'")
    deadline = time.monotonic() + 10
    while (view := _view(page, sid)[1])["scale"] != "common" or view["preset"] != "top":
        assert time.monotonic() < deadline, view
        page.wait_for_timeout(200)
    page.wait_for_function("() => document.querySelector('.view3d-scalebar') !== null")
    page.wait_for_timeout(2000)
    shot(page, "busy-panda-top-common")
    page.close()


def test_a_link_with_a_camera_reproduces_the_view(page, api):
    """cam=… and scale=… of a link reach the session's view (kept for the viewer's connect) and stay in
    the URL the lab writes; a bad cam is ignored (the default view)."""
    open_lab(page, "/lab/ur5?lang=en&cam=1.5,-2,1.2,0,0,0.4,0,0,1&scale=common")
    sid = settled(page)["session"]
    deadline = time.monotonic() + 10
    while (view := _view(page, sid)[1])["camera"] is None:
        assert time.monotonic() < deadline, view
        page.wait_for_timeout(100)
    assert view["camera"] == {"position": [1.5, -2.0, 1.2], "look_at": [0.0, 0.0, 0.4], "up": [0.0, 0.0, 1.0]}
    assert view["scale"] == "common"
    page.wait_for_function(
        "() => new URLSearchParams(location.search).get('cam') === '1.5,-2,1.2,0,0,0.4,0,0,1'"
        " && new URLSearchParams(location.search).get('scale') === 'common'"
    )
    page.locator('[data-view3d="side"]').click()
    page.wait_for_function("() => new URLSearchParams(location.search).get('cam') === 'side'")
    open_lab(page, "/lab/ur5?lang=en&cam=sideways")
    sid = settled(page)["session"]
    page.wait_for_timeout(300)
    assert _view(page, sid)[1]["preset"] == "iso"
    assert page.js_errors == []
