"""Content errors found by checking the lessons slide by slide against the lecture (issue 15, A–H):
each test would have caught its error."""

from __future__ import annotations

import math
import re
from pathlib import Path

import numpy as np
import pytest
from fastapi.testclient import TestClient

from app.api import create_app
from app.api.settings import Settings
from app.lessons import content, exercises

ROOT = Path(__file__).resolve().parents[1]
LESSONS = ROOT / "lessons"


@pytest.fixture(scope="module")
def client():
    with TestClient(create_app(Settings(viewer=False))) as c:
        yield c


def _spec(lesson_id: str, exercise_id: str):
    lesson = content.get_lesson(lesson_id)
    return next(s for s in lesson.exercises if s.id == exercise_id)


def _page(client, lesson_id: str, lang: str) -> str:
    r = client.get(f"/lessons/{lesson_id}?lang={lang}")
    assert r.status_code == 200, r.text
    return r.text


def test_A_principal_axis_hint_gives_the_accepted_angle():
    """Following hint 2 (tan 2φ = 2·I_xy/(i_xx − i_yy) with the tensor entry I_xy) gives the angle the
    checker accepts; with the product integral (the old hint) the sign would be wrong."""
    spec = _spec("inertia", "principal-axes")
    checked = 0
    for k in range(12):
        v = exercises.make_instance(spec, f"seed-{k}").vars
        ixx, iyy, entry = float(v["ixx"].value), float(v["iyy"].value), float(v["ixy_entry"].value)
        assert entry == pytest.approx(float(np.asarray(v["I"].value)[0, 1]))  # the entry of ᴬI itself
        if abs(ixx - iyy) < 1e-12:  # φ = ±45°: tan 2φ has no value, nothing to follow
            continue
        phi_hint = 0.5 * math.atan(2 * entry / (ixx - iyy))
        assert phi_hint == pytest.approx(float(v["phi"].value), abs=1e-9)
        assert 0.5 * math.atan(-2 * entry / (ixx - iyy)) != pytest.approx(float(v["phi"].value), abs=1e-6)
        checked += 1
    assert checked >= 6
    hint = next(h for h in spec.hints if "tan 2" in h.get("en"))
    for lang in ("de", "en"):
        assert "{{v:ixy_entry}}" in hint.get(lang) and "{{v:ixy}}" not in hint.get(lang)


@pytest.mark.parametrize("lang", ["de", "en"])
def test_B_f_i_is_the_force_of_link_i_on_link_i_plus_1(lang):
    text = (LESSONS / "06-newton-euler" / f"{lang}.md").read_text(encoding="utf-8")
    right = {
        "de": "von Segment $i$ auf Segment $i+1$ ausgeübte Kraft",
        "en": "exerted by link $i$ on link $i+1$",
    }
    assert right[lang] in text
    # the slide's wording appears only inside the note that flags it
    wrong = {"de": "von Segment $i+1$ auf Segment $i$", "en": "by link $i+1$ on link $i$"}
    for m in re.finditer(re.escape(wrong[lang]), text):
        note_start = text.rfind("::: slide", 0, m.start())
        assert note_start != -1 and text.find(":::\n", note_start + 9) > m.start(), "unflagged slide wording"


@pytest.mark.parametrize("lang", ["de", "en"])
def test_C_u_c_points_from_the_corner_to_the_centre(lang):
    text = (LESSONS / "03-inertia" / f"{lang}.md").read_text(encoding="utf-8")
    assert {"de": "vom Schwerpunkt zur Ecke", "en": "from the centre to the corner"}[lang] not in text
    assert {"de": "von der Ecke A zum Schwerpunkt C", "en": "from the corner A to the centre C"}[lang] in text


def test_D_one_tolerance_for_the_efficiency_ratio(client):
    spec = _spec("comparison", "efficiency-ratio")
    inst = exercises.make_instance(spec, "4711")
    view = exercises.public_view(inst, "en")
    field = inst.fields[0]
    assert view["tolerance"] == field.rtol == pytest.approx(0.02)
    assert re.search(r'tolerance <span class="num" data-value="2">2</span> %', view["prompt"])
    ref = float(field.reference)
    ok = exercises.check(
        inst, {"answer": {"value": repr(ref * 1.015), "unit": ""}}, attempts=1, give_up=False, lang="en"
    )
    bad = exercises.check(
        inst, {"answer": {"value": repr(ref * 1.025), "unit": ""}}, attempts=1, give_up=False, lang="en"
    )
    assert ok["correct"] and not bad["correct"]
    # the exactly checked op counts report no relative tolerance
    exact = exercises.make_instance(
        _spec(
            "comparison",
            next(s.id for s in content.get_lesson("comparison").exercises if s.generator == "opcount"),
        ),
        "4711",
    )
    assert exercises.public_view(exact, "en")["tolerance"] == 0.0


@pytest.mark.parametrize("lang", ["de", "en"])
def test_E_tool_force_is_said_to_be_in_frame_2_and_has_units(client, lang):
    text = (LESSONS / "06-newton-euler" / f"{lang}.md").read_text(encoding="utf-8")
    assert {"de": "Hält das Werkzeug zusätzlich eine Last", "en": "If the tool also holds a load"}[
        lang
    ] not in text
    for step in ("backward.tau.0", "backward.tau.1"):
        assert f"fN=0,-5,0:step={step}:unit=N·m" in text
    assert {"de": "angegeben im KS $\\{2\\}$", "en": "given in frame $\\{2\\}$"}[lang] in text


def test_F_point_masses_sit_in_the_middle_of_the_links():
    for path in LESSONS.glob("*/*"):
        if path.suffix not in (".md", ".toml"):
            continue
        text = path.read_text(encoding="utf-8")
        assert "Gelenkmitten" not in text, path
        for m in re.finditer("Gelenk-Mitten", text):
            assert "Folie" in text[max(0, m.start() - 80) : m.end() + 80], f"{path}: slide wording unflagged"


def test_H_op_counts_attributed_to_the_lecture_only():
    for path in (ROOT / "static" / "js" / "compare.js", ROOT / "app" / "dynamics" / "opcounts.py"):
        text = path.read_text(encoding="utf-8")
        assert "Hollerbach" not in text, path


def test_the_lectures_word_segment_not_glied():
    paths = [
        *LESSONS.glob("*/de.md"),
        *LESSONS.glob("*/lesson.toml"),
        ROOT / "static" / "js" / "modes" / "ne" / "strings.js",
    ]
    for path in paths:
        assert "Glied" not in path.read_text(encoding="utf-8"), path


def test_lesson_text_names_no_code_modules():
    for path in [*LESSONS.glob("*/*.md"), *LESSONS.glob("*/lesson.toml")]:
        if path.name == "README.md" and path.parent == LESSONS:
            continue
        assert not re.search(r"`app\.[a-z_.]+`", path.read_text(encoding="utf-8")), path


def test_english_title_of_lesson_8():
    assert content.get_lesson("lagrange").title.get("en") == "Lagrangian dynamics"


@pytest.mark.parametrize("lang", ["de", "en"])
def test_feedback_in_singular_and_plural(lang):
    from app.lessons import ui

    one = {
        "de": ("1 Eintrag weicht ab.", "Nach einem weiteren Fehlversuch"),
        "en": ("1 entry differs.", "after one more wrong attempt"),
    }
    assert ui.t("fb.entries", lang, n=1) == one[lang][0]
    assert one[lang][1] in ui.t("fb.solution_after", lang, n=1)
    assert ui.t("fb.entries", lang, n=2).startswith("2 ")
    assert "{n}" not in ui.t("fb.solution_after", lang, n=3) and "3" in ui.t("fb.solution_after", lang, n=3)


@pytest.mark.parametrize("robot_id", ["lecture-2link", "stanford-arm", "puma560", "panda"])
def test_robot_detail_carries_the_link_parameters(client, robot_id):
    """GET /api/robots/{id}: the DH rows (DH robots) and per link m_i, ⁱu_Ci, ᶜⁱI, as in the robot file."""
    from app.dynamics.library import builtin_robot

    robot = builtin_robot(robot_id)
    body = client.get(f"/api/robots/{robot_id}").json()
    assert len(body["links"]) == robot.dof
    for got, link in zip(body["links"], robot.links, strict=True):
        assert got["mass"] == link.mass
        assert np.allclose(got["u_c"], link.u_c, rtol=0, atol=0)
        assert np.allclose(got["inertia"], link.I_c, rtol=0, atol=0)
    if robot.source == "dh":
        assert [r["a"] for r in body["dh"]] == [float(r["a"]) for r in robot.dh]
        assert [r["alpha"] for r in body["dh"]] == [float(r["alpha"]) for r in robot.dh]
        assert [r["joint"] for r in body["dh"]] == [j.type for j in robot.joints]
    else:
        assert body.get("dh") is None
    if robot_id == "lecture-2link":  # the slide's example: a₁ = a₂, point masses in the middle
        assert body["links"][0]["u_c"] == [-0.5 * body["dh"][0]["a"], 0.0, 0.0]


def test_cuboid_figure_refuses_rates_that_would_overflow(client):
    """ω, ω̇ of the cuboid figure are bounded: 1e200 rad/s gave ±∞ in n_C (found by the fuzzer)."""
    r = client.post("/api/lessons/widgets/cuboid", json={"omega": [1e200, 0, 0], "omegad": [0, 0, 0]})
    assert r.status_code == 422, r.text
    ok = client.post("/api/lessons/widgets/cuboid", json={"omega": [1.0, 2.0, 0.5], "omegad": [0.1, 0, 0]})
    assert ok.status_code == 200
    euler = ok.json()["euler"]
    assert euler and all(math.isfinite(float(x)) for v in euler.values() for x in np.ravel(v))
