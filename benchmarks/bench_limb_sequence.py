"""Limb strokes over sequence designs: the first query on a new design (its composite and every part's
grafted candidates built) and later ones (kept), for 5, 20 and 60 second designs.

Designs are the best sequences for long routes (as bench_sequence draws them); each stroke is a limb
path the design could have, random windows as its pieces, seen through a local camera with a hand's
wobble and jitter.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from benchmarks.bench_grafted import timed
from benchmarks.bench_retrieval import hand_noise
from benchmarks.bench_sequence import long_route, stroke_of
from dualmotion.compose.pieces import Piece
from dualmotion.compose.sequence_design import SequenceDesign, compose_design
from dualmotion.database import Database
from dualmotion.motion.body_paths import body_paths
from dualmotion.motion.profile import LIMBS
from dualmotion.retrieval.limb_sequence import query_limb_sequence
from dualmotion.retrieval.sequence import query_sequence
from dualmotion.sketch import local_camera

SECONDS = (5, 20, 60)
DESIGNS = 3
BENCH_LIMBS = ("left_hand", "head", "right_foot")


def drawn_limb(db, design: SequenceDesign, limb: str, rng):
    """A casual stroke of ``limb`` over the whole design, its pieces random whole windows, and its camera."""
    frames = sum(s.stop - s.start for s in design.segments)
    long_enough = np.flatnonzero(db.window_frames >= db.window_length)
    pieces = [Piece(db.window_ids[rng.choice(long_enough)], at, min(db.window_length, frames - at))
              for at in range(0, frames, db.window_length)]
    motion = compose_design(db, design.with_pieces(limb, pieces))
    path = body_paths(motion, db.profiles[0]).limbs[:, LIMBS.index(limb)]
    camera = local_camera(2.5, rng.uniform(-1, 1), rng.uniform(0, 0.4), 800, 600)
    pixels = camera.project(path[::3])[0]
    return pixels + hand_noise(rng, len(pixels)), camera


def run(out_dir: Path) -> None:
    db = Database.open_default()
    rng = np.random.default_rng(9)
    figures = {}
    print(f"{'design':>7} {'limb':>11} {'parts':>6} {'first p50':>10} {'max':>8} {'later p50':>10} {'exact':>6}")
    for seconds in SECONDS:
        designs = [SequenceDesign(tuple(query_sequence(db, *stroke_of(long_route(db, seconds, rng), rng), k=1)[0]
                                        .segments)) for _ in range(DESIGNS)]
        for limb in BENCH_LIMBS:
            first, later, exact, parts = [], [], 0, 0
            for design in designs:
                points, camera = drawn_limb(db, design, limb, rng)
                found = []
                first.append(timed(lambda: found.extend(query_limb_sequence(db, limb, points, camera, design))))
                later.append(timed(lambda: query_limb_sequence(db, limb, points, camera, design)))
                exact += found[0].exact
                parts = len(found[0].pieces)
            row = {"parts": parts, "first_p50_ms": float(np.median(first)), "first_max_ms": float(max(first)),
                   "later_p50_ms": float(np.median(later)), "exact_share": exact / DESIGNS}
            figures[f"{seconds}s {limb}"] = row
            print(f"{seconds:>5} s {limb:>11} {parts:>6} {row['first_p50_ms']:>7.0f} ms {row['first_max_ms']:>5.0f} ms "
                  f"{row['later_p50_ms']:>7.0f} ms {row['exact_share']:>6.0%}", flush=True)
    (out_dir / "limb_sequence.json").write_text(json.dumps(figures, indent=2))
