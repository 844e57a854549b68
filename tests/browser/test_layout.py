"""Layout at a laptop's 1366×768 (issue 11's faults), each checked by geometry: boxes inside their
containers, no word broken inside, scroll positions, the 3D pane's height over stepper steps."""

from __future__ import annotations

import pytest

from .helpers import open_lab, settled

pytestmark = pytest.mark.browser

LAPTOP = {"width": 1366, "height": 768}

#: the boxes of `inner` (a selector inside `outer`) that stick out of `outer`'s padding box, px
OUTSIDE = """([outer, inner]) => {
  const out = [];
  for (const o of document.querySelectorAll(outer)) {
    if (!o.offsetParent) continue;
    const b = o.getBoundingClientRect();
    for (const el of o.querySelectorAll(inner)) {
      const r = el.getBoundingClientRect();
      if (!r.width) continue;
      if (r.left < b.left - 0.5 || r.right > b.right + 0.5)
        out.push({el: el.className || el.tagName, left: r.left - b.left, right: r.right - b.right});
    }
  }
  return out;
}"""

#: words (split at spaces and "/") whose text is laid out on more than one line
BROKEN_WORDS = """(sel) => {
  const out = [];
  for (const root of document.querySelectorAll(sel)) {
    const walk = document.createTreeWalker(root, NodeFilter.SHOW_TEXT);
    for (let n = walk.nextNode(); n; n = walk.nextNode()) {
      const re = /[^\\s\\/]+/g;
      let m;
      while ((m = re.exec(n.data))) {
        const range = document.createRange();
        range.setStart(n, m.index);
        range.setEnd(n, m.index + m[0].length);
        const rects = [...range.getClientRects()].filter((r) => r.width > 0);
        const tops = new Set(rects.map((r) => Math.round(r.top)));
        if (tops.size > 1) out.push(m[0]);
      }
    }
  }
  return out;
}"""

#: elements with overflow that cut their content off (scrollWidth beyond the box)
CLIPPED = """(sel) => [...document.querySelectorAll(sel)]
  .filter((el) => el.offsetParent && el.scrollWidth > el.clientWidth + 1)
  .map((el) => ({key: el.dataset.lgMath || el.className, sw: el.scrollWidth, cw: el.clientWidth}))"""


@pytest.fixture
def laptop(page):
    page.set_viewport_size(LAPTOP)
    return page


@pytest.mark.parametrize("lang", ["de", "en"])
@pytest.mark.parametrize("rid", ["pendulum", "lecture-2link", "planar-3r", "panda"])
def test_mass_matrix_legend_stays_in_its_card(laptop, rid, lang):
    open_lab(laptop, f"/lab/{rid}?lang={lang}")
    settled(laptop)
    assert laptop.evaluate(OUTSIDE, [".card-heat", ".heat-legend > *, .heat, .hint, .card-head > *"]) == []


@pytest.mark.parametrize("lang", ["de", "en"])
def test_part_names_never_break_inside_a_word(laptop, lang):
    open_lab(laptop, f"/lab/panda?lang={lang}")
    settled(laptop)
    assert laptop.evaluate(BROKEN_WORDS, "#part-checks, #tau-table thead, #bars-legend") == []


@pytest.mark.parametrize("step", ["backward.n.2", "forward.omegad.4", "backward.f.0"])
def test_stepper_inputs_fit_at_1366(laptop, step, shot):
    open_lab(laptop, f"/lab/puma560?lang=de&mode=ne&step={step}&q=0.3,0.4,-0.5,0.6,0.7,0.8&qd=1,1,1,1,1,1")
    laptop.wait_for_selector(".ne-in-table tbody tr", timeout=20_000)
    laptop.wait_for_timeout(300)
    assert laptop.evaluate(OUTSIDE, [".ne-inputs", ".ne-in-table, .ne-in-table td, .ne-in-table th"]) == []
    assert laptop.evaluate(CLIPPED, ".ne-inputs, .ne-side-in") == []
    if step == "backward.n.2":
        note = laptop.locator("[data-ne-slide-note]").inner_text()
        assert "ⁱuᵢ₊₁" in note and "_{" not in note, note  # the slide note's indices as subscripts
        shot(laptop, "ne-inputs")


@pytest.mark.parametrize("rid", ["planar-3r", "lecture-2link"])
def test_lagrange_expressions_are_not_clipped(laptop, rid, shot):
    open_lab(laptop, f"/lab/{rid}?lang=de&mode=lagrange")
    laptop.wait_for_selector("[data-lg-math='tau']", timeout=60_000)
    laptop.wait_for_timeout(300)
    assert laptop.evaluate(CLIPPED, ".lg-math") == []
    assert laptop.evaluate(OUTSIDE, [".lg-sec", ".lg-math .katex .base"]) == []
    if rid == "planar-3r":
        laptop.locator("[data-lg-section='M']").scroll_into_view_if_needed()
        shot(laptop, "lagrange-M")


@pytest.mark.parametrize("mode", ["live", "sim"])
def test_tabbing_through_the_lab_keeps_top_bar_and_3d_view(laptop, mode):
    """Every control reached by Tab is scrolled into view inside its own panel; the page never
    scrolls (the panel's hidden switch inputs once made the document 1584 px tall)."""
    open_lab(laptop, f"/lab/panda?lang=de&mode={mode}")
    settled(laptop)
    assert laptop.evaluate("() => document.documentElement.scrollHeight <= innerHeight + 1")
    for _ in range(90):
        laptop.keyboard.press("Tab")
        where = laptop.evaluate(
            """() => ({page: document.scrollingElement.scrollTop, body: document.body.scrollTop,
                      main: document.querySelector('#lab').scrollTop,
                      stage: document.querySelector('.stage').scrollTop,
                      top: document.querySelector('.topbar').getBoundingClientRect().top,
                      view: document.querySelector('.viewer-wrap').getBoundingClientRect().top,
                      focus: document.activeElement.id || document.activeElement.className})"""
        )
        assert where["page"] == where["body"] == where["main"] == where["stage"] == 0, where
        assert where["top"] == 0 and where["view"] > 0, where


def test_3d_pane_keeps_its_height_over_the_steps(laptop):
    open_lab(laptop, "/lab/stanford-arm?lang=de&mode=ne&step=forward.omega.1")
    laptop.wait_for_selector(".ne-in-table tbody tr", timeout=20_000)
    heights = set()
    for _ in range(24):
        laptop.wait_for_timeout(120)
        heights.add(round(laptop.locator(".viewer-wrap").bounding_box()["height"]))
        laptop.keyboard.press("ArrowRight")
    assert len(heights) == 1, heights


@pytest.mark.parametrize("lang", ["de", "en"])
def test_lesson_teasers_show_no_raw_tex_on_the_start_page(laptop, lang):
    laptop.goto(f"/?lang={lang}")
    laptop.wait_for_selector(".lesson-teaser", timeout=20_000)
    teasers = laptop.locator(".lesson-teaser").all_inner_texts()
    assert any("ⁱuᵢ₊₁" in t for t in teasers), "lesson 4's teaser names ⁱuᵢ₊₁"
    raw = [t for t in teasers if "_{" in t or "^{" in t or "\\" in t or "$" in t]
    assert raw == []


def test_lesson_4_figure_labels_do_not_overlap(laptop, shot):
    laptop.goto("/lessons/neighbouring-links?lang=de")
    laptop.wait_for_selector("svg.plane text.vlabel", timeout=20_000)
    laptop.wait_for_timeout(300)
    for value in ("30", "0", "90", "-60"):  # the collinear stretched arm is the hardest case
        laptop.locator("input[type=range]").first.fill(value)
        laptop.wait_for_timeout(400)
        boxes = laptop.evaluate(
            """() => [...document.querySelector('svg.plane').querySelectorAll('text')].map((t) => {
                 const r = t.getBoundingClientRect();
                 return [t.textContent, r.left, r.top, r.right, r.bottom]; })"""
        )
        overlaps = [
            (a[0], b[0])
            for i, a in enumerate(boxes)
            for b in boxes[i + 1 :]
            if a[1] < b[3] - 0.5 and b[1] < a[3] - 0.5 and a[2] < b[4] - 0.5 and b[2] < a[4] - 0.5
        ]
        assert overlaps == [], (value, overlaps)
    laptop.locator("svg.plane").scroll_into_view_if_needed()
    shot(laptop, "lesson4-figure")
