"""Compiled kernels follow their source: an edit is seen at once, with no cache to clear by hand.

numba's own cache checks only the file defining a kernel, so a kernel
calling one from another file would keep the old callee compiled in. Each
test runs a copy of the package in fresh interpreters: the kernel
``candidates.ground_yaw`` (in retrieval/candidates.py) ends with a call to
``turn.wrap`` (in retrieval/turn.py), and the copy's ``wrap`` is edited.
"""

from __future__ import annotations

import json
import math
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

import dualmotion
from dualmotion.kernel_cache import BASE_VARIABLE, PREFIX

RUN = """
import json, numpy as np, numba
from dualmotion.retrieval.candidates import ground_yaw
path = np.array([[0.0, 0.0], [1.0, 1.0], [2.0, 2.0]], dtype=np.float32)  # heading 45 degrees
yaw = ground_yaw(path, np.array([0.0, 0.0, 2.0, np.inf, 1.0]))  # turned to a stroke heading 2 rad
print(json.dumps({"cache": numba.config.CACHE_DIR, "yaw": yaw, "hits": sum(ground_yaw.stats.cache_hits.values())}))
"""
WRAP = "    return math.atan2(math.sin(angle), math.cos(angle))\n"
YAW = 2 - math.pi / 4


@pytest.fixture
def package(tmp_path) -> Path:
    """A copy of the package's Python modules (no page, no database) to edit."""
    shutil.copytree(Path(dualmotion.__file__).parent, tmp_path / "src" / "dualmotion",
                    ignore=shutil.ignore_patterns("web", "__pycache__", "*.dmdb"))
    return tmp_path / "src" / "dualmotion"


def run(package: Path, **env: str) -> dict:
    """What RUN prints, run on ``package`` with none of this process's cache settings."""
    clean = {k: v for k, v in os.environ.items() if k not in ("NUMBA_CACHE_DIR", BASE_VARIABLE)}
    done = subprocess.run([sys.executable, "-c", RUN], env={**clean, "PYTHONPATH": str(package.parent), **env},
                          cwd=package.parent, capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr[-2000:]
    return json.loads(done.stdout)


def test_an_edit_to_a_called_kernel_is_seen_without_clearing_caches(package):
    first = run(package)
    assert first["yaw"] == pytest.approx(YAW)
    assert Path(first["cache"]).parent == package / "__pycache__" and Path(first["cache"]).name.startswith(PREFIX)
    again = run(package)
    assert again == {**first, "hits": 1}  # the second run loads the compiled kernel from the cache

    turn = package / "retrieval" / "turn.py"
    assert turn.read_text().count(WRAP) == 1
    turn.write_text(turn.read_text().replace(WRAP, WRAP.rstrip() + " + 1.0\n"))
    edited = run(package)
    assert edited["cache"] != first["cache"] and edited["hits"] == 0
    assert edited["yaw"] == pytest.approx(YAW + 1.0)
    assert not Path(first["cache"]).exists()  # the stale cache is gone
    assert run(package) == {**edited, "hits": 1}


def test_a_read_only_install_still_runs_its_kernels(package, tmp_path):
    (package / "__pycache__").write_text("")  # nothing can be made under it, whoever runs
    (tmp_path / "no-cache").write_text("")
    temporary = tmp_path / "tmp"
    temporary.mkdir()
    result = run(package, XDG_CACHE_HOME=str(tmp_path / "no-cache"), TMPDIR=str(temporary))
    assert Path(result["cache"]).parent == temporary
    assert result["yaw"] == pytest.approx(YAW)
    assert list(temporary.iterdir()) == []  # removed at exit


def test_a_numba_cache_dir_of_the_users_holds_the_cache(package, tmp_path):
    first = run(package, NUMBA_CACHE_DIR=str(tmp_path / "mine"))
    assert Path(first["cache"]).is_relative_to(tmp_path / "mine") and Path(first["cache"]).name.startswith(PREFIX)
    assert run(package, NUMBA_CACHE_DIR=str(tmp_path / "mine"))["hits"] == 1
    assert not list((package / "__pycache__").glob(PREFIX + "*"))
