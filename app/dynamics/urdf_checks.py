"""The per-element checks of a user URDF (used by :mod:`.urdf_tree`): numbers, links' masses and
inertias, visual/collision geometry, mesh references and joint origins.

A mesh reference resolves only to a mesh file inside the allowed folders (the app's robot folders or
an upload); anything else is dropped with a warning, never read. Units: m, rad, kg, kg·m².
"""

from __future__ import annotations

import xml.etree.ElementTree as StdET
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from .chain import ModelError
from .validate import check_inertia, check_mass, triangle_gap

#: kg and kg·m²: the largest mass and inertia entry a link may have.
MAX_MASS = 1e6


def floats(where: str, text: str | None, n: int, default: str) -> np.ndarray:
    try:
        v = np.array([float(x) for x in (default if text is None else text).split()])
    except ValueError:
        raise ModelError(f"{where}: expected {n} numbers, got {text!r}") from None
    if v.shape != (n,) or not np.all(np.isfinite(v)):
        raise ModelError(f"{where}: expected {n} finite numbers, got {text!r}")
    return v


#: the files a mesh reference may name: mesh formats only. The installed share folder holds other
#: packages' files too (package.xml, cmake, docs) and none of their meshes: so only the robot folders'
#: meshes resolve (a package.xml handed to the mesh loader cost the robot all its visuals)
MESH_SUFFIXES = frozenset({".stl", ".dae", ".obj", ".ply", ".glb", ".gltf", ".off", ".3ds"})


def _inside(cand: Path, roots: Sequence[Path]) -> Path | None:
    cand = cand.resolve()
    if cand.suffix.lower() not in MESH_SUFFIXES:
        return None
    for root in roots:
        if cand.is_relative_to(root) and cand.is_file():
            return cand
    return None


def resolve_mesh(filename: str, package_dirs: Sequence[str], base_dir: str | None = None) -> Path | None:
    """The file a mesh reference names, if it lies inside one of ``package_dirs``, else None.

    ``package://pkg/path`` (also ``package:///pkg/path``) is looked up as ``<dir>/pkg/path`` in each
    folder; ``file:///abs/path`` and absolute paths only if inside a folder; a relative path against
    ``base_dir`` (the URDF file's folder) if that is inside a folder. Symlinks and ``..`` are resolved
    before the check, so no reference escapes the folders."""
    roots = [Path(d).resolve() for d in package_dirs]
    if filename.startswith("package://"):
        rel = filename[len("package://") :].lstrip("/")
        return next((p for r in roots if (p := _inside(r / rel, [r])) is not None), None)
    if filename.startswith("file://"):
        return _inside(Path(filename[len("file://") :]), roots)
    if not filename or "://" in filename:
        return None
    if Path(filename).is_absolute():
        return _inside(Path(filename), roots)
    if base_dir is None:
        return None
    return _inside(Path(base_dir) / filename, roots)


def check_link(lname: str, link: StdET.Element, warnings: list[str]) -> None:
    """Mass and inertia of a link that moves (named in every message)."""
    inertial = link.find("inertial")
    if inertial is None:
        return  # massless by design (its joint must still leave M(q) regular)
    mass_el = inertial.find("mass")
    if mass_el is None:
        raise ModelError(f"link '{lname}': <inertial> has no <mass value=\"…\"/>")
    m = check_mass(lname, floats(f"link '{lname}' <mass>", mass_el.get("value"), 1, "nan")[0], massless=True)
    ie = inertial.find("inertia")
    if ie is None:
        raise ModelError(f"link '{lname}': <inertial> has no <inertia>")
    v = {
        k: floats(f"link '{lname}' <inertia {k}>", ie.get(k), 1, "0")[0]
        for k in ("ixx", "ixy", "ixz", "iyy", "iyz", "izz")
    }
    for k, val in v.items():  # a missing entry is 0 (pinocchio would refuse the whole file)
        ie.set(k, repr(float(val)))
    inertia = [[v["ixx"], v["ixy"], v["ixz"]], [v["ixy"], v["iyy"], v["iyz"]], [v["ixz"], v["iyz"], v["izz"]]]
    if m > MAX_MASS or np.abs(inertia).max() > MAX_MASS:
        raise ModelError(f"link '{lname}': mass or inertia above {MAX_MASS:g} (kg, kg·m²); check the units")
    inertia = check_inertia(lname, inertia, massless=True, mass=m)
    gap = triangle_gap(inertia, mass=m)
    if gap > 0:
        warnings.append(
            f"link '{lname}': principal moments violate the triangle inequality I1 + I2 ≥ I3 by "
            f"{gap:.3g} kg·m² (no real body has this inertia; used as given)"
        )


_SHAPES = {
    "box": (("size", 3),),
    "cylinder": (("radius", 1), ("length", 1)),
    "sphere": (("radius", 1),),
    "capsule": (("radius", 1), ("length", 1)),
}


def geometry_problem(el: StdET.Element) -> str | None:
    """Why pinocchio could not read a <visual>/<collision> (None if it can); meshes aside."""
    try:
        for origin in el.findall("origin"):
            for key in ("xyz", "rpy"):
                if origin.get(key) is not None:
                    v = floats(f"<origin {key}>", origin.get(key), 3, "0 0 0")
                    if np.abs(v).max() > MAX_OFFSET:
                        return "its origin is too far away"
        geom = el.find("geometry")
        shape = next(iter(geom), None) if geom is not None else None
        if shape is None:
            return "it has no <geometry>"
        if shape.tag == "mesh":
            if shape.get("scale") is not None:
                floats("<mesh scale>", shape.get("scale"), 3, "1 1 1")
            return None
        if shape.tag not in _SHAPES:
            return f"the shape <{shape.tag}> is not known"
        for key, n in _SHAPES[shape.tag]:
            if np.any(floats(f"<{shape.tag} {key}>", shape.get(key), n, "nan") < 0):
                return f"<{shape.tag} {key}> is negative"
    except ModelError as exc:
        return str(exc)
    return None


def material_ok(mat: StdET.Element) -> bool:
    color = mat.find("color")
    try:
        if color is not None:
            floats("<color rgba>", color.get("rgba"), 4, "nan")
    except ModelError:
        return False
    return True


def rewrite_meshes(root, link_by, package_dirs, base_dir, warnings) -> None:
    """Resolve mesh references inside the allowed folders (absolute paths in the rewritten text); drop a
    visual/collision whose mesh does not resolve or that pinocchio could not read, saying so."""
    dropped, broken = [], []
    for mat in root.findall("material"):
        if not material_ok(mat):
            root.remove(mat)
    for lname, link in link_by.items():
        for tag in ("visual", "collision"):
            for el in link.findall(tag):
                for mat in el.findall("material"):
                    if not material_ok(mat):
                        el.remove(mat)
                problem = geometry_problem(el)
                if problem is not None:
                    link.remove(el)
                    if tag == "visual":
                        broken.append(f"link '{lname}': {problem}")
                    continue
                for mesh in el.iter("mesh"):
                    ref = mesh.get("filename", "")
                    path = resolve_mesh(ref, package_dirs, base_dir)
                    if path is None:
                        link.remove(el)
                        if tag == "visual":
                            dropped.append(f"'{ref}' (link '{lname}')")
                        break
                    mesh.set("filename", str(path))
    if dropped:
        shown = ", ".join(dropped[:5]) + (f" and {len(dropped) - 5} more" if len(dropped) > 5 else "")
        warnings.append(
            f"{len(dropped)} mesh(es) do not resolve inside the app's robot folders, not shown: {shown}"
        )
    if broken:
        warnings.append(
            f"{len(broken)} visual(s) could not be read and are not shown: " + "; ".join(broken[:5])
        )


#: m: no origin of a joint, inertial or geometry lies further than this from its parent frame.
MAX_OFFSET = 1000.0


def check_origins(link_by, joint_by) -> None:
    """Every ``<origin xyz rpy>``: three finite numbers, offsets within ±MAX_OFFSET m."""
    places = [(f"joint '{n}'", j, j) for n, j in joint_by.items()]
    places += [
        (f"link '{n}' <inertial>", el, el) for n, ln in link_by.items() for el in ln.findall("inertial")
    ]
    for where, owner, _ in places:
        for origin in owner.findall("origin"):
            for key in ("xyz", "rpy"):
                if origin.get(key) is None:
                    continue
                v = floats(f"{where} <origin {key}>", origin.get(key), 3, "0 0 0")
                if key == "xyz" and np.abs(v).max() > MAX_OFFSET:
                    raise ModelError(f"{where} <origin xyz> is further than {MAX_OFFSET:g} m from its frame")


def rename_clashing_links(link_by, joint_by) -> None:
    """pinocchio's buildReducedModel fails when a link and a joint share a name: rename such links in
    the text pinocchio reads (the app keeps the URDF's own names for messages)."""
    taken = set(link_by) | set(joint_by)
    for lname, link in link_by.items():
        if lname not in joint_by:
            continue
        new = f"{lname}_link"
        while new in taken:
            new += "_"
        taken.add(new)
        link.set("name", new)
        for joint in joint_by.values():
            for tag in ("parent", "child"):
                el = joint.find(tag)
                if el.get("link") == lname:
                    el.set("link", new)
