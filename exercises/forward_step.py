"""Programming exercise: one step of the Newton–Euler forward pass ("äußere Iteration"), link i → i+1.

Given everything of link i (in frame {i}) and the geometry of joint i+1, compute everything of link i+1,
expressed in frame {i+1}. Arguments (numpy arrays of shape (3,) or (3, 3), SI units):

* ``joint``  — "revolute" or "prismatic" (the type of joint i+1)
* ``R``      — ⁱ_{i+1}R, the rotation from {i+1} to {i}; so ⁱ⁺¹_iR = R.T
* ``u_next`` — ⁱu_{i+1}, from origin i to origin i+1, in {i} (m)
* ``e_z``    — ⁱe_zi, the axis of joint i+1, in {i}
* ``qd``, ``qdd`` — θ̇_{i+1}, θ̈_{i+1} (rad/s, rad/s²) or ḋ_{i+1}, d̈_{i+1} (m/s, m/s²)
* ``omega``, ``omegad``, ``vd`` — ⁱω_i, ⁱω̇_i, ⁱv̇_i of link i in {i} (for i = 0: zeros and ⁰v̇_0 = −⁰g)
* ``u_c``    — ⁱ⁺¹u_C{i+1}, from origin i+1 to the centre of mass of link i+1, in {i+1} (m)
* ``m``, ``I_c`` — mass (kg) and ᶜI (kg·m², axes of {i+1}) of link i+1

Return a dict with the keys ``omega``, ``omegad``, ``vd``, ``vd_c``, ``f_c``, ``n_c``: ⁱ⁺¹ω_{i+1},
ⁱ⁺¹ω̇_{i+1}, ⁱ⁺¹v̇_{i+1}, ⁱ⁺¹v̇_C{i+1}, ⁱ⁺¹f_C{i+1}, ⁱ⁺¹n_C{i+1} (rad/s, rad/s², m/s², m/s², N, N·m).

Check:  python -m app check forward-step exercises/forward_step.py
"""

import numpy as np


def forward_step(joint, R, u_next, e_z, qd, qdd, omega, omegad, vd, u_c, m, I_c) -> dict:
    raise NotImplementedError("one step of the forward pass")
