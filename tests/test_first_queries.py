"""A new user's first strokes: after the set-up step, the first query of every kind answers at once.

On a fresh kernel cache folder, the set-up step ``make setup`` runs
(``python -m dualmotion.server.warm_up``) compiles the search engine, with a
progress bar. A ``dualmotion serve`` started afterwards loads it before it
prints its address; then it answers the first query of each kind, as the page
asks it (with the stroke's times), within 3 s (compiling one kind took 15-30 s,
all of them about 100 s, on two cores), and composes the first design bent
onto its stroke, compiling nothing: the cache folder is as the set-up step left
it. ``pytest -s`` prints the set-up time, the time to the address and each
first answer's.
"""

from __future__ import annotations

import os
import subprocess
import sys
import time
from pathlib import Path

import httpx
import numpy as np
import pytest

from dualmotion.kernel_cache import BASE_VARIABLE, WARMED
from dualmotion.sketch import Orbit, local_camera

FIRST_ANSWER_SECONDS = 3.0
CAMERA = Orbit(target=[1.8, 0.0, 2.5], azimuth=-2.4, elevation=0.95, distance=10.0).camera(1280, 800)
LIMB_CAMERA = local_camera(radius=2.5, azimuth=0.0, elevation=0.2, width=800, height=600)


def ground(points) -> list:
    points = np.asarray(points, float)
    return CAMERA.project(np.c_[points[:, 0], np.zeros(len(points)), points[:, 1]])[0].tolist()


def walk() -> list:
    """3 m, veering left: one window's path."""
    t = np.linspace(0, 1, 30)
    return ground(np.c_[0.8 * t ** 2, 3 * t])


def long_walk() -> list:
    """4 m forward, a quarter turn to the left, 3 m on: a sequence of segments."""
    turn = np.linspace(0, np.pi / 2, 20)[1:]
    return ground(np.r_[np.c_[np.zeros(40), np.linspace(0, 4, 40)], np.c_[0.6 - 0.6 * np.cos(turn), 4 + 0.6 * np.sin(turn)],
                        np.c_[np.linspace(0.6, 3.6, 30)[1:], np.full(29, 4.6)]])


def wave(limb: str) -> list:
    """A small loop where the limb's end can be, in the body frame (+X the character's left)."""
    t = np.linspace(0, 2 * np.pi, 30)
    side = 0.3 if limb.startswith("left") else -0.3 if limb.startswith("right") else 0.0
    height = {"head": 0.6, "left_hand": 0.2, "right_hand": 0.2}.get(limb, -0.8)
    return LIMB_CAMERA.project(np.c_[side + 0.15 * np.sin(t), height + 0.2 * np.sin(2 * t), 0.2 + 0.1 * np.cos(t)])[0].tolist()


def drawn(points: list) -> dict:
    """A stroke as the page sends it: its points and when each was drawn (30 points a second)."""
    return {"points": points, "times": (np.arange(len(points)) / 30).tolist()}


def cache_files(folder: Path) -> dict:
    return {p.relative_to(folder): (p.stat().st_size, p.stat().st_mtime_ns) for p in folder.rglob("*") if p.is_file()}


@pytest.fixture(scope="module")
def fresh_cache(tmp_path_factory) -> dict:
    """The environment of a fresh kernel cache folder, after the set-up step has run in it."""
    base = tmp_path_factory.mktemp("kernels")
    env = {**os.environ, BASE_VARIABLE: str(base), "NUMBA_CACHE_DIR": str(base)}
    start = time.perf_counter()
    done = subprocess.run([sys.executable, "-m", "dualmotion.server.warm_up"], env=env, capture_output=True,
                          text=True, timeout=1800)
    assert done.returncode == 0, done.stderr[-3000:]
    assert "Compiling the search engine" in done.stderr  # the progress bar
    print(f"\nset-up step on a fresh kernel cache: {time.perf_counter() - start:.1f} s")
    (warmed,) = base.rglob(WARMED)
    return {"env": env, "folder": warmed.parent}


def test_after_the_setup_step_every_first_query_answers_within_three_seconds(fresh_cache, tmp_path):
    folder = fresh_cache["folder"]
    compiled = cache_files(folder)
    started = time.perf_counter()
    serve = subprocess.Popen([sys.executable, "-m", "dualmotion.cli", "serve", "--port", "0", "--designs",
                              str(tmp_path / "designs.sqlite")], env=fresh_cache["env"], stdout=subprocess.PIPE,
                             stderr=subprocess.PIPE, text=True)
    try:
        url = serve.stdout.readline().split()[-1]
        print(f"serve printed its address after {time.perf_counter() - started:.1f} s")
        times = {}

        def first(kind: str, path: str, body: dict) -> dict:
            start = time.perf_counter()
            response = httpx.post(url + path, json=body, timeout=120)
            times[kind] = time.perf_counter() - start
            assert response.status_code == 200, response.text
            return response.json()

        camera, limb_camera = CAMERA.to_json(), LIMB_CAMERA.to_json()
        first("global while drawing", "api/query/global", {**drawn(walk()[:15]), "camera": camera,
                                                            "space": "ground", "partial": True})
        body = first("global", "api/query/global", {**drawn(walk()), "camera": camera, "space": "ground"})
        best = body["matches"][0]
        design = {"global": {"window": best["window"], "placement": best["placement"]}, "limbs": {}}
        for limb in ("head", "left_hand", "right_hand", "left_foot", "right_foot"):
            first(f"local {limb.replace('_', ' ')}", "api/query/local",
                  {"limb": limb, **drawn(wave(limb)), "camera": limb_camera, "design": design})
        first("one-stage", "api/query/one-stage-limb", {"limb": "left_hand", **drawn(walk()), "camera": camera,
                                                        "design": design})
        first("composed, following its stroke", "api/compose",
              {**design, "follow": {"points": walk(), "camera": camera}})
        sequences = first("sequence", "api/query/sequence", {**drawn(long_walk()), "camera": camera})["sequences"]
        assert len(sequences[0]["segments"]) >= 2
        first("limb over a sequence", "api/query/sequence",
              {**drawn(wave("left_hand")), "camera": limb_camera, "limb": "left_hand",
               "design": {"segments": sequences[0]["segments"]}})
    finally:
        serve.terminate()
        serve.wait(30)
    print("first answers: " + ", ".join(f"{kind} {seconds:.2f} s" for kind, seconds in times.items()))
    assert {kind: seconds for kind, seconds in times.items() if seconds > FIRST_ANSWER_SECONDS} == {}
    now = cache_files(folder)
    # Nothing was compiled: the set-up step had done it all.
    assert sorted(str(f) for f in now if compiled.get(f) != now[f]) == []
