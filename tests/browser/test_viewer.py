"""The lab with the real 3D viewer in its iframe: the session's scene follows the page."""

from __future__ import annotations

import time

import pytest

from .helpers import numbers, open_lab, settled

pytestmark = pytest.mark.browser


def wait_scene(api, sid: str, check, timeout: float = 20.0) -> dict:
    deadline = time.monotonic() + timeout
    while True:
        status, scene = api("GET", f"/api/sessions/{sid}/scene")
        if status == 200 and check(scene):
            return scene
        if time.monotonic() > deadline:
            raise AssertionError(f"scene never matched: {status} {str(scene)[:500]}")
        time.sleep(0.1)


def test_viewer_follows_the_page(viewer_context, api, shot):
    page = viewer_context.new_page()
    page.set_viewport_size({"width": 1280, "height": 720})  # software WebGL: fewer pixels, faster
    open_lab(page, "/lab/lecture-2link?q=0.4,0.9&parts=total,gravity")
    hook = settled(page)
    sid = hook["session"]
    assert f"/viser/s/{sid}/" in page.locator("#viewer").get_attribute("src")
    scene = wait_scene(api, sid, lambda s: s.get("connected"))
    # the overlay shows the numbers the page shows, for the parts ticked in the page
    shown = numbers(page)
    scene = wait_scene(
        api,
        sid,
        lambda s: (
            s["parts"]["total"][0]["value"] is not None
            and abs(s["parts"]["total"][0]["value"] - shown["total"][0][0]) < 1e-9
        ),
    )
    assert [r["visible"] for r in (scene["parts"]["total"][0], scene["parts"]["gravity"][0])] == [True, True]
    assert scene["parts"]["inertial"][0]["visible"] is False
    page.wait_for_timeout(600)  # let viser draw the meshes before the screenshot
    shot(page, "viewer")
