"""After a simulation the lab keeps working: the run stops at the joint limits (or wraps revolute
angles), shows the stop, and Live afterwards shows numbers for every built-in robot (issue 11: the
free run reached q₂ = 630°, Panda q₃ = 1506°, and Live turned every number into "–")."""

from __future__ import annotations

import math

import pytest

from .helpers import numbers, open_lab, settled

pytestmark = pytest.mark.browser

ROBOTS = ["lecture-2link", "pendulum", "planar-3r", "scara", "puma560", "stanford-arm", "ur5", "panda"]
SIM_SECONDS = 10.0


def sim_ready(page, timeout: float = 20_000) -> None:
    page.wait_for_selector("#mode-sim[data-sim-ready]:not([data-sim-pending])", timeout=timeout)


def test_live_after_a_10_s_simulation_of_every_robot_shows_numbers(page, api, shot):
    robots = {r["id"]: r for r in api("GET", "/api/robots")[1]}
    assert set(ROBOTS) == set(robots), "every built-in robot is in this test"
    for rid in ROBOTS:
        joints = robots[rid]["joints"]
        open_lab(page, f"/lab/{rid}?mode=sim&lang=de")
        sim_ready(page)
        page.select_option('[data-sim-setting="speed"]', "2")  # the page's fastest: 10 s take 5 s
        sim_ready(page)
        assert page.locator('[data-limits="stop"]').get_attribute("aria-pressed") == "true"
        page.click('[data-sim-action="play"]')
        page.wait_for_function(
            "t => Number(document.querySelector('[data-sim=\"t\"]').dataset.value) >= t",
            arg=SIM_SECONDS,
            polling=100,
            timeout=30_000,
        )
        page.click('[data-sim-action="pause"]')
        sim_ready(page)
        q = page.evaluate("() => window.robodynLab.state.q")
        for i, (v, j) in enumerate(zip(q, joints, strict=True)):
            assert j["lower"] - 1e-9 <= v <= j["upper"] + 1e-9, f"{rid}: q[{i}] = {v} outside its limits"
        if rid == "lecture-2link":  # zero torque from stretched: the arm falls onto a stop
            shot(page, "stop")
        page.click('#mode-tabs [data-mode="live"]')
        hook = settled(page)
        assert not (hook.get("lastError") and hook["lastError"]["seq"] >= hook["sentSeq"]), (
            f"{rid}: Live after the run: {hook['lastError']}"
        )
        shown = numbers(page)
        for part in ("total", "gravity", "inertial"):
            for i, (value, text) in enumerate(shown[part]):
                assert math.isfinite(value) and text.strip() not in ("–", "-", ""), (
                    f"{rid} {part}[{i}]: {text!r}"
                )
    assert not page.js_errors


def play_for(page, seconds: float) -> None:
    page.click('[data-sim-action="play"]')
    page.wait_for_function(
        "t => Number(document.querySelector('[data-sim=\"t\"]').dataset.value) >= t",
        arg=seconds,
        polling=100,
        timeout=20_000,
    )
    page.click('[data-sim-action="pause"]')
    sim_ready(page)


def test_the_end_stop_is_shown(page, shot):
    """SCARA's quill (prismatic joint 3) falls onto its stop within a fraction of a second."""
    open_lab(page, "/lab/scara?mode=sim&q=0,0,0.1,0&qd=0,0,0,0&lang=de")
    sim_ready(page)
    stop = page.locator('[data-sim="stop"]')
    assert stop.is_hidden()
    play_for(page, 1.0)
    assert stop.is_visible()
    assert stop.get_attribute("data-joints") == "3"
    assert stop.inner_text() == "Endanschlag: Gelenk 3"
    shot(page, "scara-stop")
    assert not page.js_errors


def test_wrap_keeps_a_turning_pendulum_in_one_turn(page):
    """Thrown upwards with 8 rad/s the pendulum goes over the top; wrapped, θ stays in [−π, π)."""
    open_lab(page, "/lab/pendulum?mode=sim&q=0&qd=8&fr=0")
    sim_ready(page)
    page.click('[data-limits="wrap"]')
    sim_ready(page)
    assert page.locator('[data-limits="wrap"]').get_attribute("aria-pressed") == "true"
    seen = []
    page.click('[data-sim-action="play"]')
    for _ in range(20):
        page.wait_for_timeout(100)
        seen.append(page.evaluate("() => window.robodynLab.state.q[0]"))
    page.click('[data-sim-action="pause"]')
    sim_ready(page)
    assert all(-math.pi <= q < math.pi for q in seen), seen
    assert page.locator('[data-sim="stop"]').is_hidden(), "a full-turn joint wraps: no stop"
    assert not page.js_errors
