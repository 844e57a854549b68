"""The dynamics from Python: load a robot, compute τ and its parts, M, C, g, q̈, the Newton–Euler trace.

A thin layer over :mod:`app.dynamics` (no web imports): the numbers are the ones the app's HTTP API
returns (``/dynamics``, ``/rnea``, ``/forward-dynamics`` call the same core functions with the same
arguments). SI units throughout: q in rad (revolute) or m (prismatic), q̇, q̈ per second; τ in N·m or N;
``gravity`` in the robot's root frame (m/s², None = the robot's own); ``friction`` the diagonal of R
(None = the robot's own); the tool load ``f_N`` (N), ``n_N`` (N·m) in frame {n}. The names are the
lecture's notation table (:mod:`app.notation`): torque parts ``inertial`` M(q)q̈, ``coriolis`` n(q,q̇),
``gravity`` g(q), ``friction`` Rq̇, ``tool``; trace quantities ``omega`` ⁱω_i, ``omegad`` ⁱω̇_i, ``vd``,
``vd_c``, ``f_c``, ``n_c``, ``f``, ``n``, ``tau``.

>>> arm = load_robot("lecture-2link")
>>> d = dynamics(arm, [0.3, 0.2], [0.0, 0.0], [0.0, 0.0])
>>> d.tau.round(4).tolist(), d.gravity.round(4).tolist()  # N·m
([18.3623, 4.3045], [18.3623, 4.3045])
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from app.dynamics import decomposition as _dec
from app.dynamics import newton_euler as _ne
from app.dynamics import simulate as _sim
from app.dynamics.chain import Robot
from app.dynamics.control import TorqueSource, torque_source
from app.dynamics.dh import robot_from_dh
from app.dynamics.library import builtin_robot, robot_ids
from app.dynamics.urdf import example_robot_data_share, robot_from_urdf
from app.dynamics.validate import StateError, check_vector
from app.explain import export
from app.notation import BACKWARD, FORWARD

__all__ = [
    "NewtonEuler",
    "Robot",
    "State",
    "coriolis_matrix",
    "dynamics",
    "forward_dynamics",
    "gravity_torque",
    "load_dh",
    "load_robot",
    "load_urdf",
    "mass_matrix",
    "newton_euler",
    "robots",
    "simulate",
]


# ------------------------------------------------------------------------------------------- robots


def robots() -> list[str]:
    """The ids of the built-in robots.

    >>> robots()[:3]
    ['lecture-2link', 'pendulum', 'planar-3r']
    """
    return robot_ids()


def load_robot(robot_id: str) -> Robot:
    """A built-in robot by id (see :func:`robots`); KeyError names the ids for an unknown one.

    >>> arm = load_robot("puma560")
    >>> arm.dof, arm.source, [j.type for j in load_robot("stanford-arm").joints][2]
    (6, 'dh', 'prismatic')
    """
    try:
        return builtin_robot(robot_id)
    except KeyError:
        raise KeyError(f"no built-in robot '{robot_id}'; choose one of {', '.join(robot_ids())}") from None


def load_urdf(path=None, *, xml: str | None = None, robot_id: str = "urdf-robot", **options) -> Robot:
    """A robot from a URDF file ``path`` (its meshes resolved next to it and in example-robot-data) or
    URDF text ``xml``; ``options`` as :func:`app.dynamics.urdf.robot_from_urdf` (``tip``,
    ``lock_joints``, ``name``, ``poses``). The chain root → tip becomes joints 1 … n.

    >>> share = example_robot_data_share() / "example-robot-data/robots"
    >>> ur5 = load_urdf(share / "ur_description/urdf/ur5_robot.urdf")
    >>> ur5.dof, ur5.source, ur5.visual_model is not None
    (6, 'urdf', True)
    """
    dirs = [str(example_robot_data_share())]
    if path is not None:
        dirs.append(str(Path(path).resolve().parent))
    options.setdefault("package_dirs", dirs)
    return robot_from_urdf(robot_id, xml=xml, path=path, **options)


def load_dh(table: Mapping, robot_id: str | None = None) -> Robot:
    """A robot from a DH table (the lecture's standard DH: a (m), α (rad), d (m), θ (rad) per link, with
    ``joint`` "revolute"/"prismatic", ``mass`` (kg), ``com`` ⁱu_Ci (m, in {i}), ``inertia`` ᶜI (kg·m²)).

    >>> rod = {"links": [{"joint": "revolute", "a": 0.5, "alpha": 0.0, "d": 0.0, "theta": 0.0,
    ...                   "mass": 2.0, "com": [-0.25, 0.0, 0.0]}], "gravity": [0.0, -9.81, 0.0]}
    >>> pendulum = load_dh(rod, "my-pendulum")
    >>> pendulum.dof, float(gravity_torque(pendulum, [0.0])[0])  # N·m: m·g·a/2
    (1, 4.905)
    """
    return robot_from_dh(table, robot_id=robot_id)


# -------------------------------------------------------------------------------------------- state


@dataclass(frozen=True)
class State:
    """A joint state: ``q``, ``qd``, ``qdd`` (n each) and the options of every computation (see the
    module docstring). :meth:`of` fills what is not given (zeros; q: the robot's first named pose).

    >>> State.of(load_robot("lecture-2link"), q=[0.3, 0.2]).qd.tolist()
    [0.0, 0.0]
    """

    q: np.ndarray
    qd: np.ndarray
    qdd: np.ndarray
    gravity: np.ndarray | None = None
    friction: np.ndarray | None = None
    f_N: np.ndarray | None = None
    n_N: np.ndarray | None = None

    @classmethod
    def of(cls, robot: Robot, q=None, qd=None, qdd=None, **options) -> State:
        n = robot.dof
        if q is None:
            q = next(iter(robot.poses.values()), np.zeros(n))
        vec = lambda name, v, k: None if v is None else check_vector(name, v, k)  # noqa: E731
        return cls(
            check_vector("q", q, n),
            check_vector("qd", np.zeros(n) if qd is None else qd, n),
            check_vector("qdd", np.zeros(n) if qdd is None else qdd, n),
            vec("gravity", options.get("gravity"), 3),
            vec("friction", options.get("friction"), n),
            vec("f_N", options.get("f_N"), 3),
            vec("n_N", options.get("n_N"), 3),
        )


def as_state(robot: Robot, state=None, **given) -> State:
    """``state`` (a :class:`State`, a mapping with q, qd, qdd, … keys, or None) updated by ``given``."""
    if isinstance(state, State):
        base = {k: getattr(state, k) for k in ("q", "qd", "qdd", "gravity", "friction", "f_N", "n_N")}
    elif state is None:
        base = {}
    elif isinstance(state, Mapping):
        base = dict(state)
    else:
        raise StateError("state must be a State, a mapping with q, qd, qdd … or None")
    base.update({k: v for k, v in given.items() if v is not None})
    unknown = set(base) - {"q", "qd", "qdd", "gravity", "friction", "f_N", "n_N"}
    if unknown:
        raise StateError(f"unknown state field(s) {sorted(unknown)}")
    return State.of(robot, **base)


# ------------------------------------------------------------------------------------ the dynamics


def dynamics(robot: Robot, q, qd=None, qdd=None, **options) -> _dec.Decomposition:
    """τ and its parts (eq. 8.1) and M(q) by pinocchio: ``.tau``, ``.inertial``, ``.coriolis``,
    ``.gravity``, ``.friction``, ``.tool`` (n each, N·m or N) and ``.mass_matrix`` (n×n) — the numbers
    of the app's ``POST /api/robots/{id}/dynamics``. ``q`` may also be a :class:`State`.

    >>> d = dynamics(load_robot("lecture-2link"), [0.3, 0.2], [1.0, -0.5], [0.5, 0.2])
    >>> bool(np.allclose(d.tau, d.inertial + d.coriolis + d.gravity + d.friction + d.tool))
    True
    >>> d.mass_matrix.shape, bool(np.allclose(d.inertial, d.mass_matrix @ [0.5, 0.2]))
    ((2, 2), True)
    """
    s = as_state(robot, q) if isinstance(q, State) else as_state(robot, None, q=q, qd=qd, qdd=qdd, **options)
    return _dec.decompose(
        robot, s.q, s.qd, s.qdd, gravity=s.gravity, friction=s.friction, f_N=s.f_N, n_N=s.n_N
    )


def mass_matrix(robot: Robot, q) -> np.ndarray:
    """M(q) (n×n; kg·m², kg·m, kg), symmetric and positive definite.

    >>> mass_matrix(load_robot("lecture-2link"), [0.0, 0.0]).round(4).tolist()  # point masses at a/2
    [[2.5, 0.75], [0.75, 0.25]]
    """
    return _dec.mass_matrix(robot, check_vector("q", q, robot.dof))


def coriolis_matrix(robot: Robot, q, qd) -> np.ndarray:
    """C(q, q̇) with n(q, q̇) = C(q, q̇)·q̇ (pinocchio's Coriolis matrix, n×n).

    >>> arm = load_robot("lecture-2link")
    >>> C = coriolis_matrix(arm, [0.3, 0.2], [1.0, -0.5])
    >>> bool(np.allclose(C @ [1.0, -0.5], dynamics(arm, [0.3, 0.2], [1.0, -0.5], [0, 0]).coriolis))
    True
    """
    n = robot.dof
    return _dec.coriolis_matrix(robot, check_vector("q", q, n), check_vector("qd", qd, n))


def gravity_torque(robot: Robot, q, gravity=None) -> np.ndarray:
    """g(q): the torques (N·m or N) that hold the robot still against ``gravity`` (m/s², root frame).

    >>> gravity_torque(load_robot("lecture-2link"), [0.0, 0.0]).round(4).tolist()  # (1.5 + 0.5)·9.81·…
    [19.62, 4.905]
    """
    n = robot.dof
    g = None if gravity is None else check_vector("gravity", gravity, 3)
    return _dec.decompose(robot, check_vector("q", q, n), np.zeros(n), np.zeros(n), gravity=g).gravity


def forward_dynamics(robot: Robot, q, qd, tau, *, gravity=None, friction=None) -> np.ndarray:
    """q̈ = M⁻¹(τ − Rq̇ − n − g) by pinocchio's ABA (the app's ``/forward-dynamics``).

    >>> arm = load_robot("lecture-2link")
    >>> qdd = forward_dynamics(arm, [0.3, 0.2], [0.0, 0.0], gravity_torque(arm, [0.3, 0.2]))
    >>> (qdd.round(12) + 0.0).tolist()  # rad/s²: g(q) holds the arm still
    [0.0, 0.0]
    """
    n = robot.dof
    g = None if gravity is None else check_vector("gravity", gravity, 3)
    R = None if friction is None else check_vector("friction", friction, n)
    return _sim.forward_dynamics(
        robot, check_vector("q", q, n), check_vector("qd", qd, n), check_vector("tau", tau, n), g, R
    )


# ------------------------------------------------------------------------------- the Newton–Euler


class NewtonEuler:
    """The lecture's Newton–Euler run with its trace (the app's ``POST /api/robots/{id}/rnea``).

    * ``tau`` (n,): τ_1 … τ_n (N·m or N; no friction, as the recursion has none);
    * ``arrays``: {key: array} with the notation's keys: forward quantities (``omega``, ``omegad``,
      ``vd``, ``vd_c``, ``f_c``, ``n_c``) of links 1 … n as (n, 3) in frame {i}, row i-1; ``f``, ``n``
      (n+1, 3) for i = 0 … n in {i} (row n: the tool load); ``tau``; and the geometry ``R_i_ip1``
      (n, 3, 3) ⁱ_{i+1}R and ``u_next`` (n, 3) ⁱu_{i+1} (m);
    * ``steps``: the API's step records; :meth:`records` one row per quantity; :meth:`to_csv`.

    >>> ne = newton_euler(load_robot("lecture-2link"), [0.3, 0.2], [0.0, 0.0], [0.0, 0.0])
    >>> ne["vd"][0].round(4).tolist()  # ¹v̇₁ in {1}, m/s²: gravity as base acceleration
    [2.8991, 9.3719, 0.0]
    >>> ne.records()[0]["quantity"], len(ne.records()), ne.to_csv().splitlines()[0]
    ('omega', 18, 'pass,index,quantity,frame,unit,x,y,z')
    """

    def __init__(self, robot: Robot, trace: _ne.Trace):
        self.robot, self.trace = robot, trace
        arrays = {k: trace.forward[:, j] for j, k in enumerate(FORWARD)}
        f_key, n_key, tau_key = BACKWARD
        arrays[f_key], arrays[n_key], arrays[tau_key] = trace.backward[:, 0], trace.backward[:, 1], trace.tau
        arrays["R_i_ip1"], arrays["u_next"] = trace.R_i_ip1, trace.u_next
        self.arrays: dict[str, np.ndarray] = arrays

    @property
    def tau(self) -> np.ndarray:
        return self.trace.tau

    @property
    def steps(self) -> list[dict]:
        return self.trace.steps

    def __getitem__(self, key: str) -> np.ndarray:
        try:
            return self.arrays[key]
        except KeyError:
            raise KeyError(f"no quantity '{key}'; the trace has {', '.join(self.arrays)}") from None

    def records(self) -> list[dict]:
        """One dict per step and quantity: pass, index, quantity, frame, unit, x, y, z (τ in x)."""
        return export.export_rows(self.steps)

    def to_csv(self, path=None) -> str:
        """The records as CSV text (the lab's export); written to ``path`` too when given."""
        text = export.to_csv(self.steps)
        if path is not None:
            Path(path).write_text(text, encoding="utf-8")
        return text

    def __repr__(self) -> str:
        return f"<NewtonEuler {self.robot.id}: tau = {np.array2string(self.tau, precision=4)}>"


def newton_euler(robot: Robot, q, qd=None, qdd=None, **options) -> NewtonEuler:
    """Run the lecture's recursion (both passes) and keep every vector; see :class:`NewtonEuler`.
    ``options``: ``gravity``, ``f_N``, ``n_N`` (friction is not part of the recursion).

    >>> arm = load_robot("puma560")
    >>> ne = newton_euler(arm, [0.1] * 6, [0.2] * 6, [0.3] * 6)
    >>> d = dynamics(arm, [0.1] * 6, [0.2] * 6, [0.3] * 6, friction=[0.0] * 6)  # pinocchio
    >>> float(abs(ne.tau - d.tau).max()) < 1e-10
    True
    """
    s = as_state(robot, q) if isinstance(q, State) else as_state(robot, None, q=q, qd=qd, qdd=qdd, **options)
    tr = _ne.newton_euler(robot, s.q, s.qd, s.qdd, gravity=s.gravity, f_N=s.f_N, n_N=s.n_N)
    return NewtonEuler(robot, tr)


# ------------------------------------------------------------------------------------ simulation


def simulate(
    robot: Robot,
    q0=None,
    qd0=None,
    duration: float = 1.0,
    *,
    dt: float = 1e-3,
    torque: str | TorqueSource = "zero",
    every: int = 1,
    method: str = "rk4",
    gravity: Sequence[float] | None = None,
    friction: Sequence[float] | None = None,
    **gains,
) -> _sim.Trajectory:
    """The direct problem: integrate q̈ = M⁻¹(τ − Rq̇ − n − g) for ``duration`` s from q0, q̇0 (default
    the first named pose, at rest) with a fixed ``dt`` (s). ``torque``: a :class:`TorqueSource` or a
    name ("zero", "gravity", "pd", "computed-torque", "constant"; ``gains`` pass kp, kd, q_ref, tau …).
    Returns a :class:`~app.dynamics.simulate.Trajectory` (``t``, ``q``, ``qd``, ``tau``, energies in J).

    >>> run = simulate(load_robot("pendulum"), [0.5], [0.0], 0.5, dt=1e-3, every=100)
    >>> run.t.round(3).tolist(), bool(abs(run.total[-1] - run.total[0]) < 1e-6)  # s; energy kept
    ([0.0, 0.1, 0.2, 0.3, 0.4, 0.5], True)
    """
    s = as_state(robot, None, q=q0, qd=qd0)
    src = torque_source(torque, robot.dof, **gains) if isinstance(torque, str) else torque
    return _sim.simulate(
        robot,
        s.q,
        s.qd,
        float(duration),
        dt=dt,
        method=method,
        torque=src,
        gravity=gravity,
        friction=friction,
        every=every,
    )
