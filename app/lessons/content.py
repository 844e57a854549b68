"""Lessons as data: one folder per lesson in ``lessons/`` (top level of the repository)::

    lessons/03-inertia/
        lesson.toml    id, order, [macros], exercises (texts in de and en)
        de.md          +++ TOML header (title, teaser) +++ then the German Markdown body
        en.md          the same in English

``[macros]`` are text snippets shared by both languages: ``@{name}`` in a body is replaced by the
macro before rendering (typically a robot state used by several placeholders and figures, so that it
is written once). Loading checks that every text exists in both languages and that exercise declarations
are complete;
an error names the file and what is missing. The folder is re-read when a file changes (so authors
see edits on reload) — the cache key is the files' modification times.
"""

from __future__ import annotations

import re
import tomllib
from dataclasses import dataclass, field
from pathlib import Path

from .exercise_types import ExerciseError, ExerciseSpec, Text
from .generators import GENERATORS

LESSONS_DIR = Path(__file__).resolve().parents[2] / "lessons"
LANGS = ("de", "en")
_HEADER = re.compile(r"\A\+\+\+\s*\n(.*?)\n\+\+\+\s*\n", re.S)


class LessonError(ValueError):
    """A lesson folder that cannot be loaded; the message names the file."""


@dataclass(frozen=True)
class Lesson:
    id: str
    order: int
    title: Text
    teaser: Text
    body: Text
    exercises: tuple[ExerciseSpec, ...]
    path: Path
    macros: dict[str, str] = field(default_factory=dict)

    def exercise(self, exercise_id: str) -> ExerciseSpec:
        for e in self.exercises:
            if e.id == exercise_id:
                return e
        raise KeyError(exercise_id)


def _read_md(path: Path) -> tuple[dict, str]:
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as exc:
        raise LessonError(f"{path}: cannot be read ({exc.strerror})") from None
    m = _HEADER.match(text)
    if not m:
        raise LessonError(f"{path}: must start with a TOML header between '+++' lines")
    try:
        header = tomllib.loads(m.group(1))
    except tomllib.TOMLDecodeError as exc:
        raise LessonError(f"{path}: TOML header: {exc}") from None
    for key in ("title", "teaser"):
        if not isinstance(header.get(key), str) or not header[key].strip():
            raise LessonError(f"{path}: the header needs '{key} = \"…\"'")
    return header, text[m.end() :]


def load_lesson(folder: Path) -> Lesson:
    toml_path = folder / "lesson.toml"
    try:
        with toml_path.open("rb") as fh:
            data = tomllib.load(fh)
    except OSError:
        raise LessonError(f"{toml_path}: missing") from None
    except tomllib.TOMLDecodeError as exc:
        raise LessonError(f"{toml_path}: {exc}") from None
    lid = data.get("id")
    if not isinstance(lid, str) or not re.match(r"^[a-z0-9-]+$", lid):
        raise LessonError(f"{toml_path}: 'id' must be lower-case letters, digits and '-'")
    if not isinstance(data.get("order"), int):
        raise LessonError(f"{toml_path}: 'order' must be an integer")
    headers, bodies = {}, {}
    for lang in LANGS:
        headers[lang], bodies[lang] = _read_md(folder / f"{lang}.md")
    try:
        exercises = tuple(ExerciseSpec.from_toml(lid, e, GENERATORS) for e in data.get("exercises", []))
    except ExerciseError as exc:
        raise LessonError(f"{toml_path}: {exc}") from None
    ids = [e.id for e in exercises]
    if len(set(ids)) != len(ids):
        raise LessonError(f"{toml_path}: exercise ids must be unique, got {ids}")
    macros = data.get("macros", {})
    if not isinstance(macros, dict) or not all(isinstance(v, str) for v in macros.values()):
        raise LessonError(f"{toml_path}: [macros] must map names to strings")
    return Lesson(
        id=lid,
        order=data["order"],
        title=Text(headers["de"]["title"], headers["en"]["title"]),
        teaser=Text(headers["de"]["teaser"], headers["en"]["teaser"]),
        body=Text(bodies["de"], bodies["en"]),
        exercises=exercises,
        path=folder,
        macros=dict(macros),
    )


_cache: dict[Path, tuple[tuple, list[Lesson]]] = {}


def _fingerprint(root: Path) -> tuple:
    return tuple(sorted((str(p), p.stat().st_mtime_ns) for p in root.glob("*/*") if p.is_file()))


def load_lessons(root: Path = LESSONS_DIR) -> list[Lesson]:
    """All lessons under ``root``, sorted by ``order`` (re-read when a file there changes)."""
    root = Path(root)
    fp = _fingerprint(root)
    hit = _cache.get(root)
    if hit and hit[0] == fp:
        return hit[1]
    lessons = sorted(
        (load_lesson(d) for d in root.iterdir() if (d / "lesson.toml").is_file()),
        key=lambda x: (x.order, x.id),
    )
    ids = [x.id for x in lessons]
    if len(set(ids)) != len(ids):
        raise LessonError(f"{root}: lesson ids must be unique, got {ids}")
    _cache[root] = (fp, lessons)
    return lessons


def get_lesson(lesson_id: str, root: Path = LESSONS_DIR) -> Lesson:
    for lesson in load_lessons(root):
        if lesson.id == lesson_id:
            return lesson
    raise KeyError(lesson_id)
