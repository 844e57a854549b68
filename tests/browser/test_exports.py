"""What a lecturer takes out of the lab: the 3D view as PNG, the plots as PNG/SVG with their data as
CSV, the bar chart and the numbers; and a print stylesheet that hides the controls (lab, lessons)."""

from __future__ import annotations

import csv
import io
from pathlib import Path

import imageio.v3 as iio
import pytest

from .helpers import open_lab, settled

pytestmark = pytest.mark.browser


def saved(page, selector: str, timeout: float = 30_000) -> tuple[str, bytes]:
    with page.expect_download(timeout=timeout) as dl:
        page.click(selector)
    d = dl.value
    return d.suggested_filename, Path(d.path()).read_bytes()


def test_sim_plots_export_png_svg_csv(page):
    open_lab(page, "/lab/pendulum?mode=sim&q=0&qd=0&fr=0&lang=de")
    page.wait_for_selector("#mode-sim[data-sim-ready]:not([data-sim-pending])", timeout=20_000)
    page.click('[data-sim-action="play"]')
    page.wait_for_function(
        "() => Number(document.querySelector('[data-sim=\"t\"]').dataset.value) >= 1",
        polling=100,
        timeout=20_000,
    )
    page.click('[data-sim-action="pause"]')
    plot = page.locator(".card-q")
    name, data = saved(page, '.card-q [data-plot-export="csv"]')
    assert name == "sim-angles.csv"
    rows = list(csv.reader(io.StringIO(data.decode("utf-8"))))
    assert rows[0][0] == "t [s]" and len(rows[0]) == 2, rows[0]
    assert len(rows) > 10
    ts = [float(r[0]) for r in rows[1:]]
    assert ts == sorted(ts) and ts[-1] >= 1.0
    assert all(r[1] for r in rows[1:]), "every sample has the angle"
    name, data = saved(page, '.card-q [data-plot-export="png"]')
    assert name == "sim-angles.png" and data[:8] == b"\x89PNG\r\n\x1a\n" and len(data) > 2000
    name, data = saved(page, '.card-energy [data-plot-export="svg"]')
    text = data.decode("utf-8")
    assert name == "sim-energies.svg" and text.startswith("<svg") and text.count("<polyline") >= 2
    assert plot.is_visible()
    assert not page.js_errors


def test_bars_and_numbers_export(page):
    open_lab(page, "/lab/lecture-2link?q=0.3,0.5&lang=en")
    settled(page)
    name, data = saved(page, '[data-export-view="csv"]')
    rows = list(csv.reader(io.StringIO(data.decode("utf-8"))))
    assert name == "lecture-2link-torques.csv" and rows[0][0] == "joint" and len(rows) == 3
    shown = page.eval_on_selector(
        '#tau-table td[data-part="gravity"][data-joint="1"]', "td => Number(td.dataset.value)"
    )
    col = next(i for i, h in enumerate(rows[0]) if h.startswith("gravity"))
    assert float(rows[2][col]) == shown, "the CSV has the full-precision value"
    name, data = saved(page, '[data-export-view="bars-svg"]')
    assert name.endswith(".svg") and b"<rect" in data and b'class="bar"' in data
    name, data = saved(page, '[data-export-view="bars-png"]')
    assert data[:4] == b"\x89PNG"
    assert not page.js_errors


def test_print_hides_the_controls(page):
    open_lab(page, "/lab/lecture-2link?lang=de")
    settled(page)
    page.emulate_media(media="print")
    for sel in (
        "aside.panel",
        "#mode-tabs",
        "#present-btn",
        "#copy-link",
        ".lang-switch",
        "[data-export-view]",
    ):
        assert page.locator(sel).first.is_hidden(), sel
    assert page.locator("#tau-table").is_visible()
    assert page.locator(".viewer-wrap").is_visible()
    assert page.evaluate("() => getComputedStyle(document.body).overflow") == "visible"
    page.emulate_media(media="screen")
    assert page.locator("aside.panel").is_visible()

    page.goto("/lessons/neighbouring-links?lang=de")
    page.wait_for_selector("svg.plane", timeout=20_000)
    page.emulate_media(media="print")
    assert page.locator(".lang-switch").is_hidden()
    assert page.locator("input[type=range]").first.is_hidden()
    assert page.locator("#lesson-body").is_visible()
    assert page.locator("svg.plane").is_visible()


def test_3d_view_as_png(viewer_context):
    """The real viser client renders the frame (software WebGL in headless chromium: slow)."""
    page = viewer_context.new_page()
    open_lab(page, "/lab/lecture-2link?lang=de")
    page.wait_for_function(
        "() => document.querySelector('#viewer-placeholder').classList.contains('gone')", timeout=60_000
    )
    page.wait_for_timeout(3000)
    try:
        name, data = saved(page, '[data-export-view="3d"]', timeout=90_000)
    except Exception:
        pytest.fail(f"no PNG: {page.locator('[data-export-view-status]').inner_text()}")
    assert name == "lecture-2link-3d.png" and data[:8] == b"\x89PNG\r\n\x1a\n"
    (Path(__file__).resolve().parents[2] / "test-artifacts" / "export-3d.png").write_bytes(data)
    img = iio.imread(io.BytesIO(data), extension=".png")
    pane = page.locator(".viewer-wrap").bounding_box()
    assert abs(img.shape[1] - pane["width"]) <= 1 and abs(img.shape[0] - pane["height"]) <= 1
    assert (img[..., :3].sum(axis=2) < 600).mean() > 0.002, "the robot is drawn (not a blank frame)"


def test_compare_plot_exports(page):
    page.goto("/compare?lang=en")
    page.wait_for_selector(".cmp-chart[data-draws]:not([data-draws='0'])", timeout=30_000)
    name, data = saved(page, '[data-plot-export="csv"]')
    rows = list(csv.reader(io.StringIO(data.decode("utf-8"))))
    assert name == "opcounts.csv" and len(rows) > 5 and len(rows[0]) >= 3
    name, data = saved(page, '[data-plot-export="svg"]')
    assert data.startswith(b"<svg") and b"<polyline" in data
    assert not page.js_errors
