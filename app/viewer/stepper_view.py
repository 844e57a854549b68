"""Drawing one step of the Newton–Euler stepper on a :class:`~app.viewer.scene.RobotScene`.

The current equation's vector is drawn bold with a label at its anchor (frame origin i for ω, ω̇, v̇, f,
n; centre of mass i for v̇_C, f_C, n_C); the earlier results of the same pass stay, faint; the link being
computed is highlighted (forward step i: link i; backward step i: link i+1, the body cut free).
Arrow lengths (m, world frame) are scaled per quantity so that the largest of its kind is 30 % of the
robot's size. Symbols, units and colours come from the notation table (:mod:`app.notation`).

>>> label_text({"index": 1, "quantity": "vd", "result": {"value": [1.8994, 9.872, 0.0]}})
'¹v̇₁ = (1.899, 9.872, 0) m/s²'
>>> label_text({"index": 0, "quantity": "tau", "result": {"value": 0.5, "unit": "N"}})
'τ₁ = 0.5 N'
"""

from __future__ import annotations

import numpy as np

from app.notation import QUANTITIES, symbol_plain, unit

from .colors import faint


def label_text(eq: dict) -> str:
    """A plain-text label such as '¹v̇₁ = (1.899, 9.872, 0) m/s²' (viser labels cannot render TeX)."""
    i, q = eq["index"], eq["quantity"]
    if QUANTITIES[q].scalar:  # τ_{i+1}: N·m or N, as the equation record says
        return f"{symbol_plain(q, i)} = {eq['result']['value']:.4g} {eq['result']['unit']}"
    vals = ", ".join(f"{x:.4g}" for x in eq["result"]["value"])
    return f"{symbol_plain(q, i)} = ({vals}) {unit(q)}"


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
        colour = QUANTITIES[e["quantity"]].colour
        name = f"step-{k}"
        scene.show_vector(
            name,
            e["anchor_world"],
            direction * length,
            colour=colour if current else faint(colour),
            label=label_text(e) if current else None,
        )
        drawn[name] = {"quantity": e["quantity"], "index": e["index"], "current": current}
    link = eq["index"] if eq["pass"] == "forward" else eq["index"] + 1
    try:
        scene.set_highlight(link)
    except ValueError:  # a link without geometry: nothing to tint
        scene.set_highlight(None)
    return drawn
