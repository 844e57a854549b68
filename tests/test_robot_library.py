"""Every built-in robot under robots/: loads cleanly, documents itself, offers sensible poses, and its
teaching Newton–Euler τ agrees with pinocchio's rnea (the oracle) at seeded random states."""

from __future__ import annotations

import re
import tomllib
import warnings
import zlib
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest

from app.dynamics.decomposition import decompose, decompose_teaching
from app.dynamics.library import ROBOTS_DIR, builtin_robot, load_robot_file, robot_ids
from app.dynamics.newton_euler import newton_euler

FOLDERS = sorted(p.name for p in ROBOTS_DIR.iterdir() if p.is_dir() and not p.name.startswith((".", "_")))
IDS = robot_ids()


def toml_of(rid: str) -> dict:
    with (ROBOTS_DIR / rid / "robot.toml").open("rb") as fh:
        return tomllib.load(fh)


def has_motor_data(rid: str) -> bool:
    return any(isinstance(row.get("motor"), dict) for row in toml_of(rid).get("links", []))


VARIANTS = [(rid, False) for rid in IDS] + [(rid, True) for rid in IDS if has_motor_data(rid)]


def test_every_folder_is_a_robot():
    assert FOLDERS, "no robot folders found"
    missing = [f for f in FOLDERS if not (ROBOTS_DIR / f / "robot.toml").is_file()]
    assert not missing, f"robot folders without robot.toml: {missing}"
    assert sorted(IDS) == FOLDERS


def test_library_order():
    """The ``order`` keys put the robots from the lecture's example to the 7-joint arm."""
    expected = ["lecture-2link", "pendulum", "planar-3r", "scara", "puma560", "stanford-arm", "ur5", "panda"]
    assert [rid for rid in IDS if rid in expected] == expected


@pytest.mark.parametrize(("rid", "motor"), VARIANTS)
def test_loads_without_warnings(rid, motor):
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        robot = load_robot_file(ROBOTS_DIR / rid / "robot.toml", motor=motor)
    assert not [str(w.message) for w in caught]
    assert robot.id == rid
    assert robot.dof == robot.pin_model.nv
    assert robot.name and robot.description.get("en") and robot.description.get("de")


@pytest.mark.parametrize("rid", IDS)
def test_readme_names_source_licence_and_units(rid):
    path = ROBOTS_DIR / rid / "README.md"
    assert path.is_file(), f"robots/{rid} has no README.md"
    text = path.read_text(encoding="utf-8").lower()
    assert re.search(r"licen[cs]e|lizenz", text), "README must state the licence"
    assert re.search(r"\bunits?\b|\bsi\b|einheit", text), "README must state the units"
    assert re.search(r"\bsources?\b|\breferences?\b|\bupstream\b|\blecture\b|vorlesung|quelle", text), (
        "README must name where the parameters come from"
    )


@pytest.mark.parametrize("rid", IDS)
def test_named_poses_are_within_joint_limits(rid):
    """The poses a robot.toml declares (and, for URDF robots, those its loader adds)."""
    robot = builtin_robot(rid)
    declared = set(toml_of(rid).get("poses", {}))
    assert declared, f"robots/{rid}/robot.toml declares no [poses]"
    names = declared | ({"middle"} if robot.source == "urdf" else set())
    for name in sorted(names):
        q = robot.poses[name]
        assert q.shape == (robot.dof,)
        outside = (q < robot.lower) | (q > robot.upper)
        assert not outside.any(), (
            f"pose '{name}' of {rid}: q[{int(np.argmax(outside))}] = {q[np.argmax(outside)]:.6g} is outside "
            f"[{robot.lower[np.argmax(outside)]:.6g}, {robot.upper[np.argmax(outside)]:.6g}]"
        )


@pytest.mark.parametrize("rid", IDS)
def test_every_offered_pose_is_within_joint_limits(rid):
    """Including the 'zero' pose the DH loader adds; the lab starts in a robot's first pose."""
    robot = builtin_robot(rid)
    for name, q in robot.poses.items():
        inside = (q >= robot.lower) & (q <= robot.upper)
        assert inside.all(), f"pose '{name}' of {rid} is outside the limits"


def random_state(robot, rng):
    lower = np.maximum(robot.lower, -np.pi)
    upper = np.minimum(robot.upper, np.pi)
    q = rng.uniform(lower, upper)
    qd = rng.uniform(-2.0, 2.0, robot.dof)
    qdd = rng.uniform(-5.0, 5.0, robot.dof)
    return q, qd, qdd


@pytest.mark.parametrize("seed", range(5))
@pytest.mark.parametrize(("rid", "motor"), VARIANTS)
def test_teaching_tau_equals_pinocchio_rnea(rid, motor, seed):
    robot = builtin_robot(rid, motor=motor)
    rng = np.random.default_rng([seed, zlib.crc32(rid.encode())])
    q, qd, qdd = random_state(robot, rng)
    tau = newton_euler(robot, q, qd, qdd).tau
    model = robot.pin_model
    tau_pin = pin.rnea(model, model.createData(), q, qd, qdd)
    np.testing.assert_allclose(tau, tau_pin, rtol=0, atol=1e-9 * max(1.0, float(np.abs(tau_pin).max())))


@pytest.mark.parametrize(("rid", "motor"), VARIANTS)
def test_decompositions_agree(rid, motor):
    """M, n, g, R·q̇ from pinocchio and from the recursion alone, at one seeded state per robot."""
    robot = builtin_robot(rid, motor=motor)
    q, qd, qdd = random_state(robot, np.random.default_rng(zlib.crc32(rid.encode())))
    fast = decompose(robot, q, qd, qdd).as_dict()
    slow = decompose_teaching(robot, q, qd, qdd).as_dict()
    for key, value in fast.items():
        scale = max(1.0, float(np.abs(value).max()))
        np.testing.assert_allclose(slow[key], value, rtol=0, atol=1e-9 * scale, err_msg=key)


def test_motor_model_adds_armature_only_where_given():
    plain, motor = builtin_robot("puma560"), builtin_robot("puma560", motor=True)
    assert np.all(plain.armature == 0.0) and np.all(plain.friction == 0.0)
    G = np.array([-62.6111, 107.815, -53.7063, 76.0364, 71.923, 76.686])
    Jm = np.array([200e-6, 200e-6, 200e-6, 33e-6, 33e-6, 33e-6])
    B = np.array([1.48e-3, 0.817e-3, 1.38e-3, 71.2e-6, 82.6e-6, 36.7e-6])
    np.testing.assert_allclose(motor.armature, Jm * G**2, rtol=1e-12)
    np.testing.assert_allclose(motor.friction, B * G**2, rtol=1e-12)


def test_pendulum_closed_form():
    """Uniform rod, pivot at one end: τ = (m·L²/3)·θ̈ + m·g·(L/2)·cos θ (θ from x0, y0 up)."""
    robot = builtin_robot("pendulum")
    m, L, g = 1.0, 1.0, 9.81
    rng = np.random.default_rng(20)
    for _ in range(5):
        theta, thetad, thetadd = rng.uniform(-np.pi, np.pi), rng.uniform(-3, 3), rng.uniform(-5, 5)
        expected = m * L**2 / 3 * thetadd + m * g * L / 2 * np.cos(theta)
        tau = newton_euler(robot, [theta], [thetad], [thetadd]).tau[0]
        assert tau == pytest.approx(expected, rel=1e-12, abs=1e-12)
    assert newton_euler(robot, robot.poses["horizontal"], [0.0], [0.0]).tau[0] == pytest.approx(4.905)


def test_scara_gravity_acts_only_on_the_quill():
    """Vertical joint axes 1, 2, 4: g(q) is zero there; on the quill it carries links 3 and 4."""
    robot = builtin_robot("scara")
    z = np.zeros(4)
    for q in robot.poses.values():
        g = decompose(robot, q, z, z).gravity
        np.testing.assert_allclose(g[[0, 1, 3]], 0.0, atol=1e-12)
        # z3 points down, so holding the quill up takes a negative force along z3
        assert g[2] == pytest.approx(-(1.0 + 0.5) * 9.81)


def test_stanford_boom_is_prismatic_and_carries_the_wrist():
    robot = builtin_robot("stanford-arm")
    assert robot.is_prismatic.tolist() == [False, False, True, False, False, False]
    z = np.zeros(6)
    g = decompose(robot, robot.poses["qz_retracted"], z, z).gravity  # boom vertical
    assert g[2] == pytest.approx((4.25 + 1.08 + 0.63 + 0.51) * 9.81)


def test_robot_files_have_no_unknown_top_level_keys():
    known = {
        "id",
        "name",
        "order",
        "gravity",
        "description",
        "links",
        "poses",
        "licence",
        "references",
        "source",
        "urdf",
        "lock_joints",
        "names",
        "pose_names",
        "tip",
    }
    for rid in IDS:
        unknown = set(toml_of(rid)) - known
        assert not unknown, f"robots/{rid}/robot.toml: unknown keys {sorted(unknown)}"


def test_robots_dir_is_the_repository_folder():
    assert ROBOTS_DIR == Path(__file__).resolve().parents[1] / "robots"
