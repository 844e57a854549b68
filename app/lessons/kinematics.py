"""Small formulas of the lecture that the dynamics core does not need on their own.

* :func:`moving_frame_terms` — "Linearbeschleunigung", the acceleration of a point q given in a frame B
  that turns about z_A (the lecture's general case, frames without shared origins)::

      ᴬv̇_q = ᴬv̇_OB + ᴬ_BR·ᴮv̇_q + 2·(ᴬω_B × ᴬ_BR·ᴮv_q) + ᴬω̇_B × ᴬ_BR·ᴮq + ᴬω_B × (ᴬω_B × ᴬ_BR·ᴮq)

* :func:`euler_moment` — Euler's equation for one body, n_C = ᶜI·ω̇ + ω × ᶜI·ω (the same line as in
  :mod:`app.dynamics.newton_euler`; the tests check the two agree),
* :func:`lecture_operation_counts` — the lecture's multiplication/addition counts ("Effizienz der
  Ansätze") from :mod:`app.dynamics.opcounts`, under the lessons' names.

Units: m, m/s, m/s², rad, rad/s, rad/s², kg·m², N·m.
"""

from __future__ import annotations

import numpy as np

from app.dynamics.chain import rot_z
from app.dynamics.opcounts import lecture_lagrange, lecture_newton_euler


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
    """The lecture's counts for n joints (the formulas are :func:`app.dynamics.opcounts.lecture_newton_euler`
    and :func:`~app.dynamics.opcounts.lecture_lagrange`) under the names the lessons use: ``ne_mul``,
    ``ne_add``, ``lagrange_mul``, ``lagrange_add``.

    >>> lecture_operation_counts(6)["lagrange_mul"] // lecture_operation_counts(6)["ne_mul"]
    101
    """
    n = int(n)
    if n < 1:
        raise ValueError(f"n (number of joints) must be ≥ 1, got {n}")
    ne, lagrange = lecture_newton_euler(n), lecture_lagrange(n)
    return {
        "ne_mul": ne["mul"],
        "ne_add": ne["add"],
        "lagrange_mul": lagrange["mul"],
        "lagrange_add": lagrange["add"],
    }
