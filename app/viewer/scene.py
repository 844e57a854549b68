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

Torque overlays (lecture eq. 8.1 parts, N·m for revolute, N for prismatic joints): arcs about the
joint axes and arrows along prismatic axes, computed in :mod:`app.viewer.overlays` (numpy only, world
frame); this module only turns those arrays into viser nodes and reads them back (:meth:`snapshot`).
"""

from __future__ import annotations

import threading
from collections.abc import Mapping, Sequence

import numpy as np
import pinocchio as pin
import trimesh

from app.dynamics.chain import Robot
from app.notation import PART_ORDER, sub, sup

from . import overlays as ov
from .arrows import Arrows
from .colors import HIGHLIGHT_RGB, PART_COLORS, U_C_RGB, U_NEXT_RGB
from .geometry import robot_pieces
from .readback import drawn_vectors, link_poses, node_pose, quat_wxyz
from .scales import SCALE_MODES, scale_rows
from .trace import LABEL_SCREEN_SCALE, Trace

GHOST_OPACITY = 0.3
#: the total's arcs are drawn this much thicker than the parts' (its second cue besides black)
TOTAL_WIDTH = 1.5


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
        scale: str = "part",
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
        self.n = robot.dof
        # everything the overlays need that does not change with q (pure numpy, app.viewer.overlays)
        self.layout = lay = ov.OverlayLayout.from_robot(robot, torque_ref, force_ref)
        self.size = lay.size
        self.torque_ref, self.force_ref = lay.torque_ref, lay.force_ref
        self.prismatic_ref_length = lay.prismatic_ref_length
        self.radii = {part: float(r) for part, r in zip(PART_ORDER, lay.radii, strict=True)}
        self._prismatic = lay.prismatic
        self._F = lay.F

        if scale not in SCALE_MODES:
            raise ValueError(f"unknown scale mode {scale!r}; expected one of {list(SCALE_MODES)}")
        self.scale_mode = scale
        self._build_nodes()
        self._arcs: tuple[ov.JointAxes, ov.TorqueArcs] | None = None
        self._q = None
        self._overlays = {"parts": [], "frames": False, "vectors": False}
        self.label_scale = 1.0  # × the labels' normal size (overlays["label_scale"]: presentation mode)
        self._label_bases: list[float] | None = None
        q0 = self._default_q() if q is None else np.asarray(q, dtype=float)
        self.update(q0, {}, self._overlays)

    # ----------------------------------------------------------------------------------- set-up

    def _default_q(self) -> np.ndarray:
        if self.robot.poses:
            return np.asarray(next(iter(self.robot.poses.values())), dtype=float)
        return np.clip(np.zeros(self.n), self.robot.lower, self.robot.upper)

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
        corners = []  # the pieces' bounding boxes, 8 corners each, in their joint frame (for the camera)
        for piece in robot_pieces(self.robot):
            T = piece.placement
            lo, hi = piece.mesh.bounds
            box = np.array(
                [[x, y, z] for x in (lo[0], hi[0]) for y in (lo[1], hi[1]) for z in (lo[2], hi[2])]
            )
            corners.append((piece.joint, box @ T[:3, :3].T + T[:3, 3]))
            self._meshes.append(
                s.add_glb(
                    f"{self._link_names[piece.joint]}/{piece.name}",
                    glb_data=piece.glb(),
                    wxyz=quat_wxyz(T[:3, :3]),
                    position=T[:3, 3],
                )
            )
        self._corners = corners
        # lecture frames {0} … {n}, fixed in their joint frame
        self._frame_local = [self.robot.T_base.copy()] + [self._F[i] for i in range(n)]
        self._frames = []
        self._labels = []  # every label of the scene (their size follows set_label_scale)
        frame_texts = ov.frame_label_texts(self.layout, L)
        for i, T in enumerate(self._frame_local):
            fr = s.add_frame(
                f"{self._link_names[i]}/frame_{i}",
                axes_length=0.09 * L,
                axes_radius=0.0045 * L,
                origin_radius=0.008 * L,
                wxyz=quat_wxyz(T[:3, :3]),
                position=T[:3, 3],
                visible=False,
            )
            self._labels.append(
                s.add_label(
                    f"{self._link_names[i]}/frame_{i}/label",
                    frame_texts[i],
                    position=(0.02 * L, 0.02 * L, 0.02 * L),
                    anchor="bottom-left",
                    font_screen_scale=LABEL_SCREEN_SCALE,
                )
            )
            self._frames.append(fr)
        # vector labels: ⁱu_{i+1} near the tip origin i+1 (on frame {i+1}), ⁱu_Ci at the middle of the vector
        self._u_labels = []
        next_pos, c_pos = ov.u_label_positions(self.layout)
        for i in range(n):
            for kind, text, pos, anchor in (
                (f"u_next_{i}", f"{sup(i)}u{sub(i + 1)}", next_pos[i], "top-right"),
                (f"u_c_{i + 1}", f"{sup(i + 1)}u_C{sub(i + 1)}", c_pos[i], "bottom-right"),
            ):
                self._u_labels.append(
                    s.add_label(
                        f"{self._link_names[i + 1]}/label_{kind}",
                        text,
                        position=pos,
                        anchor=anchor,
                        font_screen_scale=LABEL_SCREEN_SCALE,
                        visible=False,
                    )
                )
        self._labels.extend(self._u_labels)
        # the vectors: ⁱu_Ci is fixed in joint frame i, and so is ⁱ⁻¹u_i when joint i is revolute (its
        # joint frame keeps the origin of {i-1}): those are drawn once under the joint node and cost
        # nothing per update; ⁱ⁻¹u_i across a prismatic joint i is redrawn in the world frame.
        arrow_size = {"thickness": 0.008 * L, "head_radius": 0.02 * L, "head_length": 0.05 * L}
        self._vector_groups = []  # (link i, arrows, [(kind, index), …])
        for i, items, starts, vecs in ov.link_vectors(self.layout):
            colours = np.array([U_NEXT_RGB if kind == "u_next" else U_C_RGB for kind, _ in items])
            arrows = Arrows(s, f"{self._link_names[i]}/vectors", colours, visible=False, **arrow_size)
            arrows.set(starts, vecs)
            self._vector_groups.append((i, arrows, items))
        self._prismatic_u = np.flatnonzero(self._prismatic)  # joint i-1 (0-based) → ⁱ⁻¹u_i in the world
        self._vectors_world = None
        if self._prismatic_u.size:
            self._vectors_world = Arrows(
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
                np.zeros((n * ov.SEGMENTS_PER_JOINT, 2, 3)),
                PART_COLORS[part].rgb,
                thickness=self.layout.thickness * (TOTAL_WIDTH if part == "total" else 1.0),
                visible=False,
            )
        P = len(PART_ORDER)
        cone = trimesh.creation.cone(
            radius=self.layout.head_radius, height=self.layout.head_length, sections=16
        )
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
        self._trace = Trace(s, f"{root}/trace", self._link_names, self.robot, L)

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
            self.set_label_scale(overlays.get("label_scale", 1.0))

    def set_label_scale(self, scale: float) -> None:
        """Every label at ``scale`` × its normal size (the lab's presentation mode: 1, 1.5, 2)."""
        scale = float(scale)
        if scale == self.label_scale:
            return
        if self._label_bases is None:  # the sizes they were made with (label_scale 1 until now)
            self._label_bases = [label.font_screen_scale for label in self._labels]
        for label, base in zip(self._labels, self._label_bases, strict=True):
            label.font_screen_scale = base * scale
        self.label_scale = self._trace.label_scale = scale
        self._trace.rescale()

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
        axes = ov.joint_axes(self.layout, R, t)
        arcs = ov.torque_arcs(self.layout, axes, values, shown, self.scale_mode)
        rows = np.flatnonzero(arcs.visible)
        if rows.size:
            segs = ov.arc_segments(self.layout, axes, arcs, rows)
            for k, row in enumerate(rows):
                self._part_lines[PART_ORDER[row]].points = segs[k]
            self._heads.batched_positions = arcs.end.reshape(-1, 3)
            self._heads.batched_wxyzs = ov.quat_z_to(arcs.tangent.reshape(-1, 3))
        for k, part in enumerate(PART_ORDER):
            self._part_lines[part].visible = bool(arcs.visible[k])
        self._heads.batched_scales = arcs.head_scale.reshape(-1).astype(np.float32)
        self._arcs = (axes, arcs)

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
                        wxyz=quat_wxyz(T[:3, :3]),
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
            origins, _ = ov.origins_and_coms(self.layout, R, t)
            j = self._prismatic_u
            self._vectors_world.set(origins[j], origins[j + 1] - origins[j], send=visible)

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
            parts = ov.arc_rows(self.layout, *self._arcs)
            for part, rows in parts.items():
                for row in rows:
                    row["visible"] = bool(self._part_lines[part].visible)  # as sent to viser
            frames = []
            poses = link_poses(self._root, self._links)
            for i, fr in enumerate(self._frames):
                T = poses[i] @ node_pose(fr)
                frames.append(
                    {
                        "index": i,
                        "name": f"frame_{i}",
                        "matrix": T.tolist(),
                        "position": T[:3, 3].tolist(),
                        "wxyz": quat_wxyz(T[:3, :3]).tolist(),
                        "visible": bool(fr.visible),
                    }
                )
            vectors = drawn_vectors(self, poses)
            return {
                "robot": self.robot.id,
                "q": self._q.tolist(),
                "overlays": {
                    "parts": list(self._overlays["parts"]),
                    "frames": self._overlays["frames"],
                    "vectors": self._overlays["vectors"],
                    "see_through": self._see_through,
                    "label_scale": self.label_scale,
                },
                "scale": scale_rows(self._arcs[1]),
                "torque_ref": self.torque_ref,
                "force_ref": self.force_ref,
                "prismatic_ref_length": self.prismatic_ref_length,
                "parts": parts,
                "frames": frames,
                "vectors": vectors,
                # the robot's visual pieces as added to the scene (URDF meshes or the DH shapes)
                "meshes": [
                    {
                        "node": h.name,
                        "role": p.role,
                        "vertices": len(p.mesh.vertices),
                        "faces": len(p.mesh.faces),
                    }
                    for h, p in zip(self._meshes, robot_pieces(self.robot), strict=True)
                ],
                **self._trace.snapshot(),
            }

    # ----------------------------------------------------------------------------- view settings

    def set_scale_mode(self, mode: str) -> None:
        """``"part"`` (each part its own scale) or ``"common"`` (one scale); redraws the last state."""
        if mode not in SCALE_MODES:
            raise ValueError(f"unknown scale mode {mode!r}; expected one of {list(SCALE_MODES)}")
        with self._lock:
            self._check_alive()
            if mode == self.scale_mode:
                return
            self.scale_mode = mode
            arcs = self._arcs[1]
            values = {p: arcs.values[k] for k, p in enumerate(PART_ORDER) if arcs.have[k]}
        self.update(self._q, values, {**self._overlays, "label_scale": self.label_scale})

    def extent_points(self) -> np.ndarray:
        """World points (m) that bound the robot as drawn now: the corners of its visual pieces' boxes,
        the lecture frames' origins and the torque arcs shown (for framing the camera,
        :mod:`app.viewer.camera`)."""
        with self._lock:
            poses = link_poses(self._root, self._links)
            pts = [box @ poses[j][:3, :3].T + poses[j][:3, 3] for j, box in self._corners]
            pts.append(np.array([(poses[i] @ T)[:3, 3] for i, T in enumerate(self._frame_local)]))
            if self._arcs is not None:  # and the torque arcs drawn now, with their arrowheads
                axes, arcs = self._arcs
                rows = np.flatnonzero(arcs.visible)
                if rows.size:
                    pts.append(ov.arc_segments(self.layout, axes, arcs, rows).reshape(-1, 3))
                    pts.append(arcs.end[rows].reshape(-1, 3))
            return np.concatenate(pts)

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
            self._trace.show(name, origin, vector, colour, label)

    def clear_vectors(self) -> None:
        """Remove every arrow drawn with :meth:`show_vector`."""
        with self._lock:
            self._check_alive()
            self._trace.clear()

    def set_highlight(self, link: int | None, colour=HIGHLIGHT_RGB) -> None:
        """Tint link ``link`` (0 = base, 1 … n) with a translucent hull; ``None`` clears the highlight."""
        with self._lock:
            self._check_alive()
            self._trace.highlight(link, colour)

    # ------------------------------------------------------------------------------- misc

    def remove(self) -> None:
        """Remove every node this scene added (the whole ``root`` subtree)."""
        with self._lock:
            if self._removed:
                return
            self._removed = True
            self._root.remove()
