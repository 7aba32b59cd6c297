"""End-to-end fixtures: the real server as a subprocess, Debian's chromium via Playwright.

Every test here is marked ``e2e``. The server is ``.venv/bin/dualmotion serve
--port 0`` on the embedded default database with a designs file in a temporary
folder; the browser renders WebGL in software (SwiftShader), as a machine
without a GPU does.
"""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import httpx
import pytest

REPO = Path(__file__).resolve().parents[2]
ARTIFACTS = REPO / "test-artifacts"
CHROMIUM = "/usr/bin/chromium"
# --enable-unsafe-swiftshader: WebGL in software without a GPU (Chromium no longer falls back to it by itself).
CHROMIUM_ARGS = ["--no-sandbox", "--disable-gpu", "--enable-unsafe-swiftshader", "--disable-quic", "--no-first-run",
                 "--disable-background-networking", "--disable-component-update", "--disable-sync"]


def pytest_collection_modifyitems(items):
    for item in items:
        if Path(item.fspath).is_relative_to(Path(__file__).parent):
            item.add_marker(pytest.mark.e2e)


class Server:
    """``dualmotion serve`` in a subprocess; restartable on the same designs file."""

    def __init__(self, designs: Path, log: Path):
        self.designs = designs
        self.log = log
        self.process: subprocess.Popen | None = None
        self.url = ""

    def start(self) -> None:
        exe = Path(sys.executable).with_name("dualmotion")
        command = [str(exe)] if exe.exists() else [sys.executable, "-m", "dualmotion.cli"]
        with open(self.log, "a") as log:
            self.process = subprocess.Popen([*command, "serve", "--port", "0", "--designs", str(self.designs)],
                                            stdout=subprocess.PIPE, stderr=log, text=True)
        line = self.process.stdout.readline()
        if not line.startswith("DualMotion running at "):
            self.process.kill()
            pytest.fail(f"dualmotion serve did not start: {line!r}\n{self.log.read_text()}")
        self.url = line.split()[-1]

    def stop(self) -> None:
        if self.process and self.process.poll() is None:
            self.process.terminate()
            self.process.wait(15)
        self.process = None

    def get(self, path: str) -> httpx.Response:
        response = httpx.get(self.url + path.lstrip("/"), timeout=60)
        response.raise_for_status()
        return response

    def post(self, path: str, body: dict, timeout: float = 60) -> httpx.Response:
        response = httpx.post(self.url + path.lstrip("/"), json=body, timeout=timeout)
        response.raise_for_status()
        return response

    def warm_up(self) -> None:
        """One query of each kind the page makes and one composition, so that compiling the
        search kernels (first run after an install or a change) happens here, not inside a
        browser test's wait."""
        # Camera.look_at([0, 6, 8], [0, 0, 0], [0, 1, 0], 50, 1280, 800), column-major.
        camera = {"view_projection": [1.3403, 0, 0, 0, 0, 1.7156, -0.6001, -0.6, 0, -1.2867, -0.8002, -0.8,
                                      0, 0, 9.802, 10], "width": 1280, "height": 800}
        stroke = [[600, 500], [640, 480], [700, 470], [760, 440]]
        for kind, extra in [("global", {"space": "ground"}), ("local", {"limb": "left_hand"}),
                            ("one-stage-limb", {"limb": "left_hand", "placement": {"translation": [0, 0, 0], "yaw": 0}})]:
            for partial in (True, False):
                found = self.post(f"api/query/{kind}", {"points": stroke, "camera": camera, "partial": partial,
                                                        **extra}, timeout=600).json()["matches"]
        window = found[0]["window"]
        self.post("api/compose", {"global": {"window": window}, "limbs": {"left_hand": window}}, timeout=600)


@pytest.fixture(scope="session")
def server(tmp_path_factory):
    folder = tmp_path_factory.mktemp("e2e-server")
    s = Server(folder / "designs.sqlite", folder / "serve.log")
    s.start()
    s.warm_up()
    yield s
    s.stop()


@pytest.fixture(scope="session")
def browser():
    if not os.access(CHROMIUM, os.X_OK):
        pytest.fail(f"{CHROMIUM} not found: install Debian's chromium (make chromium)")
    from playwright.sync_api import sync_playwright

    with sync_playwright() as playwright:
        b = playwright.chromium.launch(executable_path=CHROMIUM, args=CHROMIUM_ARGS)
        yield b
        b.close()


@pytest.fixture(scope="session")
def artifacts() -> Path:
    ARTIFACTS.mkdir(exist_ok=True)
    return ARTIFACTS
