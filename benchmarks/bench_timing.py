"""Timed strokes against untimed ones: what carrying the pen's times costs each kind of query.

Every stroke is a real path (a window's centre of mass, a limb on a body, a long route of windows
chained end to end) through a random camera with the slow wobble and jitter of a hand, its points
timed at the path's own frames, the whole stroke drawn up to a fifth too slow or too fast. Each
stroke is queried untimed and timed, one after the other, so both see the same machine, three
times, each keeping its fastest; the ratio of their medians is the cost of the timing (target: at most 1.3). A timed long stroke is cut
finer where it is drawn slowly (no part lasts longer than a window), and a sequence's cost
(its parts' searches, the bound's nearest poses at each junction, its five best composed) grows with
its parts: so a sequence is also timed per part of it, and part by part, the same parts searched
untimed and timed.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np

from benchmarks.bench_grafted import strokes as grafted_strokes, timed
from benchmarks.bench_limb_sequence import drawn_limb
from benchmarks.bench_retrieval import global_strokes, local_strokes
from benchmarks.bench_sequence import long_route, stroke_of
from dualmotion.compose import Design
from dualmotion.compose.sequence_design import SequenceDesign
from dualmotion.database import Database
from dualmotion.retrieval import query_global, query_local, query_one_stage_limb
from dualmotion.retrieval.limb_sequence import query_limb_sequence
from dualmotion.retrieval.sequence import CANDIDATES, _part_options, query_sequence
from dualmotion.retrieval.stroke_parts import part_cuts, timed_parts
from dualmotion.retrieval.timing import pace_weight
from dualmotion.sketch.stroke import clean_timed_stroke

STROKES = 100
SEQUENCES = 16
RUNS = 3  # each stroke's time is its best of this many, untimed and timed in turn: the machine's hiccups left out
LIMB = "right_hand"


def times_of(points: np.ndarray, fps: float, rng, step: int = 1) -> np.ndarray:
    """Each point a frame (``step`` frames) apart, the whole drawn up to a fifth off the path's pace."""
    return np.arange(len(points)) * step / fps * math.exp(rng.uniform(-0.2, 0.2))


def kinds(db, rng) -> dict:
    """Per kind of query, ``(strokes, query)``: each stroke ``(points, times, camera)``, and the query
    taking ``(points, camera, times)``."""
    fps = db.fps
    # Unbalanced: a balanced design's whole-stroke matches are composed balanced once each and kept, so
    # whichever of a stroke's two queries ran first would pay for both (bench_balance measures that).
    body = Design(db.window_ids[int(np.flatnonzero(db.window_frames == db.window_length)[1234])], balance=False)
    routes = [stroke_of(long_route(db, 10, rng), rng) for _ in range(SEQUENCES)]
    design = SequenceDesign(tuple(query_sequence(db, *routes[0], k=1)[0].segments))
    timed_strokes = lambda made, step=1: [(p, times_of(p, fps, rng, step), c) for p, c in made]
    limb_over = [drawn_limb(db, design, LIMB, rng) for _ in range(SEQUENCES)]
    return {
        "global screen": (timed_strokes(global_strokes(db, rng, STROKES)),
                          lambda p, c, t: query_global(db, p, c, "screen", times=t)),
        "global ground": (timed_strokes(global_strokes(db, rng, STROKES)),
                          lambda p, c, t: query_global(db, p, c, "ground", times=t)),
        "global partial": ([(p[: len(p) // 2], t[: len(p) // 2], c)
                            for p, t, c in timed_strokes(global_strokes(db, rng, STROKES))],
                           lambda p, c, t: query_global(db, p, c, "ground", partial=True, times=t)),
        "local, body-free": (timed_strokes(local_strokes(db, rng, STROKES)),
                             lambda p, c, t: query_local(db, LIMB, p, c, times=t)),
        "local, on a body": (timed_strokes(grafted_strokes(db, body, LIMB, rng, STROKES)),
                             lambda p, c, t: query_local(db, LIMB, p, c, design=body, times=t)),
        "one-stage": (timed_strokes(global_strokes(db, rng, STROKES)),
                      lambda p, c, t: query_one_stage_limb(db, LIMB, p, c, design=body, times=t)),
        "sequence, 10 s": (timed_strokes(routes, 3), lambda p, c, t: query_sequence(db, p, c, times=t)),
        "sequence, per part": (_parts_of(db, timed_strokes(routes, 3)),
                               lambda part, lam, timed: _part_options(db, part if timed is None else timed, CANDIDATES,
                                                                      0.0 if timed is None else lam)),
        "limb over a sequence": (timed_strokes(limb_over, 3),
                                 lambda p, c, t: query_limb_sequence(db, LIMB, p, c, design, times=t)),
    }


def _parts_of(db, strokes) -> list:
    """Every part of timed long strokes as ``(untimed part, timed part, lam)``, in the places of a
    stroke's ``(points, times, camera)``."""
    out = []
    for points, seconds, camera in strokes:
        stroke, seconds = clean_timed_stroke(points, seconds)
        path = camera.unproject_to_ground(stroke)[:, [0, 2]]
        cuts = part_cuts(path, seconds, db.window_length / db.fps)
        n, lam = len(cuts) - 1, pace_weight(path, seconds)
        out += list(zip(timed_parts(path, n, 0.0, cuts), timed_parts(np.column_stack([path, seconds]), n, lam, cuts),
                        [lam] * n))
    return out


def _per_part(db, strokes, untimed: list, with_times: list) -> dict:
    """A whole sequence's cost per part it was cut into, untimed and timed (medians over the strokes),
    printed as a row."""
    parts = {False: [], True: []}
    for points, seconds, camera in strokes:
        stroke, seconds = clean_timed_stroke(points, seconds)
        path = camera.unproject_to_ground(stroke)[:, [0, 2]]
        for is_timed in parts:
            parts[is_timed].append(len(part_cuts(path, seconds if is_timed else None, db.window_length / db.fps)) - 1)
    row = {"untimed_parts": int(sum(parts[False])), "timed_parts": int(sum(parts[True])),
           "untimed_p50_ms": float(np.median(np.array(untimed) / parts[False])),
           "timed_p50_ms": float(np.median(np.array(with_times) / parts[True]))}
    row["ratio"] = row["timed_p50_ms"] / row["untimed_p50_ms"]
    print(f"{'  per part of it':<22} {row['untimed_parts']:>3}/{row['timed_parts']:<3} {row['untimed_p50_ms']:>9.2f} ms "
          f"{row['timed_p50_ms']:>7.2f} ms {row['ratio']:>6.2f}   (parts untimed/timed)", flush=True)
    return row


def run(out_dir: Path) -> None:
    db = Database.open_default()
    rng = np.random.default_rng(18)
    figures = {}
    print(f"{'query':<22} {'strokes':>7} {'untimed p50':>12} {'timed p50':>10} {'ratio':>6} {'timed p95':>10}")
    for kind, (strokes, query) in kinds(db, rng).items():
        points, seconds, camera = strokes[0]
        query(points, camera, None), query(points, camera, seconds)  # kernels and indexes
        untimed, with_times = [], []
        for points, seconds, camera in strokes:
            runs = [(timed(lambda: query(points, camera, None)), timed(lambda: query(points, camera, seconds)))
                    for _ in range(RUNS)]
            untimed.append(min(r[0] for r in runs))
            with_times.append(min(r[1] for r in runs))
        row = {"strokes": len(strokes), "untimed_p50_ms": float(np.median(untimed)),
               "timed_p50_ms": float(np.median(with_times)), "timed_p95_ms": float(np.percentile(with_times, 95))}
        row["ratio"] = row["timed_p50_ms"] / row["untimed_p50_ms"]
        figures[kind] = row
        print(f"{kind:<22} {len(strokes):>7} {row['untimed_p50_ms']:>9.2f} ms {row['timed_p50_ms']:>7.2f} ms "
              f"{row['ratio']:>6.2f} {row['timed_p95_ms']:>7.2f} ms", flush=True)
        if kind == "sequence, 10 s":
            figures["sequence, per part of it"] = _per_part(db, strokes, untimed, with_times)
    (out_dir / "timing.json").write_text(json.dumps(figures, indent=2))
