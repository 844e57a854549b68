"""Lessons: the pages ``/lessons`` and ``/lessons/{id}``, and ``/api/lessons`` (content, seeded exercises,
server-side checking, and the numbers behind the interactive figures). See app/lessons/.

The reference answer of an exercise never leaves the server before the student has answered: the
exercise view has the prompt and the fields; ``…/check`` returns the solution only when the answer is
right, after the last hint, or on "show solution".
"""

from __future__ import annotations

from typing import Annotated, Any, Literal

from fastapi import APIRouter, HTTPException, Path, Query, Request
from fastapi.responses import HTMLResponse
from pydantic import BaseModel, Field

from app.lessons import content, exercises, render, widgets
from app.lessons.exercises import SEED_RE
from app.lessons.symbolic.check import preview as symbolic_preview
from app.lessons.ui import t as ui_text
from app.lessons.units import AnswerError

from .responses import (
    CheckResult,
    CuboidResponse,
    ExerciseView,
    GeometryResponse,
    LessonSummary,
    LessonView,
    MassMatrixResponse,
    SymbolicPreview,
    WidgetOpCountRow,
    errors,
)

router = APIRouter(tags=["lessons"])

Lang = Literal["de", "en"]
LessonId = Annotated[str, Path(max_length=60, pattern=r"^[a-z0-9-]+$")]
ExerciseId = Annotated[str, Path(max_length=60, pattern=r"^[a-z0-9-]+$")]
Seed = Annotated[
    str,
    Query(
        min_length=1,
        max_length=40,
        pattern=SEED_RE.pattern,
        description="the student's seed (letters, digits, - and _)",
    ),
]


def _lang(request: Request, lang: str | None) -> str:
    if lang in ("de", "en"):
        return lang
    accept = request.headers.get("accept-language", "")
    return "de" if accept.lower().startswith("de") else "en"


def _lesson(lesson_id: str) -> content.Lesson:
    try:
        return content.get_lesson(lesson_id)
    except KeyError:
        raise HTTPException(404, f"no lesson '{lesson_id}'") from None


def _spec(lesson: content.Lesson, exercise_id: str) -> exercises.ExerciseSpec:
    try:
        return lesson.exercise(exercise_id)
    except KeyError:
        raise HTTPException(404, f"lesson '{lesson.id}' has no exercise '{exercise_id}'") from None


# --- pages -----------------------------------------------------------------------------------------------


@router.get("/lessons", include_in_schema=False, response_class=HTMLResponse)
def lessons_page(request: Request, lang: Annotated[str | None, Query()] = None):
    return HTMLResponse(render.index_html(_lang(request, lang)))


@router.get("/lessons/{lesson_id}", include_in_schema=False, response_class=HTMLResponse)
def lesson_page(request: Request, lesson_id: str, lang: Annotated[str | None, Query()] = None):
    language = _lang(request, lang)
    try:
        lesson = content.get_lesson(lesson_id)
    except KeyError:
        return HTMLResponse(render.not_found_html(language), status_code=404)
    return HTMLResponse(render.page_html(lesson, language))


# --- content ---------------------------------------------------------------------------------------------


@router.get(
    "/api/lessons",
    response_model=list[LessonSummary],
    response_model_exclude_unset=True,
    summary="The lessons, in the lecture's order",
)
def list_lessons():
    return [
        {
            "id": x.id,
            "title": {"de": x.title.de, "en": x.title.en},
            "teaser": {"de": x.teaser.de, "en": x.teaser.en},
            "order": x.order,
            "exercises": [e.id for e in x.exercises],
        }
        for x in content.load_lessons()
    ]


@router.get(
    "/api/lessons/{lesson_id}",
    response_model=LessonView,
    response_model_exclude_unset=True,
    responses=errors(404, 422),
    summary="One lesson rendered in one language (HTML, figures)",
)
def get_lesson(lesson_id: LessonId, lang: Annotated[Lang, Query()] = "en"):
    lesson = _lesson(lesson_id)
    r = render.render_lesson(lesson, lang)
    return {
        "id": r.id,
        "lang": lang,
        "title": r.title,
        "teaser": r.teaser,
        "html": r.html,
        "figures": r.figures,
        "exercises": [e.id for e in lesson.exercises],
    }


@router.get(
    "/api/lessons/{lesson_id}/exercises",
    response_model=list[ExerciseView],
    response_model_exclude_unset=True,
    responses=errors(404, 422),
    summary="The lesson's exercises drawn from a seed (prompts and fields, no reference values)",
)
def list_exercises(lesson_id: LessonId, seed: Seed, lang: Annotated[Lang, Query()] = "en"):
    lesson = _lesson(lesson_id)
    return [exercises.public_view(exercises.make_instance(s, seed), lang) for s in lesson.exercises]


@router.get(
    "/api/lessons/{lesson_id}/exercises/{exercise_id}",
    response_model=ExerciseView,
    response_model_exclude_unset=True,
    responses=errors(404, 422),
    summary="One exercise drawn from a seed",
)
def get_exercise(
    lesson_id: LessonId, exercise_id: ExerciseId, seed: Seed, lang: Annotated[Lang, Query()] = "en"
):
    spec = _spec(_lesson(lesson_id), exercise_id)
    return exercises.public_view(exercises.make_instance(spec, seed), lang)


class CheckRequest(BaseModel):
    seed: str = Field(min_length=1, max_length=40, pattern=SEED_RE.pattern)
    answer: dict[str, Any] = Field(
        default_factory=dict,
        description='numeric/vector/matrix/multi: {"<field>": {"value": "1,5" | '
        '[...], "unit": "N·m"}}; choice: {"choice": [ids]}; '
        'ordering: {"order": [ids]}',
    )
    attempts: int = Field(1, ge=1, le=999, description="wrong attempts so far including this one")
    give_up: bool = False
    lang: Lang = "en"


@router.post(
    "/api/lessons/{lesson_id}/exercises/{exercise_id}/check",
    response_model=CheckResult,
    response_model_exclude_unset=True,
    responses=errors(404, 413, 422),
    summary="Check an answer on the server: feedback, hints, and the solution when due",
)
def check_exercise(lesson_id: LessonId, exercise_id: ExerciseId, body: CheckRequest):
    spec = _spec(_lesson(lesson_id), exercise_id)
    inst = exercises.make_instance(spec, body.seed)
    return exercises.check(inst, body.answer, attempts=body.attempts, give_up=body.give_up, lang=body.lang)


class PreviewRequest(BaseModel):
    text: str = Field(max_length=4000, description="the formula as typed (app.lessons.symbolic.parser)")
    symbols: list[Annotated[str, Field(max_length=12)]] = Field(
        max_length=20, description="the canonical names the exercise allows (its field's symbols)"
    )
    lang: Lang = "en"


@router.post(
    "/api/lessons/symbolic/preview",
    response_model=SymbolicPreview,
    responses=errors(413, 422),
    summary="A typed formula as the server's parser reads it, in LaTeX (the live preview of formulas)",
)
def preview_formula(body: PreviewRequest):
    try:
        return {"latex": symbolic_preview(body.text, body.symbols)}
    except AnswerError as exc:
        raise HTTPException(422, ui_text(exc.key, body.lang, **exc.params)) from None


# --- numbers for the interactive figures ------------------------------------------------------------------

Pos = Annotated[float, Field(ge=0.0, le=1e4)]
#: a component of ω (rad/s) or ω̇ (rad/s²) for a figure: bounded, so no product overflows to ±∞
Rate = Annotated[float, Field(ge=-1e4, le=1e4)]


class CuboidRequest(BaseModel):
    m: Pos = 12.0
    w: Pos = 1.0
    l: Pos = 2.0
    h: Pos = 3.0
    omega: list[Rate] | None = Field(None, min_length=3, max_length=3)
    omegad: list[Rate] | None = Field(None, min_length=3, max_length=3)


@router.post(
    "/api/lessons/widgets/cuboid",
    response_model=CuboidResponse,
    response_model_exclude_unset=True,
    responses=errors(413, 422),
    summary=(
        "The lecture's cuboid: ᴬI (corner), ᶜI (centre), Steiner, principal axes, inertia ellipsoid, "
        "Euler's n_C"
    ),
)
def widget_cuboid(body: CuboidRequest):
    try:
        return widgets.cuboid(body.m, body.w, body.l, body.h, body.omega, body.omegad)
    except ValueError as exc:
        raise HTTPException(422, str(exc)) from None


class StateBody(BaseModel):
    robot: Literal["lecture-2link", "planar-3r", "pendulum"] = "lecture-2link"
    q: list[float] = Field(min_length=1, max_length=3)
    qd: list[float] | None = Field(None, min_length=1, max_length=3)


def _check_len(body: StateBody):
    from app.dynamics.library import builtin_robot

    n = builtin_robot(body.robot).dof
    for name, v in (("q", body.q), ("qd", body.qd)):
        if v is not None and len(v) != n:
            raise HTTPException(422, f"{name} needs {n} values for {body.robot}, got {len(v)}")
        if v is not None and any(abs(x) > 1e3 for x in v):
            raise HTTPException(422, f"{name} is out of range")


@router.post(
    "/api/lessons/widgets/geometry",
    response_model=GeometryResponse,
    response_model_exclude_unset=True,
    responses=errors(413, 422),
    summary="Neighbouring links: ⁱu_{i+1}, ⁱu_Ci and the warning ⁱ⁺¹_iR·ⁱu_C{i+1} ≠ ⁱ⁺¹u_C{i+1}",
)
def widget_geometry(body: StateBody):
    _check_len(body)
    return widgets.geometry(body.q, body.robot)


@router.post(
    "/api/lessons/widgets/mass-matrix",
    response_model=MassMatrixResponse,
    response_model_exclude_unset=True,
    responses=errors(413, 422),
    summary="M(θ), its eigenvalues and e_kin = ½θ̇ᵀMθ̇",
)
def widget_mass_matrix(body: StateBody):
    _check_len(body)
    return widgets.mass_matrix(body.q, body.qd, body.robot)


@router.get(
    "/api/lessons/widgets/opcounts",
    response_model=list[WidgetOpCountRow],
    response_model_exclude_unset=True,
    responses=errors(422),
    summary="The lecture's operation counts for n = 1 … n_max",
)
def widget_opcounts(n_max: Annotated[int, Query(ge=1, le=30)] = 12):
    return widgets.opcounts(n_max)
