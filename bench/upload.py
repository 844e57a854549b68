"""How the server answers while it processes a heavy robot upload (issue 10: a GET in < 100 ms).

Run: ``.venv/bin/python -m bench.upload [--triangles 1500000]``.

Starts ``python -m app serve --no-viewer`` on a free port with a fresh ``--data`` folder, builds a
description package whose meshes have ``--triangles`` triangles together (binary STL and OBJ spheres,
each referenced twice), POSTs it as a zip and, meanwhile, sends ``GET /api/robots`` every 20 ms from
another thread. Prints the upload's time and the GETs' p50 / p95 / max latency (ms), and the same GETs
without an upload as the baseline.
"""

from __future__ import annotations

import argparse
import io
import socket
import statistics
import subprocess
import sys
import tempfile
import threading
import time
import urllib.request
import zipfile
from pathlib import Path

import trimesh

ROOT = Path(__file__).resolve().parents[1]
URDF = """<robot name="heavy">
<link name="base"><visual><geometry><mesh filename="package://heavy/meshes/a.stl"/></geometry></visual></link>
<link name="l1"><inertial><mass value="1"/><origin xyz="0.3 0 0"/>
  <inertia ixx="0.01" iyy="0.02" izz="0.02" ixy="0" ixz="0" iyz="0"/></inertial>
  <visual><geometry><mesh filename="package://heavy/meshes/b.obj"/></geometry></visual>
  <visual><origin xyz="0.3 0 0"/><geometry><mesh filename="package://heavy/meshes/a.stl"/></geometry></visual></link>
<link name="l2"><inertial><mass value="1"/><origin xyz="0.3 0 0"/>
  <inertia ixx="0.01" iyy="0.02" izz="0.02" ixy="0" ixz="0" iyz="0"/></inertial>
  <visual><geometry><mesh filename="../meshes/b.obj"/></geometry></visual></link>
<joint name="j1" type="revolute"><parent link="base"/><child link="l1"/><axis xyz="0 0 1"/>
  <limit lower="-3" upper="3" effort="10" velocity="2"/></joint>
<joint name="j2" type="revolute"><parent link="l1"/><child link="l2"/><origin xyz="0.6 0 0"/>
  <axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="10" velocity="2"/></joint>
</robot>"""


def package(triangles: int) -> bytes:
    """heavy/{urdf/heavy.urdf, meshes/a.stl, meshes/b.obj}; 4 references of ≈ triangles/4 each."""
    per = max(triangles // 4, 80)
    sub = 1
    while 20 * 4 ** (sub + 1) <= per:
        sub += 1
    sphere = trimesh.creation.icosphere(subdivisions=sub, radius=0.1)
    buf = io.BytesIO()
    with zipfile.ZipFile(buf, "w", zipfile.ZIP_DEFLATED) as zf:
        zf.writestr("heavy/urdf/heavy.urdf", URDF)
        zf.writestr("heavy/meshes/a.stl", sphere.export(file_type="stl"))
        zf.writestr("heavy/meshes/b.obj", sphere.export(file_type="obj"))
    print(f"package: 2 files of {len(sphere.faces):,} triangles, 4 references: {4 * len(sphere.faces):,}")
    return buf.getvalue()


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _get(url: str) -> float:
    t = time.perf_counter()
    with urllib.request.urlopen(url, timeout=30) as res:
        res.read()
    return time.perf_counter() - t


def _gets(url: str, stop: threading.Event, out: list[float]) -> None:
    while not stop.is_set():
        out.append(_get(url))
        time.sleep(0.02)


def _summary(name: str, xs: list[float]) -> None:
    ms = sorted(1000 * x for x in xs)
    p95 = ms[min(len(ms) - 1, int(0.95 * len(ms)))]
    print(
        f"{name:28s} n={len(ms):4d}  p50 {statistics.median(ms):7.1f} ms  "
        f"p95 {p95:7.1f} ms  max {ms[-1]:7.1f} ms"
    )


def main(argv=None) -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--triangles", type=int, default=1_500_000)
    args = ap.parse_args(argv)
    data = package(args.triangles)
    port = _free_port()
    with tempfile.TemporaryDirectory() as tmp:
        proc = subprocess.Popen(
            [sys.executable, "-m", "app", "serve", "--no-viewer", "--port", str(port), "--data", tmp],
            cwd=ROOT,
            stdout=subprocess.DEVNULL,
        )
        base = f"http://127.0.0.1:{port}"
        try:
            for _ in range(600):
                try:
                    _get(base + "/api/robots")
                    break
                except OSError:
                    time.sleep(0.1)
            idle: list[float] = []
            stop = threading.Event()
            threading.Timer(2.0, stop.set).start()
            _gets(base + "/api/robots", stop, idle)
            busy: list[float] = []
            stop = threading.Event()
            poller = threading.Thread(target=_gets, args=(base + "/api/robots", stop, busy))
            poller.start()
            req = urllib.request.Request(
                base + "/api/robots", data=data, method="POST", headers={"content-type": "application/zip"}
            )
            t = time.perf_counter()
            with urllib.request.urlopen(req, timeout=600) as res:
                status = res.status
                res.read()
            took = time.perf_counter() - t
            stop.set()
            poller.join()
            print(f"upload: HTTP {status} in {took:.2f} s ({len(data) / 1e6:.1f} MB zip)")
            _summary("GET /api/robots, idle", idle)
            _summary("GET /api/robots, uploading", busy)
        finally:
            proc.terminate()
            proc.wait(timeout=10)
    return 0


if __name__ == "__main__":
    sys.exit(main())
