"""Lesson 1, the dynamic model τ = M(θ)θ̈ + n(θ, θ̇) + g(θ) + Rθ̇ (eq. 8.1): one part of τ at one joint,
the dominant part, and the direct problem for one joint. Units: N·m (N for prismatic joints), rad/s².
"""

from __future__ import annotations

import re

import numpy as np

from app import notation

from ..exercise_types import ExerciseError, Instance
from ..placeholder_spec import Quantity, decompose_state
from ..placeholders import lab_url
from .common import add_field, grid, joint_family, random_state, robot_of, shuffled, state_vars


def part_tex(part: str, k: int) -> str:
    r"""The TeX of torque part ``part`` at joint k (1-based), from the notation table's formula: a function
    symbol takes the index (g_k(θ), n_k(θ, θ̇)), a product is indexed as a whole ((M(θ)θ̈)_k).

    >>> print(part_tex("gravity", 1), part_tex("friction", 2))
    g_{1}(\theta) \left(R\dot{\theta}\right)_{2}
    """
    tex = notation.PARTS[part].tex
    m = re.fullmatch(r"([A-Za-z])(\(.*\))", tex)
    if m:
        return f"{m.group(1)}_{{{k}}}{m.group(2)}"
    return rf"\left({tex}\right)_{{{k}}}"


def tau_part(inst: Instance, rng, params: dict) -> None:
    """One part of τ (eq. 8.1) at one joint: params robot, part (a key of :data:`app.notation.PARTS`: total,
    inertial, coriolis, gravity, friction, tool), joint (1-based), qd/qdd (bool). Exercise values
    ``<part>_<k>`` use the parts' message keys (``tau_1`` for the total)."""
    robot = robot_of(params)
    st = random_state(rng, robot, params)
    state_vars(inst, robot, st)
    d = decompose_state(robot, st)
    part = params.get("part", "total")
    if part not in notation.PARTS:
        raise ExerciseError(f"exercise {inst.spec.id}: part must be one of {', '.join(notation.PART_ORDER)}")
    k = int(params.get("joint", 1)) - 1
    family, unit = joint_family(robot, k)
    for key in notation.PART_ORDER:
        name = notation.PARTS[key].message_key
        inst.vars[f"{name}_{k + 1}"] = Quantity(float(getattr(d, name)[k]), unit)
    inst.vars["M"] = Quantity(d.mass_matrix, "")
    sym = notation.symbol_tex("tau", k) if part == "total" else part_tex(part, k + 1)
    attr = notation.PARTS[part].message_key
    add_field(inst, "answer", sym, family, float(getattr(d, attr)[k]), unit=unit)
    inst.solution_link = lab_url(robot, st)


def dominant_part(inst: Instance, rng, params: dict) -> None:
    """Which part of τ_k is largest in magnitude at a random state (options: the TOML option ids
    inertial, coriolis, gravity, friction)."""
    robot = robot_of(params)
    k = int(params.get("joint", 1)) - 1
    ids = [o.id for o in inst.spec.options]
    for _ in range(50):
        st = random_state(rng, robot, params)
        st["qd"] = grid(rng, -3, 3, 0.5, size=robot.dof)
        st["qdd"] = grid(rng, -3, 3, 0.5, size=robot.dof)
        d = decompose_state(robot, st)
        mags = {p: abs(float(getattr(d, p)[k])) for p in ids}
        best = sorted(mags.values(), reverse=True)
        if best[0] > 1.5 * best[1] and best[0] > 0.1:
            break
    state_vars(inst, robot, st)
    _, unit = joint_family(robot, k)
    for p in ids:
        inst.vars[f"{p}_{k + 1}"] = Quantity(float(getattr(d, p)[k]), unit)
    inst.correct = [max(mags, key=mags.get)]
    inst.options = shuffled(rng, ids)
    inst.solution_link = lab_url(robot, st)


def direct_problem(inst: Instance, rng, params: dict) -> None:
    """The direct problem for a 1-DOF robot: θ̈ from τ = M(θ)θ̈ + n + g + Rθ̇ (answer in rad/s² or deg/s²)."""
    robot = robot_of(params | {"robot": params.get("robot", "pendulum")})
    if robot.dof != 1:
        raise ExerciseError("direct_problem needs a robot with one joint")
    st = random_state(rng, robot, params)
    qdd = st["qdd"].copy()
    if not np.any(qdd):
        qdd[0] = 1.5
    st["qdd"] = qdd
    d = decompose_state(robot, st)
    state_vars(inst, robot, {**st, "qdd": np.zeros(1)})
    inst.vars["tau"] = Quantity(float(d.tau[0]), "N·m")
    inst.vars["M11"] = Quantity(float(d.mass_matrix[0, 0]), "kg·m²")
    inst.vars["rest"] = Quantity(float(d.coriolis[0] + d.gravity[0] + d.friction[0]), "N·m")
    add_field(inst, "answer", r"\ddot\theta_1", "angular_acceleration", float(qdd[0]))
