"""The lab's Newton–Euler mode in a real browser against the real server (LAB_PROTOCOL.md, "Newton–Euler
stepper"): every step reachable with "next", the numbers shown equal POST /rnea, the 3D arrow of the
current step lies on the equation's vector, the summary equals /dynamics τ minus friction, deep links,
language, export."""

from __future__ import annotations

import math
import time
from urllib.parse import parse_qs, urlsplit

import numpy as np
import pytest

from app.notation import BACKWARD, FORWARD

from .helpers import open_lab

pytestmark = pytest.mark.browser

STATES = {
    "lecture-2link": "q=0.3,0.5&qd=1,0.5&qdd=0.2,0.1",
    # joint 3 prismatic (the boom), within its limits [0.3048, 1.27] m
    "stanford-arm": "q=0.3,1.2,0.8,0.4,0.5,0.6&qd=0.5,-0.4,0.3,0.7,-0.6,0.9&qdd=1,0.5,-0.8,0.3,0.2,-0.4",
}
# three steps per robot whose displayed result is compared with /rnea; the first forward and the first
# backward of them are kept as screenshots
CHOSEN = {
    "lecture-2link": ["forward.vd.1", "forward.n_c.2", "backward.n.0"],
    "stanford-arm": ["forward.vd.3", "backward.n.4", "backward.tau.2"],
}
HOOK = "() => window.__robodynStepper"
RESULT_CELLS = "els => els.map(e => Number(e.dataset.value))"
CLICK_NEXT = """async k => {
  document.querySelector('[data-ne-action="next"]').click();
  const t0 = performance.now();
  for (;;) {
    const h = window.__robodynStepper;
    if (h && h.synced && h.step === k) return [h, document.querySelector('[data-ne-progress]').textContent];
    if (performance.now() - t0 > 10000) throw new Error(`step ${k} never shown`);
    await new Promise((r) => setTimeout(r, 5));
  }
}"""


def key(e: dict) -> str:
    return f"{e['pass']}.{e['quantity']}.{e['index']}"


def body_for(fields: dict) -> dict:
    """The POST /rnea body for the state fields of a stepper message."""
    body = {"q": fields["q"], "qd": fields["qd"], "qdd": fields["qdd"], "tool_load": fields["tool_load"]}
    if not fields["gravity_on"]:
        body["gravity"] = [0.0, 0.0, 0.0]
    if not fields["friction_on"]:
        body["friction"] = [0.0] * len(fields["q"])
    return body


def wait_step(page, step: int | None = None, timeout: float = 10_000) -> dict:
    """Wait until the stepper shows `step` (any if None) for the newest state it sent; return the hook."""
    page.wait_for_function(
        """k => { const h = window.__robodynStepper;
                  return h && h.active && h.synced && (k === null || h.step === k); }""",
        arg=step,
        timeout=timeout,
        polling=20,
    )
    return page.evaluate(HOOK)


def shown_result(page) -> list[float]:
    return page.eval_on_selector_all("[data-ne-result] .ne-cell", RESULT_CELLS)


def rnea(api, robot_id: str, fields: dict) -> dict:
    status, ref = api("POST", f"/api/robots/{robot_id}/rnea?detail=equations", body_for(fields))
    assert status == 200, ref
    return ref


def assert_close(got, want, tol=1e-12):
    got, want = np.atleast_1d(got).astype(float), np.atleast_1d(want).astype(float)
    assert got.shape == want.shape, (got, want)
    assert np.all(np.abs(got - want) <= tol * np.maximum(1.0, np.abs(want))), (got.tolist(), want.tolist())


@pytest.mark.parametrize("robot_id", ["lecture-2link", "stanford-arm"])
def test_next_walks_both_passes(page, api, shot, robot_id):
    open_lab(page, f"/lab/{robot_id}?{STATES[robot_id]}&mode=ne&step=forward.omega.2&lang=en")
    hook = wait_step(page, 6)
    ref = rnea(api, robot_id, hook["state"])
    eqs = ref["equations"]
    n = len(ref["tau"])
    assert hook["count"] == len(eqs) == 9 * n
    records = {(s["pass"], s["index"]): s["quantities"] for s in ref["steps"]}

    page.click('[data-ne-action="start"]')
    hook = wait_step(page, 0)
    assert page.locator('[data-ne-action="prev"]').is_disabled()
    seen, shots = [], set()
    for k in range(len(eqs)):
        e = eqs[k]
        if k and key(e) in CHOSEN[robot_id]:
            page.click('[data-ne-action="next"]')  # a real mouse click
            hook = wait_step(page, k)
            progress = page.locator("[data-ne-progress]").inner_text()
        elif k:
            # the button's click() in the page and the wait in one round trip (54 steps stay fast)
            hook, progress = page.evaluate(CLICK_NEXT, k)
        else:
            progress = page.locator("[data-ne-progress]").inner_text()
        seen.append(hook["key"])
        assert hook["key"] == key(e)
        assert progress == f"Step {k + 1} of {len(eqs)}"
        if key(e) not in CHOSEN[robot_id]:
            continue
        # the displayed result is the recursion's number, at full precision
        shown = shown_result(page)
        assert_close(shown, e["result"]["value"])
        assert_close(shown, records[(e["pass"], e["index"])][e["quantity"]])
        assert_close(hook["result"], e["result"]["value"])
        head = page.locator(".ne-pass").text_content().lower()
        assert ("forward pass" if e["pass"] == "forward" else "backward pass") in head
        assert page.locator(".ne-unit").inner_text() == e["result"]["unit"]
        if e["result"]["frame"] is not None:
            assert page.locator(".ne-frame").inner_text() == f"in frame {{{e['result']['frame']}}}"
        assert page.locator("[data-ne-inputs] tbody tr").count() == len(e["inputs"])
        assert page.locator("[data-ne-eq] .katex").count() >= 1, "the lecture's equation is typeset"
        assert page.locator("[data-ne-eqnum] .katex").count() >= 1
        # the result is drawn in its quantity's colour, the same as the 3D arrow
        colour = page.locator(".ne-vec").evaluate("el => getComputedStyle(el).color")
        want = css_colour(page, hook["colours"][e["quantity"]])
        assert colour == want, (colour, want)
        if e.get("simplification"):
            assert page.locator("[data-ne-simplification]").is_visible()
        if e.get("slide_note"):
            assert page.locator("[data-ne-slide-note]").is_visible()
        if e["pass"] not in shots:
            shots.add(e["pass"])
            shot(page, f"{e['pass']}-{key(e)}")
    assert seen == [key(e) for e in eqs]
    assert seen[:6] == [f"forward.{q}.1" for q in ("omega", "omegad", "vd", "vd_c", "f_c", "n_c")]
    assert seen[-3:] == ["backward.f.0", "backward.n.0", "backward.tau.0"]
    assert page.locator('[data-ne-action="next"]').is_disabled()

    # the end: τ from the recursion next to pinocchio's, equal to /dynamics τ minus friction
    summary = page.locator("[data-ne-summary]")
    assert summary.is_visible()
    cells = {
        c: page.eval_on_selector_all(f"[data-ne-summary] td.{c}", RESULT_CELLS)
        for c in ("ne-tau-rec", "ne-tau-pin", "ne-tau-diff")
    }
    status, dyn = api("POST", f"/api/robots/{robot_id}/dynamics", body_for(hook["state"]))
    assert status == 200
    assert_close(cells["ne-tau-rec"], ref["tau"])
    assert_close(cells["ne-tau-rec"], np.subtract(dyn["tau"], dyn["friction"]), tol=1e-9)
    assert_close(cells["ne-tau-pin"], ref["summary"]["tau_pinocchio"])
    assert max(abs(d) for d in cells["ne-tau-diff"]) < 1e-11
    diff_text = page.locator("[data-ne-summary] td.ne-tau-diff").all_inner_texts()
    assert all(t == "0" or "× 10" in t for t in diff_text), diff_text
    shot(page, "summary")

    # keyboard: ← and → step back and forth
    page.locator("[data-ne-progress]").click()  # focus off any button
    page.keyboard.press("ArrowLeft")
    wait_step(page, len(eqs) - 2)
    page.keyboard.press("ArrowRight")
    wait_step(page, len(eqs) - 1)

    if robot_id == "lecture-2link":
        lecture_example(page, api)
    assert not page.js_errors


def css_colour(page, colour: str) -> str:
    """'#rrggbb' as the browser computes it (rgb(...))."""
    return page.evaluate(
        """c => { const s = document.createElement('span'); s.style.color = c; document.body.append(s);
                  const out = getComputedStyle(s).color; s.remove(); return out; }""",
        colour,
    )


def lecture_example(page, api):
    """lecture-2link: the slide's symbolic ¹v̇_1 next to the numbers, the preset, and a state change that
    keeps the step."""
    page.click('[data-ne-action="preset"]')
    hook = page.wait_for_function(
        """() => { const h = window.__robodynStepper;
                   return h && h.synced && h.key === 'forward.vd.1'
                       && h.state.q[0] === Math.PI / 6 && h; }""",
        polling=20,
    ).json_value()
    assert hook["state"]["q"] == [math.pi / 6, math.pi / 2]
    assert hook["state"]["qd"] == [1, 0] and hook["state"]["qdd"] == [2, 0]
    g = 9.81
    want = [0.5 * g - 1.0, math.cos(math.pi / 6) * g + 2.0, 0.0]  # s₁g − θ̇₁²a₁, c₁g + θ̈₁a₁
    assert_close(shown_result(page), want)
    box = page.locator("[data-ne-example]")
    assert box.is_visible()
    row = page.locator('[data-ne-example-row="vd_1"]')
    assert "here" in row.get_attribute("class")
    assert row.locator(".katex").count() >= 2, "the slide's symbolic result and the numbers"
    assert "agrees" in row.locator(".ne-check").inner_text()
    assert "point masses" in box.inner_text() and "y₀ points up" in box.inner_text()
    # a slider moves: the stepper stays at ¹v̇_1 and shows the new state's numbers
    page.locator('input[data-kind="qd"][data-joint="0"]').fill("2")
    hook = page.wait_for_function(
        """() => { const h = window.__robodynStepper; return h && h.synced && h.state.qd[0] === 2 && h; }""",
        polling=20,
    ).json_value()
    assert hook["key"] == "forward.vd.1"
    ref = rnea(api, "lecture-2link", hook["state"])
    assert_close(shown_result(page), ref["equations"][hook["step"]]["result"]["value"])
    assert_close(shown_result(page), [0.5 * g - 4.0, math.cos(math.pi / 6) * g + 2.0, 0.0])
    # the next step of the example: ¹v̇_C1 agrees with the slide too (the focus is on the slider
    # now, whose arrow keys are its own: "next" by click)
    page.click('[data-ne-action="next"]')
    wait_step(page, hook["step"] + 1)
    assert "agrees" in page.locator('[data-ne-example-row="vd_c1"] .ne-check').inner_text()


def wait_scene(api, sid: str, check, timeout: float = 20.0) -> dict:
    deadline = time.monotonic() + timeout
    while True:
        status, scene = api("GET", f"/api/sessions/{sid}/scene")
        if status == 200 and scene.get("connected") and check(scene):
            return scene
        if time.monotonic() > deadline:
            raise AssertionError(
                f"scene never matched: {status} trace={scene.get('trace')} highlight={scene.get('highlight')}"
            )
        time.sleep(0.1)


def along(drawn: dict, eq: dict) -> bool:
    """The drawn arrow starts at the equation's anchor and points the way of its vector."""
    o, v, w = (np.asarray(x, dtype=float) for x in (drawn["origin"], drawn["vector"], eq["vector_world"]))
    if not np.allclose(o, eq["anchor_world"], atol=1e-9):
        return False
    nv, nw = np.linalg.norm(v), np.linalg.norm(w)
    return nv > 1e-6 and nw > 1e-9 and float(v @ w) / (nv * nw) > 1 - 1e-9


def test_arrow_of_the_step_in_3d(viewer_context, api, shot):
    page = viewer_context.new_page()
    errors: list[str] = []
    page.on("pageerror", lambda exc: errors.append(str(exc)))
    page.set_viewport_size({"width": 1280, "height": 720})  # software WebGL: fewer pixels, faster
    open_lab(page, f"/lab/lecture-2link?{STATES['lecture-2link']}&mode=ne&step=forward.vd.1&lang=en")
    hook = wait_step(page, 2)
    sid = page.evaluate("() => window.__robodyn.session")
    eqs = rnea(api, "lecture-2link", hook["state"])["equations"]
    colours = hook["colours"]

    scene = wait_scene(api, sid, lambda s: "step-2" in s["trace"] and along(s["trace"]["step-2"], eqs[2]))
    arrow = scene["trace"]["step-2"]
    assert arrow["colour"].lower() == colours["vd"].lower()
    assert arrow["label"] and arrow["label"].startswith("¹v̇₁")
    assert {"step-0", "step-1"} <= set(scene["trace"]), "the earlier results of the pass stay, faint"
    assert scene["highlight"]["link"] == 1

    # next: ¹v̇_C1 at the centre of mass
    page.click('[data-ne-action="next"]')
    wait_step(page, 3)
    assert eqs[3]["anchor"] == "com"
    scene = wait_scene(api, sid, lambda s: "step-3" in s["trace"] and along(s["trace"]["step-3"], eqs[3]))
    # a backward step: link i+1 is highlighted
    back = next(k for k, e in enumerate(eqs) if key(e) == "backward.f.1")
    page.locator("[data-ne-jump]").select_option(str(back))
    wait_step(page, back)
    name = f"step-{back}"
    scene = wait_scene(api, sid, lambda s: name in s["trace"] and along(s["trace"][name], eqs[back]))
    assert scene["highlight"]["link"] == 2
    assert not any(int(name.split("-")[1]) < 12 for name in scene["trace"]), "only the backward pass is drawn"
    page.wait_for_timeout(600)  # let viser draw before the screenshot
    shot(page, "viewer-backward")

    # back to live: the arrows and the highlight are cleared
    page.click('[data-ne-action="live"]')
    wait_scene(api, sid, lambda s: s["trace"] == {} and s["highlight"] is None)
    assert "step" not in parse_qs(urlsplit(page.url).query)
    assert not errors


def test_deep_link_language_export(page, api, shot):
    link = f"/lab/stanford-arm?{STATES['stanford-arm']}&mode=ne&step=backward.f.2&lang=en"
    open_lab(page, link)
    hook = wait_step(page)
    assert hook["key"] == "backward.f.2"
    n = 6
    assert hook["step"] == len(FORWARD) * n + (n - 1 - 2) * len(BACKWARD)
    assert page.locator(".ne-pass").text_content().lower() == "backward pass (inner iteration)"
    assert page.locator(".ne-qname").inner_text() == "Force – force balance at joint 3"
    assert page.locator(".ne-whereis").inner_text() == "frame {2} · link 3 cut free"
    ref = rnea(api, "stanford-arm", hook["state"])
    assert_close(shown_result(page), ref["equations"][hook["step"]]["result"]["value"])

    # the URL follows the step and keeps the other keys
    page.click('[data-ne-action="next"]')
    wait_step(page, hook["step"] + 1)
    page.wait_for_function("() => new URLSearchParams(location.search).get('step') === 'backward.n.2'")
    params = parse_qs(urlsplit(page.url).query)
    assert params["mode"] == ["ne"] and params["lang"] == ["en"]
    assert params["q"] == ["0.3,1.2,0.8,0.4,0.5,0.6"]

    # German: the lecture's terms, and the lab's own strings still German too
    page.click('[data-lang-button="de"]')
    page.wait_for_function("() => window.__robodynStepper.lang === 'de'")
    assert page.locator(".ne-pass").text_content().lower() == "rückwärtsrechnung (innere iteration)"
    assert page.locator(".ne-qname").inner_text() == "Moment – Momentenausgleich in Gelenk 3"
    assert page.locator('[data-ne-action="next"]').inner_text().strip() == "Weiter"
    assert page.locator(".ne-frame").inner_text() == "in KS 2"
    assert page.locator("[data-ne-slide-note] h4").text_content() == "Abweichung von der Folie"
    assert page.locator(".joint-title").first.inner_text() == "Gelenk 1"
    assert page.locator('[data-mode="live"]').inner_text() == "Live"
    page.click('[data-ne-action="start"]')
    wait_step(page, 0)
    assert page.locator(".ne-qname").inner_text() == "Winkelgeschwindigkeit"
    assert page.locator(".ne-pass").text_content().lower() == "vorwärtsrechnung (äußere iteration)"
    assert page.locator("[data-ne-track] .ne-track-title").first.text_content().lower() == "vorwärtsrechnung"
    page.click('[data-lang-button="en"]')
    page.wait_for_function("() => window.__robodynStepper.lang === 'en'")
    assert page.locator(".ne-qname").inner_text() == "Angular velocity"

    # play at 4×: it moves on by itself, pause stops it
    page.locator("[data-ne-speed]").select_option("4")
    page.click('[data-ne-action="play"]')
    wait_step(page, 2, timeout=5_000)
    page.click('[data-ne-action="play"]')
    stopped = page.evaluate(HOOK)["step"]
    page.wait_for_timeout(700)
    assert page.evaluate(HOOK)["step"] == stopped

    # export: the whole trace as a file
    with page.expect_download() as dl:
        page.click('[data-ne-export="csv"]')
    download = dl.value
    assert download.suggested_filename == "stanford-arm-newton-euler.csv"
    text = open(download.path(), encoding="utf-8").read()
    assert text.startswith("pass,index,quantity,frame,unit,x,y,z")
    assert len(text.strip().splitlines()) == 1 + n * len(FORWARD) + n * len(BACKWARD)
    with page.expect_download() as dl:
        page.click('[data-ne-export="latex"]')
    assert dl.value.suggested_filename.endswith(".tex")
    assert not page.js_errors
