"""Serving the page and three.js: the right files, and nothing outside them."""

from __future__ import annotations

import asyncio
import threading
import tomllib
from fnmatch import fnmatch
from pathlib import Path
from urllib.parse import unquote

import pytest

from dualmotion.errors import DualMotionError
from dualmotion.server.static import WEB_DIR, check_three


def raw_get(app, raw_path: str) -> int:
    """Status of a GET sent exactly as written: HTTP clients tidy '/../' away, attackers do not."""
    scope = {"type": "http", "asgi": {"version": "3.0"}, "http_version": "1.1", "method": "GET",
             "scheme": "http", "path": unquote(raw_path), "raw_path": raw_path.encode(), "root_path": "",
             "query_string": b"", "headers": [(b"host", b"testserver")], "server": ("testserver", 80),
             "client": ("127.0.0.1", 1)}
    sent = []

    requests = [{"type": "http.request", "body": b"", "more_body": False}]

    async def receive():
        # One request, then silence: a response that listens for a disconnect waits, as on a socket.
        if requests:
            return requests.pop()
        await asyncio.get_running_loop().create_future()

    async def send(message):
        sent.append(message)

    # A thread of its own: a session-wide Playwright browser keeps an event loop running in this one.
    worker = threading.Thread(target=asyncio.run, args=(app(scope, receive, send),))
    worker.start()
    worker.join()
    return next(m["status"] for m in sent if m["type"] == "http.response.start")


def test_root_serves_the_page_and_three_is_served_from_npm(client):
    page = client.get("/")
    assert page.status_code == 200 and page.headers["content-type"].startswith("text/html")
    assert page.text == (WEB_DIR / "index.html").read_text()
    three = client.get("/vendor/three/build/three.module.js")
    assert three.status_code == 200 and three.headers["content-type"].startswith("text/javascript")
    assert "REVISION" in three.text
    addon = client.get("/vendor/three/examples/jsm/loaders/BVHLoader.js")
    assert addon.status_code == 200 and "class BVHLoader" in addon.text


def test_page_modules_are_served_with_a_javascript_type(client):
    module = next(WEB_DIR.glob("js/*.js"))
    response = client.get(f"/js/{module.name}")
    assert response.status_code == 200 and response.headers["content-type"].startswith("text/javascript")
    assert response.content == module.read_bytes()


def test_the_page_has_an_icon_served_and_packaged_with_it(client):
    """Without one, every page load logs a 404 for /favicon.ico in the browser's console."""
    assert '<link rel="icon" href="/favicon.svg" type="image/svg+xml">' in (WEB_DIR / "index.html").read_text()
    icon = (WEB_DIR / "favicon.svg").read_bytes()
    for path in ("/favicon.svg", "/favicon.ico"):  # .ico: where tools look when no page names an icon
        response = client.get(path)
        assert response.status_code == 200 and response.headers["content-type"] == "image/svg+xml"
        assert response.content == icon
    package_data = tomllib.loads((WEB_DIR.parents[2] / "pyproject.toml").read_text())["tool"]["setuptools"]["package-data"]
    assert any(fnmatch("web/favicon.svg", pattern) for pattern in package_data["dualmotion"])


@pytest.mark.parametrize("path", [
    "/vendor/three/package.json",          # three's own tooling, not its runtime
    "/vendor/three/src/Three.js",
    "/node_modules/three/build/three.module.js",
    "/vendor/three/build/",
    "/.git/config",
    "/no-such-file.js",
    "/api/no-such-endpoint",
])
def test_files_outside_what_the_page_needs_are_not_served(client, path):
    assert client.get(path).status_code == 404


@pytest.mark.parametrize("path", [
    "/../pyproject.toml",
    "/js/../../cli.py",
    "/vendor/three/../../../../pyproject.toml",
    "/vendor/three/build/../../../../../pyproject.toml",
    "/%2e%2e/pyproject.toml",
    "/%2E%2E%2Fpyproject.toml",
    "/js/..%2f..%2fcli.py",
    "/vendor/three/..%2f..%2f..%2f..%2fpyproject.toml",
    "/%252e%252e/pyproject.toml",
    "/..%5c..%5cpyproject.toml",
    "/index.html%00.js",
    "//etc/passwd",
    "/js/%2fetc%2fpasswd",
])
def test_path_traversal_gets_404(app, path):
    assert raw_get(app, "/index.html") == 200
    assert raw_get(app, path) == 404


def test_unknown_api_paths_get_404_for_any_method(client):
    assert client.post("/api/no-such-endpoint", json={}).status_code == 404
    assert client.delete("/index.html").status_code == 404


def test_missing_three_is_a_clear_start_up_error(tmp_path: Path):
    with pytest.raises(DualMotionError, match="run 'make run' or 'make setup'"):
        check_three(tmp_path / "three")
