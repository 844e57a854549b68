"""pinocchio models for lecture-form robots, and the lecture frames {0} … {n} added as pinocchio frames.

pinocchio's joint frame i is frame {i-1} moved by the joint motion J_i(q_i) (same origin, on the axis
of joint i); the lecture frame {i} is that joint frame followed by F_i. So the model is
``jointPlacement_1 = T_base``, ``jointPlacement_{i+1} = F_i`` and link i's inertia, given in {i}, is
moved into joint frame i by F_i.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from .chain import Robot

_AXES = {
    ("revolute", 0): pin.JointModelRX,
    ("revolute", 1): pin.JointModelRY,
    ("revolute", 2): pin.JointModelRZ,
    ("prismatic", 0): pin.JointModelPX,
    ("prismatic", 1): pin.JointModelPY,
    ("prismatic", 2): pin.JointModelPZ,
}


def joint_model(jtype: str, axis: np.ndarray):
    """pinocchio joint model for a revolute/prismatic joint about/along a unit ``axis``."""
    for k in range(3):
        e = np.zeros(3)
        e[k] = 1.0
        if np.allclose(axis, e, atol=1e-15):
            return _AXES[(jtype, k)]()
    if jtype == "revolute":
        return pin.JointModelRevoluteUnaligned(np.asarray(axis, dtype=float))
    return pin.JointModelPrismaticUnaligned(np.asarray(axis, dtype=float))


def build_pin_model(robot: Robot) -> pin.Model:
    """pinocchio model of a lecture-form robot (used for DH robots), with lecture frames added."""
    model = pin.Model()
    model.name = robot.id
    parent = 0
    placement = pin.SE3(robot.T_base)
    for i, (joint, link) in enumerate(zip(robot.joints, robot.links, strict=True)):
        jid = model.addJoint(
            parent,
            joint_model(joint.type, joint.axis),
            placement,
            joint.name,
            np.array([joint.effort]),
            np.array([joint.velocity]),
            np.array([joint.lower]),
            np.array([joint.upper]),
        )
        Fi = robot.F[i]
        com_joint = Fi[:3, :3] @ link.u_c + Fi[:3, 3]
        I_joint = Fi[:3, :3] @ link.I_c @ Fi[:3, :3].T
        model.appendBodyToJoint(jid, pin.Inertia(link.mass, com_joint, I_joint), pin.SE3.Identity())
        model.armature[jid - 1] = joint.armature
        model.damping[jid - 1] = joint.friction
        placement = pin.SE3(Fi)
        parent = jid
    model.gravity.linear = np.asarray(robot.gravity, dtype=float)
    add_lecture_frames(model, robot)
    return model


def add_lecture_frames(model: pin.Model, robot: Robot) -> None:
    """Add operational frames ``frame_0`` … ``frame_n`` (lecture frames) and ``com_1`` … ``com_n``.

    Assumes pinocchio joint i (1-based) is the robot's joint i and that joint 1 hangs off the universe.
    """
    model.addFrame(pin.Frame("frame_0", 0, pin.SE3(robot.T_base), pin.FrameType.OP_FRAME))
    for i, link in enumerate(robot.links, start=1):
        Fi = pin.SE3(robot.F[i - 1])
        model.addFrame(pin.Frame(f"frame_{i}", i, Fi, pin.FrameType.OP_FRAME))
        model.addFrame(pin.Frame(f"com_{i}", i, Fi * pin.SE3(np.eye(3), link.u_c), pin.FrameType.OP_FRAME))
