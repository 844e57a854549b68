"""Lessons 2 and 4, kinematics: a point in a frame turning about z_A (ᴬv̇_q and its terms, m/s²) and the
vectors between neighbouring links (ⁱu_{i+1}, ⁱu_Ci, m; each in the frame its superscript names).
"""

from __future__ import annotations

import numpy as np

from app.dynamics.chain import rot_z
from app.dynamics.newton_euler import newton_euler

from ..exercise_types import Instance, Mistake
from ..kinematics import moving_frame_terms
from ..placeholder_spec import Quantity
from .common import add_field, deg, grid, random_state, robot_of, state_vars


def moving_point(inst: Instance, rng, params: dict) -> None:
    """ᴬv̇_q for a frame B turning about z_A. params: case = fixed (ᴮq at rest, shared origins) | moving
    (ᴮq moves) | general (also ᴬv̇_OB); term = total (default) or one term (coriolis, …)."""
    case = params.get("case", "fixed")
    phi = float(deg(rng, -90, 90, 15))
    omega = float(grid(rng, -3, 3, 0.5, nonzero=True))
    omegad = float(grid(rng, -2, 2, 0.5))
    q_b = np.append(grid(rng, -1, 1, 0.1, size=2), 0.0)
    if not np.any(q_b):
        q_b[0] = 0.5
    v_b = np.zeros(3)
    a_b = np.zeros(3)
    a0 = np.zeros(3)
    if case in ("moving", "general"):
        v_b = np.append(grid(rng, -1, 1, 0.1, size=2), 0.0)
        if not np.any(v_b):
            v_b[1] = 0.4
        a_b = np.append(grid(rng, -1, 1, 0.5, size=2), 0.0)
    if case == "general":
        a0 = np.append(grid(rng, -2, 2, 0.5, size=2), 0.0)
    args = {"phi": phi, "omega": omega, "omegad": omegad, "q_b": q_b, "v_b": v_b, "a_b": a_b, "a_origin": a0}
    t = moving_frame_terms(**args)
    R = rot_z(phi)
    inst.vars.update(
        {
            "phi": Quantity(phi, "rad"),
            "omega": Quantity(omega, "rad/s"),
            "omegad": Quantity(omegad, "rad/s²"),
            "qb": Quantity(q_b, "m"),
            "vb": Quantity(v_b, "m/s"),
            "ab": Quantity(a_b, "m/s²"),
            "a0": Quantity(a0, "m/s²"),
            "R": Quantity(R, ""),
            "Rq": Quantity(R @ q_b, "m"),
            "Rv": Quantity(R @ v_b, "m/s"),
            "omega_vec": Quantity(np.array([0, 0, omega]), "rad/s"),
            "omegad_vec": Quantity(np.array([0, 0, omegad]), "rad/s²"),
        }
    )
    for k, v in t.items():
        inst.vars[f"t_{k}"] = Quantity(v, "m/s²")
    term = params.get("term", "total")
    label = {
        "total": r"{}^A\dot{\vec v}_q",
        "coriolis": r"2\,({}^A\vec\omega_B\times{}^A_BR\,{}^B\vec v_q)",
        "centripetal": r"{}^A\vec\omega_B\times({}^A\vec\omega_B\times{}^A_BR\,{}^B\vec q)",
    }[term]
    f = add_field(inst, "answer", label, "acceleration", t[term])
    if term == "total":
        if np.any(t["coriolis"]):
            f.mistakes.append(Mistake(t["total"] - t["coriolis"] / 2, "mis.coriolis_factor"))
            f.mistakes.append(Mistake(t["total"] - t["coriolis"], "mis.coriolis_missing"))
        if np.any(t["origin"]):
            f.mistakes.append(Mistake(t["total"] - t["origin"], "mis.origin_missing"))
        unrot = moving_frame_terms(**{**args, "phi": 0.0})
        if phi != 0:
            f.mistakes.append(Mistake(unrot["total"] - unrot["origin"] + t["origin"], "mis.no_rotation"))
    elif term == "coriolis":
        f.mistakes.append(Mistake(t["coriolis"] / 2, "mis.coriolis_factor"))


def neighbour_vectors(inst: Instance, rng, params: dict) -> None:
    """The lecture's warning for the two-link arm: ¹u_C2 (in {1}), ²₁R·¹u_C2 and ²u_C2."""
    robot = robot_of(params)
    st = random_state(rng, robot, {"qd": False, "qdd": False})
    st["q"][1] = float(deg(rng, -150, 150, 15, nonzero=True))
    state_vars(inst, robot, st)
    tr = newton_euler(robot, st["q"], st["qd"], st["qdd"])
    R12, u12 = tr.R_i_ip1[1], tr.u_next[1]
    u_c2 = robot.links[1].u_c
    u_c_in1 = u12 + R12 @ u_c2
    inst.vars.update(
        {
            "R12": Quantity(R12, ""),
            "R21": Quantity(R12.T, ""),
            "u12": Quantity(u12, "m"),
            "uc2": Quantity(u_c2, "m"),
            "uc2_in1": Quantity(u_c_in1, "m"),
            "rotated": Quantity(R12.T @ u_c_in1, "m"),
        }
    )
    f = add_field(inst, "uc_in1", r"{}^1\vec u_{C_2}", "length", u_c_in1, unit="m")
    f.mistakes += [Mistake(R12 @ u_c2, "mis.u_next_missing"), Mistake(u_c2, "mis.not_rotated")]
    add_field(inst, "rotated", r"{}^2_1R\,{}^1\vec u_{C_2}", "length", R12.T @ u_c_in1, unit="m")
    f = add_field(inst, "own", r"{}^2\vec u_{C_2}", "length", u_c2.copy(), unit="m")
    f.mistakes.append(Mistake(R12.T @ u_c_in1, "mis.not_rotated"))


def u_next(inst: Instance, rng, params: dict) -> None:
    """ⁱu_{i+1} in {i} at a random joint angle (params robot, index i)."""
    robot = robot_of(params)
    st = random_state(rng, robot, {"qd": False, "qdd": False})
    state_vars(inst, robot, st)
    i = int(params.get("index", 0))
    tr = newton_euler(robot, st["q"], st["qd"], st["qdd"])
    add_field(inst, "answer", rf"{{}}^{i}\vec u_{{{i + 1}}}", "length", tr.u_next[i].copy(), unit="m")
