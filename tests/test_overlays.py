"""The overlay geometry (app.viewer.overlays) on its own: numpy arrays, no viser, no scene.

The joint poses come from pinocchio (forwardKinematics, oMi); where the arcs and vectors must sit is
checked against the lecture's own chain product (app.dynamics.chain.frame_poses) and pinocchio's
frames, not against the module's own formulas.
"""

from __future__ import annotations

import ast
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest

from app.dynamics.chain import frame_poses
from app.dynamics.library import builtin_robot
from app.notation import PART_ORDER, PARTS
from app.viewer import overlays as ov
from app.viewer import scales as sc

from .viewer_robots import ROBOTS, rpr_robot

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="module", params=list(ROBOTS))
def robot_layout(request):
    robot = ROBOTS[request.param]()
    return robot, ov.OverlayLayout.from_robot(robot)


def poses(robot, q):
    data = robot.pin_model.createData()
    pin.forwardKinematics(robot.pin_model, data, np.asarray(q, dtype=float))
    R = np.array([M.rotation for M in data.oMi])
    t = np.array([M.translation for M in data.oMi])
    return R, t


def random_q(robot, seed):
    rng = np.random.default_rng(seed)
    return rng.uniform(np.maximum(robot.lower, -math.pi), np.minimum(robot.upper, math.pi))


def test_the_module_imports_no_drawing_library():
    tree = ast.parse((ROOT / "app/viewer/overlays.py").read_text(encoding="utf-8"))
    names = {a.name.split(".")[0] for n in ast.walk(tree) if isinstance(n, ast.Import) for a in n.names}
    names |= {n.module.split(".")[0] for n in ast.walk(tree) if isinstance(n, ast.ImportFrom) and n.module}
    assert not names & {"viser", "trimesh", "meshcat"}, names
    # and it loads with viser and trimesh made unimportable (nothing in app.viewer pulls them in)
    code = (
        "import sys; sys.modules['viser'] = None; sys.modules['trimesh'] = None\n"
        "from app.viewer import overlays\n"
        "from app.dynamics.library import builtin_robot\n"
        "lay = overlays.OverlayLayout.from_robot(builtin_robot('lecture-2link'))\n"
        "print(lay.n)\n"
    )
    out = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip() == "2"


def test_arcs_lie_on_circles_about_the_joint_axes(robot_layout):
    robot, lay = robot_layout
    for seed in range(3):
        q = random_q(robot, seed)
        R, t = poses(robot, q)
        axes = ov.joint_axes(lay, R, t)
        # the centre is the origin of frame {i-1} (the lecture's chain product), the axis is ⁱ⁻¹e_z
        T = frame_poses(robot, q)
        np.testing.assert_allclose(axes.centre, T[:-1, :3, 3], atol=1e-9)
        np.testing.assert_allclose(np.linalg.norm(axes.axis, axis=1), 1.0, atol=1e-12)
        np.testing.assert_allclose(np.einsum("ni,ni->n", axes.axis, axes.e1), 0.0, atol=1e-12)
        values = {
            p: np.linspace(-1.0, 1.0, lay.n) * lay.torque_ref * (k + 1) / 3 for k, p in enumerate(PART_ORDER)
        }
        arcs = ov.torque_arcs(lay, axes, values, PART_ORDER, mode="common")
        rows = np.arange(len(PART_ORDER))
        segs = ov.arc_segments(lay, axes, arcs, rows).reshape(len(rows), lay.n, ov.SEGMENTS_PER_JOINT, 2, 3)
        for k in rows:
            for i in np.flatnonzero(~lay.prismatic):
                pts = segs[k, i, : ov.ARC_SEGMENTS].reshape(-1, 3) - axes.centre[i]
                if np.allclose(pts, 0.0):  # too short to draw: collapsed onto the origin
                    continue
                # the gaps of the part's dash pattern collapse onto the origin too; the dashes lie on
                # the circle
                drawn = np.linalg.norm(pts, axis=1) > 1e-12
                assert drawn[0]  # every pattern starts with a dash
                pts = pts[drawn]
                np.testing.assert_allclose(np.linalg.norm(pts, axis=1), lay.radii[k], atol=1e-9)
                np.testing.assert_allclose(pts @ axes.axis[i], 0.0, atol=1e-9)
                # the arc starts at e1 and ends where the arrowhead sits, swept by the signed angle
                np.testing.assert_allclose(pts[0], lay.radii[k] * axes.e1[i], atol=1e-9)
                if np.linalg.norm(segs[k, i, ov.ARC_SEGMENTS - 1, 1] - axes.centre[i]) > 1e-12:
                    np.testing.assert_allclose(segs[k, i, ov.ARC_SEGMENTS - 1, 1], arcs.end[k, i], atol=1e-9)
                d0, d1 = pts[0], arcs.end[k, i] - axes.centre[i]
                swept = math.atan2(float(np.cross(d0, d1) @ axes.axis[i]), float(d0 @ d1))
                assert swept == pytest.approx(math.remainder(arcs.angle[k, i], 2 * math.pi), abs=1e-9)


def test_common_scale_quarter_turn_per_half_tau_ref_saturates_at_270_degrees_with_a_big_head():
    robot = builtin_robot("lecture-2link")
    lay = ov.OverlayLayout.from_robot(robot, torque_ref=10.0, force_ref=5.0)
    axes = ov.joint_axes(lay, *poses(robot, [0.3, 0.4]))
    arcs = ov.torque_arcs(lay, axes, {"gravity": np.array([5.0, -40.0])}, {"gravity"}, mode="common")
    assert ov.MAX_ANGLE < 1.6 * math.pi  # never (nearly) a full circle
    k = PART_ORDER.index("gravity")
    assert arcs.angle[k, 0] == pytest.approx(math.pi / 2)
    assert arcs.angle[k, 1] == pytest.approx(-ov.MAX_ANGLE)
    assert arcs.saturated[k].tolist() == [False, True] and arcs.sign[k].tolist() == [1.0, -1.0]
    segs = ov.arc_segments(lay, axes, arcs, np.array([k]))[0].reshape(2, ov.SEGMENTS_PER_JOINT, 2, 3)
    ticks = segs[:, ov.ARC_SEGMENTS :]
    np.testing.assert_allclose(ticks[0], np.broadcast_to(axes.centre[0], ticks[0].shape))  # no ticks
    lengths = np.linalg.norm(ticks[1, :, 1] - ticks[1, :, 0], axis=1)
    np.testing.assert_allclose(lengths, 1.4 * lay.head_radius)  # two bars across the arc
    # the parts not given are hidden, their heads scaled to zero; shown heads in steps of 1/8
    assert arcs.visible.tolist() == [p == "gravity" for p in PART_ORDER]
    assert not arcs.head_scale[arcs.visible == 0].any()
    np.testing.assert_allclose(
        arcs.head_scale[arcs.saturated == 0] * 8, np.round(arcs.head_scale[arcs.saturated == 0] * 8)
    )
    assert arcs.head_scale[k].tolist() == [1.0, ov.SATURATED_HEAD]  # the saturated head: marked larger


def test_prismatic_arrow_runs_along_the_axis_and_saturates():
    robot = rpr_robot()
    lay = ov.OverlayLayout.from_robot(robot)
    q = [0.3, 0.25, -0.4]
    axes = ov.joint_axes(lay, *poses(robot, q))
    f = np.array([0.0, 0.5 * sc.nice_ceil(lay.force_ref), 0.0])  # half the common scale
    arcs = ov.torque_arcs(lay, axes, {"total": f, "tool": -10 * f}, {"total", "tool"}, mode="common")
    k, j = PART_ORDER.index("total"), 1
    assert arcs.length[k, j] == pytest.approx(0.5 * lay.prismatic_ref_length)
    start = axes.centre[j] + lay.radii[k] * axes.e1[j]
    np.testing.assert_allclose(arcs.end[k, j], start + arcs.length[k, j] * axes.axis[j], atol=1e-12)
    np.testing.assert_allclose(arcs.tangent[k, j], axes.axis[j], atol=1e-12)
    kt = PART_ORDER.index("tool")
    assert arcs.length[kt, j] == pytest.approx(-ov.PRISMATIC_MAX * lay.prismatic_ref_length)
    assert arcs.saturated[kt, j] and not arcs.saturated[k, j]
    np.testing.assert_allclose(arcs.tangent[kt, j], -axes.axis[j], atol=1e-12)


def test_radii_total_outermost_and_references_from_gravity():
    robot = builtin_robot("panda")
    lay = ov.OverlayLayout.from_robot(robot)
    assert lay.radii[0] == lay.radii.max() and len(set(lay.radii.tolist())) == len(PART_ORDER)
    assert np.all(np.diff(lay.radii) < 0)
    # τ_ref is reached (not exceeded) by pinocchio's g(q) at one of the poses the module samples
    data = robot.pin_model.createData()
    named = [
        np.abs(pin.computeGeneralizedGravity(robot.pin_model, data, np.asarray(p))).max()
        for p in robot.poses.values()
    ]
    assert max(named) <= lay.torque_ref + 1e-9
    assert ov.OverlayLayout.from_robot(robot, torque_ref=3.0, force_ref=2.0).torque_ref == 3.0


def test_vectors_and_origins_match_the_lecture_chain(robot_layout):
    robot, lay = robot_layout
    q = random_q(robot, 11)
    R, t = poses(robot, q)
    origins, coms = ov.origins_and_coms(lay, R, t)
    T = frame_poses(robot, q)
    np.testing.assert_allclose(origins, T[:, :3, 3], atol=1e-9)
    want_com = np.array([T[i + 1, :3, :3] @ robot.links[i].u_c + T[i + 1, :3, 3] for i in range(robot.dof)])
    np.testing.assert_allclose(coms, want_com, atol=1e-9)
    for i, items, starts, vecs in ov.link_vectors(lay):
        world = {
            kind: (R[i] @ s + t[i], R[i] @ v) for (kind, _), s, v in zip(items, starts, vecs, strict=True)
        }
        o, v = world["u_c"]
        np.testing.assert_allclose(o, origins[i], atol=1e-9)
        np.testing.assert_allclose(o + v, coms[i - 1], atol=1e-9)
        if "u_next" in world:
            o, v = world["u_next"]
            np.testing.assert_allclose(o, origins[i - 1], atol=1e-9)
            np.testing.assert_allclose(o + v, origins[i], atol=1e-9)
        else:
            assert lay.prismatic[i - 1]
    next_pos, c_pos = ov.u_label_positions(lay)
    assert next_pos.shape == c_pos.shape == (robot.dof, 3)


def test_arc_rows_are_plain_data_in_the_notation_colours(robot_layout):
    robot, lay = robot_layout
    axes = ov.joint_axes(lay, *poses(robot, random_q(robot, 4)))
    arcs = ov.torque_arcs(lay, axes, {"gravity": np.ones(lay.n)}, ["gravity"])
    rows = ov.arc_rows(lay, axes, arcs)
    assert list(rows) == list(PART_ORDER)
    for part, per_joint in rows.items():
        assert all(r["colour"] == PARTS[part].colour for r in per_joint)
        assert all((r["value"] is None) == (part != "gravity") for r in per_joint)
        assert all(("length" in r) == (r["type"] == "prismatic") for r in per_joint)


def test_quaternions_and_arrows():
    rng = np.random.default_rng(3)
    d = rng.normal(size=(20, 3))
    d /= np.linalg.norm(d, axis=1, keepdims=True)
    d = np.vstack([d, [[0, 0, 1.0], [0, 0, -1.0]]])
    for (w, x, y, z), di in zip(ov.quat_z_to(d), d, strict=True):
        Rq = pin.Quaternion(w, x, y, z).toRotationMatrix()
        np.testing.assert_allclose(Rq @ [0, 0, 1.0], di, atol=1e-12)
    starts, vectors = rng.normal(size=(5, 3)), rng.normal(size=(5, 3))
    vectors[0] = 0.0
    bases, direction, head = ov.arrow_geometry(starts, vectors, head_length=0.3)
    length = np.linalg.norm(vectors, axis=1)
    np.testing.assert_allclose(head, np.minimum(length, 0.3))
    np.testing.assert_allclose(bases + direction * head[:, None], starts + vectors, atol=1e-12)
    assert direction[0].tolist() == [0.0, 0.0, 1.0]
    axis = np.array([0.0, 0.0, 1.0])
    # a hint nearly along the axis is skipped (then e_x); a good one is projected and normalised
    np.testing.assert_allclose(ov.perpendicular(axis, [np.array([0.1, 0.0, 5.0])]), [1.0, 0.0, 0.0])
    np.testing.assert_allclose(ov.perpendicular(axis, [np.array([0.0, 2.0, 1.0])]), [0.0, 1.0, 0.0])


def test_part_scales_make_every_non_zero_part_readable():
    """Coriolis 0.8 N·m and friction 0.2 N·m beside 19 N·m of gravity (the issue's case): with one scale
    per part each part's largest value sweeps 96° … 240°, and no non-zero value draws less than 1.5
    arrowheads of arc; the common scale keeps their proportions."""
    robot = builtin_robot("lecture-2link")
    lay = ov.OverlayLayout.from_robot(robot)
    axes = ov.joint_axes(lay, *poses(robot, [0.3, 0.4]))
    values = {
        "total": np.array([20.0, 6.0]),
        "gravity": np.array([19.0, 5.0]),
        "coriolis": np.array([0.8, -0.05]),
        "friction": np.array([0.2, 0.01]),
        "inertial": np.array([0.0, 0.0]),
    }
    arcs = ov.torque_arcs(lay, axes, values, values)
    for part, v in values.items():
        k = PART_ORDER.index(part)
        scale = arcs.scales.torque[k]
        if not np.any(v):
            assert not arcs.angle[k].any()  # nothing drawn for zeros
            continue
        top = np.abs(arcs.angle[k]).max()
        assert math.radians(96) - 1e-9 <= top <= sc.AUTO_ANGLE + 1e-9, (part, math.degrees(top))
        assert scale == sc.nice_ceil(np.abs(v).max() * sc.QUARTER / sc.AUTO_ANGLE)
        drawn = np.abs(arcs.angle[k]) * lay.radii[k]
        assert np.all(drawn[v != 0] >= 1.5 * lay.head_length - 1e-12), part
        assert not arcs.saturated[k].any()
    rows = ov.arc_rows(lay, axes, arcs)
    assert rows["coriolis"][0]["scale"] == sc.nice_ceil(0.8 * 90 / 240)
    common = ov.torque_arcs(lay, axes, values, values, mode="common")
    kc, kg = PART_ORDER.index("coriolis"), PART_ORDER.index("gravity")
    assert common.angle[kc, 0] / common.angle[kg, 0] == pytest.approx(0.8 / 19.0)
    assert len(set(common.scales.torque.tolist())) == 1
    with pytest.raises(ValueError, match="scale mode"):
        ov.torque_arcs(lay, axes, values, values, mode="log")


def test_dash_patterns_differ_per_part_and_leave_gaps():
    robot = builtin_robot("lecture-2link")
    lay = ov.OverlayLayout.from_robot(robot)
    patterns = [tuple(ov.DASHES[p]) for p in PART_ORDER]
    solid = [p for p in PART_ORDER if not ov.DASHES[p]]
    assert set(solid) <= {"total", "gravity"}  # the total is told apart by its width and black
    assert len({x for x in patterns if x}) == len([x for x in patterns if x])  # dashed ones all differ
    rows = np.arange(len(PART_ORDER))
    drawn = np.full((len(rows), lay.n), 0.6 * lay.size)
    on = ov.dash_on(lay, rows, drawn)
    for k, part in enumerate(PART_ORDER):
        if ov.DASHES[part]:
            assert 0.3 < on[k].mean() < 0.9, part
        else:
            assert on[k].all()


def _cvd_lab(hex_colour: str, kind: str) -> np.ndarray:
    """CIE L*a*b* of a colour as seen with full protanopia/deuteranopia/tritanopia (Machado et al. 2009)."""
    M = {
        "normal": np.eye(3),
        "protan": [
            [0.152286, 1.052583, -0.204868],
            [0.114503, 0.786281, 0.099216],
            [-0.003882, -0.048116, 1.051998],
        ],
        "deutan": [
            [0.367322, 0.860646, -0.227968],
            [0.280085, 0.672501, 0.047413],
            [-0.011820, 0.042940, 0.968881],
        ],
        "tritan": [
            [1.255528, -0.076749, -0.178779],
            [-0.078411, 0.930809, 0.147602],
            [0.004733, 0.691367, 0.303900],
        ],
    }[kind]
    c = np.array([int(hex_colour[i : i + 2], 16) / 255 for i in (1, 3, 5)])
    lin = np.where(c <= 0.04045, c / 12.92, ((c + 0.055) / 1.055) ** 2.4)
    lin = np.clip(np.asarray(M) @ lin, 0.0, 1.0)
    xyz = np.array([[0.4124, 0.3576, 0.1805], [0.2126, 0.7152, 0.0722], [0.0193, 0.1192, 0.9505]]) @ lin
    t = xyz / np.array([0.95047, 1.0, 1.08883])
    f = np.where(t > 0.008856, np.cbrt(t), 7.787 * t + 16 / 116)
    return np.array([116 * f[1] - 16, 500 * (f[0] - f[1]), 200 * (f[1] - f[2])])


@pytest.mark.parametrize("kind", ["normal", "protan", "deutan", "tritan"])
def test_part_colours_stay_apart_for_colour_blind_viewers(kind):
    """Every pair of part colours differs by ΔE*76 ≥ 15 also under full dichromacy (the old palette
    had 4.6 for Coriolis/gravity with protanopia and 7.3 for gravity/friction with deuteranopia)."""
    colours = {p: PARTS[p].colour for p in PART_ORDER}
    labs = {p: _cvd_lab(c, kind) for p, c in colours.items()}
    worst = min(
        (float(np.linalg.norm(labs[a] - labs[b])), a, b)
        for i, a in enumerate(PART_ORDER)
        for b in PART_ORDER[i + 1 :]
    )
    assert worst[0] >= 15.0, worst


def test_frame_labels_of_a_spherical_wrist_do_not_overlap():
    """Puma's wrist frames {4}, {5}, {6} share their origin in every pose: one label names all three
    (three labels on one point were unreadable); frames that are apart keep their own label."""
    puma = builtin_robot("puma560")
    texts = ov.frame_label_texts(ov.OverlayLayout.from_robot(puma, 1.0, 1.0), ov.robot_size(puma))
    assert texts == ["{0}", "{1}", "{2}", "{3}", "{4} {5} {6}", "", ""]
    two = builtin_robot("lecture-2link")
    assert ov.frame_label_texts(ov.OverlayLayout.from_robot(two, 1.0, 1.0), ov.robot_size(two)) == [
        "{0}",
        "{1}",
        "{2}",
    ]
    # the shared label is right: those origins coincide at random poses
    rng = np.random.default_rng(3)
    for _ in range(5):
        q = rng.uniform(-1, 1, puma.dof)
        poses = frame_poses(puma, q)
        assert np.allclose(poses[4][:3, 3], poses[5][:3, 3]) and np.allclose(poses[4][:3, 3], poses[6][:3, 3])
