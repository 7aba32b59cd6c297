"""`dualmotion serve` as people start it: a real process on a free loopback port."""

from __future__ import annotations

import json
import subprocess
import sys
import urllib.request
from contextlib import contextmanager

import pytest


@contextmanager
def serving(*args: str):
    """A running ``dualmotion serve`` and the URL it printed; stopped on exit."""
    process = subprocess.Popen([sys.executable, "-m", "dualmotion.cli", "serve", "--port", "0", *args],
                               stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        line = process.stdout.readline()
        if not line:
            pytest.fail(f"serve exited: {process.wait(10)} {process.stderr.read()}")
        yield line, process
    finally:
        process.terminate()
        process.wait(10)


def get_json(url: str):
    with urllib.request.urlopen(url, timeout=30) as response:
        return json.load(response)


def test_serve_prints_its_url_on_loopback_and_answers(tmp_path):
    with serving("--designs", str(tmp_path / "designs.sqlite")) as (line, _):
        assert line.startswith("DualMotion running at http://127.0.0.1:") and line.endswith("/\n")
        url = line.split()[-1]
        assert get_json(url + "api/info")["windows"] > 0
        with urllib.request.urlopen(url, timeout=30) as page:
            assert page.headers["content-type"].startswith("text/html")


def test_serve_keeps_a_corrupt_designs_file_aside_and_says_so(tmp_path):
    path = tmp_path / "designs.sqlite"
    path.write_bytes(b"not a database at all\n" * 50)
    with serving("--designs", str(path)) as (line, process):
        assert get_json(line.split()[-1] + "api/designs") == []
    (aside,) = tmp_path.glob("designs.sqlite.corrupt-*")
    assert aside.read_bytes() == b"not a database at all\n" * 50
    assert "kept as" in process.stderr.read()


def test_serve_refuses_a_busy_port_with_a_clear_message(tmp_path):
    with serving("--designs", str(tmp_path / "a.sqlite")) as (line, _):
        port = line.rstrip("/\n").rsplit(":", 1)[1]
        busy = subprocess.run([sys.executable, "-m", "dualmotion.cli", "serve", "--port", port,
                               "--designs", str(tmp_path / "b.sqlite")], capture_output=True, text=True, timeout=60)
    assert busy.returncode == 1 and f"cannot listen on 127.0.0.1:{port}" in busy.stderr
