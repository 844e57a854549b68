"""Programming exercise: the whole Newton–Euler recursion ("Newton-Euler: Algo. zur Momentenberechnung").

Implement ``newton_euler(links, q, qd, qdd, g0, f_N=None, n_N=None)`` for a serial arm in standard DH:

* ``links`` — one dict per link i = 1 … n: ``joint`` ("revolute" | "prismatic"), the DH parameters ``a``,
  ``alpha``, ``d``, ``theta`` (m, rad; for a revolute joint θ_i = q_i + theta, for a prismatic joint
  d_i = q_i + d), ``mass`` (kg), ``com`` = ⁱu_Ci (m, in {i}) and ``inertia`` = ᶜⁱI (kg·m², axes of {i})
* ``q``, ``qd``, ``qdd`` — joint positions, velocities, accelerations (arrays of length n)
* ``g0`` — gravity ⁰g in frame {0} (m/s²); gravity enters as the base acceleration ⁰v̇_0 = −⁰g
* ``f_N``, ``n_N`` — force and moment the tool exerts on its environment, in {n} (None = zero)

Return a dict:

* ``"tau"``: [τ_1, …, τ_n] (N·m at revolute joints, N at prismatic ones)
* ``"forward"``: a list of n dicts (links 1 … n), each with ``omega``, ``omegad``, ``vd``, ``vd_c``,
  ``f_c``, ``n_c`` of link i in {i}
* ``"backward"``: a list of n dicts, ``backward[i]`` = {``f``: ⁱf_i, ``n``: ⁱn_i} in {i}, for i = 0 … n−1

The checker compares these step by step in the lecture's order and tells you the first one that differs.
The DH transform is given below (it is chapter VII, not this exercise).

Check:  python -m app check newton-euler exercises/newton_euler.py
"""

import numpy as np


def dh_transform(a: float, alpha: float, d: float, theta: float) -> tuple[np.ndarray, np.ndarray]:
    """ⁱ⁻¹_iT = Rot_z(θ)·Trans_z(d)·Trans_x(a)·Rot_x(α) as (ⁱ⁻¹_iR, ⁱ⁻¹u_i): rotation and origin of {i} in {i-1}."""
    ct, st, ca, sa = np.cos(theta), np.sin(theta), np.cos(alpha), np.sin(alpha)
    R = np.array([[ct, -st * ca, st * sa], [st, ct * ca, -ct * sa], [0.0, sa, ca]])
    p = np.array([a * ct, a * st, d])
    return R, p


def link_transform(link: dict, q_i: float) -> tuple[np.ndarray, np.ndarray]:
    """(ⁱ⁻¹_iR, ⁱ⁻¹u_i) of link i at joint position q_i."""
    if link["joint"] == "revolute":
        return dh_transform(link["a"], link["alpha"], link["d"], link["theta"] + q_i)
    return dh_transform(link["a"], link["alpha"], link["d"] + q_i, link["theta"])


def newton_euler(links, q, qd, qdd, g0, f_N=None, n_N=None) -> dict:
    n = len(links)
    e_z = np.array([0.0, 0.0, 1.0])
    raise NotImplementedError("1. forward pass (links 1 … n), 2. backward pass (i = n-1 … 0)")
