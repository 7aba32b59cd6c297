"""Untimed queries and their answers, to hold today's retrieval to the answers it gave before strokes had times.

``python tests/untimed_answers.py OUT.json`` writes the answers of the code it imports; the file in
``tests/data/untimed_answers.json`` was written by the retrieval of 9a0e01f (before timed strokes),
and ``test_timed_strokes.py`` checks that the same untimed queries still give exactly those windows and
distances. Only APIs both versions have are used.
"""

from __future__ import annotations

import json
import math
import sys

import numpy as np

from dualmotion.compose import Design
from dualmotion.database import LIMBS, Database
from dualmotion.retrieval import query_global, query_local, query_one_stage_limb
from dualmotion.sketch import Orbit, local_camera

SEED = 18
STROKES = 4  # per kind of query


def queries(db):
    """``(name, function of no arguments returning matches)`` for every untimed query checked."""
    rng = np.random.default_rng(SEED)
    out = []
    for i in range(STROKES):
        camera = Orbit((rng.uniform(-1, 1), 0.0, rng.uniform(-1, 1)), rng.uniform(-math.pi, math.pi),
                       rng.uniform(0.5, 1.1), rng.uniform(5, 9)).camera(1280, 800)
        w = int(rng.integers(db.n_windows))
        ground = db.global_trajectories()[w].astype(float)
        target = camera.unproject_to_ground([[640.0, 400.0]])[0]
        path = np.column_stack([ground[:, 0], np.zeros(len(ground)), ground[:, 1]]) + target
        points = camera.project(path)[0] + rng.normal(0, 4, (len(path), 2))
        for space in ("screen", "ground"):
            for partial in (False, True):
                stroke = points[:60] if partial else points
                out.append((f"global {space} {'partial' if partial else 'full'} {i}",
                            lambda s=stroke, c=camera, sp=space, p=partial: query_global(db, s, c, sp, 5, p)))
        limb = LIMBS[i % len(LIMBS)]
        view = local_camera(rng.uniform(1.5, 3.5), rng.uniform(-math.pi, math.pi), rng.uniform(-0.3, 0.6), 800, 600)
        hand = view.project(db.limb_trajectories(limb)[int(rng.integers(db.n_windows))].astype(float))[0]
        hand += rng.normal(0, 3, hand.shape)
        # As grafted: the answers before strokes had times, and before the balance after grafting.
        body = Design(db.window_ids[int(np.flatnonzero(db.window_frames == db.window_length)[i * 97])],
                      balance=False)
        out.append((f"local {limb} {i}", lambda s=hand, c=view, l=limb: query_local(db, l, s, c, 5, False)))
        out.append((f"local {limb} on a body {i}",
                    lambda s=hand, c=view, l=limb, b=body: query_local(db, l, s, c, 5, True, design=b)))
        out.append((f"one-stage {limb} {i}",
                    lambda s=points, c=camera, l=limb, b=body: query_one_stage_limb(db, l, s, c, k=5, design=b)))
    return out


def answers(db) -> dict:
    """Each query's windows and distances (floats as JSON writes them: exactly)."""
    return {name: [[m.window, m.distance] for m in run()] for name, run in queries(db)}


if __name__ == "__main__":
    with open(sys.argv[1], "w") as file:
        found = answers(Database.open_default())
        file.write("{\n" + ",\n".join(f"{json.dumps(k)}: {json.dumps(v)}" for k, v in found.items()) + "\n}\n")
