"""The notebook view: the robot in meshcat (pinocchio's MeshcatVisualizer) with the lab's overlays.

The torque-part arcs and their heads, the lecture frames {0} … {n} and the trace vectors are drawn from
the shared pure geometry of :mod:`.overlays` (and the stepper's :func:`.stepper_view.draw_step`): this
module only turns those arrays into meshcat objects. World frame = the robot's root frame, m.

Two back ends, the same drawing code:

* live: :func:`start_server` runs meshcat's server bound to 127.0.0.1 only (:mod:`.meshcat_server`;
  meshcat's own binds every interface); the view renders inline in a Jupyter cell (an iframe) and
  moves when :meth:`MeshcatView.update` is called, e.g. from ipywidgets sliders (:meth:`sliders`);
* offline: a :class:`Recorder` keeps the scene as meshcat's server would and writes meshcat's static
  HTML (the viewer's JavaScript inlined, no server, no internet) — with an animation for a
  Newton–Euler walk or a simulation run (:func:`export_html`; play/scrub in the "Animations" panel).

Node paths: ``pinocchio/visuals/<geometry>`` (pinocchio's), ``robodyn/arcs``, ``robodyn/heads/<part>/<i>``,
``robodyn/frames/<i>``, ``robodyn/vectors/<name>``.
"""

from __future__ import annotations

import atexit
import base64
import os
import subprocess
import sys
import threading
from collections.abc import Iterable, Sequence

import meshcat
import meshcat.geometry as mg
import numpy as np
import pinocchio as pin
import umsgpack
from meshcat.servers.tree import SceneTree, find_node, walk
from meshcat.servers.zmqserver import VIEWER_ROOT
from pinocchio.visualize import MeshcatVisualizer

from app.dynamics.chain import Robot, frame_poses
from app.notation import DEFAULT_PARTS, PART_ORDER, PARTS, QUANTITIES

from . import overlays as ov
from .colors import to_rgb

ROOT = "robodyn"
FRAME_COLOURS = ((0.85, 0.1, 0.1), (0.1, 0.7, 0.1), (0.1, 0.2, 0.9))  # x, y, z of a frame triad


# ------------------------------------------------------------------------------------- the server


class Server:
    """meshcat's server process (:mod:`.meshcat_server`): ``zmq_url``, ``web_url`` (both 127.0.0.1)."""

    def __init__(self, proc: subprocess.Popen, zmq_url: str, web_url: str):
        self.proc, self.zmq_url, self.web_url = proc, zmq_url, web_url

    def stop(self) -> None:
        if self.proc.poll() is None:
            self.proc.kill()
            self.proc.wait(timeout=10)


_SERVER: Server | None = None
_SERVER_LOCK = threading.Lock()


def start_server(*, shared: bool = True, timeout: float = 30.0) -> Server:
    """Start (or, ``shared``, reuse) meshcat's server on 127.0.0.1; it ends with this Python process."""
    global _SERVER
    with _SERVER_LOCK:
        if shared and _SERVER is not None and _SERVER.proc.poll() is None:
            return _SERVER
        env = dict(os.environ, PYTHONPATH=os.pathsep.join(p for p in sys.path if p))
        proc = subprocess.Popen(
            [sys.executable, "-u", "-m", "app.viewer.meshcat_server", "--parent", str(os.getpid())],
            stdout=subprocess.PIPE,
            stderr=subprocess.DEVNULL,
            env=env,
            start_new_session=True,
        )
        urls: dict[str, str] = {}
        timer = threading.Timer(timeout, proc.kill)
        timer.start()
        try:
            while len(urls) < 2:
                line = proc.stdout.readline().decode("utf-8").strip()
                if not line and proc.poll() is not None:
                    raise RuntimeError("meshcat's server did not start")
                key, _, value = line.partition("=")
                if key in ("zmq_url", "web_url"):
                    urls[key] = value
        finally:
            timer.cancel()
        server = Server(proc, urls["zmq_url"], urls["web_url"])
        atexit.register(server.stop)
        if shared:
            _SERVER = server
        return server


# ---------------------------------------------------------------------------- the offline back end


class Recorder:
    """A meshcat "window" without a server: keeps the scene tree exactly as meshcat's server does
    (set_object, set_transform, set_property, set_animation, delete) and writes it as one HTML file."""

    web_url = None

    def __init__(self):
        self.tree = SceneTree()

    def send(self, command) -> None:
        data = command.lower()
        packed = umsgpack.packb(data)
        kind = data["type"]
        path = [p for p in data.get("path", "").split("/") if p]
        if kind == "delete":
            if path:
                parent = find_node(self.tree, path[:-1])
                if path[-1] in parent:
                    del parent[path[-1]]
            else:
                self.tree = SceneTree()
            return
        node = find_node(self.tree, path)
        if kind == "set_object":
            node.object, node.properties = packed, []
        elif kind == "set_transform":
            node.transform = packed
        elif kind == "set_property":
            node.properties.append(packed)
        elif kind == "set_animation":
            node.animation = packed

    def static_html(self, title: str = "RoboDyn Lab", *, open_controls: bool = False) -> str:
        """meshcat's static HTML (as its server's ``get_scene``): viewer JS inlined, scene commands;
        ``open_controls`` opens meshcat's panel (its "Animations" folder has play and the scrubber)."""
        commands = []
        for node in walk(self.tree):
            for blob in (node.object, *node.properties, node.transform, node.animation):
                if blob is not None:
                    b64 = base64.b64encode(blob).decode("ascii")
                    commands.append(f'viewer.handle_command_bytearray(new Uint8Array(_b64("{b64}")));')
        with open(os.path.join(VIEWER_ROOT, "main.min.js"), encoding="utf-8") as fh:
            js = fh.read().replace("</script>", "<\\/script>")
        if open_controls:
            commands.append("viewer.gui.open();")
        return _HTML.format(title=_escape(title), js=js, commands="\n".join(commands))


def _escape(text: str) -> str:
    return text.replace("&", "&amp;").replace("<", "&lt;").replace(">", "&gt;")


_HTML = """<!DOCTYPE html>
<html>
<head><meta charset="utf-8"><title>{title}</title>
<style>body {{ margin: 0; }} #meshcat-pane {{ width: 100vw; height: 100vh; overflow: hidden; }}</style>
</head>
<body>
<div id="meshcat-pane"></div>
<script>{js}</script>
<script>
function _b64(s) {{ const b = atob(s); const a = new Uint8Array(b.length);
  for (let i = 0; i < b.length; i++) a[i] = b.charCodeAt(i); return a; }}
var viewer = new MeshCat.Viewer(document.getElementById("meshcat-pane"));
{commands}
</script>
</body>
</html>
"""


# -------------------------------------------------------------------------------------- geometry


def visual_geometry(robot: Robot) -> pin.GeometryModel:
    """pinocchio's visual GeometryModel: the URDF's own, or (DH robots) the viewer's shapes
    (:func:`.geometry.robot_pieces`) as triangle meshes on pinocchio's joints."""
    if robot.visual_model is not None:
        return robot.visual_model
    import coal

    from .geometry import robot_pieces

    gm = pin.GeometryModel()
    for k, piece in enumerate(robot_pieces(robot)):
        mesh = piece.mesh
        bvh = coal.BVHModelOBBRSS()
        bvh.beginModel(len(mesh.faces), len(mesh.vertices))
        bvh.addVertices(np.asarray(mesh.vertices, dtype=float))
        bvh.addTriangles(np.asarray(mesh.faces, dtype=np.int64))
        bvh.endModel()
        obj = pin.GeometryObject(f"{k:02d}_{piece.name}", piece.joint, pin.SE3(piece.placement), bvh)
        rgba = np.asarray(mesh.visual.main_color, dtype=float) / 255.0
        obj.meshColor = rgba
        gm.addGeometryObject(obj)
    return gm


def _rot_y_to(d: np.ndarray) -> np.ndarray:
    """A rotation (3×3) that turns e_y (three.js cylinders' axis) onto the unit vector ``d``."""
    y = np.array([0.0, 1.0, 0.0])
    v, c = np.cross(y, d), float(y @ d)
    if c < -1.0 + 1e-9:
        return np.diag([1.0, -1.0, -1.0])
    K = np.array([[0, -v[2], v[1]], [v[2], 0, -v[0]], [-v[1], v[0], 0]])
    return np.eye(3) + K + K @ K / (1.0 + c)


def _pose(R: np.ndarray, p: np.ndarray, scale: float = 1.0) -> np.ndarray:
    T = np.eye(4)
    T[:3, :3], T[:3, 3] = scale * R, p
    return T


def _hex(rgb) -> int:
    r, g, b = (round(255 * c) for c in to_rgb(rgb))
    return (r << 16) | (g << 8) | b


class _Frame:
    """One animation frame, looking like a meshcat Visualizer to pinocchio's ``display`` and to the
    drawing code: transforms become position/quaternion tracks (their scale a ``scale`` track)."""

    def __init__(self, frame):
        self._f = frame

    def __getitem__(self, path):
        return _Frame(self._f[path])

    def set_transform(self, T):
        T = np.asarray(T, dtype=float)
        s = np.linalg.norm(T[:3, :3], axis=0)
        R = T.copy()
        R[:3, :3] = T[:3, :3] / np.where(s > 1e-12, s, 1.0)
        if np.all(s < 1e-12):
            R[:3, :3] = np.eye(3)
        self._f.set_transform(R)
        self._f.set_property("scale", "vector3", s.tolist())

    def set_property(self, key, value):
        self._f.set_property(key, "boolean" if isinstance(value, bool) else "number", value)


# ---------------------------------------------------------------------------------------- the view


class MeshcatView:
    """A robot in a meshcat viewer with the lab's overlays; ``viewer`` a meshcat Visualizer (live) or
    None (a :class:`Recorder`, offline). ``parts``: the torque parts drawn (notation keys)."""

    def __init__(self, robot: Robot, viewer=None, *, parts: Iterable[str] = DEFAULT_PARTS, frames=True):
        self.robot = robot
        self.recorder = None
        if viewer is None:
            self.recorder = Recorder()
            viewer = meshcat.Visualizer(window=self.recorder)
        self.vis = viewer
        self.layout = ov.OverlayLayout.from_robot(robot)
        self.size = self.layout.size
        self.parts = [p for p in PART_ORDER if p in set(parts)]
        self.show_frames = frames
        visual = visual_geometry(robot)
        self.viz = MeshcatVisualizer(robot.pin_model, visual, visual)
        self.viz.initViewer(viewer=viewer)
        self.viz.loadViewerModel(rootNodeName="pinocchio")
        self.state = None
        self.vectors: dict[str, tuple] = {}
        self._build()

    # -- objects that never change -------------------------------------------------------------
    def _build(self) -> None:
        L, lay = self.size, self.layout
        # "up" on the screen is against gravity (the lecture's planar arms have y₀ up): turn the root
        g = np.asarray(self.robot.gravity, dtype=float)
        if np.linalg.norm(g) > 1e-9:
            up = -g / np.linalg.norm(g)
            self.vis.set_transform(_pose(_rot_y_to(np.array([0.0, 0.0, 1.0])) @ _rot_y_to(up).T, np.zeros(3)))
        # the camera in meshcat's y-up "rotated" frame: world (x, y, z) → (x, z, −y)
        self.vis["/Cameras/default/rotated/<object>"].set_property("position", [1.4 * L, 1.0 * L, 1.8 * L])
        for part in self.parts:
            mat = mg.MeshLambertMaterial(color=_hex(PARTS[part].colour))
            cone = mg.Cylinder(lay.head_length, radiusTop=0.0, radiusBottom=lay.head_radius)
            for i in range(self.robot.dof):
                self.vis[f"{ROOT}/heads/{part}/{i + 1}"].set_object(cone, mat)
        if self.show_frames:
            for i in range(self.robot.dof + 1):
                self.vis[f"{ROOT}/frames/{i}"].set_object(mg.triad(0.08 * L))

    # -- one state ------------------------------------------------------------------------------
    def _kinematics(self, q) -> tuple[np.ndarray, np.ndarray]:
        model, data = self.viz.model, self.viz.data
        pin.forwardKinematics(model, data, np.asarray(q, dtype=float))
        R = np.array([data.oMi[i].rotation for i in range(model.njoints)])
        t = np.array([data.oMi[i].translation for i in range(model.njoints)])
        return R, t

    def _arcs_object(self, segments: np.ndarray, rows: Sequence[int]):
        """All drawn arcs as one LineSegments with vertex colours (the parts' colours)."""
        pts = segments.reshape(-1, 3)
        per_part = segments.shape[1] * 2
        colours = np.repeat([to_rgb(PARTS[PART_ORDER[r]].colour) for r in rows], per_part, axis=0)
        geom = mg.PointsGeometry(pts.T.astype(np.float32), colours.T.astype(np.float32))
        return mg.LineSegments(geom, mg.LineBasicMaterial(vertexColors=True, linewidth=3))

    def draw(self, vis, q, values: dict[str, np.ndarray], arcs_path: str = "arcs") -> None:
        """Place the robot, the arcs of ``values`` ({part: n torques}), their heads and the frames at
        ``q`` on ``vis`` (the live viewer or an animation frame)."""
        R, t = self._kinematics(q)
        self.viz.viewer = vis
        try:
            self.viz.display(np.asarray(q, dtype=float))
        finally:
            self.viz.viewer = self.vis
        axes = ov.joint_axes(self.layout, R, t)
        arcs = ov.torque_arcs(self.layout, axes, values, shown=self.parts)
        rows = np.array([PART_ORDER.index(p) for p in self.parts if p in values], dtype=int)
        if arcs_path and rows.size:
            segs = ov.arc_segments(self.layout, axes, arcs, rows)
            self.vis[f"{ROOT}/{arcs_path}"].set_object(self._arcs_object(segs, rows))
        h = self.layout.head_length
        for part in self.parts:
            k = PART_ORDER.index(part)
            for i in range(self.robot.dof):
                d = arcs.tangent[k, i]
                s = float(arcs.head_scale[k, i])
                T = _pose(_rot_y_to(d), arcs.end[k, i] + 0.5 * s * h * d, s)
                vis[f"{ROOT}/heads/{part}/{i + 1}"].set_transform(T)
        if self.show_frames:
            for i, T in enumerate(frame_poses(self.robot, np.asarray(q, dtype=float))):
                vis[f"{ROOT}/frames/{i}"].set_transform(T)

    def update(self, state=None, **given):
        """Move to ``state`` (a :class:`app.scripting.State`, a mapping, or fields ``q=…``) and redraw
        the torque parts there; returns self (so that a cell ending in it shows the view)."""
        from app.scripting.core import as_state, dynamics

        self.state = as_state(self.robot, state if state is not None else self.state, **given)
        d = dynamics(self.robot, self.state)
        values = {"total": d.tau, **{p: getattr(d, p) for p in PART_ORDER if p != "total"}}
        self.draw(self.vis, self.state.q, values)
        return self

    # -- trace vectors (the protocol of :func:`.stepper_view.draw_step`) -------------------------
    def show_vector(self, name: str, origin, vector, colour="#9467bd", label: str | None = None):
        """An arrow ``name`` from ``origin`` along ``vector`` (world, m)."""
        o = np.asarray(origin, dtype=float).reshape(3)
        v = np.asarray(vector, dtype=float).reshape(3)
        key = "".join(c if c.isalnum() or c in "-_" else "_" for c in name) or "vector"
        node = self.vis[f"{ROOT}/vectors/{key}"]
        length = float(np.linalg.norm(v))
        node.delete()
        self.vectors[name] = (o, v, colour, label)
        if length < 1e-9:
            return
        d = v / length
        L = self.size
        head = min(0.045 * L, length)
        mat = mg.MeshLambertMaterial(color=_hex(colour))
        shaft = max(length - head, 1e-6)
        node["shaft"].set_object(mg.Cylinder(shaft, radius=0.007 * L), mat)
        node["shaft"].set_transform(_pose(_rot_y_to(d), o + 0.5 * shaft * d))
        node["head"].set_object(mg.Cylinder(head, radiusTop=0.0, radiusBottom=0.016 * L), mat)
        node["head"].set_transform(_pose(_rot_y_to(d), o + (shaft + 0.5 * head) * d))

    def step(self, k: int) -> dict:
        """Draw step ``k`` of the Newton–Euler walk at the current state as the lab's stepper does
        (:func:`.stepper_view.draw_step`: this equation's vector bold, the pass's earlier ones faint);
        returns what was drawn ({name: quantity, index, current})."""
        from app.dynamics.newton_euler import newton_euler
        from app.explain.equations import explain

        from .stepper_view import draw_step

        s = self.state
        tr = newton_euler(self.robot, s.q, s.qd, s.qdd, gravity=s.gravity, f_N=s.f_N, n_N=s.n_N)
        eqs = explain(self.robot, tr, s.q, s.qd, s.qdd, gravity=s.gravity, f_N=s.f_N, n_N=s.n_N)
        if not 0 <= k < len(eqs):
            raise IndexError(f"step {k} does not exist; the walk has steps 0 … {len(eqs) - 1}")
        return draw_step(self, self.robot, eqs, k)

    def clear_vectors(self) -> None:
        self.vis[f"{ROOT}/vectors"].delete()
        self.vectors.clear()

    def set_highlight(self, link) -> None:
        """The stepper tints the link being computed; meshcat's view leaves the meshes as they are."""

    def trace_vectors(self, arrays: dict, q, *, prefix: str, colour=None, quantities=None, ref=None):
        """Draw trace vectors (``arrays`` {key: (n, 3)} in frame {i}: forward quantities of link i in
        row i-1, ``f``/``n`` of i = 0 … n-1 in row i) at the frame origins (ω, ω̇, v̇, f, n) or centres
        of mass (v̇_C, f_C, n_C) in the world; lengths 0.3·size for the largest |vector| of each
        quantity in ``ref`` (default: ``arrays``)."""
        T = frame_poses(self.robot, np.asarray(q, dtype=float))
        ref = arrays if ref is None else ref
        n = self.robot.dof
        for qty in quantities or ("omega", "omegad", "vd", "vd_c", "f_c", "n_c"):
            vals = np.asarray(arrays.get(qty, []), dtype=float)
            if vals.shape != (n, 3):
                continue
            big = float(np.linalg.norm(np.asarray(ref[qty], dtype=float), axis=1).max())
            scale = 0.3 * self.size / big if big > 1e-12 else 0.0
            for row in range(n):
                i = row if qty in ("f", "n") else row + 1
                Ti = T[i]
                at_com = qty in ("vd_c", "f_c", "n_c")
                anchor = Ti[:3, :3] @ self.robot.links[i - 1].u_c + Ti[:3, 3] if at_com else Ti[:3, 3]
                c = colour or QUANTITIES[qty].colour
                self.show_vector(f"{prefix}-{qty}-{i}", anchor, Ti[:3, :3] @ vals[row] * scale, colour=c)

    # -- Jupyter ----------------------------------------------------------------------------------
    def html(self, height: int = 420) -> str:
        """An HTML snippet for a notebook cell: the live viewer's page, or the static scene."""
        if self.recorder is None:
            url = self.vis.url()
            src = f'src="{url}"'
        else:
            doc = self.recorder.static_html().replace("&", "&amp;").replace('"', "&quot;")
            src = f'srcdoc="{doc}"'
        return (
            f'<div style="height:{height}px;width:100%;resize:both;overflow:hidden">'
            f'<iframe {src} style="width:100%;height:100%;border:none"></iframe></div>'
        )

    def _repr_html_(self) -> str:
        return self.html()

    def sliders(self):
        """ipywidgets sliders for q (within the joint limits) that move this view (needs ipywidgets)."""
        import ipywidgets as w

        q0 = self.state.q if self.state is not None else np.zeros(self.robot.dof)
        boxes = []
        for i, j in enumerate(self.robot.joints):
            lo, hi = max(j.lower, -np.pi), min(j.upper, np.pi)
            boxes.append(
                w.FloatSlider(value=float(q0[i]), min=lo, max=hi, step=0.01, description=f"q{i + 1}")
            )

        def moved(_change):
            self.update(q=[b.value for b in boxes])

        for b in boxes:
            b.observe(moved, names="value")
        return w.VBox(boxes)


def show(robot: Robot, state=None, *, live: bool = True, parts=DEFAULT_PARTS, frames=True, **given):
    """The robot at ``state`` in meshcat: ``live`` with meshcat's server on 127.0.0.1 (the cell shows
    the live viewer; :meth:`MeshcatView.update` moves it), else an offline static scene."""
    viewer = meshcat.Visualizer(zmq_url=start_server().zmq_url) if live else None
    view = MeshcatView(robot, viewer, parts=parts, frames=frames)
    return view.update(state, **given)
