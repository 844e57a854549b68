"""Small formulas of the lecture that the dynamics core does not need on their own.

* :func:`moving_frame_terms` — "Linearbeschleunigung", the acceleration of a point q given in a frame B
  that turns about z_A (the lecture's general case, frames without shared origins)::

      ᴬv̇_q = ᴬv̇_OB + ᴬ_BR·ᴮv̇_q + 2·(ᴬω_B × ᴬ_BR·ᴮv_q) + ᴬω̇_B × ᴬ_BR·ᴮq + ᴬω_B × (ᴬω_B × ᴬ_BR·ᴮq)

* :func:`euler_moment` — Euler's equation for one body, n_C = ᶜI·ω̇ + ω × ᶜI·ω (the same line as in
  :mod:`app.dynamics.newton_euler`; the tests check the two agree),
* :func:`lecture_operation_counts` — the lecture's multiplication/addition counts ("Effizienz der
  Ansätze").

Units: m, m/s, m/s², rad, rad/s, rad/s², kg·m², N·m.
"""

from __future__ import annotations

import numpy as np

from app.dynamics.chain import rot_z


def moving_frame_terms(*, phi: float, omega: float, omegad: float, q_b, v_b, a_b, a_origin) -> dict:
    """The five terms of ᴬv̇_q (m/s², in frame A) for B turned by ``phi`` about z_A.

    ``omega``, ``omegad``: ᴬω_B = omega·e_z, ᴬω̇_B = omegad·e_z (rad/s, rad/s²); ``q_b``, ``v_b``, ``a_b``:
    ᴮq, ᴮv_q, ᴮv̇_q (m, m/s, m/s², in B); ``a_origin``: ᴬv̇_OB (m/s², in A).
    Returns ``origin``, ``relative`` (ᴬ_BR·ᴮv̇_q), ``coriolis`` (2ω × R·ᴮv_q), ``euler`` (ω̇ × R·ᴮq),
    ``centripetal`` (ω × (ω × R·ᴮq)) and their sum ``total``.

    >>> t = moving_frame_terms(phi=0.0, omega=2.0, omegad=0.0, q_b=[1, 0, 0], v_b=[0.5, 0, 0],
    ...                        a_b=[0, 0, 0], a_origin=[0, 0, 0])
    >>> print(t["coriolis"], t["centripetal"])
    [0. 2. 0.] [-4.  0.  0.]
    """
    R = rot_z(float(phi))
    w = np.array([0.0, 0.0, float(omega)])
    wd = np.array([0.0, 0.0, float(omegad)])
    q = R @ np.asarray(q_b, dtype=float)
    v = R @ np.asarray(v_b, dtype=float)
    terms = {
        "origin": np.asarray(a_origin, dtype=float) + 0.0,
        "relative": R @ np.asarray(a_b, dtype=float),
        "coriolis": 2.0 * np.cross(w, v),
        "euler": np.cross(wd, q),
        "centripetal": np.cross(w, np.cross(w, q)),
    }
    terms = {k: v + 0.0 for k, v in terms.items()}
    terms["total"] = sum(terms.values())
    return terms


def euler_moment(I_c, omega, omegad) -> np.ndarray:
    """Euler's equation: n_C = ᶜI·ω̇ + ω × ᶜI·ω (N·m), with ᶜI (kg·m²), ω (rad/s), ω̇ (rad/s²) in one frame."""
    I_c = np.asarray(I_c, dtype=float)
    w = np.asarray(omega, dtype=float)
    return I_c @ np.asarray(omegad, dtype=float) + np.cross(w, I_c @ w)


def lecture_operation_counts(n: int) -> dict[str, int]:
    """The lecture's counts for n joints: Newton–Euler 126n − 99 multiplications, 106n − 92 additions;
    Lagrange 32n⁴ + 86n³ + 171n² + 53n − 128 and 25n⁴ + 66n³ + 129n² + 42n − 96.

    >>> lecture_operation_counts(6)["lagrange_mul"] // lecture_operation_counts(6)["ne_mul"]
    101
    """
    n = int(n)
    if n < 1:
        raise ValueError(f"n (number of joints) must be ≥ 1, got {n}")
    return {
        "ne_mul": 126 * n - 99,
        "ne_add": 106 * n - 92,
        "lagrange_mul": 32 * n**4 + 86 * n**3 + 171 * n**2 + 53 * n - 128,
        "lagrange_add": 25 * n**4 + 66 * n**3 + 129 * n**2 + 42 * n - 96,
    }
