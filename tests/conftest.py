"""Shared fixtures: robots of the library and seeded random states."""

from __future__ import annotations

import numpy as np
import pytest

from app.dynamics.library import builtin_robot, robot_ids

ROBOT_IDS = robot_ids()


def random_state(robot, seed: int):
    """q uniform within the joint limits, q̇ and q̈ standard normal (rad, rad/s, rad/s² or m, …)."""
    rng = np.random.default_rng(seed)
    lo, hi = robot.lower, robot.upper
    q = rng.uniform(lo, hi)
    qd = rng.normal(size=robot.dof)
    qdd = rng.normal(size=robot.dof)
    return q, qd, qdd


def assert_close(actual, expected, rtol: float = 1e-9, what: str = ""):
    """|a − b| ≤ rtol · max(1, |b|_∞): relative for large numbers, absolute near zero."""
    actual = np.asarray(actual, dtype=float)
    expected = np.asarray(expected, dtype=float)
    assert actual.shape == expected.shape, f"{what}: shape {actual.shape} != {expected.shape}"
    scale = max(1.0, float(np.abs(expected).max(initial=0.0)))
    err = float(np.abs(actual - expected).max(initial=0.0))
    assert err <= rtol * scale, f"{what}: max error {err:.3e} > {rtol:.0e}·{scale:.3g}"


@pytest.fixture(params=ROBOT_IDS)
def robot(request):
    return builtin_robot(request.param)
