"""A parsed ``{{…}}`` placeholder and what its fields mean: the robot, its state, a joint, a stepper step.

The syntax is described in :mod:`.placeholders`; this module turns one placeholder's text into a
:class:`Spec` and reads the common fields from it. The state (``q``, ``qd``, ``qdd`` in rad, rad/s,
rad/s² for revolute joints and m, m/s, m/s² for prismatic ones, or ``qdeg`` in degrees) is the one the
lab uses; step ids and the quantities' units come from :mod:`app.notation`.

>>> s = parse("tau:lecture-2link:q=0.3,0.5:joint=1")
>>> s.kind, s.args, s.opts
('tau', ['lecture-2link'], {'q': '0.3,0.5', 'joint': '1'})
>>> parse_step("backward.tau.0", 2)
('backward', 'tau', 0)
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field

import numpy as np

from app import notation
from app.dynamics.decomposition import decompose
from app.dynamics.library import builtin_robot

from .units import parse_number

COMP = {"x": 0, "y": 1, "z": 2}


class PlaceholderError(ValueError):
    """A placeholder that cannot be evaluated; the message quotes it and says what is wrong."""


@dataclass(frozen=True)
class Quantity:
    """A computed value with its SI unit (``""`` for pure numbers) and how to show it."""

    value: object  # float, np.ndarray, or str for kind "tex"/"url"
    unit: str = ""
    kind: str = "num"  # num | int | tex | url
    digits: int = 4


@dataclass
class Spec:
    """A parsed placeholder."""

    kind: str
    args: list[str] = field(default_factory=list)
    opts: dict[str, str] = field(default_factory=dict)
    source: str = ""

    def get(self, key: str, default=None):
        return self.opts.get(key, default)

    def need(self, key: str) -> str:
        if key not in self.opts:
            raise PlaceholderError(f"{{{{{self.source}}}}}: '{key}=' is missing")
        return self.opts[key]

    def number(self, key: str, default: float | None = None) -> float:
        if key not in self.opts:
            if default is None:
                raise PlaceholderError(f"{{{{{self.source}}}}}: '{key}=' is missing")
            return default
        try:
            return parse_number(self.opts[key])
        except ValueError:
            raise PlaceholderError(
                f"{{{{{self.source}}}}}: '{key}={self.opts[key]}' is not a number"
            ) from None

    def vector(self, key: str, n: int | None = None, default=None) -> np.ndarray:
        if key not in self.opts:
            if default is None:
                raise PlaceholderError(f"{{{{{self.source}}}}}: '{key}=' is missing")
            return np.asarray(default, dtype=float)
        try:
            v = np.array([parse_number(x) for x in self.opts[key].split(",")], dtype=float)
        except ValueError:
            raise PlaceholderError(
                f"{{{{{self.source}}}}}: '{key}={self.opts[key]}' is not a list of numbers"
            ) from None
        if n is not None and v.shape != (n,):
            raise PlaceholderError(f"{{{{{self.source}}}}}: '{key}' needs {n} numbers, got {v.size}")
        return v


def parse(source: str) -> Spec:
    """``tau:lecture-2link:q=0.3,0.5:joint=1`` → Spec(kind, args, opts)."""
    parts = [p.strip() for p in source.strip().split(":")]
    if not parts or not parts[0]:
        raise PlaceholderError(f"{{{{{source}}}}}: empty placeholder")
    spec = Spec(kind=parts[0], source=source.strip())
    for p in parts[1:]:
        if "=" in p:
            k, v = p.split("=", 1)
            spec.opts[k.strip()] = v.strip()
        elif p:
            spec.args.append(p)
    return spec


# --- robots, states, joints and steps ------------------------------------------------------------------


def robot_of(spec: Spec):
    """The built-in robot named by the placeholder's first positional field."""
    if not spec.args:
        raise PlaceholderError(f"{{{{{spec.source}}}}}: the robot id is missing")
    try:
        return builtin_robot(spec.args[0])
    except KeyError:
        raise PlaceholderError(f"{{{{{spec.source}}}}}: unknown robot '{spec.args[0]}'") from None


def state(spec: Spec, robot) -> dict:
    """q, qd, qdd, gravity, friction, f_N, n_N from a spec (defaults: first pose, zeros, on)."""
    n = robot.dof
    if "qdeg" in spec.opts:
        q = np.radians(spec.vector("qdeg", n))
    else:
        q = spec.vector("q", n, default=next(iter(robot.poses.values())))
    qd = spec.vector("qd", n, default=np.zeros(n))
    qdd = spec.vector("qdd", n, default=np.zeros(n))
    if np.any(q < robot.lower - 1e-9) or np.any(q > robot.upper + 1e-9):
        raise PlaceholderError(f"{{{{{spec.source}}}}}: q is outside the joint limits of {robot.id}")
    gravity = np.zeros(3) if spec.get("g") == "0" else None
    friction = np.zeros(n) if spec.get("fr") == "0" else None
    f_N = spec.vector("fN", 3) if "fN" in spec.opts else None
    n_N = spec.vector("nN", 3) if "nN" in spec.opts else None
    return {"q": q, "qd": qd, "qdd": qdd, "gravity": gravity, "friction": friction, "f_N": f_N, "n_N": n_N}


def joint_unit(robot, j: int, revolute: str, prismatic: str) -> str:
    return prismatic if robot.joints[j].type == "prismatic" else revolute


def joint_index(spec: Spec, robot, key: str = "joint") -> int | None:
    """The 0-based joint of a 1-based ``joint=k`` (or ``row=``/``col=``) field; None if not given."""
    if key not in spec.opts:
        return None
    k = int(spec.number(key))
    if not 1 <= k <= robot.dof:
        raise PlaceholderError(f"{{{{{spec.source}}}}}: {key}={k} but {robot.id} has joints 1 … {robot.dof}")
    return k - 1


def parse_step(step: str, dof: int, source: str = "") -> tuple[str, str, int]:
    """``forward.vd.1`` → ("forward", "vd", 1), checked against the robot's number of joints."""
    try:
        pas, qty, idx = step.split(".")
        index = int(idx)
    except ValueError:
        raise PlaceholderError(f"{source}: step '{step}' must look like forward.vd.1") from None
    if pas == "forward" and qty in notation.FORWARD and 1 <= index <= dof:
        return pas, qty, index
    if pas == "backward" and qty in notation.BACKWARD and 0 <= index <= dof - 1:
        return pas, qty, index
    raise PlaceholderError(f"{source}: no step '{step}' for a robot with {dof} joints")


def ne_quantity(trace, robot, step: str) -> tuple[np.ndarray | float, str]:
    """The value and SI unit of one stepper step in a :class:`~app.dynamics.newton_euler.Trace`."""
    pas, qty, index = parse_step(step, robot.dof)
    if pas == "forward":
        return trace.forward[index - 1, notation.FORWARD.index(qty)].copy(), notation.unit(qty)
    if qty == "tau":
        return float(trace.tau[index]), notation.unit("tau", robot.joints[index].type == "prismatic")
    k = notation.BACKWARD.index(qty)
    return trace.backward[index, k].copy(), notation.unit(qty)


def decompose_state(robot, st: Mapping):
    """The torque decomposition (:class:`~app.dynamics.decomposition.Decomposition`) at a lesson state."""
    return decompose(
        robot,
        st["q"],
        st["qd"],
        st["qdd"],
        gravity=st["gravity"],
        friction=st["friction"],
        f_N=st["f_N"],
        n_N=st["n_N"],
    )
