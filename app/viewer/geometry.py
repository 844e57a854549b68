"""Visual geometry of a robot as a list of pieces, each hanging on one pinocchio joint.

A :class:`Piece` is a trimesh mesh (with colours, in metres) placed by a fixed 4×4 ``placement`` in the
frame of pinocchio joint ``joint`` (0 = the universe, i.e. the robot's root frame). The viewer only has
to move pinocchio's joint frames; every piece follows.

* URDF robots: the meshes of ``robot.visual_model`` (pinocchio's GeometryModel: ``meshPath``,
  ``meshScale``, ``placement`` in the parent joint's frame, ``parentJoint``). For Panda the reduced
  model's geometry already hangs on pinocchio's joints, so nothing here looks at the URDF itself.
* DH robots: simple shapes: a cylinder on each revolute joint axis at the origin of frame {i-1}
  (for a prismatic joint a rail over its stroke plus a carriage that moves with q_i), a rod for each
  DH offset of link i (along z_{i-1} for d, along x_i for a), a sphere at each centre of mass whose
  radius grows with the mass, a base plate under frame {0} and a small tip sphere at frame {n}.
  Sizes are fractions of :func:`robot_size`.

pinocchio's joint frame i is frame {i-1} moved by the joint motion; frame {i} = joint frame i · F_i.
"""

from __future__ import annotations

import threading
from collections import OrderedDict
from dataclasses import dataclass, field
from functools import lru_cache
from pathlib import Path

import numpy as np
import trimesh

from app.dynamics.chain import Robot

from .overlays import robot_size

# Colours of the DH shapes (RGB 0 … 1), chosen away from the torque-part colours.
LINK_RGB = (0.74, 0.76, 0.80)
JOINT_RGB = (0.26, 0.29, 0.33)
RAIL_RGB = (0.55, 0.55, 0.58)
CARRIAGE_RGB = (0.55, 0.34, 0.29)
COM_RGB = (0.95, 0.77, 0.06)
BASE_RGB = (0.40, 0.42, 0.45)
DEFAULT_MESH_RGB = (0.9, 0.9, 0.9)

_CACHE_SIZE = 32


@dataclass(eq=False)
class Piece:
    """One visual mesh: hangs on pinocchio joint ``joint`` at ``placement`` (4×4, in that joint frame).

    ``link`` is the lecture link it belongs to (0 = base), ``role`` what it shows
    ("mesh", "link", "joint", "rail", "carriage", "com", "base", "tip").
    """

    name: str
    joint: int
    placement: np.ndarray
    mesh: trimesh.Trimesh
    role: str = "mesh"
    _glb: bytes | None = field(default=None, repr=False)

    @property
    def link(self) -> int:
        return self.joint

    def glb(self) -> bytes:
        """The mesh as binary glTF (what viser sends to the browser), computed once."""
        if self._glb is None:
            self._glb = self.mesh.export(file_type="glb")
        return self._glb


class _Cache:
    """Pieces per robot id (the entry is dropped if a different Robot object reuses the id)."""

    def __init__(self) -> None:
        self._lock = threading.Lock()
        self._entries: OrderedDict[str, tuple[Robot, tuple[Piece, ...]]] = OrderedDict()

    def get(self, robot: Robot) -> tuple[Piece, ...] | None:
        with self._lock:
            entry = self._entries.get(robot.id)
            if entry is None or entry[0] is not robot:
                return None
            self._entries.move_to_end(robot.id)
            return entry[1]

    def put(self, robot: Robot, pieces: tuple[Piece, ...]) -> None:
        with self._lock:
            self._entries[robot.id] = (robot, pieces)
            self._entries.move_to_end(robot.id)
            while len(self._entries) > _CACHE_SIZE:
                self._entries.popitem(last=False)


_PIECES = _Cache()


def robot_pieces(robot: Robot) -> tuple[Piece, ...]:
    """The visual pieces of ``robot`` (cached by robot id)."""
    pieces = _PIECES.get(robot)
    if pieces is None:
        if robot.visual_model is not None and len(robot.visual_model.geometryObjects) > 0:
            pieces = tuple(urdf_pieces(robot))
        else:
            pieces = tuple(dh_pieces(robot))
        _PIECES.put(robot, pieces)
    return pieces


# --------------------------------------------------------------------------------------------- URDF


def _paint(mesh: trimesh.Trimesh, rgba) -> trimesh.Trimesh:
    rgba8 = np.clip(np.asarray(rgba, dtype=float) * 255.0, 0, 255).astype(np.uint8)
    mesh.visual = trimesh.visual.ColorVisuals(mesh, vertex_colors=np.tile(rgba8, (len(mesh.vertices), 1)))
    return mesh


def _as_colour_mesh(mesh: trimesh.Trimesh, rgba) -> trimesh.Trimesh:
    """Turn material/texture colours into vertex colours (glTF export keeps those); plain meshes
    without colours get ``rgba``."""
    kind = mesh.visual.kind
    if kind == "texture":
        colours = np.asarray(mesh.visual.to_color().vertex_colors)
        if colours.ndim == 1:  # one material colour (no texture image): paint every vertex with it
            colours = np.tile(colours, (len(mesh.vertices), 1))
        mesh.visual = trimesh.visual.ColorVisuals(mesh, vertex_colors=colours)
        return mesh
    if kind is None:
        return _paint(mesh, rgba)
    return mesh


@lru_cache(maxsize=128)
def _load_mesh_file(path: str, scale: tuple[float, float, float], rgba: tuple[float, ...]) -> trimesh.Trimesh:
    """Load a mesh file (.dae needs pycollada, .stl, .obj …) as one coloured Trimesh, scaled."""
    loaded = trimesh.load(path)
    if isinstance(loaded, trimesh.Scene):
        parts = [_as_colour_mesh(m, rgba) for m in loaded.dump() if isinstance(m, trimesh.Trimesh)]
        parts = [m for m in parts if len(m.faces)]
        if not parts:
            raise ValueError(f"mesh file '{path}' contains no triangles")
        mesh = trimesh.util.concatenate(parts) if len(parts) > 1 else parts[0]
    elif isinstance(loaded, trimesh.Trimesh):
        mesh = _as_colour_mesh(loaded, rgba)
    else:
        mesh = _as_colour_mesh(trimesh.load(path, force="mesh"), rgba)
    if len(mesh.faces) == 0:
        raise ValueError(f"mesh file '{path}' contains no triangles")
    if not np.allclose(scale, 1.0):
        mesh.apply_transform(np.diag([*scale, 1.0]))
    return mesh


def _primitive_mesh(geometry) -> trimesh.Trimesh | None:
    """A trimesh for coal's primitive shapes (URDF <box>, <cylinder>, <sphere>, <capsule>)."""
    kind = type(geometry).__name__
    if kind == "Box":
        return trimesh.creation.box(extents=2.0 * np.asarray(geometry.halfSide, dtype=float))
    if kind == "Cylinder":
        return trimesh.creation.cylinder(radius=geometry.radius, height=2.0 * geometry.halfLength)
    if kind == "Sphere":
        return trimesh.creation.icosphere(subdivisions=2, radius=geometry.radius)
    if kind == "Capsule":
        return trimesh.creation.capsule(height=2.0 * geometry.halfLength, radius=geometry.radius)
    return None


def urdf_pieces(robot: Robot) -> list[Piece]:
    """Pieces from pinocchio's visual GeometryModel (one per geometry object)."""
    pieces = []
    for k, geom in enumerate(robot.visual_model.geometryObjects):
        rgba = tuple(float(c) for c in np.asarray(geom.meshColor, dtype=float))
        scale = tuple(float(s) for s in np.asarray(geom.meshScale, dtype=float))
        path = str(geom.meshPath or "")
        mesh = None
        if path and Path(path).is_file():
            mesh = _load_mesh_file(path, scale, rgba)
        else:
            prim = _primitive_mesh(geom.geometry)
            if prim is not None:
                mesh = _paint(prim, rgba)
        if mesh is None:
            raise ValueError(
                f"visual '{geom.name}': mesh '{path}' not found and the shape "
                f"{type(geom.geometry).__name__} is not supported"
            )
        pieces.append(
            Piece(
                name=f"v{k}_{_safe(geom.name)}",
                joint=int(geom.parentJoint),
                placement=np.asarray(geom.placement.homogeneous, dtype=float).copy(),
                mesh=mesh,
            )
        )
    return pieces


def triangle_count(path: str) -> int:
    """Triangles of a mesh file (read with trimesh); raises if the file holds none or cannot be read."""
    loaded = trimesh.load(path, force="mesh", process=False)
    n = len(getattr(loaded, "faces", ()))
    if n == 0:
        raise ValueError("no triangles")
    return n


def _safe(name: str) -> str:
    return "".join(c if c.isalnum() or c in "-_" else "_" for c in name)


# ----------------------------------------------------------------------------------------------- DH


def _frame_z_to(axis: np.ndarray, origin=(0.0, 0.0, 0.0)) -> np.ndarray:
    """4×4 transform whose z axis is the unit vector ``axis`` (x, y completed), at ``origin``."""
    z = np.asarray(axis, dtype=float) / np.linalg.norm(axis)
    helper = np.array([1.0, 0.0, 0.0]) if abs(z[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
    x = np.cross(helper, z)
    x /= np.linalg.norm(x)
    y = np.cross(z, x)
    T = np.eye(4)
    T[:3, 0], T[:3, 1], T[:3, 2], T[:3, 3] = x, y, z, origin
    return T


def _rod(start: np.ndarray, end: np.ndarray, radius: float, rgb) -> trimesh.Trimesh:
    return _paint(
        trimesh.creation.cylinder(radius=radius, segment=np.array([start, end]), sections=20), (*rgb, 1.0)
    )


def dh_pieces(robot: Robot) -> list[Piece]:
    """Simple shapes for a lecture-form robot without meshes (see the module docstring)."""
    L = robot_size(robot)
    model = robot.pin_model
    r_joint, h_joint = 0.035 * L, 0.10 * L
    r_link = 0.018 * L
    masses = np.array([0.0 if lk.massless else lk.mass for lk in robot.links])
    m_max = float(masses.max()) if masses.size and masses.max() > 0 else 1.0
    pieces: list[Piece] = []

    axis1 = np.asarray(robot.joints[0].axis, dtype=float)
    base = _paint(trimesh.creation.cylinder(radius=0.07 * L, height=0.02 * L, sections=40), (*BASE_RGB, 1.0))
    base_T = robot.T_base @ _frame_z_to(axis1, -(0.5 * h_joint + 0.01 * L) * axis1)
    pieces.append(Piece("base", 0, base_T, base, "base"))

    for i, (joint, link) in enumerate(zip(robot.joints, robot.links, strict=True), start=1):
        axis = np.asarray(joint.axis, dtype=float)
        # frame {i-1} in the frame of pinocchio joint i-1 (the housing sits on link i-1)
        P = np.asarray(model.jointPlacements[i].homogeneous, dtype=float)
        if joint.type == "revolute":
            housing = trimesh.creation.cylinder(radius=r_joint, height=h_joint, sections=32)
            pieces.append(
                Piece(f"joint{i}", i - 1, P @ _frame_z_to(axis), _paint(housing, (*JOINT_RGB, 1.0)), "joint")
            )
        else:
            lo, hi = float(joint.lower), float(joint.upper)
            rail = trimesh.creation.box(extents=[0.025 * L, 0.025 * L, max(hi - lo, 1e-3)])
            T_rail = P @ _frame_z_to(axis, 0.5 * (lo + hi) * axis)
            pieces.append(Piece(f"rail{i}", i - 1, T_rail, _paint(rail, (*RAIL_RGB, 1.0)), "rail"))
            carriage = trimesh.creation.box(extents=[0.075 * L, 0.075 * L, 0.05 * L])
            pieces.append(
                Piece(
                    f"carriage{i}", i, _frame_z_to(axis), _paint(carriage, (*CARRIAGE_RGB, 1.0)), "carriage"
                )
            )
        # link body in joint frame i: along the axis for the d part, then across for the a part
        Fi = robot.F[i - 1]
        p = Fi[:3, 3]
        d_part = float(p @ axis) * axis
        corner = d_part
        for k, (start, end) in enumerate(((np.zeros(3), corner), (corner, p))):
            if np.linalg.norm(end - start) > 1e-9:
                pieces.append(
                    Piece(f"link{i}_{'da'[k]}", i, np.eye(4), _rod(start, end, r_link, LINK_RGB), "link")
                )
        if not link.massless and link.mass > 0:
            c = Fi[:3, :3] @ link.u_c + p
            radius = max(0.045 * L * (link.mass / m_max) ** (1.0 / 3.0), 0.022 * L)
            sphere = _paint(trimesh.creation.icosphere(subdivisions=2, radius=radius), (*COM_RGB, 1.0))
            pieces.append(Piece(f"com{i}", i, _translation(c), sphere, "com"))
    n = robot.dof
    tip = _paint(trimesh.creation.icosphere(subdivisions=2, radius=0.022 * L), (*JOINT_RGB, 1.0))
    pieces.append(Piece("tip", n, robot.F[n - 1] @ np.eye(4), tip, "tip"))
    return pieces


def _translation(p) -> np.ndarray:
    T = np.eye(4)
    T[:3, 3] = p
    return T


def link_hull(robot: Robot, link: int) -> trimesh.Trimesh | None:
    """Convex hull of the pieces on pinocchio joint ``link``, in that joint frame (for highlighting)."""
    points = [
        trimesh.transform_points(p.mesh.vertices, p.placement) for p in robot_pieces(robot) if p.joint == link
    ]
    if not points:
        return None
    pts = np.concatenate(points)
    if len(pts) > 20000:
        pts = pts[:: len(pts) // 20000 + 1]
    try:
        return trimesh.convex.convex_hull(pts)
    except Exception:  # degenerate (flat or a single point): fall back to the bounding box
        lo, hi = pts.min(axis=0), pts.max(axis=0)
        box = trimesh.creation.box(extents=np.maximum(hi - lo, 1e-3))
        box.apply_translation(0.5 * (lo + hi))
        return box
