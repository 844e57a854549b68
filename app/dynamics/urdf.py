"""Robots from URDF, through pinocchio, with the lecture frames laid on the chain.

For a URDF robot the lecture frame {i} is pinocchio's joint frame i moved by the placement of joint
i+1 (so its origin lies on the axis of joint i+1, as in standard DH); frame {n} is joint frame n
itself; frame {0} is the placement of joint 1 in the URDF root frame. The joint axis ``axis[i]``
(in {i}) takes the place of ⁱe_zi.

The URDF text is checked and rewritten by :mod:`.urdf_tree` (safe parsing, the chain root → tip of a
tree, continuous and mimic joints, limits, meshes only inside the app's robot folders, inertias of the
links that move); pinocchio builds the model from the rewritten text and locks the joints off the chain
with ``buildReducedModel`` (their links stay as mass on the chain).
"""

from __future__ import annotations

import os
import re
import sys
import threading
from collections.abc import Mapping, Sequence
from pathlib import Path

import numpy as np
import pinocchio as pin

from .chain import Joint, Link, ModelError, Robot
from .pin_model import add_lecture_frames
from .urdf_tree import prepare_urdf
from .validate import MAX_DOF, check_inertia


def example_robot_data_share() -> Path:
    """The share folder of the ``example-robot-data`` wheel (it ships data, no Python module)."""
    for base in [sys.prefix, *sys.path]:
        for cand in (
            Path(base) / "cmeel.prefix" / "share",
            *Path(base).glob("lib/python*/site-packages/cmeel.prefix/share"),
        ):
            if (cand / "example-robot-data").is_dir():
                return cand
    raise ModelError("the example-robot-data package is not installed (pip install example-robot-data)")


#: One mesh loader for all robots: a mesh file is read once and shared by every reference to it (the
#: files lie inside the app's robot folders, so the cache is bounded); the lock serialises its use.
_MESH_LOADER = pin.coal.CachedMeshLoader() if hasattr(pin, "coal") else None
_MESH_LOCK = threading.Lock()

_UNIT = {"X": (1.0, 0.0, 0.0), "Y": (0.0, 1.0, 0.0), "Z": (0.0, 0.0, 1.0)}


def _axis_of(jm) -> tuple[str, np.ndarray]:
    """(type, unit axis in the joint frame) of a one-DOF pinocchio joint (RX…PZ, unaligned)."""
    short = jm.shortname()
    if re.fullmatch(r"JointModel[RP][XYZ]", short):
        return ("revolute" if short[10] == "R" else "prismatic"), np.array(_UNIT[short[-1]])
    if short in ("JointModelRevoluteUnaligned", "JointModelPrismaticUnaligned"):
        e = np.asarray(jm.extract().axis, dtype=float).copy()
        return ("revolute" if "Revolute" in short else "prismatic"), e / np.linalg.norm(e)
    raise ModelError(f"the joint kind {short[10:]} is not supported (revolute or prismatic only)")


def _pin_message(exc: Exception) -> str:
    """pinocchio/urdfdom's error text without source paths and C++ locations."""
    lines = [ln.strip() for ln in str(exc).splitlines()]
    errs = [ln[len("Error:") :].strip() for ln in lines if ln.startswith("Error:")]
    text = "; ".join(errs) or (lines[0] if lines else "")
    return re.sub(r"(/[\w.+-]+)+", "<path>", text)[:300]


def check_regular(robot: Robot, samples: int = 2) -> None:
    """Refuse a robot whose M(q) is singular (a joint that moves no mass), naming the joint.

    M(q) is evaluated with pinocchio's crba at ``samples`` seeded states within the joint limits; the
    robot is refused only if it is singular at all of them (a structural, not a pose-dependent,
    singularity)."""
    model = robot.pin_model
    data = model.createData()
    rng = np.random.default_rng(7)
    lo, hi = robot.lower, robot.upper
    worst = None
    for _ in range(samples):
        q = lo + (hi - lo) * rng.random(robot.dof)
        M = pin.crba(model, data, q)
        M = np.triu(M) + np.triu(M, 1).T
        if not np.all(np.isfinite(M)):
            raise ModelError("M(q) is not finite: a mass, inertia or length of the URDF is too large")
        w, V = np.linalg.eigh(M)
        if w[0] > 1e-12 * max(w[-1], 1e-300) and w[-1] > 0:
            return
        worst = V[:, 0]
    diag = np.diag(M)
    empty = np.flatnonzero(diag <= 1e-12 * max(float(diag.max()), 1e-300))
    k = int(empty[0]) if empty.size else int(np.argmax(np.abs(worst)))
    joint = robot.joints[k]
    raise ModelError(
        f"joint '{joint.name}' (joint {k + 1}) moves no mass: M(q) is singular; give the link "
        f"'{robot.links[k].name}' or a link beyond it a mass and inertia"
    )


def robot_from_pin(
    robot_id: str,
    name: str,
    model: pin.Model,
    visual_model=None,
    *,
    child_links: Sequence[str] | None = None,
    poses: Mapping[str, Sequence[float]] | None = None,
    package_dirs: Sequence[str] = (),
    description: Mapping[str, str] | None = None,
) -> Robot:
    """Lay the lecture frames on a serial pinocchio model and return the :class:`Robot`."""
    n = model.njoints - 1
    if n < 1:
        raise ModelError("the robot has no movable joint")
    if n > MAX_DOF:
        raise ModelError(f"the robot has {n} joints; at most {MAX_DOF} are supported")
    if model.nq != n or model.nv != n:
        raise ModelError("only one-degree-of-freedom joints (revolute or prismatic) are supported")
    joints, links, F = [], [], []
    for i in range(1, n + 1):
        if model.parents[i] != i - 1:
            raise ModelError(
                f"joint '{model.names[i]}' branches off joint '{model.names[model.parents[i]]}': "
                "only serial chains are supported"
            )
        jtype, axis = _axis_of(model.joints[i])
        joints.append(
            Joint(
                name=model.names[i],
                type=jtype,
                axis=axis,
                lower=float(model.lowerPositionLimit[i - 1]),
                upper=float(model.upperPositionLimit[i - 1]),
                velocity=float(model.velocityLimit[i - 1]),
                effort=float(model.effortLimit[i - 1]),
                friction=float(model.damping[i - 1]),
                armature=float(model.armature[i - 1]),
            )
        )
        Fi = model.jointPlacements[i + 1].homogeneous if i < n else np.eye(4)
        F.append(Fi)
        inertia = model.inertias[i]
        link_name = child_links[i - 1] if child_links else model.names[i]
        mass = float(inertia.mass)
        RF, pF = Fi[:3, :3], Fi[:3, 3]
        links.append(
            Link(
                name=link_name,
                mass=mass,
                u_c=RF.T @ (inertia.lever - pF),
                I_c=check_inertia(link_name, RF.T @ inertia.inertia @ RF, massless=True, mass=mass),
            )
        )
    T_base = model.jointPlacements[1].homogeneous
    robot = Robot(
        id=robot_id,
        name=name,
        source="urdf",
        joints=tuple(joints),
        links=tuple(links),
        F=np.array(F),
        T_base=T_base,
        gravity=np.array(model.gravity.linear, dtype=float),
        description=dict(description or {}),
        package_dirs=tuple(package_dirs),
    )
    lo, hi = robot.lower, robot.upper
    robot.poses = {}
    if np.all((lo <= 0) & (hi >= 0)):
        robot.poses["zero"] = np.zeros(n)
    for key, val in (poses or {}).items():
        q = np.asarray(val, dtype=float)
        if q.shape != (n,):
            raise ModelError(f"pose '{key}' must have {n} entries")
        robot.poses[str(key)] = q
    robot.poses.setdefault("middle", 0.5 * (lo + hi))
    model = model.copy() if hasattr(model, "copy") else model
    add_lecture_frames(model, robot)
    robot.pin_model = model
    robot.visual_model = visual_model
    return robot


def robot_from_urdf(
    robot_id: str,
    *,
    xml: str | None = None,
    path: str | os.PathLike | None = None,
    name: str | None = None,
    lock_joints: Mapping[str, float] | None = None,
    tip: str | None = None,
    poses: Mapping[str, Sequence[float]] | None = None,
    package_dirs: Sequence[str] | None = None,
    description: Mapping[str, str] | None = None,
    with_visuals: bool = True,
) -> Robot:
    """Load a URDF (text or file) as the serial chain root → ``tip`` (default: a tool-named link or
    the end of the longest chain), with ``lock_joints`` (name → rad or m) and every joint off the
    chain locked, and build the :class:`Robot`. Notes on what was decided (chain, locked joints,
    continuous ranges) go to ``robot.meta["notes"]``, lost geometry to ``robot.meta["warnings"]``."""
    if package_dirs is None:
        package_dirs = [str(example_robot_data_share())]
    base_dir = None
    if xml is None:
        if path is None:
            raise ModelError("robot_from_urdf needs xml text or a path")
        xml = Path(path).read_text(encoding="utf-8")
        base_dir = str(Path(path).resolve().parent)
    plan = prepare_urdf(xml, package_dirs, tip=tip, locked=lock_joints, base_dir=base_dir)
    try:
        model = pin.buildModelFromXML(plan.xml)
    except Exception as exc:  # pinocchio's parser raises plain RuntimeErrors
        raise ModelError(f"the URDF could not be read: {_pin_message(exc)}") from None
    visual = None
    if with_visuals:
        try:
            with _MESH_LOCK:
                visual = pin.buildGeomFromUrdfString(
                    model,
                    plan.xml,
                    pin.GeometryType.VISUAL,
                    package_dirs=list(package_dirs),
                    mesh_loader=_MESH_LOADER,
                )
        except Exception as exc:
            plan.warnings.append(f"the robot is shown without meshes: {_pin_message(exc)}")
    ids, q0 = [], pin.neutral(model)
    for jname, val in plan.locked.items():
        jid = model.getJointId(jname)
        ids.append(jid)
        q0[model.joints[jid].idx_q] = float(val)
    if ids:
        if visual is not None:
            model, visual = pin.buildReducedModel(model, visual, sorted(ids), q0)
        else:
            model = pin.buildReducedModel(model, sorted(ids), q0)
    child_links = [plan.child_link.get(model.names[i], model.names[i]) for i in range(1, model.njoints)]
    robot = robot_from_pin(
        robot_id,
        name or plan.name or robot_id,
        model,
        visual,
        child_links=child_links,
        poses=poses,
        package_dirs=package_dirs,
        description=description,
    )
    check_regular(robot)
    robot.meta.update(
        {
            "root": plan.root,
            "tip": plan.tip,
            "locked": dict(plan.locked),
            "notes": list(plan.notes),
            "warnings": list(plan.warnings),
        }
    )
    return robot
