"""Exercise generators: draw parameters from ``rng`` and compute the reference with :mod:`app.dynamics`.

Each generator fills an :class:`~.exercises.Instance`: ``vars`` (the values its texts show through
``{{v:name}}``), ``fields`` (what the student enters, with reference values in SI and typical mistakes)
or ``options``/``correct`` for choice and ordering exercises. Parameters are drawn as "nice" numbers
(angles in steps of 5°, lengths in steps of 0.1 m …) so that the exercises can be done by hand.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from app.dynamics import inertia
from app.dynamics.chain import frame_poses, rot_z
from app.dynamics.library import builtin_robot
from app.explain.equations import explain
from app.dynamics.newton_euler import newton_euler

from .exercises import ExerciseError, Field, Instance, Mistake
from .kinematics import euler_moment, lecture_operation_counts, moving_frame_terms
from .placeholders import Quantity, decompose_state, lab_url, ne_quantity, parse_step

Generator = Callable[[Instance, np.random.Generator, dict], None]
GENERATORS: dict[str, Generator] = {}

FAMILY = {
    "rad/s": "angular_velocity",
    "rad/s²": "angular_acceleration",
    "m/s²": "acceleration",
    "N": "force",
    "N·m": "torque",
    "m": "length",
    "kg·m²": "inertia",
    "J": "energy",
}


def generator(fn: Generator) -> Generator:
    GENERATORS[fn.__name__] = fn
    return fn


# --- helpers ----------------------------------------------------------------------------------------


def _grid(rng, lo: float, hi: float, step: float, *, size=None, nonzero: bool = False):
    k = np.arange(round(lo / step), round(hi / step) + 1)
    if nonzero:
        k = k[k != 0]
    return rng.choice(k, size=size) * step


def _deg(rng, lo=-90, hi=90, step=5, size=None, nonzero=False):
    return np.radians(_grid(rng, lo, hi, step, size=size, nonzero=nonzero))


def _robot(params: dict):
    rid = params.get("robot", "lecture-2link")
    try:
        return builtin_robot(rid)
    except KeyError:
        raise ExerciseError(f"unknown robot {rid!r}") from None


def _state(rng, robot, params: dict) -> dict:
    """A nice random state: angles in steps of 5° (or lengths in 0.05 m) inside the limits,
    q̇, q̈ in steps of 0.5; ``qd``/``qdd`` = false in params makes them zero."""
    n = robot.dof
    q = np.empty(n)
    span = float(params.get("angle_span", 90))
    for k, j in enumerate(robot.joints):
        if j.type == "revolute":
            lo = max(-span, np.degrees(j.lower))
            hi = min(span, np.degrees(j.upper))
            q[k] = np.radians(_grid(rng, np.ceil(lo / 5) * 5, np.floor(hi / 5) * 5, 5))
        else:
            q[k] = _grid(
                rng, np.ceil(j.lower / 0.05) * 0.05 + 0.05, np.floor(j.upper / 0.05) * 0.05 - 0.05, 0.05
            )
    qd = _grid(rng, -2, 2, 0.5, size=n) if params.get("qd", True) else np.zeros(n)
    qdd = _grid(rng, -2, 2, 0.5, size=n) if params.get("qdd", True) else np.zeros(n)
    st = {
        "q": q,
        "qd": qd + 0.0,
        "qdd": qdd + 0.0,
        "gravity": None,
        "friction": None,
        "f_N": None,
        "n_N": None,
    }
    if params.get("gravity") is False:
        st["gravity"] = np.zeros(3)
    if params.get("tool"):
        st["f_N"] = np.append(_grid(rng, -5, 5, 1, size=2), 0.0) + 0.0
        st["n_N"] = np.zeros(3)
    return st


def _state_vars(inst: Instance, robot, st: dict) -> None:
    for k, j in enumerate(robot.joints):
        lin = j.type == "prismatic"
        inst.vars[f"theta{k + 1}"] = Quantity(float(st["q"][k]), "m" if lin else "rad")
        inst.vars[f"dtheta{k + 1}"] = Quantity(float(st["qd"][k]), "m/s" if lin else "rad/s")
        inst.vars[f"ddtheta{k + 1}"] = Quantity(float(st["qdd"][k]), "m/s²" if lin else "rad/s²")
    rev = all(j.type == "revolute" for j in robot.joints)
    inst.vars["q"] = Quantity(np.asarray(st["q"], dtype=float), "rad" if rev else "")
    inst.vars["qd"] = Quantity(np.asarray(st["qd"], dtype=float), "rad/s" if rev else "")
    inst.vars["qdd"] = Quantity(np.asarray(st["qdd"], dtype=float), "rad/s²" if rev else "")
    g = robot.gravity if st.get("gravity") is None else st["gravity"]
    inst.vars["g"] = Quantity(float(np.linalg.norm(g)), "m/s²")
    if st.get("f_N") is not None:
        inst.vars["fN"] = Quantity(np.asarray(st["f_N"], dtype=float), "N")
    for k, lk in enumerate(robot.links):
        inst.vars[f"m{k + 1}"] = Quantity(float(lk.mass), "kg")
        if robot.dh:
            inst.vars[f"a{k + 1}"] = Quantity(float(robot.dh[k]["a"]), "m")




def _joint_unit(robot, k: int) -> tuple[str, str]:
    return ("force", "N") if robot.joints[k].type == "prismatic" else ("torque", "N·m")


def _field(inst: Instance, key: str, label: str, family: str, ref, **kw) -> Field:
    spec = inst.spec
    f = Field(
        key=key,
        label_tex=label,
        family=family,
        unit=kw.pop("unit", spec.unit or ""),
        reference=ref,
        rtol=kw.pop("rtol", spec.rtol),
        atol=kw.pop("atol", spec.atol),
        **kw,
    )
    inst.fields.append(f)
    return f


def _shuffle(rng, ids: list[str]) -> list[str]:
    order = list(ids)
    for _ in range(10):
        order = [ids[k] for k in rng.permutation(len(ids))]
        if order != ids or len(ids) < 2:
            break
    return order


# --- lesson 1: the dynamic model ------------------------------------------------------------------


@generator
def tau_part(inst: Instance, rng, params: dict) -> None:
    """One part of τ (eq. 8.1) at one joint: params robot, part (total|inertial|coriolis|gravity|friction),
    joint (1-based), qd/qdd (bool)."""
    robot = _robot(params)
    st = _state(rng, robot, params)
    _state_vars(inst, robot, st)
    d = decompose_state(robot, st)
    part = params.get("part", "tau")
    part = "tau" if part == "total" else part
    k = int(params.get("joint", 1)) - 1
    family, unit = _joint_unit(robot, k)
    for name in ("inertial", "coriolis", "gravity", "friction", "tau"):
        inst.vars[f"{name}_{k + 1}"] = Quantity(float(getattr(d, name)[k]), unit)
    inst.vars["M"] = Quantity(d.mass_matrix, "")
    sym = {
        "tau": rf"\tau_{{{k + 1}}}",
        "gravity": rf"g_{{{k + 1}}}(\theta)",
        "coriolis": rf"n_{{{k + 1}}}(\theta,\dot\theta)",
        "inertial": rf"(M\ddot\theta)_{{{k + 1}}}",
        "friction": rf"(R\dot\theta)_{{{k + 1}}}",
    }[part]
    _field(inst, "answer", sym, family, float(getattr(d, part)[k]), unit=unit)
    inst.solution_link = lab_url(robot, st)


@generator
def dominant_part(inst: Instance, rng, params: dict) -> None:
    """Which part of τ_k is largest in magnitude at a random state (options: the TOML option ids
    inertial, coriolis, gravity, friction)."""
    robot = _robot(params)
    k = int(params.get("joint", 1)) - 1
    ids = [o.id for o in inst.spec.options]
    for _ in range(50):
        st = _state(rng, robot, params)
        st["qd"] = _grid(rng, -3, 3, 0.5, size=robot.dof)
        st["qdd"] = _grid(rng, -3, 3, 0.5, size=robot.dof)
        d = decompose_state(robot, st)
        mags = {p: abs(float(getattr(d, p)[k])) for p in ids}
        best = sorted(mags.values(), reverse=True)
        if best[0] > 1.5 * best[1] and best[0] > 0.1:
            break
    _state_vars(inst, robot, st)
    _, unit = _joint_unit(robot, k)
    for p in ids:
        inst.vars[f"{p}_{k + 1}"] = Quantity(float(getattr(d, p)[k]), unit)
    inst.correct = [max(mags, key=mags.get)]
    inst.options = _shuffle(rng, ids)
    inst.solution_link = lab_url(robot, st)


@generator
def direct_problem(inst: Instance, rng, params: dict) -> None:
    """The direct problem for a 1-DOF robot: θ̈ from τ = M(θ)θ̈ + n + g + Rθ̇ (answer in rad/s² or deg/s²)."""
    robot = _robot(params | {"robot": params.get("robot", "pendulum")})
    if robot.dof != 1:
        raise ExerciseError("direct_problem needs a robot with one joint")
    st = _state(rng, robot, params)
    qdd = st["qdd"].copy()
    if not np.any(qdd):
        qdd[0] = 1.5
    st["qdd"] = qdd
    d = decompose_state(robot, st)
    _state_vars(inst, robot, {**st, "qdd": np.zeros(1)})
    inst.vars["tau"] = Quantity(float(d.tau[0]), "N·m")
    inst.vars["M11"] = Quantity(float(d.mass_matrix[0, 0]), "kg·m²")
    inst.vars["rest"] = Quantity(float(d.coriolis[0] + d.gravity[0] + d.friction[0]), "N·m")
    _field(inst, "answer", r"\ddot\theta_1", "angular_acceleration", float(qdd[0]))


# --- choice and ordering from the TOML --------------------------------------------------------------


@generator
def choice(inst: Instance, rng, params: dict) -> None:
    ids = [o.id for o in inst.spec.options]
    inst.correct = [o.id for o in inst.spec.options if o.correct]
    if len(ids) < 2 or not inst.correct:
        raise ExerciseError(f"exercise {inst.spec.id}: a choice needs ≥ 2 options and a correct one")
    inst.options = _shuffle(rng, ids)


@generator
def ordering(inst: Instance, rng, params: dict) -> None:
    ids = [o.id for o in inst.spec.options]
    if len(ids) < 3:
        raise ExerciseError(f"exercise {inst.spec.id}: an ordering needs ≥ 3 items")
    inst.correct = ids
    inst.options = _shuffle(rng, ids)


# --- lesson 2: moving frames --------------------------------------------------------------------------


@generator
def moving_point(inst: Instance, rng, params: dict) -> None:
    """ᴬv̇_q for a frame B turning about z_A. params: case = fixed (ᴮq at rest, shared origins) | moving
    (ᴮq moves) | general (also ᴬv̇_OB); term = total (default) or one term (coriolis, …)."""
    case = params.get("case", "fixed")
    phi = float(_deg(rng, -90, 90, 15))
    omega = float(_grid(rng, -3, 3, 0.5, nonzero=True))
    omegad = float(_grid(rng, -2, 2, 0.5))
    q_b = np.append(_grid(rng, -1, 1, 0.1, size=2), 0.0)
    if not np.any(q_b):
        q_b[0] = 0.5
    v_b = np.zeros(3)
    a_b = np.zeros(3)
    a0 = np.zeros(3)
    if case in ("moving", "general"):
        v_b = np.append(_grid(rng, -1, 1, 0.1, size=2), 0.0)
        if not np.any(v_b):
            v_b[1] = 0.4
        a_b = np.append(_grid(rng, -1, 1, 0.5, size=2), 0.0)
    if case == "general":
        a0 = np.append(_grid(rng, -2, 2, 0.5, size=2), 0.0)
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
    f = _field(inst, "answer", label, "acceleration", t[term])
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


# --- lesson 3: inertia --------------------------------------------------------------------------------


def _cuboid(rng):
    m = float(_grid(rng, 1, 12, 1))
    w, l, h = (float(x) for x in rng.choice(np.arange(1, 11) / 10, size=3, replace=False))
    return m, w, l, h


def _cuboid_vars(inst: Instance, m, w, l, h) -> None:
    inst.vars.update(
        {"m": Quantity(m, "kg"), "w": Quantity(w, "m"), "l": Quantity(l, "m"), "h": Quantity(h, "m")}
    )
    inst.vars["I_corner"] = Quantity(inertia.cuboid_inertia_corner(m, w, l, h), "kg·m²")
    inst.vars["I_center"] = Quantity(inertia.cuboid_inertia_center(m, w, l, h), "kg·m²")
    inst.vars["u_c"] = Quantity(np.array([w, l, h]) / 2, "m")


@generator
def cuboid_tensor(inst: Instance, rng, params: dict) -> None:
    """ᴬI of the lecture's cuboid about its corner (``where = corner``) or ᶜI about its centre."""
    m, w, l, h = _cuboid(rng)
    _cuboid_vars(inst, m, w, l, h)
    corner = inertia.cuboid_inertia_corner(m, w, l, h)
    center = inertia.cuboid_inertia_center(m, w, l, h)
    if params.get("where", "corner") == "corner":
        f = _field(inst, "answer", r"{}^A I", "inertia", corner)
        flipped = corner.copy()
        flipped[~np.eye(3, dtype=bool)] *= -1
        f.mistakes += [Mistake(flipped, "mis.product_sign"), Mistake(center, "mis.center_vs_corner")]
    else:
        f = _field(inst, "answer", r"{}^C I", "inertia", center)
        f.mistakes.append(Mistake(corner, "mis.center_vs_corner"))


@generator
def cuboid_entry(inst: Instance, rng, params: dict) -> None:
    """One entry of the cuboid's tensor: where = corner|center, entry = xx|yy|zz|xy|xz|yz (for off-diagonal
    entries the *product of inertia* ᴬi_xy = ∭ x y dm is asked, i.e. minus the tensor entry)."""
    m, w, l, h = _cuboid(rng)
    _cuboid_vars(inst, m, w, l, h)
    where = params.get("where", "corner")
    I = (inertia.cuboid_inertia_corner if where == "corner" else inertia.cuboid_inertia_center)(m, w, l, h)
    e = params.get("entry", "xx")
    idx = {"x": 0, "y": 1, "z": 2}
    value = float(I[idx[e[0]], idx[e[1]]])
    if e[0] != e[1]:
        value = -value
    pre = "A" if where == "corner" else "C"
    inst.vars["answer_ref"] = Quantity(value, "kg·m²")
    f = _field(inst, "answer", rf"{{}}^{pre} i_{{{e}}}", "inertia", value)
    other = (inertia.cuboid_inertia_center if where == "corner" else inertia.cuboid_inertia_corner)(
        m, w, l, h
    )
    o = float(other[idx[e[0]], idx[e[1]]]) * (-1 if e[0] != e[1] else 1)
    if abs(o - value) > 1e-12:
        f.mistakes.append(Mistake(o, "mis.center_vs_corner"))


@generator
def steiner_tensor(inst: Instance, rng, params: dict) -> None:
    """Satz von Steiner in matrix form: ᴬI = ᶜI + m(ᴬu_Cᵀᴬu_C·E₃ − ᴬu_C·ᴬu_Cᵀ), for a cuboid's ᶜI and a
    random ᴬu_C."""
    m, w, l, h = _cuboid(rng)
    _cuboid_vars(inst, m, w, l, h)
    I_c = inertia.cuboid_inertia_center(m, w, l, h)
    u = _grid(rng, -1, 1, 0.1, size=3)
    if np.count_nonzero(u) < 2:
        u[:2] = [0.3, -0.2]
    inst.vars["u"] = Quantity(u, "m")
    inst.vars["utu"] = Quantity(float(u @ u), "m")
    inst.vars["uuT"] = Quantity(np.outer(u, u), "")
    I_a = inertia.steiner(I_c, m, u)
    inst.vars["answer_ref"] = Quantity(I_a, "kg·m²")
    f = _field(inst, "answer", r"{}^A I", "inertia", I_a)
    f.mistakes += [
        Mistake(I_c + m * float(u @ u) * np.eye(3), "mis.outer_missing"),
        Mistake(I_c + m * (float(u @ u) * np.eye(3) + np.outer(u, u)), "mis.outer_sign"),
        Mistake(I_c - m * (float(u @ u) * np.eye(3) - np.outer(u, u)), "mis.steiner_direction"),
    ]


@generator
def principal_plate(inst: Instance, rng, params: dict) -> None:
    """Principal axes of a thin plate in the x-y plane: the angle φ ∈ (−45°, 45°] from x_A to the nearest
    principal axis (answer in deg or rad) and the principal moments (ascending)."""
    a = float(_grid(rng, 1, 8, 0.5))
    c = float(_grid(rng, 1, 8, 0.5))
    b = float(_grid(rng, -3, 3, 0.5, nonzero=True))
    I = np.array([[a, -b, 0.0], [-b, c, 0.0], [0.0, 0.0, a + c]])
    moments, R = inertia.principal_axes(I)
    angles = []
    for k in range(3):
        ax = R[:, k]
        if abs(ax[2]) > 0.5:
            continue
        ang = np.arctan2(ax[1], ax[0])
        ang = (ang + np.pi / 2) % np.pi - np.pi / 2  # an axis, not a direction: (−90°, 90°]
        angles.append(ang)
    phi = min(angles, key=abs)
    if abs(abs(phi) - np.pi / 4) < 1e-9:
        phi = abs(phi)
    inst.vars.update(
        {
            "I": Quantity(I, "kg·m²"),
            "ixx": Quantity(a, "kg·m²"),
            "iyy": Quantity(c, "kg·m²"),
            "ixy": Quantity(b, "kg·m²"),
            "moments": Quantity(moments, "kg·m²"),
            "R": Quantity(R, ""),
            "phi": Quantity(float(phi), "rad"),
        }
    )
    f = _field(inst, "phi", r"\varphi", "angle", float(phi), unit="deg", atol=np.radians(0.5), rtol=0.01)
    other = phi - np.sign(phi or 1) * np.pi / 2
    f.mistakes += [Mistake(other, "mis.other_axis"), Mistake(-phi, "mis.product_sign")]
    _field(inst, "moments", r"(I_1, I_2, I_3)", "inertia", moments, unit="kg·m²")


# --- lesson 4: neighbouring links ------------------------------------------------------------------------


@generator
def neighbour_vectors(inst: Instance, rng, params: dict) -> None:
    """The lecture's warning for the two-link arm: ¹u_C2 (in {1}), ²₁R·¹u_C2 and ²u_C2."""
    robot = _robot(params)
    st = _state(rng, robot, {"qd": False, "qdd": False})
    st["q"][1] = float(_deg(rng, -150, 150, 15, nonzero=True))
    _state_vars(inst, robot, st)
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
    f = _field(inst, "uc_in1", r"{}^1\vec u_{C_2}", "length", u_c_in1, unit="m")
    f.mistakes += [Mistake(R12 @ u_c2, "mis.u_next_missing"), Mistake(u_c2, "mis.not_rotated")]
    _field(inst, "rotated", r"{}^2_1R\,{}^1\vec u_{C_2}", "length", R12.T @ u_c_in1, unit="m")
    f = _field(inst, "own", r"{}^2\vec u_{C_2}", "length", u_c2.copy(), unit="m")
    f.mistakes.append(Mistake(R12.T @ u_c_in1, "mis.not_rotated"))


@generator
def u_next(inst: Instance, rng, params: dict) -> None:
    """ⁱu_{i+1} in {i} at a random joint angle (params robot, index i)."""
    robot = _robot(params)
    st = _state(rng, robot, {"qd": False, "qdd": False})
    _state_vars(inst, robot, st)
    i = int(params.get("index", 0))
    tr = newton_euler(robot, st["q"], st["qd"], st["qdd"])
    _field(inst, "answer", rf"{{}}^{i}\vec u_{{{i + 1}}}", "length", tr.u_next[i].copy(), unit="m")


# --- lesson 5: Newton and Euler for one body ----------------------------------------------------------


@generator
def euler_cuboid(inst: Instance, rng, params: dict) -> None:
    """n_C = ᶜI·ω̇ + ω × ᶜI·ω for the lecture's cuboid (axes through C along its edges)."""
    m, w, l, h = _cuboid(rng)
    _cuboid_vars(inst, m, w, l, h)
    I = inertia.cuboid_inertia_center(m, w, l, h)
    omega = _grid(rng, -3, 3, 1, size=3)
    if np.count_nonzero(omega) < 2:
        omega[:2] = [2.0, -1.0]
    omegad = _grid(rng, -2, 2, 1, size=3) if params.get("omegad", True) else np.zeros(3)
    n_c = euler_moment(I, omega, omegad)
    Iw = I @ omega
    inst.vars.update(
        {
            "omega": Quantity(omega, "rad/s"),
            "omegad": Quantity(omegad, "rad/s²"),
            "I": Quantity(I, "kg·m²"),
            "Iw": Quantity(Iw, ""),
            "Iwd": Quantity(I @ omegad, "N·m"),
            "gyro": Quantity(np.cross(omega, Iw), "N·m"),
            "n_c": Quantity(n_c, "N·m"),
        }
    )
    f = _field(inst, "answer", r"\vec n_C", "torque", n_c)
    f.mistakes += [
        Mistake(I @ omegad, "mis.gyro_missing"),
        Mistake(I @ omegad + np.cross(Iw, omega), "mis.cross_order"),
    ]


# --- lessons 6 and 7: Newton–Euler ------------------------------------------------------------------------


def step_label(step: str) -> str:
    """The lecture's symbol for a stepper step id: forward.vd_c.2 → {}^{2}\\dot{\\vec v}_{C_{2}}."""
    pas, qty, idx = step.split(".")
    i = int(idx)
    if pas == "backward" and qty == "tau":
        return rf"\tau_{{{i + 1}}}"
    base = {
        "omega": r"\vec\omega",
        "omegad": r"\dot{\vec\omega}",
        "vd": r"\dot{\vec v}",
        "vd_c": r"\dot{\vec v}",
        "f_c": r"\vec f",
        "n_c": r"\vec n",
        "f": r"\vec f",
        "n": r"\vec n",
    }[qty]
    sub = f"C_{{{i}}}" if qty in ("vd_c", "f_c", "n_c") else str(i)
    return rf"{{}}^{{{i}}}{base}_{{{sub}}}"


def _trace_vars(inst: Instance, robot, tr, st: dict) -> None:
    """The whole trace as exercise values (for prompts that give the inputs of one step).

    Link i = 1 … n (in {i}): omega_i, omegad_i, vd_i, vd_c_i, f_c_i, n_c_i, u_c_i (ⁱu_Ci), I_c_i;
    frame i = 0 … n-1: R_i = ⁱ_{i+1}R, Rt_i = ⁱ⁺¹_iR, u_i = ⁱu_{i+1}, uc_next_i = ⁱu_C{i+1},
    fc_in_i / nc_in_i = ⁱf_C{i+1} / ⁱn_C{i+1} (rotated into {i}), w_in_i / wd_in_i = ⁱω_{i+1} / ⁱω̇_{i+1};
    i = 0 … n: f_i, n_i; tau_k (k = 1 … n); vd0 = ⁰v̇_0."""
    from app.dynamics.newton_euler import base_acceleration

    names = ("omega", "omegad", "vd", "vd_c", "f_c", "n_c")
    units = ("rad/s", "rad/s²", "m/s²", "m/s²", "N", "N·m")
    n = robot.dof
    for i in range(1, n + 1):
        for k, (name, unit) in enumerate(zip(names, units, strict=True)):
            inst.vars[f"{name}_{i}"] = Quantity(tr.forward[i - 1, k].copy(), unit)
        inst.vars[f"u_c_{i}"] = Quantity(np.asarray(robot.links[i - 1].u_c, dtype=float), "m")
        inst.vars[f"I_c_{i}"] = Quantity(np.asarray(robot.links[i - 1].I_c, dtype=float), "kg·m²")
    vd0 = base_acceleration(robot, st["gravity"])
    inst.vars["vd0"] = Quantity(vd0, "m/s²")
    for i in range(n):
        R, u = tr.R_i_ip1[i], tr.u_next[i]
        e = robot.joints[i].axis
        w_prev = tr.forward[i - 1, 0] if i else np.zeros(3)
        wd_prev = tr.forward[i - 1, 1] if i else np.zeros(3)
        rev = robot.joints[i].type == "revolute"
        w_in = w_prev + (st["qd"][i] * e if rev else 0.0)
        wd_in = wd_prev + ((st["qdd"][i] * e + np.cross(w_prev, st["qd"][i] * e)) if rev else 0.0)
        inst.vars.update(
            {
                f"R_{i}": Quantity(R.copy(), ""),
                f"Rt_{i}": Quantity(R.T.copy(), ""),
                f"u_{i}": Quantity(u.copy(), "m"),
                f"uc_next_{i}": Quantity(u + R @ robot.links[i].u_c, "m"),
                f"fc_in_{i}": Quantity(R @ tr.forward[i, 4], "N"),
                f"nc_in_{i}": Quantity(R @ tr.forward[i, 5], "N·m"),
                f"w_in_{i}": Quantity(np.asarray(w_in, dtype=float), "rad/s"),
                f"wd_in_{i}": Quantity(np.asarray(wd_in, dtype=float), "rad/s²"),
            }
        )
    for i in range(n + 1):
        inst.vars[f"f_{i}"] = Quantity(tr.backward[i, 0].copy(), "N")
        inst.vars[f"n_{i}"] = Quantity(tr.backward[i, 1].copy(), "N·m")
    for k in range(n):
        inst.vars[f"tau_{k + 1}"] = Quantity(
            float(tr.tau[k]), "N" if robot.joints[k].type == "prismatic" else "N·m"
        )


@generator
def ne_steps(inst: Instance, rng, params: dict) -> None:
    """Quantities of the Newton–Euler trace (params: robot, steps = list of stepper step ids in the lecture's
    order, qd/qdd/tool/gravity switches). The first wrong one opens the stepper there."""
    robot = _robot(params)
    st = _state(rng, robot, params)
    _state_vars(inst, robot, st)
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
        f = _field(inst, s, step_label(s), FAMILY[unit], value, unit=unit, step=s)
        rec = recs[s]
        f.worked = rec["latex"] + r" \\ " + rec["latex_numbers"]
        if np.any(g):
            f.mistakes.append(Mistake(ne_quantity(no_g, robot, s)[0], "mis.no_gravity"))
            f.mistakes.append(Mistake(ne_quantity(flipped, robot, s)[0], "mis.gravity_sign"))
        if pas == "backward" and qty == "n":
            i = int(idx)
            last = np.cross(tr.u_next[i], tr.R_i_ip1[i] @ tr.backward[i + 1, 0])
            if np.any(np.abs(last) > 1e-9):
                f.mistakes.append(Mistake(value - last, "mis.moment_last_term"))
        if pas == "forward" and qty == "omegad" and robot.joints[int(idx) - 1].type == "revolute":
            i = int(idx)
            w_prev = tr.forward[i - 2, 0] if i > 1 else np.zeros(3)
            coupling = np.cross(w_prev, st["qd"][i - 1] * robot.joints[i - 1].axis)
            if np.any(np.abs(coupling) > 1e-9):
                f.mistakes.append(Mistake(value - tr.R_i_ip1[i - 1].T @ coupling, "mis.omegad_coupling"))
    inst.stepper = lambda step: lab_url(robot, st, extra={"mode": "ne", "step": step})


# --- lesson 8: Lagrange -----------------------------------------------------------------------------------


@generator
def kinetic_energy(inst: Instance, rng, params: dict) -> None:
    """e_kin = ½ θ̇ᵀ M(θ) θ̇ (J) at a random state."""
    robot = _robot(params)
    st = _state(rng, robot, {**params, "qdd": False})
    if not np.any(st["qd"]):
        st["qd"][0] = 1.0
    _state_vars(inst, robot, st)
    d = decompose_state(robot, st)
    M = d.mass_matrix
    e = 0.5 * float(st["qd"] @ M @ st["qd"])
    inst.vars.update({"M": Quantity(M, "kg·m²"), "e_kin": Quantity(e, "J")})
    f = _field(inst, "answer", r"e_{kin}", "energy", e)
    f.mistakes.append(Mistake(2 * e, "mis.half"))


@generator
def mass_matrix(inst: Instance, rng, params: dict) -> None:
    """M(θ) (n×n) at a random θ."""
    robot = _robot(params)
    st = _state(rng, robot, {"qd": False, "qdd": False})
    _state_vars(inst, robot, st)
    M = decompose_state(robot, st).mass_matrix
    _field(inst, "answer", r"M(\theta)", "inertia", M, unit="kg·m²")


@generator
def potential_energy(inst: Instance, rng, params: dict) -> None:
    """e_pot = Σ −m_i ⁰gᵀ ⁰u_Ci with e_pot,ref = 0 (J) at a random θ."""
    robot = _robot(params)
    st = _state(rng, robot, {"qd": False, "qdd": False})
    _state_vars(inst, robot, st)
    T = frame_poses(robot, st["q"])
    e = 0.0
    for i, lk in enumerate(robot.links, start=1):
        p = T[i][:3, :3] @ lk.u_c + T[i][:3, 3]
        inst.vars[f"uc{i}"] = Quantity(p, "m")
        e += -lk.mass * float(robot.gravity @ p)
    inst.vars["e_pot"] = Quantity(e, "J")
    _field(inst, "answer", r"e_{pot}", "energy", e)


# --- lesson 9: comparison ---------------------------------------------------------------------------------


@generator
def opcount(inst: Instance, rng, params: dict) -> None:
    """The lecture's count: method = ne|lagrange, op = mul|add, for a random n (2 … 12)."""
    n = int(_grid(rng, 2, 12, 1))
    counts = lecture_operation_counts(n)
    method, op = params.get("method", "ne"), params.get("op", "mul")
    other = "add" if op == "mul" else "mul"
    inst.vars["n"] = Quantity(n, "", kind="int")
    for k, v in counts.items():
        inst.vars[k] = Quantity(v, "", kind="int")
    f = _field(
        inst, "answer", rf"N_{{{op}}}", "one", float(counts[f"{method}_{op}"]), unit="", rtol=0.0, atol=0.5
    )
    f.mistakes.append(Mistake(float(counts[f"{method}_{other}"]), "mis.add_mul"))


@generator
def opcount_ratio(inst: Instance, rng, params: dict) -> None:
    """How many times more multiplications Lagrange needs than Newton–Euler for a random n (2 … 12)."""
    n = int(_grid(rng, 2, 12, 1))
    counts = lecture_operation_counts(n)
    op = params.get("op", "mul")
    inst.vars["n"] = Quantity(n, "", kind="int")
    for k, v in counts.items():
        inst.vars[k] = Quantity(v, "", kind="int")
    ratio = counts[f"lagrange_{op}"] / counts[f"ne_{op}"]
    inst.vars["ratio"] = Quantity(ratio, "", digits=3)
    _field(inst, "answer", r"N_{L}/N_{NE}", "one", ratio, unit="", rtol=0.02)
