"""``{{…}}`` placeholders in lesson text: numbers computed by :mod:`app.dynamics` at render time.

Syntax: ``{{kind:positional:key=value:key=value}}`` — fields separated by ``:``, vectors by ``,``
(entries may be expressions such as ``pi/6``). Joint and link numbers are 1-based as in the lecture.
In text a placeholder becomes a ``<span class="num" data-value="…">`` with the formatted number and
its unit; inside math it becomes LaTeX (vectors as column vectors, no unit unless ``unit=`` is given).

Kinds (state keys ``q``, ``qd``, ``qdd`` in SI, or ``qdeg`` in degrees; ``g=0`` switches gravity off,
``fr=0`` friction, ``fN``/``nN`` a tool load in frame {n}):

* ``tau:<robot>:q=…:qd=…:qdd=…[:part=total|inertial|coriolis|gravity|friction|tool][:joint=k]``
* ``M:<robot>:q=…[:row=i:col=j]`` — the mass matrix M(θ) or one entry
* ``ekin:<robot>:q=…:qd=…`` — e_kin = ½ θ̇ᵀM(θ)θ̇; ``epot:<robot>:q=…`` — e_pot = −Σ m_i ⁰gᵀ⁰u_Ci (ref. 0)
* ``ne:<robot>:q=…:qd=…:qdd=…:step=forward.vd.1[:comp=x]`` — one quantity of the Newton–Euler trace
  (the stepper's step ids: ``forward.<omega|omegad|vd|vd_c|f_c|n_c>.<i>``, ``backward.<f|n|tau>.<i>``)
* ``ne_tex:<robot>:…:step=…[:which=numbers]`` — that step's equation (LaTeX; math only)
* ``lagrange:<robot>:q=…:qd=…:qdd=…:what=tau|e_kin|e_pot|M|g|n[:joint=k]`` and
  ``lagrange_tex:<robot>:what=M|e_kin|e_pot|g|n|tau[:symbolic=1]`` (math only)
* ``inertia:cuboid_corner|cuboid_center:m=…:w=…:l=…:h=…[:entry=xx|xy|…][:product=xy|xz|yz]``
* ``principal:cuboid_corner|cuboid_center:m=…:w=…:l=…:h=…[:k=1|2|3]`` — principal moments, ascending
* ``euler:m=…:w=…:l=…:h=…:omega=…[:omegad=…][:term=total|inertial|gyro|L]`` — Euler's equation
  n_C = ᶜI·ω̇ + ω × ᶜI·ω for the lecture's cuboid about its centre (``L`` = ᶜI·ω, kg·m²/s)
* ``moving:phi=…:omega=…:omegad=…:q=…:v=…:a=…:a0=…[:term=total|relative|coriolis|euler|centripetal|origin]``
  — the lecture's acceleration in a frame B turning about z_A (:func:`.kinematics.moving_frame_terms`)
* ``geom:<robot>:q=…:link=i:what=u_next|u_c|u_c_in_prev|rotated`` — for link i: ⁱ⁻¹u_i (in {i-1}),
  ⁱu_Ci (in {i}), ⁱ⁻¹u_Ci = ⁱ⁻¹u_i + ⁱ⁻¹_iR·ⁱu_Ci (in {i-1}) and ⁱ_{i-1}R·ⁱ⁻¹u_Ci (in {i}, the lecture's
  warning)
* ``ops:ne_mul|ne_add|lagrange_mul|lagrange_add|ratio_mul|ratio_add:n=…`` — the lecture's operation counts
* ``param:<robot>:what=a|d|alpha|mass|g:link=k`` — a model parameter
* ``lab:<robot>:q=…[:mode=ne:step=…]`` — a URL into the lab (for link targets)
* ``v:<name>`` — an exercise's own (randomised) value

Common options: ``digits=4``, ``unit=`` (display unit, converted), ``nounit=1``, ``comp=x|y|z``,
``abs=1``, ``neg=1``, ``row=1`` (a vector as an inline tuple instead of a column, in math).
"""

from __future__ import annotations

import html
import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from functools import lru_cache
from urllib.parse import urlencode

import numpy as np

from . import fmt
from .units import FAMILIES, factor, family_of, parse_number

PARTS = ("tau", "inertial", "coriolis", "gravity", "friction", "tool")
_COMP = {"x": 0, "y": 1, "z": 2}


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


# --- robots and states ---------------------------------------------------------------------------------


def _robot(spec: Spec):
    from app.dynamics.library import builtin_robot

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


def _joint_index(spec: Spec, robot, key: str = "joint") -> int | None:
    if key not in spec.opts:
        return None
    k = int(spec.number(key))
    if not 1 <= k <= robot.dof:
        raise PlaceholderError(f"{{{{{spec.source}}}}}: {key}={k} but {robot.id} has joints 1 … {robot.dof}")
    return k - 1


def parse_step(step: str, dof: int, source: str = "") -> tuple[str, str, int]:
    """``forward.vd.1`` → ("forward", "vd", 1), checked against the robot's number of joints."""
    from app.dynamics.newton_euler import BACKWARD_QUANTITIES, FORWARD_QUANTITIES

    try:
        pas, qty, idx = step.split(".")
        index = int(idx)
    except ValueError:
        raise PlaceholderError(f"{source}: step '{step}' must look like forward.vd.1") from None
    if pas == "forward" and qty in FORWARD_QUANTITIES and 1 <= index <= dof:
        return pas, qty, index
    if pas == "backward" and qty in BACKWARD_QUANTITIES and 0 <= index <= dof - 1:
        return pas, qty, index
    raise PlaceholderError(f"{source}: no step '{step}' for a robot with {dof} joints")


def ne_quantity(trace, robot, step: str) -> tuple[np.ndarray | float, str]:
    """The value and SI unit of one stepper step in a :class:`~app.dynamics.newton_euler.Trace`."""
    from app.dynamics.newton_euler import FORWARD_QUANTITIES, UNITS

    pas, qty, index = parse_step(step, robot.dof)
    if pas == "forward":
        return trace.forward[index - 1, FORWARD_QUANTITIES.index(qty)].copy(), UNITS[qty]
    if qty == "tau":
        return float(trace.tau[index]), joint_unit(robot, index, "N·m", "N")
    k = 0 if qty == "f" else 1
    return trace.backward[index, k].copy(), UNITS[qty]


@lru_cache(maxsize=256)
def _ne_trace(robot_id: str, key: tuple):
    from app.dynamics.library import builtin_robot
    from app.dynamics.newton_euler import newton_euler

    robot = builtin_robot(robot_id)
    q, qd, qdd, g, fN, nN = (None if x is None else np.array(x) for x in key)
    return newton_euler(robot, q, qd, qdd, gravity=g, f_N=fN, n_N=nN)


def _tkey(st: dict) -> tuple:
    return tuple(
        None if st[k] is None else tuple(np.asarray(st[k]).tolist())
        for k in ("q", "qd", "qdd", "gravity", "f_N", "n_N")
    )


# --- the kinds --------------------------------------------------------------------------------------------


def _tau(spec: Spec) -> Quantity:
    robot = _robot(spec)
    st = state(spec, robot)
    part = spec.get("part", "total")
    part = "tau" if part == "total" else part
    if part not in PARTS:
        raise PlaceholderError(f"{{{{{spec.source}}}}}: part must be one of total, {', '.join(PARTS[1:])}")
    vals = getattr(decompose_state(robot, st), part)
    j = _joint_index(spec, robot)
    if j is None:
        units = {joint_unit(robot, k, "N·m", "N") for k in range(robot.dof)}
        return Quantity(vals.copy(), units.pop() if len(units) == 1 else "")
    return Quantity(float(vals[j]), joint_unit(robot, j, "N·m", "N"))


def _mass_matrix(spec: Spec) -> Quantity:
    from app.dynamics.decomposition import mass_matrix

    robot = _robot(spec)
    st = state(spec, robot)
    M = mass_matrix(robot, st["q"])
    r, c = _joint_index(spec, robot, "row"), _joint_index(spec, robot, "col")
    if r is None and c is None:
        units = {joint_unit(robot, k, "kg·m²", "kg") for k in range(robot.dof)}
        return Quantity(M.copy(), units.pop() if len(units) == 1 else "")
    if r is None or c is None:
        raise PlaceholderError(f"{{{{{spec.source}}}}}: give both row= and col=")
    prismatic = robot.joints[r].type == "prismatic", robot.joints[c].type == "prismatic"
    unit = {(False, False): "kg·m²", (True, True): "kg"}.get(prismatic, "")
    return Quantity(float(M[r, c]), unit)


def _ekin(spec: Spec) -> Quantity:
    from app.dynamics.decomposition import mass_matrix

    robot = _robot(spec)
    st = state(spec, robot)
    return Quantity(0.5 * float(st["qd"] @ mass_matrix(robot, st["q"]) @ st["qd"]), "J")


def _epot(spec: Spec) -> Quantity:
    from app.dynamics.chain import frame_poses

    robot = _robot(spec)
    st = state(spec, robot)
    T = frame_poses(robot, st["q"])
    e = sum(
        -lk.mass * float(robot.gravity @ (T[i][:3, :3] @ lk.u_c + T[i][:3, 3]))
        for i, lk in enumerate(robot.links, start=1)
    )
    return Quantity(float(e), "J")


def _ne(spec: Spec) -> Quantity:
    robot = _robot(spec)
    st = state(spec, robot)
    trace = _ne_trace(robot.id, _tkey(st))
    try:
        value, unit = ne_quantity(trace, robot, spec.need("step"))
    except PlaceholderError as exc:
        raise PlaceholderError(f"{{{{{spec.source}}}}}: {exc}") from None
    return Quantity(value, unit)


def _ne_tex(spec: Spec) -> Quantity:
    from app.explain.ne_steps import explain

    robot = _robot(spec)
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
    """:mod:`app.dynamics.lagrange` if it is there (a colleague's module), else None."""
    try:
        from app.dynamics import lagrange
    except ImportError:
        return None
    return lagrange


def _lagrange(spec: Spec) -> Quantity:
    lag = lagrange_module()
    if lag is None:
        raise PlaceholderError(f"{{{{{spec.source}}}}}: app.dynamics.lagrange is not available yet")
    robot = _robot(spec)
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
    j = _joint_index(spec, robot)
    if j is not None and np.ndim(value) == 1:
        return Quantity(float(value[j]), unit)
    return Quantity(np.asarray(value, dtype=float).copy() if np.ndim(value) else float(value), unit)


def _lagrange_tex(spec: Spec) -> Quantity:
    lag = lagrange_module()
    if lag is None:
        raise PlaceholderError(f"{{{{{spec.source}}}}}: app.dynamics.lagrange is not available yet")
    robot = _robot(spec)
    model = lag.derive(robot, symbolic=spec.get("symbolic") == "1")
    what = spec.get("what", "M")
    from app.explain.lagrange_tex import latex  # (this file imports its dynamics lazily)

    tex = latex(model)
    if what not in tex:
        raise PlaceholderError(f"{{{{{spec.source}}}}}: what= must be one of {', '.join(sorted(tex))}")
    return Quantity(tex[what], kind="tex")


def _cuboid_args(spec: Spec) -> tuple[float, float, float, float]:
    return spec.number("m"), spec.number("w"), spec.number("l"), spec.number("h")


def _cuboid_tensor(spec: Spec) -> np.ndarray:
    from app.dynamics import inertia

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
        if len(e) != 2 or any(c not in _COMP for c in e):
            raise PlaceholderError(f"{{{{{spec.source}}}}}: entry= must be two of x, y, z")
        return Quantity(float(I[_COMP[e[0]], _COMP[e[1]]]), "kg·m²")
    if "product" in spec.opts:
        e = spec.opts["product"]
        if len(e) != 2 or e[0] == e[1] or any(c not in _COMP for c in e):
            raise PlaceholderError(f"{{{{{spec.source}}}}}: product= must be xy, xz or yz")
        return Quantity(-float(I[_COMP[e[0]], _COMP[e[1]]]), "kg·m²")
    return Quantity(I, "kg·m²")


def _principal(spec: Spec) -> Quantity:
    from app.dynamics.inertia import principal_axes

    moments, _ = principal_axes(_cuboid_tensor(spec))
    if "k" in spec.opts:
        k = int(spec.number("k"))
        if k not in (1, 2, 3):
            raise PlaceholderError(f"{{{{{spec.source}}}}}: k must be 1, 2 or 3")
        return Quantity(float(moments[k - 1]), "kg·m²")
    return Quantity(moments, "kg·m²")


def _euler(spec: Spec) -> Quantity:
    from app.dynamics.inertia import cuboid_inertia_center

    from .kinematics import euler_moment

    I = cuboid_inertia_center(*_cuboid_args(spec))
    w = spec.vector("omega", 3)
    wd = spec.vector("omegad", 3, default=np.zeros(3))
    term = spec.get("term", "total")
    table = {"total": euler_moment(I, w, wd), "inertial": I @ wd, "gyro": np.cross(w, I @ w), "L": I @ w}
    if term not in table:
        raise PlaceholderError(f"{{{{{spec.source}}}}}: term= must be one of {', '.join(table)}")
    return Quantity(table[term], "" if term == "L" else "N·m")


def _moving(spec: Spec) -> Quantity:
    from .kinematics import moving_frame_terms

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
    from .widgets import geometry

    robot = _robot(spec)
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
    from .kinematics import lecture_operation_counts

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
    robot = _robot(spec)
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


LAB_KEYS = ("q", "qd", "qdd", "g", "fr", "fN", "nN", "parts", "units", "mode", "step")


def lab_url(
    robot,
    st: dict | None = None,
    *,
    lang: str | None = None,
    embed: bool = False,
    extra: Mapping[str, str] | None = None,
) -> str:
    """``/lab/{robot}?q=…&qd=…&qdd=…[&mode=ne&step=…][&embed=1]`` (LAB_PROTOCOL.md deep links)."""
    params: dict[str, str] = {}
    if st is not None:
        for key, name in (("q", "q"), ("qd", "qd"), ("qdd", "qdd")):
            params[name] = ",".join(_short(x) for x in np.asarray(st[key], dtype=float))
        if st.get("gravity") is not None and not np.any(st["gravity"]):
            params["g"] = "0"
        if st.get("friction") is not None and not np.any(st["friction"]):
            params["fr"] = "0"
        for key, name in (("f_N", "fN"), ("n_N", "nN")):
            if st.get(key) is not None:
                params[name] = ",".join(_short(x) for x in st[key])
    for k, v in (extra or {}).items():
        params[k] = v
    if lang:
        params["lang"] = lang
    if embed:
        params["embed"] = "1"
    return f"/lab/{robot.id}?" + urlencode(params, safe=",")


def _short(x: float) -> str:
    s = f"{float(x):.6g}"
    return "0" if s in ("-0", "0") else s


def _lab(spec: Spec, lang: str) -> Quantity:
    robot = _robot(spec)
    st = state(spec, robot)
    extra = {k: spec.opts[k] for k in ("parts", "units", "mode", "step") if k in spec.opts}
    if "step" in extra:
        parse_step(extra["step"], robot.dof, f"{{{{{spec.source}}}}}")
    return Quantity(lab_url(robot, st, lang=lang, extra=extra), kind="url")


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


# --- formatting -------------------------------------------------------------------------------------------


def _select(spec: Spec, q: Quantity) -> Quantity:
    value = q.value
    if "comp" in spec.opts and isinstance(value, np.ndarray):
        c = spec.opts["comp"]
        idx = _COMP.get(c)
        if idx is None:
            try:
                idx = int(c) - 1
            except ValueError:
                raise PlaceholderError(f"{{{{{spec.source}}}}}: comp= must be x, y, z or 1 … n") from None
        if not 0 <= idx < value.shape[0]:
            raise PlaceholderError(f"{{{{{spec.source}}}}}: comp={c} is out of range")
        value = float(value[idx]) if value.ndim == 1 else value[idx].copy()
    if spec.get("abs") == "1":
        value = np.abs(value) if isinstance(value, np.ndarray) else abs(value)
    if spec.get("neg") == "1":
        value = -value
    unit = q.unit
    if "unit" in spec.opts:
        target = spec.opts["unit"]
        try:
            fam_target = family_of(target)
        except KeyError:
            raise PlaceholderError(f"{{{{{spec.source}}}}}: unknown unit '{target}'") from None
        if not q.unit or family_of(q.unit) != fam_target:
            raise PlaceholderError(
                f"{{{{{spec.source}}}}}: cannot show {q.unit or 'a pure number'} in {target}"
            )
        value = value / factor(target) if isinstance(value, np.ndarray) else float(value) / factor(target)
        unit = target
    digits = int(spec.get("digits", q.digits))
    return Quantity(value, unit, q.kind, digits)


def evaluate(source: str, *, lang: str = "en", variables: Mapping[str, Quantity] | None = None) -> Quantity:
    """The quantity a placeholder stands for (after comp/abs/unit selection)."""
    spec = parse(source)
    if spec.kind == "v":
        if not spec.args or variables is None or spec.args[0] not in variables:
            raise PlaceholderError(
                f"{{{{{source}}}}}: no exercise value '{spec.args[0] if spec.args else ''}'"
            )
        return _select(spec, variables[spec.args[0]])
    if spec.kind == "lab":
        return _lab(spec, lang)
    fn = KINDS.get(spec.kind)
    if fn is None:
        raise PlaceholderError(
            f"{{{{{source}}}}}: unknown kind '{spec.kind}' (known: {', '.join(sorted([*KINDS, 'lab', 'v']))})"
        )
    try:
        return _select(spec, fn(spec))
    except PlaceholderError:
        raise
    except (ValueError, KeyError, IndexError) as exc:
        raise PlaceholderError(f"{{{{{source}}}}}: {exc}") from None


def render(
    source: str, mode: str, *, lang: str = "en", variables: Mapping[str, Quantity] | None = None
) -> str:
    """A placeholder as HTML (``mode="text"``), LaTeX (``"math"``) or a URL (``"url"``)."""
    spec = parse(source)
    q = evaluate(source, lang=lang, variables=variables)
    show_unit = spec.get("nounit") != "1"
    if q.kind == "url":
        if mode != "url":
            return f'<a href="{html.escape(str(q.value))}">{html.escape(str(q.value))}</a>'
        return str(q.value)
    if q.kind == "tex":
        if mode != "math":
            raise PlaceholderError(f"{{{{{source}}}}}: LaTeX output belongs inside $…$ or $$…$$")
        return str(q.value)
    if mode == "url":
        raise PlaceholderError(f"{{{{{source}}}}}: a number is not a link target")
    if q.kind == "int":
        text = fmt.int_text(int(q.value))
        if mode == "math":
            return str(int(q.value))
        return f'<span class="num" data-value="{int(q.value)}">{text}</span>'
    if mode == "math":
        unit = q.unit if (show_unit and "unit" in spec.opts) else ""
        return fmt.value_tex(q.value, lang, q.digits, unit, row=spec.get("row") == "1")
    unit = q.unit if show_unit else ""
    text = fmt.value_text(q.value, lang, q.digits, unit)
    data = html.escape(
        repr(float(q.value)) if np.ndim(q.value) == 0 else ",".join(repr(float(x)) for x in np.ravel(q.value))
    )
    return (
        f'<span class="num" data-value="{data}" data-unit="{html.escape(q.unit)}">{html.escape(text)}</span>'
    )


def known_units() -> set[str]:
    return {u for units in FAMILIES.values() for u in units}


def is_close(a: float, b: float) -> bool:
    return math.isclose(a, b, rel_tol=1e-9, abs_tol=1e-12)


def decompose_state(robot, st: Mapping):
    """The torque decomposition at a lesson state (the mapping parse_state-like code produces)."""
    from app.dynamics.decomposition import decompose

    return decompose(robot, st["q"], st["qd"], st["qdd"], gravity=st["gravity"],
                     friction=st["friction"], f_N=st["f_N"], n_N=st["n_N"])
