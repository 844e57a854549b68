"""RoboDyn Lab from Python scripts and Jupyter notebooks (no web server needed).

The dynamics (:mod:`.core`): :func:`load_robot`, :func:`load_urdf`, :func:`load_dh`, :func:`dynamics`
(τ and its parts, M), :func:`mass_matrix`, :func:`coriolis_matrix`, :func:`gravity_torque`,
:func:`forward_dynamics`, :func:`newton_euler` (the lecture's recursion with its trace as named arrays,
records and CSV), :func:`simulate`. The 3-D view (:mod:`app.viewer.meshcat_view`, imported on first
use): :func:`show` (pinocchio's MeshcatVisualizer, server on 127.0.0.1 only, the lab's torque arcs,
frames and trace vectors) and :func:`export_html` (one offline HTML file). The programming exercises:
:func:`check` (the diagnosis of ``python -m app check``, for a function defined in a notebook).

>>> import app.scripting as rd
>>> arm = rd.load_robot("lecture-2link")
>>> rd.dynamics(arm, [0.3, 0.2], [0.0, 0.0], [0.0, 0.0]).tau.round(4).tolist()
[18.3623, 4.3045]
"""

from __future__ import annotations

from .core import (
    NewtonEuler,
    State,
    coriolis_matrix,
    dynamics,
    forward_dynamics,
    gravity_torque,
    load_dh,
    load_robot,
    load_urdf,
    mass_matrix,
    newton_euler,
    robots,
    simulate,
)


def show(robot, state=None, **options):
    """Open the robot in meshcat (see :func:`app.viewer.meshcat_view.show`); returns the live view."""
    from app.viewer.meshcat_view import show as _show

    return _show(robot, state, **options)


def export_html(robot, path=None, **options) -> str:
    """One self-contained offline HTML file (see :func:`app.viewer.meshcat_export.export_html`)."""
    from app.viewer.meshcat_export import export_html as _export

    return _export(robot, path, **options)


def check(exercise: str, function, **options):
    """Check a programming exercise's function (see :func:`app.check.notebook.check`)."""
    from app.check.notebook import check as _check

    return _check(exercise, function, **options)


__all__ = [
    "NewtonEuler",
    "State",
    "check",
    "coriolis_matrix",
    "dynamics",
    "export_html",
    "forward_dynamics",
    "gravity_torque",
    "load_dh",
    "load_robot",
    "load_urdf",
    "mass_matrix",
    "newton_euler",
    "robots",
    "show",
    "simulate",
]
