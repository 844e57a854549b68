"""The viewer adapter: torque arcs/arrows, lecture frames and vectors drawn where the lecture puts them.

Reference values come from :func:`app.dynamics.chain.frame_poses` (the lecture's chain product, not
pinocchio) and from pinocchio's own frames ``frame_i``/``com_i`` on a separate ``pin.Data``.
"""

from __future__ import annotations

import json
import math

import numpy as np
import pinocchio as pin
import pytest
import viser

from app.dynamics.chain import frame_poses
from app.dynamics.decomposition import decompose
from app.dynamics.library import builtin_robot
from app.notation import NOTATION_JSON, PART_ORDER
from app.viewer import camera as cam
from app.viewer.colors import PART_COLORS
from app.viewer.geometry import robot_pieces
from app.viewer.overlays import MAX_ANGLE, PRISMATIC_MAX, SATURATED_HEAD
from app.viewer.scales import nice_ceil
from app.viewer.scene import RobotScene

from .viewer_robots import ROBOTS, rpr_robot

ALL = {"parts": list(PART_ORDER), "frames": True, "vectors": True}


@pytest.fixture(scope="module")
def server():
    srv = viser.ViserServer(host="127.0.0.1", port=0, verbose=False)
    yield srv
    srv.stop()


@pytest.fixture(scope="module", params=list(ROBOTS))
def robot_scene(request, server):
    robot = ROBOTS[request.param]()
    scene = RobotScene(server.scene, robot, root=f"/test/{robot.id}")
    yield robot, scene
    scene.remove()


def random_state(robot, seed: int):
    rng = np.random.default_rng(seed)
    lo = np.maximum(robot.lower, -math.pi)
    hi = np.minimum(robot.upper, math.pi)
    n = robot.dof
    return rng.uniform(lo, hi), rng.uniform(-1.0, 1.0, n), rng.uniform(-2.0, 2.0, n)


def all_parts(robot, q, qd, qdd) -> dict[str, np.ndarray]:
    d = decompose(robot, q, qd, qdd, f_N=np.array([1.0, -2.0, 3.0]), n_N=np.array([0.1, 0.2, -0.3]))
    return {
        "total": d.tau,
        "inertial": d.inertial,
        "coriolis": d.coriolis,
        "gravity": d.gravity,
        "friction": d.friction,
        "tool": d.tool,
    }


def signed_angle(d0, d1, axis) -> float:
    """Angle from d0 to d1 about ``axis`` by the right-hand rule, in (−π, π]."""
    return math.atan2(float(np.cross(d0, d1) @ axis), float(d0 @ d1))


# ------------------------------------------------------------------------------------------- colours


def test_colours_come_from_the_notation_table():
    data = json.loads(NOTATION_JSON.read_text(encoding="utf-8"))
    parts = sorted(data["parts"], key=lambda p: p["order"])
    assert list(PART_ORDER) == [p["key"] for p in parts] == list(PART_COLORS)
    for p in parts:
        hex_ = p["colour"]
        assert PART_COLORS[p["key"]].hex == hex_
        rgb = tuple(int(hex_[k : k + 2], 16) / 255 for k in (1, 3, 5))
        assert PART_COLORS[p["key"]].rgb == pytest.approx(rgb)


# ----------------------------------------------------------------------------------- torque overlays


def test_arcs_sit_on_the_joint_axes(robot_scene):
    robot, scene = robot_scene
    for seed in range(3):
        q, qd, qdd = random_state(robot, seed)
        scene.update(q, all_parts(robot, q, qd, qdd), ALL)
        snap = scene.snapshot()
        T = frame_poses(robot, q)  # ⁰T_0 … ⁰T_n from the lecture's chain product
        for part in PART_ORDER:
            for i, row in enumerate(snap["parts"][part]):
                joint = robot.joints[i]
                assert row["type"] == joint.type
                np.testing.assert_allclose(row["centre"], T[i][:3, 3], atol=1e-9)
                np.testing.assert_allclose(row["axis"], T[i][:3, :3] @ joint.axis, atol=1e-9)
                assert abs(np.asarray(row["start_direction"]) @ row["axis"]) < 1e-9


def test_revolute_arc_angle_is_signed_and_proportional(robot_scene):
    robot, scene = robot_scene
    scene.set_scale_mode("common")  # one scale: arcs proportional to the values
    scale = nice_ceil(0.5 * scene.torque_ref)  # N·m per quarter turn
    q, qd, qdd = random_state(robot, 7)
    tau = all_parts(robot, q, qd, qdd)["total"]
    rev = [i for i, j in enumerate(robot.joints) if j.type == "revolute"]
    # scale so that the largest doubled arc stays below half a turn (no wrap in the check below)
    tau = tau / np.max(np.abs(tau[rev])) * 0.2 * scene.torque_ref
    tau[rev[0]] = -abs(tau[rev[0]]) - 0.01 * scene.torque_ref  # one negative, one non-zero at least
    angles = []
    for factor in (1.0, 2.0):
        scene.update(q, {"total": factor * tau}, {"parts": ["total"]})
        rows = scene.snapshot()["parts"]["total"]
        angles.append(np.array([rows[i]["angle"] for i in rev]))
        for i in rev:
            row = rows[i]
            assert row["scale"] == scale
            assert row["angle"] == pytest.approx(0.5 * math.pi * factor * tau[i] / scale)
            assert not row["saturated"]
            # the drawn end point: on the circle, turned from the start by the angle (right-hand rule)
            c, a, d0 = (np.asarray(row[k]) for k in ("centre", "axis", "start_direction"))
            r_end = np.asarray(row["end"]) - c
            assert np.linalg.norm(r_end) == pytest.approx(row["radius"])
            assert abs(r_end @ a) < 1e-9
            assert signed_angle(d0, r_end / row["radius"], a) == pytest.approx(row["angle"], abs=1e-9)
    np.testing.assert_allclose(angles[1], 2.0 * angles[0])
    assert angles[0][0] < 0
    scene.set_scale_mode("part")


def test_revolute_arc_saturates_at_270_degrees_with_a_marked_head(robot_scene):
    robot, scene = robot_scene
    scene.set_scale_mode("common")
    rev = [i for i, j in enumerate(robot.joints) if j.type == "revolute"]
    q = random_state(robot, 3)[0]
    tau = np.zeros(robot.dof)
    tau[rev] = 10.0 * scene.torque_ref
    tau[rev[0]] = -10.0 * scene.torque_ref
    scene.update(q, {"gravity": tau}, {"parts": ["gravity"]})
    rows = scene.snapshot()["parts"]["gravity"]
    for i in rev:
        assert abs(rows[i]["angle"]) == pytest.approx(MAX_ANGLE)
        assert math.degrees(abs(rows[i]["angle"])) == pytest.approx(270.0)
        assert rows[i]["saturated"] and rows[i]["head_scale"] == SATURATED_HEAD
    assert rows[rev[0]]["angle"] < 0
    scene.set_scale_mode("part")  # each part its own scale: never saturated
    scene.update(q, {"gravity": tau}, {"parts": ["gravity"]})
    rows = scene.snapshot()["parts"]["gravity"]
    assert not any(rows[i]["saturated"] for i in rev)
    assert max(abs(rows[i]["angle"]) for i in rev) <= math.radians(240.0) + 1e-9


def test_prismatic_arrow_runs_along_the_axis(server):
    robot = rpr_robot()
    scene = RobotScene(server.scene, robot, root="/test/prismatic", scale="common")
    try:
        q = np.array([0.3, 0.25, -0.4])
        f = np.array([0.0, 0.3 * scene.force_ref, 0.0])
        for factor in (1.0, 2.0, -1.0):
            scene.update(q, {"inertial": factor * f}, {"parts": ["inertial"]})
            row = scene.snapshot()["parts"]["inertial"][1]
            assert row["type"] == "prismatic" and "angle" not in row
            expected = scene.prismatic_ref_length * factor * f[1] / nice_ceil(scene.force_ref)
            assert row["length"] == pytest.approx(expected)
            start = np.asarray(row["centre"]) + row["radius"] * np.asarray(row["start_direction"])
            np.testing.assert_allclose(
                np.asarray(row["end"]) - start, expected * np.asarray(row["axis"]), atol=1e-12
            )
            np.testing.assert_allclose(row["axis"], frame_poses(robot, q)[1][:3, 2], atol=1e-12)  # z_1
        scene.update(q, {"inertial": 100.0 * f}, {"parts": ["inertial"]})
        row = scene.snapshot()["parts"]["inertial"][1]
        assert row["saturated"]
        assert row["length"] == pytest.approx(PRISMATIC_MAX * scene.prismatic_ref_length)
    finally:
        scene.remove()


def test_switched_off_or_missing_parts_are_hidden(robot_scene):
    robot, scene = robot_scene
    q, qd, qdd = random_state(robot, 1)
    parts = all_parts(robot, q, qd, qdd)
    del parts["tool"]
    scene.update(q, parts, {"parts": ["total", "gravity", "tool"]})
    snap = scene.snapshot()
    for part in PART_ORDER:
        visible = {row["visible"] for row in snap["parts"][part]}
        assert visible == {part in ("total", "gravity")}, part
        assert scene._part_lines[part].visible == (part in ("total", "gravity"))
    scene.update(q, parts, {"parts": []})
    assert not any(row["visible"] for rows in scene.snapshot()["parts"].values() for row in rows)


def test_total_is_outermost_and_each_part_has_its_own_radius(robot_scene):
    _, scene = robot_scene
    rows = scene.snapshot()["parts"]
    radii = {part: rows[part][0]["radius"] for part in PART_ORDER}
    assert max(radii, key=radii.get) == "total"
    assert len(set(radii.values())) == len(PART_ORDER)
    for part in PART_ORDER:
        assert rows[part][0]["colour"] == PART_COLORS[part].hex


def test_update_rejects_bad_input(robot_scene):
    robot, scene = robot_scene
    q = np.zeros(robot.dof)
    with pytest.raises(ValueError, match="joints"):
        scene.update(np.zeros(robot.dof + 1), {}, {})
    with pytest.raises(ValueError, match="unknown torque parts"):
        scene.update(q, {}, {"parts": ["tau"]})
    with pytest.raises(ValueError, match="gravity"):
        scene.update(q, {"gravity": np.zeros(robot.dof + 2)}, {"parts": ["gravity"]})


# ------------------------------------------------------------------------------ frames and vectors


def test_frames_and_vectors_match_pinocchio(robot_scene):
    robot, scene = robot_scene
    model = robot.pin_model
    data = model.createData()
    for seed in (11, 12):
        q, _, _ = random_state(robot, seed)
        scene.update(q, {}, {"frames": True, "vectors": True})
        snap = scene.snapshot()
        pin.framesForwardKinematics(model, data, q)
        oMf = {
            name: data.oMf[model.getFrameId(name)].homogeneous
            for name in [f"frame_{i}" for i in range(robot.dof + 1)]
            + [f"com_{i}" for i in range(1, robot.dof + 1)]
        }
        assert len(snap["frames"]) == robot.dof + 1
        for i, fr in enumerate(snap["frames"]):
            assert fr["visible"]
            np.testing.assert_allclose(fr["matrix"], oMf[f"frame_{i}"], atol=1e-6)
        assert snap["vectors"]["visible"]
        assert [row["index"] for row in snap["vectors"]["u_next"]] == list(range(robot.dof))
        for row in snap["vectors"]["u_next"]:
            i = row["index"]
            o_i, o_next = oMf[f"frame_{i}"][:3, 3], oMf[f"frame_{i + 1}"][:3, 3]
            np.testing.assert_allclose(row["origin"], o_i, atol=1e-6)
            np.testing.assert_allclose(row["vector"], o_next - o_i, atol=1e-6)
        assert [row["index"] for row in snap["vectors"]["u_c"]] == list(range(1, robot.dof + 1))
        for row in snap["vectors"]["u_c"]:
            i = row["index"]
            o_i, c_i = oMf[f"frame_{i}"][:3, 3], oMf[f"com_{i}"][:3, 3]
            np.testing.assert_allclose(row["origin"], o_i, atol=1e-6)
            np.testing.assert_allclose(row["vector"], c_i - o_i, atol=1e-6)
    scene.update(q, {}, {"frames": False, "vectors": False})
    snap = scene.snapshot()
    assert not any(fr["visible"] for fr in snap["frames"])
    assert not snap["vectors"]["visible"]


def test_see_through_swaps_meshes_for_translucent_copies(robot_scene):
    robot, scene = robot_scene
    q = random_state(robot, 2)[0]
    scene.update(q, {}, {"frames": True})
    assert scene.snapshot()["overlays"]["see_through"]
    assert scene._ghosts and len(scene._ghosts) == len(scene._meshes) == len(robot_pieces(robot))
    assert not any(m.visible for m in scene._meshes) and all(g.visible for g in scene._ghosts)
    scene.update(q, {}, {"frames": True, "see_through": False})
    assert all(m.visible for m in scene._meshes) and not any(g.visible for g in scene._ghosts)
    scene.update(q, {}, {})
    assert all(m.visible for m in scene._meshes) and not scene.snapshot()["overlays"]["see_through"]


def test_snapshot_is_json(robot_scene):
    robot, scene = robot_scene
    q, qd, qdd = random_state(robot, 5)
    scene.update(q, all_parts(robot, q, qd, qdd), ALL)
    snap = json.loads(json.dumps(scene.snapshot()))
    assert snap["robot"] == robot.id
    assert set(snap["parts"]) == set(PART_ORDER)


# --------------------------------------------------------------------------- stepper API and removal


def test_trace_vectors_and_highlight(server):
    robot = builtin_robot("lecture-2link")
    scene = RobotScene(server.scene, robot, root="/test/trace")
    try:
        scene.show_vector("f_1", [1.0, 0.0, 0.0], [0.0, 0.5, 0.0], "#d62728", "¹f₁")
        scene.show_vector("n_1", [1.0, 0.0, 0.0], [0.0, 0.0, 0.3], "coriolis")
        scene.show_vector("f_1", [1.0, 0.0, 0.0], [0.0, -0.5, 0.0], "#d62728", "¹f₁")  # moved
        trace = scene.snapshot()["trace"]
        assert set(trace) == {"f_1", "n_1"}
        assert trace["f_1"]["vector"] == [0.0, -0.5, 0.0]
        assert trace["f_1"]["colour"] == "#d62728" and trace["n_1"]["colour"] == PART_COLORS["coriolis"].hex
        scene.set_highlight(2)
        assert scene.snapshot()["highlight"]["link"] == 2
        scene.set_highlight(None)
        assert scene.snapshot()["highlight"] is None
        with pytest.raises(ValueError):
            scene.set_highlight(5)
        scene.clear_vectors()
        assert scene.snapshot()["trace"] == {}
    finally:
        scene.remove()


def test_remove_takes_every_node_away(server):
    robot = builtin_robot("lecture-2link")
    scene = RobotScene(server.scene, robot, root="/test/removed")
    scene.show_vector("a", [0, 0, 0], [1, 0, 0])
    scene.set_highlight(1)
    names = server.scene._handle_from_node_name  # viser's registry of live nodes
    assert sum(name.startswith("/test/removed") for name in names) > 10
    scene.remove()
    assert not [name for name in names if name.startswith("/test/removed")]
    with pytest.raises(RuntimeError):
        scene.update(np.zeros(2), {}, {})


# ------------------------------------------------------------------------------------------ geometry


@pytest.mark.parametrize("robot_id", ["panda", "ur5"])
def test_every_urdf_mesh_loads(robot_id):
    robot = builtin_robot(robot_id)
    pieces = robot_pieces(robot)
    geoms = robot.visual_model.geometryObjects
    assert len(pieces) == len(geoms)
    for piece, geom in zip(pieces, geoms, strict=True):
        assert piece.joint == geom.parentJoint
        assert len(piece.mesh.faces) > 0 and len(piece.mesh.vertices) > 0
        assert np.all(np.isfinite(piece.mesh.vertices))
        assert len(piece.mesh.visual.vertex_colors) == len(piece.mesh.vertices)
        np.testing.assert_allclose(piece.placement, geom.placement.homogeneous)
    assert robot_pieces(robot) is pieces  # cached


def test_dh_shapes_hang_on_the_right_joints():
    robot = rpr_robot()
    by_name = {p.name: p for p in robot_pieces(robot)}
    assert by_name["joint1"].joint == 0 and by_name["joint3"].joint == 2  # housings on link i-1
    assert by_name["rail2"].joint == 1 and by_name["carriage2"].joint == 2  # carriage moves with q_2
    for i, link in enumerate(robot.links, start=1):
        com = by_name[f"com{i}"]
        assert com.joint == i
        np.testing.assert_allclose(
            com.placement[:3, 3], robot.F[i - 1][:3, :3] @ link.u_c + robot.F[i - 1][:3, 3]
        )
    radii = [by_name[f"com{i}"].mesh.extents[0] for i in (1, 2, 3)]
    assert radii[0] > radii[1] > radii[2]  # masses 2, 1, 0.5 kg


# ---------------------------------------------------------------------------------------- camera


def _project(points, view, fov, aspect):
    """Pinhole image coordinates in −1 … 1 (x right, y up) of ``points`` seen from ``view``."""
    f = np.asarray(view["look_at"]) - np.asarray(view["position"])
    f /= np.linalg.norm(f)
    r = np.cross(f, view["up"])
    r /= np.linalg.norm(r)
    u = np.cross(r, f)
    rel = np.asarray(points) - view["position"]
    z = rel @ f
    assert np.all(z > 0), "a point behind the camera"
    t = math.tan(0.5 * fov)
    return (rel @ r) / z / (t * aspect), (rel @ u) / z / t


@pytest.mark.parametrize("robot_id", sorted(p.name for p in (NOTATION_JSON.parents[1] / "robots").iterdir()))
@pytest.mark.parametrize("pane", [(1460, 670), (1010, 470)])
def test_every_preset_frames_the_robot_as_drawn(server, robot_id, pane):
    """The robot's drawn extent (its pieces' boxes) lies inside the image and, in the default view,
    spans at least half of the pane's height (the panes of the lab at 1920×1080 and 1366×768)."""
    robot = builtin_robot(robot_id)
    scene = RobotScene(server.scene, robot, root=f"/test/cam/{robot_id}")
    try:
        pts = scene.extent_points()
        aspect, fov = pane[0] / pane[1], cam.DEFAULT_FOV
        for preset in cam.PRESETS:
            view = cam.view_for(robot, preset, pts, fov, aspect)
            x, y = _project(pts, view, fov, aspect)
            assert np.abs(x).max() <= cam.FILL + 1e-6 and np.abs(y).max() <= cam.FILL + 1e-6, preset
            # one side binds (seen edge-on, a planar arm's near end looms large: not always centred)
            assert max(np.abs(x).max(), np.abs(y).max()) >= cam.FILL - 0.02, preset
            if preset == cam.DEFAULT_PRESET:
                assert np.ptp(y) / 2 >= 0.75, f"{robot_id}: {np.ptp(y) / 2:.2f} of the height"
    finally:
        scene.remove()


def test_planar_robots_open_tilted_so_that_z_vectors_show():
    """lecture-2link's ω, ω̇, n, τ lie along z_0 (the plane's normal): in the default view that axis
    makes at least 45° with the line of sight (its arrows show at ≥ 70 % of their length)."""
    robot = builtin_robot("lecture-2link")
    assert cam.is_planar(robot) and not cam.is_planar(builtin_robot("panda"))
    d, _ = cam.preset_direction(robot, cam.DEFAULT_PRESET)
    z0 = np.array([0.0, 0.0, 1.0])
    assert np.linalg.norm(np.cross(z0, d)) >= math.sin(math.radians(45.0))
    front, _ = cam.preset_direction(robot, "front")
    assert abs(front @ z0) > 0.99  # "front" is square-on


def test_camera_specs_are_checked():
    assert cam.parse_view("top") == "top" and cam.parse_view("fit") == cam.DEFAULT_PRESET
    view = cam.parse_view({"position": [1, 2, 3], "look_at": [0, 0, 0], "up": [0, 0, 2]})
    assert view["up"].tolist() == [0.0, 0.0, 1.0]
    for bad, msg in (
        ("diagonal", "unknown camera preset"),
        ({"position": [1, 2], "look_at": [0, 0, 0]}, "camera.position"),
        ({"position": [0, 0, 0], "look_at": [0, 0, 0]}, "coincide"),
        ({"position": [1, 0, 0], "look_at": [0, 0, float("nan")]}, "camera.look_at"),
        (3, "expected a preset"),
    ):
        with pytest.raises(ValueError, match=msg):
            cam.parse_view(bad)


def test_every_part_of_a_busy_panda_state_is_its_own_visible_arc(server):
    """Panda with q̇, q̈ ≠ 0, friction and a tool load: every part is drawn, and every joint whose value
    is non-zero (> 0.1 % of its scale) gets an arc of at least 1.5 arrowheads, however small next to the
    gravity (per-part scaling, the default); with one common scale the small parts nearly vanish."""
    robot = builtin_robot("panda")
    scene = RobotScene(server.scene, robot, root="/test/busy")
    try:
        q = np.asarray(robot.poses["ready"])
        parts = all_parts(robot, q, np.full(7, 0.5), np.full(7, 1.0))
        assert all(np.abs(v).max() > 1e-3 for v in parts.values())
        scene.update(q, parts, {"parts": list(PART_ORDER)})
        snap = scene.snapshot()
        for part in PART_ORDER:
            rows = snap["parts"][part]
            assert all(r["visible"] for r in rows), part
            top = max(abs(r["angle"]) for r in rows)
            assert top >= math.radians(96.0) - 1e-9, (part, math.degrees(top))
            for r in rows:
                if abs(r["value"]) > 1e-3 * r["scale"]:  # more than 0.1 % of the part's quarter turn
                    assert r["drawn_length"] >= 1.5 * scene.layout.head_length - 1e-12, (part, r["joint"])
        scene.set_scale_mode("common")
        common = scene.snapshot()["parts"]
        assert max(abs(r["angle"]) for r in common["friction"]) < math.radians(5.0)  # why per part
    finally:
        scene.remove()


def test_view_route_keeps_camera_and_scale_and_checks_input():
    """/api/sessions/{sid}/view without a viewer connected: settings are kept for the viewer's connect,
    bad input is a 4xx with a message, the session's token is needed."""
    from fastapi.testclient import TestClient

    from app.api import create_app
    from app.api.settings import Settings

    with TestClient(create_app(Settings(viewer=False))) as c:
        s = c.post("/api/sessions", json={"robot": "lecture-2link"}).json()
        url = f"/api/sessions/{s['session']}/view?token={s['token']}"
        v = c.get(url).json()
        assert v["preset"] == "iso" and v["scale"] == "part" and v["client"] is None
        v = c.post(url, json={"camera": "top", "scale": "common"}).json()
        assert v["preset"] == "top" and v["scale"] == "common"
        v = c.post(url, json={"camera": "fit"}).json()
        assert v["preset"] == "top"  # fit frames the current preset again
        v = c.post(
            url, json={"camera": {"position": [1, 1, 1], "look_at": [0, 0, 0], "up": [0, 0, 1]}}
        ).json()
        assert v["preset"] is None and v["camera"]["position"] == [1.0, 1.0, 1.0]
        for body, msg in (
            ({"camera": "diagonal"}, "unknown camera preset"),
            ({"scale": "log"}, "scale must be one of"),
            ({"camera": {"position": [1, 1], "look_at": [0, 0, 0]}}, "camera.position"),
        ):
            r = c.post(url, json=body)
            assert r.status_code == 422 and msg in str(r.json()["detail"]), r.json()
        assert c.post(url, json={"zoom": 2}).status_code == 422
        assert c.get(f"/api/sessions/{s['session']}/view?token=wrong").status_code == 403
        assert c.get("/api/sessions/nope/view").status_code == 404
