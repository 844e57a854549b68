"""Which robots exist: the built-in library, the catalog of example-robot-data arms (``erd-…``, loaded on
first use) and the robots users added (``user-…``, a content-derived id; kept in :mod:`.store`).

A user robot is built from its stored definition on first use after a start and then held in memory
(least recently used evicted beyond ``max_user_robots``; the database keeps every one)."""

from __future__ import annotations

import threading
from collections import OrderedDict

import numpy as np

from app.dynamics import catalog, package
from app.dynamics.chain import ModelError, Robot
from app.dynamics.dh import robot_from_dh
from app.dynamics.library import builtin_robot, robot_ids
from app.dynamics.urdf import example_robot_data_share, robot_from_urdf
from app.viewer import geometry

from .store import RobotStore


class UnknownRobot(KeyError):
    def __init__(self, robot_id: str):
        super().__init__(robot_id)
        self.robot_id = robot_id

    def __str__(self) -> str:
        return f"unknown robot '{self.robot_id}'"


class RobotRegistry:
    """Built-in robots by id, catalog robots ``erd-…``, user robots ``user-…`` (see the module doc)."""

    def __init__(self, max_user_robots: int = 200, store: RobotStore | None = None):
        self._user: OrderedDict[str, Robot] = OrderedDict()
        self._lock = threading.Lock()
        self._building: dict[str, threading.Lock] = {}
        self._max = max_user_robots
        self._builtin_ids = robot_ids()
        self.store = store if store is not None else RobotStore(None)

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
            building = self._building.setdefault(robot_id, threading.Lock())
        with building:  # one build per id, however many requests ask at once
            with self._lock:
                robot = self._user.get(robot_id)
            if robot is not None:
                return robot
            if robot_id in catalog.BY_ID:
                proxies = self.store.dir / "packages" / robot_id
                return self._keep(catalog.catalog_robot(robot_id, str(proxies)))
            definition = self.store.get(robot_id) if robot_id.startswith("user-") else None
            if definition is None:
                with self._lock:
                    self._building.pop(robot_id, None)
                raise UnknownRobot(robot_id)
            try:
                return self._keep(self._build(robot_id, definition))
            except FileNotFoundError as exc:
                raise ModelError(f"robot '{robot_id}' cannot be loaded: {exc}") from None

    def definition(self, robot_id: str) -> dict:
        """The stored definition of a user robot (what ``/download`` sends)."""
        definition = self.store.get(robot_id) if robot_id.startswith("user-") else None
        if definition is None:
            raise UnknownRobot(robot_id)
        return definition

    def add(
        self,
        *,
        urdf: str | None = None,
        dh: dict | None = None,
        tip: str | None = None,
        locked: dict[str, float] | None = None,
    ) -> Robot:
        """Build a user robot from URDF text (the chain root → ``tip``, ``locked`` joints held at the
        given values) or a DH table; raises ModelError with a message. The same definition gives the
        same robot (and id)."""
        if (urdf is None) == (dh is None):
            raise ModelError("send exactly one of 'urdf' (URDF text) or 'dh' (a DH table)")
        if urdf is not None:
            pkg = package.Package(
                "robot.urdf", urdf, {}, tip, {k: float(v) for k, v in (locked or {}).items()}
            )
            return self.add_definition(package.urdf_definition(pkg))
        if tip is not None or locked:
            raise ModelError("'tip' and 'locked' apply to a URDF only")
        return self.add_definition({"kind": "dh", "dh": dh})

    def add_package(
        self,
        files: dict[str, bytes],
        *,
        urdf_path: str | None = None,
        tip: str | None = None,
        locked: dict[str, float] | None = None,
    ) -> Robot:
        """A user robot from an upload's files (checked by :mod:`app.dynamics.package`)."""
        pkg = package.collect(files, urdf_path=urdf_path, tip=tip, locked=locked)
        definition = package.urdf_definition(pkg)
        rid = package.definition_id(definition)
        if self.store.get(rid) is not None:
            return self.get(rid)
        new = self.store.put_files(pkg.files)
        try:
            return self.add_definition(definition)
        except ModelError:
            self.store.forget(rid, new)  # a refused robot leaves nothing in the data folder
            raise

    def add_definition(self, definition: dict) -> Robot:
        rid = package.definition_id(definition)
        try:
            return self.get(rid)
        except UnknownRobot:
            pass
        robot = self._build(rid, definition)
        self.store.put(rid, definition, robot.name)
        return self._keep(robot)

    def _build(self, rid: str, definition: dict) -> Robot:
        if definition["kind"] == "dh":
            robot = robot_from_dh(dict(definition["dh"]), robot_id=rid)
        else:
            share = str(example_robot_data_share())
            tree = str(self.store.tree(rid, definition["files"]))
            xml, warnings, proxies = package.prepared_urdf(
                definition, tree, [share], count_triangles=geometry.triangle_count
            )
            dirs = [tree, share]
            robot = robot_from_urdf(
                rid, xml=xml, package_dirs=dirs, tip=definition["tip"], lock_joints=definition["locked"]
            )
            package.restore_mesh_paths(robot.visual_model, proxies)
            robot.meta["warnings"] = warnings + list(robot.meta.get("warnings", []))
            robot.meta["tips"] = package.tip_candidates(definition["urdf"])
        robot.meta["user"] = True
        return robot

    def _keep(self, robot: Robot) -> Robot:
        with self._lock:
            self._user[robot.id] = robot
            self._user.move_to_end(robot.id)
            self._building.pop(robot.id, None)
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
        if len(robot.meta.get("tips", ())) > 1:
            out["chain"]["tips"] = list(robot.meta["tips"])
    for j, joint in zip(out["joints"], robot.joints, strict=True):
        j["velocity"] = joint.velocity
        j["effort"] = joint.effort
    out.update(link_parameters(robot))
    return out


def link_parameters(robot: Robot) -> dict:
    """What a student needs to redo an example by hand: the DH rows (standard DH, as in the lecture:
    a_i and d_i in m, α_i and the θ offset in rad; DH robots only) and per link i its mass (kg), ⁱu_Ci
    (m, frame {i}) and ᶜⁱI (kg·m², about C_i, axes of frame {i})."""
    out: dict = {
        "links": [
            {
                "name": lk.name,
                "mass": float(lk.mass),
                "u_c": np.asarray(lk.u_c, dtype=float).tolist(),
                "inertia": np.asarray(lk.I_c, dtype=float).tolist(),
            }
            for lk in robot.links
        ]
    }
    if robot.source == "dh" and robot.dh:
        out["dh"] = [
            {
                "joint": row["joint"],
                "a": float(row["a"]),
                "alpha": float(row["alpha"]),
                "d": float(row["d"]),
                "theta": float(row["theta"]),
            }
            for row in robot.dh
        ]
    return out
