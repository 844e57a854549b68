"""The Newton–Euler stepper's drawings in a viser scene: named arrows with labels and a tinted link.

Arrows are given in the world frame (m; the caller scales forces or accelerations to lengths); the
highlight is a translucent hull of one link, slightly enlarged, hung on that link's joint node.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from app.dynamics.chain import Robot

from .arrows import Arrows
from .colors import HIGHLIGHT_RGB, rgb_to_hex, to_rgb
from .geometry import link_hull

#: the 3D labels' font size (viser's screen scale; its 1 ≈ 11 px is too small for a lecture hall), times
#: the scene's label scale (RobotScene.set_label_scale: the page's font scale); the scene's labels too
LABEL_SCREEN_SCALE = 1.6


class Trace:
    """Arrows under ``root`` (``root/{name}``) and highlight hulls under the joint nodes ``link_names``.

    Not thread-safe by itself: :class:`~app.viewer.scene.RobotScene` calls it under its lock.
    """

    def __init__(self, scene, root: str, link_names: Sequence[str], robot: Robot, size: float):
        self._scene, self._root, self._link_names = scene, root, list(link_names)
        self._robot, self._size = robot, size
        self._arrows: dict[
            str, tuple
        ] = {}  # name → ([Arrows, label node | None], origin, vector, rgb, label)
        self._hulls: dict[int, object] = {}
        self._highlight: tuple[int, tuple] | None = None
        self.label_scale = 1.0  # × the labels' normal size (RobotScene.set_label_scale)

    def show(self, name: str, origin, vector, colour="#9467bd", label: str | None = None) -> None:
        """Draw (or move) the arrow ``name`` from ``origin`` along ``vector`` (world, m)."""
        o = np.asarray(origin, dtype=float).reshape(3)
        v = np.asarray(vector, dtype=float).reshape(3)
        rgb = to_rgb(colour)
        key = "".join(c if c.isalnum() or c in "-_" else "_" for c in name) or "vector"
        entry = self._arrows.get(name)
        if entry is not None and entry[3] != rgb:  # a new colour: a new node (colours are fixed)
            entry[0][0].group.remove()
            entry = None
        if entry is None:
            L = self._size
            arrows = Arrows(
                self._scene,
                f"{self._root}/{key}",
                np.array([rgb]),
                thickness=0.007 * L,
                head_radius=0.016 * L,
                head_length=0.045 * L,
            )
            nodes = [arrows, None]
        else:
            nodes = entry[0]
        nodes[0].set(o[None], v[None])
        if label:
            if nodes[1] is None:
                nodes[1] = self._scene.add_label(
                    f"{self._root}/{key}/label",
                    label,
                    position=o + v,
                    anchor="bottom-left",
                    font_screen_scale=LABEL_SCREEN_SCALE * self.label_scale,
                )
            else:
                nodes[1].text = label
                nodes[1].position = o + v
        elif nodes[1] is not None:
            nodes[1].remove()
            nodes[1] = None
        self._arrows[name] = (nodes, o, v, rgb, label)

    def rescale(self) -> None:
        """The labels drawn so far at the current ``label_scale``."""
        for (_, label), *_ in self._arrows.values():
            if label is not None:
                label.font_screen_scale = LABEL_SCREEN_SCALE * self.label_scale

    def clear(self) -> None:
        """Remove every arrow."""
        for nodes, *_ in self._arrows.values():
            nodes[0].group.remove()
        self._arrows.clear()

    def highlight(self, link: int | None, colour=HIGHLIGHT_RGB) -> None:
        """Tint link ``link`` (0 = base, 1 … n); ``None`` clears. ValueError for a link that does not
        exist or has no visual geometry."""
        n = self._robot.dof
        if link is not None and not 0 <= int(link) <= n:
            raise ValueError(f"link {link} does not exist; robot '{self._robot.id}' has links 0 … {n}")
        for node in self._hulls.values():
            node.visible = False
        self._highlight = None
        if link is None:
            return
        link = int(link)
        rgb = to_rgb(colour)
        rgb255 = tuple(round(255 * c) for c in rgb)
        node = self._hulls.get(link)
        if node is None:
            hull = link_hull(self._robot, link)
            if hull is None:
                raise ValueError(f"link {link} of robot '{self._robot.id}' has no visual geometry")
            centre = hull.bounds.mean(axis=0)
            vertices = centre + 1.06 * (hull.vertices - centre)
            node = self._scene.add_mesh_simple(
                f"{self._link_names[link]}/highlight",
                vertices,
                hull.faces,
                color=rgb255,
                opacity=0.45,
                cast_shadow=False,
                receive_shadow=False,
            )
            self._hulls[link] = node
        node.color = rgb255  # viser casts assigned colours to int channels: send 0 … 255
        node.visible = True
        self._highlight = (link, rgb)

    def snapshot(self) -> dict:
        """``trace``: {name: origin, vector (world, m), colour, label}; ``highlight``: link and colour."""
        return {
            "trace": {
                name: {"origin": o.tolist(), "vector": v.tolist(), "colour": rgb_to_hex(c), "label": lab}
                for name, (_, o, v, c, lab) in self._arrows.items()
            },
            "highlight": None
            if self._highlight is None
            else {"link": self._highlight[0], "colour": rgb_to_hex(self._highlight[1])},
        }
