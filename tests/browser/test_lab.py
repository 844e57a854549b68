"""The live lab in a real browser against the real server (docs/LAB_PROTOCOL.md)."""

from __future__ import annotations

import json
import math
import re
from pathlib import Path
from urllib.parse import parse_qs, urlsplit

import pytest

from .helpers import (
    PARTS,
    assert_numbers_match,
    numbers,
    open_lab,
    request_for,
    settled,
    slider,
)

pytestmark = pytest.mark.browser


def api_dynamics(api, robot_id: str, sent: dict) -> dict:
    status, body = api("POST", f"/api/robots/{robot_id}/dynamics", request_for(sent))
    assert status == 200, body
    return body


@pytest.mark.parametrize("robot_id", ["lecture-2link", "panda"])
def test_sliders_drive_the_numbers(page, api, shot, robot_id):
    open_lab(page, f"/lab/{robot_id}")
    hook = settled(page)
    first = hook["lastSent"]
    assert hook["session"], "window.__robodyn.session is set"
    assert_numbers_match(numbers(page), api_dynamics(api, robot_id, first))
    before = numbers(page)

    # q of joint 2 (index 1): a real drag with the mouse, so real `input` events fire
    box = slider(page, "q", 1).bounding_box()
    page.mouse.move(box["x"] + box["width"] * 0.5, box["y"] + box["height"] / 2)
    page.mouse.down()
    for k in range(1, 6):
        page.mouse.move(box["x"] + box["width"] * (0.5 + 0.06 * k), box["y"] + box["height"] / 2, steps=2)
    page.mouse.up()
    hook = settled(page)
    moved = hook["lastSent"]
    assert moved["seq"] > first["seq"] + 3, "every input event sends a state message"
    assert moved["q"][1] != first["q"][1]
    assert moved["q"][1] == pytest.approx(float(slider(page, "q", 1).input_value()))
    after_q = numbers(page)
    assert after_q["gravity"] != before["gravity"], "gravity torques follow q"
    assert_numbers_match(after_q, api_dynamics(api, robot_id, moved))

    # q̈ of joint 1 (index 0): set through the slider's value
    slider(page, "qdd", 0).fill("3.5")
    hook = settled(page)
    sent = hook["lastSent"]
    assert sent["qdd"][0] == 3.5
    after_qdd = numbers(page)
    assert [v for v, _ in after_qdd["inertial"]] != [v for v, _ in after_q["inertial"]]
    assert_numbers_match(after_qdd, api_dynamics(api, robot_id, sent))
    assert hook["lastRender"]["seq"] == sent["seq"] and hook["lastRender"]["t"] > 0
    assert page.locator("#error-line").is_hidden()
    assert page.locator("#conn").get_attribute("data-state") == "open"

    # the URL follows the sliders (history.replaceState, debounced)
    page.wait_for_function(
        "s => new URLSearchParams(location.search).get('qdd') === s", arg=",".join(map(repr_js, sent["qdd"]))
    )
    shot(page, "lab")
    assert not page.js_errors


def repr_js(x: float) -> str:
    """JavaScript's String(number) for the values used here (integers print without '.0')."""
    return str(int(x)) if float(x).is_integer() else repr(x)


def test_deep_link_restores_state(page, api, shot):
    q, qd, qdd = [0.3, -0.7], [0.5, -1.0], [2.0, 1.25]
    link = (
        "/lab/lecture-2link?q=0.3,-0.7&qd=0.5,-1&qdd=2,1.25&g=1&fr=0&fN=1,0,0&nN=0,0,0.5"
        "&parts=total,gravity&units=rad&lang=de&mode=ne&step=forward.vd.1"
    )
    open_lab(page, link)
    hook = settled(page)
    sent = hook["lastSent"]
    assert sent["q"] == q and sent["qd"] == qd and sent["qdd"] == qdd
    assert sent["gravity_on"] is True and sent["friction_on"] is False
    assert sent["tool_load"] == {"force": [1, 0, 0], "moment": [0, 0, 0.5]}
    assert sent["overlays"]["parts"] == ["total", "gravity"]
    for kind, values in (("q", q), ("qd", qd), ("qdd", qdd)):
        for i, v in enumerate(values):
            assert float(
                page.locator(f'input[data-kind="{kind}"][data-joint="{i}"]').input_value()
            ) == pytest.approx(v)
    # units=rad: the fields show radians
    # lang=de: the decimal comma
    assert page.locator('input[data-field="q"][data-joint="1"]').input_value() == "-0,7"
    assert page.locator(".slider-row.kind-q .unit").first.inner_text() == "rad"
    assert page.locator('[data-units="rad"]').get_attribute("aria-pressed") == "true"
    # parts: only total and gravity ticked, and only their bars drawn
    ticked = page.eval_on_selector_all(
        "[data-part-toggle]", "els => els.filter(e => e.checked).map(e => e.dataset.partToggle)"
    )
    assert ticked == ["total", "gravity"]
    bars = set(page.eval_on_selector_all("#bars [data-bar]", "els => els.map(e => e.dataset.bar)"))
    assert bars == {"total", "gravity"}
    assert not page.locator("#friction-on").is_checked()
    assert page.evaluate("document.documentElement.lang") == "de"
    assert page.locator(".joint-title").first.inner_text() == "Gelenk 1"
    assert_numbers_match(numbers(page), api_dynamics(api, "lecture-2link", sent))
    # friction off: zero; the URL keeps every key
    assert all(v == 0 for v, _ in numbers(page)["friction"])
    page.wait_for_timeout(250)
    params = parse_qs(urlsplit(page.url).query)
    assert params["q"] == ["0.3,-0.7"] and params["fr"] == ["0"] and params["units"] == ["rad"]
    assert params["parts"] == ["total,gravity"] and params["lang"] == ["de"]
    assert params["mode"] == ["ne"] and params["step"] == ["forward.vd.1"], "other modes' keys survive"
    # "copy link" puts exactly this URL on the clipboard
    page.context.grant_permissions(["clipboard-read", "clipboard-write"])
    page.click("#copy-link")
    page.locator("#toast").wait_for(state="visible")
    assert page.evaluate("navigator.clipboard.readText()") == page.url
    shot(page, "deep-link")
    assert not page.js_errors


def test_bad_deep_link_values_are_reported(page):
    open_lab(page, "/lab/lecture-2link?q=1,2,3&qd=a,b")
    notice = page.locator("#link-problems")
    assert notice.is_visible()
    text = notice.inner_text()
    assert "'q'" in text and "'qd'" in text
    sent = settled(page)["lastSent"]
    assert sent["qd"] == [0, 0]  # the default replaced the broken value


def test_two_pages_stay_independent(context, api):
    a = context.new_page()
    b = context.new_page()
    open_lab(a, "/lab/lecture-2link")
    open_lab(b, "/lab/lecture-2link")
    ha, hb = settled(a), settled(b)
    assert ha["session"] != hb["session"]
    b_before = numbers(b)
    slider(a, "q", 0).fill("1.1")
    slider(a, "qd", 1).fill("-2")
    ha = settled(a)
    assert ha["lastSent"]["q"][0] == 1.1
    assert_numbers_match(numbers(a), api_dynamics(api, "lecture-2link", ha["lastSent"]))
    b.wait_for_timeout(150)
    assert numbers(b) == b_before, "moving page A must not change page B"
    assert b.evaluate("() => window.__robodyn.lastSent.q") == hb["lastSent"]["q"]
    slider(b, "qdd", 1).fill("4")
    hb = settled(b)
    assert_numbers_match(numbers(b), api_dynamics(api, "lecture-2link", hb["lastSent"]))
    assert_numbers_match(numbers(a), api_dynamics(api, "lecture-2link", ha["lastSent"]))
    # the two sessions' viewers are different scenes too
    assert a.locator("#viewer").get_attribute("src") != b.locator("#viewer").get_attribute("src")


def test_bad_values_show_errors(page, shot):
    open_lab(page, "/lab/lecture-2link?units=rad")
    settled(page)
    field = page.locator('input[data-field="q"][data-joint="0"]')
    # beyond any sensible value (|q| > 1000 rad): the server says why, the page shows it in red
    field.fill("7000")
    hook = settled(page)
    assert hook["lastError"]["seq"] == hook["sentSeq"]
    err = page.locator("#error-line")
    err.wait_for(state="visible")
    assert "joint 1: q = 7000 rad is outside the allowed range" in err.inner_text(), err.inner_text()
    assert page.locator("#numbers").evaluate("el => el.classList.contains('stale')")
    shot(page, "server-error")
    # not a number: the page says so itself and sends nothing
    seq = hook["sentSeq"]
    field.fill("abc")
    msg = page.locator("#input-error")
    msg.wait_for(state="visible")
    assert "abc" in msg.inner_text()
    assert field.evaluate("el => el.classList.contains('invalid')")
    assert page.evaluate("() => window.__robodyn.sentSeq") == seq
    # a valid value clears both messages
    field.fill("0,5")  # a decimal comma is accepted
    hook = settled(page)
    assert hook["lastSent"]["q"][0] == 0.5
    page.locator("#error-line").wait_for(state="hidden")
    assert page.locator("#input-error").is_hidden()
    assert not page.locator("#numbers").evaluate("el => el.classList.contains('stale')")


def test_language_switch_in_the_lab(page):
    open_lab(page, "/lab/lecture-2link?lang=en")
    assert page.locator(".joint-title").first.inner_text() == "Joint 1"
    assert page.locator("#numbers-title").inner_text() == "Joint torques and forces"
    # the lecture's joint variable θ in English too (static/notation.json joint_variable); API names stay q
    assert page.locator("#mm-title").inner_text() == "Mass matrix M(θ)"
    assert page.locator(".kind-q .sym").first.inner_text().startswith("θ")
    # KaTeX's \dot{\theta}_{1}: the letter, the dot, the index
    assert page.locator(".kind-qd .sym").first.inner_text().split()[:3] == ["θ", "˙", "1"]
    assert "Rθ̇" in page.locator("label:has(#friction-on)").inner_text()
    page.click('[data-lang-button="de"]')
    page.wait_for_function("() => document.documentElement.lang === 'de'")
    assert page.locator(".joint-title").first.inner_text() == "Gelenk 1"
    assert page.locator("#numbers-title").inner_text() == "Stellkräfte und -momente"
    assert page.locator("#mm-title").inner_text() == "Massenträgheitsmatrix M(θ)"
    assert "Trägheit" in page.locator('th[data-head="inertial"]').inner_text()
    assert page.locator("#tool-legend").inner_text().startswith("Werkzeuglast")
    assert page.evaluate("localStorage.getItem('robodyn.lang')") == "de"
    page.wait_for_function("() => new URLSearchParams(location.search).get('lang') === 'de'")


def test_presets_and_units(page, api):
    open_lab(page, "/lab/lecture-2link")
    settled(page)
    page.click('[data-preset="elbow"]')
    sent = settled(page)["lastSent"]
    assert sent["q"] == [math.pi / 4, math.pi / 2]
    assert page.locator('input[data-field="q"][data-joint="1"]').input_value() == "90"
    page.click('[data-units="rad"]')
    assert page.locator('input[data-field="q"][data-joint="1"]').input_value() == "1.5708"
    page.click('[data-preset="random"]')
    sent = settled(page)["lastSent"]
    assert all(-math.pi <= v <= math.pi for v in sent["q"])
    assert_numbers_match(numbers(page), api_dynamics(api, "lecture-2link", sent))
    page.click("label:has(#gravity-on)")
    sent = settled(page)["lastSent"]
    assert sent["gravity_on"] is False
    assert all(v == 0 for v, _ in numbers(page)["gravity"])


def test_every_part_has_cells(page):
    open_lab(page, "/lab/panda")
    settled(page)
    shown = numbers(page)
    for part in PARTS:
        assert len(shown[part]) == 7
    assert len(shown["mass_matrix"]) == 7 and all(len(r) == 7 for r in shown["mass_matrix"])
    # M is symmetric and its diagonal positive
    M = shown["mass_matrix"]
    assert all(M[i][i] > 0 for i in range(7))
    assert all(M[i][j] == pytest.approx(M[j][i], rel=1e-12, abs=1e-15) for i in range(7) for j in range(7))


def test_reconnects_when_the_socket_drops(page, api):
    sockets = []

    def through(ws):
        ws.connect_to_server()
        sockets.append(ws)

    page.route_web_socket(re.compile(r".*/api/sessions/[^/]+/ws(\?.*)?$"), through)
    open_lab(page, "/lab/lecture-2link")
    first = settled(page)
    assert len(sockets) == 1
    # the connection drops (Wi-Fi): the page reconnects to the same session and carries on
    sockets[0].close(code=1001)
    page.wait_for_function("() => document.querySelector('#conn').dataset.state === 'open'")
    slider(page, "q", 0).fill("0.25")
    hook = settled(page)
    assert len(sockets) == 2 and hook["session"] == first["session"]
    assert_numbers_match(numbers(page), api_dynamics(api, "lecture-2link", hook["lastSent"]))
    # the session is gone (server restarted): the page opens a new one and keeps its state
    token = re.search(r"[?&]token=([^&]+)", sockets[1].url).group(1)  # the session's, from its ws URL
    assert api("DELETE", f"/api/sessions/{hook['session']}?token={token}")[0] in (200, 204)
    sockets[1].close(code=1001)
    page.wait_for_function("s => window.__robodyn.session !== s", arg=hook["session"], timeout=15_000)
    page.wait_for_function("() => document.querySelector('#conn').dataset.state === 'open'")
    slider(page, "qd", 1).fill("1.5")
    hook = settled(page)
    assert hook["lastSent"]["q"][0] == 0.25, "the state survives the new session"
    assert_numbers_match(numbers(page), api_dynamics(api, "lecture-2link", hook["lastSent"]))
    assert f"/viser/s/{hook['session']}/" in page.locator("#viewer").get_attribute("src")
    assert page.locator("#error-line").is_hidden()


def test_unknown_robot_says_so(page):
    page.goto("/lab/no-such-robot?lang=en")
    page.locator("#fatal").wait_for(state="visible")
    assert "no-such-robot" in page.locator("#fatal-text").inner_text()
    assert page.locator("#lab").is_hidden()
    assert not page.js_errors


def test_older_answers_never_overwrite_newer_ones(page, api):
    """Latest value wins on the client too: an answer that arrives after a newer one is skipped."""
    hold = {"on": False, "msg": None}

    def through(ws):
        server = ws.connect_to_server()

        def to_page(message):
            if hold["on"] and hold["msg"] is None and json.loads(message).get("type") == "dynamics":
                hold["msg"] = message  # delay this answer
                return
            ws.send(message)

        server.on_message(to_page)
        hold["ws"] = ws

    page.route_web_socket(re.compile(r".*/api/sessions/[^/]+/ws(\?.*)?$"), through)
    open_lab(page, "/lab/lecture-2link")
    settled(page)
    hold["on"] = True
    slider(page, "q", 0).fill("0.5")
    page.wait_for_function("() => window.__robodyn.sentSeq > window.__robodyn.lastRender.seq")
    page.wait_for_timeout(100)
    slider(page, "q", 0).fill("0.9")
    hook = settled(page)
    assert hold["msg"] is not None and json.loads(hold["msg"])["seq"] < hook["lastRender"]["seq"]
    newest = numbers(page)
    hold["ws"].send(hold["msg"])  # the old answer arrives late
    page.wait_for_timeout(300)
    assert page.evaluate("() => window.__robodyn.lastRender.seq") == hook["lastRender"]["seq"]
    assert numbers(page) == newest
    assert_numbers_match(newest, api_dynamics(api, "lecture-2link", hook["lastSent"]))


def test_server_errors_in_german(page):
    open_lab(page, "/lab/lecture-2link?units=rad&lang=de")
    settled(page)
    page.locator('input[data-field="q"][data-joint="1"]').fill("9000")
    settled(page)
    err = page.locator("#error-line")
    err.wait_for(state="visible")
    text = err.inner_text()
    assert "Gelenk 2: q = 9000 rad liegt außerhalb des zulässigen Bereichs [-1000, 1000] rad" in text, text


#: Corke's nominal Puma pose as a link: q3 = +π lies beyond the joint's +45°
QN_LINK = "/lab/puma560?q=0,0.785398,3.141593,0,0.785398,0&units=rad"


@pytest.mark.parametrize(
    ("lang", "warning"),
    [
        ("en", "joint 3: q = 3.1416 rad is outside the joint's range [-3.927, 0.7854] rad"),
        ("de", "Gelenk 3: q = 3.1416 rad liegt außerhalb des Gelenkbereichs [-3.927, 0.7854] rad"),
    ],
)
def test_a_state_beyond_the_joint_limits_shows_numbers_and_a_warning(page, api, shot, lang, warning):
    """A link beyond a joint's range: the numbers are there (not "–", not stale), with a visible warning."""
    open_lab(page, f"{QN_LINK}&lang={lang}")
    hook = settled(page)
    assert hook["lastRender"]["seq"] == hook["sentSeq"] and not hook["lastError"]
    assert hook["lastSent"]["q"][2] == 3.141593, "the link's value is sent as it is, not clamped"
    shown = numbers(page)
    assert_numbers_match(shown, api_dynamics(api, "puma560", hook["lastSent"]))
    assert all(text != "–" for part in PARTS for _, text in shown[part])
    line = page.locator("#state-warnings")
    line.wait_for(state="visible")
    assert warning in line.inner_text(), line.inner_text()
    assert page.locator("#state-warnings li").count() == 1
    marked = page.locator(".num-field.beyond-limit")
    assert marked.count() == 1 and marked.get_attribute("data-joint") == "2"
    assert page.locator("#error-line").is_hidden()
    assert not page.locator("#numbers").evaluate("el => el.classList.contains('stale')")
    shot(page, f"beyond-limits-{lang}")
    # back inside the range: the warning goes
    page.locator('input[data-field="q"][data-joint="2"]').fill("-3.141593")
    settled(page)
    line.wait_for(state="hidden")
    assert page.locator(".num-field.beyond-limit").count() == 0


def test_the_robots_notes_beside_its_name(page, api, shot):
    """GET /api/robots/{id}'s notes and warnings behind an info button by the robot's name."""
    table = {
        "name": "Motor arm",
        "links": [
            {"a": 0.5, "m": 1.0, "r": [-0.25, 0, 0], "Jm": 1e-4, "G": 50.0, "B": 1e-3, "Tc": [0.1, -0.1]},
            {"a": 0.4, "m": 0.5, "r": [-0.2, 0, 0]},
        ],
    }
    status, robot = api("POST", "/api/robots", {"dh": table})
    assert status == 201, robot
    open_lab(page, f"/lab/{robot['id']}?lang=en")
    settled(page)
    btn = page.locator("#robot-info")
    btn.wait_for(state="visible")
    assert btn.inner_text().strip().endswith(str(len(robot["notes"]) + len(robot["warnings"])))
    pop = page.locator("#robot-info-pop")
    assert pop.is_hidden()
    btn.click()
    pop.wait_for(state="visible")
    assert "motor model on" in pop.locator('li[data-kind="note"]').first.inner_text()
    assert "Coulomb friction Tc is not modelled" in pop.locator('li[data-kind="warning"]').first.inner_text()
    shot(page, "robot-notes")
    page.keyboard.press("Escape")
    pop.wait_for(state="hidden")
    # a robot without notes has no button
    open_lab(page, "/lab/lecture-2link")
    settled(page)
    assert page.locator("#robot-info").count() == 0


def test_url_keys_belong_to_one_module(page):
    """js/url.js owns every key: unknown keys are not carried along, a mode's key only in its mode."""
    open_lab(page, "/lab/lecture-2link?lang=en&foo=1&step=forward.vd.1&embed=0")
    settled(page)
    page.wait_for_function("() => new URLSearchParams(location.search).has('parts')")
    params = parse_qs(urlsplit(page.url).query)
    assert "foo" not in params, "a key js/url.js does not know is dropped"
    assert "step" not in params, "step belongs to the Newton–Euler mode, not to live"
    assert params["embed"] == ["0"], "page keys stay"
    threw = page.evaluate(
        "() => { try { window.robodynLab.setUrlKeys({step: 'forward.vd.1'}); return false; }"
        " catch (e) { return String(e.message); } }"
    )
    assert threw and "step" in threw


def test_the_mode_api_is_what_static_readme_documents(page):
    """A mode may use exactly the members of labApi; static/README.md lists them all, and only them."""
    readme = (Path(__file__).resolve().parents[2] / "static" / "README.md").read_text("utf-8")
    table = readme.split("| member | what |", 1)[1].split("\n\n", 1)[0]
    documented = set(re.findall(r"^\| `(\w+)", table, flags=re.M))
    open_lab(page, "/lab/lecture-2link")
    settled(page)
    members = set(page.evaluate("() => Object.keys(window.robodynLab)"))
    assert members == documented


def test_joint_variable_symbols(page):
    """θ for revolute joints, d for the prismatic one (Stanford arm joint 3), in both languages."""
    open_lab(page, "/lab/stanford-arm?lang=en")
    settled(page)
    syms = page.locator(".kind-q .sym").all_inner_texts()
    assert [s.split()[0] for s in syms] == ["θ", "θ", "d", "θ", "θ", "θ"]
    page.click('[data-lang-button="de"]')
    page.wait_for_function("() => document.documentElement.lang === 'de'")
    assert page.locator(".kind-qdd .sym").nth(2).inner_text().split()[0] == "d"
