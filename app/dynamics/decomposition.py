"""The equation of motion split into its parts (lecture eq. 8.1)::

    τ = M(θ)·θ̈ + n(θ, θ̇) + g(θ) + R·θ̇  (+ Jₙᵀ·(f_N, n_N), the tool load's share)

``inertial`` = M(q)q̈, ``coriolis`` = n(q, q̇) (centrifugal and Coriolis), ``gravity`` = g(q),
``friction`` = Rq̇ (viscous, R diagonal), ``tool`` = the torques that hold the tool load f_N, n_N.
All per joint in N·m (revolute) or N (prismatic); M in kg·m² / kg·m / kg.

Two implementations that must agree: :func:`decompose` (pinocchio: crba, nonLinearEffects,
computeGeneralizedGravity, frame Jacobian; the fast path the app uses for every number) and
:func:`decompose_teaching` (the lecture's Newton–Euler only: g = τ(q,0,0), M column by column as
τ(q,0,e_k) without gravity, n = τ(q,q̇,0) without gravity).
"""

from __future__ import annotations

import threading
from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from .chain import Robot
from .newton_euler import newton_euler_tau


@dataclass(frozen=True)
class Decomposition:
    """τ and its parts at one state, plus M(q). Arrays of length n (M: n×n)."""

    tau: np.ndarray
    inertial: np.ndarray
    coriolis: np.ndarray
    gravity: np.ndarray
    friction: np.ndarray
    tool: np.ndarray
    mass_matrix: np.ndarray

    def as_dict(self) -> dict[str, np.ndarray]:
        return {
            "tau": self.tau,
            "inertial": self.inertial,
            "coriolis": self.coriolis,
            "gravity": self.gravity,
            "friction": self.friction,
            "tool": self.tool,
            "mass_matrix": self.mass_matrix,
        }


class Workspace:
    """A private pinocchio model copy and ``pin.Data`` (pin.Data is not thread-safe; never share one)."""

    def __init__(self, robot: Robot):
        self.robot = robot
        self.model = pin.Model(robot.pin_model)
        self.data = self.model.createData()
        self.frame_n = self.model.getFrameId(f"frame_{robot.dof}")
        self._gravity = None

    def set_gravity(self, gravity: np.ndarray | None) -> None:
        g = self.robot.gravity if gravity is None else np.asarray(gravity, dtype=float)
        if self._gravity is None or not np.array_equal(g, self._gravity):
            self.model.gravity.linear = g
            self._gravity = g.copy()


_local = threading.local()


def workspace(robot: Robot) -> Workspace:
    """This thread's workspace for ``robot`` (created on first use)."""
    cache = getattr(_local, "cache", None)
    if cache is None:
        cache = _local.cache = {}
    ws = cache.get(id(robot))
    if ws is None or ws.robot is not robot:
        if len(cache) > 256:
            cache.clear()
        ws = cache[id(robot)] = Workspace(robot)
    return ws


def mass_matrix(robot: Robot, q: np.ndarray, ws: Workspace | None = None) -> np.ndarray:
    """M(q) from pinocchio's CRBA (symmetrised; crba fills the upper triangle)."""
    ws = ws or workspace(robot)
    M = pin.crba(ws.model, ws.data, q)
    return np.triu(M) + np.triu(M, 1).T


def tool_torque(robot: Robot, q, f_N, n_N, ws: Workspace | None = None) -> np.ndarray:
    """Jₙᵀ·(f_N, n_N): joint torques that hold a tool load given in frame {n} (N, N·m)."""
    ws = ws or workspace(robot)
    J = pin.computeFrameJacobian(ws.model, ws.data, q, ws.frame_n, pin.LOCAL).reshape(6, robot.dof)
    return J.T @ np.concatenate([np.asarray(f_N, float), np.asarray(n_N, float)])


def decompose(
    robot: Robot,
    q: np.ndarray,
    qd: np.ndarray,
    qdd: np.ndarray,
    *,
    gravity: np.ndarray | None = None,
    friction: np.ndarray | None = None,
    f_N: np.ndarray | None = None,
    n_N: np.ndarray | None = None,
    ws: Workspace | None = None,
) -> Decomposition:
    """The parts of τ from pinocchio (the fast path). ``gravity`` in the root frame (m/s²),
    ``friction`` the diagonal of R (default: the robot's own), ``f_N``/``n_N`` in frame {n}."""
    ws = ws or workspace(robot)
    ws.set_gravity(gravity)
    model, data = ws.model, ws.data
    M = mass_matrix(robot, q, ws)
    g = pin.computeGeneralizedGravity(model, data, q).copy()
    nle = pin.nonLinearEffects(model, data, q, qd)
    coriolis = nle - g
    inertial = M @ qdd
    R = robot.friction if friction is None else np.asarray(friction, dtype=float)
    fric = R * qd
    if f_N is None and n_N is None:
        tool = np.zeros(robot.dof)
    else:
        tool = tool_torque(robot, q, _v3(f_N), _v3(n_N), ws)
    tau = inertial + coriolis + g + fric + tool
    return Decomposition(tau, inertial, coriolis, g, fric, tool, M)


def _v3(x) -> np.ndarray:
    return np.zeros(3) if x is None else np.asarray(x, dtype=float)


def decompose_teaching(
    robot: Robot,
    q: np.ndarray,
    qd: np.ndarray,
    qdd: np.ndarray,
    *,
    gravity: np.ndarray | None = None,
    friction: np.ndarray | None = None,
    f_N: np.ndarray | None = None,
    n_N: np.ndarray | None = None,
) -> Decomposition:
    """The same parts from the lecture's Newton–Euler alone (n + 4 runs of the recursion)."""
    n = robot.dof
    zero = np.zeros(n)
    no_g = np.zeros(3)
    g = newton_euler_tau(robot, q, zero, zero, gravity=gravity)
    coriolis = newton_euler_tau(robot, q, qd, zero, gravity=no_g)
    M = np.empty((n, n))
    for k in range(n):
        e_k = np.zeros(n)
        e_k[k] = 1.0
        M[:, k] = newton_euler_tau(robot, q, zero, e_k, gravity=no_g)
    inertial = newton_euler_tau(robot, q, zero, qdd, gravity=no_g)
    tool = newton_euler_tau(robot, q, zero, zero, gravity=no_g, f_N=_v3(f_N), n_N=_v3(n_N))
    R = robot.friction if friction is None else np.asarray(friction, dtype=float)
    fric = R * qd
    tau = newton_euler_tau(robot, q, qd, qdd, gravity=gravity, f_N=f_N, n_N=n_N) + fric
    return Decomposition(tau, inertial, coriolis, g, fric, tool, M)


def coriolis_matrix(robot: Robot, q: np.ndarray, qd: np.ndarray, ws: Workspace | None = None) -> np.ndarray:
    """C(q, q̇) with n(q, q̇) = C(q, q̇)·q̇ and Ṁ − 2C skew-symmetric (Christoffel symbols; pinocchio)."""
    ws = ws or workspace(robot)
    return pin.computeCoriolisMatrix(ws.model, ws.data, q, qd).copy()


def coriolis_matrix_teaching(robot: Robot, q: np.ndarray, qd: np.ndarray) -> np.ndarray:
    """C(q, q̇) from the recursion alone, by polarisation of the quadratic form n(q, ·).

    n_i(q̇) = Σ_jk Γ_ijk q̇_j q̇_k with Christoffel symbols Γ_ijk = ½(∂_k M_ij + ∂_j M_ik − ∂_i M_jk),
    symmetric in j, k; so C[:, j] = Σ_k Γ_·jk q̇_k = ½(n(q̇ + e_j) − n(e_j) − n(q̇)), exactly.
    """
    n = robot.dof
    zero = np.zeros(n)
    no_g = np.zeros(3)
    n_qd = newton_euler_tau(robot, q, qd, zero, gravity=no_g)
    C = np.empty((n, n))
    for j in range(n):
        e_j = np.zeros(n)
        e_j[j] = 1.0
        n_sum = newton_euler_tau(robot, q, qd + e_j, zero, gravity=no_g)
        n_e = newton_euler_tau(robot, q, e_j, zero, gravity=no_g)
        C[:, j] = 0.5 * (n_sum - n_e - n_qd)
    return C
