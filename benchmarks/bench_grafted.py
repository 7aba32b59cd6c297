"""Local queries on the body a limb will be grafted onto, against the body-free query of the same strokes.

For random designs of the default database (a body, and for half of them
another limb already chosen) and every limb: the first query after the body
changes (it builds the design's grafted paths and index; the per-database
chain frames are built once beforehand and timed apart), later queries on
the same body, partial strokes (prefixes of 10%..100%, as while drawing),
and the body-free query (each window on its own torso) on the same strokes.
Strokes are grafted paths of random windows through a random local camera,
with the slow wobble and jitter of a hand.
"""

from __future__ import annotations

import json
import math
import time
from pathlib import Path

import numpy as np

from benchmarks.bench_retrieval import hand_noise
from dualmotion.compose import Design, compose
from dualmotion.database import LIMBS, Database
from dualmotion.motion.body_paths import body_paths
from dualmotion.retrieval import query_global, query_local
from dualmotion.retrieval.grafted import grafted_candidates
from dualmotion.sketch import local_camera

BODIES = 12  # designs per limb
LATER = 20  # queries per design after the first


def strokes(db, design: Design, limb: str, rng, count: int):
    """Casual strokes over the limb of random windows grafted onto ``design`` (by ``compose``, so that
    nothing of the engine is built before the timed first query), each with its camera."""
    profile = db.profile_of(db.window_index(design.global_window))
    whole = np.flatnonzero(db.window_frames == db.window_length)  # a shorter limb window cannot be grafted
    out = []
    while len(out) < count:
        camera = local_camera(rng.uniform(2, 3.5), rng.uniform(-math.pi, math.pi), rng.uniform(-0.2, 0.6), 800, 600)
        motion = compose(db, design.with_limb(limb, db.window_ids[rng.choice(whole)]))
        pixels, in_front = camera.project(body_paths(motion, profile).limbs[:, LIMBS.index(limb)])
        if in_front.all() and np.ptp(pixels, axis=0).max() > 20:
            out.append((pixels + hand_noise(rng, len(pixels)), camera))
    return out


def timed(query) -> float:
    start = time.perf_counter()
    query()
    return (time.perf_counter() - start) * 1000


def run(out_dir: Path) -> None:
    db = Database.open_default()
    rng = np.random.default_rng(31)
    figures = {"bodies_per_limb": BODIES, "later_per_body": LATER, "limbs": {}}
    print(f"{'limb':<11} {'setup ms':>9} {'first p50':>10} {'first max':>10} {'later p50':>10} {'later p95':>10} "
          f"{'body-free':>10} {'ratio':>6} {'partial/s':>10}")
    whole = np.flatnonzero(db.window_frames == db.window_length)
    # The search kernels load from their cache on first call (tens of ms, once per process): a global
    # query (the same kernels, and none of a limb's arrays) before anything is timed.
    points, camera = strokes(db, Design(db.window_ids[0]), LIMBS[0], np.random.default_rng(0), 1)[0]
    query_global(db, points, camera)
    query_global(db, points[: len(points) // 2], camera, partial=True)
    for limb in LIMBS:
        setup = timed(lambda: grafted_candidates(db, Design(db.window_ids[0]), limb))  # per database, once
        first, later, free, partial = [], [], [], []
        for b in range(BODIES):
            body = db.window_ids[rng.integers(db.n_windows)]
            other = [o for o in LIMBS if o != limb][b % 4]
            design = Design(body, limbs={other: db.window_ids[rng.choice(whole)]} if b % 2 else {})
            drawn = strokes(db, design, limb, rng, LATER + 1)
            first.append(timed(lambda: query_local(db, limb, *drawn[0], design=design)))
            for points, camera in drawn[1:]:
                later.append(timed(lambda: query_local(db, limb, points, camera, design=design)))
                free.append(timed(lambda: query_local(db, limb, points, camera)))
            for points, camera in drawn[1:5]:
                for tenth in range(1, 11):
                    prefix = points[:max(2, len(points) * tenth // 10)]
                    partial.append(timed(lambda: query_local(db, limb, prefix, camera, partial=True, design=design)))
        row = {"setup_ms": setup, "first_p50_ms": float(np.median(first)), "first_max_ms": float(np.max(first)),
               "later_p50_ms": float(np.median(later)), "later_p95_ms": float(np.percentile(later, 95)),
               "body_free_p50_ms": float(np.median(free)),
               "ratio_to_body_free": float(np.median(later) / np.median(free)),
               "partial_queries_per_s": float(1000 / np.mean(partial))}
        figures["limbs"][limb] = row
        print(f"{limb:<11} {setup:>9.0f} {row['first_p50_ms']:>10.1f} {row['first_max_ms']:>10.1f} "
              f"{row['later_p50_ms']:>10.2f} {row['later_p95_ms']:>10.2f} {row['body_free_p50_ms']:>10.2f} "
              f"{row['ratio_to_body_free']:>6.2f} {row['partial_queries_per_s']:>10.0f}", flush=True)
    print("\nsetup: the database's chain frames and body-free index for the limb, built once per database; "
          "first: a new design's first query, building its grafted paths (the chain's bone sums for a body "
          "skeleton not seen lately too); ratio: later p50 over body-free p50")
    (out_dir / "grafted.json").write_text(json.dumps(figures, indent=2))
