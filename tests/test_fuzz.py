"""schemathesis against the OpenAPI schema (issue 12): generated requests to every documented route, with
real robot, lesson, exercise and session ids in the paths; no response may be a 5xx, and every response
must match what the schema documents for it (status code, content type, body). Bounded: a few examples
per route (``FUZZ_EXAMPLES``, default 15), the whole file well under two minutes on two cores."""

from __future__ import annotations

import os

import pytest
import schemathesis
from fastapi.testclient import TestClient
from hypothesis import HealthCheck, settings
from hypothesis import strategies as st
from schemathesis.checks import not_a_server_error
from schemathesis.specs.openapi.checks import (
    content_type_conformance,
    response_schema_conformance,
    status_code_conformance,
)

from app.api import create_app
from app.api.settings import Settings
from app.dynamics.library import robot_ids

EXAMPLES = int(os.environ.get("FUZZ_EXAMPLES", "15"))
CHECKS = [not_a_server_error, status_code_conformance, content_type_conformance, response_schema_conformance]

APP = create_app(Settings(viewer=False, max_sessions_per_client=10_000))
_client = TestClient(APP, raise_server_exceptions=False)
LESSONS = [x["id"] for x in _client.get("/api/lessons").json()]
#: (lesson, exercise) pairs; a lesson whose list fails here is fuzzed anyway (and its 5xx reported there)
EXERCISES = [
    (lesson, ex["id"])
    for lesson in LESSONS
    if (r := _client.get(f"/api/lessons/{lesson}/exercises?seed=fuzz")).status_code == 200
    for ex in r.json()
]
SESSIONS = [_client.post("/api/sessions", json={"robot": "planar-3r"}).json()["session"]]
#: real ids, and one unknown id of each kind (a 404 must be documented too)
REAL = {
    "robot_id": [*robot_ids(), "no-such-robot"],
    "lesson_id": [*LESSONS, "no-such-lesson"],
    "sid": [*SESSIONS, "no-such-session"],
}

schema = schemathesis.openapi.from_asgi("/openapi.json", APP)


@schema.hook
def flatmap_path_parameters(context, path_parameters):
    """The generated path parameters get real ids (a lesson's exercise with its lesson)."""
    names = set(path_parameters or {})
    if "exercise_id" in names:
        return st.sampled_from([*EXERCISES, (LESSONS[0], "no-such-exercise")]).map(
            lambda pair: {**path_parameters, "lesson_id": pair[0], "exercise_id": pair[1]}
        )
    keys = [k for k in REAL if k in names]
    if not keys:
        return st.just(path_parameters)
    return st.fixed_dictionaries({k: st.sampled_from(REAL[k]) for k in keys}).map(
        lambda ids: {**path_parameters, **ids}
    )


@pytest.fixture(scope="module", autouse=True)
def _lifespan():
    with TestClient(APP):  # the app's lifespan (the session reaper) runs while the module fuzzes
        yield


@schema.parametrize()
@settings(
    max_examples=EXAMPLES,
    deadline=None,
    derandomize=True,
    database=None,
    suppress_health_check=list(HealthCheck),
)
def test_api(case):
    case.call_and_validate(checks=CHECKS)
