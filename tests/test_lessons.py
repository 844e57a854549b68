"""Lessons as data: every lesson loads and renders in German and English, its figures' URLs load, and
the numbers in the text are computed (change a parameter → the text changes), never typed in."""

from __future__ import annotations

import re
import shutil
from pathlib import Path

import numpy as np
import pytest
from fastapi.testclient import TestClient

from app.api import create_app
from app.api.settings import Settings
from app.dynamics.decomposition import decompose
from app.dynamics.library import builtin_robot
from app.dynamics.newton_euler import newton_euler
from app.lessons import content, placeholder_kinds, placeholder_spec, placeholders, render, ui
from app.lessons.markdown import MarkdownError, Renderer

LESSON_IDS = [
    "dynamic-model",
    "acceleration",
    "inertia",
    "neighbouring-links",
    "one-body",
    "newton-euler",
    "two-link-example",
    "lagrange",
    "comparison",
]
LESSONS = content.load_lessons()


@pytest.fixture(scope="module")
def client():
    with TestClient(create_app(Settings(viewer=False))) as c:
        yield c


def test_nine_lessons_in_the_lectures_order():
    assert [x.id for x in LESSONS] == LESSON_IDS
    assert [x.order for x in LESSONS] == sorted(x.order for x in LESSONS)


def test_api_lists_lessons_with_titles_in_both_languages(client):
    r = client.get("/api/lessons")
    assert r.status_code == 200
    data = r.json()
    assert [x["id"] for x in data] == LESSON_IDS
    for x in data:
        assert x["title"]["de"] and x["title"]["en"] and x["title"]["de"] != x["title"]["en"]
        assert x["exercises"], x["id"]


@pytest.mark.parametrize("lesson", LESSONS, ids=lambda x: x.id)
@pytest.mark.parametrize("lang", ["de", "en"])
def test_every_lesson_renders_completely(client, lesson, lang):
    r = client.get(f"/lessons/{lesson.id}?lang={lang}")
    assert r.status_code == 200
    page = r.text
    assert f'<html lang="{lang}">' in page
    for leftover in ("@@", "@{", "\ue000", "\ue001", "KeyError", "Traceback"):
        assert leftover not in page, f"{lesson.id}/{lang}: '{leftover}' left in the page"
    assert not re.search(r"\{\{[A-Za-z_]+(:|\}\})", page), f"{lesson.id}/{lang}: a placeholder was not filled"
    body = render.render_lesson(lesson, lang)
    assert 'class="box box-summary"' in body.html, "every lesson ends with a summary"
    assert 'class="math-display"' in body.html, "every lesson shows the lecture's equations"
    assert body.figures, "every lesson has at least one live figure"
    assert lesson.title.get(lang) in page
    # the German page is German and the English one English (a crude but honest check)
    words = {"de": (" der ", " die ", " und "), "en": (" the ", " and ", " of ")}[lang]
    assert sum(page.count(w) for w in words) > 20


def test_both_languages_have_the_same_structure():
    for lesson in LESSONS:
        de, en = lesson.body.de, lesson.body.en
        for pattern in (r"^::: \w+.*$", r"\{\{[^}]+\}\}", r"^#+ "):
            a = [re.sub(r"(caption|title)=\S+", "", m) for m in re.findall(pattern, de, re.M)]
            b = [re.sub(r"(caption|title)=\S+", "", m) for m in re.findall(pattern, en, re.M)]
            if pattern.startswith(r"^#"):
                assert len(a) == len(b), f"{lesson.id}: headings differ between de and en"
            else:
                assert sorted(a) == sorted(b), f"{lesson.id}: {pattern} differs between de.md and en.md"


def test_ui_strings_exist_in_both_languages():
    for key, texts in ui.STRINGS.items():
        assert set(texts) == {"de", "en"}, key
        assert texts["de"].strip() and texts["en"].strip(), key
        assert set(re.findall(r"\{\w+\}", texts["de"])) == set(re.findall(r"\{\w+\}", texts["en"])), key


def test_lesson_index_page(client):
    for lang in ("de", "en"):
        r = client.get(f"/lessons?lang={lang}")
        assert r.status_code == 200
        for lesson in LESSONS:
            assert f'href="/lessons/{lesson.id}?lang={lang}"' in r.text
    assert client.get("/lessons/no-such-lesson").status_code == 404
    assert client.get("/api/lessons/no-such-lesson").status_code == 404


def test_the_lecture_corrections_are_told(client):
    """The slide slips the brief names: uᵀu for u·uᵀ, the cut-off moment balance, the stray Q."""
    inertia = render.render_lesson(content.get_lesson("inertia"), "de").html
    assert "dyadische Produkt" in inertia and r"{}^A\vec u_C\,{}^A\vec u_C^T" in inertia
    ne = render.render_lesson(content.get_lesson("newton-euler"), "en").html
    assert "cut off" in ne and r"{}^{i+1}\vec f_{i+1}" in ne
    assert "-{}^0\\vec g" in ne
    lag = render.render_lesson(content.get_lesson("lagrange"), "de").html
    assert "verirrtes Symbol" in lag
    links = render.render_lesson(content.get_lesson("neighbouring-links"), "en").html
    assert r"\neq {}^{i+1}\vec u_{C_{i+1}}" in links


# --- live figures --------------------------------------------------------------------------------------


def _all_figures():
    out = []
    for lesson in LESSONS:
        for lang in ("de", "en"):
            for fig in render.render_lesson(lesson, lang).figures:
                out.append((lesson.id, lang, fig))
    return out


FIGURES = _all_figures()


def test_lab_figures_load_and_point_at_real_states(client):
    lab_figs = [f for f in FIGURES if f[2]["kind"] in ("lab", "stepper")]
    assert len({f[0] for f in lab_figs}) >= 4
    for lesson_id, lang, fig in lab_figs:
        url = fig["url"]
        assert "embed=1" in url and f"lang={lang}" in url
        assert client.get(url).status_code == 200, url
        assert client.get(fig["link"]).status_code == 200
        m = re.match(r"/lab/([\w-]+)\?(.*)", url)
        robot_id, query = m.group(1), dict(p.split("=", 1) for p in m.group(2).split("&"))
        assert client.get(f"/api/robots/{robot_id}").status_code == 200
        body = {k: [float(x) for x in query[k].split(",")] for k in ("q", "qd", "qdd")}
        r = client.post(f"/api/robots/{robot_id}/rnea?detail=equations", json=body)
        assert r.status_code == 200, (lesson_id, r.text)
        if fig["kind"] == "stepper":
            pas, qty, idx = query["step"].split(".")
            assert query["mode"] == "ne"
            assert any(
                e.get("pass") == pas and e.get("quantity") == qty and e.get("index") == int(idx)
                for e in r.json()["equations"]
            ), query["step"]


def test_widget_figures_get_their_numbers(client):
    kinds = {f[2]["kind"] for f in FIGURES}
    assert {"rotating-frame", "cuboid", "geometry", "euler", "mass-matrix", "opcounts"} <= kinds
    r = client.post("/api/lessons/widgets/cuboid", json={"m": 12, "w": 1, "l": 2, "h": 3})
    assert r.status_code == 200
    d = r.json()
    assert np.allclose(d["I_corner"], [[52, -6, -9], [-6, 40, -18], [-9, -18, 20]])
    assert np.allclose(d["I_center"], np.diag([13, 10, 5]))
    assert d["steiner_difference"] < 1e-12
    # equivalent ellipsoid of a cuboid: a_k = √(5/12)·edge_k, along the edges (descending: h, l, w)
    assert np.allclose(d["ellipsoid"]["semi_axes"], np.sqrt(5 / 12) * np.array([3, 2, 1]))
    assert np.allclose(np.abs(d["ellipsoid"]["axes"]), [[0, 0, 1], [0, 1, 0], [1, 0, 0]])
    r = client.post("/api/lessons/widgets/cuboid", json={"m": 12, "w": 1, "l": 2, "h": 3, "omega": [1, 1, 0]})
    assert np.allclose(r.json()["euler"]["n_c"], np.cross([1, 1, 0], np.diag([13, 10, 5]) @ [1, 1, 0]))
    r = client.post("/api/lessons/widgets/geometry", json={"q": [0.5, 1.0]})
    link2 = r.json()["links"][1]
    assert np.allclose(link2["u_c_in_prev"], [np.cos(1.0) / 2, np.sin(1.0) / 2, 0])
    assert not np.allclose(link2["rotated"], link2["u_c"]), "the lecture's warning: they differ"
    r = client.post("/api/lessons/widgets/mass-matrix", json={"q": [0.0, 0.7], "qd": [1.0, -0.5]})
    d = r.json()
    assert d["positive_definite"] and min(d["eigenvalues"]) > 0
    M = np.array(d["M"])
    assert d["e_kin"] == pytest.approx(0.5 * np.array([1, -0.5]) @ M @ np.array([1, -0.5]))
    rows = client.get("/api/lessons/widgets/opcounts?n_max=6").json()
    assert (
        rows[5]["ne_mul"] == 126 * 6 - 99
        and rows[5]["lagrange_add"] == 25 * 6**4 + 66 * 6**3 + 129 * 36 + 42 * 6 - 96
    )
    assert client.post("/api/lessons/widgets/cuboid", json={"m": -1}).status_code == 422
    assert client.post("/api/lessons/widgets/geometry", json={"q": [1, 2, 3]}).status_code == 422


# --- numbers are computed, not typed ----------------------------------------------------------------------


def _num_spans(html: str) -> list[float]:
    return [float(v.split(",")[0]) for v in re.findall(r'data-value="([^"]+)"', html)]


def test_changing_a_parameter_changes_the_text(tmp_path: Path):
    """Copy lesson 1, change θ in its macro, and see τ₁ in the text follow app.dynamics."""
    shutil.copytree(content.LESSONS_DIR / "01-dynamic-model", tmp_path / "01-dynamic-model")
    before = render.render_lesson(content.load_lessons(tmp_path)[0], "en").html
    toml = tmp_path / "01-dynamic-model" / "lesson.toml"
    toml.write_text(toml.read_text().replace("qdeg=30,45", "qdeg=60,-20"))
    after = render.render_lesson(content.load_lessons(tmp_path)[0], "en").html
    assert before != after
    robot = builtin_robot("lecture-2link")
    for html, qdeg in ((before, (30, 45)), (after, (60, -20))):
        tau = decompose(robot, np.radians(qdeg), np.array([1.0, -1.0]), np.array([1.0, 2.0])).tau
        assert any(abs(v - tau[0]) < 1e-9 for v in _num_spans(html)), f"τ₁ = {tau[0]} not in the text"


def test_placeholders_compute_and_convert():
    robot = builtin_robot("lecture-2link")
    q = np.array([0.3, 0.5])
    tau = decompose(robot, q, np.zeros(2), np.zeros(2)).tau
    assert placeholders.evaluate("tau:lecture-2link:q=0.3,0.5:joint=1").value == pytest.approx(tau[0])
    assert placeholders.evaluate("tau:lecture-2link:q=0.3,0.5:joint=1:unit=N·mm").value == pytest.approx(
        1000 * tau[0]
    )
    assert "N·mm" in placeholders.render("tau:lecture-2link:q=0.3,0.5:joint=1:unit=N·mm", "text")
    tr = newton_euler(robot, q, np.array([1.0, 0.0]), np.zeros(2))
    got = placeholders.evaluate("ne:lecture-2link:q=0.3,0.5:qd=1,0:step=forward.vd.1").value
    assert np.allclose(got, tr.forward[0, 2])
    de = placeholders.render("tau:lecture-2link:q=0.3,0.5:joint=1", "text", lang="de")
    assert "," in de.split(">")[1] and "." not in de.split(">")[1].split("<")[0]
    assert placeholders.render("ops:lagrange_mul:n=6", "math") == "66394"
    for bad in (
        "tau:no-robot:q=1,2",
        "tau:lecture-2link:q=1",
        "ne:lecture-2link:step=forward.vd.9",
        "nope:x",
        "tau:lecture-2link:q=9,9",
        "inertia:cuboid_corner:m=1:w=1:l=1",
    ):
        with pytest.raises(placeholder_spec.PlaceholderError):
            placeholders.evaluate(bad)


ALLOWED_NUMBERS = re.compile(r"\((?:8\.[1-3]|7\.1)\)|Kap\. VII|chapter VII|1-kHz|1 kHz")


def _typed_numbers(text: str) -> list[str]:
    text = re.sub(r"\{\{[^}]*\}\}", "", text)
    text = re.sub(r"^::: .*$", "", text, flags=re.M)
    text = ALLOWED_NUMBERS.sub("", text)
    text = re.sub(r"_\{[^}]*\}", "", text)  # index lists such as I_{1,2,3}
    return re.findall(r"(?<![\w{])\d+[.,]\d+", text)


def test_no_result_is_typed_into_a_lesson():
    """Decimal numbers in the prose are results, and results come from placeholders: outside
    placeholders only equation numbers such as (8.1) may carry a decimal point or comma."""
    assert _typed_numbers("so τ₁ = 17,48 N·m and $g = 9.81$") == ["17,48", "9.81"]
    assert _typed_numbers("(8.1) and {{tau:lecture-2link:q=0.3,0.5}} and $I_{1,2,3}$") == []
    for lesson in LESSONS:
        for lang in ("de", "en"):
            typed = _typed_numbers(render.expand_macros(lesson.body.get(lang), lesson.macros))
            assert not typed, f"{lesson.id}/{lang}.md: typed-in numbers {typed}"


def test_lagrange_part_says_when_the_module_is_missing(monkeypatch):
    lesson = content.get_lesson("lagrange")
    html = render.render_lesson(lesson, "en").html
    if placeholder_kinds.lagrange_module() is not None:
        tau_ne = decompose(
            builtin_robot("lecture-2link"), np.radians([30, 45]), np.array([1.0, -1.0]), np.array([1.0, 2.0])
        ).tau
        assert "pending" not in html and r"c_{12}" in html
        values = re.findall(r"\\left\(([-\d.]+),\\ ([-\d.]+)\\right\)\\,\\mathrm\{N\\,m\}", html)
        assert len(values) == 2 and values[0] == values[1], "Lagrange and Newton–Euler agree in the text"
        assert float(values[0][0]) == pytest.approx(tau_ne[0], rel=1e-3)
    monkeypatch.setattr(placeholder_kinds, "lagrange_module", lambda: None)
    html = render.render_lesson(lesson, "de").html
    assert 'data-requires="lagrange"' in html and "entsteht gerade" in html


def test_markdown_escapes_html_and_reports_errors():
    r = Renderer(lambda s, mode: "X")
    out = r.render("a <script>alert(1)</script> & $x < y$ and [link](/lab/x)")
    assert "<script>" not in out and "&lt;script&gt;" in out and r"\(x &lt; y\)" in out
    assert '<a href="/lab/x">' in out
    for bad in ("::: note\nunclosed", "$$\nx", "a $b", "[x](javascript:alert(1))"):
        with pytest.raises(MarkdownError):
            r.render(bad)


def test_a_broken_lesson_folder_names_the_file(tmp_path: Path):
    shutil.copytree(content.LESSONS_DIR / "09-comparison", tmp_path / "09-comparison")
    (tmp_path / "09-comparison" / "en.md").write_text("no header")
    with pytest.raises(content.LessonError, match=r"en\.md"):
        content.load_lessons(tmp_path)
