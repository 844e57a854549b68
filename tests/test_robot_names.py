"""Robot and pose names in both languages: the robot files' ``[names]``/``[pose_names]`` metadata and
the API fields ``names`` and ``pose_names`` that carry them (added beside ``name`` and ``poses``)."""

from __future__ import annotations

import tomllib

import pytest
from fastapi.testclient import TestClient

from app.api import create_app
from app.api.settings import Settings
from app.dynamics.chain import ModelError
from app.dynamics.library import ROBOTS_DIR, builtin_robot, load_robot_file, robot_ids

#: robots whose model name is a proper name, the same in German and English
PROPER_NAMES = {"panda", "puma560", "ur5"}


@pytest.fixture(scope="module")
def client():
    with TestClient(create_app(Settings(viewer=False))) as c:
        yield c


@pytest.mark.parametrize("rid", robot_ids())
def test_every_robot_file_names_robot_and_poses_in_both_languages(rid):
    data = tomllib.loads((ROBOTS_DIR / rid / "robot.toml").read_text("utf-8"))
    assert set(data["names"]) == {"de", "en"}
    assert data["names"]["en"] == data["name"]
    assert (data["names"]["de"] == data["names"]["en"]) == (rid in PROPER_NAMES)
    assert set(data["pose_names"]) == set(data["poses"])
    for label in data["pose_names"].values():
        assert set(label) == {"de", "en"} and all(label.values())


def test_api_sends_german_names(client):
    robots = {r["id"]: r for r in client.get("/api/robots").json()}
    assert robots["lecture-2link"]["names"] == {
        "de": "Zwei-Gelenk-Arm der Vorlesung",
        "en": "Lecture two-link arm",
    }
    assert robots["lecture-2link"]["name"] == "Lecture two-link arm"  # the existing field is unchanged
    detail = client.get("/api/robots/lecture-2link").json()
    assert detail["pose_names"]["stretched"] == {"de": "gestreckt", "en": "stretched"}
    assert detail["pose_names"]["hanging"]["de"] == "hängend"
    assert set(detail["pose_names"]) == set(detail["poses"])


def test_user_robot_gets_generic_names(client):
    dh = {"name": "my arm", "links": [{"joint": "revolute", "a": 1.0, "alpha": 0.0, "d": 0.0, "mass": 1.0}]}
    r = client.post("/api/robots", json={"dh": dh})
    assert r.status_code == 201, r.text
    out = r.json()
    assert out["names"] == {"de": out["name"], "en": out["name"]}
    assert set(out["pose_names"]) == set(out["poses"])
    if "zero" in out["poses"]:
        assert out["pose_names"]["zero"] == {"de": "Null", "en": "zero"}


def test_pose_names_of_an_unknown_pose_are_refused(tmp_path):
    text = (ROBOTS_DIR / "pendulum" / "robot.toml").read_text("utf-8")
    (tmp_path / "robot.toml").write_text(text + 'nosuchpose = { de = "x", en = "x" }\n', "utf-8")
    with pytest.raises(ModelError, match="nosuchpose"):
        load_robot_file(tmp_path / "robot.toml")
    assert builtin_robot("pendulum").meta["pose_names"]["hanging"]["de"] == "hängend"
