"""The start page: robot cards, language switch, adding a robot (DH table and URDF)."""

from __future__ import annotations

import json

import pytest

from .helpers import assert_numbers_match, numbers, open_lab, request_for, settled

pytestmark = pytest.mark.browser

BAD_URDF = """<robot name="broken">
  <link name="base"/>
  <link name="arm"><inertial><mass value="-1"/>
    <inertia ixx="1" iyy="1" izz="1" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="j1" type="revolute"><parent link="base"/><child link="arm"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
</robot>"""


def test_start_page_lists_the_robots(page, api, shot):
    status, robots = api("GET", "/api/robots")
    assert status == 200 and robots
    page.goto("/?lang=en")
    page.locator(".robot-card").first.wait_for()
    cards = page.locator("#robot-grid .robot-card")
    assert cards.count() == len(robots)
    for r in robots:
        card = page.locator(f'#robot-grid .robot-card[data-robot="{r["id"]}"]')
        assert card.locator(".robot-name").inner_text() == r["name"]
        symbols = "".join("P" if j["type"] == "prismatic" else "R" for j in r["joints"])
        assert card.locator(".types").inner_text() == symbols
        assert card.locator(".ji svg").count() == r["dof"]
        assert card.get_attribute("href") == f"/lab/{r['id']}"
    assert page.locator("h1").inner_text() == "RoboDyn Lab"
    assert page.locator("#equation .katex").count() == 1, "KaTeX renders offline from static/vendor"
    lessons_ok = api("GET", "/api/lessons")[0] == 200
    assert page.locator("#lessons-link").is_visible() == lessons_ok
    page.wait_for_timeout(300)  # descriptions arrive after the list
    shot(page, "start", full_page=True)
    # a card leads to the lab
    page.locator('#robot-grid .robot-card[data-robot="lecture-2link"]').click()
    page.wait_for_url("**/lab/lecture-2link")
    assert not page.js_errors


def test_language_switch_on_the_start_page(page):
    page.goto("/")
    page.locator(".robot-card").first.wait_for()
    assert page.locator("#robots-title").inner_text() == "Robots"
    page.click('[data-lang-button="de"]')
    page.wait_for_function("() => document.documentElement.lang === 'de'")
    assert page.locator("#robots-title").inner_text() == "Roboter"
    assert page.locator("#add-title").inner_text() == "Eigenen Roboter hinzufügen"
    assert "Freiheitsgrade" in page.locator(".robot-card .dof").first.inner_text()
    assert page.evaluate("localStorage.getItem('robodyn.lang')") == "de"
    page.reload()
    page.locator(".robot-card").first.wait_for()
    assert page.locator("#robots-title").inner_text() == "Roboter"
    page.goto("/?lang=en")  # ?lang= wins over the stored language, for this page only
    page.locator(".robot-card").first.wait_for()
    assert page.locator("#robots-title").inner_text() == "Robots"
    assert page.evaluate("localStorage.getItem('robodyn.lang')") == "de"


def test_add_a_dh_robot_and_open_its_lab(page, api, shot):
    page.goto("/?lang=en")
    page.locator(".robot-card").first.wait_for()
    page.fill("#dh-name", "Test arm")
    page.click("#dh-add-row")
    row3 = page.locator("#dh-table tbody tr").nth(2)
    row3.locator("select.dh-type").select_option("prismatic")
    page.click("#add-submit")
    ok = page.locator("#add-success")
    ok.wait_for(state="visible")
    assert "Test arm" in ok.inner_text() and "3 DoF" in ok.inner_text()
    stored = page.evaluate("JSON.parse(localStorage.getItem('robodyn.userRobots'))")
    assert len(stored) == 1 and stored[0]["id"].startswith("user-") and "dh" in stored[0]["definition"]
    card = page.locator(f'#mine-grid .robot-card[data-robot="{stored[0]["id"]}"]')
    assert card.locator(".types").inner_text() == "RRP"
    shot(page, "added", full_page=True)
    card.click()
    page.wait_for_url(f"**/lab/{stored[0]['id']}**")
    page.wait_for_function("() => window.__robodyn && window.__robodyn.lastRender", timeout=20_000)
    sent = settled(page)["lastSent"]
    status, expected = api("POST", f"/api/robots/{stored[0]['id']}/dynamics", request_for(sent))
    assert status == 200
    assert_numbers_match(numbers(page), expected)
    assert page.locator(".slider-row.kind-q .unit").nth(2).inner_text() == "m"
    assert not page.js_errors


def test_rejected_robots_show_the_servers_reason(page):
    page.goto("/?lang=en")
    page.locator(".robot-card").first.wait_for()
    # DH: a negative mass
    page.locator("#dh-table tbody tr").first.locator('[data-col="mass"]').fill("-2")
    page.click("#add-submit")
    err = page.locator("#add-error")
    err.wait_for(state="visible")
    assert "not accepted" in err.inner_text() and "mass" in err.inner_text().lower()
    # DH: not a number (caught in the page)
    page.locator("#dh-table tbody tr").first.locator('[data-col="a"]').fill("x")
    page.click("#add-submit")
    page.wait_for_function("() => document.querySelector('#add-error').textContent.includes(\"'x'\")")
    # URDF: the server's message names the link
    page.click('[data-tab="urdf"]')
    page.fill("#urdf-text", BAD_URDF)
    page.click("#add-submit")
    page.wait_for_function("() => document.querySelector('#add-error').textContent.includes('arm')")
    assert page.evaluate("localStorage.getItem('robodyn.userRobots')") in (None, "[]")


def test_forgotten_user_robot_is_sent_again(page, api):
    """After a server restart a user robot's id is unknown: the page re-POSTs the stored definition."""
    definition = {
        "dh": {
            "name": "Remembered arm",
            "links": [{"joint": "revolute", "a": 0.5, "mass": 2.0, "com": [-0.25, 0, 0]}],
        }
    }
    stale = [
        {
            "id": "user-000000000000",
            "name": "Remembered arm",
            "dof": 1,
            "joints": [],
            "definition": definition,
            "added": "2024-01-01T00:00:00Z",
        }
    ]
    page.goto("/?lang=en")
    page.evaluate(f"localStorage.setItem('robodyn.userRobots', {json.dumps(json.dumps(stale))})")
    open_lab(page, "/lab/user-000000000000")
    hook = settled(page)
    assert hook["lastRender"], "the lab works although the server had never seen this id"
    new_id = page.url.split("/lab/")[1].split("?")[0]
    assert new_id.startswith("user-") and new_id != "user-000000000000"
    assert page.locator("#robot-name").inner_text() == "Remembered arm"
    stored = page.evaluate("JSON.parse(localStorage.getItem('robodyn.userRobots'))")
    assert stored[0]["id"] == new_id and "user-000000000000" in stored[0]["previousIds"]
    assert api("GET", f"/api/robots/{new_id}")[0] == 200
