"""Operation counts of the app's own inverse-dynamics implementations, counted on real runs.

The lecture ("Vergleich der Ansätze") quotes, for n joints::

    Newton–Euler:  126n − 99 multiplications,  106n − 92 additions
    Lagrange:      32n⁴ + 86n³ + 171n² + 53n − 128 multiplications,
                   25n⁴ + 66n³ + 129n² + 42n − 96 additions

(the lecture's own figures; it names no source for them, and an attribution to a paper of 1980 could
not be checked against that paper, so the app attributes them to the lecture only. The Lagrange figure
is for a 4×4-matrix formulation in the manner of Uicker and Kahn). Here both methods are *run* on a
float-like scalar, :class:`.counting.Counted`, that counts every
multiplication and addition (a subtraction counts as an addition, a division separately; negation,
sin and cos are not arithmetic and are counted apart as ``trig``):

* **Newton–Euler** — the very code of the teaching recursion, :func:`.newton_euler._kernel`
  (its pure-Python original behind the numba compilation), executed with :class:`Counted` numbers
  in place of floats. It is a general implementation (any joint axis, Rodrigues' rotation, no DH
  shortcuts), so it does more work per link than the optimised recursion the lecture counts — but it
  is linear in n all the same. See "The counting contract" below.
* **Lagrange** — :func:`lagrange_uicker_kahn`, the textbook 4×4-matrix formulation (e.g. Fu,
  Gonzalez, Lee, *Robotics*, 1987, §3.2)::

      ⁱ⁻¹A_i = Rot_z(θ_i)·Trans_z(d_i)·Trans_x(a_i)·Rot_x(α_i),   ⁰T_i = ⁰A_1 ⋯ ⁱ⁻¹A_i
      U_ij = ∂⁰T_i/∂q_j = ⁰T_{j-1} Q_j ʲ⁻¹T_i                      (j ≤ i, else 0)
      U_ijk = ∂U_ij/∂q_k = ⁰T_{j-1} Q_j ʲ⁻¹T_{k-1} Q_k ᵏ⁻¹T_i       (i ≥ k ≥ j; with j, k swapped
                                                                    for i ≥ j ≥ k; else 0)
      D_ik = Σ_{j=max(i,k)}^n tr(U_jk J_j U_jiᵀ)                   (the mass matrix M)
      h_ikm = Σ_{j=max(i,k,m)}^n tr(U_jkm J_j U_jiᵀ),  h_i = Σ_k Σ_m h_ikm q̇_k q̇_m
      c_i = Σ_{j=i}^n −m_j ⁰g̃ᵀ U_ji ʲr̄_j                          (⁰g̃ = (⁰g, 0), ʲr̄_j = (ʲu_Cj, 1))
      τ_i = Σ_k D_ik q̈_k + h_i + c_i

  with Q_j the derivative operator of joint j (revolute: the 4×4 with Q[0,1] = −1, Q[1,0] = 1;
  prismatic: Q[2,3] = 1; applied as a column shuffle, no arithmetic) and J_j the pseudo-inertia
  ∫ r̄ r̄ᵀ dm of link j in frame {j} (kg·m²; a model constant, not counted). Every 4×4 product is a
  general one (64 multiplications, 48 additions), each trace of a product tr(X Yᵀ) is the 16-term
  elementwise sum; nothing is hoisted out of the sums. Its τ is checked against pinocchio's rnea.

Counts are exact and value-independent (the code has no data-dependent branches): running twice
gives the same numbers, the Newton–Euler counts are linear in n (second difference 0), the Lagrange
counts a polynomial of degree four (fourth difference constant).

The counting contract (Newton–Euler; tested in ``tests/test_opcounts.py``):

* *What runs*: :func:`count_newton_euler` executes the code object of ``newton_euler._kernel.py_func``
  — not a copy — with ``np`` rebound to :class:`_CountingNumpy` (object arrays; counted ``cos``/``sin``)
  and ``_cross`` to its Python original. Both passes run, the trace arrays included; the tool load is
  zero (zero vectors, still counted) and the armature term Ia·q̈ (added outside the kernel) is not.
* *What is counted*: every scalar ``*`` (mul) and ``+``/``−`` (add) on kernel values, including the
  Rodrigues rotation J(q)·R_F, the rotations (ⁱ_{i+1}R)ᵀx and ⁱ_{i+1}R·x and the cross products; ``cos``
  and ``sin`` as ``trig``; no divisions occur. Index arithmetic and stores are not counted.
* *The numbers*: per joint, independent of the values, :data:`NE_COUNTS_PER_JOINT` — revolute 225 mul,
  165 add, 2 trig; prismatic 168 mul, 131 add, 0 trig — so an n-joint revolute arm takes 225n
  multiplications and 165n additions (the lecture's optimised form: 126n − 99 and 106n − 92).
* *The check*: the counted run's τ and trace equal the compiled kernel's to 1e-12 for random states.
  A change to the kernel that changes these counts must change :data:`NE_COUNTS_PER_JOINT` too.

>>> lecture_newton_euler(6), lecture_lagrange(6)["mul"]
({'mul': 657, 'add': 544}, 66394)
>>> run = count_newton_euler(spatial_arm(2), [0.1, 0.2], [0.3, 0.4], [0.5, 0.6])
>>> (run.tally.mul, run.tally.add, run.tally.trig) == (2 * 225, 2 * 165, 2 * 2)
True
"""

from __future__ import annotations

import math
import threading
import time
import types
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from . import newton_euler as _ne
from .chain import ModelError, Robot
from .counting import Tally, counted_array, values
from .dh import robot_from_dh

# ---------------------------------------------------------------------------------------------
# the Newton–Euler counting contract


class _CountingNumpy:
    """What the Newton–Euler kernel sees as ``np`` while it is counted: ``empty`` gives object
    arrays (so intermediate matrices keep their :class:`Counted` entries), ``cos``/``sin`` count."""

    @staticmethod
    def empty(shape, dtype=None):
        return np.empty(shape, dtype=object)

    @staticmethod
    def cos(x):
        return x.cos()

    @staticmethod
    def sin(x):
        return x.sin()

    def __getattr__(self, name):
        return getattr(np, name)


#: Operations of one joint (one forward and one backward step) of the counted Newton–Euler kernel.
NE_COUNTS_PER_JOINT: dict[str, dict[str, int]] = {
    "revolute": {"mul": 225, "add": 165, "trig": 2},
    "prismatic": {"mul": 168, "add": 131, "trig": 0},
}


def newton_euler_counts(robot: Robot) -> dict[str, int]:
    """What :func:`count_newton_euler` counts for ``robot``, from :data:`NE_COUNTS_PER_JOINT`.

    >>> newton_euler_counts(spatial_arm(3))
    {'mul': 675, 'add': 495, 'trig': 6}
    """
    out = {"mul": 0, "add": 0, "trig": 0}
    for j in robot.joints:
        for k, v in NE_COUNTS_PER_JOINT[j.type].items():
            out[k] += v
    return out


def _counting_kernel() -> Callable:
    """The teaching kernel's own Python code (``_kernel.py_func``) rebound to :class:`_CountingNumpy`
    and to the pure-Python ``_cross``: the same statements, executed on counted scalars."""
    kernel = _ne._kernel.py_func
    env = dict(kernel.__globals__)
    env["np"] = _CountingNumpy()
    env["_cross"] = _ne._cross.py_func
    return types.FunctionType(kernel.__code__, env, kernel.__name__, kernel.__defaults__, kernel.__closure__)


# ---------------------------------------------------------------------------------------------
# counted runs


@dataclass(frozen=True)
class CountedRun:
    """One counted run: τ (floats, N·m or N) and the operations it took; for Newton–Euler also the
    whole trace as floats (a :class:`~.newton_euler.Trace`, without the armature term)."""

    tau: np.ndarray
    tally: Tally
    trace: _ne.Trace | None = None


def count_newton_euler(robot: Robot, q, qd, qdd, *, gravity=None) -> CountedRun:
    """Run the teaching Newton–Euler kernel on :class:`Counted` scalars (tool load zero, no armature;
    see the counting contract in the module docstring)."""
    t = Tally()
    kind, *model_and_state = _ne.kernel_inputs(robot, q, qd, qdd, gravity)  # tool load: zero vectors
    outputs = _ne.trace_arrays(robot.dof, dtype=object)
    _counting_kernel()(kind, *(counted_array(x, t) for x in model_and_state), *outputs)
    fwd, bwd, R_i_ip1, u_next, tau = (values(x) for x in outputs)
    trace = _ne.Trace(tau, fwd, bwd, R_i_ip1, u_next, kind == 1)
    return CountedRun(trace.tau, t, trace)


def pseudo_inertia(mass: float, u_c: np.ndarray, I_c: np.ndarray) -> np.ndarray:
    """J = ∫ r̄ r̄ᵀ dm in the link frame (4×4; kg·m², kg·m, kg): [[Σ, m u_C], [m u_Cᵀ, m]] with
    Σ = ½ tr(ᶜI)·E − ᶜI + m u_C u_Cᵀ (ᶜI about the centre of mass, u_C the centre of mass)."""
    u = np.asarray(u_c, dtype=float)
    I = np.asarray(I_c, dtype=float)
    J = np.zeros((4, 4))
    J[:3, :3] = 0.5 * np.trace(I) * np.eye(3) - I + mass * np.outer(u, u)
    J[:3, 3] = J[3, :3] = mass * u
    J[3, 3] = mass
    return J


def _q_right(X: np.ndarray, prismatic: bool, zero) -> np.ndarray:
    """X·Q_j, the derivative operator applied from the right: a column shuffle (no arithmetic)."""
    Y = np.empty_like(X)
    Y[...] = zero
    if prismatic:
        Y[:, 3] = X[:, 2]
    else:
        Y[:, 0] = X[:, 1]
        Y[:, 1] = -X[:, 0]
    return Y


def _trace_abt(X: np.ndarray, Y: np.ndarray):
    """tr(X·Yᵀ) = Σ_ab X_ab Y_ab (16 multiplications, 15 additions)."""
    return (X * Y).sum()


def lagrange_uicker_kahn(robot: Robot, q, qd, qdd, *, gravity=None, tally: Tally | None = None) -> np.ndarray:
    """τ by the 4×4-matrix Lagrange formulation (see the module docstring; frames: standard DH,
    {0} the base frame; q in rad or m, gravity in the root frame in m/s²).

    With ``tally`` every scalar is a :class:`Counted` in that tally and the operations are counted;
    without it the same code runs on float arrays. Returns τ as floats (N·m or N).
    """
    if robot.source != "dh" or not robot.dh:
        raise ModelError(f"robot '{robot.id}': the Uicker–Kahn form needs a standard-DH table")
    n = robot.dof
    g = robot.gravity if gravity is None else np.asarray(gravity, dtype=float)
    g0 = robot.T_base[:3, :3].T @ g  # ⁰g

    def arr(x):
        return counted_array(x, tally) if tally is not None else np.asarray(x, dtype=float)

    # model constants
    prismatic = [j.type == "prismatic" for j in robot.joints]
    Jps = [arr(pseudo_inertia(lk.mass, lk.u_c, lk.I_c)) for lk in robot.links]
    rbar = [arr([*lk.u_c, 1.0]) for lk in robot.links]
    mass = arr([lk.mass for lk in robot.links])
    gt = arr([*g0, 0.0])
    rows = robot.dh
    ca = arr([math.cos(r["alpha"]) for r in rows])
    sa = arr([math.sin(r["alpha"]) for r in rows])
    a = arr([r["a"] for r in rows])
    off = arr([r["d"] if p else r["theta"] for r, p in zip(rows, prismatic, strict=True)])
    d_fix = arr([r["d"] for r in rows])
    th_fix = arr([r["theta"] for r in rows])
    zero, one = arr(0.0), arr(1.0)
    q, qd, qdd = arr(q), arr(qd), arr(qdd)

    # ⁱ⁻¹A_i (index i-1)
    A = []
    for i in range(n):
        if prismatic[i]:
            theta, d = th_fix[i], q[i] + off[i]
        else:
            theta, d = q[i] + off[i], d_fix[i]
        ct, st = np.cos(theta), np.sin(theta)
        Ai = np.empty((4, 4), dtype=object if tally is not None else float)
        Ai[0] = [ct, -(st * ca[i]), st * sa[i], a[i] * ct]
        Ai[1] = [st, ct * ca[i], -(ct * sa[i]), a[i] * st]
        Ai[2] = [zero, sa[i], ca[i], d]
        Ai[3] = [zero, zero, zero, one]
        A.append(Ai)
    # T[j][i] = ʲT_i for 0 ≤ j ≤ i ≤ n (T[j][j] = E)
    E = np.empty((4, 4), dtype=object if tally is not None else float)
    for r in range(4):
        for c in range(4):
            E[r, c] = one if r == c else zero
    T = [[None] * (n + 1) for _ in range(n + 1)]
    for j in range(n + 1):
        T[j][j] = E
        for i in range(j + 1, n + 1):
            T[j][i] = A[i - 1] if i == j + 1 else T[j][i - 1] @ A[i - 1]
    # U[i][j] = ∂⁰T_i/∂q_j (1-based i, j; j ≤ i); W[j] = ⁰T_{j-1} Q_j
    W = [None] + [_q_right(T[0][j - 1], prismatic[j - 1], zero) for j in range(1, n + 1)]
    U = [[None] * (n + 1) for _ in range(n + 1)]
    for i in range(1, n + 1):
        for j in range(1, i + 1):
            U[i][j] = W[j] @ T[j - 1][i]

    def U2(i, j, k):
        """U_ijk = ∂²⁰T_i/∂q_j∂q_k (j, k ≤ i)."""
        lo, hi = (j, k) if j <= k else (k, j)
        left = W[lo] if lo == hi else W[lo] @ T[lo - 1][hi - 1]  # ⁰T_{lo-1} Q_lo ˡᵒ⁻¹T_{hi-1}
        return _q_right(left, prismatic[hi - 1], zero) @ T[hi - 1][i]

    # D_ik, h_ikm, c_i
    tau = np.empty(n, dtype=object if tally is not None else float)
    U2_all = {
        (j, k, m): U2(j, k, m) for j in range(1, n + 1) for k in range(1, j + 1) for m in range(1, j + 1)
    }
    for i in range(1, n + 1):
        acc = None
        for k in range(1, n + 1):
            D_ik = None
            for j in range(max(i, k), n + 1):
                term = _trace_abt(U[j][k] @ Jps[j - 1], U[j][i])
                D_ik = term if D_ik is None else D_ik + term
            x = D_ik * qdd[k - 1]
            acc = x if acc is None else acc + x
        h_i = None
        for k in range(1, n + 1):
            for m in range(1, n + 1):
                h_ikm = None
                for j in range(max(i, k, m), n + 1):
                    term = _trace_abt(U2_all[(j, k, m)] @ Jps[j - 1], U[j][i])
                    h_ikm = term if h_ikm is None else h_ikm + term
                x = h_ikm * qd[k - 1] * qd[m - 1]
                h_i = x if h_i is None else h_i + x
        c_i = None
        for j in range(i, n + 1):
            term = -(mass[j - 1] * (gt @ (U[j][i] @ rbar[j - 1])))
            c_i = term if c_i is None else c_i + term
        tau[i - 1] = acc + h_i + c_i
    if robot.armature.any():
        tau = tau + arr(robot.armature) * qdd
    return values(tau)


def count_lagrange(robot: Robot, q, qd, qdd, *, gravity=None) -> CountedRun:
    """Run :func:`lagrange_uicker_kahn` on :class:`Counted` scalars."""
    t = Tally()
    tau = lagrange_uicker_kahn(robot, q, qd, qdd, gravity=gravity, tally=t)
    return CountedRun(tau, t)


# ---------------------------------------------------------------------------------------------
# the comparison table


def lecture_newton_euler(n: int) -> dict[str, int]:
    """The lecture's count for Newton–Euler: 126n − 99 multiplications, 106n − 92 additions."""
    return {"mul": 126 * n - 99, "add": 106 * n - 92}


def lecture_lagrange(n: int) -> dict[str, int]:
    """The lecture's count for Lagrange (Uicker–Kahn): 32n⁴ + 86n³ + 171n² + 53n − 128
    multiplications, 25n⁴ + 66n³ + 129n² + 42n − 96 additions."""
    return {
        "mul": 32 * n**4 + 86 * n**3 + 171 * n**2 + 53 * n - 128,
        "add": 25 * n**4 + 66 * n**3 + 129 * n**2 + 42 * n - 96,
    }


def spatial_arm(n: int) -> Robot:
    """The test robot for general n: n revolute joints, standard DH with α alternating +90°/−90°,
    a_i = 0.3…0.34 m, d_i = 0.1 + 0.01 i m, masses 3 − 0.2 i kg, centres of mass off the axes and
    full inertia tensors (kg·m²), gravity (0, 0, −9.81) m/s² in {0}."""
    if not 1 <= n <= 64:
        raise ValueError(f"n must be 1 … 64, got {n}")
    links = []
    for i in range(n):
        a = 0.3 + 0.02 * (i % 3)
        m = 3.0 - 0.2 * (i % 12)
        links.append(
            {
                "joint": "revolute",
                "a": a,
                "alpha": math.pi / 2 if i % 2 == 0 else -math.pi / 2,
                "d": 0.1 + 0.01 * i,
                "theta": 0.0,
                "mass": m,
                "com": [-a / 2, 0.01, 0.02],
                "inertia": [
                    [0.02 * m, 0.001, -0.0005],
                    [0.001, 0.03 * m, 0.0008],
                    [-0.0005, 0.0008, 0.025 * m],
                ],
            }
        )
    return robot_from_dh(
        {"id": f"spatial-{n}r", "name": f"Spatial {n}R arm", "links": links, "gravity": [0.0, 0.0, -9.81]}
    )


def _best_time(fn: Callable[[], object], repeat: int) -> float:
    best = math.inf
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t0)
    return best


def count_row(n: int, *, seed: int = 0, timing: bool = True) -> dict:
    """One row of ``/api/opcounts`` for the spatial n-joint arm: counts of both methods, the
    lecture's formulas, the largest |τ| difference of each counted run against its oracle
    (Newton–Euler: the compiled kernel; Lagrange: pinocchio's rnea), and run times in seconds of
    the uncounted float runs (best of a few)."""
    robot = spatial_arm(n)
    rng = np.random.default_rng(seed)
    q, qd, qdd = rng.uniform(-1.0, 1.0, (3, n))
    ne = count_newton_euler(robot, q, qd, qdd)
    la = count_lagrange(robot, q, qd, qdd)
    model = robot.pin_model
    data = model.createData()
    tau_pin = pin.rnea(model, data, q, qd, qdd).copy()
    tau_ne = _ne.newton_euler_tau(robot, q, qd, qdd)
    row = {
        "n": n,
        "newton_euler": ne.tally.as_dict(),
        "lagrange": la.tally.as_dict(),
        "lecture": {"newton_euler": lecture_newton_euler(n), "lagrange": lecture_lagrange(n)},
        "trig": {"newton_euler": ne.tally.trig, "lagrange": la.tally.trig},
        "check": {
            "newton_euler_vs_kernel": float(np.max(np.abs(ne.tau - tau_ne))),
            "lagrange_vs_pinocchio": float(np.max(np.abs(la.tau - tau_pin))),
        },
    }
    if timing:
        row["seconds"] = {
            "newton_euler": _best_time(lambda: _ne.newton_euler_tau(robot, q, qd, qdd), 20),
            "lagrange": _best_time(lambda: lagrange_uicker_kahn(robot, q, qd, qdd), 2 if n > 8 else 5),
            "pinocchio_rnea": _best_time(lambda: pin.rnea(model, data, q, qd, qdd), 20),
        }
    return row


_ROWS: dict[int, dict] = {}
_ROWS_LOCK = threading.Lock()


def opcount_table(n_max: int = 12) -> list[dict]:
    """Rows for n = 1 … n_max (the ``/api/opcounts`` response), computed once per n and cached
    (counting the Lagrange run for n = 12 takes about a second)."""
    if not 1 <= n_max <= 16:
        raise ValueError(f"n_max must be 1 … 16, got {n_max}")
    out = []
    for n in range(1, n_max + 1):
        with _ROWS_LOCK:
            row = _ROWS.get(n)
            if row is None:
                row = _ROWS[n] = count_row(n)
        out.append(row)
    return out
