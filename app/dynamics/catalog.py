"""More robots: the arms that ``example-robot-data`` ships, loaded on first use by the id ``erd-<key>``.

Unlike the built-in library (``robots/``, with READMEs, poses and reference values) these are the
stock URDF files as a user would upload them; the chain's tip is the default (:mod:`.urdf_tree`)
unless given here. ``dof`` is what the chain has (a test holds it to the loaded robot).
"""

from __future__ import annotations

from dataclasses import dataclass

from .chain import Robot
from .package import prepared_urdf, restore_mesh_paths
from .urdf import example_robot_data_share, robot_from_urdf

PREFIX = "erd-"


@dataclass(frozen=True)
class Entry:
    key: str
    name: str
    urdf: str  # below example-robot-data/robots/
    dof: int
    tip: str | None = None
    maker: str = ""

    @property
    def id(self) -> str:
        return PREFIX + self.key


CATALOG: tuple[Entry, ...] = (
    Entry("ur3", "UR3", "ur_description/urdf/ur3_robot.urdf", 6, maker="Universal Robots"),
    Entry("ur10", "UR10", "ur_description/urdf/ur10_robot.urdf", 6, maker="Universal Robots"),
    Entry("xarm7", "xArm 7", "xarm_description/urdf/xarm7.urdf", 7, maker="UFACTORY"),
    Entry("z1", "Z1", "z1_description/urdf/z1.urdf", 6, tip="link06", maker="Unitree"),
    Entry("so100", "SO-100", "so_arm_description/urdf/so100.urdf", 5, maker="The Robot Studio"),
    Entry("so101", "SO-101", "so_arm_description/urdf/so101.urdf", 5, maker="The Robot Studio"),
    Entry("kinova", "Kinova Jaco 2 (6 DOF)", "kinova_description/robots/kinova.urdf", 6, maker="Kinova"),
    Entry(
        "baxter-left", "Baxter, left arm", "baxter_description/urdf/baxter.urdf", 7, "left_gripper", "Rethink"
    ),
    Entry("twodofs", "Two-DOF arm (ASR)", "asr_twodof_description/urdf/TwoDofs.urdf", 2),
    Entry("finger-edu", "TriFinger finger (edu)", "finger_edu_description/robots/finger_edu.urdf", 3),
    Entry("double-pendulum", "Double pendulum", "double_pendulum_description/urdf/double_pendulum.urdf", 2),
)
BY_ID = {e.id: e for e in CATALOG}


def catalog_list() -> list[dict]:
    """``GET /api/robots/catalog``: id, name, maker, dof and source file of each entry."""
    return [
        {
            "id": e.id,
            "name": e.name,
            "maker": e.maker,
            "dof": e.dof,
            "file": f"example-robot-data/robots/{e.urdf}",
        }
        for e in CATALOG
    ]


def catalog_robot(robot_id: str, proxy_dir: str | None = None) -> Robot:
    """Load a catalog robot (raises KeyError for an id that is not in the catalog). With ``proxy_dir``
    pinocchio reads one-triangle proxies instead of the meshes (:func:`.package.prepared_urdf`; the app
    draws the real ones), so loading holds the GIL for milliseconds instead of a second."""
    e = BY_ID[robot_id]
    share = example_robot_data_share()
    path = share / "example-robot-data" / "robots" / e.urdf
    xml, proxies = None, {}
    if proxy_dir is not None:
        definition = {"urdf": path.read_text(encoding="utf-8"), "urdf_path": path.name, "files": {}}
        xml, _, proxies = prepared_urdf(definition, proxy_dir, [str(share)])
    robot = robot_from_urdf(
        e.id,
        xml=xml,
        path=None if xml is not None else path,
        name=e.name,
        tip=e.tip,
        package_dirs=[str(share), *([proxy_dir] if proxy_dir else [])],
        description={"en": f"{e.maker} {e.name}: example-robot-data's {e.urdf.rsplit('/', 1)[-1]}".strip()},
    )
    restore_mesh_paths(robot.visual_model, proxies)
    robot.meta["catalog"] = True
    return robot
