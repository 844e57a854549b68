"""Helpers for the browser tests: wait for renders, read the number cells, ask the API."""

from __future__ import annotations

import json
import math
from pathlib import Path

# the torque parts in display order and their key in a `dynamics` message, from the notation table
_NOTATION = json.loads((Path(__file__).resolve().parents[2] / "static" / "notation.json").read_text("utf-8"))
PARTS = tuple(p["key"] for p in sorted(_NOTATION["parts"], key=lambda p: p["order"]))
API_KEY = {p["key"]: p["message_key"] for p in _NOTATION["parts"]}

READ_NUMBERS = """() => {
  const out = {};
  for (const td of document.querySelectorAll('td[data-part][data-joint]')) {
    (out[td.dataset.part] ||= [])[Number(td.dataset.joint)] = [Number(td.dataset.value), td.textContent];
  }
  const M = [];
  for (const c of document.querySelectorAll('[data-part="mass_matrix"]')) {
    (M[Number(c.dataset.joint)] ||= [])[Number(c.dataset.col)] = Number(c.dataset.value);
  }
  out.mass_matrix = M;
  return out;
}"""


def open_lab(page, path: str) -> None:
    """Open a lab page and wait until its first answer is rendered (or reported as an error)."""
    page.goto(path)
    page.wait_for_function(
        "() => window.__robodyn && (window.__robodyn.lastRender || window.__robodyn.lastError)",
        timeout=20_000,
        polling=50,
    )


def settled(page, timeout: float = 10_000) -> dict:
    """Wait until the newest sent state is answered; return window.__robodyn."""
    page.wait_for_function(
        """() => { const h = window.__robodyn; if (!h || h.sentSeq == null) return false;
                   return (h.lastRender && h.lastRender.seq >= h.sentSeq)
                       || (h.lastError && h.lastError.seq >= h.sentSeq); }""",
        timeout=timeout,
        polling=20,  # not requestAnimationFrame: frames are slow while the software-WebGL viewer draws
    )
    return page.evaluate("() => window.__robodyn")


def numbers(page) -> dict:
    """{part: [(value, text) per joint]} and 'mass_matrix': [[...]] from the DOM."""
    return page.evaluate(READ_NUMBERS)


def slider(page, kind: str, joint: int):
    return page.locator(f'input[data-kind="{kind}"][data-joint="{joint}"]')


def request_for(sent: dict) -> dict:
    """The POST /dynamics body equivalent to a lab `state` message."""
    n = len(sent["q"])
    body = {"q": sent["q"], "qd": sent["qd"], "qdd": sent["qdd"], "tool_load": sent["tool_load"]}
    if not sent["gravity_on"]:
        body["gravity"] = [0.0, 0.0, 0.0]
    if not sent["friction_on"]:
        body["friction"] = [0.0] * n
    return body


def close(a: float, b: float, rtol: float = 1e-9) -> bool:
    return math.isfinite(a) and abs(a - b) <= rtol * max(1.0, abs(b))


def assert_numbers_match(shown: dict, expected: dict, rtol: float = 1e-9) -> None:
    """Every number cell equals the API's value (rtol relative, absolute below 1) and its text is
    that value rounded."""
    for part in PARTS:
        want = expected[API_KEY[part]]
        got = shown[part]
        assert len(got) == len(want), f"{part}: {len(got)} cells, API has {len(want)} joints"
        for i, ((value, text), w) in enumerate(zip(got, want, strict=True)):
            assert close(value, w, rtol), f"{part}[{i}]: page {value!r} != API {w!r}"
            shown_text = float(text.replace("\u2212", "-").replace(",", "."))  # German: decimal comma
            assert abs(shown_text - w) <= 0.0005 + 1e-12 * abs(w), f"{part}[{i}]: text {text!r} vs {w!r}"
    for i, row in enumerate(expected["mass_matrix"]):
        for j, w in enumerate(row):
            assert close(shown["mass_matrix"][i][j], w, rtol), f"M[{i}][{j}]"
