"""Colours of the torque parts for the viewer, from the notation table (:data:`app.notation.PARTS`).

``PART_COLORS[part]`` (in the table's order, :data:`app.notation.PART_ORDER`: total first) carries the
colour as the table's hex string and as an RGB tuple with channels in 0 … 1 (viser's float colours).

>>> PART_COLORS["gravity"].hex, PART_COLORS["gravity"].rgb
('#009e73', (0.0, 0.6196078431372549, 0.45098039215686275))
>>> to_rgb("#ff0000"), to_rgb((0, 128, 255)), to_rgb("gravity") == PART_COLORS["gravity"].rgb
((1.0, 0.0, 0.0), (0.0, 0.5019607843137255, 1.0), True)
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from app.notation import PART_ORDER, PARTS


class PartColor(NamedTuple):
    """One part's colour: ``hex`` as in notation.json (``#rrggbb``), ``rgb`` with channels in 0 … 1."""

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


def rgb_to_hex(rgb) -> str:
    """(r, g, b) in 0 … 1 → ``"#rrggbb"``."""
    return "#" + "".join(f"{round(255 * float(c)):02x}" for c in rgb)


def to_rgb(colour) -> tuple[float, float, float]:
    """A colour given as '#rrggbb', a part name, or an RGB tuple (0 … 1 floats or 0 … 255 ints)."""
    if isinstance(colour, str):
        if colour in PART_COLORS:
            return PART_COLORS[colour].rgb
        return hex_to_rgb(colour)
    c = np.asarray(colour, dtype=float).reshape(-1)
    if c.shape != (3,):
        raise ValueError(f"colour {colour!r}: expected '#rrggbb' or 3 numbers")
    if np.issubdtype(np.asarray(colour).dtype, np.integer) or c.max() > 1.0:
        c = c / 255.0
    return (float(c[0]), float(c[1]), float(c[2]))


def faint(colour, amount: float = 0.65) -> tuple[float, float, float]:
    """``colour`` blended towards white by ``amount`` (0: unchanged, 1: white), RGB in 0 … 1."""
    rgb = np.asarray(to_rgb(colour))
    return tuple(float(x) for x in rgb + (1.0 - rgb) * amount)


PART_COLORS: dict[str, PartColor] = {
    k: PartColor(PARTS[k].colour, hex_to_rgb(PARTS[k].colour)) for k in PART_ORDER
}

U_NEXT_RGB = (0.09, 0.75, 0.81)  # ⁱu_{i+1}, tab:cyan
U_C_RGB = (0.74, 0.74, 0.13)  # ⁱu_Ci, tab:olive
HIGHLIGHT_RGB = (1.0, 0.84, 0.0)  # the tinted hull of the link being computed
