"""Every HTTP route, called with real robot and lesson ids, sends what its OpenAPI schema declares.

The response models (app/api/responses.py) allow extra fields at run time so that nothing is ever
dropped silently; here every object schema is made strict (``additionalProperties: false``), so a field
that a route sends but its model does not declare fails this test. Errors are ``{"detail": string}``
with the status codes each route documents.
"""

from __future__ import annotations

import copy

import jsonschema
import pytest
from fastapi.testclient import TestClient

from app.api import create_app
from app.api.settings import Settings
from app.dynamics.library import robot_ids
from app.lessons.content import load_lessons

STATE = {"q": [0.3, -0.4], "qd": [0.5, 0.1], "qdd": [0.2, -0.3]}
DH_ROBOT = {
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
def client():
    with TestClient(create_app(Settings(viewer=False))) as c:
        yield c


@pytest.fixture(scope="module")
def openapi(client):
    return client.get("/openapi.json").json()


def _strict(schema):
    """A copy of a JSON schema in which every object with declared properties allows no others."""
    schema = copy.deepcopy(schema)

    def walk(node):
        if isinstance(node, dict):
            if "properties" in node and node.get("additionalProperties", True) is True:
                node["additionalProperties"] = False
            for v in node.values():
                walk(v)
        elif isinstance(node, list):
            for v in node:
                walk(v)

    walk(schema)
    return schema


def _route(openapi, method: str, url: str) -> tuple[str, dict]:
    """The OpenAPI path template that matches a concrete URL (``/api/robots/{robot_id}`` …)."""
    parts = url.split("?")[0].strip("/").split("/")
    for template, ops in openapi["paths"].items():
        t = template.strip("/").split("/")
        if (
            method in ops
            and len(t) == len(parts)
            and all(a == b or (a.startswith("{") and a.endswith("}")) for a, b in zip(t, parts, strict=True))
        ):
            # prefer literal segments (widgets/cuboid over {lesson_id}/…)
            literal = sum(a == b for a, b in zip(t, parts, strict=True))
            yield literal, template, ops[method]


def check(client, openapi, seen: set, method: str, url: str, status: int, **kw):
    """Call a route and validate its response against the schema declared for that status code."""
    r = getattr(client, method)(url, **kw)
    assert r.status_code == status, (url, r.status_code, r.text[:300])
    matches = sorted(_route(openapi, method, url), key=lambda m: -m[0])
    assert matches, f"{method.upper()} {url} is not in the OpenAPI schema"
    _, template, op = matches[0]
    seen.add((method, template))
    declared = op["responses"].get(str(status))
    assert declared is not None, f"{method.upper()} {template} does not document status {status}"
    if status == 204:
        assert r.content == b""
        return r
    content = declared.get("content", {})
    if "application/json" not in content:
        assert r.headers["content-type"].startswith(("text/", "application/")), r.headers
        return r
    schema = _strict({**content["application/json"]["schema"], "components": openapi["components"]})
    jsonschema.Draft202012Validator(schema).validate(r.json())
    return r


def test_every_route_sends_its_declared_model(client, openapi):
    seen: set = set()
    c = lambda *a, **kw: check(client, openapi, seen, *a, **kw)  # noqa: E731
    c("get", "/api/robots", 200)
    for rid in robot_ids():
        detail = c("get", f"/api/robots/{rid}", 200).json()
        n = detail["dof"]
        q = [0.5 * (j["lower"] + j["upper"]) for j in detail["joints"]]
        state = {"q": q, "qd": [0.1] * n, "qdd": [0.2] * n}
        c("post", f"/api/robots/{rid}/dynamics", 200, json=state)
        c("post", f"/api/robots/{rid}/rnea", 200, json=state)
        c("post", f"/api/robots/{rid}/rnea?detail=equations", 200, json=state)
        c(
            "post",
            f"/api/robots/{rid}/forward-dynamics",
            200,
            json={"q": q, "qd": [0.0] * n, "tau": [1.0] * n},
        )
    for fmt in ("csv", "json", "latex"):
        c("post", f"/api/robots/lecture-2link/rnea/export?format={fmt}", 200, json=STATE)
    for kind in ("state", "walk", "sim"):
        c("post", f"/api/robots/lecture-2link/export/html?kind={kind}", 200, json={**STATE, "duration": 0.2})
    user = c("post", "/api/robots", 201, json=DH_ROBOT).json()
    c("get", f"/api/robots/{user['id']}/download", 200)
    c("get", "/api/robots/catalog", 200)
    c("post", f"/api/robots/{user['id']}/dynamics", 200, json={"q": [0.1], "qd": [0.0], "qdd": [0.0]})
    c("post", "/api/robots/lecture-2link/lagrange", 200, json=STATE)
    c("post", "/api/robots/lecture-2link/trajectory", 200, json={"q0": [0, 0], "q1": [1, 1], "duration": 1})
    c("get", "/api/opcounts?n_max=3", 200)
    session = c("post", "/api/sessions", 201, json={"robot": "planar-3r"}).json()
    c("get", f"/api/sessions/{session['session']}/scene", 200)
    c("delete", f"/api/sessions/{session['session']}?token={session['token']}", 204)
    lessons = c("get", "/api/lessons", 200).json()
    assert [x["id"] for x in lessons] == [x.id for x in load_lessons()]
    for lesson in lessons:
        for lang in ("de", "en"):
            c("get", f"/api/lessons/{lesson['id']}?lang={lang}", 200)
        views = c("get", f"/api/lessons/{lesson['id']}/exercises?seed=contract", 200).json()
        for ex in views:
            c("get", f"/api/lessons/{lesson['id']}/exercises/{ex['id']}?seed=contract", 200)
            for body in ({"seed": "contract", "answer": {}}, {"seed": "contract", "give_up": True}):
                c("post", f"/api/lessons/{lesson['id']}/exercises/{ex['id']}/check", 200, json=body)
    c("post", "/api/lessons/widgets/cuboid", 200, json={})
    c("post", "/api/lessons/widgets/geometry", 200, json={"q": [0.1, 0.2]})
    c("post", "/api/lessons/widgets/mass-matrix", 200, json={"q": [0.1, 0.2], "qd": [0.3, 0.0]})
    c("get", "/api/lessons/widgets/opcounts?n_max=4", 200)
    c("post", "/api/lessons/symbolic/preview", 200, json={"text": "m2 a2^2/4", "symbols": ["m2", "a2"]})
    every = {(m, p) for p, ops in openapi["paths"].items() for m in ops}
    assert every - seen == set(), "routes without a contract check"


def test_errors_are_detail_strings_with_documented_codes(client, openapi):
    seen: set = set()
    c = lambda *a, **kw: check(client, openapi, seen, *a, **kw)  # noqa: E731
    for url in (
        "/api/robots/nope",
        "/api/lessons/nope",
        "/api/lessons/dynamic-model/exercises/nope?seed=a",
        "/api/sessions/nope/scene",
    ):
        r = c("get", url, 404)
        assert isinstance(r.json()["detail"], str) and r.json()["detail"]
    c("delete", "/api/sessions/nope", 404)
    c("post", "/api/sessions", 404, json={"robot": "nope"})
    c("post", "/api/robots/nope/dynamics", 404, json=STATE)
    bad = {**STATE, "q": [7e3, 0.0]}
    r = c("post", "/api/robots/lecture-2link/dynamics", 422, json=bad)
    assert "is outside the allowed range" in r.json()["detail"]
    c("post", "/api/robots/lecture-2link/rnea", 422, json={"q": [0.1]})  # pydantic's check, our message
    c("post", "/api/robots/lecture-2link/lagrange", 422, json={**STATE, "friction": [1, 1]})
    c("get", "/api/opcounts?n_max=99", 422)
    r = c("post", "/api/lessons/symbolic/preview", 422, json={"text": "__import__('os')", "symbols": ["m1"]})
    assert "_" in r.json()["detail"]
    c("post", "/api/robots", 422, json={"dh": {"links": "nope"}})
    big = {"urdf": "x" * 4_100_000}
    r = c(
        "post",
        "/api/robots",
        413,
        content=__import__("json").dumps(big),
        headers={"content-type": "application/json"},
    )
    assert "larger than" in r.json()["detail"]


def test_too_many_sessions_is_429():
    with TestClient(create_app(Settings(viewer=False, max_sessions=1))) as c:
        openapi = c.get("/openapi.json").json()
        seen: set = set()
        check(c, openapi, seen, "post", "/api/sessions", 201, json={"robot": "pendulum"})
        r = check(c, openapi, seen, "post", "/api/sessions", 429, json={"robot": "pendulum"})
    assert "too many open sessions" in r.json()["detail"]


def test_responses_are_the_contract_of_architecture_md(client):
    """The JSON keeps ARCHITECTURE.md's keys; validation does not add null fields or drop any."""
    d = client.post("/api/robots/lecture-2link/dynamics", json=STATE).json()
    assert set(d) == {"tau", "inertial", "coriolis", "gravity", "friction", "tool", "mass_matrix"}
    r = client.post("/api/robots/lecture-2link/rnea", json=STATE).json()
    assert set(r) == {"tau", "steps", "units", "frames"}, "no equations/summary: null is not sent"
    assert set(r["steps"][0]) >= {"pass", "index", "quantities"}
    robot = client.get("/api/robots/lecture-2link").json()
    assert "chain" not in robot and robot["poses"]["elbow"] == pytest.approx(
        [0.7853981633974483, 1.5707963267948966]
    )
