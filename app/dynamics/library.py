"""The built-in robot library: one folder per robot in ``robots/`` with a ``robot.toml`` and a README.

A ``robot.toml`` is either a DH table (see :mod:`.dh`) or, with ``source = "urdf"``, a pointer to a
URDF: ``urdf = "package://example-robot-data/robots/..."`` (resolved in the example-robot-data
package) or a path relative to the robot's folder, plus ``lock_joints``, ``tip`` (the chain's tip link
of a tree, see :mod:`.urdf_tree`) and ``[poses]``.

Names for the lab's languages are metadata: ``[names]`` (``de``, ``en``: the robot) and
``[pose_names]`` (``pose = { de = "…", en = "…" }``); ``name`` stays the English one.
"""

from __future__ import annotations

import tomllib
from functools import lru_cache
from pathlib import Path

import numpy as np

from .chain import ModelError, Robot
from .dh import robot_from_dh
from .urdf import example_robot_data_share, robot_from_urdf

ROBOTS_DIR = Path(__file__).resolve().parents[2] / "robots"


def robot_ids(robots_dir: Path = ROBOTS_DIR) -> list[str]:
    """Ids of the built-in robots, in the library's order (``order`` in robot.toml, then name)."""
    entries = []
    for toml_path in robots_dir.glob("*/robot.toml"):
        with toml_path.open("rb") as fh:
            data = tomllib.load(fh)
        entries.append((int(data.get("order", 100)), toml_path.parent.name))
    return [rid for _, rid in sorted(entries)]


def load_robot_file(toml_path: Path, *, motor: bool = False) -> Robot:
    """Load one robot definition file."""
    with toml_path.open("rb") as fh:
        data = tomllib.load(fh)
    rid = data.get("id", toml_path.parent.name)
    if data.get("source", "dh") == "urdf":
        ref = data["urdf"]
        share = example_robot_data_share()
        if ref.startswith("package://example-robot-data/"):
            path = share / ref[len("package://") :]
        else:
            path = (toml_path.parent / ref).resolve()
        robot = robot_from_urdf(
            rid,
            path=path,
            name=data.get("name"),
            lock_joints=data.get("lock_joints"),
            tip=data.get("tip"),
            poses=data.get("poses"),
            package_dirs=[str(share), str(toml_path.parent)],
            description=data.get("description"),
        )
        if "gravity" in data:
            robot.gravity = np.asarray(data["gravity"], dtype=float)
            robot.pin_model.gravity.linear = robot.gravity
    else:
        robot = robot_from_dh(data, robot_id=rid, motor=motor)
    robot.meta.update({k: data[k] for k in ("references", "licence", "order") if k in data})
    robot.meta.update(_names(data, robot))
    return robot


def _names(data: dict, robot: Robot) -> dict:
    """``names`` ({lang: text}) and ``pose_names`` ({pose: {lang: text}}) from a robot.toml, checked."""
    out: dict = {}
    names = data.get("names")
    if names is not None:
        if not isinstance(names, dict) or not all(isinstance(v, str) for v in names.values()):
            raise ModelError(f"robot '{robot.id}': [names] must map a language (de, en) to a text")
        out["names"] = dict(names)
    pose_names = data.get("pose_names")
    if pose_names is not None:
        unknown = sorted(set(pose_names) - set(robot.poses))
        if unknown:
            raise ModelError(f"robot '{robot.id}': [pose_names] names poses that do not exist: {unknown}")
        out["pose_names"] = {k: dict(v) for k, v in pose_names.items()}
    return out


@lru_cache(maxsize=64)
def builtin_robot(robot_id: str, motor: bool = False) -> Robot:
    """A built-in robot by id (cached; robots are never mutated after loading)."""
    path = ROBOTS_DIR / robot_id / "robot.toml"
    if "/" in robot_id or robot_id.startswith(".") or not path.is_file():
        raise KeyError(robot_id)
    try:
        return load_robot_file(path, motor=motor)
    except ModelError:
        raise
    except (OSError, tomllib.TOMLDecodeError, KeyError) as exc:
        raise ModelError(f"robot '{robot_id}': {exc}") from exc
