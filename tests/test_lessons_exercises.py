"""Every exercise of every lesson: the reference is accepted, a wrong answer rejected, answers within the
tolerance and in other units accepted, the numbers reproducible from the seed, hints then the solution,
Newton–Euler answers pointing at the first differing step; all checked on the server."""

from __future__ import annotations

import json

import numpy as np
import pytest
from fastapi.testclient import TestClient

from app.api import create_app
from app.api.settings import Settings
from app.dynamics.decomposition import decompose
from app.dynamics.library import builtin_robot
from app.lessons import content, exercise_types, exercises
from app.lessons.symbolic import check as symbolic
from app.lessons.units import FAMILIES, AnswerError, to_si

SPECS = [s for lesson in content.load_lessons() for s in lesson.exercises]
SEEDS = ("4711", "matr-123456")


@pytest.fixture(scope="module")
def client():
    with TestClient(create_app(Settings(viewer=False))) as c:
        yield c


def _value_text(x: float, lang: str = "en") -> str:
    s = repr(float(x))
    return s.replace(".", ",") if lang == "de" else s


def answer_for(
    inst: exercise_types.Instance,
    *,
    scale: float = 1.0,
    unit: str | None = None,
    lang: str = "en",
    overrides: dict | None = None,
) -> dict:
    """The reference answer in the form the page sends (values as typed text, in ``unit``)."""
    spec = inst.spec
    if spec.kind == "choice":
        return {"choice": list(inst.correct)}
    if spec.kind == "ordering":
        return {"order": list(inst.correct)}
    if spec.kind == "symbolic":  # the reference in the parser's grammar, or a formula given as text
        return {
            f.key: {"value": (overrides or {}).get(f.key, symbolic.plain(f.reference)), "unit": ""}
            for f in inst.fields
        }
    out = {}
    for f in inst.fields:
        u = unit if unit is not None and unit in FAMILIES[f.family] else f.unit
        ref = np.asarray(f.reference, dtype=float) * scale
        if overrides and f.key in overrides:
            ref = np.asarray(overrides[f.key], dtype=float)
        v = ref / FAMILIES[f.family][u]
        value = (
            _value_text(v, lang) if v.ndim == 0 else np.vectorize(lambda x: _value_text(x, lang))(v).tolist()
        )
        out[f.key] = {"value": value, "unit": u}
    return out


def run(inst, answer, attempts=1, give_up=False, lang="en"):
    return exercises.check(inst, answer, attempts=attempts, give_up=give_up, lang=lang)


@pytest.mark.parametrize("spec", SPECS, ids=lambda s: f"{s.lesson}/{s.id}")
def test_reference_accepted_wrong_rejected(spec):
    for seed in SEEDS:
        inst = exercises.make_instance(spec, seed)
        for lang in ("de", "en"):
            r = run(inst, answer_for(inst, lang=lang), lang=lang)
            assert r["correct"], (seed, lang, r["message"])
            assert r["solution"] and r["reference"], "a right answer shows the worked solution"
        if spec.kind == "choice":
            wrong = [o for o in inst.options if o not in inst.correct][:1]
            r = run(inst, {"choice": wrong})
        elif spec.kind == "ordering":
            order = list(inst.correct)
            order[0], order[1] = order[1], order[0]
            r = run(inst, {"order": order})
            assert "1" in r["message"]
        elif spec.kind == "symbolic":
            f = inst.fields[-1]
            r = run(
                inst, answer_for(inst, overrides={f.key: f"({symbolic.plain(f.reference)})*13/10 + 7/10"})
            )
            assert not r["fields"][f.key]["correct"] and r["fields"][f.key]["message"]
        else:
            answer = answer_for(inst, scale=1.0)
            f = inst.fields[-1]
            ref = np.asarray(f.reference, dtype=float)
            answer = answer_for(inst, overrides={f.key: ref * 1.3 + 0.7})
            r = run(inst, answer)
            assert not r["fields"][f.key]["correct"]
        assert not r["correct"] and r["status"] == "wrong"
        assert r["solution"] is None and len(r["hints"]) == 1, "first wrong attempt: one hint, no solution"


@pytest.mark.parametrize(
    "spec",
    [s for s in SPECS if s.kind not in ("choice", "ordering", "symbolic")],
    ids=lambda s: f"{s.lesson}/{s.id}",
)
def test_tolerance_and_other_units(spec):
    inst = exercises.make_instance(spec, SEEDS[0])
    rtol = min(f.rtol for f in inst.fields)
    if rtol > 0:
        assert run(inst, answer_for(inst, scale=1 + 0.5 * rtol))["correct"], "inside the tolerance"
        big = {
            f.key: np.asarray(f.reference, dtype=float) * (1 + 4 * f.rtol) + 4 * f.atol for f in inst.fields
        }
        assert not run(inst, answer_for(inst, overrides=big))["correct"], "outside the tolerance"
    for f in inst.fields:
        for u in FAMILIES[f.family]:
            if u != f.unit:
                r = run(inst, answer_for(inst, unit=u))
                assert r["correct"], f"{f.key} in {u}: {r['message']}"


@pytest.mark.parametrize("spec", SPECS, ids=lambda s: f"{s.lesson}/{s.id}")
def test_randomisation_is_reproducible_from_the_seed(spec):
    a = exercises.make_instance(spec, "seed-1")
    b = exercises.make_instance(spec, "seed-1")
    assert json.dumps(exercises.public_view(a, "de")) == json.dumps(exercises.public_view(b, "de"))
    assert [np.asarray(f.reference).tolist() for f in a.fields] == [
        np.asarray(f.reference).tolist() for f in b.fields
    ]
    assert a.options == b.options and a.correct == b.correct
    views = {
        json.dumps(exercises.public_view(exercises.make_instance(spec, s), "en"))
        for s in ("1", "2", "3", "4", "5", "6")
    }
    assert len(views) > 1, "different seeds give different exercises (numbers or option order)"


@pytest.mark.parametrize("spec", SPECS, ids=lambda s: f"{s.lesson}/{s.id}")
def test_hints_then_the_solution(spec):
    inst = exercises.make_instance(spec, SEEDS[1])
    wrong = (
        {"choice": [o for o in inst.options if o not in inst.correct][:1]}
        if spec.kind == "choice"
        else {"order": list(reversed(inst.correct))}
        if spec.kind == "ordering"
        else answer_for(inst, overrides={f.key: f"{symbolic.plain(f.reference)} + 100" for f in inst.fields})
        if spec.kind == "symbolic"
        else answer_for(
            inst, overrides={f.key: np.asarray(f.reference, dtype=float) + 100.0 for f in inst.fields}
        )
    )
    for k in range(1, len(spec.hints) + 1):
        r = run(inst, wrong, attempts=k, lang="de")
        assert len(r["hints"]) == k and r["solution"] is None
    r = run(inst, wrong, attempts=len(spec.hints) + 1, lang="de")
    assert r["solution"] and r["reference"], "after the last hint comes the worked solution"
    r = run(inst, {}, attempts=1, give_up=True, lang="en")
    assert r["solution"] and not r["correct"]


def _spec(lesson: str, exercise: str) -> exercise_types.ExerciseSpec:
    return content.get_lesson(lesson).exercise(exercise)


def test_newton_euler_answer_opens_the_stepper_at_the_first_difference():
    inst = exercises.make_instance(_spec("two-link-example", "whole-backward"), "77")
    keys = [f.key for f in inst.fields]
    assert keys[0] == "forward.vd_c.2"
    wrong_at = keys[2]  # backward.n.1 wrong, everything before it right
    bad = {
        k: np.asarray(f.reference) + (5.0 if k == wrong_at else 0.0)
        for k, f in zip(keys, inst.fields, strict=True)
    }
    bad[keys[4]] = np.asarray(inst.fields[4].reference) - 3.0  # a later one wrong too
    r = run(inst, answer_for(inst, overrides=bad), attempts=9)
    assert r["first_wrong"] == wrong_at
    assert r["stepper"]["step"] == wrong_at
    url = r["stepper"]["url"]
    assert url.startswith("/lab/lecture-2link?") and "mode=ne" in url and f"step={wrong_at}" in url
    assert r["solution"] and r"\dot{\vec v}" in r["solution"], "the worked equations come with the solution"


def test_typical_mistakes_are_named():
    inst = exercises.make_instance(_spec("newton-euler", "backward-tool-load"), "5")
    f_n = next(f for f in inst.fields if f.key == "backward.n.1")
    cut = next(m for m in f_n.mistakes if m.message == "mis.moment_last_term")
    answer = answer_for(inst, overrides={"backward.n.1": cut.value})
    r = run(inst, answer, lang="de")
    assert "abgeschnitten" in r["fields"]["backward.n.1"]["message"]
    inst = exercises.make_instance(_spec("inertia", "cuboid-corner"), "5")
    ref = np.asarray(inst.fields[0].reference)
    flipped = ref * np.where(np.eye(3, dtype=bool), 1, -1)
    r = run(inst, answer_for(inst, overrides={"answer": flipped}), lang="en")
    assert "minus sign" in r["message"]
    inst = exercises.make_instance(_spec("acceleration", "general-case"), "5")
    t = {k[2:]: v.value for k, v in inst.vars.items() if k.startswith("t_")}
    if np.any(t["coriolis"]):
        r = run(inst, answer_for(inst, overrides={"answer": t["total"] - t["coriolis"] / 2}))
        assert "factor 2" in r["message"]
    inst = exercises.make_instance(_spec("dynamic-model", "gravity-torque"), "5")
    ref = float(inst.fields[0].reference)
    r = run(inst, {"answer": {"value": _value_text(ref * 1000), "unit": "N·m"}})
    assert not r["correct"] and "N·mm" in r["message"], "a number that fits another unit says so"
    r = run(inst, {"answer": {"value": _value_text(-ref), "unit": "N·m"}})
    assert "sign" in r["message"]


def test_reference_values_agree_with_the_dynamics():
    inst = exercises.make_instance(_spec("dynamic-model", "gravity-torque"), "abc")
    robot = builtin_robot("lecture-2link")
    q = np.array([inst.vars["theta1"].value, inst.vars["theta2"].value])
    assert inst.fields[0].reference == pytest.approx(decompose(robot, q, np.zeros(2), np.zeros(2)).gravity[0])
    inst = exercises.make_instance(_spec("dynamic-model", "pendulum-direct"), "abc")
    pend = builtin_robot("pendulum")
    st = (np.array([inst.vars["theta1"].value]), np.array([inst.vars["dtheta1"].value]))
    d = decompose(pend, *st, np.array([inst.fields[0].reference]))
    assert d.tau[0] == pytest.approx(inst.vars["tau"].value)


def test_answers_are_read_like_students_type_them():
    assert to_si("1,5", "N·m", "torque") == (1.5, "N·m")
    assert to_si("1500 N·mm", "N·m", "torque")[0] == pytest.approx(1.5)
    assert to_si("30°", "rad", "angle")[0] == pytest.approx(np.pi / 6)
    assert to_si("pi/6", "rad", "angle")[0] == pytest.approx(np.pi / 6)
    assert to_si("-2,5·10^-3", "kg·m²", "inertia")[0] == pytest.approx(-2.5e-3)
    assert to_si("4 m/s2", None, "acceleration") == (4.0, "m/s²")
    for bad, unit, fam in (
        ("abc", "N", "force"),
        ("5 N", "N·m", "torque"),
        ("2**1000", "N", "force"),
        ("", "N", "force"),
        ("__import__('os')", "N", "force"),
    ):
        with pytest.raises(AnswerError):
            to_si(bad, unit, fam)


def test_http_views_hide_the_reference_and_check_on_the_server(client):
    lesson = content.get_lesson("two-link-example")
    r = client.get(f"/api/lessons/{lesson.id}/exercises?seed=42&lang=de")
    assert r.status_code == 200
    views = r.json()
    for view, spec in zip(views, lesson.exercises, strict=True):
        inst = exercises.make_instance(spec, "42")
        text = json.dumps(view)
        assert "solution" not in view and "reference" not in view and "correct" not in text
        for h in spec.hints:
            assert h.de[:30] not in text
        for f in inst.fields:
            if f.symbols:
                assert symbolic.plain(f.reference) not in text or f.reference == 0
                continue
            for x in np.ravel(np.asarray(f.reference, dtype=float)):
                if abs(x) > 1e-6:
                    assert repr(float(x)) not in text
        body = {"seed": "42", "answer": answer_for(inst), "attempts": 1, "lang": "de"}
        res = client.post(f"/api/lessons/{lesson.id}/exercises/{spec.id}/check", json=body)
        assert res.status_code == 200 and res.json()["correct"], res.text
    bad_seed = client.get(f"/api/lessons/{lesson.id}/exercises?seed=<script>")
    assert bad_seed.status_code == 422
    missing = client.post(f"/api/lessons/{lesson.id}/exercises/nope/check", json={"seed": "1"})
    assert missing.status_code == 404
    invalid = client.post(
        f"/api/lessons/{lesson.id}/exercises/tau2/check",
        json={"seed": "1", "answer": {"backward.tau.1": {"value": "zwölf"}}, "lang": "de"},
    )
    assert invalid.status_code == 200 and invalid.json()["status"] == "invalid"
    assert "keine Zahl" in invalid.json()["message"]
