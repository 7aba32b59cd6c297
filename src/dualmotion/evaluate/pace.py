"""Does the motion go at the pace the pen went? Three measurements on simulated strokes.

The strokes are the study's simulated users' (:mod:`~dualmotion.evaluate.simulated_user`, its noise
model), drawn in the global view of :mod:`~dualmotion.evaluate.user_cameras` and matched on the
ground, as the page matches them:

1. **One window, timed.** Strokes over real windows' centre-of-mass paths, half of slow windows
   (walks: a ground speed within ``SLOW`` m/s) and half of fast ones (over ``FAST``), drawn at their pace:
   the share whose best match moves within ``WITHIN`` (30 %) of the true window's mean speed, and
   within it of the pace drawn (how far along the path the pen got in how long).
2. **Sequences, untimed.** Long routes (real windows chained end to end, 8 to 16 m) drawn as
   shapes alone: the share of junctions in the best sequence across which the centre of mass's
   ground speed (over ``PACE_TIME`` each side, as composed) changes by more than ``JUMP`` (1.5×).
3. **Walk, then run.** A gently curving stroke drawn at 1.4 m/s for 6 m, then 3.5 m/s for 8 m:
   the share of strokes whose best sequence walks the first stretch and runs the second, each
   within ``WITHIN`` of the speed drawn there (both measured as progress along the route over
   time, so what the pen drew before its start or past its end is not counted as either).

>>> pace_figures(Database.open_default(), strokes=20, seed=0)  # doctest: +SKIP
{'slow': 0.93, 'slow_drawn': 0.97, 'slow_drawn_true': 0.94, 'fast': 0.9, ..., 'junctions': 0.07, 'junctions_counted': 179, 'walk_then_run': 0.94}
"""

from __future__ import annotations

import numpy as np

from dualmotion.compose.sequence import compose_sequence, motion_profile
from dualmotion.evaluate.simulated_user import NoiseModel, draw_stroke, draw_timed_stroke
from dualmotion.evaluate.user_cameras import global_camera
from dualmotion.motion.body_frame import yaw_rotation
from dualmotion.motion.mass import centre_of_mass
from dualmotion.retrieval import query_global
from dualmotion.retrieval.sequence import PACE_TIME, query_sequence

SLOW, FAST = (0.9, 1.6), 2.4  # m/s: a walk (not standing or shuffling about), a run
WITHIN = 0.3  # a pace within this share of the truth is the same pace
JUMP = 1.5  # a junction whose speed changes by more than this factor changes pace
ROUTE = (8.0, 16.0)  # metres, the long routes' lengths
WALK, RUN = (1.4, 6.0), (3.5, 8.0)  # (m/s, metres) of the walk-then-run stroke's two stretches


def pace_figures(db, strokes: int = 200, seed: int = 0, noise: NoiseModel = NoiseModel()) -> dict:
    """The three measurements over ``strokes`` strokes each (half slow, half fast for the first)."""
    rng = np.random.default_rng(seed)
    speeds = window_speeds(db)
    slow, fast = (np.flatnonzero(mask) for mask in ((speeds > SLOW[0]) & (speeds < SLOW[1]), speeds > FAST))
    figures = {}
    for name, pool in (("slow", slow), ("fast", fast)):
        chosen = rng.choice(pool, min(strokes // 2, len(pool)), replace=False)
        hits = np.array([_one_window(db, int(w), speeds, rng, noise) for w in chosen])
        figures[name], figures[f"{name}_drawn"], figures[f"{name}_drawn_true"] = hits.mean(axis=0).tolist()
    jumps = [r for _ in range(strokes // 4) for r in _junction_ratios(db, rng, noise)]
    figures["junctions"] = float(np.mean(np.array(jumps) > JUMP))
    figures["junctions_counted"] = len(jumps)
    figures["walk_then_run"] = float(np.mean([_walk_then_run(db, rng, noise) for _ in range(max(strokes // 4, 1))]))
    return figures


def window_speeds(db) -> np.ndarray:
    """``(W,)`` each window's mean ground speed of the centre of mass (m/s) over its real frames."""
    paths = db.global_trajectories().astype(float)
    length = np.linalg.norm(np.diff(paths, axis=1), axis=2).sum(axis=1)
    return length * db.fps / np.maximum(db.window_frames - 1, 1)


def _one_window(db, w: int, speeds: np.ndarray, rng, noise: NoiseModel) -> tuple[bool, bool, bool]:
    """For a timed stroke over window ``w``'s path: whether its best match goes at the window's pace,
    whether it goes at the pace drawn (the user's misjudgement of it left out), and whether the pace
    drawn is the window's (what the user's misjudgement leaves of the first), each within ``WITHIN``."""
    path = db.global_trajectories()[w].astype(float)
    real = np.unique(db.window_rows()[w], return_index=True)[1]  # each frame once
    ground = np.column_stack([path[real, 0], np.zeros(len(real)), path[real, 1]])
    camera = global_camera(ground, ground, rng)
    points, times = draw_timed_stroke(camera.project(ground)[0], db.fps, rng, noise)
    best = query_global(db, points, camera, "ground", k=1, times=times)[0]
    # The pace drawn: how far along the path the pen got in how long (before or past its ends, along
    # the line the pen carried on), as the walk-then-run stroke measures it.
    arc = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(ground[:, [0, 2]], axis=0), axis=1))])
    drawn = camera.unproject_to_ground(points)[:, [0, 2]]
    reached = arc[_nearest(drawn[[0, -1]], ground[:, [0, 2]])]
    beyond = np.linalg.norm(drawn[[0, -1]] - ground[[0, -1]][:, [0, 2]], axis=1) * [reached[0] == 0, reached[1] == arc[-1]]
    drawn_pace = (reached[1] - reached[0] + beyond.sum()) / (times[-1] - times[0])
    def within(speed, truth): return bool(abs(speed - truth) <= WITHIN * truth)
    return within(best.speed, speeds[w]), within(best.speed, drawn_pace), within(drawn_pace, speeds[w])


def _junction_ratios(db, rng, noise: NoiseModel) -> list[float]:
    """The speed ratios (at least 1) across the junctions of the best sequence for an untimed stroke
    over a long route."""
    route = _route(db, rng.uniform(*ROUTE), rng)
    camera = global_camera(route, route, rng)
    best = query_sequence(db, draw_stroke(camera.project(route)[0], rng, noise), camera, k=1)[0]
    return junction_ratios(db, best.segments)


def junction_ratios(db, segments) -> list[float]:
    """The centre of mass's ground speed after each junction of ``segments`` over before (or the other
    way round, whichever is at least 1), each over ``PACE_TIME`` as composed."""
    motion = compose_sequence(db, segments)
    ground = centre_of_mass(motion.global_positions(), motion_profile(db, motion))[:, [0, 2]]
    arc = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(ground, axis=0), axis=1))])
    span = round(PACE_TIME * db.fps)
    ratios = []
    for j in np.cumsum([s.stop - s.start for s in segments])[:-1]:
        before = (arc[j] - arc[max(j - span, 0)]) / max(j - max(j - span, 0), 1)
        after = (arc[min(j + span, len(arc) - 1)] - arc[j]) / max(min(j + span, len(arc) - 1) - j, 1)
        low, high = sorted((before, after))
        ratios.append(high / max(low, 1e-6))
    return ratios


def _route(db, metres: float, rng) -> np.ndarray:
    """A ground route ``(n, 3)``: windows that go somewhere, each turned a little from the one before and
    chained end to end, until it is ``metres`` long."""
    paths = db.global_trajectories().astype(float)
    moving = np.flatnonzero(np.linalg.norm(paths[:, -1], axis=1) > 2.0)
    route, heading, length = [np.zeros(3)], 0.0, 0.0
    while length < metres:
        path = paths[rng.choice(moving)]
        turn = heading - np.arctan2(path[-1, 0], path[-1, 1])
        ground = yaw_rotation(turn).apply(np.column_stack([path[:, 0], np.zeros(len(path)), path[:, 1]]))
        route.extend(ground[1:] + route[-1])
        length += float(np.linalg.norm(np.diff(path, axis=0), axis=1).sum())
        heading += rng.normal(0.0, 0.4)
    return np.array(route)


def _walk_then_run(db, rng, noise: NoiseModel) -> bool:
    """Whether the best sequence for a walk-then-run stroke goes within ``WITHIN`` of the pace the
    stroke was drawn at (the user's pace noise included) on each stretch of the route: both paces
    measured alike, how far along the route the pen, or the character, got in how long while on it
    (what the pen drew before the route's start or past its end, and the hand's wobble, are not
    distance covered)."""
    (walk, walked), (run, ran) = WALK, RUN
    steps = np.concatenate([np.full(round(walked / walk * db.fps), walk), np.full(round(ran / run * db.fps), run)])
    along = np.concatenate([[0.0], np.cumsum(steps / db.fps)])
    route = np.column_stack([0.02 * along ** 1.5, np.zeros(len(along)), along])  # a gentle curve, as a hand draws
    camera = global_camera(route, route, rng)
    points, times = draw_timed_stroke(camera.project(route)[0], db.fps, rng, noise)
    best = query_sequence(db, points, camera, k=1, times=times)[0]
    drawn = along[_nearest(camera.unproject_to_ground(points)[:, [0, 2]], route[:, [0, 2]])]
    motion = compose_sequence(db, best.segments)
    ground = centre_of_mass(motion.global_positions(), motion_profile(db, motion))[:, [0, 2]]
    went = along[_nearest(ground, route[:, [0, 2]])]
    frames = np.arange(len(went)) / db.fps
    return all(abs(_pace_on(went, frames, *stretch) - pace) <= WITHIN * pace
               for stretch, pace in zip(((0.0, walked), (walked, along[-1])),
                                        (_pace_on(drawn, times, 0.0, walked), _pace_on(drawn, times, walked, along[-1]))))


def _pace_on(reached: np.ndarray, seconds: np.ndarray, start: float, stop: float) -> float:
    """How fast something got along a route from ``start`` to ``stop`` metres (or as far as it got),
    ``reached`` metres along it at ``seconds``: from its last time at ``start`` or before to its first
    at ``stop`` or beyond; 0 if it never got past ``start``."""
    progress = np.maximum.accumulate(reached)
    first = max(int(np.searchsorted(progress, start, side="right")) - 1, 0)
    last = min(int(np.searchsorted(progress, stop, side="left")), len(progress) - 1)
    if last <= first:
        return 0.0
    return float((progress[last] - progress[first]) / (seconds[last] - seconds[first]))


def _nearest(points: np.ndarray, path: np.ndarray) -> np.ndarray:
    """The index of the point of ``path (n, 2)`` nearest each of ``points (m, 2)``."""
    return np.argmin(np.linalg.norm(points[:, None] - path[None], axis=2), axis=1)
