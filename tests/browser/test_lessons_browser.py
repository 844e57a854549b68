"""A lesson in a real browser (Playwright + Debian's chromium): open it, switch the language, answer an
exercise wrongly and then rightly, reload and find the progress kept, export and import it.

Screenshots go to test-artifacts/ (git-ignored)."""

from __future__ import annotations

import json
import re
import time
from pathlib import Path

import pytest
from playwright.sync_api import expect

pytestmark = pytest.mark.browser

ARTIFACTS = Path(__file__).resolve().parents[2] / "test-artifacts"

# The server (``python -m app serve --port P`` on a free 127.0.0.1 port), chromium and a context with the
# 3D viewer stubbed come from tests/browser/conftest.py: ``base_url``, ``browser``, ``context``.


LAB_STUB = (
    "<!doctype html><body style='margin:0;font:14px system-ui;color:#667'>lab stubbed in this test</body>"
)


def _stub_lab(context):
    """The lab pages in the lessons' iframes are the lab's own business (and tested there)."""
    context.route(
        re.compile(r"/lab/[\w.-]+\?"),
        lambda route: route.fulfill(status=200, content_type="text/html", body=LAB_STUB),
    )


def _wait_js(page, expr: str, timeout: float = 20000):
    """Poll a JS expression from Python (``page.wait_for_function`` evaluates its string with eval,
    which the pages' Content-Security-Policy forbids; ``page.evaluate`` goes through the debugger)."""
    deadline = time.monotonic() + timeout / 1000
    while not page.evaluate(expr):
        if time.monotonic() > deadline:
            raise AssertionError(f"timed out waiting for {expr}")
        page.wait_for_timeout(50)


def _ready(page):
    _wait_js(page, "window.__lessons && window.__lessons.ready === true")


def test_lesson_language_exercise_and_progress(base_url, context, tmp_path):
    from app.lessons import content, exercises

    ARTIFACTS.mkdir(exist_ok=True)
    server = base_url
    _stub_lab(context)
    page = context.new_page()
    page.set_viewport_size({"width": 1280, "height": 900})
    errors = []
    page.on("pageerror", lambda e: errors.append(str(e)))
    page.goto(f"{server}/lessons/dynamic-model?lang=de", wait_until="domcontentloaded")
    _ready(page)
    assert page.locator("h1#lesson-title").inner_text() == "Wozu das dynamische Modell?"
    assert page.locator(".lesson-body .katex").count() > 20, "KaTeX rendered the lecture's equations offline"
    page.screenshot(path=str(ARTIFACTS / "lessons-1-de.png"))

    # language switch: the page comes back in English, the choice is remembered
    page.click("[data-lang-button=en]")
    page.wait_for_url("**lang=en**")
    _ready(page)
    assert page.locator("h1#lesson-title").inner_text() == "What is the dynamic model for?"
    assert page.evaluate("localStorage.getItem('robodyn.lang')") == "en"

    # the exercise: numbers from this browser's seed, checked on the server
    seed = page.locator("#seed-value").inner_text()
    spec = content.get_lesson("dynamic-model").exercise("gravity-torque")
    ref = float(exercises.make_instance(spec, seed).fields[0].reference)  # N·m
    card = page.locator("#ex-gravity-torque")
    card.scroll_into_view_if_needed()
    card.locator("input[data-field=answer]").fill(f"{ref + 3:.4f}")
    card.locator("button.check").click()
    _wait_js(page, "document.querySelector('#ex-gravity-torque').dataset.state === 'wrong'")
    assert card.locator(".feedback").get_attribute("data-status") == "wrong"
    assert card.locator(".hints li").count() == 1
    assert card.locator(".solution").is_hidden()
    card.screenshot(path=str(ARTIFACTS / "lessons-2-wrong.png"))

    card.locator("input[data-field=answer]").fill(f"{ref * 1000:.1f}")  # right, in N·mm
    card.locator("select[data-unit=answer]").select_option("N·mm")
    card.locator("button.check").click()
    _wait_js(page, "document.querySelector('#ex-gravity-torque').dataset.state === 'solved'")
    assert card.locator(".feedback").get_attribute("data-status") == "correct"
    assert card.locator(".solution").is_visible() and card.locator(".solution .katex").count() > 0
    card.screenshot(path=str(ARTIFACTS / "lessons-3-right.png"))

    # reload: nothing lost
    page.reload()
    _ready(page)
    card = page.locator("#ex-gravity-torque")
    _wait_js(page, "document.querySelector('#ex-gravity-torque .feedback').dataset.status === 'correct'")
    assert card.get_attribute("data-state") == "solved"
    assert card.locator("select[data-unit=answer]").input_value() == "N·mm"
    assert page.locator("#seed-value").inner_text() == seed
    total = len(content.get_lesson("dynamic-model").exercises)
    assert page.locator("#progress-badge").text_content().startswith(f"1 of {total}")
    card.scroll_into_view_if_needed()
    page.screenshot(path=str(ARTIFACTS / "lessons-4-reloaded.png"))

    # export → wipe → import
    with page.expect_download() as dl:
        page.click("#progress-export")
    saved = tmp_path / "progress.json"
    dl.value.save_as(saved)
    data = json.loads(saved.read_text())
    assert data["seed"] == seed and data["records"][f"{seed}|dynamic-model/gravity-torque"]["solved"] is True
    page.evaluate("localStorage.removeItem('robodyn.lessons.v1')")
    page.reload()
    _ready(page)
    assert page.locator("#ex-gravity-torque").get_attribute("data-state") == "open"
    page.set_input_files("#progress-import", str(saved))
    _wait_js(page, "document.querySelector('#ex-gravity-torque')?.dataset.state === 'solved'")
    assert page.locator("#seed-value").inner_text() == seed

    # the lesson list shows it too
    page.goto(f"{server}/lessons")
    page.wait_for_selector(f"li[data-lesson=dynamic-model] .progress:text('1 of {total}')")
    page.screenshot(path=str(ARTIFACTS / "lessons-5-index.png"), full_page=True)
    assert not errors, errors


def test_newton_euler_solution_opens_the_stepper_where_the_answer_differs(base_url, context):
    from app.lessons import content, exercises

    _stub_lab(context)
    page = context.new_page()
    page.goto(f"{base_url}/lessons/two-link-example?lang=en", wait_until="domcontentloaded")
    _ready(page)
    seed = page.locator("#seed-value").inner_text()
    inst = exercises.make_instance(content.get_lesson("two-link-example").exercise("slide-vd1"), seed)
    right, _ = (f.reference for f in inst.fields)
    card = page.locator("#ex-slide-vd1")
    card.scroll_into_view_if_needed()
    boxes = card.locator("input[data-field='forward.vd.1']")
    for k in range(3):
        boxes.nth(k).fill(f"{right[k]:.6f}")
    for k in range(3):  # ¹v̇_C1 left wrong
        card.locator("input[data-field='forward.vd_c.1']").nth(k).fill("0")
    page.on("dialog", lambda d: d.accept())
    card.locator("button.check").click()
    _wait_js(page, "document.querySelector('#ex-slide-vd1').dataset.state === 'wrong'")
    card.locator("button.give-up").click()
    page.wait_for_selector("#ex-slide-vd1 a.stepper-link")
    href = card.locator("a.stepper-link").get_attribute("href")
    assert "mode=ne" in href and "step=forward.vd_c.1" in href
    assert card.locator(".field-row[data-key='forward.vd.1']").get_attribute("class").count("right") == 1
    card.screenshot(path=str(ARTIFACTS / "lessons-6-stepper-link.png"))


NOTATION = Path(__file__).resolve().parents[2] / "static" / "notation.json"


def test_3d_widgets_rotate_and_show_the_inertia_ellipsoid(base_url, context):
    """Lesson 3's cuboid and lesson 2's rotating frame are SVG 3-D views: drag / arrow keys / reset."""
    ARTIFACTS.mkdir(exist_ok=True)
    _stub_lab(context)
    page = context.new_page()
    page.set_viewport_size({"width": 1280, "height": 900})
    errors = []
    page.on("pageerror", lambda e: errors.append(str(e)))
    page.goto(f"{base_url}/lessons/inertia?lang=en", wait_until="domcontentloaded")
    _ready(page)
    cub = page.locator(".widget[data-widget=cuboid]")
    _wait_js(page, "document.querySelector('.widget[data-widget=cuboid] [data-vector=ellipsoid]') !== null")
    semi = json.loads(cub.locator("[data-vector=ellipsoid]").get_attribute("data-value"))
    assert semi == pytest.approx([1.9365, 1.2910, 0.6455], abs=1e-3)  # √(5/12)·(h, l, w)
    svg = cub.locator("svg.view3d")
    before = svg.inner_html()
    svg.focus()
    page.keyboard.press("ArrowLeft")
    assert svg.inner_html() != before, "arrow key rotates the view"
    cub.locator("button.reset-view").click()
    assert svg.inner_html() == before, "reset view restores it"
    n_lines = svg.locator("line").count()
    cub.locator("input[data-param=ell]").uncheck()
    assert svg.locator("line").count() < n_lines - 100, "the ellipsoid's three principal ellipses are gone"
    # the Steiner block fits its column (it used to be cut off)
    widths = page.evaluate(
        "[...document.querySelectorAll('.widget[data-widget=cuboid] .matrix-block .katex-display')]"
        ".map(k => k.scrollWidth - k.clientWidth)"
    )
    assert widths and max(widths) <= 1, widths
    cub.screenshot(path=str(ARTIFACTS / "lessons-cuboid-3d.png"))

    page.goto(f"{base_url}/lessons/acceleration?lang=de", wait_until="domcontentloaded")
    _ready(page)
    rf = page.locator(".widget[data-widget=rotating-frame]")
    svg = rf.locator("svg.view3d")
    svg.wait_for()
    rf.locator("button.btn").click()  # pause, so the drawing only changes by rotating
    before = svg.inner_html()
    box = svg.bounding_box()
    page.mouse.move(box["x"] + 200, box["y"] + 200)
    page.mouse.down()
    page.mouse.move(box["x"] + 320, box["y"] + 230, steps=4)
    page.mouse.up()
    assert svg.inner_html() != before, "dragging rotates the view"
    assert rf.locator("th").count() == 7 and "Coriolis" in rf.locator(".legend").inner_text()
    rf.screenshot(path=str(ARTIFACTS / "lessons-rotating-frame-3d.png"))
    # German decimal commas (static/js/format.js with lang "de") and the parts' colours from the notation
    assert rf.locator("input[data-param=omega] + output").inner_text() == "1,5 rad/s"
    parts = {p["key"]: p["colour"] for p in json.loads(NOTATION.read_text(encoding="utf-8"))["parts"]}
    swatch = rf.locator("[data-legend=cor] .swatch").evaluate(
        "e => getComputedStyle(e).getPropertyValue('--part').trim()"
    )
    assert swatch == parts["coriolis"], swatch
    assert not errors, errors


def test_symbolic_answer_with_live_preview(base_url, context):
    """A formula answer: the preview renders what the server's parser reads (KaTeX) and names what it
    cannot read; a wrong formula gets per-term feedback, the right one (typed in Unicode) is solved."""
    from app.lessons import content, exercises

    ARTIFACTS.mkdir(exist_ok=True)
    _stub_lab(context)
    page = context.new_page()
    page.set_viewport_size({"width": 1280, "height": 900})
    errors = []
    page.on("pageerror", lambda e: errors.append(str(e)))
    page.goto(f"{base_url}/lessons/lagrange?lang=en", wait_until="domcontentloaded")
    ready = page.locator("#exercise-list[aria-busy=false] #ex-gravity-formula")
    expect(ready).to_be_visible(timeout=20000)  # locator waits: the page's CSP forbids eval
    seed = page.locator("#seed-value").inner_text()
    inst = exercises.make_instance(content.get_lesson("lagrange").exercise("gravity-formula"), seed)
    k = inst.vars["k"].value
    right = {1: "g (m1 a1/2 + m2 a1) cos θ₁ + m2 g a2/2 cos(θ₁+θ₂)", 2: "½·m2 g a2 c12"}[k].replace(
        "½·", "1/2 "
    )
    card = page.locator("#ex-gravity-formula")
    card.scroll_into_view_if_needed()
    assert card.get_attribute("data-kind") == "symbolic"
    box = card.locator("input.sym-input[data-field=answer]")
    preview = card.locator(".sym-preview[data-field=answer]")

    box.fill("9^9^9")
    expect(preview).to_have_attribute("data-state", "error")
    assert "Exponents" in preview.locator(".sym-error").inner_text()

    box.fill("m2 g a2 sin(θ1+θ2)/2")  # g_k as e_pot: sin instead of cos
    expect(preview).to_have_attribute("data-state", "ok")
    assert preview.locator(".katex").count() == 1
    assert "θ" in preview.locator(".sym-tex").inner_text()
    card.locator("button.check").click()
    expect(card).to_have_attribute("data-state", "wrong")
    feedback = card.locator(".feedback").inner_text()
    assert "sin" in feedback or "e_pot" in feedback or "lacks" in feedback, feedback
    assert card.locator(".feedback .katex").count() >= 1 or "e_pot" in feedback
    card.screenshot(path=str(ARTIFACTS / "lessons-symbolic-wrong.png"))

    box.fill(right)
    expect(preview).to_have_attribute("data-state", "ok")
    card.locator("button.check").click()
    expect(card).to_have_attribute("data-state", "solved")
    assert card.locator(".solution .katex").count() > 0, "the reference formula is shown with the solution"
    card.locator(".sym-help summary").click()
    assert "θ̇1" in card.locator(".sym-help").inner_text()
    card.screenshot(path=str(ARTIFACTS / "lessons-symbolic-right.png"))

    page.reload()  # the answer and its preview come back
    expect(ready).to_be_visible(timeout=20000)
    expect(preview).to_have_attribute("data-state", "ok")
    assert page.locator("#ex-gravity-formula").get_attribute("data-state") == "solved"
    assert not errors, errors
