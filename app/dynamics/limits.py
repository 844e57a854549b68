"""The one set of limits on what a student (or the API) may send: states, options and the simulation.

Every check of a state or a simulation setting reads its bounds from here: the HTTP routes and the
lab websocket (through :mod:`app.api.state`), and the integrator (:class:`.simulate.Simulation`). The
lab's controls offer values inside these bounds (the simulation's dt menu 0.5 … 5 ms, speed ≤ 2×);
``POST /api/sessions`` sends :func:`as_dict` so that the page can check itself against them.

Units are SI: rad or m, rad/s or m/s, rad/s² or m/s², N·m or N, m/s², s.

>>> check_range("dt", 0.001, DT_MIN, DT_MAX, "s")
0.001
>>> check_range("speed", 100, SPEED_MIN, SPEED_MAX)
Traceback (most recent call last):
...
app.dynamics.validate.StateError: speed = 100.0 is outside the allowed range [0.1, 2]
"""

from __future__ import annotations

import math

from .validate import StateError

#: slack on the joint limits (rad or m): a slider at its end may round a hair past it, without a warning
LIMIT_TOL = 1e-6
#: bounds on a state that make sense for a teaching robot; beyond them a number is a typo or an attack.
#: The joint limits are not among them: they bound the sliders, and a state beyond them (Corke's
#: qn of the Puma 560 has q3 = π > 45°) is computed with a warning (:mod:`app.api.state`).
MAX_Q = 1e3  # rad or m
MAX_QD = 1e3  # rad/s or m/s
MAX_QDD = 1e5  # rad/s² or m/s²
MAX_GRAVITY = 1e3  # m/s²
MAX_FRICTION = 1e6  # N·m·s/rad or N·s/m
MAX_LOAD = 1e7  # N or N·m
MAX_TAU = 1e9  # N·m or N

#: bounds on a robot definition (DH table): a number beyond them is a typo (a = 1e200 m) and would only
#: fail later, at the first /dynamics
MAX_LENGTH = 1e3  # m: DH a, d, the centre of mass, prismatic joint limits
MAX_MASS = 1e6  # kg
MAX_INERTIA = 1e6  # kg·m²
MAX_JOINT_RATE = 1e6  # velocity limit, rad/s or m/s
MAX_EFFORT = 1e9  # effort limit, N·m or N
MAX_GEAR = 1e5  # gear ratio of a motor model, |G|
MAX_MOTOR_INERTIA = 1e3  # rotor inertia Jm, kg·m²

#: the unit of each per-joint quantity in messages: (revolute, prismatic)
JOINT_UNITS = {
    "q": ("rad", "m"),
    "qd": ("rad/s", "m/s"),
    "qdd": ("rad/s²", "m/s²"),
    "tau": ("N·m", "N"),
    "friction": ("N·m·s/rad", "N·s/m"),
}

#: the simulation's fixed step (s): the lab offers 0.5, 1, 2 and 5 ms; above 5 ms a teaching robot's
#: RK4 drifts visibly, below 0.5 ms one frame costs more steps than the server should spend
DT_MIN = 5e-4
DT_MAX = 5e-3
DT_DEFAULT = 1e-3
#: simulated time per wall-clock time (the lab offers 0.1× … 2×)
SPEED_MIN = 0.1
SPEED_MAX = 2.0
SPEED_DEFAULT = 1.0
#: at most this much wall time (s) is simulated per frame (a stalled tab does not cause a burst)
MAX_FRAME_SECONDS = 0.1
#: at most this much CPU time (s) is spent on one frame of one simulation (~30 frames/s): beyond it
#: the run falls behind real time instead of taking the CPU from the other students
MAX_FRAME_CPU_SECONDS = 0.008

# the 3D view's label size, × its normal size (the lab's presentation mode sends 1, 1.5 or 2)
LABEL_SCALE_MIN = 0.5
LABEL_SCALE_MAX = 3.0


def check_range(name: str, value, lower: float, upper: float, unit: str = "") -> float:
    """A finite number in [lower, upper]; else :class:`StateError` saying ``name = v unit is outside …``."""
    u = f" {unit}" if unit else ""
    if isinstance(value, bool):
        raise StateError(f"{name} must be a number{u}, got {value!r}")
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise StateError(f"{name} must be a number{u}, got {value!r}") from None
    if not math.isfinite(v) or not lower <= v <= upper:
        raise StateError(f"{name} = {v}{u} is outside the allowed range [{lower:g}, {upper:g}]{u}")
    return v


def as_dict() -> dict:
    """The limits the lab page needs (SI units), as sent with a new session."""
    return {
        "max_q": MAX_Q,
        "dt_min": DT_MIN,
        "dt_max": DT_MAX,
        "speed_min": SPEED_MIN,
        "speed_max": SPEED_MAX,
        "max_qd": MAX_QD,
        "max_qdd": MAX_QDD,
    }


#: the inverse problem over a motion (``POST /api/robots/{id}/trajectory``): at most this many samples,
#: a duration in (0, MAX_TRAJ_DURATION] s, a sine's frequency in [0, MAX_TRAJ_FREQUENCY] Hz
MAX_TRAJ_SAMPLES = 2000
MAX_TRAJ_DURATION = 60.0
MAX_TRAJ_FREQUENCY = 50.0
