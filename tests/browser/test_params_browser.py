"""The robot's parameter table in the lab: the DH rows and link parameters a student redoes an example
with, as GET /api/robots/{id} sends them (issue 15)."""

from __future__ import annotations

import math

import pytest

from .helpers import open_lab, settled

pytestmark = pytest.mark.browser


def _num(text: str) -> float:
    return float(text.replace("\u2212", "-").replace(",", "."))


@pytest.mark.parametrize("lang", ["en", "de"])
def test_dh_table_and_link_parameters_are_shown(page, api, shot, lang):
    status, robot = api("GET", "/api/robots/stanford-arm")
    assert status == 200 and robot["dh"], robot
    open_lab(page, f"/lab/stanford-arm?lang={lang}")
    settled(page)
    button = page.locator("#robot-params")
    assert button.inner_text().strip() == {"en": "DH table", "de": "DH-Tabelle"}[lang]
    assert page.locator("#robot-params-pop").is_hidden()
    button.click()
    pop = page.locator("#robot-params-pop")
    assert pop.is_visible()
    for i, row in enumerate(robot["dh"]):
        a = _num(pop.locator(f'td[data-param="a"][data-link="{i}"]').inner_text())
        alpha = _num(pop.locator(f'td[data-param="alpha"][data-link="{i}"]').inner_text())
        assert a == pytest.approx(row["a"], abs=5e-4)
        assert alpha == pytest.approx(math.degrees(row["alpha"]), abs=5e-3)
        d = pop.locator(f'td[data-param="d"][data-link="{i}"]').inner_text()
        if row["joint"] == "prismatic":
            assert d == f"d{i + 1}"  # the joint variable, not a number
        else:
            assert _num(d) == pytest.approx(row["d"], abs=5e-4)
    for i, link in enumerate(robot["links"]):
        m = _num(pop.locator(f'td[data-param="mass"][data-link="{i}"]').inner_text())
        assert m == pytest.approx(link["mass"], abs=5e-4)
    shot(page, f"params-{lang}")
    page.keyboard.press("Escape")
    assert pop.is_hidden()


def test_urdf_robot_has_link_parameters_without_dh(page, api):
    status, robot = api("GET", "/api/robots/panda")
    assert status == 200 and robot.get("dh") is None and len(robot["links"]) == 7
    open_lab(page, "/lab/panda?lang=en")
    settled(page)
    page.locator("#robot-params").click()
    pop = page.locator("#robot-params-pop")
    assert pop.locator('td[data-param="alpha"]').count() == 0
    assert _num(pop.locator('td[data-param="mass"][data-link="0"]').inner_text()) == pytest.approx(
        robot["links"][0]["mass"], abs=5e-4
    )
