"""A lesson body → HTML (placeholders filled, figures and boxes built), and the page around it.

Figures (``::: figure <kind> key=value …`` with the caption as the block's Markdown):

* ``lab`` — the lab's 3D view at a prepared state: an iframe of ``/lab/{robot}?…&embed=1``
  (keys: robot, q | qdeg, qd, qdd, g, fr, fN, nN, parts, units, height; or ``state=`` in placeholder
  syntax, ``state=lecture-2link:qdeg=30,45:qd=1,-1``);
* ``stepper`` — the same with ``mode=ne&step=…`` (the Newton–Euler stepper);
* widgets drawn by ``static/lessons/widgets.js``: ``rotating-frame``, ``cuboid``, ``geometry``,
  ``euler``, ``mass-matrix``, ``opcounts`` (keys become the widget's start values).
"""

from __future__ import annotations

import html
import json
import re
from dataclasses import dataclass, field
from pathlib import Path

from app.dynamics.library import builtin_robot

from . import placeholder_kinds, ui
from .content import Lesson, load_lessons
from .markdown import Renderer
from .placeholder_spec import PlaceholderError, Spec, parse_step, state
from .placeholder_spec import parse as parse_placeholder
from .placeholders import lab_url
from .placeholders import render as render_placeholder

STATIC_LESSONS = Path(__file__).resolve().parents[2] / "static" / "lessons"
WIDGETS = ("rotating-frame", "cuboid", "geometry", "euler", "mass-matrix", "opcounts")
BOXES = ("note", "warning", "slide", "summary", "details", "example")


class RenderError(ValueError):
    """A lesson that does not render (bad placeholder, figure or Markdown); the message says where."""


@dataclass
class Rendered:
    id: str
    lang: str
    title: str
    teaser: str
    html: str
    figures: list[dict] = field(default_factory=list)


def _figure(kind: str, args: dict[str, str], caption: str, lang: str, figures: list[dict]) -> str:
    n = len(figures) + 1
    label = ui.t("page.figure", lang, n=n)
    cap = f'<figcaption><span class="fig-n">{label}</span> {caption}</figcaption>' if caption else ""
    if kind in ("lab", "stepper"):
        if "state" in args:  # state=lecture-2link:qdeg=30,45:qd=1,-1 (placeholder syntax, e.g. from a macro)
            st_spec = parse_placeholder("state:" + args.pop("state"))
            args = {**st_spec.opts, **args, "robot": st_spec.args[0] if st_spec.args else "lecture-2link"}
        rid = args.get("robot", "lecture-2link")
        try:
            robot = builtin_robot(rid)
        except KeyError:
            raise RenderError(f"figure {n}: unknown robot '{rid}'") from None
        spec = Spec(
            kind="figure",
            args=[rid],
            opts={k: v for k, v in args.items() if k != "robot"},
            source=f"figure {kind} robot={rid}",
        )
        st = state(spec, robot)
        extra = {k: args[k] for k in ("parts", "units") if k in args}
        if kind == "stepper":
            step = args.get("step", "forward.omega.1")
            parse_step(step, robot.dof, f"figure {n}")
            extra.update(mode="ne", step=step)
        src = lab_url(robot, st, lang=lang, embed=True, extra=extra)
        link = lab_url(robot, st, lang=lang, extra=extra)
        height = int(args.get("height", 460 if kind == "lab" else 780))
        figures.append({"kind": kind, "url": src, "link": link, "robot": rid})
        return (
            f'<figure class="lesson-figure lab-figure" id="fig-{n}">'
            f'<div class="frame" style="height:{height}px">'
            f'<iframe src="{html.escape(src)}" loading="lazy" title="{html.escape(label)}"></iframe></div>'
            f'{cap}<a class="open-lab" href="{html.escape(link)}" target="_blank">'
            f"{ui.t('page.open_lab', lang)} ↗</a></figure>"
        )
    if kind in WIDGETS:
        figures.append({"kind": kind, "config": dict(args)})
        return (
            f'<figure class="lesson-figure widget-figure" id="fig-{n}">'
            f'<div class="widget" data-widget="{kind}" data-config="{html.escape(json.dumps(args))}">'
            f'<p class="widget-loading">{ui.t("page.loading", lang)}</p></div>{cap}</figure>'
        )
    raise RenderError(f"figure {n}: unknown kind '{kind}' (lab, stepper, {', '.join(WIDGETS)})")


def expand_macros(text: str, macros: dict[str, str]) -> str:
    """Replace ``@{name}`` by ``macros[name]`` (an unknown name is an error)."""

    def sub(m: re.Match) -> str:
        if m.group(1) not in macros:
            raise RenderError(f"unknown macro @{{{m.group(1)}}} (lesson.toml [macros] has {sorted(macros)})")
        return macros[m.group(1)]

    return re.sub(r"@\{([\w-]+)\}", sub, text)


def render_body(
    markdown_text: str, lang: str, figures: list[dict] | None = None, macros: dict[str, str] | None = None
) -> str:
    """Markdown with placeholders and fenced blocks → HTML, in ``lang``."""
    figures = [] if figures is None else figures
    markdown_text = expand_macros(markdown_text, macros or {})

    def block(kind: str, args: dict[str, str], inner: str) -> str:
        if kind == "figure":
            fig_kind = next(iter(args), "")
            rest = {k: v for k, v in args.items() if k != fig_kind}
            return _figure(fig_kind, rest, inner.removeprefix("<p>").removesuffix("</p>"), lang, figures)
        if kind == "requires":  # ::: requires lagrange — shown only if that dynamics module is there
            module = next(iter(args), "")
            if module != "lagrange":
                raise RenderError(f"'::: requires {module}': only 'lagrange' is known")
            if placeholder_kinds.lagrange_module() is not None:
                return inner
            return (
                f'<aside class="box box-note pending" data-requires="{module}">'
                f'<div class="box-title">{ui.t("box.note", lang)}</div>'
                f"<p>{ui.t('page.module_pending', lang, module='app.dynamics.' + module)}</p></aside>"
            )
        if kind == "details":
            return (
                f'<details class="box box-details"><summary>{ui.t("box.details", lang)}</summary>'
                f"{inner}</details>"
            )
        if kind in BOXES:
            return (
                f'<aside class="box box-{kind}"><div class="box-title">{ui.t("box." + kind, lang)}</div>'
                f"{inner}</aside>"
            )
        raise RenderError(f"unknown block '::: {kind}' ({', '.join(('figure', *BOXES))})")

    def skip(kind: str, args: dict[str, str]) -> bool:
        return (
            kind == "requires"
            and next(iter(args), "") == "lagrange"
            and placeholder_kinds.lagrange_module() is None
        )

    renderer = Renderer(lambda s, mode: render_placeholder(s, mode, lang=lang), block, skip)
    return renderer.render(markdown_text)


def render_lesson(lesson: Lesson, lang: str) -> Rendered:
    figures: list[dict] = []
    try:
        body = render_body(lesson.body.get(lang), lang, figures, lesson.macros)
    except (PlaceholderError, RenderError, ValueError) as exc:
        raise RenderError(f"lesson {lesson.id} ({lang}.md): {exc}") from exc
    return Rendered(lesson.id, lang, lesson.title.get(lang), lesson.teaser.get(lang), body, figures)


# --- the page --------------------------------------------------------------------------------------------


def _template(name: str) -> str:
    return (STATIC_LESSONS / name).read_text(encoding="utf-8")


def _fill(template: str, values: dict[str, str]) -> str:
    for k, v in values.items():
        template = template.replace("@@" + k + "@@", v)
    if "@@" in template:
        raise RenderError("the page template has an unfilled slot")
    return template


def _json_script(data) -> str:
    return json.dumps(data, ensure_ascii=False).replace("</", "<\\/")


def page_html(lesson: Lesson, lang: str, root=None) -> str:
    """The whole lesson page (static/lessons/lesson.html with the rendered body)."""
    lessons = load_lessons(root) if root else load_lessons()
    r = render_lesson(lesson, lang)
    idx = [x.id for x in lessons].index(lesson.id)
    nav = []
    if idx > 0:
        p = lessons[idx - 1]
        nav.append(
            f'<a class="prev" rel="prev" href="/lessons/{p.id}?lang={lang}">← '
            f"{html.escape(ui.t('page.prev', lang, title=p.title.get(lang)))}</a>"
        )
    if idx + 1 < len(lessons):
        nx = lessons[idx + 1]
        nav.append(
            f'<a class="next" rel="next" href="/lessons/{nx.id}?lang={lang}">'
            f"{html.escape(ui.t('page.next', lang, title=nx.title.get(lang)))} →</a>"
        )
    data = {
        "lesson": lesson.id,
        "lang": lang,
        "number": idx + 1,
        "exercises": [e.id for e in lesson.exercises],
        "lessons": [{"id": x.id, "exercises": [e.id for e in x.exercises]} for x in lessons],
        "ui": ui.bundle(lang),
    }
    return _fill(
        _template("lesson.html"),
        {
            "LANG": lang,
            "TITLE": html.escape(r.title),
            "TEASER": html.escape(r.teaser),
            "NUMBER": html.escape(ui.t("page.lesson_n", lang, n=idx + 1)),
            "BODY": r.html,
            "NAV": "".join(nav),
            "DATA": _json_script(data),
            "UI_LESSONS": ui.t("page.lessons", lang),
            "UI_EXERCISES": ui.t("page.exercises", lang),
            "UI_EXERCISES_HINT": ui.t("page.exercises_hint", lang),
            "UI_SEED": ui.t("page.seed", lang),
            "UI_SEED_CHANGE": ui.t("page.seed_change", lang),
            "UI_EXPORT": ui.t("page.export", lang),
            "UI_IMPORT": ui.t("page.import", lang),
            "UI_LANG": ui.t("page.lang", lang),
            "UI_LOADING": ui.t("page.loading", lang),
            "UI_HOME": ui.t("page.home", lang),
        },
    )


def index_html(lang: str, root=None) -> str:
    """The lesson list page (static/lessons/index.html)."""
    lessons = load_lessons(root) if root else load_lessons()
    items = []
    for k, x in enumerate(lessons, start=1):
        items.append(
            f'<li data-lesson="{x.id}"><a href="/lessons/{x.id}?lang={lang}">'
            f'<span class="n">{k}</span><span class="t">{html.escape(x.title.get(lang))}</span>'
            f'<span class="teaser">{html.escape(x.teaser.get(lang))}</span>'
            f'<span class="progress" data-total="{len(x.exercises)}"></span></a></li>'
        )
    data = {
        "lang": lang,
        "lessons": [{"id": x.id, "exercises": [e.id for e in x.exercises]} for x in lessons],
        "ui": ui.bundle(lang),
    }
    return _fill(
        _template("index.html"),
        {
            "LANG": lang,
            "TITLE": html.escape(ui.t("page.index_title", lang)),
            "INTRO": html.escape(ui.t("page.index_intro", lang)),
            "ITEMS": "".join(items),
            "DATA": _json_script(data),
            "UI_LESSONS": ui.t("page.lessons", lang),
            "UI_SEED": ui.t("page.seed", lang),
            "UI_SEED_CHANGE": ui.t("page.seed_change", lang),
            "UI_EXPORT": ui.t("page.export", lang),
            "UI_IMPORT": ui.t("page.import", lang),
            "UI_LANG": ui.t("page.lang", lang),
            "UI_HOME": ui.t("page.home", lang),
        },
    )


def not_found_html(lang: str) -> str:
    return (
        f'<!doctype html><html lang="{lang}"><meta charset="utf-8"><title>404</title>'
        f'<link rel="stylesheet" href="/static/css/app.css"><body><main class="start"><p>'
        f'{ui.t("page.not_found", lang)} <a href="/lessons?lang={lang}">{ui.t("page.lessons", lang)}</a>'
        f"</p></main></body></html>"
    )
