"""A camera that shows the whole robot with gravity pointing down the screen.

viser's world is +Z up; the lecture's two-link arm has y0 up (gravity −y0). So the "up" of the view is
−g/|g| of the robot, and planar robots are looked at square-on, along the normal of their plane.
"""

from __future__ import annotations

import time

import numpy as np

from app.dynamics.chain import Robot, frame_poses


def view_for(robot: Robot, seed: int = 0) -> dict[str, np.ndarray]:
    """{up, look_at, position} in the root frame (m) for a good first view of ``robot``."""
    g = np.asarray(robot.gravity, dtype=float)
    up = -g / np.linalg.norm(g) if np.linalg.norm(g) > 1e-9 else np.array([0.0, 0.0, 1.0])
    rng = np.random.default_rng(seed)
    pts = [frame_poses(robot, rng.uniform(robot.lower, robot.upper))[:, :3, 3] for _ in range(24)]
    pts = np.concatenate(pts + [frame_poses(robot, np.asarray(q))[:, :3, 3] for q in robot.poses.values()])
    centre = 0.5 * (pts.min(axis=0) + pts.max(axis=0))
    default_q = next(iter(robot.poses.values())) if robot.poses else np.zeros(robot.dof)
    here = frame_poses(robot, np.asarray(default_q))[:, :3, 3]
    reach = max(float(np.linalg.norm(pts - centre, axis=1).max()), 0.2)
    cov = np.cov((pts - pts.mean(axis=0)).T)
    w, V = np.linalg.eigh(cov)
    planar = w[0] < 1e-9 * max(w[-1], 1e-12)
    if planar:  # planar robot: look along the plane's normal
        normal = V[:, 0]
        if normal @ np.array([0.3, -1.0, 0.6]) < 0:
            normal = -normal
        direction = normal + 0.15 * up
    else:  # from the front (+x of the root frame) and a little to the right, slightly above
        front = np.array([1.0, 0.0, 0.0]) if abs(up[0]) < 0.9 else np.array([0.0, 0.0, 1.0])
        front = front - (front @ up) * up
        front /= np.linalg.norm(front)
        right = np.cross(up, front)
        direction = 1.6 * front - 1.1 * right + 0.7 * up
    direction /= np.linalg.norm(direction)
    look_at = 0.5 * (centre + here.mean(axis=0))
    # frame the robot as it stands, with room for the poses it can reach
    reach_here = max(float(np.linalg.norm(here - look_at, axis=1).max()), 0.2)
    distance = (1.6 if planar else 2.2) * (0.35 * reach + 0.65 * reach_here)
    return {"up": up, "look_at": look_at, "position": look_at + distance * direction}


def apply_view(client, robot: Robot, timeout: float = 3.0) -> bool:
    """Point a viser client's camera at the robot (waits until the client has reported its camera)."""
    view = view_for(robot)
    # (scene.set_up_direction would rotate the client's world and with it the camera coordinates)
    t0 = time.monotonic()
    while getattr(client.camera, "_state", None) is not None and client.camera._state.update_timestamp == 0.0:
        if time.monotonic() - t0 > timeout:
            return False
        time.sleep(0.02)
    client.camera.up_direction = tuple(view["up"])
    client.camera.position = tuple(view["position"])
    client.camera.look_at = tuple(view["look_at"])
    return True
