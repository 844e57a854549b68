"""URDF import of what real description packages contain: every joint model pinocchio builds, mimic
joints, trees as a chosen chain, continuous joints, massless links, meshes that do not resolve, and a
sweep over every URDF that example-robot-data ships. pinocchio on the full model is the oracle (1e-9)."""

from __future__ import annotations

import glob
import re
import time
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest
from fastapi.testclient import TestClient

from app.api import create_app
from app.api.settings import Settings
from app.dynamics.chain import ModelError
from app.dynamics.decomposition import mass_matrix
from app.dynamics.newton_euler import newton_euler
from app.dynamics.urdf import example_robot_data_share, robot_from_urdf
from tests.urdf_oracle import oracle_gap

FIXTURES = Path(__file__).parent / "fixtures" / "urdf"
SHARE = example_robot_data_share()
ERD_FILES = sorted(glob.glob(str(SHARE / "example-robot-data" / "robots" / "**" / "*.urdf"), recursive=True))


def load(name: str, **kw):
    xml = (FIXTURES / f"{name}.urdf").read_text()
    return xml, robot_from_urdf(name, xml=xml, package_dirs=[str(SHARE)], **kw)


@pytest.mark.parametrize(
    ("name", "kinds"),
    [
        ("rx_ry_rz", ["JointModelRX", "JointModelRY", "JointModelRZ"]),
        ("revolute_unaligned", ["JointModelRevoluteUnaligned"] * 3),
        (
            "continuous_rub",
            ["JointModelRUBX", "JointModelRUBY", "JointModelRUBZ", "JointModelRevoluteUnboundedUnaligned"],
        ),
        ("px_py_pz", ["JointModelPX", "JointModelPY", "JointModelPZ"]),
        (
            "prismatic_unaligned",
            ["JointModelRY", "JointModelPrismaticUnaligned", "JointModelPrismaticUnaligned"],
        ),
    ],
)
def test_each_joint_model_matches_pinocchio(name, kinds):
    xml, robot = load(name)
    full = pin.buildModelFromXML(xml)
    assert [full.joints[i].shortname() for i in range(1, full.njoints)] == kinds  # the oracle's own models
    assert robot.dof == len(kinds)
    for j in robot.joints:
        assert np.linalg.norm(j.axis) == pytest.approx(1.0, abs=1e-15)
    assert oracle_gap(robot, xml, states=4) < 1e-9


def test_axes_are_the_urdf_axes():
    _, robot = load("revolute_unaligned")
    axes = [j.axis for j in robot.joints]
    assert (
        np.allclose(axes[0], [0, 0, -1])
        and np.allclose(axes[1], [0.6, 0.8, 0])
        and np.allclose(axes[2], [0, 0, 1])
    )
    _, robot = load("prismatic_unaligned")
    assert [j.type for j in robot.joints] == ["revolute", "prismatic", "prismatic"]
    assert np.allclose(robot.joints[1].axis, [0, 0, -1])


def test_continuous_joints_get_one_full_turn():
    _, robot = load("continuous_rub")
    assert np.allclose(robot.lower, -np.pi) and np.allclose(robot.upper, np.pi)
    assert any("continuous joint 'j1'" in n for n in robot.meta["notes"])


def test_mimic_joint_is_locked_and_a_fixed_mimic_ignored():
    xml, robot = load("gripper_mimic")
    assert [j.name for j in robot.joints] == ["j1", "j2"]  # default tip: the tool-named 'hand'
    assert robot.meta["tip"] == "hand"
    assert robot.meta["locked"] == {"finger1_joint": 0.0, "finger2_joint": pytest.approx(0.01)}
    assert any("mimics 'finger1_joint'" in n for n in robot.meta["notes"])
    assert oracle_gap(robot, xml, states=3) < 1e-9
    # the finger's mass is carried: dropping the fingers changes gravity torque of joint 2
    xml2, robot2 = load("gripper_mimic", tip="finger1", lock_joints={"finger1_joint": 0.03})
    assert [j.name for j in robot2.joints] == [
        "j1",
        "j2",
    ]  # the chain to finger1 has the mimic's master locked
    assert robot2.meta["locked"]["finger2_joint"] == pytest.approx(0.04)  # 1·0.03 + 0.01
    assert oracle_gap(robot2, xml2, states=3) < 1e-9


def test_tip_picks_the_chain_and_locked_values_are_used():
    xml, robot = load("gripper_mimic", tip="finger1")
    assert [j.name for j in robot.joints] == ["j1", "j2", "finger1_joint"]
    assert oracle_gap(robot, xml, states=3) < 1e-9
    with pytest.raises(ModelError, match="tip link 'nope' is not a <link>"):
        load("gripper_mimic", tip="nope")
    with pytest.raises(ModelError, match=r"joint .finger1_joint.: the locked value 0\.5 is outside"):
        load("gripper_mimic", lock_joints={"finger1_joint": 0.5})


def test_a_massless_link_between_two_moving_joints_is_accepted():
    xml, robot = load("massless_wrist")
    assert robot.dof == 3 and robot.links[1].mass == 0.0
    assert oracle_gap(robot, xml, states=3) < 1e-9


def test_a_joint_that_moves_no_mass_is_refused_naming_it():
    xml = (FIXTURES / "massless_wrist.urdf").read_text()
    start = xml.index('<link name="l3">')
    xml = xml[:start] + '<link name="l3"/>' + xml[xml.index("</link>", start) + len("</link>") :]
    with pytest.raises(ModelError, match=r"joint 'j2' \(joint 2\) moves no mass"):
        robot_from_urdf("t", xml=xml, with_visuals=False, tip="l3")


# --- the sweep ------------------------------------------------------------------------------------


def test_every_example_robot_data_urdf_loads_or_is_refused_clearly(monkeypatch):
    """Every shipped URDF through POST /api/robots: a 201 or a 422 with a clear message, never a 5xx,
    never a hang; at least 60 load, and each loaded robot equals pinocchio's full model (locked joints at
    their values) to 1e-9 at seeded random states. pinocchio's reading of the mesh files is switched off
    here to keep the sweep short (a minute of the two cores otherwise); mesh references are still
    resolved and checked, and the API test below loads a robot with its meshes."""
    from app.api import registry as registry_module

    def without_meshes(*args, **kw):
        return robot_from_urdf(*args, **kw, with_visuals=False)

    monkeypatch.setattr(registry_module, "robot_from_urdf", without_meshes)
    assert len(ERD_FILES) >= 60
    client = TestClient(create_app(Settings(viewer=False)), raise_server_exceptions=False)
    registry = client.app.state.registry
    loaded, refused = [], {}
    for k, path in enumerate(ERD_FILES):
        xml = Path(path).read_text()
        t0 = time.perf_counter()
        r = client.post("/api/robots", json={"urdf": xml})
        assert time.perf_counter() - t0 < 10.0, path
        assert r.status_code in (201, 422), (path, r.status_code, r.text)
        if r.status_code == 422:
            refused[path] = r.json()["detail"]
            continue
        robot = registry.get(r.json()["id"])
        if "file://" not in xml:  # their package:// meshes all resolve inside example-robot-data
            assert not [w for w in robot.meta["warnings"] if "mesh" in w], path
        gap = oracle_gap(robot, xml, states=2, seed=k)
        assert gap < 1e-9, (path, gap)
        loaded.append(path)
    for path, msg in refused.items():
        assert isinstance(msg, str) and 20 < len(msg) < 400, (path, msg)
        assert not re.search(
            r"/(usr|home|work|tmp|opt|root|project)/|site-packages|\.cpp|line \d+ in", msg
        ), msg
    assert len(loaded) >= 60, refused
    print(f"\n{len(loaded)} of {len(ERD_FILES)} load; refused: {refused}")


def test_the_api_loads_a_tree_with_meshes_and_says_what_it_chose():
    client = TestClient(create_app(Settings(viewer=False)), raise_server_exceptions=False)
    xml = (SHARE / "example-robot-data/robots/panda_description/urdf/panda.urdf").read_text()
    r = client.post("/api/robots", json={"urdf": xml})
    assert r.status_code == 201, r.text
    body = r.json()
    assert body["dof"] == 7 and body["chain"]["tip"] == "panda_hand_tcp"
    assert set(body["chain"]["locked"]) == {"panda_finger_joint1", "panda_finger_joint2"}
    assert body["warnings"] == []
    r = client.post(
        "/api/robots", json={"urdf": xml, "tip": "panda_leftfinger", "locked": {"panda_joint7": 0.5}}
    )
    assert r.status_code == 201, r.text
    assert [j["name"] for j in r.json()["joints"]][-1] == "panda_finger_joint1"
    assert r.json()["dof"] == 7  # joint 7 locked, finger 1 added
    r = client.post("/api/robots", json={"urdf": xml, "tip": "no_such_link"})
    assert r.status_code == 422 and "no_such_link" in r.text


def test_unresolved_meshes_load_without_that_geometry_and_never_escape():
    xml = (FIXTURES / "rx_ry_rz.urdf").read_text()
    vis = '<visual><geometry><mesh filename="{}"/></geometry></visual>'
    refs = [
        "package://my_robot/meshes/a.stl",
        "package://../../../etc/passwd",
        "file:///etc/passwd",
        "/etc/passwd",
        "meshes/b.stl",
        "package:///example-robot-data/robots/ur_description/meshes/ur5/visual/base.dae",
    ]
    xml = xml.replace('<link name="l1">', '<link name="l1">' + "".join(vis.format(r) for r in refs))
    robot = robot_from_urdf("t", xml=xml, package_dirs=[str(SHARE)])
    assert robot.visual_model.ngeoms == 1  # only the three-slash package:// that resolves inside
    path = Path(robot.visual_model.geometryObjects[0].meshPath)
    assert path.is_relative_to(SHARE.resolve())
    assert len(robot.meta["warnings"]) == 1 and "5 mesh(es)" in robot.meta["warnings"][0]


BAD = [
    ('<robot><link name="a"/></robot>', "<robot> element has no name"),
    ('<robot name="r"><link name="a"/><link name="b"/></robot>', "2 root links (a, b)"),
    ('<robot name="r"><link/></robot>', "<link> number 1 has no name"),
    (
        '<robot name="r"><link name="a"/><link name="b"/><joint name="j" type="revolute"><parent link="a"/>'
        '<child link="c"/><limit lower="0" upper="1" effort="1" velocity="1"/></joint></robot>',
        "child link 'c' is not a <link>",
    ),
    (
        '<robot name="r"><link name="a"/><link name="b"/><joint name="j" type="revolute"><parent link="a"/>'
        '<child link="b"/><limit lower="1" upper="0" effort="1" velocity="1"/></joint></robot>',
        "joint 'j': lower limit 1 is above upper limit 0",
    ),
    (
        '<robot name="r"><link name="a"/><link name="b"/><joint name="j" type="fixed"><parent link="a"/>'
        '<child link="b"/></joint></robot>',
        "no movable joint",
    ),
]


@pytest.mark.parametrize(("xml", "message"), BAD)
def test_parse_errors_say_what_is_missing(xml, message):
    with pytest.raises(ModelError) as err:
        robot_from_urdf("t", xml=xml, with_visuals=False)
    assert message in str(err.value)


def test_limit_without_lower_upper_does_not_freeze_the_joint():
    xml = (FIXTURES / "rx_ry_rz.urdf").read_text().replace('lower="-2" upper="2.5" ', "", 1)
    robot = robot_from_urdf("t", xml=xml, with_visuals=False)
    assert robot.joints[0].lower == pytest.approx(-np.pi) and robot.joints[0].upper == pytest.approx(np.pi)


def test_noise_on_a_link_inertia_passes_and_a_negative_moment_on_a_moving_link_is_refused():
    xml = (FIXTURES / "rx_ry_rz.urdf").read_text()
    noisy = xml.replace(
        'ixx="0.02" iyy="0.03" izz="0.04" ixy="0.001" ixz="0.002" iyz="0.003"',
        'ixx="1e-20" iyy="-1e-20" izz="0" ixy="0" ixz="0" iyz="0"',
        1,
    )
    robot_from_urdf("t", xml=noisy, with_visuals=False)
    bad = xml.replace('ixx="0.02" iyy="0.03"', 'ixx="-0.02" iyy="0.03"', 2)
    with pytest.raises(ModelError, match="link 'l1': inertia tensor is not positive semi-definite"):
        robot_from_urdf("t", xml=bad, with_visuals=False)
    # the same nonsense on a link fixed to the world does not matter
    fixed = xml.replace(
        '<link name="base"/>',
        '<link name="base"><inertial><mass value="1e-6"/>'
        '<inertia ixx="-1" iyy="0" izz="3" ixy="0" ixz="0" iyz="0"/></inertial></link>',
    )
    robot_from_urdf("t", xml=fixed, with_visuals=False)


def test_a_massless_tip_is_refused_naming_its_joint():
    xml = (FIXTURES / "rx_ry_rz.urdf").read_text()
    start = xml.index('<link name="l3">')
    xml = xml[:start] + '<link name="l3"/>' + xml[xml.index("</link>", start) + len("</link>") :]
    with pytest.raises(ModelError, match=r"joint 'j3' \(joint 3\) moves no mass.*'l3'"):
        robot_from_urdf("t", xml=xml, with_visuals=False, tip="l3")
    robot = robot_from_urdf("t", xml=xml, with_visuals=False)  # by default the chain stops before it
    assert robot.meta["tip"] == "l2" and robot.dof == 2


@pytest.mark.parametrize("finger", [0.0, 0.03])
def test_mimic_matches_pinocchios_own_mimic_joint(finger):
    """pinocchio 4 builds the mimic finger as a JointModelMimic that follows its master: with the master
    held at the locked value, the chain's τ and M equal the app's (which locks the mimic joint at
    multiplier · master + offset)."""
    xml, robot = load("gripper_mimic", lock_joints={"finger1_joint": finger})
    model = pin.buildModelFromXML(xml, mimic=True)
    assert model.joints[model.getJointId("finger2_joint")].shortname() == "JointModelMimic"
    assert robot.meta["locked"]["finger2_joint"] == pytest.approx(finger + 0.01)
    data = model.createData()
    rng = np.random.default_rng(3)
    for _ in range(3):
        q, qd, qdd = rng.uniform(-2, 2, 2), rng.standard_normal(2), rng.standard_normal(2)
        tau_pin = pin.rnea(model, data, np.r_[q, finger], np.r_[qd, 0.0], np.r_[qdd, 0.0])[:2]
        M_pin = pin.crba(model, data, np.r_[q, finger])
        M_pin = (np.triu(M_pin) + np.triu(M_pin, 1).T)[:2, :2]
        assert np.abs(newton_euler(robot, q, qd, qdd).tau - tau_pin).max() < 1e-9
        assert np.abs(mass_matrix(robot, q) - M_pin).max() < 1e-9


def test_a_floating_base_is_fixed_at_the_root_saying_so():
    xml = (FIXTURES / "rx_ry_rz.urdf").read_text()
    xml = xml.replace(
        '<link name="base"/>',
        '<link name="world"/><link name="base"/><joint name="float" type="floating"><parent link="world"/>'
        '<child link="base"/><origin xyz="0 0 1"/></joint>',
    )
    robot = robot_from_urdf("t", xml=xml, with_visuals=False)
    assert robot.dof == 3 and robot.meta["root"] == "world"
    assert any("floating joint 'float' is held fixed" in n for n in robot.meta["notes"])
    full = pin.buildModelFromXML(xml)  # pinocchio: a free-flyer at its neutral (identity) pose
    assert full.joints[1].shortname() == "JointModelFreeFlyer"
    assert oracle_gap(robot, xml, states=3) < 1e-9


def test_bad_tip_and_locked_values_over_http():
    client = TestClient(create_app(Settings(viewer=False)), raise_server_exceptions=False)
    xml = (FIXTURES / "gripper_mimic.urdf").read_text()
    for body, text in [
        ({"urdf": xml, "locked": {"finger1_joint": "a"}}, "locked"),
        ({"urdf": xml, "locked": {"nope": 0.0}}, "joint 'nope' to lock is not a joint"),
        ({"urdf": xml, "locked": {"hand_joint": 0.0}}, "is a fixed joint"),
        ({"dh": {"links": []}, "tip": "x"}, "apply to a URDF only"),
    ]:
        r = client.post("/api/robots", json=body)
        assert r.status_code == 422 and text in r.text, r.text
    r = client.post("/api/robots", json={"urdf": xml, "tip": "finger1"})
    assert r.status_code == 201 and r.json()["dof"] == 3 and r.json()["chain"]["root"] == "base"


@pytest.mark.parametrize(
    ("old", "new", "message"),
    [
        (
            '<origin xyz="0.1 0.0 0.3"',
            '<origin xyz="nan 0 0.3"',
            "joint 'j1' <origin xyz>: expected 3 finite",
        ),
        ('<origin xyz="0.1 0.0 0.3"', '<origin xyz="1e200 0 0.3"', "joint 'j1' <origin xyz> is further"),
        ('<origin xyz="0.05 0.02 0.1"', '<origin xyz="0.05 0.02"', "link 'l1' <inertial> <origin xyz>"),
        ('<mass value="2.0"/>', '<mass value="1e300"/>', "link 'l1': mass or inertia above"),
    ],
)
def test_bad_numbers_are_refused_naming_where(old, new, message):
    xml = (FIXTURES / "rx_ry_rz.urdf").read_text().replace(old, new, 1)
    with pytest.raises(ModelError) as err:
        robot_from_urdf("t", xml=xml, with_visuals=False)
    assert message in str(err.value)


@pytest.mark.parametrize(
    ("old", "new", "message"),
    [
        ('effort="50"', 'effort="-1"', "joint 'j1': <limit effort> must not be negative"),
        ('lower="-2"', 'lower=""', "joint 'j1' <limit lower>: expected 1 finite"),
        ('rpy="0.3 -0.2 0.1"', 'rpy=""', "joint 'j1' <origin rpy>: expected 3 finite"),
        ("</joint>", '<dynamics damping="1 2"/></joint>', "joint 'j1' <dynamics damping>"),
    ],
)
def test_what_urdfdom_would_refuse_generically_is_named(old, new, message):
    xml = (FIXTURES / "rx_ry_rz.urdf").read_text().replace(old, new, 1)
    with pytest.raises(ModelError) as err:
        robot_from_urdf("t", xml=xml, with_visuals=False)
    assert message in str(err.value)


def test_a_broken_visual_or_fixed_joint_detail_does_not_refuse_the_robot():
    xml = (FIXTURES / "gripper_mimic.urdf").read_text()
    xml = xml.replace(
        '<link name="l1">',
        '<link name="l1"><visual><geometry><box size="1 2"/></geometry></visual>'
        '<visual><geometry><sphere radius="0.1"/></geometry><material name="m"><color rgba="x"/>'
        "</material></visual>",
    )
    xml = xml.replace(
        '<mimic joint="j1"/>', '<mimic joint="j1"/><limit velocity="nan"/><dynamics damping="x"/>'
    )
    robot = robot_from_urdf("t", xml=xml)
    assert robot.visual_model.ngeoms == 1  # the sphere; the box with two sizes is dropped
    assert "link 'l1': <box size>: expected 3 finite numbers" in robot.meta["warnings"][0]


def test_a_cycle_of_joints_is_refused_not_a_hang():
    xml = (
        '<robot name="r"><link name="a"/><link name="b"/><link name="c"/>'
        + "".join(
            f'<joint name="{n}" type="revolute"><parent link="{p}"/><child link="{c}"/>'
            '<limit lower="0" upper="1" effort="1" velocity="1"/></joint>'
            for n, p, c in (("j1", "b", "c"), ("j2", "c", "b"))
        )
        + "</robot>"
    )
    t0 = time.perf_counter()
    with pytest.raises(ModelError, match="the joints form a cycle"):
        robot_from_urdf("t", xml=xml, with_visuals=False)
    assert time.perf_counter() - t0 < 1.0
