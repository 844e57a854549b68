"""Reading a :class:`~app.viewer.scene.RobotScene` back from what its viser handles hold (the poses and
arrows that were sent), for the scene snapshot that tests and ``GET /api/sessions/{sid}/scene`` use.

World frame, lengths in m, quaternions (w, x, y, z) as viser has them.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin


def quat_wxyz(R: np.ndarray) -> np.ndarray:
    x, y, z, w = pin.Quaternion(np.asarray(R, dtype=float)).coeffs()
    return np.array([w, x, y, z])


def rotation_from_wxyz(q: np.ndarray) -> np.ndarray:
    w, x, y, z = (float(v) for v in q)
    return pin.Quaternion(w, x, y, z).normalized().toRotationMatrix()


def node_pose(handle) -> np.ndarray:
    """4×4 pose of a scene node in its parent node, as held by the viser handle (what was sent)."""
    T = np.eye(4)
    T[:3, :3] = rotation_from_wxyz(handle.wxyz)
    T[:3, 3] = handle.position
    return T


def link_poses(root, links) -> list[np.ndarray]:
    """World poses of the joint nodes j0 … jn, composed from what the viser handles hold."""
    poses, T = [], node_pose(root)
    for node in links:  # nested like the chain
        T = T @ node_pose(node)
        poses.append(T)
    return poses


def drawn_vectors(scene, link_poses: list[np.ndarray]) -> dict:
    """The drawn ⁱu_{i+1} and ⁱu_Ci in the world frame, read back from the arrows' node geometry."""
    out: dict = {"visible": scene._vectors_visible, "u_next": [], "u_c": []}
    for i, arrows, items in scene._vector_groups:
        T = link_poses[i]
        for k, (kind, index) in enumerate(items):
            origin = T[:3, :3] @ arrows.starts[k] + T[:3, 3]
            vector = T[:3, :3] @ arrows.vectors[k]
            out[kind].append({"index": index, "origin": origin.tolist(), "vector": vector.tolist()})
    if scene._vectors_world is not None:
        for k, j in enumerate(scene._prismatic_u):
            out["u_next"].append(
                {
                    "index": int(j),
                    "origin": scene._vectors_world.starts[k].tolist(),
                    "vector": scene._vectors_world.vectors[k].tolist(),
                }
            )
    out["u_next"].sort(key=lambda row: row["index"])
    return out
