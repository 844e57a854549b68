"""The offline HTML export: the file opens from file:// in chromium with the network off (offline
context, every non-file request aborted), shows meshcat's canvas, and playing its animation moves the
robot's nodes (their world matrices, read from meshcat's scene tree). Exported from Python and from
the lab's button."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import app.scripting as rd

from .helpers import open_lab

pytestmark = pytest.mark.browser

# the world matrices of pinocchio's visual nodes (meshcat path /meshcat/pinocchio/visuals/<name>)
READ_NODES = """() => {
  const n = viewer.scene_tree.find(['meshcat', 'pinocchio', 'visuals']);
  const out = {};
  for (const [name, child] of Object.entries(n.children)) {
    child.object.updateMatrixWorld(true);
    out[name] = Array.from(child.object.matrixWorld.elements);
  }
  return {nodes: out, clips: viewer.animator.actions.length, duration: viewer.animator.duration};
}"""


def _offline(browser):
    ctx = browser.new_context(offline=True, viewport={"width": 900, "height": 600})
    requested: list[str] = []

    def route(r):
        if r.request.url.startswith("file:"):
            r.continue_()
        else:
            requested.append(r.request.url)
            r.abort()

    ctx.route("**/*", route)
    return ctx, requested


def _plays_and_moves(browser, path: Path, shot_path: Path | None = None) -> float:
    """Open ``path`` offline, play the animation; the largest change of a robot node's matrix."""
    ctx, requested = _offline(browser)
    try:
        page = ctx.new_page()
        errors: list[str] = []
        page.on("pageerror", lambda e: errors.append(str(e)))
        page.goto(path.resolve().as_uri())
        page.wait_for_function("() => window.viewer && document.querySelector('canvas')", timeout=60_000)
        box = page.locator("canvas").first.bounding_box()
        assert box and box["width"] > 300 and box["height"] > 200
        before = page.evaluate(READ_NODES)
        assert before["nodes"] and before["clips"] > 0, before
        page.evaluate("() => viewer.animator.play()")
        page.wait_for_function("() => viewer.animator.mixer.time > 0.4", timeout=20_000, polling=50)
        after = page.evaluate(READ_NODES)
        if shot_path is not None:
            page.screenshot(path=str(shot_path))
        assert errors == [] and requested == [], (errors, requested)
        return max(
            float(np.abs(np.array(before["nodes"][k]) - np.array(after["nodes"][k])).max())
            for k in before["nodes"]
        )
    finally:
        ctx.close()


def test_an_exported_run_plays_offline(browser, tmp_path):
    arm = rd.load_robot("planar-3r")
    run = rd.simulate(arm, [0.6, -0.3, 0.2], [0.0, 0.0, 0.0], 1.5, dt=2e-3, every=10)
    html = rd.export_html(arm, tmp_path / "run.html", trajectory=run)
    assert "<script src" not in html
    moved = _plays_and_moves(browser, tmp_path / "run.html", Path("test-artifacts") / "export-run.png")
    assert moved > 1e-2, moved


def test_the_labs_button_exports_a_run(page, browser, tmp_path):
    open_lab(page, "/lab/lecture-2link?q=0.8,-0.4")
    page.select_option("[data-export-kind]", "sim")
    with page.expect_download(timeout=60_000) as dl:
        page.click("[data-export-html]")
    file = tmp_path / dl.value.suggested_filename
    dl.value.save_as(file)
    assert file.name == "lecture-2link-sim.html"
    page.wait_for_function("() => /saved/.test(document.querySelector('[data-export-status]').textContent)")
    assert _plays_and_moves(browser, file) > 1e-2
