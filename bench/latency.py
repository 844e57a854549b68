"""Slider-to-screen latency of the lab, measured in a real browser (Debian chromium, headless).

Run: ``.venv/bin/python -m bench.latency [--moves 200] [--clients 20]``.

1. One client: the lab for ``panda`` with every overlay on (all torque parts, DH frames, vectors) and
   the real 3D viewer attached. For each of ``--moves`` slider moves: the time from dispatching the
   ``input`` event until the page has rendered the numbers of that state (``window.__robodyn.lastRender``).
2. ``--clients`` students at once: one measured chromium page (as in 1) while ``clients − 1`` other
   students drag panda's sliders at 60 Hz over their own lab websockets. Every session has a headless
   viser client (a websocket that speaks viser's protocol and drains the scene updates), so the server
   draws for all of them. Each student has a computer of their own; here all of them share 2 cores, so
   the others run as light Python clients rather than 19 more browsers software-rendering WebGL.

Prints p50 and p95 (ms). Targets from the issue: p95 ≤ 16 ms for one client, ≤ 50 ms with 20.
"""

from __future__ import annotations

import argparse
import asyncio
import json
import math
import socket
import statistics
import subprocess
import sys
import time
import urllib.request
from pathlib import Path

import viser
import websockets
from playwright.async_api import async_playwright

ROOT = Path(__file__).resolve().parents[1]
CHROMIUM_ARGS = [
    "--no-sandbox",
    "--disable-gpu",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--no-first-run",
]
ALL_OVERLAYS = "parts=total,inertial,coriolis,gravity,friction,tool"
SWITCHES_ON = """() => { for (const id of ["frames-on", "vectors-on"]) {
  const el = document.getElementById(id); el.checked = true;
  el.dispatchEvent(new Event("change", { bubbles: true })); } }"""
MOVE_JS = """async ([joint, n]) => {
  // input event → the page has put the numbers of that state into the DOM ("robodyn:render")
  const el = document.querySelector(`input[data-kind="q"][data-joint="${joint}"]`);
  const lo = Number(el.min), hi = Number(el.max);
  const out = [];
  for (let k = 0; k < n; k++) {
    const target = (window.__robodyn.sentSeq || 0) + 1;
    const done = new Promise((resolve) => {
      const on = (ev) => {
        if (ev.detail.seq < target) return;
        window.removeEventListener("robodyn:render", on);
        resolve(ev.detail.t);
      };
      window.addEventListener("robodyn:render", on);
    });
    const t0 = performance.now();
    el.value = String(lo + (hi - lo) * (0.25 + 0.5 * ((k * 0.61803) % 1)));
    el.dispatchEvent(new Event("input", { bubbles: true }));
    out.push((await done) - t0);
    await new Promise((r) => setTimeout(r, 10));  // a dragging hand: about one move per frame
  }
  return out;
}"""


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def start_server(port: int) -> subprocess.Popen:
    proc = subprocess.Popen(
        [sys.executable, "-m", "app", "serve", "--port", str(port)],
        cwd=ROOT,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )
    for _ in range(300):
        try:
            urllib.request.urlopen(f"http://127.0.0.1:{port}/api/robots", timeout=1)
            return proc
        except OSError:
            time.sleep(0.1)
    proc.kill()
    raise RuntimeError("the server did not start")


def pct(values: list[float], p: float) -> float:
    v = sorted(values)
    return v[min(len(v) - 1, round(p / 100 * (len(v) - 1)))]


async def headless_viewer(port: int, viewer: str, stop: asyncio.Event) -> None:
    """A viser client without a screen: connects to the session's viewer socket (``viewer``: the
    session's viewer path, its token included) and drains it."""
    url = f"ws://127.0.0.1:{port}{viewer.rstrip('/')}"
    async with websockets.connect(
        url, subprotocols=[f"viser-v{viser.__version__}"], max_size=None, compression=None
    ) as ws:
        while not stop.is_set():
            try:
                await asyncio.wait_for(ws.recv(), 0.2)
            except TimeoutError:
                pass


async def one_client(base: str, moves: int) -> list[float]:
    async with async_playwright() as p:
        browser = await p.chromium.launch(
            executable_path="/usr/bin/chromium", headless=True, args=CHROMIUM_ARGS
        )
        page = await browser.new_page(viewport={"width": 1600, "height": 900})
        await page.goto(f"{base}/lab/panda?{ALL_OVERLAYS}&lang=en")
        await page.wait_for_function("() => window.__robodyn && window.__robodyn.lastRender")
        await page.evaluate(SWITCHES_ON)
        sid = await page.evaluate("() => window.__robodyn.session")
        # wait until the real 3D viewer is attached (the server draws every state into it)
        for _ in range(200):
            snap = json.loads(urllib.request.urlopen(f"{base}/api/sessions/{sid}/scene").read())
            if snap.get("connected"):
                break
            await asyncio.sleep(0.1)
        else:
            raise RuntimeError("the 3D viewer did not connect")
        await asyncio.sleep(2.0)
        await page.evaluate(MOVE_JS, [1, 20])  # warm-up
        lat = await page.evaluate(MOVE_JS, [1, moves])
        await browser.close()
        return lat


async def python_student(port: int, ws_path: str, stop: asyncio.Event, joint: int, out: list[float]) -> None:
    """A student dragging a slider at 60 Hz, without a browser: sends states over the lab websocket
    and waits for each answer (the round trip is recorded)."""
    url = f"ws://127.0.0.1:{port}{ws_path}"
    async with websockets.connect(url) as ws:
        k = 0
        q = [0.1, -0.5, 0.2, -2.0, 0.1, 1.6, 0.7]
        while not stop.is_set():
            k += 1
            q[joint] = 0.5 * math.sin(0.05 * k)
            t0 = time.perf_counter()
            await ws.send(
                json.dumps(
                    {
                        "type": "state",
                        "seq": k,
                        "q": q,
                        "qd": [0.3] * 7,
                        "qdd": [0.5] * 7,
                        "overlays": {
                            "parts": ["total", "inertial", "coriolis", "gravity", "friction", "tool"],
                            "frames": True,
                            "vectors": True,
                        },
                    }
                )
            )
            while True:
                reply = json.loads(await ws.recv())
                if reply.get("seq") == k:
                    break
            out.append((time.perf_counter() - t0) * 1e3)
            await asyncio.sleep(max(0.0, 1 / 60 - (time.perf_counter() - t0)))


def new_session(port: int) -> dict:
    req = urllib.request.Request(
        f"http://127.0.0.1:{port}/api/sessions",
        method="POST",
        data=json.dumps({"robot": "panda"}).encode(),
        headers={"content-type": "application/json"},
    )
    return json.loads(urllib.request.urlopen(req).read())  # session, token, viewer and ws paths


async def many_clients(base: str, port: int, clients: int, moves: int) -> tuple[list[float], list[float]]:
    """One measured browser page while ``clients − 1`` other students drag panda's sliders at 60 Hz;
    every session (the page's too) has a headless viser client, so the server draws for all of them."""
    stop = asyncio.Event()
    others: list[float] = []
    tasks = []
    for k in range(clients - 1):
        info = new_session(port)
        tasks.append(asyncio.create_task(headless_viewer(port, info["viewer"], stop)))
        tasks.append(asyncio.create_task(python_student(port, info["ws"], stop, k % 7, others)))
    async with async_playwright() as p:
        browser = await p.chromium.launch(
            executable_path="/usr/bin/chromium", headless=True, args=CHROMIUM_ARGS
        )
        ctx = await browser.new_context(viewport={"width": 1600, "height": 900})
        await ctx.route(
            "**/viser/**",
            lambda route: route.fulfill(status=200, content_type="text/html", body="<html></html>"),
        )
        page = await ctx.new_page()
        await page.goto(f"{base}/lab/panda?{ALL_OVERLAYS}&lang=en")
        await page.wait_for_function("() => window.__robodyn && window.__robodyn.lastRender")
        await page.evaluate(SWITCHES_ON)
        viewer = await page.evaluate("() => new URL(document.querySelector('#viewer').src).pathname")
        tasks.append(asyncio.create_task(headless_viewer(port, viewer, stop)))
        await asyncio.sleep(4.0)  # all scenes built and attached, the others dragging
        others.clear()
        await page.evaluate(MOVE_JS, [1, 20])
        lat = await page.evaluate(MOVE_JS, [1, moves])
        stop.set()
        await asyncio.gather(*tasks, return_exceptions=True)
        await browser.close()
    return lat, list(others)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--moves", type=int, default=200)
    ap.add_argument("--clients", type=int, default=20)
    args = ap.parse_args()
    port = free_port()
    proc = start_server(port)
    base = f"http://127.0.0.1:{port}"
    try:
        lat1 = asyncio.run(one_client(base, args.moves))
        print(
            f"one client, panda, all overlays, real 3D viewer: {len(lat1)} moves  "
            f"p50 {statistics.median(lat1):.1f} ms  p95 {pct(lat1, 95):.1f} ms  (target p95 ≤ 16 ms)"
        )
        lat1b, _ = asyncio.run(many_clients(base, port, 1, args.moves))
        print(
            f"one client, panda, all overlays, headless viser client instead of software WebGL: "
            f"{len(lat1b)} moves  p50 {statistics.median(lat1b):.1f} ms  p95 {pct(lat1b, 95):.1f} ms"
        )
        latn, others = asyncio.run(many_clients(base, port, args.clients, args.moves))
        print(
            f"{args.clients} clients at once (1 measured chromium page + {args.clients - 1} students "
            f"dragging at 60 Hz; every session with a headless viser client), panda, all overlays: "
            f"{len(latn)} moves  p50 {statistics.median(latn):.1f} ms  p95 {pct(latn, 95):.1f} ms  "
            f"(target p95 ≤ 50 ms)"
        )
        print(
            f"    the other students' round trips: {len(others)} moves  "
            f"p50 {statistics.median(others):.1f} ms  p95 {pct(others, 95):.1f} ms"
        )
    finally:
        proc.terminate()
        proc.wait(10)


if __name__ == "__main__":
    main()
