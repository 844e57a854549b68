"""Slider-to-screen latency of the lab, measured in a real browser (Debian chromium, headless).

Run: ``.venv/bin/python -m bench.latency [--moves 200] [--clients 20]``.

1. One client: the lab for ``panda`` with every overlay on (all torque parts, DH frames, vectors) and
   the real 3D viewer attached. For each of ``--moves`` slider moves: the time from dispatching the
   ``input`` event until the page has rendered the numbers of that state (``window.__robodyn.lastRender``).
2. ``--clients`` pages at once, each with its own session moving its own sliders. The 3D viewers of
   these sessions are headless viser clients (a websocket that speaks viser's protocol and drains the
   scene updates), so the server does all of its viewer work for every session while the machine is
   not also software-rendering 20 WebGL canvases; the pages themselves are real chromium pages.

Prints p50 and p95 (ms). Targets from the issue: p95 ≤ 16 ms for one client, ≤ 50 ms with 20.
"""

from __future__ import annotations

import argparse
import asyncio
import json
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
CHROMIUM_ARGS = ["--no-sandbox", "--disable-gpu", "--disable-background-networking",
                 "--disable-component-update", "--disable-sync", "--no-first-run"]
ALL_OVERLAYS = "parts=total,inertial,coriolis,gravity,friction,tool"
SWITCHES_ON = """() => { for (const id of ["frames-on", "vectors-on"]) {
  const el = document.getElementById(id); el.checked = true;
  el.dispatchEvent(new Event("change", { bubbles: true })); } }"""
MOVE_JS = """async ([joint, n]) => {
  const el = document.querySelector(`input[data-kind="q"][data-joint="${joint}"]`);
  const lo = Number(el.min), hi = Number(el.max);
  const out = [];
  for (let k = 0; k < n; k++) {
    const before = window.__robodyn.lastRender ? window.__robodyn.lastRender.seq : -1;
    const t0 = performance.now();
    el.value = String(lo + (hi - lo) * (0.25 + 0.5 * ((k * 0.61803) % 1)));
    el.dispatchEvent(new Event("input", { bubbles: true }));
    while (!window.__robodyn.lastRender || window.__robodyn.lastRender.seq <= before) {
      await new Promise((r) => setTimeout(r, 0));
    }
    out.push(window.__robodyn.lastRender.t - t0);
    await new Promise((r) => setTimeout(r, 8));  // a dragging hand: about one move per frame
  }
  return out;
}"""


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def start_server(port: int) -> subprocess.Popen:
    proc = subprocess.Popen([sys.executable, "-m", "app", "serve", "--port", str(port)], cwd=ROOT,
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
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


async def headless_viewer(port: int, sid: str, stop: asyncio.Event) -> None:
    """A viser client without a screen: connects to the session's viewer socket and drains it."""
    url = f"ws://127.0.0.1:{port}/viser/s/{sid}"
    async with websockets.connect(url, subprotocols=[f"viser-v{viser.__version__}"], max_size=None,
                                  compression=None) as ws:
        while not stop.is_set():
            try:
                await asyncio.wait_for(ws.recv(), 0.2)
            except TimeoutError:
                pass


async def one_client(base: str, moves: int) -> list[float]:
    async with async_playwright() as p:
        browser = await p.chromium.launch(executable_path="/usr/bin/chromium", headless=True,
                                          args=CHROMIUM_ARGS)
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


async def many_clients(base: str, port: int, clients: int, moves: int) -> list[float]:
    stop = asyncio.Event()
    async with async_playwright() as p:
        browser = await p.chromium.launch(executable_path="/usr/bin/chromium", headless=True,
                                          args=CHROMIUM_ARGS)
        ctx = await browser.new_context(viewport={"width": 1280, "height": 800})
        # the pages' own iframes get an empty page; each session's viewer is a headless viser client
        await ctx.route("**/viser/**", lambda route: route.fulfill(status=200, content_type="text/html",
                                                                 body="<html></html>"))
        pages, viewers = [], []
        for _ in range(clients):
            page = await ctx.new_page()
            await page.goto(f"{base}/lab/panda?{ALL_OVERLAYS}&lang=en")
            await page.wait_for_function("() => window.__robodyn && window.__robodyn.lastRender")
            await page.evaluate(SWITCHES_ON)
            sid = await page.evaluate("() => window.__robodyn.session")
            viewers.append(asyncio.create_task(headless_viewer(port, sid, stop)))
            pages.append(page)
        await asyncio.sleep(4.0)  # scenes built and attached
        results = await asyncio.gather(*(pg.evaluate(MOVE_JS, [1 + k % 5, moves])
                                         for k, pg in enumerate(pages)))
        stop.set()
        await asyncio.gather(*viewers, return_exceptions=True)
        await browser.close()
    return [x for r in results for x in r]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--moves", type=int, default=200)
    ap.add_argument("--clients", type=int, default=20)
    ap.add_argument("--many-moves", type=int, default=50, help="moves per page with many clients")
    args = ap.parse_args()
    port = free_port()
    proc = start_server(port)
    base = f"http://127.0.0.1:{port}"
    try:
        lat1 = asyncio.run(one_client(base, args.moves))
        print(f"one client, panda, all overlays, real 3D viewer: {len(lat1)} moves  "
              f"p50 {statistics.median(lat1):.1f} ms  p95 {pct(lat1, 95):.1f} ms  (target p95 ≤ 16 ms)")
        latn = asyncio.run(many_clients(base, port, args.clients, args.many_moves))
        print(f"{args.clients} clients at once, panda, all overlays, headless viewers: {len(latn)} moves  "
              f"p50 {statistics.median(latn):.1f} ms  p95 {pct(latn, 95):.1f} ms  (target p95 ≤ 50 ms)")
    finally:
        proc.terminate()
        proc.wait(10)


if __name__ == "__main__":
    main()
