"""The 3D view's camera: presets (front, side, top, iso) that frame the robot as drawn, and explicit views.

viser's world is +Z up; the lecture's two-link arm has y0 up (gravity −y0). So the "up" of every view is
−g/|g| of the robot. "front" looks along the root frame's +x towards the robot (planar robots: square-on,
along the normal of their plane), "side" from its left (+y side), "top" from above, "iso" from the front
right and above. Planar robots open in "iso" too: their z-vectors (ω, ω̇, n, τ of lecture-2link) would
point straight at a square-on camera and show as dots.

Framing (:func:`fit`): the camera looks at the centre of the robot's drawn extent (the corners of its
visual pieces' boxes, :meth:`app.viewer.scene.RobotScene.extent_points`) from the preset's direction,
at the distance at which that extent fills :data:`FILL` of the pane's height or width, whichever binds,
for the pane's vertical field of view and aspect ratio as the viser client reports them.

A view is given as a preset name or explicitly as ``{"position", "look_at", "up"}`` (root frame, m).

>>> view = fit(np.array([[0.0, 0.0, 0.0], [0.0, 0.0, 1.0]]), np.array([1.0, 0.0, 0.0]),
...            np.array([0.0, 0.0, 1.0]), fov=math.radians(60), aspect=2.0, fill=1.0)
>>> np.round(view["look_at"], 6).tolist(), np.round(view["position"], 3).tolist()
([0.0, 0.0, 0.5], [0.866, 0.0, 0.5])
"""

from __future__ import annotations

import logging
import math
import time
from collections.abc import Mapping

import numpy as np

from app.dynamics.chain import Robot, frame_poses

log = logging.getLogger("robodyn.viewer")

PRESETS = ("iso", "front", "side", "top")
DEFAULT_PRESET = "iso"
#: the share of the pane (height or width, whichever binds) the robot's extent fills
FILL = 0.8
#: the vertical field of view the viewer is set to (rad): narrower than viser's 75°, so that a framed
#: robot is not distorted by a camera close up (near links looming large)
DEFAULT_FOV = math.radians(40.0)


_AXES: dict[int, tuple] = {}  # id(robot) → (robot, axes): robots are unhashable dataclasses


def _axes(robot: Robot) -> tuple[np.ndarray, np.ndarray, np.ndarray | None]:
    """(up, front, plane normal or None) of ``robot`` in its root frame (unit vectors)."""
    hit = _AXES.get(id(robot))
    if hit is not None and hit[0] is robot:
        return hit[1]
    if len(_AXES) > 64:
        _AXES.clear()
    axes = _compute_axes(robot)
    _AXES[id(robot)] = (robot, axes)
    return axes


def _compute_axes(robot: Robot) -> tuple[np.ndarray, np.ndarray, np.ndarray | None]:
    g = np.asarray(robot.gravity, dtype=float)
    up = -g / np.linalg.norm(g) if np.linalg.norm(g) > 1e-9 else np.array([0.0, 0.0, 1.0])
    rng = np.random.default_rng(0)
    pts = [frame_poses(robot, rng.uniform(robot.lower, robot.upper))[:, :3, 3] for _ in range(24)]
    pts = np.concatenate(pts + [frame_poses(robot, np.asarray(q))[:, :3, 3] for q in robot.poses.values()])
    w, V = np.linalg.eigh(np.cov((pts - pts.mean(axis=0)).T))
    normal = None
    if w[0] < 1e-9 * max(w[-1], 1e-12):  # planar robot: its plane's normal
        normal = V[:, 0]
        if normal @ np.array([0.3, -1.0, 0.6]) < 0:
            normal = -normal
        front = normal - (normal @ up) * up
        if np.linalg.norm(front) < 1e-6:  # a horizontal plane has no side to be seen from: as 3-D
            normal = None
    if normal is None:
        front = np.array([1.0, 0.0, 0.0]) if abs(up[0]) < 0.9 else np.array([0.0, 0.0, 1.0])
        front = front - (front @ up) * up
    return up, front / np.linalg.norm(front), normal


def is_planar(robot: Robot) -> bool:
    """Whether every joint origin of ``robot`` stays in one plane (the lecture's planar arms)."""
    return _axes(robot)[2] is not None


def preset_direction(robot: Robot, preset: str) -> tuple[np.ndarray, np.ndarray]:
    """(direction from the look-at point to the camera, camera up) of a preset, unit vectors."""
    if preset not in PRESETS:
        raise ValueError(f"unknown camera preset {preset!r}; expected one of {list(PRESETS)}")
    up, front, normal = _axes(robot)
    right = np.cross(up, front)  # seen from the front: the robot's left is on the viewer's right
    if preset == "front":
        d = front + 0.08 * up
    elif preset == "side":
        d = right + 0.08 * up
    elif preset == "top":
        d = up + 0.03 * front  # (exactly from above, the orbit controls lose their azimuth)
    elif normal is not None:  # iso of a planar robot: 50° round from its normal, 30° above its plane
        a, e = math.radians(50.0), math.radians(30.0)
        d = math.cos(e) * (math.cos(a) * front - math.sin(a) * right) + math.sin(e) * up
    else:
        d = 1.6 * front - 1.1 * right + 0.7 * up
    return d / np.linalg.norm(d), up


def fit(
    points: np.ndarray,
    direction: np.ndarray,
    up: np.ndarray,
    fov: float = DEFAULT_FOV,
    aspect: float = 16 / 9,
    fill: float = FILL,
) -> dict[str, np.ndarray]:
    """{position, look_at, up}: a camera looking along −``direction`` at ``points`` (N, 3, m) so that their
    perspective image is centred and spans ``fill`` of the image height or width (whichever binds);
    ``fov`` the vertical field of view (rad), ``aspect`` width/height."""
    d = np.asarray(direction, dtype=float) / np.linalg.norm(direction)
    f = -d
    r = np.cross(f, up)
    r /= np.linalg.norm(r)
    u = np.cross(r, f)
    P = np.asarray(points, dtype=float).reshape(-1, 3)
    X, Y, Z = P @ r, P @ u, P @ f
    ty = math.tan(0.5 * fov) * fill
    tx = math.tan(0.5 * fov) * max(aspect, 1e-3) * fill
    cx, cy, cz = 0.5 * (X.max() + X.min()), 0.5 * (Y.max() + Y.min()), 0.5 * (Z.max() + Z.min())

    def distance() -> float:  # the least distance at which every point is inside the frustum
        return max(
            float(np.max(np.abs(X - cx) / tx - (Z - cz))),
            float(np.max(np.abs(Y - cy) / ty - (Z - cz))),
            Z.max() - cz + 1e-3 + 0.05 * max(np.ptp(X), np.ptp(Y), 1e-3),
        )

    for _ in range(4):  # re-centre on the perspective image (near parts look larger)
        D = distance()
        x, y = (X - cx) / (D + Z - cz), (Y - cy) / (D + Z - cz)
        cx += 0.5 * (x.max() + x.min()) * D
        cy += 0.5 * (y.max() + y.min()) * D
    D = distance()
    look_at = cx * r + cy * u + cz * f
    return {"position": look_at + D * d, "look_at": look_at, "up": np.asarray(up, dtype=float)}


def view_for(
    robot: Robot,
    preset: str = DEFAULT_PRESET,
    points: np.ndarray | None = None,
    fov: float = DEFAULT_FOV,
    aspect: float = 16 / 9,
) -> dict[str, np.ndarray]:
    """{position, look_at, up} of ``preset`` framing ``points`` (default: the joint origins of the
    robot's first pose)."""
    if points is None:
        q = next(iter(robot.poses.values())) if robot.poses else np.zeros(robot.dof)
        points = frame_poses(robot, np.asarray(q))[:, :3, 3]
    d, up = preset_direction(robot, preset)
    return fit(points, d, up, fov, aspect)


def parse_view(spec) -> str | dict[str, np.ndarray]:
    """A preset name, or ``{"position", "look_at", "up"}`` as 3-vectors (m): checked (ValueError)."""
    if spec is None:
        return DEFAULT_PRESET
    if isinstance(spec, str):
        if spec == "fit":
            return DEFAULT_PRESET
        if spec not in PRESETS:
            raise ValueError(f"unknown camera preset {spec!r}; expected one of {list(PRESETS)} or 'fit'")
        return spec
    if not isinstance(spec, Mapping):
        raise ValueError("camera: expected a preset name or {position, look_at, up}")
    out = {}
    for key in ("position", "look_at", "up"):
        v = np.asarray(spec.get(key, (0.0, 0.0, 1.0) if key == "up" else None), dtype=float)
        if v.shape != (3,) or not np.all(np.isfinite(v)) or np.abs(v).max() > 1e3:
            raise ValueError(f"camera.{key}: expected 3 finite numbers (m, |x| ≤ 1000)")
        out[key] = v
    if np.linalg.norm(out["position"] - out["look_at"]) < 1e-6:
        raise ValueError("camera: position and look_at coincide")
    if np.linalg.norm(out["up"]) < 1e-9:
        raise ValueError("camera.up: a zero vector")
    out["up"] = out["up"] / np.linalg.norm(out["up"])
    return out


def wait_for_camera(client, timeout: float = 3.0) -> bool:
    """Wait until a viser client has reported its camera (fov, aspect); False on timeout."""
    t0 = time.monotonic()
    while getattr(client.camera, "_state", None) is not None and client.camera._state.update_timestamp == 0.0:
        if time.monotonic() - t0 > timeout:
            return False
        time.sleep(0.02)
    return True


def client_view(client) -> dict:
    """The camera a viser client reports: position, look_at, up (m), fov (rad), aspect."""
    cam = client.camera
    return {
        "position": [float(x) for x in cam.position],
        "look_at": [float(x) for x in cam.look_at],
        "up": [float(x) for x in cam.up_direction],
        "fov": float(cam.fov),
        "aspect": float(cam.aspect),
    }


def apply_view(
    client, robot: Robot, spec=None, points: np.ndarray | None = None, timeout: float = 3.0
) -> bool:
    """Point a viser client's camera: a preset framing ``points`` (or the robot's first pose) for the
    pane's fov and aspect, or an explicit view. Waits until the client has reported its camera."""
    view = parse_view(spec)
    ok = wait_for_camera(client, timeout)
    if isinstance(view, str):
        aspect = float(client.camera.aspect) if ok else 16 / 9
        view = view_for(robot, view, points, DEFAULT_FOV, aspect)
    # (scene.set_up_direction would rotate the client's world and with it the camera coordinates)
    with client.atomic():
        client.camera.fov = DEFAULT_FOV
        client.camera.up_direction = tuple(view["up"])
        client.camera.position = tuple(view["position"])
        client.camera.look_at = tuple(view["look_at"])
    client.flush()
    return ok
