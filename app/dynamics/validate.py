"""Checks on model data and joint states; every failure names the link or quantity and what was expected."""

from __future__ import annotations

import numpy as np

from .chain import ModelError

#: A relative tolerance for symmetry / triangle-inequality checks on inertia tensors.
INERTIA_TOL = 1e-9
MAX_DOF = 64


class StateError(ValueError):
    """A joint state (q, q̇, q̈, τ, gravity, friction, tool load) that cannot be used."""


class SimulationError(StateError):
    """The simulation cannot go on (bad settings or gains, or the state stopped being finite)."""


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


def check_inertia(link_name: str, inertia, massless: bool = False, mass: float = 0.0) -> np.ndarray:
    """The inertia tensor about the centre of mass, kg·m²: a finite, symmetric, positive
    semi-definite 3×3 matrix whose principal moments satisfy the triangle inequality
    (I1 + I2 ≥ I3 for every ordering).

    A link that is massless by design may carry a pure rotational inertia that no real body has
    (Corke's Puma 560 link 1: I = diag(0, 0.35, 0), the lumped inertia about joint 1): for such links the
    triangle inequality is not required.

    Tolerances are relative to the link's own scale, :func:`inertia_scale` (its largest entry, or
    ``mass`` × (1 mm)² for a body that is tiny or a point mass), so that rounding noise (±1e-20 on a
    0.3 kg link) passes and a clearly negative principal moment does not."""
    try:
        I = np.asarray(inertia, dtype=float)
    except (TypeError, ValueError):
        raise ModelError(f"link '{link_name}': inertia tensor must be a 3×3 array of numbers") from None
    if I.shape != (3, 3):
        raise ModelError(f"link '{link_name}': inertia tensor must be 3×3, got shape {I.shape}")
    if not np.all(np.isfinite(I)):
        raise ModelError(f"link '{link_name}': inertia tensor contains NaN or infinity")
    scale = inertia_scale(I, mass)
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


#: m²: a link of mass m is allowed rounding noise relative to m·(1 mm)² in its inertia.
LINK_SIZE_SQ = 1e-6


def inertia_scale(I: np.ndarray, mass: float = 0.0) -> float:
    """kg·m²: the scale of a link's inertia for relative tolerances (never below 1e-12)."""
    return max(float(np.abs(I).max()), LINK_SIZE_SQ * max(float(mass), 0.0), 1e-12)


def triangle_gap(I: np.ndarray, mass: float = 0.0) -> float:
    """kg·m²: how far the principal moments miss I1 + I2 ≥ I3 beyond the tolerance (0 if they do not)."""
    a, b, c = np.linalg.eigvalsh(0.5 * (I + I.T))
    return max(0.0, float(c - a - b) - INERTIA_TOL * inertia_scale(I, mass))


def as_vector(name: str, value, n: int) -> np.ndarray:
    """``value`` as a float vector of length n (a string or a mapping is no list of numbers);
    finiteness is left to the caller, which may name the joint (:func:`check_vector` does it here)."""
    if value is None:
        raise StateError(f"{name} is missing; expected {n} numbers")
    if isinstance(value, (str, bytes, dict)):
        raise StateError(f"{name} must be a list of {n} numbers")
    try:
        v = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise StateError(f"{name} must be a list of {n} numbers") from None
    if v.ndim != 1 or v.shape[0] != n:
        raise StateError(f"{name} must have {n} entries, got {v.size if v.ndim else 'a scalar'}")
    return v


def check_vector(name: str, value, n: int, *, lower=None, upper=None) -> np.ndarray:
    """A finite float vector of length n (optionally within [lower, upper] elementwise)."""
    v = as_vector(name, value, n)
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
