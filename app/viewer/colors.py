"""Colours of the torque parts, read once from ``static/parts.json`` (the one place they are defined).

``PART_ORDER`` is the drawing and table order (total first); ``PART_COLORS[part]`` carries the colour
as the hex string of the JSON file and as an RGB tuple with channels in 0 … 1 (viser's float colours).

>>> PART_COLORS["gravity"].hex, PART_COLORS["gravity"].rgb
('#2ca02c', (0.17254901960784313, 0.6274509803921569, 0.17254901960784313))
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import NamedTuple

PARTS_JSON = Path(__file__).resolve().parents[2] / "static" / "parts.json"


class PartColor(NamedTuple):
    """One part's colour: ``hex`` as in parts.json (``#rrggbb``), ``rgb`` with channels in 0 … 1."""

    hex: str
    rgb: tuple[float, float, float]


def hex_to_rgb(hex_colour: str) -> tuple[float, float, float]:
    """``"#rrggbb"`` → (r, g, b) in 0 … 1."""
    h = hex_colour.strip().lstrip("#")
    if len(h) != 6:
        raise ValueError(f"colour {hex_colour!r}: expected '#rrggbb'")
    try:
        r, g, b = (int(h[k : k + 2], 16) / 255.0 for k in (0, 2, 4))
    except ValueError:
        raise ValueError(f"colour {hex_colour!r}: expected '#rrggbb' with hex digits") from None
    return (r, g, b)


def load_parts(path: Path = PARTS_JSON) -> tuple[tuple[str, ...], dict[str, PartColor], dict]:
    """Read the part order, colours and labels from ``parts.json``; fail if a part has no colour."""
    with path.open(encoding="utf-8") as fh:
        data = json.load(fh)
    order = tuple(data["order"])
    colours = data["colors"]
    missing = [p for p in order if p not in colours]
    if missing:
        raise ValueError(f"{path}: parts {missing} are in 'order' but have no entry in 'colors'")
    return order, {p: PartColor(colours[p], hex_to_rgb(colours[p])) for p in order}, data.get("labels", {})


PART_ORDER, PART_COLORS, PART_LABELS = load_parts()
