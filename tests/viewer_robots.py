"""The robots the viewer tests draw: two built-in ones and an R-P-R arm owned by the tests."""

from __future__ import annotations

from app.dynamics.dh import robot_from_dh
from app.dynamics.library import builtin_robot


def rpr_robot():
    """A DH robot with a prismatic joint in the middle (R-P-R), built here so the tests own it."""
    return robot_from_dh(
        {
            "id": "test-rpr",
            "gravity": [0.0, 0.0, -9.81],
            "links": [
                {"joint": "revolute", "d": 0.4, "alpha_deg": -90.0, "mass": 2.0, "com": [0.0, 0.1, 0.0]},
                {
                    "joint": "prismatic",
                    "d": 0.2,
                    "lower": 0.0,
                    "upper": 0.5,
                    "mass": 1.0,
                    "com": [0.0, 0.0, -0.1],
                    "friction": 3.0,
                },
                {"joint": "revolute", "a": 0.3, "mass": 0.5, "com": [-0.15, 0.0, 0.0]},
            ],
            "poses": {"mid": [0.3, 0.25, -0.4]},
        }
    )


ROBOTS = {
    "lecture-2link": lambda: builtin_robot("lecture-2link"),
    "test-rpr": rpr_robot,
    "panda": lambda: builtin_robot("panda"),
}
