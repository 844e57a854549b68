"""Access and the browser's guards (issue 12, findings 4, 6, 9): the course key, the lecturer key, the Host
check against DNS rebinding, and the security headers of every page."""

from __future__ import annotations

import argparse
import re

import pytest
from fastapi.testclient import TestClient
from starlette.websockets import WebSocketDisconnect

from app.api import create_app
from app.api.access import COURSE_COOKIE, LECTURER_COOKIE, Access
from app.api.security import APP_CSP, hostname
from app.api.settings import Settings
from app.cli import course_hosts

COURSE = Settings(
    host="0.0.0.0",  # bound beyond loopback: course mode without being asked
    viewer=False,
    course_key="abcd-efgh-jkmn",
    lecturer_key="lect-urer-pppp-qqqq",
    allowed_hosts=["lab.example.edu"],
)
DH = {
    "dh": {
        "name": "one link",
        "links": [
            {
                "name": "l1",
                "joint": "revolute",
                "a": 1.0,
                "alpha": 0.0,
                "d": 0.0,
                "mass": 1.0,
                "com": [-0.5, 0.0, 0.0],
                "inertia": [[0.01, 0, 0], [0, 0.01, 0], [0, 0, 0.01]],
            }
        ],
    }
}


@pytest.fixture(scope="module")
def course_app():
    return create_app(COURSE)


@pytest.fixture
def student(course_app):
    with TestClient(course_app, base_url="http://lab.example.edu") as c:
        yield c


@pytest.fixture(scope="module")
def local():
    with TestClient(create_app(Settings(viewer=True))) as c:
        yield c


# --- finding 4: a course server needs the course key ----------------------------------------------------


def test_a_server_bound_beyond_loopback_is_in_course_mode():
    assert Access.from_settings(Settings(host="0.0.0.0")).course
    assert Access.from_settings(Settings(host="10.1.2.3")).course
    assert not Access.from_settings(Settings(host="127.0.0.1")).course
    assert not Access.from_settings(Settings(host="::1")).course
    assert Access.from_settings(Settings(host="127.0.0.1", course=True)).course  # e.g. behind nginx
    a, b = Access.from_settings(Settings(host="0.0.0.0")), Access.from_settings(Settings(host="0.0.0.0"))
    assert a.course_key != b.course_key and len(a.course_key) >= 14, "generated keys are random"


def test_the_course_key_can_come_from_the_environment(monkeypatch):
    monkeypatch.setenv("ROBODYN_COURSE_KEY", "from-env-key")
    monkeypatch.setenv("ROBODYN_LECTURER_KEY", "lecturer-env")
    a = Access.from_settings(Settings(host="0.0.0.0"))
    assert (a.course_key, a.lecturer_key) == ("from-env-key", "lecturer-env")


def test_without_the_key_pages_redirect_and_the_api_and_sockets_refuse(student):
    for page in ("/", "/lab/panda", "/compare", "/lessons", "/docs"):
        r = student.get(page, follow_redirects=False)
        assert r.status_code == 303, page
        assert r.headers["location"].startswith("/join?next=")
    for url in ("/api/robots", "/api/lessons", "/openapi.json"):
        r = student.get(url)
        assert r.status_code == 401 and "course key" in r.json()["detail"], url
    r = student.post("/api/sessions", json={"robot": "pendulum"})
    assert r.status_code == 401
    with pytest.raises(WebSocketDisconnect) as err:
        with student.websocket_connect("/api/sessions/whatever/ws") as ws:
            ws.receive_text()
    assert err.value.code == 4401
    # a session's viewer needs no cookie (the lab may load it from the other loopback name) but its token
    with pytest.raises(WebSocketDisconnect) as err:
        with student.websocket_connect("/viser/s/whatever?token=x") as ws:
            ws.receive_text()
    assert err.value.code in (4403, 4404)
    join = student.get("/join")  # the join page and its script are open
    assert join.status_code == 200 and 'id="join-key"' in join.text
    assert student.get("/static/js/join.js").status_code == 200


def test_the_join_page_sets_an_httponly_strict_cookie(student):
    assert student.post("/api/join", json={"key": "wrong"}).status_code == 403
    assert student.get("/api/robots").status_code == 401
    r = student.post("/api/join", json={"key": " ABCD-efgh-jkmn "})  # as typed: spaces, capitals
    assert r.status_code == 200 and r.json() == {"role": "student"}
    cookie = r.headers["set-cookie"]
    assert cookie.startswith(f"{COURSE_COOKIE}=") and "HttpOnly" in cookie and "SameSite=Strict" in cookie
    assert "abcd-efgh-jkmn" not in cookie, "the cookie is not the key itself"
    assert student.get("/api/robots").status_code == 200
    assert student.get("/").status_code == 200
    info = student.post("/api/sessions", json={"robot": "pendulum"}).json()
    jar = {"cookie": f"{COURSE_COOKIE}={student.cookies[COURSE_COOKIE]}"}  # as a browser sends it
    with student.websocket_connect(info["ws"], headers=jar) as ws:
        ws.send_text('{"type": "state", "seq": 1, "q": [0.1], "qd": [0], "qdd": [0]}')
        assert '"dynamics"' in ws.receive_text()


def test_the_join_link_sets_the_cookie_and_goes_on(student):
    r = student.get("/join?key=abcd-efgh-jkmn&next=/compare", follow_redirects=False)
    assert r.status_code == 303 and r.headers["location"] == "/compare"
    assert "HttpOnly" in r.headers["set-cookie"]
    assert student.get("/compare").status_code == 200
    bad = student.get("/join?key=nope&next=/compare", follow_redirects=False)
    assert bad.status_code == 303 and "wrong=1" in bad.headers["location"]


def test_the_join_link_never_sends_a_student_elsewhere(student):
    for target in ("//evil.example/", "https://evil.example/", "/\\evil.example"):
        r = student.get("/join", params={"key": "abcd-efgh-jkmn", "next": target}, follow_redirects=False)
        assert r.headers["location"] == "/", target


def test_guessing_the_key_is_bounded_per_address(course_app):
    with TestClient(course_app, base_url="http://lab.example.edu", client=("10.9.9.9", 1)) as guesser:
        codes = [guesser.post("/api/join", json={"key": f"guess-{k}"}).status_code for k in range(12)]
        assert codes == [403] * 10 + [429] * 2
        assert guesser.post("/api/join", json={"key": "abcd-efgh-jkmn"}).status_code == 429, (
            "not even the key"
        )
        assert guesser.get("/join?key=abcd-efgh-jkmn", follow_redirects=False).status_code == 429
    with TestClient(course_app, base_url="http://lab.example.edu", client=("10.9.9.8", 1)) as other:
        assert other.post("/api/join", json={"key": "abcd-efgh-jkmn"}).status_code == 200


def test_tools_may_send_the_key_as_a_header(student):
    assert student.get("/api/robots", headers={"X-Course-Key": "abcd-efgh-jkmn"}).status_code == 200
    assert student.get("/api/robots", headers={"X-Course-Key": "abcd"}).status_code == 401


def test_adding_to_the_shared_library_needs_the_lecturer_key(student):
    student.post("/api/join", json={"key": "abcd-efgh-jkmn"})
    r = student.post("/api/robots", json=DH)
    assert r.status_code == 403 and "lecturer key" in r.json()["detail"]
    assert (
        student.post("/api/robots", json=DH, headers={"X-Lecturer-Key": "lect-urer-pppp-qqqq"}).status_code
        == 201
    )
    r = student.post("/api/join", json={"key": "lect-urer-pppp-qqqq"})
    assert r.json() == {"role": "lecturer"}
    assert any(c.startswith(f"{LECTURER_COOKIE}=") for c in r.headers.get_list("set-cookie"))
    assert student.post("/api/robots", json=DH).status_code == 201


def test_on_loopback_no_key_is_needed(local):
    assert local.get("/api/robots").status_code == 200
    assert local.get("/").status_code == 200
    assert local.post("/api/robots", json=DH).status_code == 201
    assert local.get("/join?next=/compare", follow_redirects=False).headers["location"] == "/compare"


def test_the_command_line_knows_the_machines_names_for_a_wildcard_bind(monkeypatch):
    monkeypatch.setenv("ROBODYN_ALLOWED_HOSTS", "lab.example.edu, 10.0.0.5")
    args = argparse.Namespace(host="0.0.0.0", allowed_host=["robodyn.uni.example"])
    hosts = course_hosts(args)
    assert {"robodyn.uni.example", "lab.example.edu", "10.0.0.5"} <= set(hosts)
    assert len(hosts) > 3, "and this machine's own names"


# --- finding 6: DNS rebinding ---------------------------------------------------------------------------


def test_hostname():
    assert hostname("Evil.Example:80") == "evil.example"
    assert hostname("[::1]:8000") == "::1"


def test_a_foreign_host_header_is_refused_on_http_and_both_sockets(local):
    """A page on evil.example whose name now resolves to 127.0.0.1 sends Host: evil.example and a
    matching Origin: both are 'consistent', and both must be refused."""
    info = local.post("/api/sessions", json={"robot": "lecture-2link"}).json()
    evil = {"host": "evil.example:8000", "origin": "http://evil.example:8000"}
    r = local.get("/api/robots", headers=evil)
    assert r.status_code == 421 and "evil.example" in r.json()["detail"]
    assert local.post("/api/sessions", json={"robot": "pendulum"}, headers=evil).status_code == 421
    assert local.get("/", headers={"host": "evil.example"}).status_code == 421
    for path in (info["ws"], info["viewer"].rstrip("/")):
        with pytest.raises(WebSocketDisconnect) as err:
            with local.websocket_connect(path, headers=evil) as ws:
                ws.receive_text()
        assert err.value.code == 4403, path


def test_loopback_names_and_the_configured_names_pass(local, student):
    for host in ("127.0.0.1:8000", "localhost:8000", "[::1]:8000", "localhost"):
        assert local.get("/api/robots", headers={"host": host}).status_code == 200, host
    student.post("/api/join", json={"key": "abcd-efgh-jkmn"})
    assert student.get("/api/robots").status_code == 200  # Host: lab.example.edu, configured
    assert student.get("/api/robots", headers={"host": "other.example"}).status_code == 421


def test_a_cross_origin_post_is_refused(local):
    r = local.post("/api/sessions", json={"robot": "pendulum"}, headers={"origin": "http://evil.example"})
    assert r.status_code == 403
    ok = local.post("/api/sessions", json={"robot": "pendulum"}, headers={"origin": "http://testserver"})
    assert ok.status_code == 201


# --- finding 9: security headers ------------------------------------------------------------------------


def _directives(csp: str) -> dict[str, list[str]]:
    return {d.split()[0]: d.split()[1:] for d in (x.strip() for x in csp.split(";")) if d}


def test_every_page_carries_the_security_headers(local):
    info = local.post("/api/sessions", json={"robot": "lecture-2link"}).json()
    lesson = local.get("/api/lessons").json()[0]["id"]
    for url in (
        "/",
        "/lab/panda",
        "/compare",
        "/lessons",
        f"/lessons/{lesson}",
        "/static/js/lab.js",
        "/api/robots",
    ):
        r = local.get(url)
        assert r.status_code == 200, url
        assert r.headers["x-content-type-options"] == "nosniff", url
        csp = _directives(r.headers["content-security-policy"])
        assert csp["frame-ancestors"] == ["'self'"], url
        assert csp["script-src"] == ["'self'"], f"{url}: no inline scripts on the app's pages"
        assert csp["object-src"] == ["'none'"]
    viewer = local.get(info["viewer"])
    ancestors = _directives(viewer.headers["content-security-policy"])["frame-ancestors"]
    assert ancestors[0] == "'self'" and all("localhost" in a or "127.0.0.1" in a for a in ancestors[1:])
    assert viewer.headers["x-content-type-options"] == "nosniff"
    assert local.get("/api/robots/nope").headers["x-content-type-options"] == "nosniff"  # errors too


def test_the_pages_have_no_inline_scripts_or_handlers(local):
    """What the CSP forbids is not there: every <script> has a src (or is JSON data), no on…= handlers."""
    lesson = local.get("/api/lessons").json()[0]["id"]
    for url in ("/", "/lab/panda", "/compare", "/lessons", f"/lessons/{lesson}"):
        html = local.get(url).text
        for tag in re.findall(r"<script\b[^>]*>", html):
            assert "src=" in tag or 'type="application/json"' in tag, (url, tag)
        assert not re.search(r"\son[a-z]+\s*=", html), url
    assert "'unsafe-inline'" not in _directives(APP_CSP)["script-src"]


# --- finding 9: mesh references stay inside the robot folders -------------------------------------------


def test_mesh_references_cannot_reach_the_rest_of_the_share_folder(local):
    """The installed share folder holds more than robots (other packages' files, docs): an uploaded URDF
    may name meshes of the robot folders only; anything else there is dropped with a warning."""
    from app.dynamics.urdf import example_robot_data_share

    share = example_robot_data_share()
    outside = sorted(p for p in share.rglob("package.xml") if "robots" not in p.parts)
    assert outside, "the share folder has files outside the robot folders"
    good = "package://example-robot-data/robots/panda_description/meshes/visual/link0.dae"
    refs = [good, *(f"package://{p.relative_to(share)}" for p in outside[:3])]
    vis = '<visual><geometry><mesh filename="{}"/></geometry></visual>'
    urdf = (
        '<robot name="r"><link name="base"/><link name="l1">'
        + "".join(vis.format(r) for r in refs)
        + "</link>"
        '<joint name="j1" type="revolute"><parent link="base"/><child link="l1"/><axis xyz="0 0 1"/>'
        '<limit lower="-1" upper="1" effort="1" velocity="1"/></joint></robot>'
    )
    urdf = urdf.replace(
        '<link name="l1">',
        '<link name="l1"><inertial><mass value="1"/>'
        '<inertia ixx="0.1" iyy="0.1" izz="0.1" ixy="0" ixz="0" iyz="0"/></inertial>',
    )
    r = local.post("/api/robots", json={"urdf": urdf})
    assert r.status_code == 201, r.text
    robot = local.app.state.registry.get(r.json()["id"])
    paths = [g.meshPath for g in robot.visual_model.geometryObjects]
    assert len(paths) == 1 and "panda_description" in paths[0], paths
    assert any(f"{len(refs) - 1} mesh(es)" in w for w in robot.meta["warnings"]), robot.meta["warnings"]
