"""The lab in a lecture hall (issue 11): presentation mode, lecture sequences, the browser's Back.

- Presentation mode at 2× font scale: the 3D view and the torque table fit the screen without scrolling
  at 1920×1080 and 1366×768, in German and English, for the robot with the most joints (Panda); the
  3D labels follow the scale (the state's overlays.label_scale, the viewer's snapshot); the ? list.
- A sequence of five states (live and stepper, another robot among them, camera presets, an explicit
  camera, the arcs' common scale) saved, exported as a file, imported in a fresh browser and stepped
  through with the presenter's PageDown/PageUp reproduces each state exactly: the state (q, q̇, q̈ bit for
  bit, switches, parts, frames, vectors, units), the mode and the stepper's step, the numbers
  (data-value), the URL's cam key and the session's 3D view as the server holds it (camera, scale; the
  viewer is stubbed here, so the client's rendered camera is not read).
- The simulation's settings are URL keys, so an entry restores them.
- The sequence as a link opens in another browser; Back returns to the previous state.
"""

from __future__ import annotations

import json
import math

import pytest

from .helpers import numbers, open_lab, settled, slider

pytestmark = pytest.mark.browser

SIZES = [(1920, 1080), (1366, 768)]
BUILTIN = ("lecture-2link", "pendulum", "planar-3r", "scara", "puma560", "stanford-arm", "ur5", "panda")

STATE = """() => { const s = window.robodynLab.state;
  return {q: s.q, qd: s.qd, qdd: s.qdd, g: s.gravity_on, fr: s.friction_on, fN: s.fN, nN: s.nN,
          parts: s.parts, frames: s.frames, vectors: s.vectors, units: s.units,
          mode: window.robodynLab.mode, robot: window.robodynLab.robot.id}; }"""


def _values(page) -> dict:
    """Every number cell's exact value (data-value), by part and joint."""
    return {k: [v for v, _ in vals] for k, vals in numbers(page).items() if k != "mass_matrix"}


def _present(page, scale: float) -> None:
    page.keyboard.press("p")
    page.wait_for_function("() => document.documentElement.classList.contains('presenting')")
    page.locator(f'#present-bar [data-scale="{scale:g}"]').click()
    page.wait_for_function(f"() => document.documentElement.dataset.presentScale === '{scale:g}'")


# ------------------------------------------------------------------------------------ presentation


@pytest.mark.parametrize("lang", ["de", "en"])
@pytest.mark.parametrize(("width", "height"), SIZES, ids=lambda v: str(v))
def test_presentation_at_2x_shows_table_and_view_without_scrolling(
    browser, base_url, shot, lang, width, height
):
    ctx = browser.new_context(base_url=base_url, viewport={"width": width, "height": height})
    ctx.route(
        "**/viser/**", lambda r: r.fulfill(status=200, content_type="text/html", body="<body>3D</body>")
    )
    page = ctx.new_page()
    errors: list[str] = []
    page.on("pageerror", lambda exc: errors.append(str(exc)))
    try:
        open_lab(page, f"/lab/panda?lang={lang}&qd=0.5,-0.4,0.3,0.2,-0.1,0.2,0.3&qdd=1,1,1,1,1,1,1")
        settled(page)
        size_1x = page.evaluate(
            "() => parseFloat(getComputedStyle(document.querySelector('td.num')).fontSize)"
        )
        _present(page, 2)
        page.wait_for_function("() => window.__robodyn.lastSent.overlays.label_scale === 2")
        settled(page)
        page.wait_for_timeout(200)  # the layout after the table's columns changed
        path = shot(page, "present-2x")
        m = page.evaluate(
            """() => {
              const r = (sel) => document.querySelector(sel).getBoundingClientRect().toJSON();
              const vis = (sel) => {
                const e = document.querySelector(sel);
                return !!e && e.getClientRects().length > 0;
              };
              const stage = document.querySelector('.stage');
              const scroll = document.querySelector('#numbers .table-scroll');
              return {W: innerWidth, H: innerHeight,
                      docW: document.documentElement.scrollWidth, docH: document.documentElement.scrollHeight,
                      bodyW: document.body.scrollWidth, bodyH: document.body.scrollHeight,
                      table: r('#numbers .card-table'), view: r('.viewer-wrap'),
                      tableScroll: [scroll.scrollWidth, scroll.clientWidth,
                                    scroll.scrollHeight, scroll.clientHeight],
                      stage: [stage.scrollHeight, stage.clientHeight],
                      topbar: vis('.topbar'), panel: vis('.panel'), tabs: vis('#mode-tabs'),
                      bars: vis('#numbers .card-bars'), heat: vis('#numbers .card-heat'),
                      font: parseFloat(getComputedStyle(document.querySelector('td.num')).fontSize),
                      rows: document.querySelectorAll('#tau-table tbody tr').length};
            }"""
        )
        assert path.exists()
        # nothing scrolls: the page, the stage, the table's own scroller
        assert m["docW"] <= m["W"] and m["docH"] <= m["H"], m
        assert m["bodyW"] <= m["W"] and m["bodyH"] <= m["H"], m
        assert m["stage"][0] <= m["stage"][1], m
        sw, cw, sh, ch = m["tableScroll"]
        assert sw <= cw and sh <= ch, m
        # the whole table and the 3D view lie on the screen, side by side or stacked, not overlapping
        for box in (m["table"], m["view"]):
            assert box["left"] >= 0 and box["top"] >= 0, m
            assert box["right"] <= m["W"] and box["bottom"] <= m["H"], m
        t, v = m["table"], m["view"]
        assert t["top"] >= v["bottom"] - 1 or t["left"] >= v["right"] - 1, m
        assert m["rows"] == 7
        # the 3D view keeps a useful share of the screen
        assert v["width"] >= 300 and v["height"] >= 250, m
        assert v["width"] * v["height"] >= 0.25 * m["W"] * m["H"], m
        # everything else is hidden; the numbers are twice as large
        assert not (m["topbar"] or m["panel"] or m["tabs"] or m["bars"] or m["heat"]), m
        assert m["font"] == pytest.approx(2 * size_1x, rel=0.02)
        # the shortcuts in the page's language
        page.keyboard.press("?")
        dialog = page.locator("#shortcuts")
        dialog.wait_for(state="visible")
        text = dialog.inner_text()
        assert ("Tastenkürzel" if lang == "de" else "Keyboard shortcuts") in text
        assert ("Bild↓" if lang == "de" else "Page Down") in text
        shot(page, "shortcuts")
        page.keyboard.press("Escape")
        dialog.wait_for(state="hidden")
        page.keyboard.press("Escape")
        page.wait_for_function("() => !document.documentElement.classList.contains('presenting')")
        page.wait_for_function("() => !('label_scale' in window.__robodyn.lastSent.overlays)")
        assert page.locator(".panel").is_visible()
        # the columns of parts not drawn (tool load) are back outside the presentation
        assert page.locator('td[data-part="tool"][data-joint="0"]').is_visible()
        assert errors == []
    finally:
        ctx.close()


def test_presentation_at_2x_fits_every_builtin_robot(browser, base_url, api):
    """Every built-in robot's table and 3D view fit 1366×768 at 2× in German (the longer labels)."""
    ctx = browser.new_context(base_url=base_url, viewport={"width": 1366, "height": 768})
    ctx.route(
        "**/viser/**", lambda r: r.fulfill(status=200, content_type="text/html", body="<body>3D</body>")
    )
    page = ctx.new_page()
    try:
        status, robots = api("GET", "/api/robots")
        robots = [r for r in robots if r["id"] in BUILTIN]
        assert status == 200 and len(robots) == len(BUILTIN)
        for r in robots:
            open_lab(page, f"/lab/{r['id']}?lang=de")
            page.wait_for_function("() => window.__robodynPresent")
            page.evaluate("() => { window.__robodynPresent.scale(2); window.__robodynPresent.on(); }")
            settled(page)
            page.wait_for_timeout(150)
            m = page.evaluate(
                """() => { const r = (s) => document.querySelector(s).getBoundingClientRect();
                  const t = r('#numbers .card-table'), v = r('.viewer-wrap');
                  return {W: innerWidth, H: innerHeight, docW: document.documentElement.scrollWidth,
                          docH: document.documentElement.scrollHeight, tb: t.bottom, tr: t.right,
                          vw: v.width, vh: v.height}; }"""
            )
            assert m["docW"] <= m["W"] and m["docH"] <= m["H"], (r["id"], m)
            assert m["tb"] <= m["H"] and m["tr"] <= m["W"], (r["id"], m)
            assert m["vw"] >= 300 and m["vh"] >= 250, (r["id"], m)
            page.evaluate("() => window.__robodynPresent.off()")
    finally:
        ctx.close()


def test_presentation_contrast_and_scale_are_kept(page):
    open_lab(page, "/lab/lecture-2link?lang=en")
    _present(page, 1.5)
    page.keyboard.press("c")
    page.wait_for_function("() => document.documentElement.classList.contains('contrast')")
    muted = page.evaluate("() => getComputedStyle(document.querySelector('.tau-table .unit')).color")
    assert muted == "rgb(0, 0, 0)"  # no grey text in high contrast
    page.keyboard.press("p")
    page.wait_for_function("() => !document.documentElement.classList.contains('presenting')")
    assert not page.evaluate("() => document.documentElement.classList.contains('contrast')")
    page.reload()
    page.wait_for_function("() => window.__robodynPresent")
    page.keyboard.press("p")
    page.wait_for_function("() => document.documentElement.classList.contains('contrast')")
    assert page.evaluate("() => document.documentElement.dataset.presentScale") == "1.5"
    page.wait_for_function("() => window.__robodyn.lastSent.overlays.label_scale === 1.5")
    # the number keys choose the modes in the order of their tabs; ? lists them with the tabs' labels
    page.keyboard.press("2")
    page.wait_for_function("() => window.robodynLab.mode === 'ne'")
    page.keyboard.press("1")
    page.wait_for_function("() => window.robodynLab.mode === 'live'")
    page.keyboard.press("?")
    text = page.locator("#shortcuts").inner_text()
    assert "Live, Newton–Euler, Simulation" in text
    page.keyboard.press("Escape")
    assert page.js_errors == []


def test_3d_labels_follow_the_font_scale(viewer_context, api):
    page = viewer_context.new_page()
    open_lab(page, "/lab/lecture-2link?lang=en&frames=1")
    sid = page.evaluate("() => window.__robodyn.session")

    def label_scale():
        status, scene = api("GET", f"/api/sessions/{sid}/scene")
        return scene.get("overlays", {}).get("label_scale") if status == 200 else None

    page.wait_for_function("() => window.__robodynPresent")
    page.evaluate("() => window.__robodynPresent.on()")
    page.evaluate("() => window.__robodynPresent.scale(2)")
    settled(page)
    for _ in range(100):
        if label_scale() == 2:
            break
        page.wait_for_timeout(100)
    assert label_scale() == 2
    # a bad value is refused with a message naming the field (an error reply, never a 500)
    from app.api.state import parse_overlays
    from app.dynamics.validate import StateError

    with pytest.raises(StateError, match="label_scale"):
        parse_overlays({"overlays": {"label_scale": 40}})
    assert parse_overlays({})["label_scale"] == 1.0


# ------------------------------------------------------------------------------------ sequences

CAM = "1.5,-0.8,1.1,0,0,0.4,0,0,1"  # an explicit camera (position, look-at, up in m), as a turned view

FIVE = [
    # (robot, state for robodynLab.setState, mode, stepper steps forward, camera: a preset button, an
    #  explicit view through the link, or None = as before; "common": the arcs' common-scale switch)
    (
        "puma560",
        {"q": [0.1234567890123, -0.7, 0.3, 1e-9, 0.5, -1.1], "qd": [0.3, 0.2, -0.1, 0, 0, 0.7]},
        "live",
        0,
        "front",
    ),
    (
        "puma560",
        {
            "qdd": [1.5, -2.25, 0.125, 3.3333333333333335, 0, 0],
            "gravity_on": False,
            "parts": ["total", "inertial"],
        },
        "live",
        0,
        "common",
    ),
    (
        "puma560",
        {"friction_on": False, "frames": True, "vectors": True, "units": "rad", "fN": [1, -2, 0.5]},
        "ne",
        3,
        "top",
    ),
    ("puma560", {"q": [0.2, 0.1, -0.4, 0.3, 0.2, 0.1], "gravity_on": True}, "live", 0, CAM),
    ("lecture-2link", {"q": [0.7, -1.3], "qd": [0.25, -0.5], "qdd": [1, 2]}, "ne", 5, "side"),
]

VIEW = """async () => { const s = window.robodynLab.session;
  const res = await fetch(`/api/sessions/${s.session}/view?token=${encodeURIComponent(s.token || '')}`);
  if (!res.ok) return {status: res.status};
  const j = await res.json(); return {preset: j.preset, camera: j.camera, scale: j.scale}; }"""


def _view(page, want=None, timeout_s: float = 8.0) -> dict:
    """The session's 3D view (camera as set, arcs' scale) from the server; waits until it is `want`."""
    for _ in range(int(timeout_s * 10)):
        got = page.evaluate(VIEW)
        if want is None or got == want:
            return got
        page.wait_for_timeout(100)
    return got


def _set_up(page, robot, state, mode, steps, cam, lang):
    here = page.evaluate("() => window.robodynLab && window.robodynLab.robot && window.robodynLab.robot.id")
    if cam is not None and "," in cam:
        open_lab(page, f"/lab/{robot}?lang={lang}&cam={cam}")
    elif here != robot:
        open_lab(page, f"/lab/{robot}?lang={lang}")
    page.wait_for_function("() => window.__robodynSequence")
    if cam == "common":
        page.locator('[data-view3d="scale"]').click()
        page.wait_for_function("() => new URLSearchParams(location.search).get('scale') === 'common'")
    elif cam is not None and "," not in cam:
        page.locator(f'[data-view3d="{cam}"]').click()
        page.wait_for_function(f"() => new URLSearchParams(location.search).get('cam') === '{cam}'")
    page.evaluate("(s) => window.robodynLab.setState(s)", state)
    page.evaluate("(m) => window.robodynLab.setMode(m)", mode)
    settled(page)
    if mode == "ne":
        page.wait_for_function(
            "() => window.__robodynStepper && window.__robodynStepper.active", timeout=15_000
        )
        for _ in range(steps):
            page.keyboard.press("ArrowRight")
        page.wait_for_function(
            "() => new URLSearchParams(location.search).get('step') === window.__robodynStepper.key",
            timeout=10_000,
        )


def _snapshot(page, want=None) -> dict:
    settled(page)
    snap = page.evaluate(STATE)
    snap["values"] = _values(page)
    want = None if want is None else want["view"]
    snap["step"] = page.evaluate("() => new URLSearchParams(location.search).get('step')")
    snap["search"] = page.evaluate("() => location.search")
    snap["cam"] = page.evaluate("() => new URLSearchParams(location.search).get('cam')")
    snap["view"] = _view(page, want)
    return snap


def _wait_entry(page, index: int, robot: str, mode: str):
    page.wait_for_function(
        "([i, r, m]) => window.__robodynSequence && window.__robodynSequence.current().index === i"
        " && window.robodynLab.robot && window.robodynLab.robot.id === r && window.robodynLab.mode === m",
        arg=[index, robot, mode],
        timeout=20_000,
    )
    if mode == "ne":
        page.wait_for_function(
            "() => window.__robodynStepper && window.__robodynStepper.active"
            " && new URLSearchParams(location.search).get('step') === window.__robodynStepper.key",
            timeout=15_000,
        )


def _same(got: dict, want: dict):
    keys = (
        "robot",
        "mode",
        "q",
        "qd",
        "qdd",
        "g",
        "fr",
        "fN",
        "nN",
        "parts",
        "frames",
        "vectors",
        "units",
        "step",
    )
    for key in (*keys, "cam", "view"):
        assert got[key] == want[key], (key, got[key], want[key])  # exact: floats bit for bit
    assert got["values"] == want["values"]


@pytest.mark.parametrize("lang", ["de", "en"])
def test_sequence_of_five_states_exported_imported_and_stepped(browser, base_url, tmp_path, shot, lang):
    def new_page(ctx):
        ctx.route(
            "**/viser/**", lambda r: r.fulfill(status=200, content_type="text/html", body="<body>3D</body>")
        )
        pg = ctx.new_page()
        pg.errors = []
        pg.on("pageerror", lambda exc: pg.errors.append(str(exc)))
        return pg

    ctx = browser.new_context(
        base_url=base_url, viewport={"width": 1600, "height": 900}, accept_downloads=True
    )
    page = new_page(ctx)
    want = []
    try:
        for k, (robot, state, mode, steps, cam) in enumerate(FIVE):
            _set_up(page, robot, state, mode, steps, cam, lang)
            want.append(_snapshot(page))
            page.locator('#sequence [data-seq="name"]').fill(f"Folie {k + 1}")
            page.locator('#sequence [data-seq="save"]').click()
            page.wait_for_function(f"() => window.__robodynSequence.current().count === {k + 1}")
        # the five robots' states differ from each other (the test would prove nothing otherwise)
        assert len({json.dumps(w, sort_keys=True) for w in want}) == 5
        assert math.copysign(1, want[0]["q"][3]) == 1 and want[0]["q"][0] == 0.1234567890123
        # the cameras as set: presets, the explicit view of the link, the common scale
        assert [w["cam"] for w in want] == ["front", "front", "top", CAM, "side"]
        assert want[3]["view"]["camera"] == {
            "position": [1.5, -0.8, 1.1],
            "look_at": [0, 0, 0.4],
            "up": [0, 0, 1],
        }
        assert [w["view"]["scale"] for w in want[:3]] == ["part", "common", "common"]
        with page.expect_download() as dl:
            page.locator('#sequence [data-seq="export"]').click()
        file = tmp_path / "sequence.json"
        dl.value.save_as(file)
        data = json.loads(file.read_text("utf-8"))
        assert data["format"] == "robodyn-lab-sequence" and len(data["entries"]) == 5
        assert [e["name"] for e in data["entries"]] == [f"Folie {k}" for k in range(1, 6)]
        link = page.evaluate("() => window.__robodynSequence.link()")
        assert page.errors == []
    finally:
        ctx.close()

    # a fresh browser (no localStorage): import the file, present, step with the clicker's keys
    ctx = browser.new_context(base_url=base_url, viewport={"width": 1366, "height": 768})
    page = new_page(ctx)
    try:
        open_lab(page, f"/lab/lecture-2link?lang={lang}")
        page.wait_for_function("() => window.__robodynSequence")
        assert page.evaluate("() => window.__robodynSequence.current().count") == 0
        page.locator('#sequence [data-seq="import-file"]').set_input_files(str(file))
        page.wait_for_function("() => window.__robodynSequence.current().count === 5")
        assert page.locator("#sequence [data-index]").count() == 5
        shot(page, "imported")
        page.keyboard.press("p")
        for k, w in enumerate(want):
            page.keyboard.press("PageDown")
            _wait_entry(page, k, w["robot"], w["mode"])
            got = _snapshot(page, w)
            _same(got, w)
            pos = page.locator('#present-bar [data-present="pos"]').inner_text()
            assert pos.startswith(f"{k + 1} / 5") and f"Folie {k + 1}" in pos
            if k == 2:
                shot(page, "entry-3-presenting")
        # back by one with PageUp (to the other robot's page again), then the browser's Back
        page.keyboard.press("PageUp")
        _wait_entry(page, 3, want[3]["robot"], want[3]["mode"])
        _same(_snapshot(page, want[3]), want[3])
        page.go_back()
        page.wait_for_function(
            "() => window.robodynLab && window.robodynLab.robot && window.robodynLab.robot.id"
        )
        page.wait_for_function("() => window.__robodyn && window.__robodyn.lastRender")
        assert page.errors == []
    finally:
        ctx.close()

    # the link: another browser opens it and has the sequence, at its first state
    ctx = browser.new_context(base_url=base_url, viewport={"width": 1366, "height": 768})
    page = new_page(ctx)
    try:
        open_lab(page, link.replace(base_url, ""))
        page.wait_for_function(
            "() => window.__robodynSequence && window.__robodynSequence.current().count === 5"
        )
        _wait_entry(page, 0, want[0]["robot"], want[0]["mode"])
        _same(_snapshot(page, want[0]), want[0])
        assert "sequence=" not in page.evaluate("() => location.search")  # read once, not carried along
        assert page.errors == []
    finally:
        ctx.close()


def test_sequence_link_carries_every_url_key(page):
    """An entry is the lab's own link: every key js/url.js writes (the camera too, once it has one)."""
    open_lab(page, "/lab/planar-3r?lang=en&q=0.1,0.2,0.3&frames=1&units=rad&mode=ne&step=forward.vd.1")
    page.wait_for_function("() => window.__robodynSequence")
    settled(page)
    page.locator('#sequence [data-seq="save"]').click()
    entry = page.evaluate("() => window.__robodynSequence.store.sequences[0].entries[0].link")
    here = page.evaluate("() => new URLSearchParams(location.search)")
    keys = page.evaluate("() => [...new URLSearchParams(location.search).keys()]")
    assert entry.startswith("/lab/planar-3r?")
    got = dict(kv.split("=", 1) for kv in entry.split("?", 1)[1].split("&"))
    assert "lang" not in got and "sequence" not in got
    assert set(got) == set(keys) - {"lang"}, (got, keys, here)
    assert got["frames"] == "1" and got["units"] == "rad" and got["step"] == "forward.vd.1"
    # a damaged file is refused with a message
    page.locator('#sequence [data-seq="import-file"]').set_input_files(
        files=[{"name": "x.json", "mimeType": "application/json", "buffer": b'{"format": "other"}'}]
    )
    err = page.locator("#sequence .seq-error")
    err.wait_for(state="visible")
    assert "robodyn-lab-sequence" in err.inner_text()
    assert page.js_errors == []


def test_back_returns_to_the_previous_state(page):
    open_lab(page, "/lab/lecture-2link?lang=en&q=0.1,0.2")
    page.wait_for_function("() => window.__robodynSequence")
    settled(page)
    first = page.evaluate("() => window.robodynLab.state.q")
    page.wait_for_timeout(1200)  # longer than the settle time: loading alone adds no history entry
    length = page.evaluate("() => history.length")
    s = slider(page, "q", 0)
    box = s.bounding_box()
    page.mouse.click(box["x"] + box["width"] * 0.8, box["y"] + box["height"] / 2)  # input + change (release)
    settled(page)
    page.wait_for_function("(q0) => window.robodynLab.state.q[0] !== q0", arg=first[0])
    moved = page.evaluate("() => window.robodynLab.state.q")
    page.wait_for_function(f"() => !location.search.includes('q={first[0]},')")
    # a pause: the moved state is its own entry; then the mode switch is another
    page.locator('#mode-tabs [data-mode="ne"]').click()
    page.wait_for_function("() => new URLSearchParams(location.search).get('mode') === 'ne'")
    page.wait_for_function("() => window.__robodynStepper && window.__robodynStepper.active")
    page.wait_for_timeout(300)
    assert page.evaluate("() => history.length") == length + 2  # the slider's release, the mode
    page.go_back()
    page.wait_for_function("() => window.robodynLab.mode === 'live'")
    assert page.evaluate("() => window.robodynLab.state.q") == moved
    page.go_back()
    page.wait_for_function("(q0) => window.robodynLab.state.q[0] === q0", arg=first[0])
    settled(page)
    assert page.evaluate("() => window.robodynLab.state.q") == first
    assert page.locator('input[data-kind="q"][data-joint="0"]').input_value() != ""
    assert page.js_errors == []


def test_sequence_keeps_simulation_settings(page):
    """The simulation's settings (source, gains, target, speed, dt) are URL keys: an entry restores them."""
    open_lab(page, "/lab/planar-3r?lang=en&mode=sim")
    page.wait_for_function(
        "() => document.querySelector('[data-mode-panel=sim]').dataset.simStatus === 'ready'"
    )
    page.locator('[data-sim-setting="source"]').select_option("pd")
    page.locator('[data-sim-setting="speed"]').select_option("0.5")
    page.locator('[data-sim-setting="dt"]').select_option("0.002")
    page.wait_for_function("() => new URLSearchParams(location.search).get('dt') === '0.002'")
    search = page.evaluate("() => Object.fromEntries(new URLSearchParams(location.search))")
    assert search["src"] == "pd" and search["speed"] == "0.5" and search["kp"] == "50" and search["target"]
    page.locator('#sequence [data-seq="save"]').click()
    page.evaluate("() => window.robodynLab.setMode('live')")
    page.wait_for_function("() => !new URLSearchParams(location.search).has('src')")
    page.keyboard.press("PageUp")  # the sequence's first (and only) state
    page.wait_for_function("() => window.robodynLab.mode === 'sim'")
    page.wait_for_function("() => document.querySelector('[data-sim-setting=source]')?.value === 'pd'")
    assert page.locator('[data-sim-setting="speed"]').input_value() == "0.5"
    assert page.locator('[data-sim-setting="dt"]').input_value() == "0.002"
    again = page.evaluate("() => Object.fromEntries(new URLSearchParams(location.search))")
    assert {k: again.get(k) for k in ("src", "kp", "kd", "target", "dt", "speed", "method")} == {
        k: search.get(k) for k in ("src", "kp", "kd", "target", "dt", "speed", "method")
    }
    assert page.js_errors == []


def test_sequence_entry_and_back_move_the_real_camera(viewer_context):
    """With the real viewer: an entry's explicit camera is where the client's camera goes, and Back
    returns it to the preset before."""
    page = viewer_context.new_page()
    open_lab(page, f"/lab/lecture-2link?lang=en&cam={CAM}")
    page.wait_for_function("() => window.__robodynSequence")

    def client(want_camera):
        for _ in range(150):
            v = page.evaluate(VIEW.replace("scale: j.scale", "scale: j.scale, client: j.client"))
            if v.get("client") and v["camera"] == want_camera:
                return v
            page.wait_for_timeout(100)
        raise AssertionError(f"the client's camera never matched {want_camera}: {v}")

    explicit = {"position": [1.5, -0.8, 1.1], "look_at": [0, 0, 0.4], "up": [0, 0, 1]}
    client(explicit)
    page.locator('#sequence [data-seq="save"]').click()
    page.locator('[data-view3d="top"]').click()
    page.wait_for_function("() => new URLSearchParams(location.search).get('cam') === 'top'")
    for _ in range(100):  # the top preset's framing, once the client has turned to it
        before = client(None)["client"]
        if abs(before["position"][2] - explicit["position"][2]) > 1e-3 or before["up"] != explicit["up"]:
            break
        page.wait_for_timeout(100)
    assert before["up"] != pytest.approx(explicit["up"], abs=1e-6)
    page.evaluate("() => window.__robodynSequence.go(0)")
    got = client(explicit)
    for key in ("position", "look_at", "up"):
        for _ in range(50):  # the client reports the camera it was moved to a moment later
            got = client(explicit)
            if all(abs(a - b) < 1e-9 for a, b in zip(got["client"][key], explicit[key], strict=True)):
                break
            page.wait_for_timeout(100)
        assert got["client"][key] == pytest.approx(explicit[key], abs=1e-9), key
    page.go_back()
    back = client(None)
    assert back["preset"] == "top"
    assert back["client"]["position"] == pytest.approx(before["position"], abs=1e-9)
