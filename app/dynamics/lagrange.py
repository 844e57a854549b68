"""Symbolic Lagrange dynamics (sympy) for standard-DH robots with at most three joints.

The lecture ("Robotermodellierung IV", Methode nach Lagrange)::

    τ_i = d/dt ∂l/∂θ̇_i − ∂l/∂θ_i,      l(θ, θ̇) = e_kin(θ, θ̇) − e_pot(θ)
    e_kin = Σ_i e_kin,i,   e_kin,i = ½ m_i ⁰v_Ciᵀ ⁰v_Ci  +  ½ ⁱω_iᵀ ᶜⁱI ⁱω_i      (linear + rotational part)
    e_kin = ½ θ̇ᵀ M(θ) θ̇
    e_pot = Σ_i e_pot,i,   e_pot,i = −m_i ⁰gᵀ ⁰u_Ci                                (e_pot,ref,i = 0 here)

and the equation of motion in the lecture's form (8.1), without friction::

    τ = M(θ)·θ̈ + n(θ, θ̇) + g(θ),   n = C(θ, θ̇)·θ̇,   g = ∂e_pot/∂θ
    C_ij = Σ_k Γ_ijk θ̇_k,   Γ_ijk = ½ (∂M_ij/∂θ_k + ∂M_ik/∂θ_j − ∂M_jk/∂θ_i)    (Christoffel symbols)

(The slide writes "Für die Bewegungsgleichung mit Drehmoment-Vektor Q gilt" — the Q is a stray
symbol; the vector on both sides is τ.)

Frames and units: ⁰u_Ci is the centre of mass of link i in the base frame {0} (m), ⁰v_Ci = d/dt ⁰u_Ci
(m/s, in {0}), ⁱω_i the angular velocity of link i in its own DH frame {i} (rad/s), ᶜⁱI the inertia
tensor about the centre of mass with the axes of {i} (kg·m²), ⁰g the gravitational acceleration in {0}
(m/s²). Energies in J, τ in N·m (revolute) or N (prismatic). The joint variable θ_i is an angle (rad)
for a revolute joint and a length along ⁱ⁻¹e_z (m) for a prismatic one (the lecture: "Drehwinkel oder
Translationsweg").

How it is derived (numbers in, θ, θ̇, θ̈ as symbols): the DH table's numbers become exact rationals
(and multiples of π for angles), ⁰T_i is the product of the DH matrices, ⁰v_Ci = J_v,i θ̇ with
J_v,i = ∂⁰u_Ci/∂θ and ⁱω_i = J_ω,i θ̇ (J_ω,i: column j is ⁱe_z(j-1) for revolute joints j ≤ i), so
e_kin,i = ½ θ̇ᵀ(m_i J_v,iᵀJ_v,i + J_ω,iᵀ ᶜⁱI J_ω,i)θ̇. τ is computed literally from the Euler–Lagrange
equation above (d/dt by the chain rule, Σ_j ∂/∂θ_j·θ̇_j + ∂/∂θ̇_j·θ̈_j); M, C, n, g separately; the
tests check τ = Mθ̈ + n + g against the Newton–Euler recursion and pinocchio.

Simplification: the derivation runs in the polynomial ring Q[cos θ_i, sin θ_i, …, θ̇, θ̈] modulo
cos² + sin² = 1 (:mod:`.trig_ring`), whose normal form is canonical, so all cancellations happen
exactly and fast (no ``trigsimp``: with it a spatial 3-joint arm took ~20–90 s; this way the first
derivation of a 3-joint robot, lambdify included, takes ~0.2–0.7 s).

Optional symbolic parameters (``symbolic=True``): a_i, d_i, m_i and the magnitude g become symbols
(see :mod:`.lagrange_table`). LaTeX and sympy strings of the result: :mod:`app.explain.lagrange_tex`.

Joint armature (reflected rotor inertia, zero unless a motor model is on) is added to M's diagonal,
as in :func:`.newton_euler.newton_euler` and pinocchio's crba. Friction Rθ̇ is not part of the
Lagrangian (add it yourself, see :mod:`.decomposition`).
"""

from __future__ import annotations

import math
import threading
import time
from collections import OrderedDict
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np
import sympy as sp

from .chain import ModelError, Robot
from .lagrange_table import read_dh_table
from .trig_ring import TrigRing

#: The largest robot the symbolic derivation accepts (the expressions grow like O(n⁴)).
MAX_SYMBOLIC_DOF = 3


class LagrangeUnsupported(ModelError):
    """The symbolic Lagrange derivation cannot be done for this robot (too many joints, or not DH)."""


@dataclass(frozen=True)
class LinkTerms:
    """Link i's share of the Lagrangian (i = 1 … n), as sympy expressions.

    ``u_c``: ⁰u_Ci (m, in {0}); ``omega``: ⁱω_i (rad/s, in {i}); ``J_v``: ∂⁰u_Ci/∂θ (3×n);
    ``J_omega``: ⁱω_i = J_omega·θ̇ (3×n); ``e_kin_lin`` = ½ m ⁰v_Ciᵀ⁰v_Ci, ``e_kin_rot`` =
    ½ ⁱω_iᵀ ᶜⁱI ⁱω_i, ``e_pot`` = −m ⁰gᵀ⁰u_Ci (J).
    """

    u_c: sp.Matrix
    omega: sp.Matrix
    J_v: sp.Matrix
    J_omega: sp.Matrix
    e_kin_lin: sp.Expr
    e_kin_rot: sp.Expr
    e_pot: sp.Expr

    @property
    def e_kin(self) -> sp.Expr:
        return self.e_kin_lin + self.e_kin_rot


@dataclass(frozen=True)
class LagrangeEvaluation:
    """The derived model evaluated at one state (numpy arrays; N·m or N; M in kg·m², kg·m, kg)."""

    tau: np.ndarray
    mass_matrix: np.ndarray
    coriolis_matrix: np.ndarray
    coriolis: np.ndarray
    gravity: np.ndarray
    e_kin: float
    e_pot: float


@dataclass(frozen=True)
class LagrangeModel:
    """The symbolic equations of motion of one robot (see the module docstring for the notation).

    ``theta``, ``dtheta``, ``ddtheta``: the state symbols θ_i, θ̇_i, θ̈_i (sympy names ``theta1``,
    ``dtheta1``, ``ddtheta1``, …); ``params``: symbolic parameters and their robot values
    (empty unless ``symbolic=True``). ``M`` (n×n), ``C`` (n×n), ``n``, ``g``, ``tau`` (n×1).
    """

    robot_id: str
    dof: int
    theta: tuple[sp.Symbol, ...]
    dtheta: tuple[sp.Symbol, ...]
    ddtheta: tuple[sp.Symbol, ...]
    params: dict[sp.Symbol, float]
    links: tuple[LinkTerms, ...]
    e_kin: sp.Expr
    e_pot: sp.Expr
    M: sp.Matrix
    C: sp.Matrix
    n: sp.Matrix
    g: sp.Matrix
    tau: sp.Matrix
    derivation_seconds: float
    _numeric: object = field(default=None, repr=False, compare=False)

    # -- output -------------------------------------------------------------------------------
    def expressions(self) -> dict[str, sp.Basic]:
        """Every expression by key: e_kin, e_pot, M, C, n, g, tau and per link
        e_kin_lin_i, e_kin_rot_i, e_kin_i, e_pot_i, u_c_i (⁰u_Ci), omega_i (ⁱω_i), i = 1 … n."""
        out: dict[str, sp.Basic] = {
            "e_kin": self.e_kin,
            "e_pot": self.e_pot,
            "M": self.M,
            "C": self.C,
            "n": self.n,
            "g": self.g,
            "tau": self.tau,
        }
        for i, lk in enumerate(self.links, start=1):
            out[f"e_kin_lin_{i}"] = lk.e_kin_lin
            out[f"e_kin_rot_{i}"] = lk.e_kin_rot
            out[f"e_kin_{i}"] = lk.e_kin
            out[f"e_pot_{i}"] = lk.e_pot
            out[f"u_c_{i}"] = lk.u_c
            out[f"omega_{i}"] = lk.omega
        return out

    # -- numbers ------------------------------------------------------------------------------
    def evaluate(
        self,
        q: Sequence[float],
        qd: Sequence[float],
        qdd: Sequence[float] | None = None,
        params: dict[str, float] | None = None,
    ) -> LagrangeEvaluation:
        """The expressions at a state (q in rad or m, q̇, q̈), by ``lambdify`` with numpy.

        ``params`` overrides symbolic parameter values by name (``{"m1": 2.0}``); ignored unless the
        model was derived with ``symbolic=True``.
        """
        n = self.dof
        q = np.asarray(q, dtype=float).reshape(n)
        qd = np.asarray(qd, dtype=float).reshape(n)
        qdd = np.zeros(n) if qdd is None else np.asarray(qdd, dtype=float).reshape(n)
        values = {str(s): v for s, v in self.params.items()}
        if params:
            unknown = set(params) - set(values)
            if unknown:
                raise ValueError(f"unknown parameters {sorted(unknown)}; this model has {sorted(values)}")
            values.update({k: float(v) for k, v in params.items()})
        p = [values[str(s)] for s in self.params]
        M, C, nv, g, tau, ek, ep = self._numeric(q, qd, qdd, p)
        return LagrangeEvaluation(
            tau=np.asarray(tau, dtype=float).reshape(n),
            mass_matrix=np.asarray(M, dtype=float).reshape(n, n),
            coriolis_matrix=np.asarray(C, dtype=float).reshape(n, n),
            coriolis=np.asarray(nv, dtype=float).reshape(n),
            gravity=np.asarray(g, dtype=float).reshape(n),
            e_kin=float(ek),
            e_pot=float(ep),
        )


# ---------------------------------------------------------------------------------------------
# derivation


def check_supported(robot: Robot) -> None:
    """Raise :class:`LagrangeUnsupported` (a ValueError) unless ``robot`` is a DH robot with ≤ 3 joints."""
    if robot.source != "dh" or not robot.dh:
        raise LagrangeUnsupported(
            f"robot '{robot.id}' is a {robot.source.upper()} robot; the symbolic Lagrange derivation "
            "needs a standard-DH table (use Newton–Euler or the pinocchio decomposition for it)"
        )
    if robot.dof > MAX_SYMBOLIC_DOF:
        raise LagrangeUnsupported(
            f"robot '{robot.id}' has {robot.dof} joints; the symbolic Lagrange derivation is limited to "
            f"{MAX_SYMBOLIC_DOF} joints (its expressions grow like O(n⁴)); use Newton–Euler instead"
        )
    for i, joint in enumerate(robot.joints, start=1):
        if not np.allclose(joint.axis, [0.0, 0.0, 1.0]):
            raise LagrangeUnsupported(f"joint {i} of '{robot.id}' does not move along ⁱ⁻¹e_z (not DH)")


def _derive(robot: Robot, gravity: np.ndarray, symbolic: bool) -> LagrangeModel:
    t0 = time.perf_counter()
    n = robot.dof
    th = tuple(sp.Symbol(f"theta{i}", real=True) for i in range(1, n + 1))
    dth = tuple(sp.Symbol(f"dtheta{i}", real=True) for i in range(1, n + 1))
    ddth = tuple(sp.Symbol(f"ddtheta{i}", real=True) for i in range(1, n + 1))
    table = read_dh_table(robot, th, gravity, symbolic)
    trig = [s for p in table.pairs for s in (p.c, p.s)]
    gens = [*trig, *table.prismatic_gens, *table.params, *dth, *ddth]
    # joints i, i+1 with parallel axes (α_i = 0 or π) are where c_i c_j − s_i s_j = c_ij appears
    parallel = any(abs(math.sin(row["alpha"])) < 1e-12 for row in robot.dh[:-1])
    alg = TrigRing(gens, table.pairs, table.joint_gens, combine_angles=parallel)
    ring = alg.ring

    def el(x):  # a sympy number/symbol expression as a ring element
        return ring.from_expr(sp.sympify(x)) if not sp.sympify(x).is_Rational else ring(x)

    E = alg.elem
    qd = [E[s] for s in dth]
    qdd = [E[s] for s in ddth]
    g_vec = [el(x) for x in table.rows[-1]["gravity"]]
    half = ring(sp.Rational(1, 2))

    T = [[ring(int(r == c)) for c in range(4)] for r in range(4)]
    z_cols: list[list] = []  # ⁰e_z(j-1) for revolute j, zero for prismatic j
    M = [[ring.zero] * n for _ in range(n)]
    lag_kin = ring.zero
    link_polys = []
    for i in range(n):
        row = table.rows[i]
        z_cols.append([T[r][2] for r in range(3)] if row["revolute"] else [ring.zero] * 3)
        T = alg.matmul(T, [[el(x) for x in r] for r in row["A"]])
        m = el(row["m"])
        u_local = [el(x) for x in row["u_c"]]
        u_c = [alg.reduce(sum((T[r][k] * u_local[k] for k in range(3)), T[r][3])) for r in range(3)]
        J_v = [[alg.d_theta(u_c[r], j) for j in range(n)] for r in range(3)]
        # ⁱω_i = ⁰R_iᵀ Σ_j θ̇_j ⁰e_z(j-1): J_ω,i column j = ⁰R_iᵀ ⁰e_z(j-1) (j ≤ i, revolute)
        J_w = [
            [
                alg.reduce(sum((T[k][r] * z_cols[j][k] for k in range(3)), ring.zero))
                if j <= i
                else ring.zero
                for j in range(n)
            ]
            for r in range(3)
        ]
        I_c = [[el(x) for x in r] for r in row["I_c"]]
        v_c = [sum((J_v[r][j] * qd[j] for j in range(n)), ring.zero) for r in range(3)]
        omega = [sum((J_w[r][j] * qd[j] for j in range(n)), ring.zero) for r in range(3)]
        e_lin = alg.reduce(half * m * sum((v * v for v in v_c), ring.zero))
        I_w = [sum((I_c[r][k] * omega[k] for k in range(3)), ring.zero) for r in range(3)]
        e_rot = alg.reduce(half * sum((omega[r] * I_w[r] for r in range(3)), ring.zero))
        e_pot = alg.reduce(-m * sum((g_vec[r] * u_c[r] for r in range(3)), ring.zero))
        for j in range(n):
            for k in range(n):
                lin = sum((J_v[r][j] * J_v[r][k] for r in range(3)), ring.zero) * m
                rot = sum((J_w[r][j] * I_c[r][s] * J_w[s][k] for r in range(3) for s in range(3)), ring.zero)
                M[j][k] = alg.reduce(M[j][k] + lin + rot)
        lag_kin += e_lin + e_rot
        link_polys.append((u_c, omega, J_v, J_w, e_lin, e_rot, e_pot))
    for i in range(n):
        arm = el(table.rows[i]["armature"])
        M[i][i] += arm
        lag_kin += half * arm * qd[i] ** 2
    e_pot = sum((lp[6] for lp in link_polys), ring.zero)
    e_kin = alg.reduce(half * sum((qd[j] * M[j][k] * qd[k] for j in range(n) for k in range(n)), ring.zero))
    g = [alg.d_theta(e_pot, i) for i in range(n)]
    dM = [[[alg.d_theta(M[i][j], k) for k in range(n)] for j in range(n)] for i in range(n)]
    C = [
        [
            alg.reduce(
                half * sum(((dM[i][j][k] + dM[i][k][j] - dM[j][k][i]) * qd[k] for k in range(n)), ring.zero)
            )
            for j in range(n)
        ]
        for i in range(n)
    ]
    nvec = [alg.reduce(sum((C[i][j] * qd[j] for j in range(n)), ring.zero)) for i in range(n)]
    # τ = d/dt ∂l/∂θ̇ − ∂l/∂θ, literally, from the per-link energies (d/dt by the chain rule)
    lag = lag_kin - e_pot
    tau = []
    for i in range(n):
        p_i = lag.diff(qd[i])
        ddt = sum((alg.d_theta(p_i, j) * qd[j] + p_i.diff(qd[j]) * qdd[j] for j in range(n)), ring.zero)
        tau.append(alg.reduce(ddt - alg.d_theta(lag, i)))

    # back to sympy expressions (simplified for display, grouped in θ̇, θ̈)
    vel = (*ddth, *dth)

    def mat(rows_, group=(), simplify=True):
        return sp.Matrix([[alg.to_expr(x, group, simplify=simplify) for x in r] for r in rows_])

    # e_pot,ref,i (slide "Potentielle Energie"): a constant such that e_pot,i ≥ 0 for every θ:
    # m_i·|⁰g|·r_i with r_i ≥ |⁰u_Ci| (the lengths from the base origin to C_i along the chain); for a
    # planar arm r_i is its reach, so e_pot,i = 0 where C_i is lowest.
    g_norm = sp.sqrt(sum((sp.sympify(x) ** 2 for x in table.rows[-1]["gravity"]), sp.Integer(0)))
    refs, along = [], sp.Integer(0)
    for i in range(n):
        step, to_c = table.rows[i]["reach"]
        refs.append(sp.simplify(table.rows[i]["m"] * g_norm * (along + to_c)))
        along += step
    links = []
    for (u_c, omega, J_v, J_w, e_lin, e_rot, e_pot_i), ref_i in zip(link_polys, refs, strict=True):
        links.append(
            LinkTerms(
                u_c=mat([[x] for x in u_c]),
                omega=mat([[x] for x in omega], dth),
                J_v=mat(J_v, simplify=False),
                J_omega=mat(J_w, simplify=False),
                e_kin_lin=alg.to_expr(e_lin, dth),
                e_kin_rot=alg.to_expr(e_rot, dth),
                e_pot=alg.to_expr(e_pot_i) + ref_i,
            )
        )
    M_e = mat(M)
    C_e = mat(C, dth)
    n_e = mat([[x] for x in nvec], dth)
    g_e = mat([[x] for x in g])
    tau_e = mat([[x] for x in tau], vel)
    e_kin_e = alg.to_expr(e_kin, dth)
    e_pot_e = alg.to_expr(e_pot) + sum(refs, sp.Integer(0))
    params = dict(table.params)
    fn = sp.lambdify(
        [list(th), list(dth), list(ddth), list(params)],
        [M_e, C_e, n_e, g_e, tau_e, e_kin_e, e_pot_e],
        modules="numpy",
        cse=True,
    )
    return LagrangeModel(
        robot_id=robot.id,
        dof=n,
        theta=th,
        dtheta=dth,
        ddtheta=ddth,
        params=params,
        links=tuple(links),
        e_kin=e_kin_e,
        e_pot=e_pot_e,
        M=M_e,
        C=C_e,
        n=n_e,
        g=g_e,
        tau=tau_e,
        derivation_seconds=time.perf_counter() - t0,
        _numeric=fn,
    )


# ---------------------------------------------------------------------------------------------
# cache and public entry points


def _fingerprint(robot: Robot, gravity: np.ndarray, symbolic: bool) -> tuple:
    """Everything the derivation depends on (so that a user robot reusing an id is derived anew)."""
    rows = tuple((r["joint"], r["a"], r["alpha"], r["d"], r["theta"]) for r in robot.dh or ())
    inertials = tuple(
        (lk.mass, *np.asarray(lk.u_c, float).tolist(), *np.asarray(lk.I_c, float).ravel().tolist())
        for lk in robot.links
    )
    return (
        robot.id,
        rows,
        inertials,
        tuple(robot.armature.tolist()),
        tuple(robot.T_base.ravel().tolist()),
        tuple(np.asarray(gravity, float).tolist()),
        symbolic,
    )


class _Cache:
    """Derived models by fingerprint (LRU, bounded); one lock per key so a slow derivation of one
    robot does not block the others and is done once."""

    def __init__(self, size: int = 32):
        self._size = size
        self._items: OrderedDict[tuple, LagrangeModel] = OrderedDict()
        self._locks: dict[tuple, threading.Lock] = {}
        self._lock = threading.Lock()

    def get(self, key: tuple, build) -> LagrangeModel:
        with self._lock:
            if key in self._items:
                self._items.move_to_end(key)
                return self._items[key]
            key_lock = self._locks.setdefault(key, threading.Lock())
        with key_lock:
            with self._lock:
                if key in self._items:
                    return self._items[key]
            model = build()
            with self._lock:
                self._items[key] = model
                self._locks.pop(key, None)
                while len(self._items) > self._size:
                    self._items.popitem(last=False)
            return model

    def clear(self) -> None:
        with self._lock:
            self._items.clear()


_CACHE = _Cache()


def derive(
    robot: Robot, *, gravity: Sequence[float] | None = None, symbolic: bool = False, cache: bool = True
) -> LagrangeModel:
    """The symbolic Lagrange model of ``robot`` (cached per robot id, parameters and gravity).

    ``gravity``: gravitational acceleration in the root frame (m/s²; default the robot's own).
    ``symbolic=True`` keeps a_i, d_i, m_i and g as symbols (see the module docstring).
    Raises :class:`LagrangeUnsupported` for URDF robots and robots with more than three joints.
    """
    check_supported(robot)
    g = robot.gravity if gravity is None else np.asarray(gravity, dtype=float)
    if g.shape != (3,) or not np.all(np.isfinite(g)):
        raise ValueError(f"gravity must be 3 finite numbers (m/s²), got {gravity!r}")
    if not cache:
        return _derive(robot, g, symbolic)
    return _CACHE.get(_fingerprint(robot, g, symbolic), lambda: _derive(robot, g, symbolic))
