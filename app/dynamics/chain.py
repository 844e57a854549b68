"""The robot model in the lecture's form: a serial chain of links in standard-DH-like frames.

Conventions (the lecture, "Robotermodellierung IV", Newton–Euler section):

* Frame {0} is fixed to the base; frame {i} (i = 1 … n) is fixed to link i at its *distal* end, so
  that joint i+1 turns about (or slides along) an axis through the origin of frame {i}. For a DH robot
  that axis is ⁱe_zi; for a URDF robot it is the joint's own axis ``axis[i]`` expressed in {i}.
* Frame {i} seen from frame {i-1} is ``ⁱ⁻¹_iT(q_i) = J_i(q_i) · F_i``: first the joint motion ``J_i``
  (a rotation about, or a translation along, ``axis[i-1]``), then a fixed transform ``F_i``
  (for standard DH: Rot_z(θ_offset)·Trans_z(d)·Trans_x(a)·Rot_x(α)).
* Frame {0} sits at ``T_base`` in the robot's root ("world") frame; the default gravity ``gravity`` is
  the gravitational acceleration in that root frame, m/s².
* Link i carries mass ``m_i`` (kg), centre of mass ⁱu_Ci (m, in frame {i}) and the inertia tensor
  ``ᶜⁱI`` about its centre of mass with the axes of frame {i} (kg·m²).

Units are SI throughout: m, rad, kg, s, N, N·m.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Literal

import numpy as np

JointType = Literal["revolute", "prismatic"]


class ModelError(ValueError):
    """A robot model that cannot be used; the message names the link or joint and what is wrong."""


@dataclass(frozen=True)
class Joint:
    """Joint i: connects link i-1 to link i, moves about/along ``axis`` (unit vector in frame {i-1}).

    ``lower``/``upper`` in rad (revolute) or m (prismatic); ``friction`` is the viscous coefficient
    R_ii (N·m·s/rad or N·s/m); ``armature`` is a reflected rotor inertia (kg·m² or kg) added on the
    diagonal of M(q) (zero unless a motor model is switched on).
    """

    name: str
    type: JointType
    axis: np.ndarray
    lower: float
    upper: float
    velocity: float = 10.0
    effort: float = 1000.0
    friction: float = 0.0
    armature: float = 0.0


@dataclass(frozen=True)
class Link:
    """Link i: mass (kg), ⁱu_Ci (m, frame {i}), ᶜⁱI (kg·m², about the centre of mass, axes of {i})."""

    name: str
    mass: float
    u_c: np.ndarray
    I_c: np.ndarray
    massless: bool = False


@dataclass
class Robot:
    """A serial robot: joints 1 … n, links 1 … n, fixed transforms F_1 … F_n, base pose, poses.

    ``pin_model`` is pinocchio's model of the same robot (built from the URDF itself for URDF robots,
    from the DH table for DH robots); it carries an operational frame ``frame_i`` for every lecture
    frame {i} (i = 0 … n) and ``com_i`` at every centre of mass, used by the viewer and as the oracle.
    """

    id: str
    name: str
    source: Literal["dh", "urdf"]
    joints: tuple[Joint, ...]
    links: tuple[Link, ...]
    F: np.ndarray  # (n, 4, 4): F_i, the fixed part of ⁱ⁻¹_iT
    T_base: np.ndarray  # (4, 4): pose of frame {0} in the root frame
    gravity: np.ndarray  # (3,): gravitational acceleration in the root frame, m/s²
    poses: dict[str, np.ndarray] = field(default_factory=dict)
    description: dict[str, str] = field(default_factory=dict)
    dh: list[dict] | None = None
    pin_model: object = None
    visual_model: object = None
    package_dirs: tuple[str, ...] = ()
    meta: dict = field(default_factory=dict)
    _packed: tuple | None = field(default=None, repr=False)

    @property
    def dof(self) -> int:
        return len(self.joints)

    @property
    def friction(self) -> np.ndarray:
        """Diagonal of R, the viscous friction matrix (N·m·s/rad or N·s/m)."""
        return np.array([j.friction for j in self.joints], dtype=float)

    @property
    def armature(self) -> np.ndarray:
        return np.array([j.armature for j in self.joints], dtype=float)

    @property
    def lower(self) -> np.ndarray:
        return np.array([j.lower for j in self.joints], dtype=float)

    @property
    def upper(self) -> np.ndarray:
        return np.array([j.upper for j in self.joints], dtype=float)

    @property
    def is_prismatic(self) -> np.ndarray:
        return np.array([j.type == "prismatic" for j in self.joints], dtype=bool)

    def packed(self) -> tuple:
        """Contiguous arrays for the Newton–Euler kernel (cached; the model is never mutated)."""
        if self._packed is None:
            n = self.dof
            kind = np.array([1 if j.type == "prismatic" else 0 for j in self.joints], dtype=np.int64)
            axis = np.ascontiguousarray([j.axis for j in self.joints], dtype=float).reshape(n, 3)
            RF = np.ascontiguousarray(self.F[:, :3, :3], dtype=float)
            pF = np.ascontiguousarray(self.F[:, :3, 3], dtype=float)
            mass = np.array([lk.mass for lk in self.links], dtype=float)
            u_c = np.ascontiguousarray([lk.u_c for lk in self.links], dtype=float).reshape(n, 3)
            I_c = np.ascontiguousarray([lk.I_c for lk in self.links], dtype=float).reshape(n, 3, 3)
            self._packed = (kind, axis, RF, pF, mass, u_c, I_c, self.armature)
        return self._packed

    def summary(self) -> dict:
        """The API's robot record: id, name, dof, joints (name, type, lower, upper)."""
        return {
            "id": self.id,
            "name": self.name,
            "dof": self.dof,
            "source": self.source,
            "joints": [
                {"name": j.name, "type": j.type, "lower": j.lower, "upper": j.upper} for j in self.joints
            ],
        }


def transform(R: np.ndarray | None = None, p=None) -> np.ndarray:
    """Homogeneous 4×4 transform from a rotation matrix and a translation (m)."""
    T = np.eye(4)
    if R is not None:
        T[:3, :3] = R
    if p is not None:
        T[:3, 3] = p
    return T


def rot_x(a: float) -> np.ndarray:
    c, s = np.cos(a), np.sin(a)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])


def rot_z(a: float) -> np.ndarray:
    c, s = np.cos(a), np.sin(a)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def rot_axis(axis: np.ndarray, angle: float) -> np.ndarray:
    """Rotation matrix about a unit ``axis`` by ``angle`` (rad), Rodrigues' formula."""
    k = np.asarray(axis, dtype=float)
    K = np.array([[0.0, -k[2], k[1]], [k[2], 0.0, -k[0]], [-k[1], k[0], 0.0]])
    return np.eye(3) + np.sin(angle) * K + (1.0 - np.cos(angle)) * (K @ K)


def joint_transform(joint: Joint, q: float) -> np.ndarray:
    """J_i(q_i): the joint's motion as a 4×4 transform in frame {i-1}."""
    if joint.type == "revolute":
        return transform(rot_axis(joint.axis, q))
    return transform(p=np.asarray(joint.axis) * q)


def frame_poses(robot: Robot, q: np.ndarray) -> np.ndarray:
    """Poses ⁰T_i of the lecture frames {0} … {n} in the root frame, shape (n+1, 4, 4)."""
    out = np.empty((robot.dof + 1, 4, 4))
    T = robot.T_base.copy()
    out[0] = T
    for i, joint in enumerate(robot.joints):
        T = T @ joint_transform(joint, float(q[i])) @ robot.F[i]
        out[i + 1] = T
    return out
