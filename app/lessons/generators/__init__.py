"""Exercise generators: draw parameters from ``rng`` and compute the reference with :mod:`app.dynamics`.

Each generator fills an :class:`~app.lessons.exercise_types.Instance`: ``vars`` (the values its texts
show through ``{{v:name}}``), ``fields`` (what the student enters, with reference values in SI and typical
mistakes) or ``options``/``correct`` for choice and ordering exercises. A lesson's ``lesson.toml`` names
its generator by the key of :data:`GENERATORS`, the one table of them; the generators live in one module
per lesson topic.

>>> sorted(GENERATORS)[:4]
['base_acceleration_link1', 'choice', 'coriolis_entry', 'cuboid_entry']
"""

from __future__ import annotations

from . import (
    by_hand,
    choice,
    comparison,
    dynamic_model,
    inertia,
    lagrange,
    moving_frames,
    newton_euler,
    symbolic,
    trajectory,
)
from .common import Generator

#: generator name (as in lesson.toml) → function(instance, rng, params)
GENERATORS: dict[str, Generator] = {
    fn.__name__: fn
    for fn in (
        # choice and ordering from the TOML
        choice.choice,
        choice.ordering,
        # lesson 1: the dynamic model
        dynamic_model.tau_part,
        dynamic_model.dominant_part,
        dynamic_model.direct_problem,
        # lesson 1: the inverse problem over a motion (trajectory)
        trajectory.trajectory_peak,
        trajectory.trajectory_time_scaling,
        # lessons 2 and 4: moving frames, neighbouring links
        moving_frames.moving_point,
        moving_frames.neighbour_vectors,
        moving_frames.u_next,
        # lessons 3 and 5: inertia, Euler's equation
        inertia.cuboid_tensor,
        inertia.cuboid_entry,
        inertia.steiner_tensor,
        inertia.principal_plate,
        inertia.euler_cuboid,
        # lessons 6 and 7: Newton–Euler
        newton_euler.ne_steps,
        # lesson 8: Lagrange
        lagrange.kinetic_energy,
        lagrange.mass_matrix,
        lagrange.potential_energy,
        # lesson 9: comparison
        comparison.opcount,
        comparison.opcount_ratio,
        # by hand (lessons 6, 8, 9): direct problem for two joints, prismatic τ, operations, (8.1)
        by_hand.direct_two_link,
        by_hand.prismatic_tau,
        by_hand.recursion_step_ops,
        by_hand.term_meaning,
        # formulas (lessons 7 and 8): symbolic answers for the lecture's two-link arm
        symbolic.mass_matrix_entry,
        symbolic.coriolis_entry,
        symbolic.gravity_entry,
        symbolic.tau_closed_form,
        symbolic.lagrange_step,
        symbolic.base_acceleration_link1,
    )
}
