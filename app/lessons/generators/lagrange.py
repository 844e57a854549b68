"""Lesson 8, Lagrange: e_kin = ½ θ̇ᵀM(θ)θ̇ (J), the mass matrix M(θ) (kg·m²) and e_pot (J, reference 0)."""

from __future__ import annotations

import numpy as np

from app.dynamics.chain import frame_poses

from ..exercise_types import Instance, Mistake
from ..placeholder_spec import Quantity, decompose_state
from .common import add_field, random_state, robot_of, state_vars


def kinetic_energy(inst: Instance, rng, params: dict) -> None:
    """e_kin = ½ θ̇ᵀ M(θ) θ̇ (J) at a random state."""
    robot = robot_of(params)
    st = random_state(rng, robot, {**params, "qdd": False})
    if not np.any(st["qd"]):
        st["qd"][0] = 1.0
    state_vars(inst, robot, st)
    d = decompose_state(robot, st)
    M = d.mass_matrix
    e = 0.5 * float(st["qd"] @ M @ st["qd"])
    inst.vars.update({"M": Quantity(M, "kg·m²"), "e_kin": Quantity(e, "J")})
    f = add_field(inst, "answer", r"e_{kin}", "energy", e)
    f.mistakes.append(Mistake(2 * e, "mis.half"))


def mass_matrix(inst: Instance, rng, params: dict) -> None:
    """M(θ) (n×n) at a random θ."""
    robot = robot_of(params)
    st = random_state(rng, robot, {"qd": False, "qdd": False})
    state_vars(inst, robot, st)
    M = decompose_state(robot, st).mass_matrix
    add_field(inst, "answer", r"M(\theta)", "inertia", M, unit="kg·m²")


def potential_energy(inst: Instance, rng, params: dict) -> None:
    """e_pot = Σ −m_i ⁰gᵀ ⁰u_Ci with e_pot,ref = 0 (J) at a random θ."""
    robot = robot_of(params)
    st = random_state(rng, robot, {"qd": False, "qdd": False})
    state_vars(inst, robot, st)
    T = frame_poses(robot, st["q"])
    e = 0.0
    for i, lk in enumerate(robot.links, start=1):
        p = T[i][:3, :3] @ lk.u_c + T[i][:3, 3]
        inst.vars[f"uc{i}"] = Quantity(p, "m")
        e += -lk.mass * float(robot.gravity @ p)
    inst.vars["e_pot"] = Quantity(e, "J")
    add_field(inst, "answer", r"e_{pot}", "energy", e)
