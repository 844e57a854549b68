"""Per-call cost of the dynamics paths, as ratios to ``pin.rnea``.

Run: ``.venv/bin/python -m bench.dynamics`` (or ``make bench``). Prints, for panda and puma560, µs per
call and the ratio to pinocchio's rnea for: pinocchio's full decomposition (what the lab shows), the
teaching Newton–Euler returning τ and its trace arrays, the same plus the trace as API step records,
τ only, and the JSON encoding of a full event (orjson, and the stdlib for comparison).

The guard (issue 9): the teaching Newton–Euler with its trace arrays must stay within
:data:`GUARD_RATIO` × ``pin.rnea`` for :data:`GUARD_ROBOT`. The table's ratios are medians and move with
the machine's load, so the guard is measured on its own (:func:`guard_ratio`): the two calls in
alternating rounds, best round of each, which a busy machine disturbs least. The last line says PASS
or FAIL, and the exit status is 1 on FAIL.
"""

from __future__ import annotations

import json
import sys
import time

import numpy as np
import pinocchio as pin

from app.api.json import dumps
from app.api.service import State, dynamics, rnea
from app.dynamics.decomposition import Workspace, decompose
from app.dynamics.library import builtin_robot
from app.dynamics.newton_euler import newton_euler

#: The guarded row, robot and ratio.
GUARD_ROW = "teaching NE, τ + trace arrays"
GUARD_ROBOT = "panda"
GUARD_RATIO = 10.0


def per_call(fn, min_time: float = 0.3) -> float:
    """Median over 5 rounds of the mean time per call (s)."""
    fn()
    n = 1
    while True:
        t0 = time.perf_counter()
        for _ in range(n):
            fn()
        dt = time.perf_counter() - t0
        if dt > min_time / 5:
            break
        n *= 2
    rounds = []
    for _ in range(5):
        t0 = time.perf_counter()
        for _ in range(n):
            fn()
        rounds.append((time.perf_counter() - t0) / n)
    return float(np.median(rounds))


def _setup(rid: str):
    """The robot, a seeded random state (q within the limits, q̇, q̈ normal) and pinocchio's model and data."""
    robot = builtin_robot(rid)
    rng = np.random.default_rng(0)
    q = rng.uniform(robot.lower, robot.upper)
    qd, qdd = rng.normal(size=robot.dof), rng.normal(size=robot.dof)
    model = robot.pin_model
    return robot, q, qd, qdd, model, model.createData()


def _round(fn, n: int) -> float:
    t0 = time.perf_counter()
    for _ in range(n):
        fn()
    return (time.perf_counter() - t0) / n


def guard_ratio(rid: str = GUARD_ROBOT, rounds: int = 400, n: int = 100) -> tuple[float, float, float]:
    """(ratio, s per NE call, s per pin.rnea call): best of ``rounds`` alternating rounds of ``n`` calls."""
    robot, q, qd, qdd, model, data = _setup(rid)

    def ne():
        return newton_euler(robot, q, qd, qdd)

    def rnea():
        return pin.rnea(model, data, q, qd, qdd)

    ne(), rnea()
    t_ne = t_pin = float("inf")
    for _ in range(rounds):
        t_pin = min(t_pin, _round(rnea, n))
        t_ne = min(t_ne, _round(ne, n))
    return t_ne / t_pin, t_ne, t_pin


def bench_robot(rid: str) -> list[tuple[str, float]]:
    robot, q, qd, qdd, model, data = _setup(rid)
    ws = Workspace(robot)
    state = State(q, qd, qdd)
    event = {"type": "dynamics", "seq": 1, **dynamics(robot, state, ws)}
    trace_event = rnea(robot, state)
    trace_event_plain = json.loads(dumps(trace_event))
    rows = [
        ("pin.rnea", per_call(lambda: pin.rnea(model, data, q, qd, qdd))),
        (
            "pinocchio decomposition (crba, nle, g, parts)",
            per_call(lambda: decompose(robot, q, qd, qdd, ws=ws)),
        ),
        (GUARD_ROW, per_call(lambda: newton_euler(robot, q, qd, qdd))),
        ("teaching NE, τ + trace as step records", per_call(lambda: newton_euler(robot, q, qd, qdd).steps)),
        ("JSON of a lab event (orjson)", per_call(lambda: dumps(event))),
        ("JSON of a /rnea event (orjson)", per_call(lambda: dumps(trace_event))),
        ("JSON of a /rnea event (stdlib json)", per_call(lambda: json.dumps(trace_event_plain))),
    ]
    return rows


def main() -> int:
    print(f"pinocchio {pin.__version__}; µs per call (median of 5 rounds); ratio to pin.rnea")
    for rid in ("panda", "puma560"):
        try:
            rows = bench_robot(rid)
        except KeyError:
            print(f"\n{rid}: not in the library")
            continue
        base = rows[0][1]
        print(f"\n{rid} ({builtin_robot(rid).dof} joints)")
        for name, t in rows:
            print(f"  {name:48s} {t * 1e6:9.2f} µs  {t / base:7.1f}×")
    try:
        ratio, t_ne, t_pin = guard_ratio()
    except KeyError:
        print(f"\nFAIL: {GUARD_ROBOT} is not in the library")
        return 1
    verdict = "PASS" if ratio <= GUARD_RATIO else "FAIL"
    print(
        f"\n{verdict}: {GUARD_ROW} for {GUARD_ROBOT} is {ratio:.1f}× pin.rnea (best rounds: "
        f"{t_ne * 1e6:.2f} µs vs {t_pin * 1e6:.2f} µs; guard ≤ {GUARD_RATIO:g}×)"
    )
    return 0 if verdict == "PASS" else 1


if __name__ == "__main__":
    sys.exit(main())
