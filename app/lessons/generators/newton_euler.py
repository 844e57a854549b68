"""Lessons 6 and 7, the recursive Newton–Euler: quantities of the trace (forward ⁱω_i … ⁱn_Ci in {i},
backward ⁱf_i, ⁱn_i in {i} and τ_{i+1}), with typical mistakes and a link into the lab's stepper.
"""

from __future__ import annotations

import numpy as np

from app import notation
from app.dynamics.newton_euler import base_acceleration, newton_euler
from app.explain.equations import explain

from ..exercise_types import ExerciseError, Instance, Mistake
from ..placeholder_spec import Quantity, ne_quantity, parse_step
from ..placeholders import lab_url
from ..units import family_of
from .common import add_field, random_state, robot_of, state_vars

#: Columns of the trace arrays (the notation table's order).
OMEGA, OMEGAD, F_C, N_C = (notation.FORWARD.index(k) for k in ("omega", "omegad", "f_c", "n_c"))
F, N = notation.BACKWARD.index("f"), notation.BACKWARD.index("n")


def _trace_vars(inst: Instance, robot, tr, st: dict) -> None:
    """The whole trace as exercise values (for prompts that give the inputs of one step).

    Link i = 1 … n (in {i}): omega_i, omegad_i, vd_i, vd_c_i, f_c_i, n_c_i, u_c_i (ⁱu_Ci), I_c_i;
    frame i = 0 … n-1: R_i = ⁱ_{i+1}R, Rt_i = ⁱ⁺¹_iR, u_i = ⁱu_{i+1}, uc_next_i = ⁱu_C{i+1},
    fc_in_i / nc_in_i = ⁱf_C{i+1} / ⁱn_C{i+1} (rotated into {i}), w_in_i / wd_in_i = ⁱω_{i+1} / ⁱω̇_{i+1};
    i = 0 … n: f_i, n_i; tau_k (k = 1 … n); vd0 = ⁰v̇_0."""
    n = robot.dof
    for i in range(1, n + 1):
        for k, name in enumerate(notation.FORWARD):
            inst.vars[f"{name}_{i}"] = Quantity(tr.forward[i - 1, k].copy(), notation.unit(name))
        inst.vars[f"u_c_{i}"] = Quantity(np.asarray(robot.links[i - 1].u_c, dtype=float), "m")
        inst.vars[f"I_c_{i}"] = Quantity(np.asarray(robot.links[i - 1].I_c, dtype=float), "kg·m²")
    vd0 = base_acceleration(robot, st["gravity"])
    inst.vars["vd0"] = Quantity(vd0, "m/s²")
    for i in range(n):
        R, u = tr.R_i_ip1[i], tr.u_next[i]
        e = robot.joints[i].axis
        w_prev = tr.forward[i - 1, OMEGA] if i else np.zeros(3)
        wd_prev = tr.forward[i - 1, OMEGAD] if i else np.zeros(3)
        rev = robot.joints[i].type == "revolute"
        w_in = w_prev + (st["qd"][i] * e if rev else 0.0)
        wd_in = wd_prev + ((st["qdd"][i] * e + np.cross(w_prev, st["qd"][i] * e)) if rev else 0.0)
        inst.vars.update(
            {
                f"R_{i}": Quantity(R.copy(), ""),
                f"Rt_{i}": Quantity(R.T.copy(), ""),
                f"u_{i}": Quantity(u.copy(), "m"),
                f"uc_next_{i}": Quantity(u + R @ robot.links[i].u_c, "m"),
                f"fc_in_{i}": Quantity(R @ tr.forward[i, F_C], notation.unit("f_c")),
                f"nc_in_{i}": Quantity(R @ tr.forward[i, N_C], notation.unit("n_c")),
                f"w_in_{i}": Quantity(np.asarray(w_in, dtype=float), notation.unit("omega")),
                f"wd_in_{i}": Quantity(np.asarray(wd_in, dtype=float), notation.unit("omegad")),
            }
        )
    for i in range(n + 1):
        inst.vars[f"f_{i}"] = Quantity(tr.backward[i, F].copy(), notation.unit("f"))
        inst.vars[f"n_{i}"] = Quantity(tr.backward[i, N].copy(), notation.unit("n"))
    for k in range(n):
        prismatic = robot.joints[k].type == "prismatic"
        inst.vars[f"tau_{k + 1}"] = Quantity(float(tr.tau[k]), notation.unit("tau", prismatic))


def ne_steps(inst: Instance, rng, params: dict) -> None:
    """Quantities of the Newton–Euler trace (params: robot, steps = list of stepper step ids in the lecture's
    order, qd/qdd/tool/gravity switches). The first wrong one opens the stepper there."""
    robot = robot_of(params)
    st = random_state(rng, robot, params)
    state_vars(inst, robot, st)
    steps = list(params.get("steps", []))
    if not steps:
        raise ExerciseError(f"exercise {inst.spec.id}: ne_steps needs a list of steps")
    for s in steps:
        parse_step(s, robot.dof, f"exercise {inst.spec.id}")
    kw = {"gravity": st["gravity"], "f_N": st["f_N"], "n_N": st["n_N"]}
    tr = newton_euler(robot, st["q"], st["qd"], st["qdd"], **kw)
    no_g = newton_euler(robot, st["q"], st["qd"], st["qdd"], **{**kw, "gravity": np.zeros(3)})
    g = robot.gravity if st["gravity"] is None else st["gravity"]
    flipped = newton_euler(robot, st["q"], st["qd"], st["qdd"], **{**kw, "gravity": -g})
    recs = {
        f"{r['pass']}.{r['quantity']}.{r['index']}": r
        for r in explain(robot, tr, st["q"], st["qd"], st["qdd"], **kw)
        if "pass" in r
    }
    _trace_vars(inst, robot, tr, st)
    for s in steps:
        value, unit = ne_quantity(tr, robot, s)
        pas, qty, idx = s.split(".")
        f = add_field(inst, s, notation.symbol_tex(qty, int(idx)), family_of(unit), value, unit=unit, step=s)
        rec = recs[s]
        f.worked = rec["latex"] + r" \\ " + rec["latex_numbers"]
        if np.any(g):
            f.mistakes.append(Mistake(ne_quantity(no_g, robot, s)[0], "mis.no_gravity"))
            f.mistakes.append(Mistake(ne_quantity(flipped, robot, s)[0], "mis.gravity_sign"))
        if pas == "backward" and qty == "n":
            i = int(idx)
            last = np.cross(tr.u_next[i], tr.R_i_ip1[i] @ tr.backward[i + 1, F])
            if np.any(np.abs(last) > 1e-9):
                f.mistakes.append(Mistake(value - last, "mis.moment_last_term"))
        if pas == "forward" and qty == "omegad" and robot.joints[int(idx) - 1].type == "revolute":
            i = int(idx)
            w_prev = tr.forward[i - 2, OMEGA] if i > 1 else np.zeros(3)
            coupling = np.cross(w_prev, st["qd"][i - 1] * robot.joints[i - 1].axis)
            if np.any(np.abs(coupling) > 1e-9):
                f.mistakes.append(Mistake(value - tr.R_i_ip1[i - 1].T @ coupling, "mis.omegad_coupling"))
    inst.stepper = lambda step: lab_url(robot, st, extra={"mode": "ne", "step": step})
