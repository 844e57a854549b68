"""The start page's DH form takes inertia tensors and friction (js/dh_form.js), not only point masses."""

from __future__ import annotations

import json

import numpy as np
import pytest

from .helpers import assert_numbers_match, numbers, request_for, settled

pytestmark = pytest.mark.browser

#: Ixx Iyy Izz Ixy Iyz Ixz (kg·m², Corke's order) and R_11 for joint 1 of the lecture example
TENSOR = {"Ixx": "0,02", "Iyy": "0,05", "Izz": "0.06", "Ixy": "0.001", "Iyz": "0", "Ixz": "-0.002"}
FRICTION = "0.4"


def test_dh_form_sends_inertia_tensor_and_friction(page, api, shot):
    page.goto("/?lang=en")
    page.locator(".robot-card").first.wait_for()
    page.click("#dh-example")
    page.fill("#dh-name", "Arm with tensors")
    row = page.locator("#dh-table tbody tr").first
    cell = row.locator("td.dh-extra")
    assert cell.locator("summary").inner_text() == "point mass"
    cell.locator("summary").click()
    for key, value in TENSOR.items():
        cell.locator(f'[data-extra="{key}"]').fill(value)  # a decimal comma is accepted
    cell.locator('[data-extra="friction"]').fill(FRICTION)
    assert "ᶜI given" in cell.locator("summary").inner_text()
    shot(page, "dh-extras", full_page=True)
    page.click("#add-submit")
    page.locator("#add-success").wait_for(state="visible")
    stored = json.loads(page.evaluate("localStorage.getItem('robodyn.userRobots')"))
    entry = next(e for e in stored if e["definition"]["dh"]["name"] == "Arm with tensors")
    link1, link2 = entry["definition"]["dh"]["links"]
    assert link1["inertia"] == [0.02, 0.05, 0.06, 0.001, 0.0, -0.002] and link1["friction"] == 0.4
    assert "inertia" not in link2 and "friction" not in link2, "an empty editor stays a point mass"
    # the server took them: friction in the robot, the tensor in M(q) (M₂₂ = m·(a/2)² + Izz of link 2 …)
    status, robot = api("GET", f"/api/robots/{entry['id']}")
    assert status == 200 and robot["friction"] == [0.4, 0.0]
    state = {"q": [0.3, 0.2], "qd": [1.0, 0.0], "qdd": [0.0, 0.0]}
    status, point = api("POST", "/api/robots/lecture-2link/dynamics", state)
    status2, with_tensor = api("POST", f"/api/robots/{entry['id']}/dynamics", state)
    assert status == status2 == 200
    M0, M1 = np.array(point["mass_matrix"]), np.array(with_tensor["mass_matrix"])
    np.testing.assert_allclose(M1 - M0, [[0.06, 0.0], [0.0, 0.0]], atol=1e-12)  # Izz of link 1 about z0
    assert with_tensor["friction"][0] == pytest.approx(0.4)
    # and the lab shows the same numbers
    page.goto(f"/lab/{entry['id']}?q=0.3,0.2&qd=1,0&units=rad")
    page.wait_for_function("() => window.__robodyn && window.__robodyn.lastRender", timeout=20_000)
    sent = settled(page)["lastSent"]
    status, expected = api("POST", f"/api/robots/{entry['id']}/dynamics", request_for(sent))
    assert status == 200
    assert_numbers_match(numbers(page), expected)


def test_dh_form_refuses_a_tensor_that_is_not_a_number_or_not_physical(page):
    page.goto("/?lang=en")
    page.locator(".robot-card").first.wait_for()
    cell = page.locator("#dh-table tbody tr").first.locator("td.dh-extra")
    cell.locator("summary").click()
    cell.locator('[data-extra="Ixx"]').fill("abc")
    page.click("#add-submit")
    page.wait_for_function("() => document.querySelector('#add-error').textContent.includes(\"'abc'\")")
    # a tensor no body can have (Izz > Ixx + Iyy): the server's reason is shown
    cell.locator('[data-extra="Ixx"]').fill("0.01")
    cell.locator('[data-extra="Iyy"]').fill("0.01")
    cell.locator('[data-extra="Izz"]').fill("0.5")
    page.click("#add-submit")
    page.wait_for_function("() => document.querySelector('#add-error').textContent.includes('triangle')")
