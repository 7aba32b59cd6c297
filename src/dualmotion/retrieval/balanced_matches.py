"""The matches of a query about a design, shown on the body as it will move: balanced after grafting.

The search ranks every window as grafting makes it onto the design's body
(:mod:`~dualmotion.retrieval.grafted`: one affine map per frame, so the top
k are exact), and for a balanced design that body is the one its other
limbs balance (:mod:`~dualmotion.compose.balance`). What the candidate
itself then changes of the balance (a kick moves the pelvis that carries
the hands) depends on it and costs a composition: no affine map holds it.
So each of the ``k`` matches the ranking returns is composed as ``compose``
will make it, balance included: its ``path`` and ``polyline`` are the
balanced composite's limb (what the user gets, within float32), its
``distance`` is measured on that path, and the ``k`` are sorted again by it.
A window outside the ``k`` whose balanced path would be closer is not found;
how often the top five would change is measured in
``benchmarks/bench_balance.py``. The queries do this for whole strokes;
while the pen moves (partial strokes) the shadows are the ranking's own
(the same benchmark measures how far they are).

A design's balanced paths are kept (``KEPT`` windows, over all designs), so
a stroke drawn again under another camera, or undone and redone, composes
its matches once.

>>> matches = balanced_matches(db, design, "left_hand", matches, camera, stroke, lam)  # doctest: +SKIP
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from dualmotion.compose.compose import compose
from dualmotion.compose.design import Design
from dualmotion.database import LIMBS
from dualmotion.motion.body_paths import body_paths
from dualmotion.retrieval.frechet import frechet
from dualmotion.retrieval.kept import recent
from dualmotion.retrieval.match import Match
from dualmotion.sketch.camera import FAR_PIXELS, Camera
from dualmotion.retrieval.timing import timed_curve
from dualmotion.sketch.stroke import N_SAMPLES

KEPT = 64  # balanced limb paths kept: a few strokes' worth of matches


def balanced_matches(db, design: Design, limb: str, matches: list[Match], camera: Camera, stroke: np.ndarray,
                     lam: float = 0.0, frame: str = "body") -> list[Match]:
    """``matches`` of a whole-stroke query about ``design`` for ``limb`` with each window's limb as the
    balanced composite moves it: ``path`` (``frame`` "body": the composite's body frame, "world": the
    world), ``polyline`` through ``camera``, ``speed`` along it, ``distance`` to ``stroke`` (the query's
    curve, timed with ``lam`` as :mod:`~dualmotion.retrieval.timing` compares them), best first.
    Matches of a design without balance are returned as they are."""
    if not design.balance:
        return matches
    placed = []
    for match in matches:
        path = balanced_path(db, design.with_limb(limb, match.window), limb, frame)
        pixels, in_front = camera.project(path)
        pixels = np.clip(pixels[in_front], -FAR_PIXELS, FAR_PIXELS)
        seconds = np.arange(len(path))[in_front] / db.fps
        curve = timed_curve(pixels, seconds if lam else None, N_SAMPLES, lam)
        distance = frechet(stroke, curve) if len(pixels) > 1 else match.distance
        speed = float(np.linalg.norm(np.diff(path, axis=0), axis=1).sum() / max((len(path) - 1) / db.fps, 1e-9))
        placed.append(replace(match, path=path, polyline=pixels, distance=float(distance), speed=speed))
    return sorted(placed, key=lambda m: m.distance)


def balanced_path(db, design: Design, limb: str, frame: str = "body") -> np.ndarray:
    """``limb``'s ``(F, 3)`` path on ``compose(db, design)``: its end in the composite's body frame, or in
    the world (``frame="world"``). Kept for the ``KEPT`` most recent designs."""
    placement = (tuple(float(v) for v in design.placement["translation"]), float(design.placement["yaw"]))
    key = (frame, limb, design.global_window, design.frames, placement, tuple(sorted(design.limbs.items())),
           design.balance)

    def build() -> np.ndarray:
        motion = compose(db, replace(design, follow=None, limbs_follow={}))  # as the ranking: unbent
        profile = db.profile_of(db.window_index(design.global_window))
        if frame == "world":
            return motion.global_positions()[:, profile.end(limb)]
        return body_paths(motion, profile).limbs[:, LIMBS.index(limb)]
    return recent(db, "balanced paths", key, build, KEPT)
