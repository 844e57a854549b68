"""Choice and ordering exercises: the options come from the lesson's TOML, shown in a seeded order."""

from __future__ import annotations

from ..exercise_types import ExerciseError, Instance
from .common import shuffled


def choice(inst: Instance, rng, params: dict) -> None:
    ids = [o.id for o in inst.spec.options]
    inst.correct = [o.id for o in inst.spec.options if o.correct]
    if len(ids) < 2 or not inst.correct:
        raise ExerciseError(f"exercise {inst.spec.id}: a choice needs ≥ 2 options and a correct one")
    inst.options = shuffled(rng, ids)


def ordering(inst: Instance, rng, params: dict) -> None:
    ids = [o.id for o in inst.spec.options]
    if len(ids) < 3:
        raise ExerciseError(f"exercise {inst.spec.id}: an ordering needs ≥ 3 items")
    inst.correct = ids
    inst.options = shuffled(rng, ids)
