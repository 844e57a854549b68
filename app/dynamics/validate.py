"""Checks on model data and joint states; every failure names the link or quantity and what was expected."""

from __future__ import annotations

import numpy as np

from .chain import ModelError

#: A relative tolerance for symmetry / triangle-inequality checks on inertia tensors.
INERTIA_TOL = 1e-9
MAX_DOF = 64


class StateError(ValueError):
    """A joint state (q, q̇, q̈, τ, gravity, friction, tool load) that cannot be used."""


def check_mass(link_name: str, mass: float, massless: bool = False) -> float:
    """A link's mass in kg: finite and > 0, or exactly 0 where the link is massless by design."""
    try:
        m = float(mass)
    except (TypeError, ValueError):
        raise ModelError(f"link '{link_name}': mass must be a number, got {mass!r}") from None
    if not np.isfinite(m):
        raise ModelError(f"link '{link_name}': mass is not finite ({m})")
    if m < 0:
        raise ModelError(f"link '{link_name}': mass must not be negative, got {m} kg")
    if m == 0 and not massless:
        raise ModelError(
            f"link '{link_name}': mass is missing or zero; give a positive mass in kg "
            "(or mark the link massless by design)"
        )
    return m


def check_inertia(link_name: str, inertia, massless: bool = False) -> np.ndarray:
    """The inertia tensor about the centre of mass, kg·m²: a finite, symmetric, positive
    semi-definite 3×3 matrix whose principal moments satisfy the triangle inequality
    (I1 + I2 ≥ I3 for every ordering).

    A link that is massless by design may carry a pure rotational inertia that no real body has
    (Corke's Puma 560 link 1: I = diag(0, 0.35, 0), the lumped inertia about joint 1): for such links the
    triangle inequality is not required."""
    try:
        I = np.asarray(inertia, dtype=float)
    except (TypeError, ValueError):
        raise ModelError(f"link '{link_name}': inertia tensor must be a 3×3 array of numbers") from None
    if I.shape != (3, 3):
        raise ModelError(f"link '{link_name}': inertia tensor must be 3×3, got shape {I.shape}")
    if not np.all(np.isfinite(I)):
        raise ModelError(f"link '{link_name}': inertia tensor contains NaN or infinity")
    scale = max(float(np.abs(I).max()), 1e-12)
    if not np.allclose(I, I.T, rtol=0, atol=INERTIA_TOL * scale):
        raise ModelError(f"link '{link_name}': inertia tensor is not symmetric: {I.tolist()}")
    I = 0.5 * (I + I.T)
    eig = np.linalg.eigvalsh(I)
    if eig[0] < -INERTIA_TOL * scale:
        raise ModelError(
            f"link '{link_name}': inertia tensor is not positive semi-definite "
            f"(principal moments {np.round(eig, 12).tolist()} kg·m²)"
        )
    a, b, c = eig
    if not massless and a + b < c - INERTIA_TOL * scale:
        raise ModelError(
            f"link '{link_name}': principal moments {np.round(eig, 12).tolist()} kg·m² violate the "
            "triangle inequality I1 + I2 ≥ I3; no real body has this inertia"
        )
    return I


def check_vector(name: str, value, n: int, *, lower=None, upper=None) -> np.ndarray:
    """A finite float vector of length n (optionally within [lower, upper] elementwise)."""
    if value is None:
        raise StateError(f"{name} is missing; expected {n} numbers")
    try:
        v = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise StateError(f"{name} must be a list of {n} numbers") from None
    if v.ndim != 1 or v.shape[0] != n:
        raise StateError(f"{name} must have {n} entries, got {v.size if v.ndim else 'a scalar'}")
    bad = ~np.isfinite(v)
    if bad.any():
        raise StateError(f"{name}[{int(np.argmax(bad))}] is not a finite number (NaN or infinity)")
    if lower is not None and upper is not None:
        out = (v < lower) | (v > upper)
        if out.any():
            k = int(np.argmax(out))
            raise StateError(
                f"{name}[{k}] = {v[k]:.6g} is outside the allowed range "
                f"[{float(np.broadcast_to(lower, v.shape)[k]):.6g}, "
                f"{float(np.broadcast_to(upper, v.shape)[k]):.6g}]"
            )
    return v
