"""Server-side cost of ``RobotScene.update()`` for panda with every overlay on.

Run: ``.venv/bin/python -m bench.viewer_update``. Starts a viser server on 127.0.0.1 (random port),
connects one websocket client that drains everything viser sends (so the server really serialises and
sends, as with a browser), builds a ``RobotScene`` on that client's ``client.scene`` and times
``update()`` inside ``with client.atomic():`` followed by ``client.flush()`` — the way the web server
calls it — in three cases:

* all joints move (worst case: every joint node sends a new orientation),
* one joint moves (a student dragging one slider),
* nothing moves, the torques change (a q̈ or q̇ slider).

Prints the median wall-clock ms per update and the CPU time of the calling thread (which does not count
waiting for a busy CPU). All six parts, frames and vectors are switched on (and so the see-through
meshes).
"""

from __future__ import annotations

import threading
import time

import msgspec
import numpy as np
import viser
from websockets.sync.client import connect

from app.dynamics.decomposition import decompose
from app.dynamics.library import builtin_robot
from app.notation import PART_ORDER
from app.viewer.scene import RobotScene


def _drain(url: str, stop: threading.Event, connected: threading.Event) -> None:
    with connect(url, subprotocols=[f"viser-v{viser.__version__}"], max_size=None) as ws:
        # viser counts a client as connected after its first camera message
        ws.send(
            msgspec.msgpack.encode(
                {
                    "type": "ViewerCameraMessage",
                    "wxyz": [1.0, 0.0, 0.0, 0.0],
                    "position": [2.0, -2.0, 1.5],
                    "fov": 1.0,
                    "near": 0.01,
                    "far": 100.0,
                    "image_height": 720,
                    "image_width": 1280,
                    "look_at": [0.0, 0.0, 0.4],
                    "up_direction": [0.0, 0.0, 1.0],
                }
            )
        )
        connected.set()
        while not stop.is_set():
            try:
                ws.recv(timeout=0.05)
            except TimeoutError:
                continue


def _parts(robot, q, qd, qdd) -> dict[str, np.ndarray]:
    d = decompose(robot, q, qd, qdd, f_N=np.array([5.0, 0.0, -20.0]), n_N=np.zeros(3))
    return {
        "total": d.tau,
        "inertial": d.inertial,
        "coriolis": d.coriolis,
        "gravity": d.gravity,
        "friction": d.friction,
        "tool": d.tool,
    }


def main(robot_id: str = "panda", rounds: int = 400) -> None:
    server = viser.ViserServer(host="127.0.0.1", port=0, verbose=False)
    stop, connected = threading.Event(), threading.Event()
    url = f"ws://127.0.0.1:{server.get_port()}"
    drainer = threading.Thread(target=_drain, args=(url, stop, connected), daemon=True)
    drainer.start()
    try:
        connected.wait(5.0)
        deadline = time.time() + 5.0
        while not server.get_clients() and time.time() < deadline:
            time.sleep(0.01)
        client = next(iter(server.get_clients().values()))
        robot = builtin_robot(robot_id)
        n = robot.dof
        t0 = time.perf_counter()
        scene = RobotScene(client.scene, robot)
        client.flush()
        print(
            f"{robot_id}: RobotScene built in {(time.perf_counter() - t0) * 1e3:.0f} ms "
            f"(meshes cached after the first client)"
        )
        overlays = {"parts": list(PART_ORDER), "frames": True, "vectors": True}
        q0 = np.asarray(next(iter(robot.poses.values())), dtype=float)
        rng = np.random.default_rng(0)
        qd, qdd = rng.uniform(-1, 1, n), rng.uniform(-2, 2, n)
        cases = {
            "all joints move": lambda k: (q0 + 0.002 * k, _parts(robot, q0 + 0.002 * k, qd, qdd)),
            "one joint moves": lambda k: (
                q0 + 0.002 * k * np.eye(n)[1],
                _parts(robot, q0 + 0.002 * k * np.eye(n)[1], qd, qdd),
            ),
            "torques only": lambda k: (q0, _parts(robot, q0, qd, qdd * (1 + 0.01 * k))),
        }
        for label, make in cases.items():
            states = [make(k) for k in range(rounds)]
            wall, cpu = [], []
            for q, parts in states:
                t, c = time.perf_counter(), time.thread_time()
                with client.atomic():
                    scene.update(q, parts, overlays)
                client.flush()
                cpu.append(time.thread_time() - c)
                wall.append(time.perf_counter() - t)
            w = np.array(wall[rounds // 10 :]) * 1e3
            c = np.array(cpu[rounds // 10 :]) * 1e3
            print(
                f"  {label:16s} wall median {np.median(w):.3f} ms (p90 {np.percentile(w, 90):.3f}), "
                f"CPU of the calling thread median {np.median(c):.3f} ms"
            )
        scene.remove()
    finally:
        stop.set()
        drainer.join(2.0)
        server.stop()


if __name__ == "__main__":
    main()
