"""Vendored browser libraries (static/vendor/): the files are the ones their README names (version,
sha256, licence), they are served by the app itself, and no page loads a script or style from a CDN."""

from __future__ import annotations

import hashlib
import re
from pathlib import Path

import pytest
from fastapi.testclient import TestClient

from app.api import create_app
from app.api.settings import Settings

STATIC = Path(__file__).resolve().parents[1] / "static"
UPLOT = STATIC / "vendor" / "uplot"


def test_uplot_files_match_their_readme():
    readme = (UPLOT / "README.md").read_text(encoding="utf-8")
    version = re.search(r"^# uPlot (\d+\.\d+\.\d+)", readme, re.M).group(1)
    assert f"(v{version})" in (UPLOT / "uPlot.iife.min.js").read_text(encoding="utf-8")[:200]
    for name in ("uPlot.iife.min.js", "uPlot.min.css"):
        digest = hashlib.sha256((UPLOT / name).read_bytes()).hexdigest()
        assert f"`{name}` {digest}" in readme, f"{name}: sha256 in README is not the file's"
    assert "MIT License" in (UPLOT / "LICENSE").read_text(encoding="utf-8")


@pytest.fixture(scope="module")
def client():
    with TestClient(create_app(Settings(viewer=False))) as c:
        yield c


@pytest.mark.parametrize(
    "path", ["/static/vendor/uplot/uPlot.iife.min.js", "/static/vendor/uplot/uPlot.min.css"]
)
def test_uplot_is_served_locally(client, path):
    res = client.get(path)
    assert res.status_code == 200
    assert len(res.content) > 1000


def test_no_page_loads_from_a_cdn():
    remote = re.compile(
        r"""(?:src|href)\s*=\s*["']https?://|import\s[^;]*["']https?://|fetch\(\s*["']https?://"""
    )
    offenders = []
    for path in [*STATIC.glob("*.html"), *STATIC.glob("js/**/*.js"), *STATIC.glob("lessons/**/*")]:
        if (
            path.is_file()
            and path.suffix in (".html", ".js")
            and remote.search(path.read_text(encoding="utf-8"))
        ):
            offenders.append(str(path.relative_to(STATIC)))
    assert offenders == []
