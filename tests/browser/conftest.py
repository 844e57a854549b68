"""Browser tests: the real app server in a subprocess, Debian's chromium driven by Playwright.

The server is started once per test session on a free port on 127.0.0.1 (``python -m app serve``,
with the 3D viewer, as a lecturer would run it). Screenshots go to ``test-artifacts/`` (git-ignored).
Set ``ROBODYN_BASE_URL`` to test an already running server instead.
"""

from __future__ import annotations

import json
import os
import shutil
import socket
import subprocess
import sys
import tempfile
import time
import urllib.error
import urllib.request
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
ARTIFACTS = ROOT / "test-artifacts"
CHROMIUM = os.environ.get("ROBODYN_CHROMIUM", "/usr/bin/chromium")
CHROMIUM_ARGS = [
    "--no-sandbox",
    "--disable-gpu",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--no-first-run",
]


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _get(url: str, timeout: float = 2.0):
    with urllib.request.urlopen(url, timeout=timeout) as res:
        return res.status, res.read()


@pytest.fixture(scope="session")
def base_url():
    """URL of a running RoboDyn Lab server (started here unless ROBODYN_BASE_URL is set)."""
    if os.environ.get("ROBODYN_BASE_URL"):
        yield os.environ["ROBODYN_BASE_URL"].rstrip("/")
        return
    if not (ROOT / "app" / "__main__.py").exists():
        pytest.skip("app/__main__.py does not exist yet: no server to test against")
    port = _free_port()
    data_dir = Path(tempfile.mkdtemp(prefix="robodyn-browser-data-"))
    log = ARTIFACTS / "server.log"
    ARTIFACTS.mkdir(exist_ok=True)
    with log.open("w") as out:
        proc = subprocess.Popen(
            # user robots go to a fresh data folder (never the user's own)
            [sys.executable, "-m", "app", "serve", "--port", str(port), "--data", str(data_dir)],
            cwd=ROOT,
            stdout=out,
            stderr=subprocess.STDOUT,
        )
    url = f"http://127.0.0.1:{port}"
    try:
        deadline = time.monotonic() + 60
        while True:
            if proc.poll() is not None:
                pytest.fail(
                    f"the server exited with {proc.returncode}; see {log}:\n{log.read_text()[-3000:]}"
                )
            try:
                if _get(url + "/api/robots")[0] == 200:
                    break
            except (urllib.error.URLError, ConnectionError, TimeoutError):
                pass
            if time.monotonic() > deadline:
                pytest.fail(f"the server did not answer within 60 s; see {log}")
            time.sleep(0.1)
        yield url
    finally:
        proc.terminate()
        try:
            proc.wait(timeout=10)
        except subprocess.TimeoutExpired:
            proc.kill()
        shutil.rmtree(data_dir, ignore_errors=True)


@pytest.fixture(scope="session")
def api(base_url):
    """Tiny JSON client for the HTTP API: api("GET", "/api/robots"), api("POST", path, body)."""

    def call(method: str, path: str, body=None):
        data = None if body is None else json.dumps(body).encode()
        req = urllib.request.Request(
            base_url + path, data=data, method=method, headers={"Content-Type": "application/json"}
        )
        try:
            with urllib.request.urlopen(req, timeout=10) as res:
                return res.status, json.loads(res.read() or b"null")
        except urllib.error.HTTPError as exc:
            return exc.code, json.loads(exc.read() or b"null")

    return call


@pytest.fixture(scope="session")
def browser():
    from playwright.sync_api import sync_playwright

    if not Path(CHROMIUM).exists():
        pytest.skip(f"{CHROMIUM} not found (make browser installs Debian's chromium)")
    with sync_playwright() as p:
        b = p.chromium.launch(executable_path=CHROMIUM, headless=True, args=CHROMIUM_ARGS)
        yield b
        b.close()


VIEWER_STUB = (
    "<!doctype html><html><body style='margin:0;display:grid;place-items:center;height:100vh;"
    "font:14px system-ui;color:#667;background:#eef1f4'>3D view stubbed in this test</body></html>"
)


def _new_context(browser, base_url, *, viewer: bool):
    ctx = browser.new_context(base_url=base_url, viewport={"width": 1600, "height": 900}, locale="en-US")
    if not viewer:
        # viser's WebGL client runs in software (SwiftShader) in headless chromium and, being a
        # same-origin iframe, shares the page's main thread: every Playwright action would wait
        # for its frames. Only test_viewer.py loads it; elsewhere the iframe gets a stub page.
        ctx.route(
            "**/viser/**", lambda route: route.fulfill(status=200, content_type="text/html", body=VIEWER_STUB)
        )
    return ctx


@pytest.fixture
def context(browser, base_url):
    ctx = _new_context(browser, base_url, viewer=False)
    yield ctx
    ctx.close()


@pytest.fixture
def viewer_context(browser, base_url):
    """A context in which the lab's iframe loads the real viser client."""
    ctx = _new_context(browser, base_url, viewer=True)
    yield ctx
    ctx.close()


@pytest.fixture
def page(context):
    pg = context.new_page()
    errors: list[str] = []
    pg.on("pageerror", lambda exc: errors.append(str(exc)))
    pg.js_errors = errors  # tests assert that the page raised no uncaught exceptions
    yield pg


@pytest.fixture
def shot(request):
    """shot(page, "name"): save a screenshot to test-artifacts/<test>-<name>.png."""
    ARTIFACTS.mkdir(exist_ok=True)

    def take(pg, name: str, **kw):
        test = request.node.name.replace("[", "-").replace("]", "").replace("/", "_")
        path = ARTIFACTS / f"{test}-{name}.png"
        pg.screenshot(path=str(path), **kw)
        return path

    return take
