"""One robot in one viser scene: meshes, lecture frames, the vectors ⁱu_{i+1} and ⁱu_Ci, torque overlays.

Conventions (viser's): +Z is up, quaternions are (w, x, y, z), lengths in m. The robot's root frame
is viser's world frame (``root`` is a plain, unmoved group node); nothing is rotated to make gravity
point down — :mod:`app.viewer.camera` points the camera so that it does.

Scene tree under ``root`` (default ``/robot``)::

    links/j0/j1/…/j{i}         pinocchio joint frame i, nested like the chain (local pose liMi[i]; j0 is
                               the root frame), moved by update()
    …/j{i}/v*, joint*, …       the visual pieces of app.viewer.geometry, fixed in their joint frame
    …/j{i}/frame_{i}           the lecture frame {i} = joint frame i · F_i (frame_0 = T_base on j0)
    …/j{i}/vectors/…           ⁱu_Ci and (joint i revolute) ⁱ⁻¹u_i: fixed in joint frame i, drawn once
    …/j{i}/label_u_*           their labels
    …/j{i}/highlight           tinted hull of link i (set_highlight)
    vectors/…                  ⁱ⁻¹u_i across prismatic joints, in the world (redrawn when shown)
    torque/{part}              ONE line-segments node per torque part: the arcs/arrow shafts of all joints
    torque/heads               ONE batched cone mesh: the arrowheads of every part and joint
    trace/{name}/…             vectors drawn with show_vector() (for the Newton–Euler stepper)

Torque overlays (lecture eq. 8.1 parts, N·m for revolute, N for prismatic joints):

* revolute joint i: an arc about the joint axis, centred at the origin of frame {i-1}, starting at the
  direction of x_i (projected into the plane normal to the axis); swept angle = π·τ/τ_ref, signed by
  the right-hand rule about the axis, saturated at 330° (two ticks before the arrowhead mark it);
* prismatic joint i: an arrow parallel to the axis, starting next to the origin of frame {i-1};
  length = ℓ_ref·f/f_ref (ℓ_ref = 0.2·size), saturated at 2.5·ℓ_ref, ticks likewise;
* each part has its own radius (the total outermost), the same for every joint.

τ_ref (f_ref) is the largest gravity torque (force) of the robot over its named poses and a few seeded
random ones, so that the heaviest static load sweeps half a turn.
"""

from __future__ import annotations

import math
import threading
from collections.abc import Iterable, Mapping, Sequence

import numpy as np
import pinocchio as pin
import trimesh

from app.dynamics.chain import Robot

from .colors import PART_COLORS, PART_ORDER, hex_to_rgb
from .geometry import link_hull, robot_pieces, robot_size

ARC_SEGMENTS = 32  # segments per arc (or per prismatic arrow shaft)
SEGMENTS_PER_JOINT = ARC_SEGMENTS + 2  # + two saturation ticks
MAX_ANGLE = math.radians(330.0)
PRISMATIC_MAX = 2.5  # saturation length in units of ℓ_ref
U_NEXT_RGB = (0.09, 0.75, 0.81)  # ⁱu_{i+1}, tab:cyan
U_C_RGB = (0.74, 0.74, 0.13)  # ⁱu_Ci, tab:olive
HIGHLIGHT_RGB = (1.0, 0.84, 0.0)
GHOST_OPACITY = 0.3

_SUP = str.maketrans("0123456789", "⁰¹²³⁴⁵⁶⁷⁸⁹")
_SUB = str.maketrans("0123456789", "₀₁₂₃₄₅₆₇₈₉")


def _sup(i: int) -> str:
    return str(i).translate(_SUP)


def _sub(i: int) -> str:
    return str(i).translate(_SUB)


def _rgb(colour) -> tuple[float, float, float]:
    """A colour given as '#rrggbb', a part name, or an RGB tuple (0 … 1 floats or 0 … 255 ints)."""
    if isinstance(colour, str):
        if colour in PART_COLORS:
            return PART_COLORS[colour].rgb
        return hex_to_rgb(colour)
    c = np.asarray(colour, dtype=float).reshape(-1)
    if c.shape != (3,):
        raise ValueError(f"colour {colour!r}: expected '#rrggbb' or 3 numbers")
    if np.issubdtype(np.asarray(colour).dtype, np.integer) or c.max() > 1.0:
        c = c / 255.0
    return (float(c[0]), float(c[1]), float(c[2]))


def _hex(rgb) -> str:
    return "#" + "".join(f"{round(255 * float(c)):02x}" for c in rgb)


def quat_z_to(d: np.ndarray) -> np.ndarray:
    """Quaternions (w, x, y, z) that turn e_z onto the unit vectors ``d`` (N, 3)."""
    d = np.asarray(d, dtype=float)
    q = np.empty((len(d), 4))
    q[:, 0] = 1.0 + d[:, 2]
    q[:, 1] = -d[:, 1]
    q[:, 2] = d[:, 0]
    q[:, 3] = 0.0
    flip = q[:, 0] < 1e-9  # d = −e_z: half a turn about x
    q[flip] = (0.0, 1.0, 0.0, 0.0)
    return q / np.linalg.norm(q, axis=1, keepdims=True)


def _quat_wxyz(R: np.ndarray) -> np.ndarray:
    x, y, z, w = pin.Quaternion(np.asarray(R, dtype=float)).coeffs()
    return np.array([w, x, y, z])


def _rotation_from_wxyz(q: np.ndarray) -> np.ndarray:
    w, x, y, z = (float(v) for v in q)
    return pin.Quaternion(w, x, y, z).normalized().toRotationMatrix()


def _node_pose(handle) -> np.ndarray:
    """4×4 pose of a scene node in its parent node, as held by the viser handle (what was sent)."""
    T = np.eye(4)
    T[:3, :3] = _rotation_from_wxyz(handle.wxyz)
    T[:3, 3] = handle.position
    return T


def _perpendicular(axis: np.ndarray, hints: Iterable[np.ndarray]) -> np.ndarray:
    """The first hint projected into the plane normal to ``axis`` that is not (nearly) parallel to it."""
    for h in [*hints, np.array([1.0, 0.0, 0.0]), np.array([0.0, 1.0, 0.0])]:
        v = h - (h @ axis) * axis
        norm = np.linalg.norm(v)
        if norm > 0.2:
            return v / norm
    raise AssertionError("unreachable: x or y is never parallel to a unit axis")


class _Arrows:
    """N arrows as one line-segments node (shafts) and one batched cone mesh (heads)."""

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
        length = np.linalg.norm(vectors, axis=1)
        safe = np.where(length > 1e-12, length, 1.0)
        direction = np.where(length[:, None] > 1e-12, vectors / safe[:, None], np.array([0.0, 0.0, 1.0]))
        head = np.minimum(length, self.head_length)
        self.starts, self.vectors = np.array(starts, dtype=float), np.array(vectors, dtype=float)
        if not send:
            return
        tips = starts + vectors
        bases = tips - direction * head[:, None]
        self.lines.points = np.stack([starts, bases], axis=1)
        self.heads.batched_positions = bases
        self.heads.batched_wxyzs = quat_z_to(direction)
        self.heads.batched_scales = head / self.head_length


class RobotScene:
    """The viewer of one robot in one viser scene (a ``client.scene`` or ``server.scene``).

    Call the methods from one thread at a time (the web server calls them inside
    ``with client.atomic():`` and then ``client.flush()``); each instance owns its own ``pin.Data``.
    """

    def __init__(
        self,
        scene_api,
        robot: Robot,
        root: str = "/robot",
        *,
        torque_ref: float | None = None,
        force_ref: float | None = None,
        q: Sequence[float] | None = None,
    ):
        if robot.pin_model is None:
            raise ValueError(f"robot '{robot.id}' has no pinocchio model")
        self.robot = robot
        self.root = "/" + root.strip("/")
        self._scene = scene_api
        self._lock = threading.Lock()
        self._removed = False
        self._model = robot.pin_model
        self._data = self._model.createData()  # this scene's own Data (pin.Data is not thread-safe)
        n = self.n = robot.dof
        self.size = L = robot_size(robot)

        self._prismatic = robot.is_prismatic.copy()
        self._prismatic_idx = np.flatnonzero(self._prismatic)
        self._axis_local = np.array([np.asarray(j.axis, dtype=float) for j in robot.joints])
        self._F = np.asarray(robot.F, dtype=float)
        # frame {i-1} in pinocchio joint frame i-1 (jointPlacement_i): origin of joint i, i = 1 … n
        self._P = np.array([self._model.jointPlacements[i].homogeneous for i in range(1, n + 1)])
        # arcs start at x_i (frame {i} = joint frame i · F_i), projected into the plane normal to the axis
        self._e1_local = np.array(
            [
                _perpendicular(self._axis_local[i], (self._F[i, :3, 0], self._F[i, :3, 1], self._F[i, :3, 3]))
                for i in range(n)
            ]
        )
        self._u_c_joint = np.array(
            [self._F[i, :3, :3] @ robot.links[i].u_c + self._F[i, :3, 3] for i in range(n)]
        )

        self.torque_ref, self.force_ref = self._references(torque_ref, force_ref)
        self.prismatic_ref_length = 0.2 * L
        P = len(PART_ORDER)
        self._radius0, self._dradius = 0.085 * L, 0.026 * L
        # total (first in PART_ORDER) outermost
        self.radii = {part: self._radius0 + self._dradius * (P - 1 - k) for k, part in enumerate(PART_ORDER)}
        self._radius_by_part = np.array([self.radii[p] for p in PART_ORDER])
        self._s = np.linspace(0.0, 1.0, ARC_SEGMENTS + 1)
        self._thickness = 0.0095 * L
        self._head_radius, self._head_length = 0.019 * L, 0.05 * L

        self._build_nodes()
        self._state: dict = {}
        self._q = None
        self._overlays = {"parts": [], "frames": False, "vectors": False}
        q0 = self._default_q() if q is None else np.asarray(q, dtype=float)
        self.update(q0, {}, self._overlays)

    # ----------------------------------------------------------------------------------- set-up

    def _default_q(self) -> np.ndarray:
        if self.robot.poses:
            return np.asarray(next(iter(self.robot.poses.values())), dtype=float)
        return np.clip(np.zeros(self.n), self.robot.lower, self.robot.upper)

    def _references(self, torque_ref, force_ref) -> tuple[float, float]:
        """τ_ref (N·m), f_ref (N): the largest gravity torque/force over named and seeded random poses."""
        robot, model = self.robot, self._model
        data = model.createData()
        lo = np.maximum(robot.lower, -math.pi)
        hi = np.minimum(robot.upper, math.pi)
        rng = np.random.default_rng(0)
        poses = [np.asarray(p, dtype=float) for p in robot.poses.values()]
        poses += [np.clip(np.zeros(self.n), lo, hi)] + [rng.uniform(lo, hi) for _ in range(16)]
        g = np.array([np.abs(pin.computeGeneralizedGravity(model, data, q)) for q in poses])
        rev, pri = ~self._prismatic, self._prismatic
        total_mass = sum(lk.mass for lk in robot.links) or 1.0
        t_ref = float(g[:, rev].max()) if rev.any() else 0.0
        f_ref = float(g[:, pri].max()) if pri.any() else 0.0
        if t_ref < 1e-6:
            t_ref = 9.81 * total_mass * 0.5 * self.size
        if f_ref < 1e-6:
            f_ref = 9.81 * total_mass
        return (float(torque_ref) if torque_ref else t_ref, float(force_ref) if force_ref else f_ref)

    def _build_nodes(self) -> None:
        s, root, n, L = self._scene, self.root, self.n, self.size
        self._root = s.add_frame(root, show_axes=False)
        # joint frames nested like the chain: node i's local pose is pinocchio's liMi[i], so a revolute
        # joint costs one orientation message per update and a prismatic joint one position message
        self._link_names = [f"{root}/links/j0"]
        for i in range(1, n + 1):
            self._link_names.append(f"{self._link_names[-1]}/j{i}")
        self._links = [s.add_frame(name, show_axes=False) for name in self._link_names]
        self._link_pose = np.zeros((n + 1, 7))  # last sent (x, y, z, w, qx, qy, qz) per node
        self._link_pose[:, 3] = 1.0
        self._meshes = []
        self._ghosts = None  # translucent copies of the meshes, made on first use
        self._see_through = False
        for piece in robot_pieces(self.robot):
            T = piece.placement
            self._meshes.append(
                s.add_glb(
                    f"{self._link_names[piece.joint]}/{piece.name}",
                    glb_data=piece.glb(),
                    wxyz=_quat_wxyz(T[:3, :3]),
                    position=T[:3, 3],
                )
            )
        # lecture frames {0} … {n}, fixed in their joint frame
        self._frame_local = [self.robot.T_base.copy()] + [self._F[i] for i in range(n)]
        self._frames = []
        for i, T in enumerate(self._frame_local):
            fr = s.add_frame(
                f"{self._link_names[i]}/frame_{i}",
                axes_length=0.09 * L,
                axes_radius=0.0045 * L,
                origin_radius=0.008 * L,
                wxyz=_quat_wxyz(T[:3, :3]),
                position=T[:3, 3],
                visible=False,
            )
            s.add_label(
                f"{self._link_names[i]}/frame_{i}/label",
                f"{{{i}}}",
                position=(0.02 * L, 0.02 * L, 0.02 * L),
                anchor="bottom-left",
                font_screen_scale=0.9,
            )
            self._frames.append(fr)
        # vector labels: ⁱu_{i+1} near the tip origin i+1 (on frame {i+1}), ⁱu_Ci at the middle of the vector
        self._u_labels = []
        for i in range(n):
            self._u_labels.append(
                s.add_label(
                    f"{self._link_names[i + 1]}/label_u_next_{i}",
                    f"{_sup(i)}u{_sub(i + 1)}",
                    position=0.5 * self._F[i, :3, 3] if not self._prismatic[i] else self._F[i, :3, 3],
                    anchor="top-right",
                    font_screen_scale=0.85,
                    visible=False,
                )
            )
            self._u_labels.append(
                s.add_label(
                    f"{self._link_names[i + 1]}/label_u_c_{i + 1}",
                    f"{_sup(i + 1)}u_C{_sub(i + 1)}",
                    position=0.5 * (self._F[i, :3, 3] + self._u_c_joint[i]),
                    anchor="bottom-right",
                    font_screen_scale=0.85,
                    visible=False,
                )
            )
        # the vectors: ⁱu_Ci is fixed in joint frame i, and so is ⁱ⁻¹u_i when joint i is revolute (its
        # joint frame keeps the origin of {i-1}): those are drawn once under the joint node and cost
        # nothing per update; ⁱ⁻¹u_i across a prismatic joint i is redrawn in the world frame.
        arrow_size = {"thickness": 0.008 * L, "head_radius": 0.02 * L, "head_length": 0.05 * L}
        self._vector_groups = []  # (link i, arrows, [(kind, index), …])
        for i in range(1, n + 1):
            items, starts, vecs, colours = [], [], [], []
            if not self._prismatic[i - 1]:
                items.append(("u_next", i - 1))
                starts.append(np.zeros(3))
                vecs.append(self._F[i - 1, :3, 3])
                colours.append(U_NEXT_RGB)
            items.append(("u_c", i))
            starts.append(self._F[i - 1, :3, 3])
            vecs.append(self._u_c_joint[i - 1] - self._F[i - 1, :3, 3])
            colours.append(U_C_RGB)
            arrows = _Arrows(
                s, f"{self._link_names[i]}/vectors", np.array(colours), visible=False, **arrow_size
            )
            arrows.set(np.array(starts), np.array(vecs))
            self._vector_groups.append((i, arrows, items))
        self._prismatic_u = np.flatnonzero(self._prismatic)  # joint i-1 (0-based) → ⁱ⁻¹u_i in the world
        self._vectors_world = None
        if self._prismatic_u.size:
            self._vectors_world = _Arrows(
                s,
                f"{root}/vectors",
                np.array([U_NEXT_RGB] * self._prismatic_u.size),
                visible=False,
                **arrow_size,
            )
        self._vectors_visible = False
        # torque overlays: one line node per part, one cone node for all heads
        self._part_lines = {}
        for part in PART_ORDER:
            self._part_lines[part] = s.add_line_segments(
                f"{root}/torque/{part}",
                np.zeros((n * SEGMENTS_PER_JOINT, 2, 3)),
                PART_COLORS[part].rgb,
                thickness=self._thickness,
                visible=False,
            )
        P = len(PART_ORDER)
        cone = trimesh.creation.cone(radius=self._head_radius, height=self._head_length, sections=16)
        head_colours = np.repeat(np.array([PART_COLORS[p].rgb for p in PART_ORDER]), n, axis=0)
        self._heads = s.add_batched_meshes_simple(
            f"{root}/torque/heads",
            cone.vertices,
            cone.faces,
            batched_wxyzs=np.tile([1.0, 0.0, 0.0, 0.0], (P * n, 1)),
            batched_positions=np.zeros((P * n, 3)),
            batched_scales=np.zeros(P * n),
            batched_colors=np.round(head_colours * 255).astype(np.uint8),
            lod="off",
            cast_shadow=False,
            receive_shadow=False,
        )
        self._trace: dict[str, tuple] = {}
        self._highlight_nodes: dict[int, object] = {}
        self._highlight: tuple[int, tuple] | None = None

    # ----------------------------------------------------------------------------------- update

    def update(
        self,
        q: Sequence[float],
        parts: Mapping[str, Sequence[float]] | None = None,
        overlays: Mapping | None = None,
    ) -> None:
        """Move the robot to ``q`` and draw the torque parts switched on in ``overlays``.

        ``parts``: {"total"|"inertial"|"coriolis"|"gravity"|"friction"|"tool": n values, N·m or N};
        ``overlays``: {"parts": [names], "frames": bool, "vectors": bool, "see_through": bool}. A part
        that is switched on but missing from ``parts`` is hidden. ``see_through`` (default: frames or
        vectors on) swaps the meshes for translucent copies, so that frames and vectors inside the
        links can be seen; the copies are sent to the browser the first time they are needed.
        """
        with self._lock:
            self._check_alive()
            q = self._check_vector("q", q)
            overlays = dict(overlays or {})
            shown = list(overlays.get("parts", []))
            unknown = [p for p in shown if p not in PART_COLORS]
            if unknown:
                raise ValueError(f"unknown torque parts {unknown}; expected some of {list(PART_ORDER)}")
            unknown = [p for p in (parts or {}) if p not in PART_COLORS]
            if unknown:
                raise ValueError(f"unknown torque parts {unknown}; expected some of {list(PART_ORDER)}")
            values = {p: self._check_vector(f"parts[{p!r}]", v) for p, v in (parts or {}).items()}
            frames = bool(overlays.get("frames", False))
            vectors = bool(overlays.get("vectors", False))
            self._overlays = {
                "parts": shown,
                "frames": frames,
                "vectors": vectors,
                "see_through": bool(overlays.get("see_through", frames or vectors)),
            }
            self._q = q
            R, t = self._kinematics(q)
            self._draw_parts(R, t, values, set(shown))
            for fr in self._frames:
                fr.visible = frames
            self._draw_vectors(R, t, vectors)
            self._set_see_through(self._overlays["see_through"])

    def _check_alive(self) -> None:
        if self._removed:
            raise RuntimeError("this RobotScene was removed")

    def _check_vector(self, name: str, v) -> np.ndarray:
        a = np.asarray(v, dtype=float).reshape(-1)
        if a.shape != (self.n,):
            raise ValueError(f"{name} has {a.size} entries; robot '{self.robot.id}' has {self.n} joints")
        if not np.all(np.isfinite(a)):
            raise ValueError(f"{name} contains non-finite values: {a.tolist()}")
        return a

    def _kinematics(self, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Forward kinematics on this scene's Data; moves the joint nodes; returns oMi as (R, t)."""
        pin.forwardKinematics(self._model, self._data, q)
        n = self.n
        R = np.empty((n + 1, 3, 3))
        t = np.empty((n + 1, 3))
        for i in range(n + 1):
            M = self._data.oMi[i]
            R[i] = M.rotation
            t[i] = M.translation
            if i:
                xyzq = pin.SE3ToXYZQUAT(self._data.liMi[i])
                last = self._link_pose[i]
                node = self._links[i]
                if not np.array_equal(xyzq[:3], last[:3]):
                    node.position = xyzq[:3]
                    last[:3] = xyzq[:3]
                wxyz = (xyzq[6], xyzq[3], xyzq[4], xyzq[5])
                if not np.array_equal(wxyz, last[3:]):
                    node.wxyz = wxyz
                    last[3:] = wxyz
        return R, t

    def _draw_parts(self, R, t, values: dict[str, np.ndarray], shown: set[str]) -> None:
        n = self.n
        # origin of frame {i-1} = oMi[i-1] · jointPlacement_i; axis and arc start in the world
        centre = np.einsum("nij,nj->ni", R[:-1], self._P[:, :3, 3]) + t[:-1]
        axis = np.einsum("nij,nj->ni", R[1:], self._axis_local)
        e1 = np.einsum("nij,nj->ni", R[1:], self._e1_local)
        e2 = np.cross(axis, e1)
        pri = self._prismatic[None, :, None]
        v = np.array([values.get(p, np.zeros(n)) for p in PART_ORDER])  # (P, n)
        have = np.array([p in values for p in PART_ORDER])
        visible = np.array([p in shown for p in PART_ORDER]) & have
        raw_angle = np.pi * v / self.torque_ref
        angle = np.clip(raw_angle, -MAX_ANGLE, MAX_ANGLE)
        ref_len = self.prismatic_ref_length
        raw_len = ref_len * v / self.force_ref
        length = np.clip(raw_len, -PRISMATIC_MAX * ref_len, PRISMATIC_MAX * ref_len)
        saturated = np.where(
            self._prismatic, np.abs(raw_len) > PRISMATIC_MAX * ref_len, np.abs(raw_angle) > MAX_ANGLE
        )
        radius = self._radius_by_part[:, None]  # (P, 1)
        sign = np.where(v >= 0.0, 1.0, -1.0)
        cos, sin = np.cos(angle)[..., None], np.sin(angle)[..., None]
        end = np.where(
            pri,
            centre + radius[..., None] * e1 + length[..., None] * axis,
            centre + radius[..., None] * (cos * e1 + sin * e2),
        )  # (P, n, 3)
        tangent = sign[..., None] * np.where(pri, axis, cos * e2 - sin * e1)
        rows = np.flatnonzero(visible)
        if rows.size:
            segs = self._segments(rows, centre, axis, e1, e2, angle, length, saturated, sign, end, tangent)
            for k, row in enumerate(rows):
                self._part_lines[PART_ORDER[row]].points = segs[k]
            self._heads.batched_positions = end.reshape(-1, 3)
            self._heads.batched_wxyzs = quat_z_to(tangent.reshape(-1, 3))
        for k, part in enumerate(PART_ORDER):
            self._part_lines[part].visible = bool(visible[k])
        # heads shrink with short arcs/shafts instead of piling up as beads at near-zero torques
        drawn = np.where(self._prismatic, np.abs(length), np.abs(angle) * radius)
        # (in steps of 1/8, so that the scales message is only sent when a step changes)
        head = np.round(8.0 * np.clip(drawn / self._head_length, 0.0, 1.0)) / 8.0 * visible[:, None]
        self._heads.batched_scales = head.reshape(-1).astype(np.float32)
        self._state = {
            "centre": centre,
            "axis": axis,
            "e1": e1,
            "values": v,
            "have": have,
            "visible": visible,
            "angle": angle,
            "length": length,
            "saturated": saturated,
            "end": end,
        }

    def _segments(self, rows, centre, axis, e1, e2, angle, length, saturated, sign, end, tangent):
        """Line segments (len(rows), n·SEGMENTS_PER_JOINT, 2, 3) of the parts ``rows``: the arc (or the
        prismatic shaft) in ARC_SEGMENTS pieces, then two saturation ticks."""
        n, K, V = self.n, ARC_SEGMENTS, len(rows)
        r = self._radius_by_part[rows][:, None, None, None]  # (V, 1, 1, 1)
        theta = (angle[rows][:, :, None] * self._s)[..., None]  # (V, n, K+1, 1)
        pts = centre[None, :, None] + r * (
            np.cos(theta) * e1[None, :, None] + np.sin(theta) * e2[None, :, None]
        )
        pri = self._prismatic_idx
        if pri.size:  # shafts parallel to the axis, beside the origin of {i-1}
            stroke = (length[rows][:, pri, None] * self._s)[..., None]
            pts[:, pri] = (centre[None, pri, None] + r * e1[None, pri, None]) + stroke * axis[None, pri, None]
        segs = np.empty((V, n, SEGMENTS_PER_JOINT, 2, 3))
        segs[:, :, :K, 0] = pts[:, :, :-1]
        segs[:, :, :K, 1] = pts[:, :, 1:]
        # unused segments are collapsed onto the joint's origin, inside its housing or link mesh (a
        # zero-length segment still shows as a dot): the ticks unless saturated, and whole arcs that
        # are too short to read
        segs[:, :, K:] = centre[None, :, None, None, :]
        sat = saturated[rows]
        if sat.any():
            self._ticks(segs, rows, sat, centre, axis, e1, e2, angle, sign, end, tangent)
        drawn = np.where(self._prismatic, np.abs(length[rows]), np.abs(angle[rows]) * r[:, :, 0, 0])
        tiny = drawn < 0.25 * self._head_length
        if tiny.any():
            segs[tiny] = np.broadcast_to(centre[None], (V, n, 3))[tiny][:, None, None, :]
        return segs.reshape(V, -1, 2, 3)

    def _ticks(self, segs, rows, sat, centre, axis, e1, e2, angle, sign, end, tangent) -> None:
        """Two short bars across the arc (shaft) just behind the arrowhead of every saturated entry."""
        K, half = ARC_SEGMENTS, 0.7 * self._head_radius
        v_idx, j_idx = np.nonzero(sat)
        part = rows[v_idx]
        r = self._radius_by_part[part][:, None]
        pri = self._prismatic[j_idx][:, None]
        for k, back in enumerate((1.3, 2.0)):
            gap = back * self._head_length
            th = (angle[part, j_idx] - sign[part, j_idx] * gap / r[:, 0])[:, None]
            radial = np.cos(th) * e1[j_idx] + np.sin(th) * e2[j_idx]
            pos = np.where(pri, end[part, j_idx] - tangent[part, j_idx] * gap, centre[j_idx] + r * radial)
            across = np.where(pri, e1[j_idx], radial)
            segs[v_idx, j_idx, K + k, 0] = pos - half * across
            segs[v_idx, j_idx, K + k, 1] = pos + half * across

    def _set_see_through(self, on: bool) -> None:
        if on == self._see_through:
            return
        if on and self._ghosts is None:
            self._ghosts = []
            for piece in robot_pieces(self.robot):
                T = piece.placement
                rgb = np.asarray(piece.mesh.visual.vertex_colors, dtype=float)[:, :3].mean(axis=0)
                self._ghosts.append(
                    self._scene.add_mesh_simple(
                        f"{self._link_names[piece.joint]}/{piece.name}_ghost",
                        piece.mesh.vertices,
                        piece.mesh.faces,
                        color=tuple(int(c) for c in 0.5 * rgb + 0.5 * 200.0),
                        opacity=GHOST_OPACITY,
                        cast_shadow=False,
                        receive_shadow=False,
                        wxyz=_quat_wxyz(T[:3, :3]),
                        position=T[:3, 3],
                        visible=False,
                    )
                )
        for mesh in self._meshes:
            mesh.visible = not on
        for ghost in self._ghosts or ():
            ghost.visible = on
        self._see_through = on

    def _draw_vectors(self, R, t, visible: bool) -> None:
        self._vectors_visible = visible
        for _, arrows, _ in self._vector_groups:
            arrows.group.visible = visible
        for label in self._u_labels:
            label.visible = visible
        if self._vectors_world is not None:
            self._vectors_world.group.visible = visible
            origins, _ = self._origins_and_coms(R, t)
            j = self._prismatic_u
            self._vectors_world.set(origins[j], origins[j + 1] - origins[j], send=visible)

    def _origins_and_coms(self, R, t) -> tuple[np.ndarray, np.ndarray]:
        """World origins of the lecture frames {0} … {n} and centres of mass C_1 … C_n."""
        origins = np.empty((self.n + 1, 3))
        origins[0] = self.robot.T_base[:3, 3]
        origins[1:] = np.einsum("nij,nj->ni", R[1:], self._F[:, :3, 3]) + t[1:]
        coms = np.einsum("nij,nj->ni", R[1:], self._u_c_joint) + t[1:]
        return origins, coms

    # --------------------------------------------------------------------------------- snapshot

    def snapshot(self) -> dict:
        """The drawn state as plain JSON-ready data (SI units, world frame, quaternions wxyz).

        ``parts[part][i]`` for joint i (0-based): ``type``, ``centre`` (origin of frame {i}, 1-based
        {i-1}), ``axis``, ``radius``, ``value``, ``angle`` (signed rad, revolute) or ``length`` (signed m,
        prismatic), ``saturated``, ``colour``, ``visible``; ``frames[i]``: pose of the lecture frame {i}
        read back from the scene nodes; ``vectors``: the u vectors; ``trace``: show_vector() arrows.
        """
        with self._lock:
            self._check_alive()
            st = self._state
            parts: dict[str, list] = {}
            for k, part in enumerate(PART_ORDER):
                rows = []
                for i in range(self.n):
                    row = {
                        "joint": i,
                        "type": "prismatic" if self._prismatic[i] else "revolute",
                        "centre": st["centre"][i].tolist(),
                        "axis": st["axis"][i].tolist(),
                        "start_direction": st["e1"][i].tolist(),
                        "radius": float(self._radius_by_part[k]),
                        "value": float(st["values"][k, i]) if st["have"][k] else None,
                        "saturated": bool(st["saturated"][k, i]),
                        "end": st["end"][k, i].tolist(),
                        "colour": PART_COLORS[part].hex,
                        "visible": bool(self._part_lines[part].visible),
                    }
                    if self._prismatic[i]:
                        row["length"] = float(st["length"][k, i])
                    else:
                        row["angle"] = float(st["angle"][k, i])
                    rows.append(row)
                parts[part] = rows
            frames = []
            link_poses = self._link_poses()
            for i, fr in enumerate(self._frames):
                T = link_poses[i] @ _node_pose(fr)
                frames.append(
                    {
                        "index": i,
                        "name": f"frame_{i}",
                        "matrix": T.tolist(),
                        "position": T[:3, 3].tolist(),
                        "wxyz": _quat_wxyz(T[:3, :3]).tolist(),
                        "visible": bool(fr.visible),
                    }
                )
            vectors = self._drawn_vectors(link_poses)
            trace = {
                name: {"origin": o.tolist(), "vector": v.tolist(), "colour": _hex(c), "label": lab}
                for name, (_, o, v, c, lab) in self._trace.items()
            }
            return {
                "robot": self.robot.id,
                "q": self._q.tolist(),
                "overlays": {
                    "parts": list(self._overlays["parts"]),
                    "frames": self._overlays["frames"],
                    "vectors": self._overlays["vectors"],
                    "see_through": self._see_through,
                },
                "torque_ref": self.torque_ref,
                "force_ref": self.force_ref,
                "prismatic_ref_length": self.prismatic_ref_length,
                "parts": parts,
                "frames": frames,
                "vectors": vectors,
                "trace": trace,
                "highlight": None
                if self._highlight is None
                else {"link": self._highlight[0], "colour": _hex(self._highlight[1])},
            }

    def _link_poses(self) -> list[np.ndarray]:
        """World poses of the joint nodes j0 … jn, composed from what the viser handles hold."""
        poses, T = [], _node_pose(self._root)
        for node in self._links:  # nested like the chain
            T = T @ _node_pose(node)
            poses.append(T)
        return poses

    def _drawn_vectors(self, link_poses: list[np.ndarray]) -> dict:
        """The drawn ⁱu_{i+1} and ⁱu_Ci in the world frame, read back from the arrows' node geometry."""
        out: dict = {"visible": self._vectors_visible, "u_next": [], "u_c": []}
        for i, arrows, items in self._vector_groups:
            T = link_poses[i]
            for k, (kind, index) in enumerate(items):
                origin = T[:3, :3] @ arrows.starts[k] + T[:3, 3]
                vector = T[:3, :3] @ arrows.vectors[k]
                out[kind].append({"index": index, "origin": origin.tolist(), "vector": vector.tolist()})
        if self._vectors_world is not None:
            for k, j in enumerate(self._prismatic_u):
                out["u_next"].append(
                    {
                        "index": int(j),
                        "origin": self._vectors_world.starts[k].tolist(),
                        "vector": self._vectors_world.vectors[k].tolist(),
                    }
                )
        out["u_next"].sort(key=lambda row: row["index"])
        return out

    # ------------------------------------------------------------------ Newton–Euler stepper API

    def show_vector(
        self,
        name: str,
        origin: Sequence[float],
        vector: Sequence[float],
        colour="#9467bd",
        label: str | None = None,
    ) -> None:
        """Draw (or move) the arrow ``name`` from ``origin`` along ``vector`` (world frame, m; scale
        forces or accelerations to lengths before calling). ``colour``: '#rrggbb', a part name or RGB."""
        with self._lock:
            self._check_alive()
            o = np.asarray(origin, dtype=float).reshape(3)
            v = np.asarray(vector, dtype=float).reshape(3)
            rgb = _rgb(colour)
            key = "".join(c if c.isalnum() or c in "-_" else "_" for c in name) or "vector"
            entry = self._trace.get(name)
            if entry is not None and entry[3] != rgb:
                entry[0][0].group.remove()
                entry = None
            if entry is None:
                L = self.size
                arrows = _Arrows(
                    self._scene,
                    f"{self.root}/trace/{key}",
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
                        f"{self.root}/trace/{key}/label", label, position=o + v, anchor="bottom-left"
                    )
                else:
                    nodes[1].text = label
                    nodes[1].position = o + v
            elif nodes[1] is not None:
                nodes[1].remove()
                nodes[1] = None
            self._trace[name] = (nodes, o, v, rgb, label)

    def clear_vectors(self) -> None:
        """Remove every arrow drawn with :meth:`show_vector`."""
        with self._lock:
            self._check_alive()
            for nodes, *_ in self._trace.values():
                nodes[0].group.remove()
            self._trace.clear()

    def set_highlight(self, link: int | None, colour=HIGHLIGHT_RGB) -> None:
        """Tint link ``link`` (0 = base, 1 … n) with a translucent hull; ``None`` clears the highlight."""
        with self._lock:
            self._check_alive()
            if link is not None and not 0 <= int(link) <= self.n:
                raise ValueError(
                    f"link {link} does not exist; robot '{self.robot.id}' has links 0 … {self.n}"
                )
            for node in self._highlight_nodes.values():
                node.visible = False
            self._highlight = None
            if link is None:
                return
            link = int(link)
            rgb = _rgb(colour)
            rgb255 = tuple(round(255 * c) for c in rgb)
            node = self._highlight_nodes.get(link)
            if node is None:
                hull = link_hull(self.robot, link)
                if hull is None:
                    raise ValueError(f"link {link} of robot '{self.robot.id}' has no visual geometry")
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
                self._highlight_nodes[link] = node
            node.color = rgb255  # viser casts assigned colours to int channels: send 0 … 255
            node.visible = True
            self._highlight = (link, rgb)

    # ------------------------------------------------------------------------------- misc

    def remove(self) -> None:
        """Remove every node this scene added (the whole ``root`` subtree)."""
        with self._lock:
            if self._removed:
                return
            self._removed = True
            self._root.remove()
