"""The lecture's inertia-tensor tools ("Massenträgheitstensor", "Beispiel Quader", "Satz von Steiner").

The inertia tensor of a body about the origin of a frame A, with the axes of A (lecture)::

          ⎡  ᴬi_xx  −ᴬi_xy  −ᴬi_xz ⎤        ᴬi_xx = ∭ (y_A² + z_A²) dm   (and yy, zz alike)
    ᴬI =  ⎢ −ᴬi_xy   ᴬi_yy  −ᴬi_yz ⎥        ᴬi_xy = ∭ x_A y_A dm          (and xz, yz alike)
          ⎣ −ᴬi_xz  −ᴬi_yz   ᴬi_zz ⎦

so the matrices returned here hold the tensor's entries, i.e. the products of inertia with their minus
sign. Frame C is the frame in the centre of mass with axes parallel to A; ᶜI is the tensor about C.

Units: mass m in kg, lengths in m, tensors in kg·m². All functions are pure numpy, take plain numbers or
array-likes, never change their arguments, and raise ``ValueError`` (with a message that names the
argument and what was expected) for non-finite input, negative masses or negative dimensions.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

__all__ = [
    "Ellipsoid",
    "cuboid_inertia_center",
    "cuboid_inertia_corner",
    "inertia_ellipsoid",
    "point_mass_inertia",
    "principal_axes",
    "rod_inertia",
    "steiner",
    "steiner_inverse",
]

#: Relative tolerance (of the tensor's largest entry) for symmetry and semi-definiteness checks.
_TOL = 1e-9


# --- input checks -----------------------------------------------------------------------------------


def _scalar(name: str, value, *, minimum: float | None = 0.0) -> float:
    if isinstance(value, bool):
        raise ValueError(f"{name} must be a number, got {value!r}")
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a number, got {value!r}") from None
    if not math.isfinite(v):
        raise ValueError(f"{name} must be finite, got {v}")
    if minimum is not None and v < minimum:
        raise ValueError(f"{name} must be ≥ {minimum:g}, got {v:g}")
    return v


def _vector3(name: str, value) -> np.ndarray:
    try:
        v = np.array(value, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be 3 numbers (x, y, z), got {value!r}") from None
    if v.shape != (3,):
        raise ValueError(f"{name} must be 3 numbers (x, y, z), got shape {v.shape}")
    if not np.all(np.isfinite(v)):
        raise ValueError(f"{name} must be finite, got {v.tolist()}")
    return v


def _tensor(name: str, value) -> np.ndarray:
    try:
        I = np.array(value, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a 3×3 array of numbers") from None
    if I.shape != (3, 3):
        raise ValueError(f"{name} must be a 3×3 matrix, got shape {I.shape}")
    if not np.all(np.isfinite(I)):
        raise ValueError(f"{name} must be finite, got {I.tolist()}")
    scale = max(float(np.abs(I).max()), 1e-300)
    if not np.allclose(I, I.T, rtol=0.0, atol=_TOL * scale):
        raise ValueError(f"{name} must be symmetric (an inertia tensor), got {I.tolist()}")
    return 0.5 * (I + I.T)


def _outer_term(m: float, u: np.ndarray) -> np.ndarray:
    """m·(uᵀu·E₃ − u·uᵀ): the tensor of a point mass m at u about the origin."""
    return m * (float(u @ u) * np.eye(3) - np.outer(u, u))


# --- the lecture's cuboid -------------------------------------------------------------------------


def cuboid_inertia_corner(m: float, w: float, l: float, h: float) -> np.ndarray:
    """ᴬI of a homogeneous cuboid about its corner A, axes along the edges (lecture, "Beispiel Quader").

    The cuboid fills 0 ≤ x_A ≤ w, 0 ≤ y_A ≤ l, 0 ≤ z_A ≤ h in frame A (x along w, y along l, z along h);
    with dm = ρ dx dy dz and m = ρ·w·l·h the slide's integrals give::

              ⎡  m/3 (l² + h²)   −m/4 wl          −m/4 hw        ⎤
        ᴬI =  ⎢ −m/4 wl           m/3 (w² + h²)   −m/4 hl        ⎥
              ⎣ −m/4 hw          −m/4 hl           m/3 (l² + w²) ⎦

    ``m`` in kg, ``w``, ``l``, ``h`` in m; returns kg·m².

    >>> print(cuboid_inertia_corner(12.0, 1.0, 2.0, 3.0))
    [[ 52.  -6.  -9.]
     [ -6.  40. -18.]
     [ -9. -18.  20.]]
    """
    m = _scalar("mass m", m)
    w = _scalar("edge length w", w)
    l = _scalar("edge length l", l)
    h = _scalar("edge length h", h)
    return np.array(
        [
            [m / 3 * (l * l + h * h), -m / 4 * w * l, -m / 4 * h * w],
            [-m / 4 * w * l, m / 3 * (w * w + h * h), -m / 4 * h * l],
            [-m / 4 * h * w, -m / 4 * h * l, m / 3 * (l * l + w * w)],
        ]
    )


def cuboid_inertia_center(m: float, w: float, l: float, h: float) -> np.ndarray:
    """ᶜI of a homogeneous cuboid about its centre of mass C, axes parallel to its edges (lecture)::

        ᶜI = diag( m/12 (l² + h²),  m/12 (w² + h²),  m/12 (l² + w²) )

    (x along the edge w, y along l, z along h; the products of inertia vanish by symmetry).
    ``m`` in kg, ``w``, ``l``, ``h`` in m; returns kg·m².

    >>> print(cuboid_inertia_center(12.0, 1.0, 2.0, 3.0))
    [[13.  0.  0.]
     [ 0. 10.  0.]
     [ 0.  0.  5.]]
    """
    m = _scalar("mass m", m)
    w = _scalar("edge length w", w)
    l = _scalar("edge length l", l)
    h = _scalar("edge length h", h)
    return np.diag([m / 12 * (l * l + h * h), m / 12 * (w * w + h * h), m / 12 * (l * l + w * w)])


# --- Steiner's theorem ----------------------------------------------------------------------------


def steiner(I_c, m: float, u_c) -> np.ndarray:
    """Satz von Steiner (parallel-axis theorem): ᴬI = ᶜI + m·(ᴬu_Cᵀ·ᴬu_C·E₃ − ᴬu_C·ᴬu_Cᵀ).

    ``I_c``: ᶜI, the tensor about the centre of mass C (kg·m², axes parallel to frame A); ``m``: mass
    (kg); ``u_c``: ᴬu_C, the vector from the origin of A to C, in A (m). Returns ᴬI (kg·m²) about the
    origin of A. Element-wise this is the slide's ᴬi_zz = ᶜi_zz + m·(u_x² + u_y²) and
    ᴬi_xy = ᶜi_xy + m·u_x·u_y (the tensor's entry −ᴬi_xy gets −m·u_x·u_y).

    The slide prints the matrix form as "ᴬu_Cᵀ·ᴬu_C·E₃ − ᴬu_Cᵀ·ᴬu_C"; the second term is a slip: it must
    be the outer product ᴬu_C·ᴬu_Cᵀ (a 3×3 matrix), not the scalar ᴬu_Cᵀ·ᴬu_C again.

    The lecture's cuboid: from its centre to the corner A, ᴬu_C = (w, l, h)/2:

    >>> print(steiner(cuboid_inertia_center(12.0, 1.0, 2.0, 3.0), 12.0, [0.5, 1.0, 1.5]))
    [[ 52.  -6.  -9.]
     [ -6.  40. -18.]
     [ -9. -18.  20.]]
    """
    I_c = _tensor("I_c (tensor about the centre of mass)", I_c)
    m = _scalar("mass m", m)
    u_c = _vector3("u_c (vector to the centre of mass)", u_c)
    return I_c + _outer_term(m, u_c)


def steiner_inverse(I_a, m: float, u_c) -> np.ndarray:
    """ᶜI = ᴬI − m·(ᴬu_Cᵀ·ᴬu_C·E₃ − ᴬu_C·ᴬu_Cᵀ): back from a tensor about A to the centre of mass.

    ``I_a``: ᴬI about the origin of frame A (kg·m²); ``m`` (kg); ``u_c``: ᴬu_C, from A to the centre
    of mass, in A (m). Returns ᶜI (kg·m², axes parallel to A). Raises ``ValueError`` if the result is
    not positive semi-definite: then ᴬI cannot belong to a body of mass m with its centre at ᴬu_C
    (of all parallel axes, those through the centre of mass give the smallest moments).

    >>> print(steiner_inverse(cuboid_inertia_corner(12.0, 1.0, 2.0, 3.0), 12.0, [0.5, 1.0, 1.5]))
    [[13.  0.  0.]
     [ 0. 10.  0.]
     [ 0.  0.  5.]]
    """
    I_a = _tensor("I_a (tensor about the origin of A)", I_a)
    m = _scalar("mass m", m)
    u_c = _vector3("u_c (vector to the centre of mass)", u_c)
    I_c = I_a - _outer_term(m, u_c)
    scale = max(float(np.abs(I_a).max()), float(np.abs(I_c).max()), 1e-300)
    lowest = float(np.linalg.eigvalsh(I_c)[0])
    if lowest < -_TOL * scale:
        raise ValueError(
            f"I_a is not the tensor of a body of mass {m:g} kg with its centre of mass at {u_c.tolist()} m: "
            f"the tensor about the centre would have a negative principal moment ({lowest:.6g} kg·m²)"
        )
    return I_c


# --- simple bodies --------------------------------------------------------------------------------


def point_mass_inertia(m: float, r=(0.0, 0.0, 0.0)) -> np.ndarray:
    """ᴬI of a point mass m (kg) at ᴬr (m, in frame A) about the origin of A: m·(rᵀr·E₃ − r·rᵀ).

    About its own position (r = 0) the tensor is the zero matrix, as on the slide ("Für eine Punktmasse
    ist der Trägheitstensor eine Nullmatrix") and in the lecture's two-link example.

    >>> print(point_mass_inertia(2.0))
    [[0. 0. 0.]
     [0. 0. 0.]
     [0. 0. 0.]]
    >>> print(point_mass_inertia(2.0, [1.0, 0.0, 0.0]))
    [[0. 0. 0.]
     [0. 2. 0.]
     [0. 0. 2.]]
    """
    m = _scalar("mass m", m)
    r = _vector3("r (position of the point mass)", r)
    return _outer_term(m, r) + 0.0  # + 0.0 turns −0.0 into 0.0


_AXES = {"x": np.array([1.0, 0.0, 0.0]), "y": np.array([0.0, 1.0, 0.0]), "z": np.array([0.0, 0.0, 1.0])}


def rod_inertia(m: float, length: float, axis="x") -> np.ndarray:
    """ᶜI of a thin homogeneous rod about its centre: m·L²/12·(E₃ − a·aᵀ) (kg·m²).

    ``m`` in kg, ``length`` L in m, ``axis``: the rod's direction a, ``"x"``, ``"y"``, ``"z"`` or a
    3-vector (normalised here), in the frame the tensor is wanted in. The moment about the rod's own
    axis is zero (the limit of a cylinder of vanishing radius).

    >>> print(rod_inertia(12.0, 1.0, "x"))
    [[0. 0. 0.]
     [0. 1. 0.]
     [0. 0. 1.]]
    """
    m = _scalar("mass m", m)
    length = _scalar("rod length", length)
    if isinstance(axis, str):
        if axis not in _AXES:
            raise ValueError(f"rod axis must be 'x', 'y', 'z' or a 3-vector, got {axis!r}")
        a = _AXES[axis]
    else:
        a = _vector3("rod axis", axis)
        norm = float(np.linalg.norm(a))
        if norm == 0.0:
            raise ValueError("rod axis must not be the zero vector")
        a = a / norm
    return m * length * length / 12.0 * (np.eye(3) - np.outer(a, a)) + 0.0


# --- principal axes and the inertia ellipsoid -----------------------------------------------------


def principal_axes(I) -> tuple[np.ndarray, np.ndarray]:
    """Principal moments (ascending, kg·m²) and principal axes of an inertia tensor ``I`` (kg·m²).

    Returns ``(moments, R)`` with ``I = R · diag(moments) · Rᵀ``; the columns of R are the principal
    axes (unit vectors, in the frame ``I`` is given in) and R is a proper rotation (det R = +1). Signs are
    fixed so that each axis' largest component is positive, except that the last axis is flipped where
    needed to make the frame right-handed. For equal moments any orthonormal basis of their plane is a
    valid answer; numpy's choice is returned.

    >>> moments, R = principal_axes([[2.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 3.0]])
    >>> print(moments)
    [1. 2. 3.]
    >>> print(R)
    [[ 0.  1.  0.]
     [ 1.  0.  0.]
     [ 0.  0. -1.]]
    """
    I = _tensor("I (inertia tensor)", I)
    moments, R = np.linalg.eigh(I)
    for k in range(3):
        j = int(np.argmax(np.abs(R[:, k])))
        if R[j, k] < 0:
            R[:, k] = -R[:, k]
    if np.linalg.det(R) < 0:
        R[:, 2] = -R[:, 2]
    return moments + 0.0, R + 0.0


class Ellipsoid(NamedTuple):
    """An inertia ellipsoid: semi-axes (m) along the columns of R (the principal axes, ascending moments)."""

    semi_axes: np.ndarray
    R: np.ndarray


def inertia_ellipsoid(I, m: float) -> Ellipsoid:
    """The solid homogeneous ellipsoid with the same mass and inertia tensor about its centre (for drawing).

    Definition used (the "equivalent ellipsoid", not Poinsot's ellipsoid xᵀIx = 1): a solid ellipsoid of
    mass m with semi-axes a_1, a_2, a_3 has principal moments I_1 = m/5·(a_2² + a_3²) etc.; solved for the
    semi-axes, a_k = √(5/(2m)·(I_1 + I_2 + I_3 − 2·I_k)). ``I``: tensor about the centre of mass (kg·m²),
    ``m`` > 0 (kg). Returns semi-axes in m, one per principal axis in the order of :func:`principal_axes`
    (ascending moments, so descending semi-axes), and that R. The body's mass is "spread" like this
    ellipsoid: a long thin link gives a long thin ellipsoid. Raises ``ValueError`` for m = 0 or for a
    tensor that violates the triangle inequality (no real body has it).

    >>> e = inertia_ellipsoid([[13.0, 0.0, 0.0], [0.0, 10.0, 0.0], [0.0, 0.0, 5.0]], 5.0)
    >>> print(e.semi_axes)
    [3. 2. 1.]
    """
    m = _scalar("mass m", m)
    if m == 0.0:
        raise ValueError("mass m must be > 0 for an inertia ellipsoid (a massless body has none)")
    moments, R = principal_axes(I)
    total = float(moments.sum())
    squares = 5.0 / (2.0 * m) * (total - 2.0 * moments)
    scale = max(float(np.abs(moments).max()), 1e-300)
    if moments[0] < -_TOL * scale or np.any(squares < -_TOL * 5.0 / (2.0 * m) * scale):
        raise ValueError(
            f"principal moments {moments.tolist()} kg·m² are not those of a real body "
            "(they must be ≥ 0 and satisfy I1 + I2 ≥ I3)"
        )
    return Ellipsoid(np.sqrt(np.clip(squares, 0.0, None)), R)
