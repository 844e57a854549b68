"""The one notation table (static/notation.json): complete, consistent, and what README and the API say."""

from __future__ import annotations

import json
import re
from pathlib import Path

import numpy as np

from app import notation
from app.dynamics.library import builtin_robot

ROOT = Path(__file__).resolve().parents[1]


def test_readme_notation_table_is_the_generated_one():
    readme = (ROOT / "README.md").read_text(encoding="utf-8")
    assert notation.markdown_table() in readme


def test_every_quantity_and_part_is_complete():
    hexcol = re.compile(r"^#[0-9a-f]{6}$")
    for q in notation.QUANTITIES.values():
        assert hexcol.match(q.colour), q.key
        assert q.name["de"] and q.name["en"], q.key
        assert q.unit and q.tex_base in q.tex, q.key
    for p in notation.PARTS.values():
        assert hexcol.match(p.colour), p.key
        assert p.label["de"] and p.label["en"] and p.tex, p.key
    assert set(notation.DEFAULT_PARTS) <= set(notation.PART_ORDER)
    assert notation.PART_ORDER[0] == "total" and notation.PARTS["total"].message_key == "tau"
    orders = [notation.QUANTITIES[k].order for k in notation.FORWARD]
    assert orders == sorted(orders) and len(set(orders)) == len(orders)


def test_symbols_follow_the_lecture():
    assert notation.symbol_tex("omega", 1) == r"{}^{1}\vec\omega_{1}"
    assert notation.symbol_tex("f_c", 3) == r"{}^{3}\vec f_{C_{3}}"
    assert notation.symbol_tex("tau", 0) == r"\tau_{1}"
    assert notation.symbol_plain("n", 0) == "⁰n₀"
    assert notation.symbol_plain("tau", 0) == "τ₁"
    assert notation.name("tau", "de", 1, prismatic=True).startswith("Gelenkkraft τ₂")
    assert notation.generic_symbol("vd_c") == "ⁱv̇_Ci"


def test_api_trace_uses_the_table_order():
    """The /rnea step records carry exactly the table's forward and backward quantities, in its order."""
    from fastapi.testclient import TestClient

    from app.api.app import create_app
    from app.api.settings import Settings

    robot = builtin_robot("planar-3r")
    n = robot.dof
    with TestClient(create_app(Settings(viewer=False))) as client:
        body = {"q": list(np.linspace(0.1, 0.3, n)), "qd": [0.2] * n, "qdd": [0.1] * n}
        r = client.post("/api/robots/planar-3r/rnea", json=body)
    assert r.status_code == 200, r.text
    steps = r.json()["steps"]
    fwd = [s for s in steps if s["pass"] == "forward"]
    bwd = [s for s in steps if s["pass"] == "backward"]
    assert [s["index"] for s in fwd] == list(range(1, n + 1))
    assert [s["index"] for s in bwd] == list(range(n - 1, -1, -1))
    assert all(tuple(s["quantities"]) == notation.FORWARD for s in fwd)
    assert all(tuple(s["quantities"]) == notation.BACKWARD for s in bwd)


def test_browser_reader_reads_the_same_file():
    js = (ROOT / "static" / "js" / "notation.js").read_text(encoding="utf-8")
    assert '"/static/notation.json"' in js
    data = json.loads((ROOT / "static" / "notation.json").read_text(encoding="utf-8"))
    assert [q["key"] for q in data["quantities"]] == list(notation.QUANTITIES)
