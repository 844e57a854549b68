"""The lecture's inertia-tensor slides ("Massenträgheitstensor", "Beispiel Quader", "Satz von Steiner")
against independent numeric integration of the defining integrals, and the tools' own contracts."""

from __future__ import annotations

import doctest

import numpy as np
import pytest

from app.dynamics import inertia
from app.dynamics.inertia import (
    cuboid_inertia_center,
    cuboid_inertia_corner,
    inertia_ellipsoid,
    point_mass_inertia,
    principal_axes,
    rod_inertia,
    steiner,
    steiner_inverse,
)

# Cuboids (m in kg; w, l, h in m) with three different edge lengths, so no symmetry hides a swapped axis.
CUBOIDS = [(2.7, 0.3, 0.5, 0.8), (12.0, 1.0, 2.0, 3.0), (0.4, 0.07, 0.02, 0.11)]


def tensor_by_midpoint_rule(m, w, l, h, origin=(0.0, 0.0, 0.0), n=60):
    """ᴬI of the cuboid 0 ≤ x ≤ w, 0 ≤ y ≤ l, 0 ≤ z ≤ h about ``origin``, straight from the slide's
    definitions (ᴬi_xx = ∭(y² + z²) dm, ᴬi_xy = ∭ x·y dm, tensor entries −ᴬi_xy), by the midpoint rule on
    an n×n×n grid with dm = m/n³. The midpoint rule integrates the mixed terms (linear in each variable)
    exactly; for a square, ∫(x − c)² dx over [0, w], it is low by exactly w·(w/n)²/12 whatever c, so each
    moment is off by at most m·(w² + l² + h²)/(12 n²): see :func:`midpoint_bound`."""
    x = (np.arange(n) + 0.5) / n * w - origin[0]
    y = (np.arange(n) + 0.5) / n * l - origin[1]
    z = (np.arange(n) + 0.5) / n * h - origin[2]
    X, Y, Z = np.meshgrid(x, y, z, indexing="ij")
    dm = m / n**3
    i_xx = np.sum(Y**2 + Z**2) * dm
    i_yy = np.sum(X**2 + Z**2) * dm
    i_zz = np.sum(X**2 + Y**2) * dm
    i_xy = np.sum(X * Y) * dm
    i_xz = np.sum(X * Z) * dm
    i_yz = np.sum(Y * Z) * dm
    return np.array([[i_xx, -i_xy, -i_xz], [-i_xy, i_yy, -i_yz], [-i_xz, -i_yz, i_zz]])


def midpoint_bound(m, w, l, h, n=60):
    """The midpoint rule's largest error on a moment of inertia (kg·m²), plus rounding."""
    return m * (w * w + l * l + h * h) / (12 * n * n) * (1 + 1e-9) + 1e-14 * m * (w + l + h) ** 2


def random_tensor(rng) -> np.ndarray:
    """A physically possible ᶜI: a random cuboid's tensor, turned by a random rotation."""
    m, w, l, h = rng.uniform(0.1, 5.0), *rng.uniform(0.01, 1.0, 3)
    Q, _ = np.linalg.qr(rng.normal(size=(3, 3)))
    return Q @ cuboid_inertia_center(m, w, l, h) @ Q.T


@pytest.mark.parametrize("m,w,l,h", CUBOIDS)
def test_corner_tensor_matches_numeric_integration(m, w, l, h):
    numeric = tensor_by_midpoint_rule(m, w, l, h)
    bound = midpoint_bound(m, w, l, h)
    np.testing.assert_allclose(cuboid_inertia_corner(m, w, l, h), numeric, rtol=0, atol=bound)


@pytest.mark.parametrize("m,w,l,h", CUBOIDS)
def test_centre_tensor_matches_numeric_integration(m, w, l, h):
    numeric = tensor_by_midpoint_rule(m, w, l, h, origin=(w / 2, l / 2, h / 2))
    bound = midpoint_bound(m, w, l, h)
    np.testing.assert_allclose(cuboid_inertia_center(m, w, l, h), numeric, rtol=0, atol=bound)


def test_slide_entries_of_the_corner_tensor():
    """The slide's closed forms, entry by entry, for w = 1, l = 2, h = 3, m = 12."""
    I = cuboid_inertia_corner(12.0, 1.0, 2.0, 3.0)
    assert I[0, 0] == pytest.approx(12 / 3 * (2**2 + 3**2))  # m/3 (l² + h²)
    assert I[1, 1] == pytest.approx(12 / 3 * (1**2 + 3**2))  # m/3 (w² + h²)
    assert I[2, 2] == pytest.approx(12 / 3 * (2**2 + 1**2))  # m/3 (l² + w²)
    assert I[0, 1] == I[1, 0] == pytest.approx(-12 / 4 * 1 * 2)  # −m/4 wl
    assert I[0, 2] == I[2, 0] == pytest.approx(-12 / 4 * 3 * 1)  # −m/4 hw
    assert I[1, 2] == I[2, 1] == pytest.approx(-12 / 4 * 3 * 2)  # −m/4 hl


@pytest.mark.parametrize("m,w,l,h", CUBOIDS)
def test_steiner_from_the_centre_gives_the_corner_tensor(m, w, l, h):
    """The slide: ᴬu_C = (w, l, h)/2 and ᶜI carried to the corner by Steiner is the corner tensor."""
    I_a = steiner(cuboid_inertia_center(m, w, l, h), m, [w / 2, l / 2, h / 2])
    np.testing.assert_allclose(I_a, cuboid_inertia_corner(m, w, l, h), rtol=1e-12, atol=1e-15)


def test_steiner_about_an_arbitrary_point_matches_numeric_integration():
    m, w, l, h = 2.7, 0.3, 0.5, 0.8
    P = np.array([0.1, -0.2, 0.35])  # a point that is neither the centre nor a corner
    u_c = np.array([w, l, h]) / 2 - P  # from P to the centre of mass
    numeric = tensor_by_midpoint_rule(m, w, l, h, origin=P)
    np.testing.assert_allclose(
        steiner(cuboid_inertia_center(m, w, l, h), m, u_c), numeric, rtol=0, atol=midpoint_bound(m, w, l, h)
    )


def test_steiner_uses_the_outer_product_not_the_scalar():
    """The slide's misprint ᴬu_Cᵀ·ᴬu_C in the second term would give a diagonal shift only."""
    I_c = cuboid_inertia_center(12.0, 1.0, 2.0, 3.0)
    u = np.array([0.5, 1.0, 1.5])
    misprint = I_c + 12.0 * (u @ u * np.eye(3) - (u @ u) * np.eye(3))
    assert not np.allclose(steiner(I_c, 12.0, u), misprint)
    assert steiner(I_c, 12.0, u)[0, 1] == pytest.approx(-12.0 * 0.5 * 1.0)  # ᶜi_xy = 0, −m·u_x·u_y


@pytest.mark.parametrize("seed", range(5))
def test_steiner_inverse_round_trips(seed):
    rng = np.random.default_rng(seed)
    I_c = random_tensor(rng)
    m = rng.uniform(0.1, 10.0)
    u_c = rng.uniform(-1.0, 1.0, 3)
    I_a = steiner(I_c, m, u_c)
    np.testing.assert_allclose(steiner_inverse(I_a, m, u_c), I_c, rtol=0, atol=1e-12 * np.abs(I_a).max())
    np.testing.assert_allclose(steiner(steiner_inverse(I_a, m, u_c), m, u_c), I_a, rtol=1e-12)


def test_steiner_inverse_rejects_an_impossible_centre():
    """About the centre the moments are smallest: stepping 'back' too far leaves a negative moment."""
    I_c = cuboid_inertia_center(1.0, 0.1, 0.1, 0.1)
    with pytest.raises(ValueError, match="negative principal moment"):
        steiner_inverse(I_c, 1.0, [0.5, 0.0, 0.0])


@pytest.mark.parametrize("seed", range(5))
def test_principal_axes_diagonalise(seed):
    rng = np.random.default_rng(seed)
    I = random_tensor(rng)
    moments, R = principal_axes(I)
    assert np.all(np.diff(moments) >= 0)
    np.testing.assert_allclose(R.T @ R, np.eye(3), atol=1e-12)
    assert np.linalg.det(R) == pytest.approx(1.0)
    D = R.T @ I @ R
    np.testing.assert_allclose(D, np.diag(moments), atol=1e-12 * np.abs(I).max())
    np.testing.assert_allclose(R @ np.diag(moments) @ R.T, I, atol=1e-12 * np.abs(I).max())


def test_principal_moments_of_a_turned_cuboid_are_its_centre_moments():
    I_c = cuboid_inertia_center(2.7, 0.3, 0.5, 0.8)
    Q, _ = np.linalg.qr(np.random.default_rng(7).normal(size=(3, 3)))
    moments, _ = principal_axes(Q @ I_c @ Q.T)
    np.testing.assert_allclose(moments, np.sort(np.diag(I_c)), rtol=1e-12)


def test_inertia_ellipsoid_against_monte_carlo_solid_ellipsoid():
    """The docstring's definition: a solid homogeneous ellipsoid with these semi-axes has this tensor.
    Checked by Monte Carlo (fixed seed, 400 000 accepted samples; statistical error ≈ 0.2 %)."""
    a = np.array([0.3, 0.12, 0.05])  # semi-axes along x, y, z, m
    m = 3.0
    rng = np.random.default_rng(2024)
    pts = rng.uniform(-1.0, 1.0, size=(800_000, 3))
    pts = pts[np.sum(pts**2, axis=1) <= 1.0][:400_000] * a
    dm = m / len(pts)
    x, y, z = pts.T
    I = dm * np.array(
        [
            [np.sum(y**2 + z**2), -np.sum(x * y), -np.sum(x * z)],
            [-np.sum(x * y), np.sum(x**2 + z**2), -np.sum(y * z)],
            [-np.sum(x * z), -np.sum(y * z), np.sum(x**2 + y**2)],
        ]
    )
    e = inertia_ellipsoid(I, m)
    np.testing.assert_allclose(e.semi_axes, np.sort(a)[::-1], rtol=1e-2)
    # the longest semi-axis lies along x
    assert abs(e.R[0, 0]) == pytest.approx(1.0, abs=1e-2)


def test_inertia_ellipsoid_of_a_rod_is_flat():
    e = inertia_ellipsoid(rod_inertia(2.0, 1.0, "z"), 2.0)
    assert e.semi_axes[0] == pytest.approx(np.sqrt(5 / 12))  # √(5/(2m)·2·mL²/12)
    np.testing.assert_allclose(e.semi_axes[1:], 0.0, atol=1e-7)


def test_point_mass_tensor():
    np.testing.assert_array_equal(point_mass_inertia(3.0), np.zeros((3, 3)))  # the slide
    r = np.array([0.2, -0.1, 0.4])
    np.testing.assert_allclose(point_mass_inertia(3.0, r), steiner(np.zeros((3, 3)), 3.0, r), rtol=1e-15)


def test_rod_is_the_thin_limit_of_a_cuboid():
    thin = cuboid_inertia_center(2.0, 1.5, 1e-6, 1e-6)  # along x
    np.testing.assert_allclose(rod_inertia(2.0, 1.5, "x"), thin, atol=1e-12)
    d = np.array([1.0, 2.0, 2.0]) / 3.0
    I = rod_inertia(2.0, 1.5, d)
    assert d @ I @ d == pytest.approx(0.0, abs=1e-15)  # no moment about its own axis


@pytest.mark.parametrize(
    "call",
    [
        lambda: cuboid_inertia_corner(-1.0, 1.0, 1.0, 1.0),
        lambda: cuboid_inertia_corner(1.0, -0.1, 1.0, 1.0),
        lambda: cuboid_inertia_center(1.0, 1.0, float("nan"), 1.0),
        lambda: cuboid_inertia_center(float("inf"), 1.0, 1.0, 1.0),
        lambda: cuboid_inertia_center("heavy", 1.0, 1.0, 1.0),
        lambda: cuboid_inertia_center(True, 1.0, 1.0, 1.0),
        lambda: steiner(np.eye(2), 1.0, [0, 0, 0]),
        lambda: steiner([[1, 2, 0], [0, 1, 0], [0, 0, 1]], 1.0, [0, 0, 0]),
        lambda: steiner(np.eye(3), 1.0, [0, 0]),
        lambda: steiner(np.eye(3), 1.0, [0, float("nan"), 0]),
        lambda: steiner(np.eye(3), -2.0, [0, 0, 0]),
        lambda: steiner_inverse(np.full((3, 3), np.nan), 1.0, [0, 0, 0]),
        lambda: principal_axes([[1.0, 0.0], [0.0, 1.0]]),
        lambda: inertia_ellipsoid(np.eye(3), 0.0),
        lambda: inertia_ellipsoid(np.diag([1.0, 1.0, 3.0]), 1.0),  # 1 + 1 < 3: no real body
        lambda: rod_inertia(1.0, -1.0),
        lambda: rod_inertia(1.0, 1.0, "w"),
        lambda: rod_inertia(1.0, 1.0, [0.0, 0.0, 0.0]),
        lambda: point_mass_inertia(-1.0),
    ],
)
def test_bad_input_raises_value_error(call):
    with pytest.raises(ValueError):
        call()


def test_zero_dimensions_and_mass_are_allowed():
    np.testing.assert_array_equal(cuboid_inertia_center(0.0, 1.0, 1.0, 1.0), np.zeros((3, 3)))
    np.testing.assert_array_equal(cuboid_inertia_corner(1.0, 0.0, 0.0, 0.0), np.zeros((3, 3)))


def test_docstring_examples_hold():
    result = doctest.testmod(inertia, optionflags=doctest.NORMALIZE_WHITESPACE)
    assert result.attempted >= 8
    assert result.failed == 0
