"""Direct dynamics ("Direktes dynamisches Problem"): the equation of motion (8.1) solved for θ̈ and
integrated in time.

    τ = M(θ)·θ̈ + n(θ, θ̇) + g(θ) + R·θ̇          (8.1)
    θ̈ = M(θ)⁻¹ · (τ − n(θ, θ̇) − g(θ) − R·θ̇)

Two implementations that must agree:

* :func:`forward_dynamics` — pinocchio's articulated-body algorithm ``aba`` with the friction term
  subtracted from τ first: ``aba(q, q̇, τ − Rq̇)``. (Checked for pinocchio 4.1: ``aba`` and ``crba``
  include ``model.armature`` on M's diagonal, and ``aba`` ignores ``model.damping``, so Rq̇ is ours
  to subtract; it is not subtracted twice.)
* :func:`forward_dynamics_teaching` — the lecture's way: M, n, g from the Newton–Euler recursion
  (:func:`.decomposition.decompose_teaching`) and one linear solve.

:class:`Simulation` keeps one robot's state (t, θ, θ̇) so a lab session can step it live, with a
fixed step ``dt`` (s, within :data:`.limits.DT_MIN` … :data:`.limits.DT_MAX`) and either the
semi-implicit (symplectic) Euler method or classical RK4, and
a torque source (:mod:`.control`: zero, constant, gravity compensation, PD + gravity compensation,
computed torque). It books the energies: kinetic
½θ̇ᵀM(θ)θ̇, potential −Σ m_i gᵀ c_i (pinocchio's ``computePotentialEnergy``; the teaching twin sums
over the lecture frames), the energy lost to friction ∫θ̇ᵀRθ̇ dt and the work done by the drives
∫τᵀθ̇ dt, so that e_kin + e_pot + lost − work stays constant. :meth:`Simulation.update` changes dt,
method, torque source, gravity or friction of a run in place: the clock and the booked energies go on.

Units: θ in rad (revolute) or m (prismatic), θ̇ in rad/s or m/s, τ in N·m or N, energies in J,
time in s; gravity is the gravitational acceleration in the root frame (m/s²), friction the
diagonal of R (N·m·s/rad or N·s/m). Joint limits: ``limits`` (:mod:`.joint_stops`) "off" (default:
a free prismatic joint falls), "stop" (end stops; the energy a stop takes, motion and overshoot, is
booked in friction_loss) or "wrap" (full-turn revolute angles wrapped, other joints stop).
"""

from __future__ import annotations

import threading
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Literal

import numpy as np
import pinocchio as pin

from . import limits
from .chain import Robot, frame_poses
from .control import TorqueSource, ZeroTorque
from .decomposition import Workspace, decompose_teaching, mass_matrix, workspace
from .joint_stops import check_mode, enforce
from .validate import SimulationError, StateError, check_vector

Method = Literal["rk4", "semi-implicit-euler"]
Dynamics = Literal["pinocchio", "teaching"]
METHODS: tuple[str, ...] = ("rk4", "semi-implicit-euler")


#: :meth:`Simulation.update`: leave this setting as it is
KEEP = object()


def _check_dt(value) -> float:
    """The fixed step in s, within [limits.DT_MIN, limits.DT_MAX] (the one set of limits)."""
    try:
        return limits.check_range("dt", value, limits.DT_MIN, limits.DT_MAX, "s")
    except StateError as exc:
        raise SimulationError(str(exc)) from None


def _check_method(value) -> str:
    if value not in METHODS:
        raise SimulationError(f"method must be one of {METHODS}, got {value!r}")
    return value


def _friction(robot: Robot, friction) -> np.ndarray:
    return robot.friction if friction is None else np.asarray(friction, dtype=float)


def forward_dynamics(
    robot: Robot,
    q: np.ndarray,
    qd: np.ndarray,
    tau: np.ndarray,
    gravity: np.ndarray | None = None,
    friction: np.ndarray | None = None,
    *,
    work: Workspace | None = None,
) -> np.ndarray:
    """θ̈ (rad/s² or m/s²) from θ, θ̇, τ by pinocchio's ABA: θ̈ = M⁻¹(τ − Rθ̇ − n − g), eq. (8.1).

    ``gravity`` in the root frame (m/s², default the robot's own), ``friction`` the diagonal of R
    (default the robot's own); armature (if any) is part of M. ``work``: a pinocchio workspace to reuse.
    """
    work = work or workspace(robot)
    work.set_gravity(gravity)
    q = np.asarray(q, dtype=float)
    qd = np.asarray(qd, dtype=float)
    u = np.asarray(tau, dtype=float) - _friction(robot, friction) * qd
    return pin.aba(work.model, work.data, q, qd, u).copy()


def forward_dynamics_teaching(
    robot: Robot,
    q: np.ndarray,
    qd: np.ndarray,
    tau: np.ndarray,
    gravity: np.ndarray | None = None,
    friction: np.ndarray | None = None,
) -> np.ndarray:
    """θ̈ = M(θ)⁻¹ · (τ − n(θ, θ̇) − g(θ) − Rθ̇) with M, n, g from the lecture's Newton–Euler recursion."""
    n = robot.dof
    d = decompose_teaching(robot, q, qd, np.zeros(n), gravity=gravity, friction=friction)
    rhs = np.asarray(tau, dtype=float) - d.coriolis - d.gravity - d.friction
    return np.linalg.solve(d.mass_matrix, rhs)


def potential_energy_teaching(robot: Robot, q: np.ndarray, gravity: np.ndarray | None = None) -> float:
    """e_pot = Σ_i −m_i gᵀ c_i (J), c_i the centre of mass of link i in the root frame (lecture:
    e_pot,i = −m_i ⁰gᵀ ⁰u_Ci, with e_pot,ref = 0)."""
    g = robot.gravity if gravity is None else np.asarray(gravity, dtype=float)
    poses = frame_poses(robot, np.asarray(q, dtype=float))
    e = 0.0
    for i, link in enumerate(robot.links, start=1):
        c = poses[i][:3, :3] @ link.u_c + poses[i][:3, 3]
        e -= link.mass * float(g @ c)
    return e


# ---------------------------------------------------------------------------------------------
# the plant: one robot with its gravity, friction and a private pinocchio workspace


class Plant:
    """A robot as the simulation and its controllers see it: θ̈ = f(θ, θ̇, τ) and the model terms
    M(θ), g(θ), n(θ, θ̇) + g(θ), Rθ̇ (SI units, see the module docstring). Owns its ``pin.Data``."""

    def __init__(self, robot: Robot, *, gravity=None, friction=None, dynamics: Dynamics = "pinocchio"):
        if dynamics not in ("pinocchio", "teaching"):
            raise SimulationError(f"dynamics must be 'pinocchio' or 'teaching', got {dynamics!r}")
        self.robot = robot
        self.dynamics = dynamics
        self.gravity = robot.gravity.copy() if gravity is None else np.asarray(gravity, dtype=float)
        self.friction = _friction(robot, friction).copy()
        if self.gravity.shape != (3,) or not np.all(np.isfinite(self.gravity)):
            raise SimulationError(f"gravity must be 3 finite numbers (m/s²), got {gravity!r}")
        if self.friction.shape != (robot.dof,) or np.any(self.friction < 0):
            raise SimulationError(f"friction must be {robot.dof} numbers ≥ 0, got {friction!r}")
        self.work = Workspace(robot)
        self.work.set_gravity(self.gravity)

    @property
    def dof(self) -> int:
        return self.robot.dof

    def qdd(self, q: np.ndarray, qd: np.ndarray, tau: np.ndarray) -> np.ndarray:
        if self.dynamics == "teaching":
            return forward_dynamics_teaching(self.robot, q, qd, tau, self.gravity, self.friction)
        return forward_dynamics(self.robot, q, qd, tau, self.gravity, self.friction, work=self.work)

    def mass_matrix(self, q: np.ndarray) -> np.ndarray:
        return mass_matrix(self.robot, q, self.work)

    def gravity_torque(self, q: np.ndarray) -> np.ndarray:
        """g(θ) (N·m or N)."""
        return pin.computeGeneralizedGravity(self.work.model, self.work.data, q).copy()

    def bias(self, q: np.ndarray, qd: np.ndarray) -> np.ndarray:
        """n(θ, θ̇) + g(θ) (N·m or N)."""
        return pin.nonLinearEffects(self.work.model, self.work.data, q, qd).copy()

    def friction_torque(self, qd: np.ndarray) -> np.ndarray:
        return self.friction * qd

    def kinetic_energy(self, q: np.ndarray, qd: np.ndarray) -> float:
        """½ θ̇ᵀ M(θ) θ̇ (J), armature included."""
        return 0.5 * float(qd @ self.mass_matrix(q) @ qd)

    def potential_energy(self, q: np.ndarray) -> float:
        """−Σ m_i gᵀ c_i (J)."""
        if self.dynamics == "teaching":
            return potential_energy_teaching(self.robot, q, self.gravity)
        return float(pin.computePotentialEnergy(self.work.model, self.work.data, q))


# ---------------------------------------------------------------------------------------------
# the simulation


@dataclass(frozen=True)
class SimState:
    """The state at time ``t`` (s): θ, θ̇, and θ̈, τ at that state; ``friction_loss`` = ∫θ̇ᵀRθ̇ dt
    and ``work_in`` = ∫τᵀθ̇ dt since the last reset (J)."""

    t: float
    q: np.ndarray
    qd: np.ndarray
    qdd: np.ndarray
    tau: np.ndarray
    friction_loss: float
    work_in: float


@dataclass(frozen=True)
class Energies:
    """Energies in J: ``total`` = kinetic + potential; ``balance`` = total + friction_loss − work_in
    is constant along an exact solution."""

    kinetic: float
    potential: float
    total: float
    friction_loss: float
    work_in: float

    @property
    def balance(self) -> float:
        return self.total + self.friction_loss - self.work_in


@dataclass(frozen=True)
class Trajectory:
    """Samples of a run: ``t`` (k,), ``q``, ``qd``, ``tau`` (k, n), energies (k,) in J."""

    t: np.ndarray
    q: np.ndarray
    qd: np.ndarray
    tau: np.ndarray
    kinetic: np.ndarray
    potential: np.ndarray
    friction_loss: np.ndarray
    work_in: np.ndarray

    @property
    def total(self) -> np.ndarray:
        return self.kinetic + self.potential


class Simulation:
    """One robot's motion, stepped with a fixed ``dt`` (s) by ``method`` ("rk4" or
    "semi-implicit-euler") under a torque source (default :class:`ZeroTorque`).

    Thread-safe: a lock guards the state, so a lab session may step it from viser's callback
    threads. The pinocchio data belongs to this simulation alone.
    """

    def __init__(
        self,
        robot: Robot,
        q0: Sequence[float] | None = None,
        qd0: Sequence[float] | None = None,
        *,
        dt: float = 1e-3,
        method: Method = "rk4",
        torque: TorqueSource | None = None,
        gravity: Sequence[float] | None = None,
        friction: Sequence[float] | None = None,
        dynamics: Dynamics = "pinocchio",
        limits: str = "off",
    ):
        self.plant = Plant(robot, gravity=gravity, friction=friction, dynamics=dynamics)
        self._lock = threading.RLock()
        self._limits = check_mode(limits)
        self._revolute = np.array([j.type == "revolute" for j in robot.joints], dtype=bool)
        self.at_limit = np.zeros(robot.dof, dtype=bool)  # the joints resting on an end stop now
        self.dt = dt
        self.method = method
        self.torque = torque or ZeroTorque()
        self.reset(q0, qd0)

    # -- settings ---------------------------------------------------------------------------
    @property
    def robot(self) -> Robot:
        return self.plant.robot

    @property
    def dt(self) -> float:
        return self._dt

    @dt.setter
    def dt(self, value: float) -> None:
        v = _check_dt(value)
        with self._lock:
            self._dt = v

    @property
    def method(self) -> str:
        return self._method

    @method.setter
    def method(self, value: str) -> None:
        self._method = _check_method(value)

    @property
    def torque(self) -> TorqueSource:
        return self._torque

    @torque.setter
    def torque(self, source: TorqueSource) -> None:
        if not callable(source):
            raise SimulationError("a torque source must be callable as source(t, q, qd, plant)")
        with self._lock:
            self._torque = source

    def update(
        self,
        *,
        dt: float | None = None,
        method: str | None = None,
        torque: TorqueSource | None = None,
        gravity=KEEP,
        friction=KEEP,
        limits: str | None = None,
    ) -> SimState:
        """Change settings of this run in place: the clock t, θ, θ̇ and the booked energies
        (friction_loss, work_in) go on from where they are. ``gravity`` (root frame, m/s²) and
        ``friction`` (diagonal of R): new values, None = the robot's own, :data:`KEEP` = unchanged.
        Everything is checked before anything changes; returns the state with the new θ̈ and τ.

        The balance e_kin + e_pot + friction_loss − work_in stays constant across a change of dt,
        method, torque source or friction; a change of gravity changes e_pot (a new reference)."""
        new_dt = None if dt is None else _check_dt(dt)
        method = None if method is None else _check_method(method)
        if torque is not None and not callable(torque):
            raise SimulationError("a torque source must be callable as source(t, q, qd, plant)")
        limits = None if limits is None else check_mode(limits)
        with self._lock:
            self._limits = self._limits if limits is None else limits
            plant = self.plant
            if gravity is not KEEP or friction is not KEEP:
                plant = Plant(
                    self.robot,
                    gravity=plant.gravity if gravity is KEEP else gravity,
                    friction=plant.friction if friction is KEEP else friction,
                    dynamics=plant.dynamics,
                )
            self.plant = plant
            if new_dt is not None:
                self._dt = new_dt
            if method is not None:
                self._method = method
            if torque is not None:
                self._torque = torque
            self._refresh()
            return self._state

    # -- state --------------------------------------------------------------------------------
    def reset(self, q0: Sequence[float] | None = None, qd0: Sequence[float] | None = None) -> SimState:
        """Start again at t = 0 from θ0 (default: zero pose) and θ̇0 (default: rest)."""
        n = self.robot.dof
        try:
            q = np.zeros(n) if q0 is None else check_vector("q0", q0, n)
            qd = np.zeros(n) if qd0 is None else check_vector("qd0", qd0, n)
        except StateError as exc:
            raise SimulationError(str(exc)) from None
        with self._lock:
            self._t, self._q, self._qd = 0.0, q.copy(), qd.copy()
            self.at_limit = np.zeros(n, dtype=bool)
            self._loss = self._work = 0.0
            self._refresh()
            return self._state

    @property
    def state(self) -> SimState:
        with self._lock:
            return self._state

    def _refresh(self) -> None:
        tau = np.asarray(self._torque(self._t, self._q, self._qd, self.plant), dtype=float)
        qdd = self.plant.qdd(self._q, self._qd, tau)
        self._state = SimState(self._t, self._q.copy(), self._qd.copy(), qdd, tau, self._loss, self._work)

    def energies(self) -> Energies:
        with self._lock:
            ek = self.plant.kinetic_energy(self._q, self._qd)
            ep = self.plant.potential_energy(self._q)
            return Energies(ek, ep, ek + ep, self._loss, self._work)

    # -- stepping -----------------------------------------------------------------------------
    def _f(self, t: float, q: np.ndarray, qd: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        tau = np.asarray(self._torque(t, q, qd, self.plant), dtype=float)
        return self.plant.qdd(q, qd, tau), tau

    def _step_rk4(self, h: float) -> None:
        """Classical RK4 on y = (θ, θ̇, lost, work) with ẏ = (θ̇, θ̈, θ̇ᵀRθ̇, τᵀθ̇)."""
        t, q, qd = self._t, self._q, self._qd
        R = self.plant.friction

        def deriv(tt, qq, vv):
            a, tau = self._f(tt, qq, vv)
            return vv, a, float(vv @ (R * vv)), float(tau @ vv)

        k1 = deriv(t, q, qd)
        k2 = deriv(t + h / 2, q + h / 2 * k1[0], qd + h / 2 * k1[1])
        k3 = deriv(t + h / 2, q + h / 2 * k2[0], qd + h / 2 * k2[1])
        k4 = deriv(t + h, q + h * k3[0], qd + h * k3[1])
        w = h / 6.0
        q_new = q + w * (k1[0] + 2 * k2[0] + 2 * k3[0] + k4[0])
        qd_new = qd + w * (k1[1] + 2 * k2[1] + 2 * k3[1] + k4[1])
        self._commit(
            t + h,
            q_new,
            qd_new,
            self._loss + w * (k1[2] + 2 * k2[2] + 2 * k3[2] + k4[2]),
            self._work + w * (k1[3] + 2 * k2[3] + 2 * k3[3] + k4[3]),
        )

    def _step_euler(self, h: float) -> None:
        """Semi-implicit Euler: θ̇ₖ₊₁ = θ̇ₖ + h θ̈(θₖ, θ̇ₖ), θₖ₊₁ = θₖ + h θ̇ₖ₊₁ (symplectic)."""
        qdd, tau = self._f(self._t, self._q, self._qd)
        qd_new = self._qd + h * qdd
        q_new = self._q + h * qd_new
        R = self.plant.friction
        self._commit(
            self._t + h,
            q_new,
            qd_new,
            self._loss + h * float(qd_new @ (R * qd_new)),
            self._work + h * float(tau @ qd_new),
        )

    @property
    def limits(self) -> str:
        """What the run does at the joint limits: "off", "stop" or "wrap" (:mod:`.joint_stops`)."""
        return self._limits

    def _commit(self, t, q, qd, loss, work) -> None:
        if not (np.all(np.isfinite(q)) and np.all(np.isfinite(qd))):
            raise SimulationError(f"the state stopped being finite at t = {t:.6g} s; lower dt or the torques")
        r = self.robot
        stop = enforce(self._limits, r.lower, r.upper, self._revolute, q, qd)
        if stop.at_limit.any():  # an end stop took energy (motion, overshoot): book it as lost
            p = self.plant
            before = p.kinetic_energy(q, qd) + p.potential_energy(q)
            loss += before - p.kinetic_energy(stop.q, stop.qd) - p.potential_energy(stop.q)
        q, qd, self.at_limit = stop.q, stop.qd, stop.at_limit
        self._t, self._q, self._qd, self._loss, self._work = t, q, qd, loss, work

    def step(self, steps: int = 1) -> SimState:
        """Advance by ``steps`` steps of ``dt``; returns the new state."""
        if steps < 0:
            raise SimulationError(f"steps must be ≥ 0, got {steps}")
        with self._lock:
            stepper = self._step_rk4 if self._method == "rk4" else self._step_euler
            for _ in range(int(steps)):
                stepper(self._dt)
            self._refresh()
            return self._state

    def advance(self, duration: float) -> SimState:
        """Advance by ``duration`` seconds (rounded to whole steps)."""
        return self.step(round(float(duration) / self._dt))

    def run(self, duration: float, *, every: int = 1) -> Trajectory:
        """Advance by ``duration`` s and return samples every ``every`` steps (the start included)."""
        total = round(float(duration) / self._dt)
        every = max(1, int(every))
        rows = []
        with self._lock:
            for k in range(total + 1):
                if k % every == 0 or k == total:
                    s, e = self._state, self.energies()
                    rows.append((s.t, s.q, s.qd, s.tau, e.kinetic, e.potential, e.friction_loss, e.work_in))
                if k < total:
                    self.step(1)
        return Trajectory(*(np.array(col) for col in zip(*rows, strict=True)))


def simulate(
    robot: Robot,
    q0,
    qd0,
    duration: float,
    *,
    dt: float = 1e-3,
    method: Method = "rk4",
    torque: TorqueSource | None = None,
    gravity=None,
    friction=None,
    dynamics: Dynamics = "pinocchio",
    every: int = 1,
) -> Trajectory:
    """Convenience: a fresh :class:`Simulation` run for ``duration`` s."""
    sim = Simulation(
        robot,
        q0,
        qd0,
        dt=dt,
        method=method,
        torque=torque,
        gravity=gravity,
        friction=friction,
        dynamics=dynamics,
    )
    return sim.run(duration, every=every)


__all__ = [
    "KEEP",
    "METHODS",
    "Energies",
    "Plant",
    "SimState",
    "Simulation",
    "Trajectory",
    "forward_dynamics",
    "forward_dynamics_teaching",
    "potential_energy_teaching",
    "simulate",
]
