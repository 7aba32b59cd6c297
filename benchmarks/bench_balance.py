"""Balance after grafting: what it costs, and what ranking on the body before it changes.

Cost: random designs of the default database (a left leg grafted, or both hands), composed with and
without the balance, 100 frames each; and 20 s sequence designs (the best sequence for a long route, as
bench_sequence draws them) with a leg and a hand grafted on pieces. The balance's cost is the difference,
and its ratio to the composition without it, measured in the same run.

Ranking: local queries about random designs with a left leg grafted (the balance moves the pelvis most
there), for a hand, the head or the right foot, strokes drawn over random grafted windows. The queries
rank every window grafted onto the body as its other limbs balance it, and show their five composed
balanced with them; here the best ``POOL`` they rank are all composed balanced and ranked again by the
distance on those paths, and the two top fives compared (windows in common; whether the best one is
the same). How far the ranking's own paths (the shadows drawn while the pen moves) are from the
balanced limb, in % of the canvas diagonal, is measured on the shown five.
"""

from __future__ import annotations

import json
import math
import time
from dataclasses import replace
from pathlib import Path

import numpy as np

from benchmarks.bench_grafted import strokes
from benchmarks.bench_sequence import long_route, stroke_of
from dualmotion.compose import Design, compose
from dualmotion.compose.pieces import Piece
from dualmotion.compose.sequence_design import SequenceDesign, compose_design
from dualmotion.database import Database
from dualmotion.retrieval import query_local
from dualmotion.retrieval.grafted import grafted_candidates
from dualmotion.retrieval.sequence import query_sequence

DESIGNS = 12  # per kind, 100 frames
SEQUENCES = 3  # 20 s
QUERIES = 12
POOL = 30  # matches composed balanced per query to rank again


def timed(work) -> float:
    start = time.perf_counter()
    work()
    return (time.perf_counter() - start) * 1000


def cost(db, rng) -> dict:
    whole = np.flatnonzero(db.window_frames == db.window_length)
    rows = {}
    for kind in ("left leg", "both hands"):
        plain, balanced = [], []
        for _ in range(DESIGNS):
            left, right = (db.window_ids[int(w)] for w in rng.choice(whole, 2))
            limbs = {"left_foot": left} if kind == "left leg" else {"left_hand": left, "right_hand": right}
            design = Design(db.window_ids[int(rng.choice(whole))], limbs=limbs)
            compose(db, design)  # kernels and windows loaded
            plain.append(timed(lambda: compose(db, replace(design, balance=False))))
            balanced.append(timed(lambda: compose(db, design)))
        rows[f"100 frames, {kind}"] = (plain, balanced)
    plain, balanced = [], []
    for _ in range(SEQUENCES):
        segments = query_sequence(db, *stroke_of(long_route(db, 20, rng), rng), k=1)[0].segments
        frames = sum(s.stop - s.start for s in segments)
        design = SequenceDesign(tuple(segments), {
            "left_foot": (Piece(db.window_ids[int(rng.choice(whole))], frames // 3),),
            "right_hand": (Piece(db.window_ids[int(rng.choice(whole))], frames // 2),)})
        compose_design(db, design)
        plain.append(timed(lambda: compose_design(db, replace(design, balance=False))))
        balanced.append(timed(lambda: compose_design(db, design)))
    rows["20 s sequence, leg + hand"] = (plain, balanced)
    print(f"{'design':<28} {'compose':>9} {'+ balance':>10} {'balance':>9} {'ratio':>6}")
    figures = {}
    for name, (plain, balanced) in rows.items():
        p, b = float(np.median(plain)), float(np.median(balanced))
        figures[name] = {"compose_ms": p, "balanced_ms": b, "balance_ms": b - p, "ratio": (b - p) / p}
        print(f"{name:<28} {p:>6.1f} ms {b:>7.1f} ms {b - p:>6.1f} ms {(b - p) / p:>5.1f}x", flush=True)
    return figures


def ranking(db, rng) -> dict:
    whole = np.flatnonzero(db.window_frames == db.window_length)
    common, same_best, shadows = [], 0, []
    for q in range(QUERIES):
        limb = ("left_hand", "head", "right_foot")[q % 3]
        design = Design(db.window_ids[int(rng.choice(whole))], limbs={"left_foot": db.window_ids[int(rng.choice(whole))]})
        points, camera = strokes(db, design, limb, rng, 1)[0]
        shown = query_local(db, limb, points, camera, k=5, design=design)
        # The best POOL the ranking finds, each composed balanced and sorted by its distance then.
        pool = query_local(db, limb, points, camera, k=POOL, design=design)
        best = [m.window for m in pool[:5]]
        common.append(len({m.window for m in shown} & set(best)))
        same_best += shown[0].window == best[0]
        # What the ranking drew for the shown five (the shadows while the pen moves), against them.
        ranked = grafted_candidates(db, design, limb).candidates
        diagonal = math.hypot(camera.width, camera.height)
        for m in shown:
            before = camera.project(ranked.points[ranked.row_of[db.window_index(m.window)]].astype(float))[0]
            if len(before) == len(m.polyline):
                shadows.append(np.linalg.norm(before - m.polyline, axis=1).max() / diagonal * 100)
    figures = {"queries": QUERIES, "pool": POOL, "top5_in_common_mean": float(np.mean(common)),
               "top5_all_same": float(np.mean(np.array(common) == 5)), "best_same": same_best / QUERIES,
               "partial_shadow_off_pct": {"p50": float(np.median(shadows)), "p95": float(np.percentile(shadows, 95)),
                                          "max": float(np.max(shadows))}}
    print(f"\nranking before the candidate's own balance, {QUERIES} queries about designs with a left leg grafted: "
          f"of the top five re-ranked on balanced paths (best {POOL}), {figures['top5_in_common_mean']:.2f} in "
          f"common on average, all five in {figures['top5_all_same']:.0%}, the same best in {figures['best_same']:.0%}")
    off = figures["partial_shadow_off_pct"]
    print(f"shadows while drawing (the ranking's) off the balanced limb by p50 {off['p50']:.2f} %, "
          f"p95 {off['p95']:.2f} %, max {off['max']:.2f} % of the canvas diagonal", flush=True)
    return figures


def run(out_dir: Path) -> None:
    db = Database.open_default()
    rng = np.random.default_rng(22)
    figures = {"cost": cost(db, rng), "ranking": ranking(db, rng)}
    (out_dir / "balance.json").write_text(json.dumps(figures, indent=2))
