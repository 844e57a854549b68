"""Helpers of the exercise generators: "nice" random numbers, a random robot state, exercise values.

Parameters are drawn as numbers that can be handled by hand (angles in steps of 5°, lengths in steps of
0.1 m …). Units: rad, rad/s, rad/s² (m, m/s, m/s² for prismatic joints), kg, m, m/s².

>>> import numpy as np
>>> rng = np.random.default_rng(0)
>>> v = grid(rng, -1, 1, 0.5, size=4)
>>> bool(np.all(np.isin(v, [-1.0, -0.5, 0.0, 0.5, 1.0])))
True
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from app.dynamics.library import builtin_robot

from ..exercise_types import ExerciseError, Field, Instance
from ..placeholder_spec import Quantity

#: A generator fills an :class:`~..exercise_types.Instance` from ``rng`` and the exercise's params.
Generator = Callable[[Instance, np.random.Generator, dict], None]


def grid(rng, lo: float, hi: float, step: float, *, size=None, nonzero: bool = False):
    k = np.arange(round(lo / step), round(hi / step) + 1)
    if nonzero:
        k = k[k != 0]
    return rng.choice(k, size=size) * step


def deg(rng, lo=-90, hi=90, step=5, size=None, nonzero=False):
    return np.radians(grid(rng, lo, hi, step, size=size, nonzero=nonzero))


def robot_of(params: dict):
    rid = params.get("robot", "lecture-2link")
    try:
        return builtin_robot(rid)
    except KeyError:
        raise ExerciseError(f"unknown robot {rid!r}") from None


def random_state(rng, robot, params: dict) -> dict:
    """A nice random state: angles in steps of 5° (or lengths in 0.05 m) inside the limits,
    q̇, q̈ in steps of 0.5; ``qd``/``qdd`` = false in params makes them zero."""
    n = robot.dof
    q = np.empty(n)
    span = float(params.get("angle_span", 90))
    for k, j in enumerate(robot.joints):
        if j.type == "revolute":
            lo = max(-span, np.degrees(j.lower))
            hi = min(span, np.degrees(j.upper))
            q[k] = np.radians(grid(rng, np.ceil(lo / 5) * 5, np.floor(hi / 5) * 5, 5))
        else:
            q[k] = grid(
                rng, np.ceil(j.lower / 0.05) * 0.05 + 0.05, np.floor(j.upper / 0.05) * 0.05 - 0.05, 0.05
            )
    qd = grid(rng, -2, 2, 0.5, size=n) if params.get("qd", True) else np.zeros(n)
    qdd = grid(rng, -2, 2, 0.5, size=n) if params.get("qdd", True) else np.zeros(n)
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
        st["f_N"] = np.append(grid(rng, -5, 5, 1, size=2), 0.0) + 0.0
        st["n_N"] = np.zeros(3)
    return st


def state_vars(inst: Instance, robot, st: dict) -> None:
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


def joint_family(robot, k: int) -> tuple[str, str]:
    """The answer family and SI unit of joint k's τ: force (N) for a prismatic joint, else torque (N·m)."""
    return ("force", "N") if robot.joints[k].type == "prismatic" else ("torque", "N·m")


def add_field(inst: Instance, key: str, label: str, family: str, ref, **kw) -> Field:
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


def shuffled(rng, ids: list[str]) -> list[str]:
    order = list(ids)
    for _ in range(10):
        order = [ids[k] for k in rng.permutation(len(ids))]
        if order != ids or len(ids) < 2:
            break
    return order
