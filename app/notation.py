"""The lecture's notation, read once from ``static/notation.json`` (the one place it is written).

Every quantity of the recursive Newton–Euler (ⁱω_i, ⁱω̇_i, ⁱv̇_i, ⁱv̇_Ci, ⁱf_Ci, ⁱn_Ci, ⁱf_i, ⁱn_i,
τ_{i+1}), the geometry of the trace (ⁱu_{i+1}, ⁱu_Ci, ⁱ_{i+1}R, ⁱe_zi) and every torque part (total,
inertial, Coriolis/centrifugal, gravity, friction, tool load) with its key (the code and API name), TeX,
plain-text symbol, frame, unit, colour, order and German/English names. The browser reads the same file
(``static/js/notation.js``). This module has no dependencies beyond the standard library, so every
layer (dynamics core, viewer, API, lessons) may import it.

>>> FORWARD, BACKWARD
(('omega', 'omegad', 'vd', 'vd_c', 'f_c', 'n_c'), ('f', 'n', 'tau'))
>>> symbol_tex("vd_c", 2)
'{}^{2}\\\\dot{\\\\vec v}_{C_{2}}'
>>> symbol_plain("vd_c", 1), symbol_plain("tau", 2), symbol_plain("omegad", 2)
('¹v̇C₁', 'τ₃', '²ω̇₂')
>>> unit("n_c"), unit("tau", prismatic=True)
('N·m', 'N')
>>> PART_ORDER
('total', 'inertial', 'coriolis', 'gravity', 'friction', 'tool')
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path
from typing import Literal

NOTATION_JSON = Path(__file__).resolve().parents[1] / "static" / "notation.json"

_SUP = str.maketrans("0123456789-", "⁰¹²³⁴⁵⁶⁷⁸⁹⁻")
_SUB = str.maketrans("0123456789-", "₀₁₂₃₄₅₆₇₈₉₋")


def sup(n: int | str) -> str:
    """Superscript digits: ``sup(12)`` → '¹²'."""
    return str(n).translate(_SUP)


def sub(n: int | str) -> str:
    """Subscript digits: ``sub(3)`` → '₃'."""
    return str(n).translate(_SUB)


@dataclass(frozen=True)
class Quantity:
    """One quantity of the recursion (a row of the notation table).

    ``tex`` holds the placeholders ``{i}`` (the record's index) and ``{next}`` (i + 1); ``frame`` is the
    frame the vector is expressed in, ``point`` where it acts (frame origin i, centre of mass C_i, joint).
    """

    key: str
    pass_: Literal["forward", "backward"]
    order: int
    tex: str
    tex_base: str
    plain: str
    centre: bool
    scalar: bool
    frame: str
    point: str
    unit: str
    unit_prismatic: str
    unit_tex: str
    colour: str
    name: dict[str, str]
    name_prismatic: dict[str, str]


@dataclass(frozen=True)
class Part:
    """One torque part: ``key`` in the lab and the overlays, ``message_key`` in /dynamics replies."""

    key: str
    message_key: str
    order: int
    colour: str
    tex: str
    label: dict[str, str]


def _load(path: Path = NOTATION_JSON) -> dict:
    with path.open(encoding="utf-8") as fh:
        return json.load(fh)


_DATA = _load()

QUANTITIES: dict[str, Quantity] = {
    q["key"]: Quantity(
        key=q["key"],
        pass_=q["pass"],
        order=int(q["order"]),
        tex=q["tex"],
        tex_base=q["tex_base"],
        plain=q["plain"],
        centre=bool(q.get("centre", False)),
        scalar=bool(q.get("scalar", False)),
        frame=q["frame"],
        point=q["point"],
        unit=q["unit"]["si"],
        unit_prismatic=q["unit"].get("si_prismatic", q["unit"]["si"]),
        unit_tex=q["unit"]["tex"],
        colour=q["colour"],
        name=dict(q["name"]),
        name_prismatic=dict(q.get("name_prismatic", q["name"])),
    )
    for q in _DATA["quantities"]
}
#: The forward quantities of link i in the lecture's order (also the order of the trace arrays).
FORWARD: tuple[str, ...] = tuple(
    k for k, q in sorted(QUANTITIES.items(), key=lambda kv: kv[1].order) if q.pass_ == "forward"
)
#: The backward quantities of frame i (τ is τ_{i+1}).
BACKWARD: tuple[str, ...] = tuple(
    k for k, q in sorted(QUANTITIES.items(), key=lambda kv: kv[1].order) if q.pass_ == "backward"
)
#: Geometry of the trace: ⁱu_{i+1}, ⁱu_Ci, ⁱ_{i+1}R, ⁱe_zi (key → row of the table).
GEOMETRY: dict[str, dict] = {g["key"]: g for g in _DATA["geometry"]}

PARTS: dict[str, Part] = {
    p["key"]: Part(p["key"], p["message_key"], int(p["order"]), p["colour"], p["tex"], dict(p["label"]))
    for p in sorted(_DATA["parts"], key=lambda p: p["order"])
}
#: Drawing and table order of the torque parts, total first.
PART_ORDER: tuple[str, ...] = tuple(PARTS)
#: The parts drawn when a lab opens.
DEFAULT_PARTS: tuple[str, ...] = tuple(_DATA["default_parts"])
#: Each part's dash pattern (on, off, … in units of arc length; () = solid): the second cue beside colour.
DASHES: dict[str, tuple[float, ...]] = {
    p["key"]: tuple(float(x) for x in p.get("dash", ())) for p in _DATA["parts"]
}
#: The joint variable: code name ``q``; symbol θ (revolute) / d (prismatic) as in the lecture.
JOINT_VARIABLE: dict = _DATA["joint_variable"]


def _fill(template: str, i: int) -> str:
    return template.replace("{next}", str(i + 1)).replace("{i}", str(i))


def symbol_tex(key: str, i: int) -> str:
    """The lecture's TeX symbol of quantity ``key`` with index ``i`` (backward ``tau`` at i is τ_{i+1})."""
    return _fill(QUANTITIES[key].tex, i)


def symbol_plain(key: str, i: int) -> str:
    """A plain-text symbol for labels and messages, e.g. ¹v̇C₁, ²f₂, τ₃ (for ``tau`` at index 2)."""
    q = QUANTITIES[key]
    if q.scalar:
        return f"{q.plain}{sub(i + 1)}"
    return f"{sup(i)}{q.plain}{'C' if q.centre else ''}{sub(i)}"


def unit(key: str, prismatic: bool = False) -> str:
    """The SI unit of quantity ``key`` as displayed (τ of a prismatic joint is a force, N)."""
    q = QUANTITIES[key]
    return q.unit_prismatic if prismatic else q.unit


def name(key: str, lang: str, i: int = 0, prismatic: bool = False) -> str:
    """The quantity's name in German (``de``) or English (``en``), with {next} and {sub} filled in."""
    q = QUANTITIES[key]
    text = (q.name_prismatic if prismatic else q.name)[lang]
    return text.replace("{next}", str(i + 1)).replace("{sub}", sub(i + 1))


def generic_symbol(key: str) -> str:
    """The symbol with the generic index i, as in the lecture's tables: ⁱω_i, ⁱv̇_Ci, τ_{i+1}, ⁱu_{i+1}."""
    if key in GEOMETRY:
        return GEOMETRY[key]["plain"]
    q = QUANTITIES[key]
    if q.scalar:
        return f"{q.plain}_{{i+1}}"
    return f"ⁱ{q.plain}_{'Ci' if q.centre else 'i'}"


def markdown_table() -> str:
    """README's notation table, generated from the JSON (a test holds README to it)."""
    rows = ["| symbol | code name | frame | unit |", "| --- | --- | --- | --- |"]
    for key, q in sorted(QUANTITIES.items(), key=lambda kv: (kv[1].pass_ != "forward", kv[1].order)):
        if q.scalar:
            where = q.frame.replace("{next}", "i+1")
            unit_text = f"{q.unit} or {q.unit_prismatic}" if q.unit != q.unit_prismatic else q.unit
        else:
            where = f"{q.frame}, at {'origin i' if q.point == 'origin' else 'the centre of mass C_i'}"
            unit_text = q.unit
        note = _DATA_BY_KEY[key].get("note", {}).get("en")
        if note:
            where += f" ({note})"
        rows.append(f"| {generic_symbol(key)} | `{key}` | {where} | {unit_text} |")
    for key, g in GEOMETRY.items():
        rows.append(f"| {g['plain']} | `{key}` | {g['frame']}: {g['name']['en']} | {g['unit']['si']} |")
    return "\n".join(rows)


_DATA_BY_KEY: dict[str, dict] = {q["key"]: q for q in _DATA["quantities"]}


if __name__ == "__main__":  # python -m app.notation  → README's notation table
    print(markdown_table())
