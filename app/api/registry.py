"""Which robots exist: the built-in library plus robots that users added (kept in memory)."""

from __future__ import annotations

import secrets
import threading
from collections import OrderedDict

import numpy as np

from app.dynamics.chain import ModelError, Robot
from app.dynamics.dh import robot_from_dh
from app.dynamics.library import builtin_robot, robot_ids
from app.dynamics.urdf import example_robot_data_share, robot_from_urdf


class UnknownRobot(KeyError):
    def __init__(self, robot_id: str):
        super().__init__(robot_id)
        self.robot_id = robot_id

    def __str__(self) -> str:
        return f"unknown robot '{self.robot_id}'"


class RobotRegistry:
    """Built-in robots by id, user robots by an unguessable id ``user-…`` (least recently used evicted)."""

    def __init__(self, max_user_robots: int = 200):
        self._user: OrderedDict[str, Robot] = OrderedDict()
        self._lock = threading.Lock()
        self._max = max_user_robots
        self._builtin_ids = robot_ids()

    @property
    def builtin_ids(self) -> list[str]:
        return list(self._builtin_ids)

    def get(self, robot_id: str) -> Robot:
        if robot_id in self._builtin_ids:
            return builtin_robot(robot_id)
        with self._lock:
            robot = self._user.get(robot_id)
            if robot is not None:
                self._user.move_to_end(robot_id)
                return robot
        raise UnknownRobot(robot_id)

    def add(
        self,
        *,
        urdf: str | None = None,
        dh: dict | None = None,
        tip: str | None = None,
        locked: dict[str, float] | None = None,
    ) -> Robot:
        """Build a user robot from URDF text (the chain root → ``tip``, ``locked`` joints held at the
        given values) or a DH table; raises ModelError with a message."""
        if (urdf is None) == (dh is None):
            raise ModelError("send exactly one of 'urdf' (URDF text) or 'dh' (a DH table)")
        rid = "user-" + secrets.token_hex(6)
        if urdf is not None:
            robot = robot_from_urdf(
                rid, xml=urdf, package_dirs=[str(example_robot_data_share())], tip=tip, lock_joints=locked
            )
        elif tip is not None or locked:
            raise ModelError("'tip' and 'locked' apply to a URDF only")
        else:
            robot = robot_from_dh(dict(dh), robot_id=rid)
        robot.meta["user"] = True
        with self._lock:
            self._user[rid] = robot
            while len(self._user) > self._max:
                self._user.popitem(last=False)
        return robot


#: labels of the poses the loaders add themselves (dh.py, urdf.py), for robots whose file names none
_GENERIC_POSES = {"zero": {"de": "Null", "en": "zero"}, "middle": {"de": "Mitte", "en": "middle"}}


def robot_summary(robot: Robot) -> dict:
    """``GET /api/robots``: id, name, dof, joints, and ``names`` ({de, en}; both ``name`` if the robot's
    file gives none)."""
    out = robot.summary()
    names = robot.meta.get("names") or {}
    out["names"] = {lang: names.get(lang, robot.name) for lang in ("de", "en")}
    return out


def pose_names(robot: Robot) -> dict[str, dict[str, str]]:
    """Each pose's label {de, en}: the robot file's ``[pose_names]``, else a generic label or the key."""
    given = robot.meta.get("pose_names") or {}
    out = {}
    for key in robot.poses:
        label = given.get(key) or _GENERIC_POSES.get(key) or {}
        out[key] = {lang: label.get(lang, label.get("en", key)) for lang in ("de", "en")}
    return out


def robot_detail(robot: Robot) -> dict:
    """``GET /api/robots/{id}``: the summary plus named poses (``pose_names``: their labels {de, en}),
    default gravity and friction."""
    out = robot_summary(robot)
    out.update(
        {
            "poses": {k: np.asarray(v).tolist() for k, v in robot.poses.items()},
            "pose_names": pose_names(robot),
            "gravity": robot.gravity.tolist(),
            "friction": robot.friction.tolist(),
            "description": robot.description,
            "frames": "dh" if robot.source == "dh" else "urdf-joint-axis",
            "notes": list(robot.meta.get("notes", [])),
            "warnings": list(robot.meta.get("warnings", [])),
        }
    )
    if robot.source == "urdf" and "tip" in robot.meta:
        out["chain"] = {"root": robot.meta["root"], "tip": robot.meta["tip"], "locked": robot.meta["locked"]}
    for j, joint in zip(out["joints"], robot.joints, strict=True):
        j["velocity"] = joint.velocity
        j["effort"] = joint.effort
    return out
