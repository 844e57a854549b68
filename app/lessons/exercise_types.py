"""The types of an exercise: its declaration in lesson.toml (:class:`ExerciseSpec`, with :class:`Text` in
German and English and :class:`Option` for choice and ordering), and an instance drawn from a seed
(:class:`Instance`, whose :class:`Field` s carry the reference value in SI and typical
:class:`Mistake` s). The generators (:mod:`.generators`) fill instances; :mod:`.exercises` makes,
shows and checks them.

Kinds: ``numeric`` (one number with a unit), ``vector`` / ``matrix`` (entries with one unit), ``multi``
(several named quantities), ``choice`` (one or several options), ``ordering`` (items to put in order) and
``symbolic`` (formulas, checked by :mod:`.symbolic`: the reference is a sympy expression).

>>> Text("Kraft", "force").get("de")
'Kraft'
>>> Field("answer", "tau_1", "torque", "N·m", reference=[1.0, 2.0]).shape
(2,)
"""

from __future__ import annotations

import re
from collections.abc import Callable, Collection, Mapping
from dataclasses import dataclass, field

import numpy as np

from .placeholder_spec import Quantity
from .units import family_of

KINDS = ("numeric", "vector", "matrix", "multi", "choice", "ordering", "symbolic")


class ExerciseError(ValueError):
    """A malformed exercise declaration (raised while loading lessons; the message names it)."""


# --- declarations ----------------------------------------------------------------------------------


@dataclass(frozen=True)
class Text:
    de: str
    en: str

    def get(self, lang: str) -> str:
        return self.de if lang == "de" else self.en

    @classmethod
    def of(cls, data, where: str) -> Text:
        if (
            not isinstance(data, Mapping)
            or not isinstance(data.get("de"), str)
            or not isinstance(data.get("en"), str)
            or not data["de"].strip()
            or not data["en"].strip()
        ):
            raise ExerciseError(f"{where}: needs a German and an English text (de = …, en = …)")
        return cls(data["de"], data["en"])


@dataclass(frozen=True)
class Option:
    id: str
    text: Text
    correct: bool = False


@dataclass(frozen=True)
class ExerciseSpec:
    """One exercise as declared in lesson.toml."""

    lesson: str
    id: str
    kind: str
    generator: str
    params: dict
    title: Text
    prompt: Text
    hints: tuple[Text, ...]
    solution: Text
    unit: str = ""
    rtol: float = 0.01
    atol: float = 1e-3
    options: tuple[Option, ...] = ()
    multiple: bool = False
    labels: dict = field(default_factory=dict)

    @classmethod
    def from_toml(cls, lesson: str, data: Mapping, generators: Collection[str]) -> ExerciseSpec:
        """The declaration ``data`` (one ``[[exercises]]`` table) checked; ``generators``: the known names."""
        eid = data.get("id")
        if not isinstance(eid, str) or not re.match(r"^[a-z0-9-]+$", eid):
            raise ExerciseError(f"lesson {lesson}: an exercise needs an id of a-z, 0-9 and '-'")
        where = f"lesson {lesson}, exercise {eid}"
        kind = data.get("kind")
        if kind not in KINDS:
            raise ExerciseError(f"{where}: kind must be one of {', '.join(KINDS)}, got {kind!r}")
        gen = data.get("generator", {"choice": "choice", "ordering": "ordering"}.get(kind, ""))
        if gen not in generators:
            raise ExerciseError(f"{where}: unknown generator {gen!r}")
        hints = tuple(Text.of(h, f"{where}, hint {k + 1}") for k, h in enumerate(data.get("hints", [])))
        if not 1 <= len(hints) <= 4:
            raise ExerciseError(f"{where}: give one to four hints")
        options = tuple(
            Option(str(o.get("id")), Text.of(o, f"{where}, option {o.get('id')}"), bool(o.get("correct")))
            for o in data.get("options", data.get("items", []))
        )
        unit = str(data.get("unit", ""))
        if unit:
            try:
                family_of(unit)
            except KeyError:
                raise ExerciseError(f"{where}: unknown unit {unit!r}") from None
        labels = {k: Text.of(v, f"{where}, label {k}") for k, v in (data.get("labels") or {}).items()}
        return cls(
            lesson=lesson,
            id=eid,
            kind=kind,
            generator=gen,
            params=dict(data.get("params", {})),
            title=Text.of(data.get("title"), f"{where}, title"),
            prompt=Text.of(data.get("prompt"), f"{where}, prompt"),
            hints=hints,
            solution=Text.of(data.get("solution"), f"{where}, solution"),
            unit=unit,
            rtol=float(data.get("rtol", 0.01)),
            atol=float(data.get("atol", 1e-3)),
            options=options,
            multiple=bool(data.get("multiple", False)),
            labels=labels,
        )


# --- instances ---------------------------------------------------------------------------------------


@dataclass
class Mistake:
    """A typical wrong answer: if the student's value matches ``value``, say ``message`` (ui key or Text)."""

    value: object
    message: str | Text


@dataclass
class Field:
    """One quantity the student enters. ``reference`` in SI; ``shape`` () for a number. A symbolic field's
    ``reference`` is a sympy expression and ``symbols`` the canonical names it allows
    (:mod:`.symbolic.names`); its mistakes' values are expressions too."""

    key: str
    label_tex: str
    family: str
    unit: str
    reference: object
    rtol: float = 0.01
    atol: float = 1e-3
    step: str | None = None  # the stepper's step id for Newton–Euler quantities
    mistakes: list[Mistake] = field(default_factory=list)
    worked: str = ""  # LaTeX lines of the worked solution for this quantity
    symbols: tuple[str, ...] = ()  # symbolic fields: the names the answer may use

    @property
    def shape(self) -> tuple[int, ...]:
        if self.symbols:
            return ()
        return tuple(np.shape(self.reference))


@dataclass
class Instance:
    """An exercise drawn from a seed: values for the texts, fields (or options/items) and links."""

    spec: ExerciseSpec
    seed: int
    vars: dict[str, Quantity]
    fields: list[Field] = field(default_factory=list)
    options: list[str] = field(default_factory=list)  # shown order of option/item ids
    correct: list[str] = field(default_factory=list)  # correct option ids, or the right order
    stepper: Callable[[str], str] | None = None  # step id → lab URL
    solution_link: str | None = None  # e.g. the lab at this state (shown with the solution)
