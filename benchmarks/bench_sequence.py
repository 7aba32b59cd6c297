"""Sequence queries: time to the top 5 sequences for long strokes, and partial queries while drawing.

Strokes are real paths made long: windows of the default database chained
end to end, each turned to continue the one before, until the route lasts
5, 20 or 60 seconds of their own motion; seen from above through a global
camera with the slow wobble and jitter of a hand. The one-window ground
query on the first part of each stroke is the baseline, in the same run.
Partial queries replay a 20-second stroke's prefixes from 10% to 100%.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from benchmarks.bench_grafted import timed
from benchmarks.bench_retrieval import hand_noise
from dualmotion.database import Database
from dualmotion.motion.body_frame import yaw_rotation
from dualmotion.retrieval import query_global
from dualmotion.retrieval.sequence import query_sequence
from dualmotion.sketch import Orbit

SECONDS = (5, 20, 60)
STROKES = 8


def long_route(db, seconds: float, rng) -> np.ndarray:
    """A ground route ``(n, 3)`` of windows chained end to end, lasting ``seconds`` of their motion."""
    paths = db.global_trajectories()
    moving = np.flatnonzero(np.linalg.norm(paths[:, -1], axis=1) > 2.0)  # windows that go somewhere
    route, heading = [np.zeros(3)], 0.0
    frames = 0
    while frames < seconds * db.fps:
        path = paths[rng.choice(moving)].astype(float)
        turn = heading - np.arctan2(path[-1, 0], path[-1, 1])
        ground = yaw_rotation(turn).apply(np.c_[path[:, 0], np.zeros(len(path)), path[:, 1]]) + route[-1]
        route.extend(ground[1:])
        heading += rng.normal(0, 0.4)
        frames += len(path)
    return np.array(route[: int(seconds * db.fps)])


def stroke_of(route: np.ndarray, rng):
    centre = (route.min(axis=0) + route.max(axis=0)) / 2
    extent = float(np.ptp(route, axis=0).max())
    camera = Orbit(target=centre, azimuth=0.0, elevation=1.2, distance=1.3 * extent + 4).camera(1280, 800)
    pixels = camera.project(route[::3])[0]
    return pixels + hand_noise(rng, len(pixels)), camera


def run(out_dir: Path) -> None:
    db = Database.open_default()
    rng = np.random.default_rng(5)
    figures = {"strokes": STROKES, "seconds": {}}
    print(f"{'stroke':>8} {'parts':>6} {'top-5 p50':>10} {'p95':>8} {'one-window query p50':>21} {'exact':>6}")
    for seconds in SECONDS:
        drawn = [stroke_of(long_route(db, seconds, rng), rng) for _ in range(STROKES)]
        query_sequence(db, *drawn[0])  # kernels and indexes
        ms, single, parts, exact = [], [], [], 0
        for points, camera in drawn:
            found = []
            ms.append(timed(lambda: found.extend(query_sequence(db, points, camera, k=5))))
            parts.append(len(found[0].segments))
            exact += found[0].exact
            head = points[: max(2, len(points) * 4 // int(seconds * 1.3 + 4))]
            single.append(timed(lambda: query_global(db, head, camera, "ground", 5)))
        row = {"parts_mean": float(np.mean(parts)), "p50_ms": float(np.median(ms)), "p95_ms": float(np.percentile(ms, 95)),
               "one_window_p50_ms": float(np.median(single)), "exact_share": exact / STROKES}
        figures["seconds"][seconds] = row
        print(f"{seconds:>6} s {row['parts_mean']:>6.1f} {row['p50_ms']:>8.1f} ms {row['p95_ms']:>6.1f} ms "
              f"{row['one_window_p50_ms']:>18.2f} ms {row['exact_share']:>6.0%}", flush=True)
    points, camera = stroke_of(long_route(db, 20, rng), rng)
    prefixes = [points[: max(2, len(points) * tenth // 10)] for tenth in range(1, 11)]
    partial = [timed(lambda: query_sequence(db, p, camera, partial=True)) for p in prefixes]
    figures["partial_20s_queries_per_s"] = float(1000 / np.mean(partial))
    print(f"\npartial queries on a 20 s stroke (its prefixes 10%..100%): {figures['partial_20s_queries_per_s']:.0f}/s, "
          f"slowest {max(partial):.0f} ms")
    (out_dir / "sequence.json").write_text(json.dumps(figures, indent=2))
