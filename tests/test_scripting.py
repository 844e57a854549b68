"""app.scripting (the Python API for scripts and notebooks) against the HTTP API, the meshcat view
(server on loopback only, overlays from app.viewer.overlays) and the offline HTML export."""

from __future__ import annotations

import importlib.util
import json
import re
import socket
import sys
from pathlib import Path

import numpy as np
import psutil
import pytest
from fastapi.testclient import TestClient

import app.check as cli
import app.scripting as rd
from app.api.app import create_app
from app.api.settings import Settings
from app.check import CheckError
from app.viewer import meshcat_view, overlays

STATE = {"q": [0.3, -0.4, 0.2, 0.1, 0.5, -0.2], "qd": [0.5, -0.3, 0.2, 0.1, -0.4, 0.3], "qdd": [0.2] * 6}


@pytest.fixture(scope="module")
def client():
    with TestClient(create_app(Settings(viewer=False))) as c:
        yield c


@pytest.mark.parametrize("rid", ["puma560", "stanford-arm", "ur5"])
def test_dynamics_and_trace_are_the_apis_numbers(client, rid):
    robot = rd.load_robot(rid)
    body = {**STATE, "tool_load": {"force": [1.0, -2.0, 0.5], "moment": [0.1, 0.0, 0.2]}}
    api = client.post(f"/api/robots/{rid}/dynamics", json=body).json()
    mine = rd.dynamics(
        robot, STATE["q"], STATE["qd"], STATE["qdd"], f_N=[1.0, -2.0, 0.5], n_N=[0.1, 0.0, 0.2]
    )
    for key in ("tau", "inertial", "coriolis", "gravity", "friction", "tool"):
        assert np.abs(np.array(api[key]) - getattr(mine, key)).max() <= 1e-12, key
    assert np.abs(np.array(api["mass_matrix"]) - mine.mass_matrix).max() <= 1e-12
    ref = client.post(f"/api/robots/{rid}/rnea", json=STATE).json()
    ne = rd.newton_euler(robot, STATE["q"], STATE["qd"], STATE["qdd"])
    assert np.abs(np.array(ref["tau"]) - ne.tau).max() <= 1e-12
    for step in ref["steps"]:
        i = step["index"]
        for key, val in step["quantities"].items():
            mine_v = ne[key][i - 1] if step["pass"] == "forward" else ne[key][i]
            assert np.abs(np.array(val) - mine_v).max() <= 1e-12, (step["pass"], i, key)
    csv = client.post(f"/api/robots/{rid}/rnea/export?format=csv", json=STATE).text
    assert ne.to_csv() == csv
    assert len(ne.records()) == len(csv.splitlines()) - 1
    fd = client.post(
        f"/api/robots/{rid}/forward-dynamics", json={"q": STATE["q"], "qd": STATE["qd"], "tau": [1.0] * 6}
    )
    qdd = rd.forward_dynamics(robot, STATE["q"], STATE["qd"], [1.0] * 6)
    assert np.abs(np.array(fd.json()["qdd"]) - qdd).max() <= 1e-12


def test_bad_input_names_the_field():
    arm = rd.load_robot("lecture-2link")
    with pytest.raises(ValueError, match="qd"):
        rd.dynamics(arm, [0.0, 0.0], [0.0], [0.0, 0.0])
    with pytest.raises(KeyError, match="lecture-2link"):
        rd.load_robot("no-such-robot")
    with pytest.raises(KeyError, match="omega"):
        rd.newton_euler(arm, [0.0, 0.0])["nonsense"]


def _listening(pid: int) -> list[tuple[str, int]]:
    proc = psutil.Process(pid)
    return [c.laddr for c in proc.net_connections(kind="inet") if c.status == psutil.CONN_LISTEN]


def test_meshcat_server_listens_on_loopback_only():
    server = meshcat_view.start_server(shared=False)
    try:
        socks = _listening(server.proc.pid)
        assert len(socks) >= 2, socks  # the ZMQ socket and the web server
        assert all(addr.ip == "127.0.0.1" for addr in socks), socks
        web_port = int(re.search(r":(\d+)/", server.web_url).group(1))
        assert ("127.0.0.1", web_port) in [(a.ip, a.port) for a in socks]
        assert server.zmq_url.startswith("tcp://127.0.0.1:") and server.web_url.startswith(
            "http://127.0.0.1:"
        )
        others = [
            a.address
            for addrs in psutil.net_if_addrs().values()
            for a in addrs
            if a.family == socket.AF_INET and not a.address.startswith("127.")
        ]
        for ip in others:  # not reachable through the machine's other addresses
            with socket.socket() as s:
                s.settimeout(1.0)
                assert s.connect_ex((ip, web_port)) != 0, ip
    finally:
        server.stop()


def test_live_view_draws_the_shared_overlays_and_moves():
    arm = rd.load_robot("planar-3r")
    view = rd.show(arm, {"q": [0.3, 0.2, -0.1], "qd": [0.5, 0.0, 0.0], "qdd": [0.0] * 3})
    assert "127.0.0.1" in view.html()
    before = view.viz.data.oMi[3].translation.copy()
    view.update(q=[0.8, -0.2, 0.4])
    assert np.abs(view.viz.data.oMi[3].translation - before).max() > 1e-3
    # the heads sit where overlays.torque_arcs puts them (no second implementation)
    R = np.array([m.rotation for m in view.viz.data.oMi])
    t = np.array([m.translation for m in view.viz.data.oMi])
    axes = overlays.joint_axes(view.layout, R, t)
    d = rd.dynamics(arm, view.state)
    arcs = overlays.torque_arcs(view.layout, axes, {"gravity": d.gravity}, shown={"gravity"})
    assert arcs.visible[overlays.PART_ORDER.index("gravity")]


def test_static_export_is_self_contained(tmp_path):
    arm = rd.load_robot("lecture-2link")
    html = rd.export_html(arm, tmp_path / "arm.html", state={"q": [0.3, 0.2]})
    assert (tmp_path / "arm.html").read_text(encoding="utf-8") == html
    assert "<script src" not in html and "<link" not in html and "MeshCat.Viewer" in html
    run = rd.simulate(arm, [0.3, 0.2], [0.0, 0.0], 0.2, every=20)
    anim = rd.export_html(arm, trajectory=run)
    assert anim.count("handle_command_bytearray") > html.count("handle_command_bytearray")


def test_the_export_route_sends_one_html_file(client):
    r = client.post(
        "/api/robots/lecture-2link/export/html?kind=walk", json={"q": [0.3, 0.2], "qd": [0, 0], "qdd": [0, 0]}
    )
    assert r.status_code == 200 and r.headers["content-type"].startswith("text/html")
    assert 'filename="lecture-2link-walk.html"' in r.headers["content-disposition"]
    bad = client.post(
        "/api/robots/lecture-2link/export/html?kind=sim",
        json={"q": [0.3, 0.2], "qd": [0, 0], "qdd": [0, 0], "duration": 99},
    )
    assert bad.status_code == 422


# ------------------------------------------------------------------ check(exercise, function)

FIX = Path(__file__).parent / "fixtures" / "exercises"


def _module(path: Path):
    """Import a student's file as a notebook cell would define it (its folder on sys.path, like the
    CLI's runner)."""
    if str(path.parent) not in sys.path:
        sys.path.insert(0, str(path.parent))
    spec = importlib.util.spec_from_file_location(f"student_{path.stem}", path)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def _planted(tmp_path: Path, src: str, old: str, new: str, name: str) -> Path:
    text = (FIX / src).read_text()
    assert old in text
    (tmp_path / name).write_text(text.replace(old, new))
    return tmp_path / name


def _cli(capsys, exercise: str, path: Path) -> dict:
    cli.main([exercise, str(path), "--json"])
    return json.loads(capsys.readouterr().out)


def _planted_files(tmp_path):
    return [
        ("newton-euler", FIX / "newton_euler_planted_coupling.py", "newton_euler"),
        (
            "newton-euler",
            _planted(
                tmp_path,
                "newton_euler_ref.py",
                "nn = N + R @ nn + np.cross(u_c, F) + np.cross(u, Rf)",
                "nn = N + R @ nn + np.cross(u_c, F)",
                "ne_cut.py",
            ),
            "newton_euler",
        ),
        (
            "forward-step",
            _planted(
                tmp_path,
                "forward_step_ref.py",
                "+ 2 * np.cross(w_in, qd * e_z)",
                "+ np.cross(w_in, qd * e_z)",
                "step.py",
            ),
            "forward_step",
        ),
        ("cuboid", FIX / "cuboid_planted_sign.py", None),
        ("steiner", FIX / "steiner_planted_slide.py", "steiner"),
    ]


def test_notebook_check_names_the_same_first_wrong_step_as_the_cli(tmp_path, capsys):
    for exercise, path, fname in _planted_files(tmp_path):
        ref = _cli(capsys, exercise, path)
        mod = _module(path)
        given = vars(mod) if fname is None else getattr(mod, fname)
        res = rd.check(exercise, given)
        assert not ref["passed"] and not res.passed
        assert res.message == ref["message"], exercise
        assert res.where == ref["where"] and res.stepper == ref["stepper"], exercise
        if ref["stepper"]:
            assert "step=" in res.stepper_url and res.stepper_url in repr(res)
    ok = rd.check("newton-euler", _module(FIX / "newton_euler_ref.py").newton_euler)
    assert ok.passed and ok.cases == _cli(capsys, "newton-euler", FIX / "newton_euler_ref.py")["cases"]


def test_notebook_check_reports_unusable_functions():
    res = rd.check("steiner", lambda I_c, m, u_c: 1 / 0)
    assert not res.passed and "ZeroDivisionError" in res.message
    with pytest.raises(CheckError, match="cuboid_inertia_center"):
        rd.check("cuboid", lambda m, w, l, h: None)
    with pytest.raises(KeyError, match="newton-euler"):
        rd.check("nope", print)


def test_the_check_view_draws_the_students_vectors_beside_the_reference():
    mod = _module(FIX / "newton_euler_planted_coupling.py")
    res = rd.check("newton-euler", mod.newton_euler)
    mine = res.student_arrays()
    robot, q, qd, qdd, f_N, _ = res.failing_case()
    assert robot.id == res.where["robot"] == "puma560" and q.tolist() == res.where["q"]
    ref = rd.newton_euler(robot, q, qd, qdd, f_N=f_N)
    assert np.abs(mine["omegad"][1] - ref["omegad"][1]).max() > 1e-6  # the planted error, ²ω̇₂
    assert np.abs(mine["omega"] - ref["omega"]).max() < 1e-9
    view = res.view()
    assert {"reference-omegad-2", "yours-omegad-2"} <= set(view.vectors)
    assert not np.allclose(view.vectors["reference-omegad-2"][1], view.vectors["yours-omegad-2"][1])


def test_the_view_draws_a_newton_euler_step_and_follows_sliders():
    arm = rd.load_robot("lecture-2link")
    view = rd.show(arm, {"q": [0.3, 0.2], "qd": [1.0, 0.5], "qdd": [0.0, 0.0]}, live=False)
    drawn = view.step(2)  # forward pass, link 1, third quantity: ¹v̇₁
    assert [d["current"] for d in drawn.values()] == [False, False, True]
    assert set(view.vectors) == set(drawn)
    with pytest.raises(IndexError):
        view.step(999)
    widgets = pytest.importorskip("ipywidgets")
    box = view.sliders()
    assert isinstance(box, widgets.VBox) and len(box.children) == 2
    before = view.state.q.copy()
    box.children[1].value = -0.7
    assert view.state.q[1] == pytest.approx(-0.7) and view.state.q[0] == before[0]
