"""Loading rejects bad models with a message naming the link; the core stays pure."""

from __future__ import annotations

import ast
import sys
from pathlib import Path

import numpy as np
import pytest

from app.dynamics.chain import ModelError
from app.dynamics.dh import robot_from_dh
from app.dynamics.urdf import example_robot_data_share, robot_from_urdf

GOOD_ROW = {
    "joint": "revolute",
    "a": 1.0,
    "mass": 1.0,
    "com": [-0.5, 0, 0],
    "inertia": [[0.1, 0, 0], [0, 0.1, 0], [0, 0, 0.1]],
}


def dh(*rows):
    return {"links": [dict(GOOD_ROW, **r) for r in rows]}


@pytest.mark.parametrize(
    ("row", "message"),
    [
        ({"mass": -1.0}, "mass must not be negative"),
        ({"mass": 0.0}, "mass is missing or zero"),
        ({"mass": float("nan")}, "mass is not finite"),
        ({"mass": "heavy"}, "mass must be a number"),
        ({"inertia": [[1, 0.5, 0], [0, 1, 0], [0, 0, 1]]}, "not symmetric"),
        ({"inertia": [[-1, 0, 0], [0, 1, 0], [0, 0, 1]]}, "not positive semi-definite"),
        ({"inertia": [[1, 0, 0], [0, 1, 0], [0, 0, 5]]}, "triangle inequality"),
        ({"inertia": [[1, 0], [0, 1]]}, "must be 3×3"),
        ({"inertia": [[float("nan"), 0, 0], [0, 1, 0], [0, 0, 1]]}, "NaN"),
        ({"joint": "spherical"}, "unsupported joint type"),
        ({"a": float("inf")}, "'a' is not finite"),
        ({"lower": 1.0, "upper": -1.0}, "lower < upper"),
        ({"com": [1, 2]}, "'com' must be 3 finite numbers"),
        ({"friction": -0.1}, "friction must be ≥ 0"),
        ({"colour": "red"}, "unknown keys"),
    ],
)
def test_bad_dh_rows_are_rejected_naming_the_link(row, message):
    table = dh({}, dict(row, name="upper_arm"))
    with pytest.raises(ModelError) as err:
        robot_from_dh(table)
    assert message in str(err.value)
    if "unsupported" not in message and "unknown" not in message:
        assert "upper_arm" in str(err.value)


def test_massless_by_design_is_allowed():
    robot = robot_from_dh(
        dh({"mass": 0.0, "massless": True, "inertia": [[0, 0, 0], [0, 0.35, 0], [0, 0, 0]]}, {})
    )
    assert robot.links[0].mass == 0.0


def test_empty_and_oversized_tables():
    with pytest.raises(ModelError, match="no 'links'"):
        robot_from_dh({"links": []})
    with pytest.raises(ModelError, match="at most"):
        robot_from_dh({"links": [GOOD_ROW] * 100})


# --- URDF -----------------------------------------------------------------------------------------

LINK = """<link name="{name}"><inertial><origin xyz="0 0 0.1"/><mass value="{mass}"/>
<inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial>{visual}</link>"""
JOINT = """<joint name="j{i}" type="{type}"><parent link="l{p}"/><child link="l{i}"/>
<origin xyz="0 0 0.3"/><axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="10" velocity="3"/></joint>"""


def urdf(n=2, mass="1.0", jtype="revolute", visual="", head=""):
    links = [
        LINK.format(name=f"l{i}", mass=mass if i else "1.0", visual=visual if i else "") for i in range(n + 1)
    ]
    joints = [JOINT.format(i=i, p=i - 1, type=jtype) for i in range(1, n + 1)]
    return f'{head}<robot name="test">{"".join(links)}{"".join(joints)}</robot>'


def test_a_clean_urdf_loads():
    robot = robot_from_urdf("t", xml=urdf(3), with_visuals=False)
    assert robot.dof == 3
    assert np.allclose(robot.joints[0].axis, [0, 1, 0])


@pytest.mark.parametrize(
    ("xml", "message"),
    [
        (urdf(2, mass="-2"), "'l1': mass must not be negative"),
        (urdf(2, mass="nan"), "'l1' <mass>: expected 1 finite number"),
        (urdf(2).replace('ixx="0.01"', 'ixx="-5"', 2), "'l1': inertia tensor is not positive semi-definite"),
        (urdf(2, jtype="floating"), "no movable joint"),
        (urdf(2, jtype="ball"), "type 'ball' is not supported"),
        ("<robot name='x'><link name='a'></robot>", "not well-formed"),
        ("<html/>", "root element must be <robot>"),
        ("", "empty"),
        (urdf(250), "at most 200"),
    ],
)
def test_bad_urdf_is_rejected_with_a_message(xml, message):
    with pytest.raises(ModelError) as err:
        robot_from_urdf("t", xml=xml)
    assert message in str(err.value)


def test_urdf_without_inertial_names_the_link():
    xml = urdf(2)
    start = xml.index('<link name="l2">')
    end = xml.index("</link>", start)
    xml = xml[:start] + '<link name="l2">' + xml[end:]
    with pytest.raises(ModelError, match=r"joint 'j2' \(joint 2\) moves no mass.*'l2'"):
        robot_from_urdf("t", xml=xml, tip="l2")


def test_a_triangle_inequality_violation_is_a_warning_and_continuous_joints_load():
    robot = robot_from_urdf("t", xml=urdf(2).replace('ixx="0.01"', 'ixx="5"', 2), with_visuals=False)
    assert any(
        "link 'l1': principal moments violate the triangle inequality" in w for w in robot.meta["warnings"]
    )
    robot = robot_from_urdf("t", xml=urdf(2, jtype="continuous"), with_visuals=False)
    assert robot.dof == 2 and np.allclose(robot.upper, np.pi)


@pytest.mark.parametrize("ref", ["/etc/passwd", "package://../../../etc/passwd", "file:///etc/passwd"])
def test_meshes_outside_the_robot_folders_are_never_read(ref):
    vis = f'<visual><geometry><mesh filename="{ref}"/></geometry></visual>'
    robot = robot_from_urdf("t", xml=urdf(2, visual=vis))
    assert robot.visual_model.ngeoms == 0
    assert "do not resolve inside the app's robot folders" in robot.meta["warnings"][0]


BILLION_LAUGHS = """<?xml version="1.0"?><!DOCTYPE lolz [<!ENTITY lol "lol">
<!ENTITY lol2 "&lol;&lol;&lol;&lol;&lol;&lol;&lol;&lol;&lol;&lol;">
<!ENTITY lol3 "&lol2;&lol2;&lol2;&lol2;&lol2;&lol2;&lol2;&lol2;&lol2;&lol2;">]>
<robot name="&lol3;"><link name="a"/></robot>"""
EXTERNAL = """<?xml version="1.0"?><!DOCTYPE r [<!ENTITY x SYSTEM "file:///etc/passwd">]>
<robot name="&x;"><link name="a"/></robot>"""


@pytest.mark.parametrize("xml", [BILLION_LAUGHS, EXTERNAL])
def test_hostile_xml_is_refused(xml):
    with pytest.raises(ModelError, match="forbidden XML features"):
        robot_from_urdf("t", xml=xml)


def test_meshes_of_example_robot_data_resolve():
    share = example_robot_data_share()
    vis = (
        '<visual><geometry><mesh filename="package://example-robot-data/robots/ur_description/'
        'meshes/ur5/visual/base.dae"/></geometry></visual>'
    )
    robot = robot_from_urdf("t", xml=urdf(1, visual=vis), package_dirs=[str(share)])
    assert robot.visual_model.ngeoms == 1


def test_branching_trees_give_the_chain_to_a_tip():
    xml = urdf(2).replace('<parent link="l1"/><child link="l2"/>', '<parent link="l0"/><child link="l2"/>')
    robot = robot_from_urdf("t", xml=xml, with_visuals=False)  # two chains of one joint: either
    assert robot.dof == 1 and robot.meta["tip"] in ("l1", "l2") and len(robot.meta["locked"]) == 1
    robot = robot_from_urdf("t", xml=xml, with_visuals=False, tip="l2")
    assert [j.name for j in robot.joints] == ["j2"] and robot.meta["locked"] == {"j1": 0.0}
    robot = robot_from_urdf("t", xml=xml, with_visuals=False, tip="l1")
    assert [j.name for j in robot.joints] == ["j1"] and robot.meta["locked"] == {"j2": 0.0}
    assert any("the URDF is a tree" in n for n in robot.meta["notes"])


# --- purity of the core ----------------------------------------------------------------------------

# app.notation: the notation table (stdlib only); defusedxml: the safe XML parser for untrusted
# URDF text (a parser, not a web or viewer module)
ALLOWED = {"numpy", "pinocchio", "sympy", "numba", "defusedxml", "__future__"} | set(sys.stdlib_module_names)


def test_dynamics_core_imports_only_numpy_pinocchio_sympy_numba():
    core = Path(__file__).resolve().parents[1] / "app" / "dynamics"
    for path in core.glob("*.py"):
        tree = ast.parse(path.read_text())
        for node in ast.walk(tree):
            names = []
            if isinstance(node, ast.Import):
                names = [a.name for a in node.names]
            elif isinstance(node, ast.ImportFrom) and node.level == 0:
                names = [node.module or ""]
            for name in names:
                top = name.split(".")[0]
                ok = top in ALLOWED or name.startswith("app.dynamics") or name == "app.notation"
                assert ok, f"{path.name} imports {name}"
