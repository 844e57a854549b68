"""Lesson 1, the inverse problem over a motion: the peak torque of a quintic move, and how the parts
of τ (eq. 8.1) scale when the same path is driven in half the time. Numbers from
:mod:`app.dynamics.trajectory` (pinocchio at every sample); units N·m (N for prismatic joints), s.

The solution link opens the lab's trajectory mode at the same move: the start pose as the sliders'
state, the end pose by name, T and the number of samples (URL keys of ``js/url.js`` MODE_KEYS.traj).
"""

from __future__ import annotations

import numpy as np

from app.dynamics import trajectory as traj

from ..exercise_types import ExerciseError, Instance, Mistake, Text
from ..placeholder_spec import Quantity
from ..placeholders import lab_url
from .common import add_field, grid, joint_family, random_state, robot_of, state_vars

#: samples of the move (the lab's link uses the same number, so it shows the same peak)
SAMPLES = 401


def _move(inst: Instance, rng, params: dict):
    """A quintic move from a random rest pose to the named pose ``params['to']`` in T s."""
    robot = robot_of(params)
    to = params.get("to", "hanging")
    if to not in robot.poses:
        raise ExerciseError(f"exercise {inst.spec.id}: robot {robot.id} has no pose {to!r}")
    q1 = np.asarray(robot.poses[to], dtype=float)
    for _ in range(50):
        st = random_state(rng, robot, {**params, "qd": False, "qdd": False})
        if np.all(np.abs(st["q"] - q1) > np.radians(20)):  # every joint moves
            break
    T = float(grid(rng, float(params.get("t_min", 0.5)), float(params.get("t_max", 2.0)), 0.25))
    state_vars(inst, robot, st)
    inst.vars["T"] = Quantity(T, "", digits=3)
    inst.vars["q1"] = Quantity(q1, "rad")
    return robot, st, to, q1, T


def _link(robot, st, to: str, T: float, k: int) -> str:
    extra = {"mode": "traj", "move": "quintic", "from": "sliders", "to": to, "dur": repr(T)}
    return lab_url(robot, st, extra={**extra, "n": str(SAMPLES), "tj": str(k + 1)})


def trajectory_peak(inst: Instance, rng, params: dict) -> None:
    """The largest |τ_k| over a quintic move (params robot, joint (1-based), to: the end pose's name,
    t_min/t_max: the range of T in s). Typical mistake: the static peak, gravity alone."""
    robot, st, to, q1, T = _move(inst, rng, params)
    k = int(params.get("joint", 1)) - 1
    family, unit = joint_family(robot, k)
    prof = traj.inverse_dynamics(robot, traj.point_to_point(st["q"], q1, T, SAMPLES, "quintic"))
    peak = traj.peaks(robot, prof)[k]
    inst.vars["peak"] = Quantity(abs(peak["tau"]), unit)
    inst.vars["peak_t"] = Quantity(peak["t"], "", digits=3)
    inst.vars["limit"] = Quantity(peak["limit"], unit)
    for part, v in peak["parts"].items():
        inst.vars[f"peak_{part}"] = Quantity(v, unit)
    f = add_field(inst, "answer", rf"\max_t |\tau_{{{k + 1}}}(t)|", family, abs(peak["tau"]), unit=unit)
    if abs(peak["parts"]["gravity"] - abs(peak["tau"])) > 0.05 * abs(peak["tau"]):  # a distinct value
        f.mistakes.append(
            Mistake(
                peak["parts"]["gravity"],
                Text(
                    "Das ist nur das größte Gravitationsmoment (die Stellungen im Stillstand): während der "
                    "Bewegung kommen M(θ)θ̈ und n(θ, θ̇) hinzu.",
                    "That is the largest gravity torque alone (the poses at rest): during the motion "
                    "M(θ)θ̈ and n(θ, θ̇) add to it.",
                ),
            )
        )
    inst.solution_link = _link(robot, st, to, T, k)


def trajectory_time_scaling(inst: Instance, rng, params: dict) -> None:
    """By which factor the peaks of the inertial, Coriolis/centrifugal and gravity parts at joint k grow
    when the same quintic path is driven in T/2 instead of T (θ̇ ∝ 1/T, θ̈ ∝ 1/T²: 4, 4 and 1)."""
    robot, st, to, q1, T = _move(inst, rng, params)
    k = int(params.get("joint", 1)) - 1
    _, unit = joint_family(robot, k)
    slow, fast = (
        traj.peaks(robot, traj.inverse_dynamics(robot, traj.point_to_point(st["q"], q1, dur, SAMPLES)))[k]
        for dur in (T, T / 2)
    )
    inst.vars["T_half"] = Quantity(T / 2, "", digits=3)
    linear = Text(
        "Linear in 1/T? θ̇ wächst mit 1/T, θ̈ aber mit 1/T²: die Zeit steckt zweimal in der Ableitung.",
        "Linear in 1/T? θ̇ grows with 1/T, but θ̈ with 1/T²: time enters the derivative twice.",
    )
    labels = {"inertial": r"k_{M\ddot\theta}", "coriolis": r"k_{n}", "gravity": r"k_{g}"}
    for part, label in labels.items():
        a, b = slow["parts"][part], fast["parts"][part]
        if a < 1e-9:
            raise ExerciseError(f"exercise {inst.spec.id}: the {part} part of joint {k + 1} vanishes")
        inst.vars[f"slow_{part}"] = Quantity(a, unit)
        inst.vars[f"fast_{part}"] = Quantity(b, unit)
        inst.vars[f"factor_{part}"] = Quantity(b / a, "", digits=4)
        f = add_field(inst, part, label, "one", b / a, unit="", rtol=0.01)
        if part == "gravity":
            f.mistakes.append(
                Mistake(
                    4.0,
                    Text(
                        "g(θ) hängt nur von der Stellung ab, und der Weg ist derselbe: die Zeit spielt "
                        "keine Rolle.",
                        "g(θ) depends on the pose only, and the path is the same: time plays no part.",
                    ),
                )
            )
        else:
            f.mistakes.append(Mistake(2.0, linear))
    inst.solution_link = _link(robot, st, to, T / 2, k)
