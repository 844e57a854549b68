"""A description package with its own STL, OBJ and DAE meshes, added through the start page (zip and
folder), shown in the lab's real 3D view with those meshes; the page shows the server's notes and
warnings, offers the tip links of a tree and a download; "More robots" lists example-robot-data arms."""

from __future__ import annotations

import base64
import io
import zipfile

import pytest
import trimesh

from .helpers import open_lab, settled
from .test_viewer import wait_scene

pytestmark = pytest.mark.browser

INERTIAL = (
    '<inertial><mass value="{m}"/><origin xyz="0.15 0 0"/>'
    '<inertia ixx="0.004" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial>'
)
URDF = f"""<robot name="upload_test_arm">
<link name="base"><visual><geometry><mesh filename="package://upload_test/meshes/base.stl"/></geometry>
  <material name="grey"><color rgba="0.5 0.5 0.55 1"/></material></visual></link>
<link name="arm">{INERTIAL.format(m=1.2)}
  <visual><origin xyz="0.15 0 0" rpy="0 1.5708 0"/>
    <geometry><mesh filename="../meshes/arm.obj"/></geometry></visual></link>
<link name="hand">{INERTIAL.format(m=0.5)}
  <visual><geometry><mesh filename="file:///home/student/ws/src/upload_test/meshes/hand.dae"/></geometry></visual>
  <visual><geometry><mesh filename="package://upload_test/meshes/camera.stl"/></geometry></visual></link>
<link name="sensor">{INERTIAL.format(m=0.1)}</link>
<joint name="shoulder" type="revolute"><parent link="base"/><child link="arm"/><origin xyz="0 0 0.05"/>
  <axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="20" velocity="3"/></joint>
<joint name="elbow" type="revolute"><parent link="arm"/><child link="hand"/><origin xyz="0.3 0 0"/>
  <axis xyz="0 1 0"/><limit lower="-2" upper="2" effort="10" velocity="3"/></joint>
<joint name="sensor_joint" type="revolute"><parent link="arm"/><child link="sensor"/>
  <origin xyz="0.1 0 0.05"/><axis xyz="1 0 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
</robot>"""


@pytest.fixture(scope="module")
def package_dir(tmp_path_factory):
    """upload_test/{urdf/arm.urdf, meshes/base.stl, arm.obj, hand.dae} (camera.stl is missing)."""
    root = tmp_path_factory.mktemp("pkg") / "upload_test"
    (root / "urdf").mkdir(parents=True)
    (root / "meshes").mkdir()
    (root / "urdf" / "arm.urdf").write_text(URDF)
    trimesh.creation.box(extents=(0.16, 0.16, 0.1)).export(root / "meshes" / "base.stl")
    trimesh.creation.cylinder(radius=0.035, height=0.3, sections=24).export(root / "meshes" / "arm.obj")
    trimesh.creation.icosphere(subdivisions=2, radius=0.05).export(root / "meshes" / "hand.dae")
    return root


def _zip(root) -> bytes:
    buf = io.BytesIO()
    with zipfile.ZipFile(buf, "w") as zf:
        for path in sorted(root.rglob("*")):
            if path.is_file():
                zf.write(path, f"{root.name}/{path.relative_to(root)}")
    return buf.getvalue()


def _expected(root) -> dict[str, tuple[int, int]]:
    """(vertices, faces) of each mesh file as trimesh reads it (what the viewer draws)."""
    out = {}
    for name in ("base.stl", "arm.obj", "hand.dae"):
        mesh = trimesh.load(root / "meshes" / name, force="mesh")
        out[name] = (len(mesh.vertices), len(mesh.faces))
    return out


def test_a_package_with_its_own_meshes_through_the_start_page(
    page, viewer_context, api, package_dir, shot, tmp_path
):
    zip_path = tmp_path / "upload_test.zip"
    zip_path.write_bytes(_zip(package_dir))
    page.goto("/?lang=en")
    page.locator("#robot-grid .robot-card").first.wait_for()
    page.click("#tab-package")
    page.set_input_files("#pkg-file", str(zip_path))
    assert "upload_test.zip" in page.locator("#pkg-info").inner_text()
    page.click("#add-submit")
    page.locator("#add-success").wait_for(state="visible")
    href = page.locator("#add-success a").get_attribute("href")
    rid = href.rsplit("/", 1)[-1]
    assert rid.startswith("user-")
    messages = page.locator("#add-messages li")
    warnings = [messages.nth(i).inner_text() for i in range(messages.count())]
    assert any("camera.stl" in w and "drawn without" in w for w in warnings), warnings
    assert any("tree" in w for w in warnings), "the note on the chosen chain is shown"
    # a tree: its leaves are offered as the tip; the default is the longest chain's end
    assert page.locator("#tip-row").is_visible()
    tips = page.locator("#tip-select option").all_inner_texts()
    assert sorted(tips) == ["hand", "sensor"] and page.locator("#tip-select").input_value() == "hand"
    shot(page, "added", full_page=True)
    # the same package as a folder (the folder picker) is the same robot
    page.set_input_files("#pkg-folder", str(package_dir))
    assert "4 files" in page.locator("#pkg-info").inner_text()
    page.click("#add-submit")
    page.wait_for_function(
        "(id) => document.querySelector('#add-success a')?.getAttribute('href') === `/lab/${id}`", arg=rid
    )
    # dropped on the drop zone (a DataTransfer holding the zip): the same robot again
    page.evaluate(
        """(b64) => {
            const bytes = Uint8Array.from(atob(b64), (c) => c.charCodeAt(0));
            const dt = new DataTransfer();
            dt.items.add(new File([bytes], "dropped.zip", { type: "application/zip" }));
            const zone = document.querySelector("#drop-zone");
            for (const type of ["dragenter", "dragover", "drop"]) {
                const init = { dataTransfer: dt, bubbles: true, cancelable: true };
                zone.dispatchEvent(new DragEvent(type, init));
            }
        }""",
        base64.b64encode(zip_path.read_bytes()).decode(),
    )
    page.wait_for_function("() => document.querySelector('#pkg-info').textContent.includes('dropped.zip')")
    page.click("#add-submit")
    page.wait_for_function(
        "(id) => document.querySelector('#add-busy').hidden && "
        "document.querySelector('#add-success a')?.getAttribute('href') === `/lab/${id}`",
        arg=rid,
    )
    # another tip: another robot, sent again with the choice
    page.select_option("#tip-select", "sensor")
    page.wait_for_function(
        "(id) => { const a = document.querySelector('#add-success a'); return a && !a.href.endsWith(id); }",
        arg=rid,
    )
    # "Your robots" offers the download: one zip with the manifest, the URDF and the meshes
    card = page.locator(f'#mine-grid .robot-card[data-robot="{rid}"]')
    with page.expect_download() as dl:
        card.locator(".download").click()
    names = zipfile.ZipFile(dl.value.path()).namelist()
    assert sorted(names) == [
        "meshes/arm.obj",
        "meshes/base.stl",
        "meshes/hand.dae",
        "robodyn-robot.json",
        "urdf/arm.urdf",
    ]
    assert not page.js_errors

    # the lab's real 3D view draws the package's own meshes
    lab = viewer_context.new_page()
    lab.set_viewport_size({"width": 1280, "height": 720})
    open_lab(lab, f"/lab/{rid}")
    sid = settled(lab)["session"]
    scene = wait_scene(api, sid, lambda s: s.get("connected") and s.get("meshes"))
    drawn = sorted((m["vertices"], m["faces"]) for m in scene["meshes"])
    assert drawn == sorted(_expected(package_dir).values()), scene["meshes"]
    fit = lab.locator('[data-view3d="fit"]')
    if fit.count():
        fit.click()  # frame the robot as drawn
    lab.wait_for_timeout(2000)  # let viser (software WebGL) draw before the screenshot
    shot(lab, "lab-3d")
    lab.close()


def test_more_robots_lists_the_catalog_and_opens_one(page, api):
    status, catalog = api("GET", "/api/robots/catalog")
    assert status == 200 and len(catalog) >= 8
    page.goto("/?lang=en")
    page.locator("#more-grid .robot-card").first.wait_for()
    assert page.locator("#more-grid .robot-card").count() == len(catalog)
    card = page.locator('#more-grid .robot-card[data-robot="erd-ur3"]')
    assert "UR3" in card.inner_text() and "6" in card.locator(".dof").inner_text()
    card.click()
    page.wait_for_url("**/lab/erd-ur3")
    hook = settled(page)
    assert hook["session"] and not page.js_errors
