"""The viser adapter: robot geometry, torque overlays, lecture frames and trace vectors in a viser scene.

Imports viser, trimesh, numpy, pinocchio and :mod:`app.dynamics` only (nothing from ``app.api``).
"""

from .colors import PART_COLORS, PART_LABELS, PART_ORDER, PartColor
from .geometry import Piece, robot_pieces, robot_size
from .scene import RobotScene

__all__ = [
    "PART_COLORS",
    "PART_LABELS",
    "PART_ORDER",
    "PartColor",
    "Piece",
    "RobotScene",
    "robot_pieces",
    "robot_size",
]
