"""``/docs`` works offline: Swagger UI from static/vendor/swagger-ui/ (the files its README names),
every URL of the page is this app's own and answers 200."""

from __future__ import annotations

import hashlib
import re
from pathlib import Path

import pytest
from fastapi.testclient import TestClient

from app.api import create_app
from app.api.settings import Settings

VENDOR = Path(__file__).resolve().parents[1] / "static" / "vendor" / "swagger-ui"


@pytest.fixture(scope="module")
def client():
    with TestClient(create_app(Settings(viewer=False))) as c:
        yield c


def test_docs_references_only_local_urls_and_they_are_served(client):
    res = client.get("/docs")
    assert res.status_code == 200
    html = res.text
    urls = re.findall(r"""(?:src|href)\s*=\s*["']([^"']+)["']""", html)
    urls += re.findall(r"""url:\s*['"]([^'"]+)['"]""", html)
    assert "/static/vendor/swagger-ui/swagger-ui-bundle.js" in urls
    assert "/static/vendor/swagger-ui/swagger-ui.css" in urls
    assert "/openapi.json" in urls
    assert not re.search(r"https?://", html), re.findall(r"https?://\S+", html)
    for url in urls:
        assert url.startswith("/"), url
        got = client.get(url)
        assert got.status_code == 200, url
        assert len(got.content) > 100, url
    assert '"validatorUrl": null' in html, "no request to the online validator"


def test_redoc_from_a_cdn_is_not_offered(client):
    assert client.get("/redoc").status_code == 404


def test_vendored_files_match_their_readme():
    readme = (VENDOR / "README.md").read_text(encoding="utf-8")
    version = re.search(r"^# Swagger UI (\d+\.\d+\.\d+)", readme, re.M).group(1)
    assert f"swagger-ui-dist@{version}" in readme
    for name in ("swagger-ui-bundle.js", "swagger-ui.css"):
        digest = hashlib.sha256((VENDOR / name).read_bytes()).hexdigest()
        assert f"`{name}` {digest}" in readme, f"{name}: sha256 in README is not the file's"
    assert "Apache License" in (VENDOR / "LICENSE").read_text(encoding="utf-8")
