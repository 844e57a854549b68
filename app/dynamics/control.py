"""Torque sources for the simulation's drives: τ(t, θ, θ̇) in N·m (revolute) or N (prismatic).

Control laws of the lecture's direct problem, each a small frozen dataclass called as
``source(t, q, qd, plant)`` with the plant's model terms (:class:`.simulate.Plant`: M(θ), g(θ),
n(θ, θ̇) + g(θ), Rθ̇): zero torque, a constant torque, gravity compensation, PD with gravity
compensation, and computed torque. :func:`torque_source` builds one by name for the lab's controls.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Protocol

import numpy as np

from .validate import SimulationError

if TYPE_CHECKING:
    from .simulate import Plant


class TorqueSource(Protocol):
    """τ(t, θ, θ̇) for the drives (N·m or N); may use the plant's model terms."""

    def __call__(self, t: float, q: np.ndarray, qd: np.ndarray, plant: Plant) -> np.ndarray: ...


def _gain(name: str, k, n: int) -> np.ndarray:
    v = np.broadcast_to(np.asarray(k, dtype=float), (n,)).copy()
    if not np.all(np.isfinite(v)) or np.any(v < 0):
        raise SimulationError(f"{name} must be finite and ≥ 0, got {k!r}")
    return v


def _target(name: str, x, n: int) -> np.ndarray:
    v = np.asarray(x, dtype=float)
    if v.shape != (n,) or not np.all(np.isfinite(v)):
        raise SimulationError(f"{name} must have {n} finite entries, got {x!r}")
    return v


@dataclass(frozen=True)
class ZeroTorque:
    """τ = 0: the arm moves under gravity (and friction) alone."""

    def __call__(self, t, q, qd, plant):
        return np.zeros(plant.dof)


@dataclass(frozen=True)
class ConstantTorque:
    """τ = const (N·m or N)."""

    tau: np.ndarray

    def __call__(self, t, q, qd, plant):
        return np.asarray(self.tau, dtype=float).copy()


@dataclass(frozen=True)
class GravityCompensation:
    """τ = g(θ): holds any pose against gravity (the arm keeps its velocity, less friction)."""

    def __call__(self, t, q, qd, plant):
        return plant.gravity_torque(q)


@dataclass(frozen=True)
class PDGravityCompensation:
    """τ = K_p (θ_d − θ) − K_d θ̇ + g(θ): a PD controller with gravity compensation (gains per joint:
    K_p in N·m/rad or N/m, K_d in N·m·s/rad or N·s/m)."""

    q_target: np.ndarray
    kp: np.ndarray
    kd: np.ndarray

    def __call__(self, t, q, qd, plant):
        return self.kp * (self.q_target - q) - self.kd * qd + plant.gravity_torque(q)


@dataclass(frozen=True)
class ComputedTorque:
    """Computed-torque control towards a target pose: τ = M(θ)(θ̈_d + K_d(θ̇_d − θ̇) + K_p(θ_d − θ))
    + n(θ, θ̇) + g(θ) + Rθ̇, so that with an exact model the error e = θ_d − θ obeys
    ë + K_d ė + K_p e = 0 joint by joint (K_p in 1/s², K_d in 1/s)."""

    q_target: np.ndarray
    kp: np.ndarray
    kd: np.ndarray
    qd_target: np.ndarray | None = None
    qdd_target: np.ndarray | None = None

    def __call__(self, t, q, qd, plant):
        n = plant.dof
        qd_t = np.zeros(n) if self.qd_target is None else self.qd_target
        qdd_t = np.zeros(n) if self.qdd_target is None else self.qdd_target
        v = qdd_t + self.kd * (qd_t - qd) + self.kp * (self.q_target - q)
        return plant.mass_matrix(q) @ v + plant.bias(q, qd) + plant.friction_torque(qd)


TORQUE_SOURCES: tuple[str, ...] = ("zero", "constant", "gravity", "pd", "computed-torque")


def torque_source(kind: str, dof: int, **params) -> TorqueSource:
    """A torque source by name (for the lab's controls):

    * ``"zero"``; ``"constant"`` with ``tau``; ``"gravity"`` (gravity compensation);
    * ``"pd"`` with ``q_target``, ``kp`` (default 50), ``kd`` (default 10) — PD + gravity compensation;
    * ``"computed-torque"`` with ``q_target``, ``kp`` (default 25 1/s²), ``kd`` (default 10 1/s).
    """
    if kind == "zero":
        return ZeroTorque()
    if kind == "constant":
        return ConstantTorque(_target("tau", params.get("tau", np.zeros(dof)), dof))
    if kind == "gravity":
        return GravityCompensation()
    if kind == "pd":
        return PDGravityCompensation(
            _target("q_target", params.get("q_target"), dof),
            _gain("kp", params.get("kp", 50.0), dof),
            _gain("kd", params.get("kd", 10.0), dof),
        )
    if kind == "computed-torque":
        return ComputedTorque(
            _target("q_target", params.get("q_target"), dof),
            _gain("kp", params.get("kp", 25.0), dof),
            _gain("kd", params.get("kd", 10.0), dof),
        )
    raise SimulationError(f"unknown torque source {kind!r}; expected one of {', '.join(TORQUE_SOURCES)}")
