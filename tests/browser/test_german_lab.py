"""The German lab speaks German: every built-in robot, every mode tab, no known English word or phrase
in the visible text. Proper names stay (robot models, Newton–Euler, Lagrange, Computed-Torque); the 3D
view's iframe (viser's own chrome) is not part of the page's text and is checked with the viewer."""

from __future__ import annotations

import re

import pytest

from .helpers import open_lab, settled

pytestmark = pytest.mark.browser

ROBOTS = ["lecture-2link", "pendulum", "planar-3r", "scara", "puma560", "stanford-arm", "ur5", "panda"]
#: English words (and the robots' and poses' English names) that a German page must not show
ENGLISH = (
    "the and of with joint joints torque torques reset play speed stretched hanging lecture mass matrix "
    "inertial gravity friction loading copy present fit side top front step forward backward next "
    "previous ready running paused random poses units model tool load energy evaluate symbolic frame "
    "frames vectors parts show hide angle angles wrap stop error value unit source target gain gains "
    "settings connected scale legend zero elbow upright folded pick home extended retracted reach "
    "tilted horizontal view time is to from back shortcuts sequence print download save planar "
    "pendulum two-link three-link arm's robot robots has needs limited"
).split()
WORD = re.compile(r"(?<![\w-])(" + "|".join(map(re.escape, ENGLISH)) + r")(?![\w-])", re.I)
#: names that are the same in both languages
PROPER = [
    "Franka Emika Panda",
    "Unimation Puma 560",
    "Universal Robots UR5",
    "Computed-Torque",
    "Link kopieren",
]

READY = {
    "ne": "#mode-ne .ne-in-table tbody tr",
    "sim": "#mode-sim[data-sim-ready]:not([data-sim-pending])",
    "lagrange": "[data-lg-math='tau'], [data-lg-refusal]:not([hidden])",
    "traj": "#mode-traj[data-traj-status='done'] [data-peak-joint]",
}


def english_in(text: str) -> list[str]:
    for name in PROPER:
        text = text.replace(name, " ")
    return sorted({m.group(0) for m in WORD.finditer(text)})


def test_the_word_list_finds_english():
    """What the lab showed before the robot files had German names."""
    found = set(english_in("Lecture two-link arm · stretched · hanging · Joint torques"))
    assert found == {"Lecture", "two-link", "stretched", "hanging", "Joint", "torques"}
    assert english_in("Zwei-Gelenk-Arm der Vorlesung · gestreckt · hängend · Stellmomente") == []
    assert english_in("Franka Emika Panda · Computed-Torque-Regelung") == []


def test_no_english_in_the_german_lab(page):
    page.set_viewport_size({"width": 1366, "height": 768})
    found = {}
    for rid in ROBOTS:
        open_lab(page, f"/lab/{rid}?lang=de")
        settled(page)
        for mode in ("live", "ne", "sim", "lagrange", "traj"):
            page.click(f'#mode-tabs [data-mode="{mode}"]')
            if mode in READY:
                page.wait_for_selector(READY[mode], timeout=60_000)
            else:
                settled(page)
            page.wait_for_timeout(150)
            words = english_in(page.evaluate("() => document.body.innerText"))
            if words:
                found[f"{rid}/{mode}"] = words
    assert found == {}
    assert not page.js_errors
