"""URDF text → a checked, rewritten URDF and the serial chain the lecture's recursion runs on.

URDF text from users is untrusted: it is parsed with ``defusedxml`` (no DTDs, no entity expansion, no
external entities) and bounded in size and link count. :func:`prepare_urdf` then

* checks the structure and names what is missing (robot name, link/joint names, parent/child links,
  one root link, no cycles) instead of pinocchio's generic "does not contain a valid URDF model";
* picks the chain: root link → tip link (``tip``, or a link named like a tool/end effector, or else
  the end of the longest chain); every moving joint off that chain, every mimic joint and every
  joint the user names in ``locked`` is locked (at the given value, else at 0 — a mimic joint at
  ``multiplier · value(master) + offset``); floating and planar joints are held fixed (the base is
  fixed at the root);
* rewrites the URDF for pinocchio: a continuous joint becomes a revolute joint with the range ±π
  (one full turn; the dynamics are 2π-periodic in the angle, so nothing is lost); a ``<limit>``
  without lower/upper gets ±π (revolute) or ±1 m (prismatic), a missing effort/velocity 1000/10;
  ``<mimic>`` tags are dropped (the joint is locked instead; on a fixed joint the tag means nothing);
  a mesh reference is replaced by the absolute path it resolves to inside the allowed folders, and a
  visual or collision whose mesh does not resolve there is dropped with a warning (never read outside);
* checks masses and inertias only of the links that move (links behind at least one unlocked joint),
  with tolerances relative to the link's own scale; links fixed to the world never matter.

Units: lengths in m, angles in rad, masses in kg, inertias in kg·m² (the URDF's own units).
"""

from __future__ import annotations

import math
import re
import xml.etree.ElementTree as StdET
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field

import numpy as np
from defusedxml import ElementTree as SafeET
from defusedxml.common import DefusedXmlException

from .chain import ModelError
from .urdf_checks import (
    check_link,
    check_origins,
    floats,
    rename_clashing_links,
    rewrite_meshes,
)

MAX_URDF_BYTES = 2_000_000
MAX_LINKS = 200
MOVING = ("revolute", "continuous", "prismatic")
HELD = ("floating", "planar")
#: Name parts that mark a tool / end-effector link (the default tip of the chain).
TOOL_WORDS = {"ee", "eef", "tool", "tcp", "flange", "hand", "gripper", "endeffector", "effector"}
CONTINUOUS_RANGE = math.pi
PRISMATIC_DEFAULT_RANGE = 1.0


@dataclass
class UrdfPlan:
    """What :func:`prepare_urdf` decided: the rewritten URDF text and the chain root → tip."""

    xml: str
    name: str
    root: str
    tip: str
    chain: list[str]  # the unlocked moving joints root → tip, in order
    locked: dict[str, float]  # joint → value (rad or m) for pinocchio's buildReducedModel
    child_link: dict[str, str]  # joint → its child link
    notes: list[str] = field(default_factory=list)
    warnings: list[str] = field(default_factory=list)


def _tokens(name: str) -> set[str]:
    parts = re.split(r"[^a-z0-9]+", name.lower())
    out = {re.sub(r"\d+$", "", p) for p in parts if p}
    low = name.lower().replace("_", "").replace("-", "")
    if "endeffector" in low:
        out.add("endeffector")
    return out


def parse_urdf(xml: str) -> StdET.Element:
    """The URDF's XML tree, parsed safely (no DTD, no entities), with its size bounded."""
    if not isinstance(xml, str) or not xml.strip():
        raise ModelError("the URDF is empty")
    if len(xml.encode("utf-8", "replace")) > MAX_URDF_BYTES:
        raise ModelError(f"the URDF is larger than {MAX_URDF_BYTES // 1_000_000} MB")
    try:
        root = SafeET.fromstring(xml, forbid_dtd=True, forbid_entities=True, forbid_external=True)
    except DefusedXmlException:
        raise ModelError("the URDF uses forbidden XML features (a DTD or entities)") from None
    except SafeET.ParseError as exc:
        raise ModelError(f"the URDF is not well-formed XML: {exc}") from None
    if root.tag != "robot":
        raise ModelError(f"the URDF's root element must be <robot>, got <{root.tag}>")
    return root


def _structure(root: StdET.Element):
    """Links, joints, parent/child maps; every missing piece named."""
    name = (root.get("name") or "").strip()
    if not name:
        raise ModelError("the URDF's <robot> element has no name attribute")
    links = root.findall("link")
    joints = root.findall("joint")
    if not links:
        raise ModelError("the URDF has no <link>")
    if len(links) > MAX_LINKS or len(joints) > MAX_LINKS:
        raise ModelError(f"the URDF has {len(links)} links; at most {MAX_LINKS} are supported")
    link_by = {}
    for k, link in enumerate(links, start=1):
        lname = link.get("name")
        if not lname:
            raise ModelError(f"<link> number {k} has no name attribute")
        if lname in link_by:
            raise ModelError(f"link '{lname}' is defined twice")
        link_by[lname] = link
    joint_by, parent_of, children = {}, {}, {}
    for k, joint in enumerate(joints, start=1):
        jname = joint.get("name")
        if not jname:
            raise ModelError(f"<joint> number {k} has no name attribute")
        if jname in joint_by:
            raise ModelError(f"joint '{jname}' is defined twice")
        jtype = joint.get("type")
        if jtype not in (*MOVING, "fixed", *HELD):
            raise ModelError(
                f"joint '{jname}': type '{jtype}' is not supported "
                "(revolute, continuous, prismatic, fixed; floating and planar are held fixed)"
            )
        ends = []
        for tag in ("parent", "child"):
            el = joint.find(tag)
            lname = el.get("link") if el is not None else None
            if not lname:
                raise ModelError(f"joint '{jname}' has no <{tag} link=\"…\"/>")
            if lname not in link_by:
                raise ModelError(f"joint '{jname}': {tag} link '{lname}' is not a <link> of the URDF")
            ends.append(lname)
        parent, child = ends
        if child in parent_of:
            raise ModelError(
                f"link '{child}' is the child of two joints ('{parent_of[child][0]}', '{jname}')"
            )
        joint_by[jname] = joint
        parent_of[child] = (jname, parent)
        children.setdefault(parent, []).append((jname, child))
    roots = [ln for ln in link_by if ln not in parent_of]
    if len(roots) != 1:
        if not roots:
            raise ModelError("the URDF has no root link (its joints form a cycle)")
        raise ModelError(
            f"the URDF has {len(roots)} root links ({', '.join(roots[:5])}): every link but one must be "
            "the child of a joint"
        )
    for lname in link_by:  # every link must hang off the root: no cycles
        cur, steps = lname, 0
        while cur in parent_of:
            cur, steps = parent_of[cur][1], steps + 1
            if steps > len(link_by):
                raise ModelError(f"the joints form a cycle through link '{lname}'; a URDF is a tree")
    return name, link_by, joint_by, parent_of, children, roots[0]


def _path_to(link: str, parent_of) -> list[str]:
    """Joint names from the root to ``link``."""
    out = []
    while link in parent_of:
        jname, link = parent_of[link]
        out.append(jname)
    return out[::-1]


def _has_mass(link: StdET.Element) -> bool:
    inertial = link.find("inertial")
    if inertial is None:
        return False
    mass = inertial.find("mass")
    values = [mass.get("value", "0") if mass is not None else "0"]
    ie = inertial.find("inertia")
    values += [ie.get(k, "0") for k in ("ixx", "iyy", "izz")] if ie is not None else []
    try:
        return any(float(v) > 0 for v in values)
    except ValueError:
        return True  # let the checks name the bad number


def _default_tip(link_by, parent_of, children, counts_as_moving) -> str:
    """A tool-named link with the most moving joints before it, else the end of the longest chain;
    chains whose last moving joint carries no mass at all (M(q) would be singular) are passed over."""

    def dof(ln):
        return sum(1 for j in _path_to(ln, parent_of) if counts_as_moving(j))

    def depth(ln):
        return len(_path_to(ln, parent_of))

    def subtree_has_mass(ln):
        todo, seen = [ln], set()
        while todo:
            cur = todo.pop()
            if cur in seen:
                continue
            seen.add(cur)
            if _has_mass(link_by[cur]):
                return True
            todo.extend(child for _, child in children.get(cur, []))
        return False

    def sound(ln):
        moving = [j for j in _path_to(ln, parent_of) if counts_as_moving(j)]
        return bool(moving) and subtree_has_mass(_child_of(moving[-1], parent_of))

    candidates = [ln for ln in link_by if sound(ln)] or list(link_by)
    tools = [ln for ln in candidates if _tokens(ln) & TOOL_WORDS]
    return max(tools or candidates, key=lambda ln: (dof(ln), depth(ln)))


def _child_of(jname: str, parent_of) -> str:
    return next(child for child, (j, _) in parent_of.items() if j == jname)


def _limit(joint: StdET.Element, jname: str, jtype: str, notes: list[str]) -> tuple[float, float]:
    """Fill the <limit> pinocchio needs; return (lower, upper) after the rewrite."""
    limit = joint.find("limit")
    if limit is None:
        limit = StdET.SubElement(joint, "limit")
        if jtype != "continuous":
            notes.append(f"joint '{jname}' has no <limit>: effort 1000, velocity 10 and a default range used")
    for key, default in (("effort", "1000"), ("velocity", "10")):
        if limit.get(key) is None:
            limit.set(key, default)
        if floats(f"joint '{jname}' <limit {key}>", limit.get(key), 1, default)[0] < 0:
            raise ModelError(f"joint '{jname}': <limit {key}> must not be negative, got {limit.get(key)}")
    if jtype == "continuous":
        joint.set("type", "revolute")
        limit.set("lower", repr(-CONTINUOUS_RANGE))
        limit.set("upper", repr(CONTINUOUS_RANGE))
        return -CONTINUOUS_RANGE, CONTINUOUS_RANGE
    span = CONTINUOUS_RANGE if jtype == "revolute" else PRISMATIC_DEFAULT_RANGE
    lo_text, hi_text = limit.get("lower"), limit.get("upper")
    lo = floats(f"joint '{jname}' <limit lower>", lo_text, 1, "0")[0] if lo_text is not None else None
    hi = floats(f"joint '{jname}' <limit upper>", hi_text, 1, "0")[0] if hi_text is not None else None
    if lo is None and hi is None:
        lo, hi = -span, span
        notes.append(f"joint '{jname}': <limit> gives no lower/upper; the range ±{span:g} is used")
    elif lo is None:
        lo = min(-span, hi)
    elif hi is None:
        hi = max(span, lo)
    if lo > hi:
        raise ModelError(f"joint '{jname}': lower limit {lo:g} is above upper limit {hi:g}")
    limit.set("lower", repr(float(lo)))
    limit.set("upper", repr(float(hi)))
    return float(lo), float(hi)


def prepare_urdf(
    xml: str,
    package_dirs: Sequence[str],
    *,
    tip: str | None = None,
    locked: Mapping[str, float] | None = None,
    base_dir: str | None = None,
) -> UrdfPlan:
    """Check URDF text, choose the chain root → tip and rewrite the URDF for pinocchio (module doc)."""
    root = parse_urdf(xml)
    name, link_by, joint_by, parent_of, children, root_link = _structure(root)
    notes: list[str] = []
    warnings: list[str] = []
    locked = dict(locked or {})
    for jname, val in locked.items():
        if jname not in joint_by:
            raise ModelError(f"joint '{jname}' to lock is not a joint of the URDF")
        if joint_by[jname].get("type") not in MOVING:
            raise ModelError(
                f"joint '{jname}' to lock is a {joint_by[jname].get('type')} joint, not a moving one"
            )
        try:
            locked[jname] = float(val)
        except (TypeError, ValueError):
            raise ModelError(f"joint '{jname}': the locked value must be a number, got {val!r}") from None
        if not math.isfinite(locked[jname]):
            raise ModelError(f"joint '{jname}': the locked value must be finite")

    def mimic_of(jname):
        el = joint_by[jname].find("mimic")
        return el if el is not None and joint_by[jname].get("type") in MOVING else None

    def free(jname):
        return joint_by[jname].get("type") in MOVING and mimic_of(jname) is None and jname not in locked

    if not any(free(j) for j in joint_by):
        raise ModelError(
            "the URDF has no movable joint (revolute, continuous or prismatic) that is not locked"
        )
    if tip is None:
        tip = _default_tip(link_by, parent_of, children, free)
    elif tip not in link_by:
        raise ModelError(f"tip link '{tip}' is not a <link> of the URDF")
    path = _path_to(tip, parent_of)
    chain = [j for j in path if free(j)]
    if not chain:
        raise ModelError(f"the chain from the root link '{root_link}' to '{tip}' has no movable joint")
    on_chain = set(chain)

    check_origins(link_by, joint_by)
    limits, child_link, mimics = {}, {}, {}
    for jname, joint in joint_by.items():
        jtype = joint.get("type")
        child_link[jname] = joint.find("child").get("link")
        for mim in joint.findall("mimic"):
            if jtype in MOVING:
                mimics[jname] = mim
            joint.remove(mim)
        if jtype in HELD:
            joint.set("type", "fixed")
            notes.append(f"the {jtype} joint '{jname}' is held fixed: the base is fixed at the root")
        if jtype not in MOVING:
            for unused in [el for el in joint if el.tag not in ("origin", "parent", "child")]:
                joint.remove(unused)  # a fixed joint's limit, axis, dynamics mean nothing
            continue
        for unused in joint.findall("safety_controller") + joint.findall("calibration"):
            joint.remove(unused)  # not used by the app; pinocchio would only trip over them
        for dyn in joint.findall("dynamics"):
            for key in ("damping", "friction"):
                if dyn.get(key) is not None:
                    if floats(f"joint '{jname}' <dynamics {key}>", dyn.get(key), 1, "0")[0] < 0:
                        raise ModelError(f"joint '{jname}': <dynamics {key}> must not be negative")
        ax = joint.find("axis")
        e = floats(f"joint '{jname}' <axis xyz>", ax.get("xyz") if ax is not None else None, 3, "1 0 0")
        if np.linalg.norm(e) < 1e-12:
            raise ModelError(f"joint '{jname}': the axis is the zero vector")
        if jtype == "continuous":
            notes.append(f"continuous joint '{jname}': slider range ±π (one full turn)")
        limits[jname] = _limit(joint, jname, jtype, notes)

    # values of the locked joints: the user's, else a mimic's rule, else 0 (pinocchio's neutral); a
    # default outside the joint's range becomes the nearest end of the range
    lock_values = {j: min(max(0.0, limits[j][0]), limits[j][1]) for j in limits if j not in on_chain}
    lock_values.update(locked)
    for jname, mim in mimics.items():
        if jname in locked or jname not in limits:
            continue
        master = mim.get("joint")
        mult = floats(f"joint '{jname}' <mimic multiplier>", mim.get("multiplier"), 1, "1")[0]
        off = floats(f"joint '{jname}' <mimic offset>", mim.get("offset"), 1, "0")[0]
        base = lock_values.get(master, 0.0) if master not in on_chain else 0.0
        lo, hi = limits[jname]
        lock_values[jname] = min(max(float(mult * base + off), lo), hi)
        notes.append(
            f"joint '{jname}' mimics '{master}'; locked (as mimic joints are) at {lock_values[jname]:.6g}"
        )
    for jname, val in locked.items():
        lo, hi = limits[jname]
        if not lo - 1e-12 <= val <= hi + 1e-12:
            raise ModelError(
                f"joint '{jname}': the locked value {val:g} is outside its range [{lo:g}, {hi:g}]"
            )
    if any(len(c) > 1 for c in children.values()):
        notes.append(
            f"the URDF is a tree; the serial chain from the root link '{root_link}' to the tip link '{tip}' "
            f"is used, with the root fixed in the world; {len(lock_values)} joint(s) off the chain or "
            "mimicking another are locked, their links carried as mass"
        )

    # links that move: behind at least one unlocked joint
    for lname, link in link_by.items():
        if any(j in on_chain for j in _path_to(lname, parent_of)):
            check_link(lname, link, warnings)
        else:
            # fixed to the world: its inertia never enters the dynamics; keep pinocchio from tripping over it
            for inertial in link.findall("inertial"):
                link.remove(inertial)
    rewrite_meshes(root, link_by, package_dirs, base_dir, warnings)
    rename_clashing_links(link_by, joint_by)
    return UrdfPlan(
        xml=StdET.tostring(root, encoding="unicode"),
        name=name,
        root=root_link,
        tip=tip,
        chain=chain,
        locked=lock_values,
        child_link=child_link,
        notes=notes,
        warnings=warnings,
    )
