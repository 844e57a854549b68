"""The lecture's recursive Newton–Euler algorithm, written out by hand, with its full trace.

Forward pass ("äußere Iteration"), i = 0 … n-1, everything of link i+1 first in frame {i}, then
rotated into frame {i+1} by ⁱ⁺¹_iR = (ⁱ_{i+1}R)ᵀ::

    ⁱ⁺¹ω_{i+1} = ⁱ⁺¹_iR · (ⁱω_i + θ̇_{i+1} ⁱe_zi)                                       (revolute)
    ⁱ⁺¹ω̇_{i+1} = ⁱ⁺¹_iR · (ⁱω̇_i + θ̈_{i+1} ⁱe_zi + ⁱω_i × θ̇_{i+1} ⁱe_zi)                 (revolute)
    ⁱ⁺¹v̇_{i+1} = ⁱ⁺¹_iR · (ⁱv̇_i + d̈_{i+1} ⁱe_zi + ⁱω̇_{i+1} × ⁱu_{i+1}
                           + ⁱω_{i+1} × (ⁱω_{i+1} × ⁱu_{i+1}) + 2 ⁱω_{i+1} × ḋ_{i+1} ⁱe_zi)
    ⁱv̇_Ci = ⁱv̇_i + ⁱω̇_i × ⁱu_Ci + ⁱω_i × (ⁱω_i × ⁱu_Ci)
    ⁱf_Ci = m_i ⁱv̇_Ci,    ⁱn_Ci = ᶜⁱI ⁱω̇_i + ⁱω_i × ᶜⁱI ⁱω_i

(prismatic joint: ω and ω̇ are only rotated; revolute joint: the d̈ and 2ω×ḋe_z terms vanish), with
⁰ω_0 = ⁰ω̇_0 = 0 and gravity as the base acceleration ⁰v̇_0 = −⁰g (1 g upwards).

Backward pass ("innere Iteration"), i = n-1 … 0, from the tool load ⁿf_n = f_N, ⁿn_n = n_N::

    ⁱf_i = ⁱf_C{i+1} + ⁱ_{i+1}R · ⁱ⁺¹f_{i+1}
    ⁱn_i = ⁱn_C{i+1} + ⁱ_{i+1}R · ⁱ⁺¹n_{i+1} + ⁱu_C{i+1} × ⁱf_C{i+1} + ⁱu_{i+1} × ⁱ_{i+1}R · ⁱ⁺¹f_{i+1}
    τ_{i+1} = ⁱn_iᵀ ⁱe_zi (revolute)   or   ⁱf_iᵀ ⁱe_zi (prismatic)

where ⁱf_C{i+1}, ⁱn_C{i+1} are link i+1's inertial force and moment rotated into {i}, and
ⁱu_C{i+1} = ⁱu_{i+1} + ⁱ_{i+1}R · ⁱ⁺¹u_C{i+1} (the slide's warning: it is *not* a rotated ⁱ⁺¹u_C{i+1}).
(The slide's moment balance stops at "ⁱu_{i+1} × ⁱ_{i+1}R"; its last factor is ⁱ⁺¹f_{i+1}.)

Units: rad/s, rad/s², m/s², N, N·m (the names, symbols and units of every quantity are in
:mod:`app.notation`, the one notation table). The kernel is compiled with numba: it is the same two
loops as the lecture, in plain scalar code, so that the trace costs a few microseconds. Its pure-Python
original (``_kernel.py_func``) is also what :mod:`.opcounts` runs on counting scalars.

>>> from app.dynamics.library import builtin_robot
>>> trace = newton_euler(builtin_robot("lecture-2link"), [0.3, 0.2], [0.0, 0.0], [0.0, 0.0])
>>> trace._fields
('tau', 'forward', 'backward', 'R_i_ip1', 'u_next', 'prismatic')
>>> trace.tau.round(4).tolist()  # N·m, gravity only
[18.3623, 4.3045]
>>> trace.forward.shape, trace.backward.shape, trace.R_i_ip1.shape, trace.u_next.shape
((2, 6, 3), (3, 2, 3), (2, 3, 3), (2, 3))
"""

from __future__ import annotations

from typing import NamedTuple

import numba
import numpy as np

from app.notation import BACKWARD, FORWARD

from .chain import Robot


@numba.njit(cache=True, fastmath=False, nogil=True)
def _cross(a0, a1, a2, b0, b1, b2):
    return a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0


@numba.njit(cache=True, fastmath=False, nogil=True)
def _kernel(kind, axis, RF, pF, mass, u_c, I_c, q, qd, qdd, vd0, f_N, n_N, fwd, bwd, R_i_ip1, u_next, tau):
    """Both passes. Writes fwd[i-1] = (ω, ω̇, v̇, v̇_C, f_C, n_C) of link i in {i} (the order of
    ``app.notation.FORWARD``); bwd[i] = (f_i, n_i) in {i} for i = 0 … n; R_i_ip1[i] = ⁱ_{i+1}R and
    u_next[i] = ⁱu_{i+1} (m, in {i}); tau[i] = τ_{i+1}."""
    n = q.shape[0]
    w0 = w1 = w2 = 0.0  # ⁰ω_0
    a0 = a1 = a2 = 0.0  # ⁰ω̇_0
    v0, v1, v2 = vd0[0], vd0[1], vd0[2]  # ⁰v̇_0 = −⁰g
    J = np.empty((3, 3))  # the joint rotation J(q_{i+1}) about ⁱe_zi
    for i in range(n):
        e0, e1, e2 = axis[i, 0], axis[i, 1], axis[i, 2]  # ⁱe_zi (or the joint axis)
        # ⁱ_{i+1}R = J(q) · R_F and ⁱu_{i+1}
        if kind[i] == 0:
            c = np.cos(q[i])
            s = np.sin(q[i])
            t = 1.0 - c
            J[0, 0] = c + e0 * e0 * t
            J[0, 1] = e0 * e1 * t - e2 * s
            J[0, 2] = e0 * e2 * t + e1 * s
            J[1, 0] = e1 * e0 * t + e2 * s
            J[1, 1] = c + e1 * e1 * t
            J[1, 2] = e1 * e2 * t - e0 * s
            J[2, 0] = e2 * e0 * t - e1 * s
            J[2, 1] = e2 * e1 * t + e0 * s
            J[2, 2] = c + e2 * e2 * t
            for r in range(3):
                for k in range(3):
                    R_i_ip1[i, r, k] = J[r, 0] * RF[i, 0, k] + J[r, 1] * RF[i, 1, k] + J[r, 2] * RF[i, 2, k]
            p0, p1, p2 = pF[i, 0], pF[i, 1], pF[i, 2]
            u0 = J[0, 0] * p0 + J[0, 1] * p1 + J[0, 2] * p2
            u1 = J[1, 0] * p0 + J[1, 1] * p1 + J[1, 2] * p2
            u2 = J[2, 0] * p0 + J[2, 1] * p1 + J[2, 2] * p2
            # ⁱω_{i+1} = ⁱω_i + θ̇ ⁱe_zi
            wd = qd[i]
            W0, W1, W2 = w0 + wd * e0, w1 + wd * e1, w2 + wd * e2
            # ⁱω̇_{i+1} = ⁱω̇_i + θ̈ ⁱe_zi + ⁱω_i × θ̇ ⁱe_zi
            x0, x1, x2 = _cross(w0, w1, w2, wd * e0, wd * e1, wd * e2)
            A0 = a0 + qdd[i] * e0 + x0
            A1 = a1 + qdd[i] * e1 + x1
            A2 = a2 + qdd[i] * e2 + x2
            # ⁱv̇_{i+1} = ⁱv̇_i + ⁱω̇_{i+1} × ⁱu_{i+1} + ⁱω_{i+1} × (ⁱω_{i+1} × ⁱu_{i+1})
            y0, y1, y2 = _cross(A0, A1, A2, u0, u1, u2)
            z0, z1, z2 = _cross(W0, W1, W2, u0, u1, u2)
            z0, z1, z2 = _cross(W0, W1, W2, z0, z1, z2)
            V0, V1, V2 = v0 + y0 + z0, v1 + y1 + z1, v2 + y2 + z2
        else:
            for r in range(3):
                for k in range(3):
                    R_i_ip1[i, r, k] = RF[i, r, k]
            u0 = pF[i, 0] + q[i] * e0
            u1 = pF[i, 1] + q[i] * e1
            u2 = pF[i, 2] + q[i] * e2
            W0, W1, W2 = w0, w1, w2
            A0, A1, A2 = a0, a1, a2
            dd = qd[i]
            y0, y1, y2 = _cross(A0, A1, A2, u0, u1, u2)
            z0, z1, z2 = _cross(W0, W1, W2, u0, u1, u2)
            z0, z1, z2 = _cross(W0, W1, W2, z0, z1, z2)
            c0, c1, c2 = _cross(W0, W1, W2, dd * e0, dd * e1, dd * e2)
            V0 = v0 + qdd[i] * e0 + y0 + z0 + 2.0 * c0
            V1 = v1 + qdd[i] * e1 + y1 + z1 + 2.0 * c1
            V2 = v2 + qdd[i] * e2 + y2 + z2 + 2.0 * c2
        u_next[i, 0] = u0
        u_next[i, 1] = u1
        u_next[i, 2] = u2
        # rotate into {i+1}: x_{i+1} = (ⁱ_{i+1}R)ᵀ x
        R = R_i_ip1[i]
        w0 = R[0, 0] * W0 + R[1, 0] * W1 + R[2, 0] * W2
        w1 = R[0, 1] * W0 + R[1, 1] * W1 + R[2, 1] * W2
        w2 = R[0, 2] * W0 + R[1, 2] * W1 + R[2, 2] * W2
        a0 = R[0, 0] * A0 + R[1, 0] * A1 + R[2, 0] * A2
        a1 = R[0, 1] * A0 + R[1, 1] * A1 + R[2, 1] * A2
        a2 = R[0, 2] * A0 + R[1, 2] * A1 + R[2, 2] * A2
        v0 = R[0, 0] * V0 + R[1, 0] * V1 + R[2, 0] * V2
        v1 = R[0, 1] * V0 + R[1, 1] * V1 + R[2, 1] * V2
        v2 = R[0, 2] * V0 + R[1, 2] * V1 + R[2, 2] * V2
        # centre of mass: ⁱv̇_Ci = ⁱv̇_i + ⁱω̇_i × ⁱu_Ci + ⁱω_i × (ⁱω_i × ⁱu_Ci)
        r0, r1, r2 = u_c[i, 0], u_c[i, 1], u_c[i, 2]
        y0, y1, y2 = _cross(a0, a1, a2, r0, r1, r2)
        z0, z1, z2 = _cross(w0, w1, w2, r0, r1, r2)
        z0, z1, z2 = _cross(w0, w1, w2, z0, z1, z2)
        c0, c1, c2 = v0 + y0 + z0, v1 + y1 + z1, v2 + y2 + z2
        # Newton and Euler: ⁱf_Ci = m ⁱv̇_Ci, ⁱn_Ci = ᶜI ⁱω̇_i + ⁱω_i × ᶜI ⁱω_i
        m = mass[i]
        I = I_c[i]
        Ia0 = I[0, 0] * a0 + I[0, 1] * a1 + I[0, 2] * a2
        Ia1 = I[1, 0] * a0 + I[1, 1] * a1 + I[1, 2] * a2
        Ia2 = I[2, 0] * a0 + I[2, 1] * a1 + I[2, 2] * a2
        Iw0 = I[0, 0] * w0 + I[0, 1] * w1 + I[0, 2] * w2
        Iw1 = I[1, 0] * w0 + I[1, 1] * w1 + I[1, 2] * w2
        Iw2 = I[2, 0] * w0 + I[2, 1] * w1 + I[2, 2] * w2
        g0, g1, g2 = _cross(w0, w1, w2, Iw0, Iw1, Iw2)
        out = fwd[i]
        out[0, 0], out[0, 1], out[0, 2] = w0, w1, w2
        out[1, 0], out[1, 1], out[1, 2] = a0, a1, a2
        out[2, 0], out[2, 1], out[2, 2] = v0, v1, v2
        out[3, 0], out[3, 1], out[3, 2] = c0, c1, c2
        out[4, 0], out[4, 1], out[4, 2] = m * c0, m * c1, m * c2
        out[5, 0], out[5, 1], out[5, 2] = Ia0 + g0, Ia1 + g1, Ia2 + g2
    # backward pass
    f0, f1, f2 = f_N[0], f_N[1], f_N[2]  # ⁿf_n
    n0, n1, n2 = n_N[0], n_N[1], n_N[2]  # ⁿn_n
    bwd[n, 0, 0], bwd[n, 0, 1], bwd[n, 0, 2] = f0, f1, f2
    bwd[n, 1, 0], bwd[n, 1, 1], bwd[n, 1, 2] = n0, n1, n2
    for i in range(n - 1, -1, -1):
        R = R_i_ip1[i]
        u0, u1, u2 = u_next[i, 0], u_next[i, 1], u_next[i, 2]
        fc = fwd[i, 4]
        nc = fwd[i, 5]
        # rotate link i+1's quantities into {i}
        F0 = R[0, 0] * fc[0] + R[0, 1] * fc[1] + R[0, 2] * fc[2]
        F1 = R[1, 0] * fc[0] + R[1, 1] * fc[1] + R[1, 2] * fc[2]
        F2 = R[2, 0] * fc[0] + R[2, 1] * fc[1] + R[2, 2] * fc[2]
        N0 = R[0, 0] * nc[0] + R[0, 1] * nc[1] + R[0, 2] * nc[2]
        N1 = R[1, 0] * nc[0] + R[1, 1] * nc[1] + R[1, 2] * nc[2]
        N2 = R[2, 0] * nc[0] + R[2, 1] * nc[1] + R[2, 2] * nc[2]
        rf0 = R[0, 0] * f0 + R[0, 1] * f1 + R[0, 2] * f2
        rf1 = R[1, 0] * f0 + R[1, 1] * f1 + R[1, 2] * f2
        rf2 = R[2, 0] * f0 + R[2, 1] * f1 + R[2, 2] * f2
        rn0 = R[0, 0] * n0 + R[0, 1] * n1 + R[0, 2] * n2
        rn1 = R[1, 0] * n0 + R[1, 1] * n1 + R[1, 2] * n2
        rn2 = R[2, 0] * n0 + R[2, 1] * n1 + R[2, 2] * n2
        # ⁱu_C{i+1} = ⁱu_{i+1} + ⁱ_{i+1}R ⁱ⁺¹u_C{i+1}
        r0, r1, r2 = u_c[i, 0], u_c[i, 1], u_c[i, 2]
        s0 = u0 + R[0, 0] * r0 + R[0, 1] * r1 + R[0, 2] * r2
        s1 = u1 + R[1, 0] * r0 + R[1, 1] * r1 + R[1, 2] * r2
        s2 = u2 + R[2, 0] * r0 + R[2, 1] * r1 + R[2, 2] * r2
        x0, x1, x2 = _cross(s0, s1, s2, F0, F1, F2)
        y0, y1, y2 = _cross(u0, u1, u2, rf0, rf1, rf2)
        f0, f1, f2 = F0 + rf0, F1 + rf1, F2 + rf2
        n0, n1, n2 = N0 + rn0 + x0 + y0, N1 + rn1 + x1 + y1, N2 + rn2 + x2 + y2
        bwd[i, 0, 0], bwd[i, 0, 1], bwd[i, 0, 2] = f0, f1, f2
        bwd[i, 1, 0], bwd[i, 1, 1], bwd[i, 1, 2] = n0, n1, n2
        e0, e1, e2 = axis[i, 0], axis[i, 1], axis[i, 2]
        if kind[i] == 0:
            tau[i] = n0 * e0 + n1 * e1 + n2 * e2
        else:
            tau[i] = f0 * e0 + f1 * e1 + f2 * e2


class Trace(NamedTuple):
    """The result of one Newton–Euler run: τ and every vector of both passes, by name.

    * ``tau[i]`` = τ_{i+1} (N·m or N), including the armature term if the robot has one;
    * ``forward[i-1, k]``: quantity ``app.notation.FORWARD[k]`` (ω, ω̇, v̇, v̇_C, f_C, n_C) of link i
      (i = 1 … n) in frame {i};
    * ``backward[i]``: (ⁱf_i, ⁱn_i) in frame {i} for i = 0 … n (``backward[n]`` is the tool load);
    * ``R_i_ip1[i]`` = ⁱ_{i+1}R (frame {i+1} → {i}) and ``u_next[i]`` = ⁱu_{i+1} (m, in {i}), i = 0 … n-1;
    * ``prismatic[i]``: joint i+1 is prismatic.
    """

    tau: np.ndarray
    forward: np.ndarray
    backward: np.ndarray
    R_i_ip1: np.ndarray
    u_next: np.ndarray
    prismatic: np.ndarray

    @property
    def steps(self) -> list[dict]:
        """The trace as the API's step records (see ARCHITECTURE.md, ``/rnea``); keys from app.notation."""
        n = self.tau.shape[0]
        fwd, bwd, tau = self.forward.tolist(), self.backward.tolist(), self.tau.tolist()
        kinds = ["prismatic" if p else "revolute" for p in self.prismatic.tolist()]
        f_key, n_key, tau_key = BACKWARD
        steps = [
            {
                "pass": "forward",
                "index": i,
                "frame": i,
                "joint": kinds[i - 1],
                "quantities": dict(zip(FORWARD, fwd[i - 1], strict=True)),
            }
            for i in range(1, n + 1)
        ]
        steps += [
            {
                "pass": "backward",
                "index": i,
                "frame": i,
                "joint": kinds[i],
                "quantities": {f_key: bwd[i][0], n_key: bwd[i][1], tau_key: tau[i]},
            }
            for i in range(n - 1, -1, -1)
        ]
        return steps


def base_acceleration(robot: Robot, gravity: np.ndarray | None) -> np.ndarray:
    """⁰v̇_0 = −⁰g: gravity (m/s², in the root frame; None = the robot's own) as base acceleration in {0}."""
    g = robot.gravity if gravity is None else np.asarray(gravity, dtype=float)
    return -(robot.T_base[:3, :3].T @ g)


_ZERO3 = np.zeros(3)


def kernel_inputs(robot: Robot, q, qd, qdd, gravity=None, f_N=None, n_N=None) -> tuple:
    """The kernel's inputs in its order: the packed model (kind, axis, R_F, p_F, mass, u_C, ᶜI), q, q̇, q̈
    as float arrays, ⁰v̇_0 = −⁰g and the tool load f_N, n_N (zero if None). Shared with :mod:`.opcounts`."""
    kind, axis, RF, pF, mass, u_c, I_c, _armature = robot.packed()
    return (
        kind, axis, RF, pF, mass, u_c, I_c,
        np.asarray(q, dtype=float), np.asarray(qd, dtype=float), np.asarray(qdd, dtype=float),
        base_acceleration(robot, gravity),
        _ZERO3 if f_N is None else np.asarray(f_N, dtype=float),
        _ZERO3 if n_N is None else np.asarray(n_N, dtype=float),
    )  # fmt: skip


def trace_arrays(n: int, dtype=float) -> tuple[np.ndarray, ...]:
    """Empty outputs of the kernel for n joints: forward, backward, R_i_ip1, u_next, tau."""
    return (
        np.empty((n, 6, 3), dtype=dtype),
        np.empty((n + 1, 2, 3), dtype=dtype),
        np.empty((n, 3, 3), dtype=dtype),
        np.empty((n, 3), dtype=dtype),
        np.empty(n, dtype=dtype),
    )


def newton_euler(
    robot: Robot,
    q: np.ndarray,
    qd: np.ndarray,
    qdd: np.ndarray,
    *,
    gravity: np.ndarray | None = None,
    f_N: np.ndarray | None = None,
    n_N: np.ndarray | None = None,
) -> Trace:
    """Inverse dynamics by the lecture's recursion: τ = M(q)q̈ + n(q,q̇) + g(q) (+ tool load), with trace.

    ``q`` (rad or m), ``qd``, ``qdd`` of length n; ``gravity`` in the root frame (m/s²);
    ``f_N``, ``n_N``: force (N) and moment (N·m) the robot exerts on its environment at frame {n},
    expressed in {n}. Friction Rq̇ is not part of the recursion (see :mod:`.decomposition`); the
    armature (reflected rotor inertia, zero unless a motor model is on) adds Ia·q̈ to τ.
    """
    kind, axis, RF, pF, mass, u_c, I_c, q, qd, qdd, vd0, f_N, n_N = kernel_inputs(
        robot, q, qd, qdd, gravity, f_N, n_N
    )
    fwd, bwd, R_i_ip1, u_next, tau = trace_arrays(robot.dof)
    # explicit arguments: a star-call into the numba dispatcher costs ~1.3 µs more per call
    _kernel(kind, axis, RF, pF, mass, u_c, I_c, q, qd, qdd, vd0, f_N, n_N, fwd, bwd, R_i_ip1, u_next, tau)
    armature = robot.packed()[7]  # cached (Robot.armature builds a new array on every access)
    if armature.any():
        tau += armature * qdd
    return Trace(tau, fwd, bwd, R_i_ip1, u_next, kind == 1)


def newton_euler_tau(robot: Robot, q, qd, qdd, *, gravity=None, f_N=None, n_N=None) -> np.ndarray:
    """τ only (N·m or N); the same recursion, for callers that do not need the trace."""
    return newton_euler(robot, q, qd, qdd, gravity=gravity, f_N=f_N, n_N=n_N).tau
