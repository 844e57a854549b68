"""DH tables as users write them (issue 10): Corke's names and 6-vector inertia, the motor model, the
checks that must not be skipped, and bad tables refused at upload with a 422 that says why."""

from __future__ import annotations

import tomllib

import numpy as np
import pinocchio as pin
import pytest
from fastapi.testclient import TestClient

from app.api import create_app
from app.api.settings import Settings
from app.dynamics.chain import ModelError
from app.dynamics.dh import inertia_tensor, robot_from_dh
from app.dynamics.library import ROBOTS_DIR, builtin_robot

from .conftest import assert_close

ROW = {"joint": "revolute", "a": 0.5, "mass": 1.0, "com": [-0.25, 0.0, 0.0]}


@pytest.fixture(scope="module")
def client():
    with TestClient(create_app(Settings(viewer=False))) as c:
        yield c


def upload(client, table):
    return client.post("/api/robots", json={"dh": table})


def rnea(robot, q, qd, qdd):
    model = robot.pin_model
    return pin.rnea(model, model.createData(), q, qd, qdd) + robot.friction * qd


def corke_puma() -> dict:
    """robots/puma560/robot.toml written with Corke's names: m, r, I (his 6-vector), qlim, offset and the
    motor data Jm, G, B, Tc on the link (as in roboticstoolbox/models/DH/Puma560.py)."""
    with (ROBOTS_DIR / "puma560" / "robot.toml").open("rb") as fh:
        data = tomllib.load(fh)
    links = []
    for row in data["links"]:
        I = np.asarray(row["inertia"])
        links.append(
            {
                "d": row["d"],
                "a": row["a"],
                "alpha": np.radians(row["alpha_deg"]),
                "offset": 0.0,
                "qlim": [row["lower"], row["upper"]],
                "m": row["mass"],
                "r": row["com"],
                "I": [I[0, 0], I[1, 1], I[2, 2], I[0, 1], I[1, 2], I[0, 2]],
                **{k: row["motor"][k] for k in ("Jm", "G", "B", "Tc")},
                **({"massless": True} if row.get("massless") else {}),
            }
        )
    return {"name": "Puma 560 (Corke's names)", "links": links, "poses": data["poses"]}


def test_six_vector_and_principal_moments_are_the_same_tensor():
    full = [[0.3, 0.01, 0.02], [0.01, 0.4, 0.03], [0.02, 0.03, 0.5]]
    six = [0.3, 0.4, 0.5, 0.01, 0.03, 0.02]  # Ixx Iyy Izz Ixy Iyz Ixz
    np.testing.assert_array_equal(inertia_tensor("l", six), full)
    np.testing.assert_array_equal(inertia_tensor("l", [1, 2, 3]), np.diag([1.0, 2, 3]))
    a = robot_from_dh({"links": [{**ROW, "inertia": full}] * 2})
    b = robot_from_dh({"links": [{**ROW, "I": six}] * 2})
    q, qd, qdd = np.array([0.3, -0.2]), np.array([1.0, 0.5]), np.array([0.2, -1.0])
    assert_close(rnea(b, q, qd, qdd), rnea(a, q, qd, qdd), rtol=1e-14)


def test_corke_names_give_the_builtin_puma_with_its_motor_model(client):
    """The Puma in Corke's own notation is the app's puma560 with the motor model on (Jm·G² in M,
    B·G² in R), checked against pinocchio; his Coulomb friction Tc is not modelled, and it says so."""
    robot = robot_from_dh(corke_puma())
    ref = builtin_robot("puma560", motor=True)
    assert_close(robot.armature, ref.armature, rtol=1e-15)
    assert_close(robot.friction, ref.friction, rtol=1e-15)
    rng = np.random.default_rng(10)
    for _ in range(5):
        q = rng.uniform(ref.lower, ref.upper)
        qd, qdd = rng.uniform(-2, 2, (2, 6))
        assert_close(rnea(robot, q, qd, qdd), rnea(ref, q, qd, qdd), rtol=1e-12)
    assert any("motor model on" in n for n in robot.meta["notes"])
    assert sum("Coulomb friction Tc is not modelled" in w for w in robot.meta["warnings"]) == 6
    # through the API: 201, and the notes and warnings are part of the robot's reply
    r = upload(client, corke_puma())
    assert r.status_code == 201, r.text
    info = client.get(f"/api/robots/{r.json()['id']}").json()
    assert any("motor model on" in n for n in info["notes"])
    assert any("Tc is not modelled" in w for w in info["warnings"])


def test_motor_table_of_a_user_robot_is_used_not_ignored(client):
    motor = {"Jm": 1e-4, "G": 50.0, "B": 1e-3}
    with_motor = robot_from_dh({"links": [{**ROW, "motor": motor}]})
    assert_close(with_motor.armature, [1e-4 * 2500], rtol=1e-15)
    assert_close(with_motor.friction, [1e-3 * 2500], rtol=1e-15)
    off = robot_from_dh({"motor": False, "links": [{**ROW, "motor": motor}]})
    assert off.armature[0] == 0 and off.friction[0] == 0
    assert any("not used" in n for n in off.meta["notes"]), "motor data off: said, not silent"
    # the built-in Puma keeps its rigid model, and says that its motor data are not used
    assert any("not used" in n for n in builtin_robot("puma560").meta["notes"])
    # M(q) of the uploaded robot includes Jm·G²
    rid = upload(client, {"links": [{**ROW, "motor": motor}]}).json()["id"]
    d = client.post(f"/api/robots/{rid}/dynamics", json={"q": [0.0], "qd": [0.0], "qdd": [0.0]}).json()
    assert_close(d["mass_matrix"], [[1.0 * 0.25**2 + 0.25]], rtol=1e-12)  # m·(a/2)² + Jm·G²


def test_offset_and_sigma():
    turned = robot_from_dh({"links": [{**ROW, "offset": 0.3}]})
    plain = robot_from_dh({"links": [ROW]})
    q0 = np.zeros(1)
    assert_close(rnea(turned, q0, q0, q0), rnea(plain, q0 + 0.3, q0, q0), rtol=1e-14)
    slide = robot_from_dh({"links": [{"sigma": 1, "m": 2.0, "qlim": [0.0, 0.5], "alpha": -np.pi / 2}]})
    assert slide.joints[0].type == "prismatic" and (slide.lower[0], slide.upper[0]) == (0.0, 0.5)


def test_massless_with_a_positive_mass_is_checked_like_any_body():
    """massless = true skips the triangle inequality only for a link that has no mass."""
    lumped = {"inertia": [0.0, 0.35, 0.0], "massless": True}
    robot_from_dh({"links": [{**ROW, **lumped, "mass": 0.0}]})  # Corke's Puma link 1: allowed
    with pytest.raises(ModelError, match="triangle inequality"):
        robot_from_dh({"links": [{**ROW, **lumped, "mass": 2.0}]})
    ok = robot_from_dh({"links": [{**ROW, "massless": True, "mass": 2.0}]})
    assert ok.links[0].mass == 2.0 and not ok.links[0].massless
    assert any("treated as a body" in w for w in ok.meta["warnings"])


BAD_TABLES = [
    # the six that gave HTTP 500
    ({"links": [{**ROW, "effort": -1}]}, "'effort' must be > 0"),
    ({"links": [{**ROW, "velocity": -1}]}, "'velocity' must be > 0"),
    ({"links": [ROW], "poses": [1, 2]}, "'poses' must be a table of named poses"),
    ({"links": [ROW], "poses": "ab"}, "'poses' must be a table of named poses"),
    ({"links": [ROW], "poses": {"p": ["x"]}}, "pose 'p' must be a list of 1 numbers"),
    (
        {"links": [{**ROW, "inertia": [[1e308, 0, 0], [0, 1e308, 0], [0, 0, 1e308]]}]},
        "'inertia' is too large",
    ),
    # refused at upload, not at the first /dynamics
    ({"links": [{**ROW, "a": 1e200}]}, "'a' = 1e+200 m is too large (at most 1000 m"),
    ({"links": [{**ROW, "d": -1e5}]}, "'d' = -100000 m is too large"),
    ({"links": [{**ROW, "com": [0, 0, 1e9]}]}, "'com' is too large"),
    ({"links": [{**ROW, "mass": 1e300}]}, "mass = 1e+300 kg is too large"),
    ({"links": [ROW], "gravity": [0, 0, -1e6]}, "'gravity' is too large"),
    ({"links": [{**ROW, "upper": 1e9}]}, "'upper' = 1e+09 rad is too large"),
    ({"links": [ROW], "poses": {"p": [9.0]}}, "pose 'p': joint 1 at 9 is outside the joint limits"),
    # Corke's names: what cannot be modelled is refused, not ignored
    ({"links": [{**ROW, "m": 2.0}]}, "give either 'm' or 'mass'"),
    ({"links": [{**ROW, "mdh": 1}]}, "modified DH"),
    ({"links": [{**ROW, "flip": True}]}, "'flip'"),
    ({"links": [{**ROW, "sigma": 2}]}, "'sigma' must be 0"),
    ({"links": [{**ROW, "qlim": [1]}]}, "'qlim' must be [lower, upper]"),
    ({"links": [{**ROW, "I": [1, 2, 3, 4]}]}, "'inertia' must be 3×3"),
    ({"links": [{**ROW, "motor": {"Jm": 1e-4, "G": 0}}]}, "motor.G must not be 0"),
    ({"links": [{**ROW, "motor": {"Jm": 1e-4, "K": 1}}]}, "unknown motor keys"),
    ({"links": [{**ROW, "B": [1e-3, 2e-3]}]}, "different B⁺, B⁻ are not modelled"),
    ({"links": [{**ROW, "Jm": 1e-4, "motor": {"Jm": 1e-4}}]}, "either as a [links.motor] table"),
    ({"motor": "yes", "links": [ROW]}, "'motor' must be true or false"),
]


@pytest.mark.parametrize(("table", "message"), BAD_TABLES)
def test_bad_tables_are_refused_at_upload_with_a_message(client, table, message):
    r = upload(client, table)
    assert r.status_code == 422, r.text
    assert message in r.json()["detail"], r.json()
