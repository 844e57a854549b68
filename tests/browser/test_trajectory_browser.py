"""The lab's trajectory mode (issue 15, item 2): a quintic move of the Panda, its plots and the table
of peak torques show exactly what POST /api/robots/{id}/trajectory answers; German too."""

from __future__ import annotations

import time

import pytest

from .helpers import open_lab

pytestmark = pytest.mark.browser


def poll(page, js: str, timeout: float = 20.0, arg=None):
    """Evaluate ``js`` until it is truthy (page.wait_for_function may be blocked by the page's CSP)."""
    end = time.monotonic() + timeout
    while True:
        v = page.evaluate(js, arg)
        if v:
            return v
        if time.monotonic() > end:
            raise AssertionError(f"timed out waiting for {js}")
        time.sleep(0.05)


DONE = "window.__robodynTraj && window.__robodynTraj.status === 'done'"
TAU_ITEM = 'document.querySelector(\'[data-plot="traj-tau"] [data-series="tau"]\')'


def runs(page) -> int:
    return page.evaluate(f"() => ({DONE} && window.__robodynTraj.runs) || 0")


def done_after(page, before: int):
    poll(
        page,
        f"n => {DONE} && window.__robodynTraj.runs > n",
        arg=before,
    )


def test_quintic_on_the_panda_shows_the_api_numbers(page, api, shot):
    _, robot = api("GET", "/api/robots/panda")
    open_lab(page, "/lab/panda?mode=traj")
    done_after(page, 0)
    assert page.locator('#mode-tabs [data-mode="traj"]').inner_text() == "Trajectory"
    page.select_option('[data-traj="kind"]', "quintic")
    page.select_option('[data-traj="from"]', "sliders")
    poses = list(robot["poses"])
    page.select_option('[data-traj="to"]', poses[-1])
    before = runs(page)
    page.fill('[data-traj="duration"]', "0.8")
    page.fill('[data-traj="samples"]', "151")
    page.locator('[data-traj="samples"]').dispatch_event("change")
    done_after(page, before)
    before = runs(page)
    page.click('[data-traj="run"]')
    done_after(page, before)
    req = page.evaluate("() => window.__robodynTraj.request")
    assert req["kind"] == "quintic" and req["duration"] == 0.8 and req["samples"] == 151
    assert req["q1"] == robot["poses"][poses[-1]]
    status, expected = api("POST", "/api/robots/panda/trajectory", req)
    assert status == 200
    # the plots hold every sample of the answer
    for plot in ("traj-q", "traj-tau", "traj-parts"):
        assert page.locator(f'[data-plot="{plot}"] .tplot-chart').get_attribute("data-points") == "151"
    poll(
        page,
        f"() => {TAU_ITEM}.dataset.count === '151'",
    )
    item = page.locator('[data-plot="traj-tau"] [data-series="tau"]')
    tau1 = expected["tau"][0]
    assert float(item.get_attribute("data-max")) == max(tau1)
    assert float(item.get_attribute("data-min")) == min(tau1)
    grav = page.locator('[data-plot="traj-parts"] [data-series="gravity"]')
    assert float(grav.get_attribute("data-last")) == expected["gravity"][0][-1]
    # the peak table: one row per joint, the API's numbers, over-limit rows marked
    rows = page.locator("[data-peak-joint]")
    assert rows.count() == robot["dof"] == len(expected["peaks"])
    for p in expected["peaks"]:
        row = page.locator(f'[data-peak-joint="{p["joint"]}"]')
        assert float(row.get_attribute("data-value")) == p["tau"]
        assert float(row.get_attribute("data-t")) == p["t"]
        assert (
            float(row.get_attribute("data-limit")) == p["limit"] == robot["joints"][p["joint"] - 1]["effort"]
        )
        assert row.get_attribute("data-over") == str(p["over"]).lower()
    # the URL carries the motion; another joint in the τ plot
    url = page.evaluate("() => location.search")
    assert "mode=traj" in url and "move=quintic" in url and "dur=0.8" in url and "n=151" in url
    page.select_option('[data-traj="joint"]', "2")
    poll(
        page,
        f"() => {TAU_ITEM}.dataset.max !== undefined",
    )
    poll(
        page,
        f"v => Number({TAU_ITEM}.dataset.max) === v",
        arg=max(expected["tau"][1]),
    )
    shot(page, "panda-quintic")
    # a sine per joint around the sliders' pose: the amplitudes, frequencies and phases as typed
    before = runs(page)
    page.select_option('[data-traj="kind"]', "sine")
    done_after(page, before)
    before = runs(page)
    page.fill('[data-traj="amplitude"][data-joint="1"]', "0.2")
    page.locator('[data-traj="amplitude"][data-joint="1"]').dispatch_event("change")
    done_after(page, before)
    req = page.evaluate("() => window.__robodynTraj.request")
    assert req["kind"] == "sine" and "q1" not in req and req["amplitude"][1] == 0.2
    assert req["frequency"] == [0.5 + 0.25 * i for i in range(robot["dof"])]
    _, expected = api("POST", "/api/robots/panda/trajectory", req)
    for p in expected["peaks"]:
        row = page.locator(f'[data-peak-joint="{p["joint"]}"]')
        assert float(row.get_attribute("data-value")) == p["tau"]
    assert page.locator('[data-traj="to"]').is_hidden()
    # the link reproduces the sine
    link = page.evaluate("() => location.pathname + location.search")
    assert "amp=0.3%2C0.2" in link or "amp=0.3,0.2" in link
    page.goto(link)
    poll(page, f"() => {DONE}")
    assert page.evaluate("() => window.__robodynTraj.request") == req
    assert not page.js_errors


def test_fast_move_is_over_the_limit_and_bad_input_is_shown_in_german(page, api, shot):
    open_lab(page, "/lab/lecture-2link?mode=traj&lang=de&move=cubic&to=elbow&dur=0.05")
    poll(page, "() => window.__robodynTraj && ['done', 'error'].includes(window.__robodynTraj.status)")
    assert page.locator('#mode-tabs [data-mode="traj"]').inner_text() == "Trajektorie"
    assert "Spitzenmomente" in page.locator(".traj-peaks caption").inner_text()
    req = page.evaluate("() => window.__robodynTraj.request")
    _, expected = api("POST", "/api/robots/lecture-2link/trajectory", req)
    over = [p["joint"] for p in expected["peaks"] if p["over"]]
    shown = page.evaluate(
        "() => [...document.querySelectorAll('tr.traj-over')].map(r => Number(r.dataset.peakJoint))"
    )
    assert shown == over and over, "a 50 ms cubic move exceeds a limit"
    assert "über der Grenze" in page.locator("tr.traj-over").first.inner_text()
    # T beyond 60 s: the server's message, visible, no exception
    page.fill('[data-traj="duration"]', "75")
    page.locator('[data-traj="duration"]').dispatch_event("change")
    poll(page, "() => window.__robodynTraj.status === 'error'")
    assert "duration" in page.locator("[data-traj-error]").inner_text()
    # decimal comma accepted
    page.fill('[data-traj="duration"]', "1,5")
    page.locator('[data-traj="duration"]').dispatch_event("change")
    poll(page, "() => window.__robodynTraj.status === 'done' && window.__robodynTraj.last.duration === 1.5")
    assert page.locator("[data-traj-error]").is_hidden()
    shot(page, "lecture-2link-de")
    assert not page.js_errors
