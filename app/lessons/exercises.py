"""Exercises: seeded instances, their public view (no reference values) and checking on the server.

An exercise is declared in a lesson's ``lesson.toml`` (texts in German and English) and names a
*generator* in :mod:`.generators`, which draws the parameters from a seed and computes the reference
answer with :mod:`app.dynamics`; the types (spec, instance, field, mistake) are in
:mod:`.exercise_types`. Kinds:

* ``numeric`` — one number with a unit (other units of the same family are accepted),
* ``vector`` / ``matrix`` — entries with one unit,
* ``multi`` — several named quantities (e.g. the Newton–Euler steps ²ω_2, ²ω̇_2, ²v̇_2),
* ``choice`` — one or several options, ``ordering`` — items to put in order,
* ``symbolic`` — formulas (``{"<field>": {"value": "m2*a2^2/4"}}``), read by :mod:`.symbolic.parser` and
  compared term by term with a sympy reference (:mod:`.symbolic.check`).

The seed of an instance is derived from the student's seed, the lesson and the exercise
(:func:`derive_seed`), so the same seed always gives the same numbers. Hints come one per wrong
attempt; after the last hint (or on "show solution") the worked solution is returned, and for
Newton–Euler quantities a deep link into the lab's stepper at the first quantity that differs.
The server keeps no state: the page sends the attempt count with each answer.
"""

from __future__ import annotations

import hashlib
import html
import re
from collections.abc import Mapping

import numpy as np

from . import fmt, ui
from .exercise_types import ExerciseSpec, Field, Instance, Text
from .generators import GENERATORS
from .markdown import Renderer
from .placeholder_spec import Quantity
from .placeholders import render as render_placeholder
from .symbolic import check as symbolic
from .symbolic import names as symbolic_names
from .units import FAMILIES, AnswerError, to_si, unit_tex, unit_text

SEED_RE = re.compile(r"^[A-Za-z0-9_-]{1,40}$")


def derive_seed(student_seed: str, lesson_id: str, exercise_id: str) -> int:
    """A 63-bit seed from the student's seed and the exercise (sha256; stable across Python runs)."""
    if not SEED_RE.match(str(student_seed)):
        raise ValueError("the seed must be 1–40 letters, digits, '-' or '_'")
    h = hashlib.sha256(f"{student_seed}|{lesson_id}|{exercise_id}".encode()).digest()
    return int.from_bytes(h[:8], "big") >> 1


def make_instance(spec: ExerciseSpec, student_seed: str) -> Instance:
    """The instance of ``spec`` for a student's seed (the same seed always gives the same numbers)."""
    seed = derive_seed(student_seed, spec.lesson, spec.id)
    rng = np.random.default_rng(seed)
    inst = Instance(spec=spec, seed=seed, vars={})
    GENERATORS[spec.generator](inst, rng, spec.params)
    for f in inst.fields:
        if not f.unit:
            f.unit = spec.unit or next(iter(FAMILIES[f.family]))
    return inst


def _md(text: str, lang: str, variables: Mapping[str, Quantity]) -> str:
    return Renderer(lambda s, mode: render_placeholder(s, mode, lang=lang, variables=variables)).render(text)


def public_view(inst: Instance, lang: str) -> dict:
    """What the page may see before an answer: texts, fields with units, options — no reference."""
    spec = inst.spec
    out = {
        "id": spec.id,
        "kind": spec.kind,
        "title": spec.title.get(lang),
        "prompt": _md(spec.prompt.get(lang), lang, inst.vars),
        "hints": len(spec.hints),
        # the relative tolerance the checker applies (its fields' own, so exact fields report 0)
        "tolerance": max((f.rtol for f in inst.fields), default=spec.rtol),
    }
    if spec.kind in ("choice", "ordering"):
        texts = {o.id: o.text.get(lang) for o in spec.options}
        out["multiple"] = spec.multiple or len(inst.correct) > 1 if spec.kind == "choice" else False
        out["options"] = [
            {
                "id": oid,
                "html": Renderer(
                    lambda s, mode: render_placeholder(s, mode, lang=lang, variables=inst.vars)
                ).inline(texts[oid]),
            }
            for oid in inst.options
        ]
    elif spec.kind == "symbolic":
        out["fields"] = [_symbolic_view(f, lang) for f in inst.fields]
    else:
        out["fields"] = [
            {
                "key": f.key,
                "label": f.label_tex,
                "shape": list(f.shape),
                "unit": f.unit,
                "units": [{"id": u, "text": unit_text(u), "tex": unit_tex(u)} for u in FAMILIES[f.family]],
                "family": f.family,
            }
            for f in inst.fields
        ]
    return out


def _symbolic_view(f: Field, lang: str) -> dict:
    """A formula field: its label, the names it allows (with TeX and spellings) and the grammar's help."""
    names = symbolic.field_symbols(f)
    return {
        "key": f.key,
        "label": f.label_tex,
        "shape": [],
        "unit": "",
        "units": [{"id": "", "text": "", "tex": ""}],
        "family": "one",
        "symbols": [
            {
                "name": n,
                "tex": symbolic_names.tex(n),
                "plain": symbolic_names.plain(n),
                "spellings": symbolic_names.aliases(n),
            }
            for n in names
        ],
        "help": ui.t("ex.sym.help", lang),
    }


# --- checking ----------------------------------------------------------------------------------------


def _close(a: np.ndarray, r: np.ndarray, rtol: float, atol: float) -> np.ndarray:
    """Element-wise: |a − r| ≤ rtol·scale, scale = max(|r|∞, atol/rtol) for vectors and matrices,
    max(|r|, atol/rtol) for numbers (so entries near zero are judged against the whole quantity)."""
    scale = max(float(np.max(np.abs(r))) if r.size else 0.0, atol / rtol if rtol else atol)
    tol = rtol * scale if rtol else atol
    return np.abs(a - r) <= tol * (1 + 1e-9)


def _read_field(f: Field, raw) -> tuple[np.ndarray, str]:
    """The student's entries for one field in SI, and the chosen unit."""
    if not isinstance(raw, Mapping):
        raise AnswerError("answer.bad")
    unit = raw.get("unit") or f.unit
    value = raw.get("value")
    shape = f.shape
    if not isinstance(unit, str) or len(unit) > 20:
        raise AnswerError("answer.bad")
    if shape == ():
        if not isinstance(value, (str, int, float)) or isinstance(value, bool):
            raise AnswerError("answer.bad")
        v, chosen = to_si(str(value), unit, f.family)
        return np.array(v), chosen
    flat = np.ravel(np.array(value, dtype=object)) if isinstance(value, list) else None
    size = int(np.prod(shape))
    if flat is None or flat.size != size:
        raise AnswerError("answer.shape", n=size)
    vals, chosen = [], unit
    for x in flat:
        if not isinstance(x, (str, int, float)) or isinstance(x, bool):
            raise AnswerError("answer.bad")
        v, chosen = to_si(str(x), unit, f.family)
        vals.append(v)
    return np.array(vals, dtype=float).reshape(shape), chosen


def _field_feedback(f: Field, a: np.ndarray, chosen: str, lang: str) -> tuple[bool, str]:
    r = np.asarray(f.reference, dtype=float)
    ok = _close(a, r, f.rtol, f.atol)
    if ok.all():
        return True, ""
    for m in f.mistakes:
        if np.all(_close(a, np.asarray(m.value, dtype=float), f.rtol, f.atol)):
            return False, m.message.get(lang) if isinstance(m.message, Text) else ui.t(m.message, lang)
    units = FAMILIES[f.family]
    for u, fac in units.items():
        if (
            u != chosen
            and fac != units[chosen]
            and np.all(_close(a / units[chosen] * fac, r, f.rtol, f.atol))
        ):
            return False, ui.t(
                "fb.unit_mismatch", lang, unit=unit_text(u) or "1", chosen=unit_text(chosen) or "1"
            )
    if np.any(r) and np.all(_close(-a, r, f.rtol, f.atol)):
        return False, ui.t("fb.sign", lang)
    if r.ndim == 0:
        return False, ui.t("fb.too_large" if a > r else "fb.too_small", lang)
    if r.ndim == 1:
        names = "xyz" if r.shape == (3,) else [str(k + 1) for k in range(r.size)]
        which = ", ".join(names[k] for k in range(r.size) if not ok[k])
        return False, ui.t("fb.components", lang, which=which)
    return False, ui.t("fb.entries", lang, n=int((~ok).sum()))


def check(inst: Instance, answer: Mapping, *, attempts: int, give_up: bool, lang: str) -> dict:
    """Judge ``answer`` (see the module docstring for its shape) → the feedback record for the page."""
    spec = inst.spec
    attempts = max(1, min(int(attempts), 99))
    result: dict = {
        "correct": False,
        "status": "wrong",
        "message": "",
        "fields": {},
        "first_wrong": None,
        "hints": [],
        "solution": None,
        "stepper": None,
        "reference": None,
    }
    try:
        if spec.kind == "choice":
            correct, message = _check_choice(inst, answer, lang)
        elif spec.kind == "ordering":
            correct, message = _check_order(inst, answer, lang)
        elif spec.kind == "symbolic":
            correct, message = _check_symbolic(inst, answer, lang, result)
        else:
            correct, message = _check_fields(inst, answer, lang, result)
    except AnswerError as exc:
        if not give_up:
            # the page shows the message as HTML: the student's own text in it is escaped
            params = {k: _esc(str(v)) for k, v in exc.params.items()}
            result.update(status="invalid", message=ui.t(exc.key, lang, **params))
            return result
        correct, message = False, ""
    result["correct"] = correct
    result["status"] = "correct" if correct else "wrong"
    result["message"] = message
    vars_ = inst.vars
    if not correct:
        n_hints = min(attempts, len(spec.hints))
        result["hints"] = [_md(h.get(lang), lang, vars_) for h in spec.hints[:n_hints]]
        remaining = len(spec.hints) + 1 - attempts
        if remaining > 0 and not give_up:
            result["message"] += " " + ui.t("fb.solution_after", lang, n=remaining)
    if correct or give_up or attempts > len(spec.hints):
        result["solution"] = solution_html(inst, lang)
        result["reference"] = reference_text(inst, lang)
        if inst.stepper is not None and inst.fields:
            step = result["first_wrong"] or next((f.step for f in inst.fields if f.step), None)
            if step:
                result["stepper"] = {
                    "url": inst.stepper(step),
                    "step": step,
                    "label": _step_label(inst, step),
                }
    result["message"] = result["message"].strip()
    return result


def _step_label(inst: Instance, step: str) -> str:
    for f in inst.fields:
        if f.step == step:
            return f.label_tex
    return step


def _check_fields(inst: Instance, answer: Mapping, lang: str, result: dict) -> tuple[bool, str]:
    if not isinstance(answer, Mapping):
        raise AnswerError("answer.bad")
    wrong_labels = []
    for f in inst.fields:
        raw = answer.get(f.key)
        if raw is None:
            raise AnswerError("answer.missing", field=f.key)
        a, chosen = _read_field(f, raw)
        ok, msg = _field_feedback(f, a, chosen, lang)
        result["fields"][f.key] = {"correct": ok, "message": msg}
        if not ok:
            wrong_labels.append(f)
            if result["first_wrong"] is None and f.step:
                result["first_wrong"] = f.step
    if not wrong_labels:
        return True, ui.t("fb.correct", lang)
    if len(inst.fields) == 1:
        return False, (ui.t("fb.wrong", lang) + " " + result["fields"][inst.fields[0].key]["message"]).strip()
    msg = ui.t("fb.wrong_fields", lang, fields=", ".join(f"\\({f.label_tex}\\)" for f in wrong_labels))
    if result["first_wrong"]:
        msg += " " + ui.t("fb.first_wrong", lang, step=f"\\({_step_label(inst, result['first_wrong'])}\\)")
    return False, msg


def _check_symbolic(inst: Instance, answer: Mapping, lang: str, result: dict) -> tuple[bool, str]:
    if not isinstance(answer, Mapping):
        raise AnswerError("answer.bad")
    wrong = []
    for f in inst.fields:
        raw = answer.get(f.key)
        if raw is None:
            raise AnswerError("answer.missing", field=f.key)
        ok, msg = symbolic.check_field(f, raw, lang)
        result["fields"][f.key] = {"correct": ok, "message": msg}
        if not ok:
            wrong.append(f)
    if not wrong:
        return True, ui.t("fb.correct", lang)
    if len(inst.fields) == 1:
        return False, (ui.t("fb.wrong", lang) + " " + result["fields"][inst.fields[0].key]["message"]).strip()
    return False, ui.t("fb.wrong_fields", lang, fields=", ".join(f"\\({f.label_tex}\\)" for f in wrong))


def _check_choice(inst: Instance, answer: Mapping, lang: str) -> tuple[bool, str]:
    chosen = answer.get("choice") if isinstance(answer, Mapping) else None
    if not isinstance(chosen, list) or not chosen or not all(isinstance(c, str) for c in chosen):
        raise AnswerError("answer.choice")
    if any(c not in inst.options for c in chosen):
        raise AnswerError("answer.bad")
    right = set(inst.correct)
    got = set(chosen)
    if got == right:
        return True, ui.t("fb.correct", lang)
    if got & right and len(right) > 1:
        return False, ui.t("fb.choice_partial", lang)
    return False, ui.t("fb.choice_wrong", lang)


def _check_order(inst: Instance, answer: Mapping, lang: str) -> tuple[bool, str]:
    order = answer.get("order") if isinstance(answer, Mapping) else None
    if not isinstance(order, list) or sorted(map(str, order)) != sorted(inst.correct):
        raise AnswerError("answer.bad")
    if list(order) == inst.correct:
        return True, ui.t("fb.correct", lang)
    pos = next(k for k, (a, b) in enumerate(zip(order, inst.correct, strict=True)) if a != b) + 1
    return False, ui.t("fb.order_wrong", lang, pos=pos)


def solution_html(inst: Instance, lang: str) -> str:
    """The worked solution: the exercise's text (with its numbers) plus per-field worked equations."""
    parts = [_md(inst.spec.solution.get(lang), lang, inst.vars)]
    worked = [f.worked for f in inst.fields if f.worked]
    if worked:
        tex = r" \\[4pt] ".join(worked)
        parts.append(
            f'<div class="math-display worked">\\[\\begin{{gathered}}{_esc(tex)}\\end{{gathered}}\\]</div>'
        )
    if inst.solution_link:
        parts.append(
            f'<p><a class="lab-link" href="{_esc(inst.solution_link)}" target="_blank">'
            f"{ui.t('page.open_lab', lang)}</a></p>"
        )
    return "\n".join(parts)


def reference_text(inst: Instance, lang: str) -> list[dict]:
    """The reference answer for display (only sent together with the solution)."""
    spec = inst.spec
    if spec.kind in ("choice", "ordering"):
        texts = {o.id: o.text.get(lang) for o in spec.options}
        return [
            {
                "key": c,
                "html": Renderer(
                    lambda s, m: render_placeholder(s, m, lang=lang, variables=inst.vars)
                ).inline(texts[c]),
            }
            for c in inst.correct
        ]
    if spec.kind == "symbolic":
        return [
            {
                "key": f.key,
                "label": f.label_tex,
                "tex": symbolic.latex(f.reference),
                "value": symbolic.plain(f.reference),
                "unit": "",
            }
            for f in inst.fields
        ]
    out = []
    for f in inst.fields:
        fac = FAMILIES[f.family][f.unit]
        val = np.asarray(f.reference, dtype=float) / fac
        out.append(
            {
                "key": f.key,
                "label": f.label_tex,
                "tex": fmt.value_tex(val, lang, 4, f.unit),
                "value": val.tolist(),
                "unit": f.unit,
            }
        )
    return out


def _esc(s: str) -> str:
    return html.escape(s, quote=True)
