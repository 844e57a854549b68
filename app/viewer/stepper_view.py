"""Drawing one step of the Newton–Euler stepper on a :class:`~app.viewer.scene.RobotScene`.

The current equation's vector is drawn bold with a label at its anchor (frame origin i for ω, ω̇, v̇, f,
n; centre of mass i for v̇_C, f_C, n_C); the earlier results of the same pass stay, faint; the link being
computed is highlighted (forward step i: link i; backward step i: link i+1, the body cut free).
Arrow lengths are scaled per quantity so that the largest of its kind is 30 % of the robot's size.
"""

from __future__ import annotations

import numpy as np

#: one colour per quantity of the recursion (the stepper panel uses the same, sent with each reply)
QUANTITY_COLOURS = {
    "omega": "#6a3d9a", "omegad": "#b15928", "vd": "#1b9e77", "vd_c": "#66a61e",
    "f_c": "#e6550d", "n_c": "#d62728", "f": "#e6550d", "n": "#d62728", "tau": "#222222",
}
UNIT_TEXT = {"omega": "rad/s", "omegad": "rad/s²", "vd": "m/s²", "vd_c": "m/s²", "f_c": "N",
             "n_c": "N·m", "f": "N", "n": "N·m"}
_SUP = str.maketrans("0123456789", "⁰¹²³⁴⁵⁶⁷⁸⁹")
_SUB = str.maketrans("0123456789", "₀₁₂₃₄₅₆₇₈₉")
_NAMES = {"omega": "ω{i}", "omegad": "ω̇{i}", "vd": "v̇{i}", "vd_c": "v̇C{i}", "f_c": "fC{i}",
          "n_c": "nC{i}", "f": "f{i}", "n": "n{i}"}


def label_text(eq: dict) -> str:
    """A plain-text label such as '¹v̇₁ = (1.899, 9.872, 0) m/s²' (viser labels cannot render TeX)."""
    i, q = eq["index"], eq["quantity"]
    if q == "tau":
        return f"τ{str(i + 1).translate(_SUB)} = {eq['result']['value']:.4g} {eq['result']['unit']}"
    name = _NAMES[q].format(i=str(i).translate(_SUB))
    vals = ", ".join(f"{x:.4g}" for x in eq["result"]["value"])
    return f"{str(i).translate(_SUP)}{name} = ({vals}) {UNIT_TEXT[q]}"


def _faint(hex_colour: str, amount: float = 0.65) -> tuple[float, float, float]:
    rgb = np.array([int(hex_colour[k:k + 2], 16) / 255 for k in (1, 3, 5)])
    return tuple(float(x) for x in rgb + (1.0 - rgb) * amount)


def draw_step(scene, robot, equations: list[dict], step: int) -> dict:
    """Draw ``equations[step]`` and the earlier results of its pass; returns what was drawn."""
    eq = equations[step]
    size = float(getattr(scene, "size", 1.0))
    refs: dict[str, float] = {}
    for e in equations:
        v = e.get("vector_world")
        if v is not None:
            refs[e["quantity"]] = max(refs.get(e["quantity"], 0.0), float(np.linalg.norm(v)))
    scene.clear_vectors()
    drawn = {}
    same_pass = [k for k, e in enumerate(equations) if e["pass"] == eq["pass"] and k <= step]
    for k in same_pass:
        e = equations[k]
        v = e.get("vector_world")
        if v is None:
            continue
        ref = refs.get(e["quantity"], 0.0)
        vec = np.asarray(v, dtype=float)
        length = 0.3 * size * np.linalg.norm(vec) / ref if ref > 1e-12 else 0.0
        direction = vec / np.linalg.norm(vec) if np.linalg.norm(vec) > 1e-12 else np.zeros(3)
        current = k == step
        colour = QUANTITY_COLOURS[e["quantity"]]
        name = f"step-{k}"
        scene.show_vector(name, e["anchor_world"], direction * length,
                          colour=colour if current else _faint(colour),
                          label=label_text(e) if current else None)
        drawn[name] = {"quantity": e["quantity"], "index": e["index"], "current": current}
    link = eq["index"] if eq["pass"] == "forward" else eq["index"] + 1
    try:
        scene.set_highlight(link)
    except ValueError:  # a link without geometry: nothing to tint
        scene.set_highlight(None)
    return drawn
