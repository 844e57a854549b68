"""pinocchio as the oracle for URDF robots: the *full* model built by pinocchio from the original URDF
text (continuous joints as RUBX/RUBY/RUBZ or unbounded-unaligned, mimic tags ignored, every branch
present), with the locked joints at their locked values and at rest. The chain's rows of rnea and the
chain's block of crba must equal what the app computes on its reduced, lecture-form model."""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from app.dynamics.decomposition import mass_matrix
from app.dynamics.newton_euler import newton_euler


def _set(model, q, jid, value):
    jm = model.joints[jid]
    if jm.nq == 2:  # unbounded revolute: (cos θ, sin θ)
        q[jm.idx_q : jm.idx_q + 2] = np.cos(value), np.sin(value)
    else:
        q[jm.idx_q] = value


def oracle_gap(robot, xml: str, states: int = 2, seed: int = 0) -> float:
    """Largest |τ_app − τ_pin| and |M_app − M_pin| (N·m, kg·m²) over ``states`` seeded random states;
    τ_app is the lecture's Newton–Euler, M_app the columns of that recursion and the app's M(q)."""
    full = pin.buildModelFromXML(xml)
    data = full.createData()
    rng = np.random.default_rng(seed)
    n = robot.dof
    ids = [full.getJointId(j.name) for j in robot.joints]
    vidx = [full.joints[j].idx_v for j in ids]
    worst = 0.0
    for _ in range(states):
        lo, hi = robot.lower, robot.upper
        q = lo + (hi - lo) * rng.random(n)
        qd, qdd = rng.standard_normal(n), rng.standard_normal(n)
        qf = pin.neutral(full)
        for jname, val in robot.meta.get("locked", {}).items():
            _set(full, qf, full.getJointId(jname), val)
        vf, af = np.zeros(full.nv), np.zeros(full.nv)
        for k, jid in enumerate(ids):
            _set(full, qf, jid, q[k])
            vf[vidx[k]], af[vidx[k]] = qd[k], qdd[k]
        tau_pin = pin.rnea(full, data, qf, vf, af)[vidx]
        M_pin = pin.crba(full, data, qf)
        M_pin = (np.triu(M_pin) + np.triu(M_pin, 1).T)[np.ix_(vidx, vidx)]
        tau = newton_euler(robot, q, qd, qdd).tau
        zero = np.zeros(n)
        M_ne = np.column_stack(
            [newton_euler(robot, q, zero, np.eye(n)[k], gravity=np.zeros(3)).tau for k in range(n)]
        )
        scale = max(1.0, float(np.abs(tau_pin).max()), float(np.abs(M_pin).max()))
        worst = max(
            worst,
            float(np.abs(tau - tau_pin).max()) / scale,
            float(np.abs(M_ne - M_pin).max()) / scale,
            float(np.abs(mass_matrix(robot, q) - M_pin).max()) / scale,
        )
    return worst
