"""Many arrows as two viser nodes: one line-segments node (the shafts) and one batched cone mesh (heads).

Geometry from :func:`app.viewer.overlays.arrow_geometry`; positions in the parent node's frame (m).
"""

from __future__ import annotations

import numpy as np
import trimesh

from .overlays import arrow_geometry, quat_z_to


class Arrows:
    """N arrows under the scene node ``name`` (shafts ``name/shafts``, heads ``name/heads``), one colour
    each (``colours`` (N, 3), RGB in 0 … 1); sizes in m."""

    def __init__(
        self,
        scene,
        name: str,
        colours: np.ndarray,
        *,
        thickness: float,
        head_radius: float,
        head_length: float,
        visible: bool = True,
    ):
        colours = np.asarray(colours, dtype=float).reshape(-1, 3)
        self.count = len(colours)
        self.head_length = head_length
        self.starts = self.vectors = np.zeros((self.count, 3))
        self.group = scene.add_frame(name, show_axes=False, visible=visible)
        self.lines = scene.add_line_segments(
            f"{name}/shafts",
            np.zeros((self.count, 2, 3)),
            np.repeat(colours[:, None, :], 2, axis=1),
            thickness=thickness,
        )
        cone = trimesh.creation.cone(radius=head_radius, height=head_length, sections=16)
        self.heads = scene.add_batched_meshes_simple(
            f"{name}/heads",
            cone.vertices,
            cone.faces,
            batched_wxyzs=np.tile([1.0, 0.0, 0.0, 0.0], (self.count, 1)),
            batched_positions=np.zeros((self.count, 3)),
            batched_scales=np.zeros(self.count),
            batched_colors=np.round(colours * 255).astype(np.uint8),
            lod="off",
            cast_shadow=False,
            receive_shadow=False,
        )

    def set(self, starts: np.ndarray, vectors: np.ndarray, send: bool = True) -> None:
        """Arrow k from ``starts[k]`` to ``starts[k] + vectors[k]`` (in the parent node, m); the head's
        tip at the end. ``send=False`` only remembers them (for hidden arrows: no messages)."""
        self.starts, self.vectors = np.array(starts, dtype=float), np.array(vectors, dtype=float)
        if not send:
            return
        bases, direction, head = arrow_geometry(self.starts, self.vectors, self.head_length)
        self.lines.points = np.stack([self.starts, bases], axis=1)
        self.heads.batched_positions = bases
        self.heads.batched_wxyzs = quat_z_to(direction)
        self.heads.batched_scales = head / self.head_length
