"""The kinds of ``{{…}}`` placeholder (see :mod:`.placeholders` for the syntax): each computes one
:class:`~.placeholder_spec.Quantity` (value in SI plus unit) with :mod:`app.dynamics`.

``KINDS`` maps a placeholder's kind (``tau``, ``M``, ``ne``, ``inertia``, …) to its function; ``lab`` and
``v`` (an exercise's own value) are handled by :func:`.placeholders.evaluate` itself.

>>> from app.lessons.placeholder_spec import parse
>>> KINDS["ops"](parse("ops:ne_mul:n=6")).value
657
>>> print(KINDS["tau"](parse("tau:pendulum:q=0:part=total")).unit)
N·m
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np

from app import notation
from app.dynamics import inertia, lagrange
from app.dynamics.chain import frame_poses
from app.dynamics.decomposition import mass_matrix
from app.dynamics.library import builtin_robot
from app.dynamics.newton_euler import newton_euler
from app.explain import lagrange_tex
from app.explain.equations import explain

from .kinematics import euler_moment, lecture_operation_counts, moving_frame_terms
from .placeholder_spec import (
    COMP,
    PlaceholderError,
    Quantity,
    Spec,
    decompose_state,
    joint_index,
    joint_unit,
    ne_quantity,
    parse_step,
    robot_of,
    state,
)
from .widgets import geometry


@lru_cache(maxsize=256)
def _ne_trace(robot_id: str, key: tuple):
    robot = builtin_robot(robot_id)
    q, qd, qdd, g, fN, nN = (None if x is None else np.array(x) for x in key)
    return newton_euler(robot, q, qd, qdd, gravity=g, f_N=fN, n_N=nN)


def _tkey(st: dict) -> tuple:
    return tuple(
        None if st[k] is None else tuple(np.asarray(st[k]).tolist())
        for k in ("q", "qd", "qdd", "gravity", "f_N", "n_N")
    )


def _tau(spec: Spec) -> Quantity:
    robot = robot_of(spec)
    st = state(spec, robot)
    part = spec.get("part", "total")
    if part not in notation.PARTS:
        raise PlaceholderError(f"{{{{{spec.source}}}}}: part must be one of {', '.join(notation.PART_ORDER)}")
    vals = getattr(decompose_state(robot, st), notation.PARTS[part].message_key)
    j = joint_index(spec, robot)
    if j is None:
        units = {joint_unit(robot, k, "N·m", "N") for k in range(robot.dof)}
        return Quantity(vals.copy(), units.pop() if len(units) == 1 else "")
    return Quantity(float(vals[j]), joint_unit(robot, j, "N·m", "N"))


def _mass_matrix(spec: Spec) -> Quantity:
    robot = robot_of(spec)
    st = state(spec, robot)
    M = mass_matrix(robot, st["q"])
    r, c = joint_index(spec, robot, "row"), joint_index(spec, robot, "col")
    if r is None and c is None:
        units = {joint_unit(robot, k, "kg·m²", "kg") for k in range(robot.dof)}
        return Quantity(M.copy(), units.pop() if len(units) == 1 else "")
    if r is None or c is None:
        raise PlaceholderError(f"{{{{{spec.source}}}}}: give both row= and col=")
    prismatic = robot.joints[r].type == "prismatic", robot.joints[c].type == "prismatic"
    unit = {(False, False): "kg·m²", (True, True): "kg"}.get(prismatic, "")
    return Quantity(float(M[r, c]), unit)


def _ekin(spec: Spec) -> Quantity:
    robot = robot_of(spec)
    st = state(spec, robot)
    return Quantity(0.5 * float(st["qd"] @ mass_matrix(robot, st["q"]) @ st["qd"]), "J")


def _epot(spec: Spec) -> Quantity:
    robot = robot_of(spec)
    st = state(spec, robot)
    T = frame_poses(robot, st["q"])
    e = sum(
        -lk.mass * float(robot.gravity @ (T[i][:3, :3] @ lk.u_c + T[i][:3, 3]))
        for i, lk in enumerate(robot.links, start=1)
    )
    return Quantity(float(e), "J")


def _ne(spec: Spec) -> Quantity:
    robot = robot_of(spec)
    st = state(spec, robot)
    trace = _ne_trace(robot.id, _tkey(st))
    try:
        value, unit = ne_quantity(trace, robot, spec.need("step"))
    except PlaceholderError as exc:
        raise PlaceholderError(f"{{{{{spec.source}}}}}: {exc}") from None
    return Quantity(value, unit)


def _ne_tex(spec: Spec) -> Quantity:
    robot = robot_of(spec)
    st = state(spec, robot)
    pas, qty, index = parse_step(spec.need("step"), robot.dof, f"{{{{{spec.source}}}}}")
    trace = _ne_trace(robot.id, _tkey(st))
    recs = explain(
        robot, trace, st["q"], st["qd"], st["qdd"], gravity=st["gravity"], f_N=st["f_N"], n_N=st["n_N"]
    )
    for r in recs:
        if r.get("pass") == pas and r.get("quantity") == qty and r.get("index") == index:
            return Quantity(r["latex_numbers"] if spec.get("which") == "numbers" else r["latex"], kind="tex")
    raise PlaceholderError(f"{{{{{spec.source}}}}}: the stepper has no such equation")


def lagrange_module():
    """:mod:`app.dynamics.lagrange` (a lesson's Lagrange part says "pending" when this is None)."""
    return lagrange


def _lagrange(spec: Spec) -> Quantity:
    lag = lagrange_module()
    if lag is None:
        raise PlaceholderError(f"{{{{{spec.source}}}}}: app.dynamics.lagrange is not available yet")
    robot = robot_of(spec)
    st = state(spec, robot)
    ev = lag.derive(robot).evaluate(st["q"], st["qd"], st["qdd"])
    what = spec.get("what", "tau")
    table = {
        "tau": (ev.tau, "N·m"),
        "e_kin": (ev.e_kin, "J"),
        "e_pot": (ev.e_pot, "J"),
        "M": (ev.mass_matrix, "kg·m²"),
        "g": (ev.gravity, "N·m"),
        "n": (ev.coriolis, "N·m"),
    }
    if what not in table:
        raise PlaceholderError(f"{{{{{spec.source}}}}}: what= must be one of {', '.join(table)}")
    value, unit = table[what]
    j = joint_index(spec, robot)
    if j is not None and np.ndim(value) == 1:
        return Quantity(float(value[j]), unit)
    return Quantity(np.asarray(value, dtype=float).copy() if np.ndim(value) else float(value), unit)


def _lagrange_tex(spec: Spec) -> Quantity:
    lag = lagrange_module()
    if lag is None:
        raise PlaceholderError(f"{{{{{spec.source}}}}}: app.dynamics.lagrange is not available yet")
    robot = robot_of(spec)
    model = lag.derive(robot, symbolic=spec.get("symbolic") == "1")
    what = spec.get("what", "M")
    tex = lagrange_tex.latex(model)
    if what not in tex:
        raise PlaceholderError(f"{{{{{spec.source}}}}}: what= must be one of {', '.join(sorted(tex))}")
    return Quantity(tex[what], kind="tex")


def _cuboid_args(spec: Spec) -> tuple[float, float, float, float]:
    return spec.number("m"), spec.number("w"), spec.number("l"), spec.number("h")


def _cuboid_tensor(spec: Spec) -> np.ndarray:
    which = spec.args[0] if spec.args else ""
    fn = {"cuboid_corner": inertia.cuboid_inertia_corner, "cuboid_center": inertia.cuboid_inertia_center}
    if which not in fn:
        raise PlaceholderError(f"{{{{{spec.source}}}}}: use cuboid_corner or cuboid_center")
    try:
        return fn[which](*_cuboid_args(spec))
    except ValueError as exc:
        raise PlaceholderError(f"{{{{{spec.source}}}}}: {exc}") from None


def _inertia(spec: Spec) -> Quantity:
    I = _cuboid_tensor(spec)
    if "entry" in spec.opts:
        e = spec.opts["entry"]
        if len(e) != 2 or any(c not in COMP for c in e):
            raise PlaceholderError(f"{{{{{spec.source}}}}}: entry= must be two of x, y, z")
        return Quantity(float(I[COMP[e[0]], COMP[e[1]]]), "kg·m²")
    if "product" in spec.opts:
        e = spec.opts["product"]
        if len(e) != 2 or e[0] == e[1] or any(c not in COMP for c in e):
            raise PlaceholderError(f"{{{{{spec.source}}}}}: product= must be xy, xz or yz")
        return Quantity(-float(I[COMP[e[0]], COMP[e[1]]]), "kg·m²")
    return Quantity(I, "kg·m²")


def _principal(spec: Spec) -> Quantity:
    moments, _ = inertia.principal_axes(_cuboid_tensor(spec))
    if "k" in spec.opts:
        k = int(spec.number("k"))
        if k not in (1, 2, 3):
            raise PlaceholderError(f"{{{{{spec.source}}}}}: k must be 1, 2 or 3")
        return Quantity(float(moments[k - 1]), "kg·m²")
    return Quantity(moments, "kg·m²")


def _euler(spec: Spec) -> Quantity:
    I = inertia.cuboid_inertia_center(*_cuboid_args(spec))
    w = spec.vector("omega", 3)
    wd = spec.vector("omegad", 3, default=np.zeros(3))
    term = spec.get("term", "total")
    table = {"total": euler_moment(I, w, wd), "inertial": I @ wd, "gyro": np.cross(w, I @ w), "L": I @ w}
    if term not in table:
        raise PlaceholderError(f"{{{{{spec.source}}}}}: term= must be one of {', '.join(table)}")
    return Quantity(table[term], "" if term == "L" else "N·m")


def _moving(spec: Spec) -> Quantity:
    terms = moving_frame_terms(
        phi=spec.number("phi", 0.0),
        omega=spec.number("omega", 0.0),
        omegad=spec.number("omegad", 0.0),
        q_b=spec.vector("q", 3, default=np.zeros(3)),
        v_b=spec.vector("v", 3, default=np.zeros(3)),
        a_b=spec.vector("a", 3, default=np.zeros(3)),
        a_origin=spec.vector("a0", 3, default=np.zeros(3)),
    )
    term = spec.get("term", "total")
    if term not in terms:
        raise PlaceholderError(f"{{{{{spec.source}}}}}: term= must be one of {', '.join(terms)}")
    return Quantity(terms[term], "m/s²")


def _geom(spec: Spec) -> Quantity:
    robot = robot_of(spec)
    st = state(spec, robot)
    k = int(spec.number("link"))
    if not 1 <= k <= robot.dof:
        raise PlaceholderError(f"{{{{{spec.source}}}}}: link={k} but {robot.id} has links 1 … {robot.dof}")
    what = spec.get("what", "u_next")
    link = geometry(st["q"], robot.id)["links"][k - 1]
    if what not in ("u_next", "u_c", "u_c_in_prev", "rotated"):
        raise PlaceholderError(f"{{{{{spec.source}}}}}: what= must be u_next, u_c, u_c_in_prev or rotated")
    return Quantity(np.asarray(link[what], dtype=float), "m")


def _ops(spec: Spec) -> Quantity:
    if not spec.args:
        raise PlaceholderError(f"{{{{{spec.source}}}}}: which count? (ne_mul, ne_add, lagrange_mul, …)")
    n = int(spec.number("n"))
    counts = lecture_operation_counts(n)
    key = spec.args[0]
    if key == "ratio_mul":
        return Quantity(counts["lagrange_mul"] / counts["ne_mul"], "", digits=int(spec.get("digits", 3)))
    if key == "ratio_add":
        return Quantity(counts["lagrange_add"] / counts["ne_add"], "", digits=int(spec.get("digits", 3)))
    if key not in counts:
        raise PlaceholderError(f"{{{{{spec.source}}}}}: unknown count '{key}'")
    return Quantity(counts[key], "", kind="int")


def _param(spec: Spec) -> Quantity:
    robot = robot_of(spec)
    what = spec.need("what")
    if what == "g":
        return Quantity(float(np.linalg.norm(robot.gravity)), "m/s²")
    k = int(spec.number("link"))
    if not 1 <= k <= robot.dof:
        raise PlaceholderError(f"{{{{{spec.source}}}}}: link={k} but {robot.id} has links 1 … {robot.dof}")
    if what == "mass":
        return Quantity(float(robot.links[k - 1].mass), "kg")
    if what in ("a", "d", "alpha") and robot.dh:
        return Quantity(float(robot.dh[k - 1][what]), "rad" if what == "alpha" else "m")
    raise PlaceholderError(f"{{{{{spec.source}}}}}: what= must be a, d, alpha, mass or g")


KINDS = {
    "tau": _tau,
    "M": _mass_matrix,
    "ne": _ne,
    "ne_tex": _ne_tex,
    "lagrange": _lagrange,
    "lagrange_tex": _lagrange_tex,
    "inertia": _inertia,
    "principal": _principal,
    "moving": _moving,
    "ops": _ops,
    "param": _param,
    "geom": _geom,
    "euler": _euler,
    "ekin": _ekin,
    "epot": _epot,
}
