"""One tab at the simulation's worst setting, another dragging a slider: are the other's answers slowed?

``python -m bench.fairness [--seconds 8] [--hogs 3]``: starts the app (no viewer) on a free loopback port,
``hogs`` sessions play Panda's simulation at dt = 0.5 ms, 2× (the UI's own worst setting; finer steps or
faster speeds are refused), and one session sends slider states at 10 Hz and waits for each answer.
Prints the round trips (p50, p95, max) and the number of answers. Bounded in time; loopback only.
"""

from __future__ import annotations

import argparse
import asyncio
import json
import socket
import statistics
import threading
import time
import urllib.request

import uvicorn
import websockets

from app.api import create_app
from app.api.settings import Settings


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _session(port: int, robot: str) -> dict:
    req = urllib.request.Request(
        f"http://127.0.0.1:{port}/api/sessions",
        method="POST",
        data=json.dumps({"robot": robot}).encode(),
        headers={"content-type": "application/json"},
    )
    return json.loads(urllib.request.urlopen(req).read())


async def hog(port: int, stop: asyncio.Event, dt: float, speed: float) -> str:
    info = _session(port, "panda")
    async with websockets.connect(f"ws://127.0.0.1:{port}{info['ws']}", max_size=None) as ws:
        msg = {"type": "sim", "seq": 1, "action": "configure", "dt": dt, "speed": speed}
        await ws.send(json.dumps(msg))
        reply = json.loads(await ws.recv())
        await ws.send(json.dumps({"type": "sim", "seq": 2, "action": "start"}))
        while not stop.is_set():
            try:
                await asyncio.wait_for(ws.recv(), 0.2)
            except TimeoutError:
                pass
        return reply["type"]


async def student(port: int, stop: asyncio.Event, out: list[float]) -> None:
    info = _session(port, "lecture-2link")
    async with websockets.connect(f"ws://127.0.0.1:{port}{info['ws']}") as ws:
        k = 0
        while not stop.is_set():
            k += 1
            t0 = time.perf_counter()
            await ws.send(
                json.dumps({"type": "state", "seq": k, "q": [0.01 * k, 0.2], "qd": [0, 0], "qdd": [0, 0]})
            )
            while json.loads(await ws.recv()).get("seq") != k:
                pass
            out.append((time.perf_counter() - t0) * 1e3)
            await asyncio.sleep(max(0.0, 0.1 - (time.perf_counter() - t0)))


async def run(port: int, seconds: float, hogs: int, dt: float, speed: float) -> None:
    stop = asyncio.Event()
    lat: list[float] = []
    tasks = [asyncio.create_task(hog(port, stop, dt, speed)) for _ in range(hogs)]
    await asyncio.sleep(1.0)
    tasks.append(asyncio.create_task(student(port, stop, lat)))
    await asyncio.sleep(seconds)
    stop.set()
    kinds = await asyncio.gather(*tasks, return_exceptions=True)
    lat.sort()
    p = lambda f: lat[min(len(lat) - 1, int(f * len(lat)))]  # noqa: E731
    print(f"hogs: {hogs} × Panda sim dt={dt * 1e3:g} ms speed={speed}×  (their configure: {kinds[:hogs]})")
    print(
        f"other student: {len(lat)} answers in {seconds:g} s (10 Hz asked), round trip p50 "
        f"{statistics.median(lat):.1f} ms, p95 {p(0.95):.1f} ms, max {lat[-1]:.1f} ms"
    )


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--seconds", type=float, default=8.0)
    ap.add_argument("--hogs", type=int, default=3)
    ap.add_argument("--dt", type=float, default=5e-4)
    ap.add_argument("--speed", type=float, default=2.0)
    args = ap.parse_args()
    port = _free_port()
    server = uvicorn.Server(uvicorn.Config(create_app(Settings(viewer=False)), port=port, log_level="error"))
    threading.Thread(target=server.run, daemon=True).start()
    while not server.started:
        time.sleep(0.05)
    try:
        asyncio.run(run(port, args.seconds, args.hogs, args.dt, args.speed))
    finally:
        server.should_exit = True


if __name__ == "__main__":
    main()
