"""User robots that last and bring their own meshes (issue 10): content-derived ids, the SQLite store in
a data folder, download → upload elsewhere, zip/folder uploads with STL/OBJ/DAE meshes resolved inside
the upload only, the bounds on an upload, and the example-robot-data catalog. pinocchio is the oracle
for the dynamics of a robot that was moved between servers."""

from __future__ import annotations

import io
import stat
import threading
import time
import zipfile

import numpy as np
import pytest
import trimesh
from fastapi.testclient import TestClient

from app.api import create_app
from app.api.settings import Settings
from app.dynamics import catalog, package
from app.dynamics.urdf import example_robot_data_share, robot_from_urdf

INERTIAL = (
    '<inertial><mass value="{m}"/><origin xyz="0.25 0 0"/>'
    '<inertia ixx="0.01" iyy="0.02" izz="0.02" ixy="0" ixz="0" iyz="0"/></inertial>'
)
URDF = f"""<robot name="mine">
<link name="base"><visual><geometry><mesh filename="package://mine/meshes/base.stl"/></geometry></visual></link>
<link name="l1">{INERTIAL.format(m=1.5)}
  <visual><geometry><mesh filename="../meshes/arm.obj" scale="1 1 2"/></geometry></visual></link>
<link name="l2">{INERTIAL.format(m=0.7)}
  <visual><geometry><mesh filename="file:///home/me/ws/src/mine/meshes/hand.dae"/></geometry></visual>
  <visual><geometry><mesh filename="package://mine/meshes/missing.stl"/></geometry></visual></link>
<link name="finger">{INERTIAL.format(m=0.1)}</link>
<joint name="j1" type="revolute"><parent link="base"/><child link="l1"/><axis xyz="0 0 1"/>
  <limit lower="-3" upper="3" effort="10" velocity="2"/></joint>
<joint name="j2" type="continuous"><parent link="l1"/><child link="l2"/><origin xyz="0.5 0 0"/>
  <axis xyz="0 1 0"/></joint>
<joint name="j3" type="revolute"><parent link="l1"/><child link="finger"/><origin xyz="0.5 0 0.1"/>
  <axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="10" velocity="2"/></joint>
</robot>"""
STATE = {"q": [0.3, -0.6], "qd": [0.5, 0.2], "qdd": [-0.4, 1.1]}


def mesh_files() -> dict[str, bytes]:
    """A box (STL), a cylinder (OBJ) and a sphere (DAE), made here."""
    return {
        "meshes/base.stl": trimesh.creation.box(extents=(0.2, 0.2, 0.1)).export(file_type="stl"),
        "meshes/arm.obj": trimesh.creation.cylinder(radius=0.04, height=0.5, sections=16).export(
            file_type="obj"
        ),
        "meshes/hand.dae": trimesh.creation.icosphere(subdivisions=1, radius=0.06).export(file_type="dae"),
    }


@pytest.fixture(scope="module")
def files():
    out = {"mine/urdf/mine.urdf": URDF.encode()}
    out.update({f"mine/{k}": v for k, v in mesh_files().items()})
    out["mine/launch/view.launch"] = b"<launch/>"  # not referenced: not part of the robot
    return out


def zipped(files: dict[str, bytes]) -> bytes:
    buf = io.BytesIO()
    with zipfile.ZipFile(buf, "w", zipfile.ZIP_DEFLATED) as zf:
        for name, data in files.items():
            zf.writestr(name, data)
    return buf.getvalue()


def app_client(tmp_path, name="data"):
    return TestClient(create_app(Settings(viewer=False, data_dir=str(tmp_path / name))))


def post_zip(client, data: bytes, **fields):
    return client.post("/api/robots", files={"file": ("robot.zip", data, "application/zip")}, data=fields)


def test_a_zip_with_its_own_meshes_loads_them_and_says_what_is_missing(tmp_path, files):
    with app_client(tmp_path) as c:
        r = post_zip(c, zipped(files))
        assert r.status_code == 201, r.text
        body = r.json()
        assert body["id"].startswith("user-") and body["dof"] == 2
        assert any("missing.stl" in w and "drawn without" in w for w in body["warnings"]), body["warnings"]
        assert body["chain"]["tips"] == ["l2", "finger"]  # a tree: both leaves offered as tips
        robot = c.app.state.registry.get(body["id"])
    meshes = [g.meshPath for g in robot.visual_model.geometryObjects]
    assert [m.rsplit("/", 2)[-2:] for m in meshes] == [
        ["meshes", "base.stl"],
        ["meshes", "arm.obj"],
        ["meshes", "hand.dae"],
    ]
    assert all(m.startswith(str(tmp_path / "data")) for m in meshes), meshes  # kept in the data folder
    from app.viewer.geometry import robot_pieces

    faces = sorted(len(p.mesh.faces) for p in robot_pieces(robot))
    assert faces == [12, 64, 80]  # the box, the cylinder of 16 sections, icosphere(1) as made above


def test_same_definition_same_id_and_a_repost_gives_the_same_body(tmp_path, files):
    with app_client(tmp_path) as c:
        first = post_zip(c, zipped(files)).json()
        again = post_zip(c, zipped(files))
        assert again.status_code == 201 and again.json() == first
        # the folder's files (as a browser sends a dropped folder) are the same package
        parts = [("file", (name, data, "application/octet-stream")) for name, data in files.items()]
        folder = c.post("/api/robots", files=parts)
        assert folder.status_code == 201 and folder.json()["id"] == first["id"]
        # its contents zipped without the package folder: the same package again
        inner = {k.split("/", 1)[1]: v for k, v in files.items()}
        assert post_zip(c, zipped(inner)).json()["id"] == first["id"]
        # another tip is another robot
        other = post_zip(c, zipped(files), tip="finger").json()
        assert other["id"] != first["id"] and other["chain"]["tip"] == "finger"
        dh = {"dh": {"name": "one", "links": [{"joint": "revolute", "a": 1, "alpha": 0, "d": 0, "mass": 1}]}}
        a, b = c.post("/api/robots", json=dh).json(), c.post("/api/robots", json=dh).json()
        assert a["id"] == b["id"] == package.definition_id({"kind": "dh", "dh": dh["dh"]})
        urdf = {"urdf": URDF}
        assert c.post("/api/robots", json=urdf).json()["id"] == c.post("/api/robots", json=urdf).json()["id"]


def test_a_link_works_after_a_restart_and_robots_load_lazily(tmp_path, files):
    with app_client(tmp_path) as c:
        rid = post_zip(c, zipped(files)).json()["id"]
        dh_id = c.post("/api/robots", json={"dh": {"links": [{"joint": "prismatic", "mass": 2.0}]}}).json()[
            "id"
        ]
        tau = c.post(f"/api/robots/{rid}/dynamics", json=STATE).json()["tau"]
    with app_client(tmp_path) as c:  # a new server on the same data folder
        registry = c.app.state.registry
        assert registry.store.ids() == [rid, dh_id] and not registry._user  # nothing built yet
        r = c.get(f"/api/robots/{rid}")
        assert r.status_code == 200 and r.json()["id"] == rid
        assert c.post(f"/api/robots/{rid}/dynamics", json=STATE).json()["tau"] == tau
        assert c.post("/api/sessions", json={"robot": dh_id}).status_code == 201
        assert c.get("/api/robots/user-000000000000").status_code == 404


def test_download_and_upload_elsewhere_gives_the_same_robot(tmp_path, files):
    with app_client(tmp_path, "a") as a:
        first = post_zip(a, zipped(files), tip="finger", locked='{"j2": 0.4}').json()
        rid = first["id"]
        dl = a.get(f"/api/robots/{rid}/download")
        assert dl.status_code == 200 and dl.headers["content-type"] == "application/zip"
        assert f'filename="{rid}.zip"' in dl.headers["content-disposition"]
        dh_id = a.post(
            "/api/robots", json={"dh": {"links": [{"joint": "revolute", "a": 0.5, "mass": 1}]}}
        ).json()
        dh_file = a.get(f"/api/robots/{dh_id['id']}/download")
        assert dh_file.headers["content-type"] == "application/json"
        assert a.get("/api/robots/lecture-2link/download").status_code == 404
    names = zipfile.ZipFile(io.BytesIO(dl.content)).namelist()
    assert sorted(names) == sorted(
        ["robodyn-robot.json", "urdf/mine.urdf", "meshes/base.stl", "meshes/arm.obj", "meshes/hand.dae"]
    )
    with app_client(tmp_path, "b") as b:
        moved = post_zip(b, dl.content).json()
        assert moved["id"] == rid and moved["chain"] == first["chain"]
        r = b.post("/api/robots", files={"file": ("x.json", dh_file.content, "application/json")})
        assert r.json()["id"] == dh_id["id"]
        state = {"q": [0.2, -0.3], "qd": [0.3, 0.5], "qdd": [0.7, -0.2]}
        tau = b.post(f"/api/robots/{rid}/dynamics", json=state).json()["tau"]
    # the oracle: pinocchio on the same URDF with j2 locked at 0.4 rad (the chain is j1 → j3 → finger)
    import pinocchio as pin

    model = pin.buildModelFromXML(URDF)
    jid = model.getJointId("j2")
    q0 = pin.neutral(model)
    i = model.joints[jid].idx_q  # j2 is continuous: pinocchio's q holds (cos θ, sin θ)
    q0[i : i + 2] = np.cos(0.4), np.sin(0.4)
    reduced = pin.buildReducedModel(model, [jid], q0)
    expected = pin.rnea(reduced, reduced.createData(), *(np.array(state[k]) for k in ("q", "qd", "qdd")))
    assert tau == pytest.approx(expected.tolist(), abs=1e-9)


def test_an_unreadable_mesh_or_one_outside_the_upload_never_refuses_the_robot(tmp_path):
    urdf = URDF.replace("../meshes/arm.obj", "../../../../etc/passwd")
    files = {"urdf/mine.urdf": urdf.encode(), **mesh_files()}
    files["meshes/base.stl"] = b"solid nothing\nthis is not a mesh\n"
    with app_client(tmp_path) as c:
        r = post_zip(c, zipped(files))
        assert r.status_code == 201, r.text
        warnings = " ".join(r.json()["warnings"])
        assert "base.stl" in warnings and "cannot be read" in warnings
        assert "etc/passwd" in warnings and "not found in the upload" in warnings
        robot = c.app.state.registry.get(r.json()["id"])
    assert [g.meshPath.rsplit("/", 1)[-1] for g in robot.visual_model.geometryObjects] == ["hand.dae"]


def test_a_refused_package_leaves_nothing_in_the_data_folder(tmp_path):
    bad = URDF.replace('<mass value="1.5"/>', '<mass value="-1.5"/>')
    with app_client(tmp_path) as c:
        r = post_zip(c, zipped({"urdf/mine.urdf": bad.encode(), **mesh_files()}))
        assert r.status_code == 422 and "l1" in r.json()["detail"]
    data = tmp_path / "data"
    assert not any((data / "blobs").rglob("*.*")) and not any((data / "blobs").rglob("??/*"))
    assert not any((data / "packages").iterdir())


def test_over_the_triangle_budget_the_largest_meshes_are_dropped(tmp_path, files, monkeypatch):
    monkeypatch.setattr(package, "MAX_TRIANGLES", 100)
    with app_client(tmp_path) as c:
        r = post_zip(c, zipped(files))
        assert r.status_code == 201
        assert any("hand.dae" in w and "triangles" in w for w in r.json()["warnings"]), r.json()["warnings"]
        robot = c.app.state.registry.get(r.json()["id"])
    kept = [g.meshPath.rsplit("/", 1)[-1] for g in robot.visual_model.geometryObjects]
    assert kept == ["base.stl", "arm.obj"]  # 12 + 64 triangles ≤ 100; the sphere's 80 dropped


def _zip_with(entries) -> bytes:
    buf = io.BytesIO()
    with zipfile.ZipFile(buf, "w", zipfile.ZIP_DEFLATED) as zf:
        for info, data in entries:
            zf.writestr(info, data)
    return buf.getvalue()


def _symlink(name: str, target: str):
    info = zipfile.ZipInfo(name)
    info.external_attr = (stat.S_IFLNK | 0o777) << 16
    return info, target


@pytest.mark.parametrize(
    "data, status, message",
    [
        (b"PK\x03\x04 not really a zip", 422, "not a zip archive"),
        (b"just some bytes", 422, "not a zip archive"),
        (_zip_with([("/etc/robot.urdf", URDF)]), 422, "absolute path"),
        (_zip_with([("C:/robot.urdf", URDF)]), 422, "absolute path"),
        (_zip_with([("pkg/../../robot.urdf", URDF)]), 422, "leaves its folder"),
        (_zip_with([("robot.urdf", URDF), _symlink("meshes/base.stl", "/etc/passwd")]), 422, "symbolic link"),
        (_zip_with([(f"f{k}.txt", b"") for k in range(package.MAX_FILES + 1)]), 413, "at most 2000"),
        (_zip_with([("readme.txt", b"hi")]), 422, "no .urdf file"),
        (_zip_with([("robot.urdf.xacro", b"<robot/>")]), 422, "expand the .xacro"),
        (_zip_with([("a.urdf", URDF), ("b.urdf", URDF)]), 422, "name one as 'urdf_path'"),
        (_zip_with([("robot.urdf", b"\xff\xfe not utf-8")]), 422, "not UTF-8"),
    ],
)
def test_bad_archives_get_a_clear_4xx(tmp_path, data, status, message):
    with app_client(tmp_path) as c:
        r = post_zip(c, data)
        assert r.status_code == status, r.text
        assert message in r.json()["detail"]
        assert (
            c.post("/api/robots", content=data, headers={"content-type": "application/zip"}).status_code
            == status
        )


def test_a_zip_bomb_is_stopped_while_inflating(tmp_path, monkeypatch):
    monkeypatch.setattr(package, "MAX_UNPACKED_BYTES", 1_000_000)
    bomb = _zip_with([("robot.urdf", URDF), ("meshes/big.stl", b"\0" * 3_000_000)])
    assert len(bomb) < 20_000
    with app_client(tmp_path) as c:
        r = post_zip(c, bomb)
    assert r.status_code == 413 and "unpacks to more than" in r.json()["detail"]


def test_the_upload_body_bound_and_the_json_form_bound(tmp_path, monkeypatch):
    with app_client(tmp_path) as c:
        big = b"0" * (package.MAX_ARCHIVE_BYTES + 2_000_000)
        r = c.post("/api/robots", content=big, headers={"content-type": "application/zip"})
        assert r.status_code == 413
        r = c.post(
            "/api/robots",
            content=b'{"urdf": "' + b"x" * 4_100_000 + b'"}',
            headers={"content-type": "application/json"},
        )
        assert r.status_code == 413  # the JSON form keeps the 4 MB bound of every body
        assert c.post("/api/robots", files={"other": ("a.txt", b"x")}).status_code == 422
        r = post_zip(c, zipped({"r.urdf": URDF.encode()}), locked="[1, 2]")
        assert r.status_code == 422 and "'locked' must be a JSON object" in r.json()["detail"]


def test_a_get_answers_during_a_heavy_upload(tmp_path):
    """Mesh loading runs in the worker pool: the event loop answers meanwhile (bench/ has the figure)."""
    sphere = trimesh.creation.icosphere(subdivisions=5, radius=0.1)  # 20 480 triangles
    files = {"robot.urdf": URDF.encode(), **mesh_files()}
    files["meshes/hand.dae"] = sphere.export(file_type="dae")
    files["meshes/arm.obj"] = sphere.export(file_type="obj")
    data = zipped(files)
    with app_client(tmp_path) as c:
        c.get("/api/robots")
        done = threading.Event()
        result = {}

        def upload():
            result["r"] = post_zip(c, data)
            done.set()

        threading.Thread(target=upload, daemon=True).start()
        worst, n = 0.0, 0
        while not done.is_set() or n == 0:
            t = time.perf_counter()
            assert c.get("/api/robots").status_code == 200
            worst, n = max(worst, time.perf_counter() - t), n + 1
            time.sleep(0.02)
        assert result["r"].status_code == 201, result["r"].text
    assert worst < 1.0, f"a GET took {worst:.3f} s during the upload ({n} GETs)"


def test_the_catalog_lists_example_robot_data_arms_loaded_on_first_use(tmp_path):
    share = example_robot_data_share()
    for e in catalog.CATALOG:
        robot = robot_from_urdf(
            e.id,
            path=share / "example-robot-data/robots" / e.urdf,
            tip=e.tip,
            package_dirs=[str(share)],
            with_visuals=False,
        )
        assert robot.dof == e.dof, e
    with app_client(tmp_path) as c:
        listed = c.get("/api/robots/catalog").json()
        assert {x["id"] for x in listed} >= {
            "erd-ur3",
            "erd-ur10",
            "erd-xarm7",
            "erd-z1",
            "erd-so100",
            "erd-kinova",
        }
        assert "erd-ur3" not in {x["id"] for x in c.get("/api/robots").json()}  # not built at start
        r = c.get("/api/robots/erd-ur3")
        assert r.status_code == 200 and r.json()["dof"] == 6 and r.json()["name"] == "UR3"
        assert c.post("/api/sessions", json={"robot": "erd-xarm7"}).status_code == 201
        assert c.get("/api/robots/erd-nothing").status_code == 404


def test_the_3d_view_frames_an_uploaded_robot_whose_joints_lie_in_a_horizontal_plane(tmp_path, files):
    """The upload's joint origins all lie at z = 0 (j2 turns about its own origin): the camera's iso
    preset must still be finite (it was NaN: the plane's normal is the up direction)."""
    from app.viewer import camera

    with app_client(tmp_path) as c:
        robot = c.app.state.registry.get(post_zip(c, zipped(files)).json()["id"])
    for preset in camera.PRESETS:
        view = camera.view_for(robot, preset)
        assert all(np.all(np.isfinite(v)) for v in view.values()), (preset, view)
