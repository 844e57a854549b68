"""Lessons 6, 8 and 9, by hand: the direct problem for two joints with one explicit Euler step, τ of a
prismatic joint from ⁱf_iᵀ·ⁱe_zi, the operations of one step of the recursion, and the meaning of each
term of the equation of motion (8.1).

Units: rad, rad/s, rad/s², s; N·m (N for prismatic joints); kg·m². Operation counts are counted by
running the lecture's formula on counting scalars (:class:`app.dynamics.counting.Counted`), never typed.
"""

from __future__ import annotations

import numpy as np

from app import notation
from app.dynamics.counting import Counted, Tally
from app.dynamics.newton_euler import newton_euler

from ..exercise_types import ExerciseError, Instance, Mistake
from ..placeholder_spec import Quantity, decompose_state
from ..placeholders import lab_url
from .common import add_field, grid, random_state, robot_of, shuffled, state_vars

F, N = notation.BACKWARD.index("f"), notation.BACKWARD.index("n")


# --- the direct problem for two joints ----------------------------------------------------------------


def direct_two_link(inst: Instance, rng, params: dict) -> None:
    """θ̈ = M⁻¹(τ − n − g) (rad/s²) at a random state of a two-joint robot, then one explicit Euler step
    θ̇(t + Δt) = θ̇ + θ̈·Δt (rad/s). Params: robot (2 joints, default the lecture arm), dt (s)."""
    robot = robot_of(params)
    if robot.dof != 2:
        raise ExerciseError("direct_two_link needs a robot with two joints")
    st = random_state(rng, robot, {**params, "qdd": False})
    rest = decompose_state(robot, st)  # at θ̈ = 0: τ = n + g (+ Rθ̇)
    M = rest.mass_matrix
    ng = rest.tau.copy()
    tau = np.round(ng + grid(rng, -4, 4, 0.5, size=2, nonzero=True), 1) + 0.0
    qdd = np.linalg.solve(M, tau - ng)
    dt = float(params.get("dt", 0.05))
    qd_next = st["qd"] + qdd * dt
    state_vars(inst, robot, st)
    inst.vars.update(
        {
            "M": Quantity(M, "kg·m²"),
            "n": Quantity(rest.coriolis + rest.friction, "N·m"),
            "gv": Quantity(rest.gravity, "N·m"),
            "tau": Quantity(tau, "N·m"),
            "rhs": Quantity(tau - ng, "N·m"),
            "dt": Quantity(dt, ""),
            "qdd_ref": Quantity(qdd, "rad/s²"),
            "qd_next": Quantity(qd_next, "rad/s"),
        }
    )
    f = add_field(inst, "qdd", r"\ddot{\vec\theta}", "angular_acceleration", qdd, unit="rad/s²")
    f.mistakes.append(Mistake(np.linalg.solve(M, tau), "mis.direct_forgot_ng"))
    f.mistakes.append(Mistake((tau - ng) / np.diag(M), "mis.direct_diagonal"))
    g = add_field(inst, "qd_next", r"\dot{\vec\theta}(t+\Delta t)", "angular_velocity", qd_next, unit="rad/s")
    g.mistakes.append(Mistake(st["qd"] + qdd, "mis.euler_dt"))
    g.mistakes.append(Mistake(qdd * dt, "mis.euler_start"))
    inst.solution_link = lab_url(robot, st)


# --- τ of a prismatic joint ------------------------------------------------------------------------------


def prismatic_tau(inst: Instance, rng, params: dict) -> None:
    """τ_{i+1} = ⁱf_iᵀ·ⁱe_zi (N) of a prismatic joint (params robot, joint = 1-based number of the
    prismatic joint): the force of link i on link i+1 along the joint axis, in frame {i}."""
    robot = robot_of(params | {"robot": params.get("robot", "stanford-arm")})
    k = int(params.get("joint", 3)) - 1
    if robot.joints[k].type != "prismatic":
        raise ExerciseError(f"joint {k + 1} of {robot.id} is not prismatic")
    st = random_state(rng, robot, params)
    tr = newton_euler(robot, st["q"], st["qd"], st["qdd"])
    f, n = tr.backward[k, F], tr.backward[k, N]
    ez = np.asarray(robot.joints[k].axis, dtype=float)  # ⁱe_zi in frame {i}
    tau = float(f @ ez)
    state_vars(inst, robot, st)
    inst.vars.update(
        {
            "f": Quantity(f.copy(), "N"),
            "n": Quantity(n.copy(), "N·m"),
            "ez": Quantity(ez, ""),
            "tau": Quantity(tau, "N"),
            "i": Quantity(k, kind="int"),
            "j": Quantity(k + 1, kind="int"),
        }
    )
    fld = add_field(inst, "answer", rf"\tau_{{{k + 1}}}", "force", tau, unit="N")
    fld.mistakes.append(Mistake(float(n @ ez), "mis.prismatic_moment"))
    fld.mistakes.append(Mistake(float(np.linalg.norm(f)), "mis.prismatic_norm"))
    inst.stepper = lambda step: lab_url(robot, st, extra={"mode": "ne", "step": step})
    fld.step = f"backward.tau.{k}"


# --- operations of one step of the recursion --------------------------------------------------------------


def _mv(R, x):
    """R·x: 9 multiplications, 6 additions (R general 3×3)."""
    out = []
    for i in range(3):
        a = R[i][0] * x[0]
        a = a + R[i][1] * x[1]
        out.append(a + R[i][2] * x[2])
    return out


def _cross(a, b):
    """a × b: 6 multiplications, 3 additions."""
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]


def _add(a, b):
    return [x + y for x, y in zip(a, b, strict=True)]


#: The lecture's equations of one step (forward: link i+1 from link i; backward: frame i), with
#: ⁱe_z = (0, 0, 1)ᵀ used as such: its zeros and ones cost nothing, a sign change costs nothing.
STEPS = {
    "omega": (
        r"{}^{i+1}\vec\omega_{i+1} = {}^{i+1}_iR\,({}^i\vec\omega_i + \dot\theta_{i+1}\,{}^i\vec e_{z_i})",
        lambda v: _mv(v["Rt"], [v["w"][0], v["w"][1], v["w"][2] + v["qd"]]),
    ),
    "omegad": (
        r"{}^{i+1}\dot{\vec\omega}_{i+1} = {}^{i+1}_iR\,({}^i\dot{\vec\omega}_i + \ddot\theta_{i+1}\,"
        r"{}^i\vec e_{z_i} + {}^i\vec\omega_i\times\dot\theta_{i+1}\,{}^i\vec e_{z_i})",
        lambda v: _mv(
            v["Rt"],
            [v["wd"][0] + v["w"][1] * v["qd"], v["wd"][1] + (-(v["w"][0] * v["qd"])), v["wd"][2] + v["qdd"]],
        ),
    ),
    "vd_c": (
        r"{}^i\dot{\vec v}_{C_i} = {}^i\dot{\vec v}_i + {}^i\dot{\vec\omega}_i\times{}^i\vec u_{C_i} + "
        r"{}^i\vec\omega_i\times({}^i\vec\omega_i\times{}^i\vec u_{C_i})",
        lambda v: _add(_add(v["vd"], _cross(v["wd"], v["uc"])), _cross(v["w"], _cross(v["w"], v["uc"]))),
    ),
    "n_c": (
        r"{}^i\vec n_{C_i} = {}^{C_i}I\,{}^i\dot{\vec\omega}_i + "
        r"{}^i\vec\omega_i\times{}^{C_i}I\,{}^i\vec\omega_i",
        lambda v: _add(_mv(v["I"], v["wd"]), _cross(v["w"], _mv(v["I"], v["w"]))),
    ),
    "f": (
        r"{}^i\vec f_i = {}^i\vec f_{C_{i+1}} + {}^i_{i+1}R\,{}^{i+1}\vec f_{i+1}",
        lambda v: _add(v["fc"], _mv(v["R"], v["f_next"])),
    ),
}


def count_step(step: str, values: dict) -> tuple[list[float], dict[str, int]]:
    """Run the lecture's equation ``step`` on counting scalars: (its value, {mul, add})."""
    t = Tally()

    def wrap(x):
        if np.ndim(x) == 0:
            return Counted(float(x), t)
        return [wrap(y) for y in np.asarray(x, dtype=float)]

    out = STEPS[step][1]({k: wrap(v) for k, v in values.items()})
    return [y.v for y in out], t.as_dict()


def step_values(robot, st, tr, i: int) -> dict:
    """The inputs of the step equations for link i+1 / frame i (i = 0 … n−2) of a trace."""
    fw = {k: tr.forward[i, notation.FORWARD.index(k)] for k in notation.FORWARD}
    nxt = {k: tr.forward[i + 1, notation.FORWARD.index(k)] for k in notation.FORWARD}
    lk = robot.links[i]
    R = tr.R_i_ip1[i + 1]
    return {
        "Rt": R.T,
        "R": R,
        "w": fw["omega"],
        "wd": fw["omegad"],
        "vd": fw["vd"],
        "uc": np.asarray(lk.u_c, dtype=float),
        "I": np.asarray(lk.I_c, dtype=float),
        "qd": st["qd"][i + 1],
        "qdd": st["qdd"][i + 1],
        "fc": R @ nxt["f_c"],
        "f_next": tr.backward[i + 2, F] if i + 2 < len(tr.backward) else np.zeros(3),
    }


def recursion_step_ops(inst: Instance, rng, params: dict) -> None:
    """Multiplications and additions of one equation of the recursion (params steps: the keys of
    :data:`STEPS` to draw from). The count is that of running the equation on counting scalars."""
    keys = list(params.get("steps", STEPS))
    if not keys or any(k not in STEPS for k in keys):
        raise ExerciseError(f"recursion_step_ops: steps must be among {sorted(STEPS)}")
    step = keys[int(rng.integers(len(keys)))]
    robot = robot_of(params | {"robot": params.get("robot", "planar-3r")})
    st = random_state(rng, robot, params)
    tr = newton_euler(robot, st["q"], st["qd"], st["qdd"])
    _, counts = count_step(step, step_values(robot, st, tr, 0))
    inst.vars.update(
        {
            "eq": Quantity(STEPS[step][0], kind="tex"),
            "mul": Quantity(counts["mul"], kind="int"),
            "add": Quantity(counts["add"], kind="int"),
        }
    )
    for op in ("mul", "add"):
        other = "add" if op == "mul" else "mul"
        f = add_field(inst, op, rf"N_{{{op}}}", "one", float(counts[op]), unit="", rtol=0.0, atol=0.5)
        if counts[other] != counts[op]:
            f.mistakes.append(Mistake(float(counts[other]), "mis.add_mul"))


# --- the terms of (8.1) ------------------------------------------------------------------------------------


def term_meaning(inst: Instance, rng, params: dict) -> None:
    """Which physical meaning belongs to one term of τ = M(θ)θ̈ + n(θ, θ̇) + g(θ) + Rθ̇ (8.1)? The term
    is drawn from params terms (keys of :data:`app.notation.PARTS`); the options are the TOML's, whose
    ids are those keys (plus distractors)."""
    terms = list(params.get("terms", ["inertial", "coriolis", "gravity", "friction"]))
    ids = [o.id for o in inst.spec.options]
    if any(t not in notation.PARTS or t not in ids for t in terms):
        raise ExerciseError("term_meaning: every term must be a part of app.notation with an option")
    term = terms[int(rng.integers(len(terms)))]
    inst.vars["term"] = Quantity(notation.PARTS[term].tex, kind="tex")
    inst.correct = [term]
    inst.options = shuffled(rng, ids)
