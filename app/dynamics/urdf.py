"""Robots from URDF, through pinocchio, with the lecture frames laid on the chain.

For a URDF robot the lecture frame {i} is pinocchio's joint frame i moved by the placement of joint
i+1 (so its origin lies on the axis of joint i+1, as in standard DH); frame {n} is joint frame n
itself; frame {0} is the placement of joint 1 in the URDF root frame. The joint axis ``axis[i]``
(in {i}) takes the place of ⁱe_zi.

URDF text from users is untrusted: it is parsed with ``defusedxml`` (no DTDs, no entity expansion,
no external entities), its size and link count are bounded, mesh references must resolve inside the
app's own package folders, and inertias are checked before pinocchio sees the file.
"""

from __future__ import annotations

import os
import sys
from collections.abc import Mapping, Sequence
from pathlib import Path

import numpy as np
import pinocchio as pin
from defusedxml import ElementTree as SafeET
from defusedxml.common import DefusedXmlException

from .chain import Joint, Link, ModelError, Robot
from .pin_model import add_lecture_frames
from .validate import MAX_DOF, check_inertia, check_mass

MAX_URDF_BYTES = 2_000_000
MAX_LINKS = 200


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


def _floats(where: str, text: str | None, n: int, default: str) -> np.ndarray:
    try:
        v = np.array([float(x) for x in (text or default).split()])
    except ValueError:
        raise ModelError(f"{where}: expected {n} numbers, got {text!r}") from None
    if v.shape != (n,) or not np.all(np.isfinite(v)):
        raise ModelError(f"{where}: expected {n} finite numbers, got {text!r}")
    return v


def _resolve_mesh(filename: str, package_dirs: Sequence[str]) -> Path:
    """A mesh reference must be ``package://pkg/...`` resolving inside one of ``package_dirs``."""
    if not filename.startswith("package://"):
        raise ModelError(
            f"mesh '{filename}': only package:// references into the app's robot folders are allowed"
        )
    rel = filename[len("package://") :]
    for base in package_dirs:
        root = Path(base).resolve()
        cand = (root / rel).resolve()
        if cand.is_relative_to(root) and cand.is_file():
            return cand
    raise ModelError(f"mesh '{filename}' does not resolve inside the app's robot folders")


def check_urdf_text(xml: str, package_dirs: Sequence[str], locked: Sequence[str] = ()) -> None:
    """Structural and safety checks on URDF text before pinocchio parses it (``locked``: joints that
    will be locked, which may be mimic joints)."""
    if not isinstance(xml, str) or not xml.strip():
        raise ModelError("the URDF is empty")
    if len(xml.encode("utf-8", "replace")) > MAX_URDF_BYTES:
        raise ModelError(f"the URDF is larger than {MAX_URDF_BYTES // 1_000_000} MB")
    try:
        root = SafeET.fromstring(xml, forbid_dtd=True, forbid_entities=True, forbid_external=True)
    except DefusedXmlException as exc:
        raise ModelError(f"the URDF uses forbidden XML features (DTD or entities): {exc}") from None
    except SafeET.ParseError as exc:
        raise ModelError(f"the URDF is not well-formed XML: {exc}") from None
    if root.tag != "robot":
        raise ModelError(f"the URDF's root element must be <robot>, got <{root.tag}>")
    links = root.findall("link")
    joints = root.findall("joint")
    if not links:
        raise ModelError("the URDF has no <link>")
    if len(links) > MAX_LINKS or len(joints) > MAX_LINKS:
        raise ModelError(f"the URDF has {len(links)} links; at most {MAX_LINKS} are supported")
    for link in links:
        name = link.get("name", "?")
        inertial = link.find("inertial")
        if inertial is not None:
            mass_el = inertial.find("mass")
            check_mass(name, float("nan") if mass_el is None else _floats(
                f"link '{name}' <mass>", mass_el.get("value"), 1, "nan")[0], massless=True)
            ie = inertial.find("inertia")
            if ie is None:
                raise ModelError(f"link '{name}': <inertial> has no <inertia>")
            vals = {}
            for k in ("ixx", "ixy", "ixz", "iyy", "iyz", "izz"):
                vals[k] = _floats(f"link '{name}' <inertia {k}>", ie.get(k), 1, "0")[0]
            check_inertia(name, [[vals["ixx"], vals["ixy"], vals["ixz"]],
                                 [vals["ixy"], vals["iyy"], vals["iyz"]],
                                 [vals["ixz"], vals["iyz"], vals["izz"]]])
        for geom in link.iter("mesh"):
            _resolve_mesh(geom.get("filename", ""), package_dirs)
    for joint in joints:
        jname = joint.get("name", "?")
        jtype = joint.get("type")
        if jtype not in ("revolute", "prismatic", "fixed"):
            raise ModelError(
                f"joint '{jname}': type '{jtype}' is not supported (revolute, prismatic or fixed)"
            )
        if joint.find("mimic") is not None and jname not in locked:
            raise ModelError(f"joint '{jname}': mimic joints are not supported")
        limit = joint.find("limit")
        if jtype != "fixed" and limit is None:
            raise ModelError(f"joint '{jname}': a {jtype} joint needs a <limit lower upper>")


def _axis_of(jm) -> tuple[str, np.ndarray]:
    short = jm.shortname()
    table = {"X": 0, "Y": 1, "Z": 2}
    if short in ("JointModelRX", "JointModelRY", "JointModelRZ", "JointModelPX", "JointModelPY",
                 "JointModelPZ"):
        e = np.zeros(3)
        e[table[short[-1]]] = 1.0
        return ("revolute" if short[10] == "R" else "prismatic"), e
    if short == "JointModelRevoluteUnaligned":
        return "revolute", np.asarray(jm.axis, dtype=float).copy()
    if short == "JointModelPrismaticUnaligned":
        return "prismatic", np.asarray(jm.axis, dtype=float).copy()
    raise ModelError(f"pinocchio joint type {short} is not supported (revolute or prismatic only)")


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
        mass = check_mass(link_name, inertia.mass)
        RF, pF = Fi[:3, :3], Fi[:3, 3]
        links.append(
            Link(
                name=link_name,
                mass=mass,
                u_c=RF.T @ (inertia.lever - pF),
                I_c=check_inertia(link_name, RF.T @ inertia.inertia @ RF),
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
    poses: Mapping[str, Sequence[float]] | None = None,
    package_dirs: Sequence[str] | None = None,
    description: Mapping[str, str] | None = None,
    with_visuals: bool = True,
) -> Robot:
    """Load a URDF (text or file), lock the named joints, and build the :class:`Robot`."""
    if package_dirs is None:
        package_dirs = [str(example_robot_data_share())]
    if xml is None:
        if path is None:
            raise ModelError("robot_from_urdf needs xml text or a path")
        xml = Path(path).read_text(encoding="utf-8")
    check_urdf_text(xml, package_dirs, tuple(lock_joints or ()))
    try:
        model = pin.buildModelFromXML(xml)
    except Exception as exc:  # pinocchio's parser raises plain RuntimeErrors
        raise ModelError(f"pinocchio could not build the URDF: {exc}") from None
    visual = None
    if with_visuals:
        try:
            visual = pin.buildGeomFromUrdfString(model, xml, pin.GeometryType.VISUAL,
                                                 package_dirs=list(package_dirs))
        except Exception as exc:
            raise ModelError(f"the URDF's visual geometry could not be loaded: {exc}") from None
    if lock_joints:
        ids, q0 = [], pin.neutral(model)
        for jname, val in lock_joints.items():
            if not model.existJointName(jname):
                raise ModelError(f"joint '{jname}' to lock does not exist")
            jid = model.getJointId(jname)
            ids.append(jid)
            q0[model.joints[jid].idx_q] = float(val)
        if visual is not None:
            model, visual = pin.buildReducedModel(model, visual, ids, q0)
        else:
            model = pin.buildReducedModel(model, ids, q0)
    # the URDF name of each joint's child link, for error messages
    children = {}
    root = SafeET.fromstring(xml)
    for j in root.findall("joint"):
        child = j.find("child")
        if child is not None:
            children[j.get("name")] = child.get("link")
    child_links = [children.get(model.names[i], model.names[i]) for i in range(1, model.njoints)]
    robot_name = name or root.get("name") or robot_id
    return robot_from_pin(
        robot_id,
        robot_name,
        model,
        visual,
        child_links=child_links,
        poses=poses,
        package_dirs=package_dirs,
        description=description,
    )
