"""The inverse problem over a motion: a joint trajectory q(t), q̇(t), q̈(t) and τ(t) with its parts.

Three kinds of motion, each sampled at N equally spaced times t_k = k·T/(N − 1), k = 0 … N − 1 (s):

- ``cubic`` from pose q0 to pose q1 in T seconds, q̇ = 0 at both ends:
  q(t) = q0 + (q1 − q0)·(3s² − 2s³), s = t/T;
- ``quintic`` from q0 to q1, q̇ = q̈ = 0 at both ends: q(t) = q0 + (q1 − q0)·(10s³ − 15s⁴ + 6s⁵);
- ``sine`` per joint: q_i(t) = q0_i + A_i·sin(2π f_i t + φ_i) (A in rad or m, f in Hz, φ in rad).

At every sample τ and its parts (lecture eq. 8.1: inertial M(q)q̈, Coriolis/centrifugal n(q, q̇),
gravity g(q), friction Rq̇; N·m or N per joint) come from :func:`.decomposition.decompose`
(pinocchio). :func:`peaks` finds per joint the largest |τ_i| and when it occurs, and compares it with
the joint's effort limit (``Joint.effort``, N·m or N).

>>> import numpy as np
>>> tr = point_to_point([0.0], [1.0], 2.0, 5, "quintic")
>>> tr.t.tolist(), tr.q[:, 0].tolist()
([0.0, 0.5, 1.0, 1.5, 2.0], [0.0, 0.103515625, 0.5, 0.896484375, 1.0])
>>> float(tr.qd[0, 0]), float(tr.qd[-1, 0]), float(tr.qdd[-1, 0])
(0.0, 0.0, 0.0)
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from . import limits
from .chain import Robot
from .decomposition import decompose, workspace
from .validate import StateError

KINDS = ("cubic", "quintic", "sine")
#: the parts of τ a trajectory reports (the tool load is not part of a motion here)
PARTS = ("inertial", "coriolis", "gravity", "friction")


@dataclass(frozen=True)
class Trajectory:
    """Samples of a joint motion: ``t`` (N,) in s; ``q``, ``qd``, ``qdd`` (N, n) in SI units."""

    kind: str
    t: np.ndarray
    q: np.ndarray
    qd: np.ndarray
    qdd: np.ndarray


@dataclass(frozen=True)
class TorqueProfile:
    """τ(t) and its parts along a trajectory: each (N, n), N·m or N."""

    trajectory: Trajectory
    tau: np.ndarray
    parts: dict[str, np.ndarray]


def check_timing(duration, samples) -> tuple[float, int]:
    """T in (0, MAX_TRAJ_DURATION] s and N in [2, MAX_TRAJ_SAMPLES]; else :class:`StateError`."""
    T = limits.check_range("duration", duration, 0.0, limits.MAX_TRAJ_DURATION, "s")
    if T <= 0:
        raise StateError("duration must be greater than 0 s")
    if isinstance(samples, bool) or not isinstance(samples, (int, np.integer)):
        raise StateError(f"samples must be a whole number, got {samples!r}")
    if not 2 <= samples <= limits.MAX_TRAJ_SAMPLES:
        raise StateError(f"samples = {samples} is outside the allowed range [2, {limits.MAX_TRAJ_SAMPLES}]")
    return T, int(samples)


def _shape(kind: str, s: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The normalised profile σ(s) and its derivatives dσ/ds, d²σ/ds² on s ∈ [0, 1]."""
    if kind == "cubic":
        return 3 * s**2 - 2 * s**3, 6 * s - 6 * s**2, 6 - 12 * s
    if kind == "quintic":
        return (
            10 * s**3 - 15 * s**4 + 6 * s**5,
            30 * s**2 - 60 * s**3 + 30 * s**4,
            60 * s - 180 * s**2 + 120 * s**3,
        )
    raise StateError(f"kind must be one of {list(KINDS)}, got {kind!r}")


def point_to_point(q0, q1, duration, samples, kind: str = "quintic") -> Trajectory:
    """A cubic or quintic move from q0 to q1 in ``duration`` s, sampled at ``samples`` times."""
    T, N = check_timing(duration, samples)
    q0 = np.asarray(q0, dtype=float)
    dq = np.asarray(q1, dtype=float) - q0
    t = np.linspace(0.0, T, N)
    sig, dsig, ddsig = _shape(kind, t / T)
    q = q0[None, :] + sig[:, None] * dq[None, :]
    q[-1] = np.asarray(q1, dtype=float)  # exactly the end pose (σ(1) = 1 up to rounding)
    return Trajectory(kind, t, q, dsig[:, None] * dq[None, :] / T, ddsig[:, None] * dq[None, :] / T**2)


def sine(q0, amplitude, frequency, phase, duration, samples) -> Trajectory:
    """q_i(t) = q0_i + A_i·sin(2π f_i t + φ_i): A in rad or m, f in Hz (≥ 0), φ in rad."""
    T, N = check_timing(duration, samples)
    q0, A, f, phi = (np.asarray(x, dtype=float) for x in (q0, amplitude, frequency, phase))
    if np.any(f < 0) or np.any(f > limits.MAX_TRAJ_FREQUENCY):
        raise StateError(f"frequency must be in [0, {limits.MAX_TRAJ_FREQUENCY:g}] Hz")
    t = np.linspace(0.0, T, N)
    w = 2 * np.pi * f
    arg = w[None, :] * t[:, None] + phi[None, :]
    return Trajectory("sine", t, q0 + A * np.sin(arg), A * w * np.cos(arg), -A * w**2 * np.sin(arg))


def check_bounds(robot: Robot, tr: Trajectory) -> None:
    """Every sample within the state's sanity bounds (|q̇| ≤ MAX_QD, |q̈| ≤ MAX_QDD, …)."""
    for name, arr, bound in (
        ("q", tr.q, limits.MAX_Q),
        ("qd", tr.qd, limits.MAX_QD),
        ("qdd", tr.qdd, limits.MAX_QDD),
    ):
        peak = np.abs(arr).max(axis=0)
        for i in np.flatnonzero(~(peak <= bound)):
            unit = limits.JOINT_UNITS[name][int(robot.is_prismatic[i])]
            raise StateError(
                f"joint {i + 1}: the motion reaches |{name}| = {peak[i]:.4g} {unit}, beyond the allowed "
                f"{bound:g} {unit}; choose a longer duration or a smaller amplitude/frequency"
            )


def inverse_dynamics(robot: Robot, tr: Trajectory, *, gravity=None, friction=None) -> TorqueProfile:
    """τ(t_k) and its parts at every sample (pinocchio through :func:`.decomposition.decompose`);
    ``gravity`` in the root frame (m/s², None = the robot's own), ``friction`` the diagonal of R."""
    check_bounds(robot, tr)
    N, n = tr.q.shape
    ws = workspace(robot)
    tau = np.empty((N, n))
    parts = {p: np.empty((N, n)) for p in PARTS}
    for k in range(N):
        d = decompose(robot, tr.q[k], tr.qd[k], tr.qdd[k], gravity=gravity, friction=friction, ws=ws)
        tau[k] = d.tau
        for p in PARTS:
            parts[p][k] = getattr(d, p)
    return TorqueProfile(tr, tau, parts)


def peaks(robot: Robot, profile: TorqueProfile) -> list[dict]:
    """Per joint: the signed τ_i of largest |τ_i|, its time (s, the first if several), the effort
    limit, |τ|/limit, whether it is exceeded, and the peak |part| of each part (N·m or N)."""
    t = profile.trajectory.t
    out = []
    for i, joint in enumerate(robot.joints):
        k = int(np.argmax(np.abs(profile.tau[:, i])))
        value = float(profile.tau[k, i])
        limit = float(joint.effort)
        out.append(
            {
                "joint": i + 1,
                "tau": value,
                "t": float(t[k]),
                "limit": limit,
                "ratio": abs(value) / limit if limit > 0 else None,
                "over": bool(limit > 0 and abs(value) > limit),
                "parts": {p: float(np.abs(profile.parts[p][:, i]).max()) for p in PARTS},
            }
        )
    return out
