"""Long strokes as sequences of clip segments: which stretch of which clip walks each part of the path.

A stroke on the ground longer than one window can cover is cut into ``n``
parts of at most ``PART`` metres, each of a timed stroke lasting at most
``PART_TIME`` of a window (:mod:`~dualmotion.retrieval.stroke_parts`: an untimed stroke's parts
are equal lengths, a timed one's are shorter where it was drawn slowly). Each part is
matched like a ground-space global query with a partial stroke: every
window turned to the part's direction and placed at its start, and the
part matched to the window's best beginning, which is where the segment
stops. A sequence takes one segment per part, each turned as its part's
match turned it (so the sequence follows the stroke's directions) and
standing where the one before leaves off; its
cost is the sum of its segments' Fréchet distances to their parts (metres)
plus, at each junction, a transition cost: how far apart the two poses are,
as motion matching measures it (the end effectors relative to the centre
of mass in the body frame, their velocities and the centre of mass's, one
frame each side), how much the pace changes (the log ratio of the centre
of mass's ground speed over ``PACE_TIME`` each side, ``PACE_METRES`` a
unit: a walk stays a walk unless the stroke asks for more, and a timed
stroke asks for the change of its own pace across the junction,
:func:`paces_asked`), and how far the
following segment starts from where the one before would be a frame later,
on the ground and in heading (:func:`transition_costs`). What is left of the
jump is blended away where the segments are joined
(:func:`~dualmotion.compose.transition.join`). A timed stroke's parts carry
its times (:mod:`~dualmotion.retrieval.timing`), so each part's windows are
matched at the pace the stroke was drawn there.

The ``k`` best sequences are exact among those whose segments are each
among the ``candidates`` best windows of their part (k-best Viterbi over
the parts, :mod:`~dualmotion.retrieval.viterbi`). Any other sequence uses a
window ranked below ``candidates`` in some part, so it costs at least
``bound``: the cheapest chain through the parts' candidates and, in at least
one part, a window left out, which costs that part's ``candidates``-th
distance or more; its junctions cost what they cost between candidates, and
into or out of a left-out window at least the gap on the ground to where it
must start and the nearest pose any window starts (or any frame ends) with
(:func:`~dualmotion.retrieval.viterbi.outside_bound`). Each match carries
that bound; one whose cost does not exceed it is provably among the exact
top ``k`` for the parts (``SequenceMatch.exact``), and any other is at most
``cost - bound`` from a cheaper sequence the search did not look at.

A stroke one window covers (``n == 1``) is the plain ground-space global
query: each match a one-segment sequence of its whole window.

>>> best = query_sequence(db, long_stroke_px, camera, k=5)[0]         # doctest: +SKIP
>>> [s.to_json()["clip"] for s in best.segments]                       # doctest: +SKIP
['16_15', '16_22', '09_12']
>>> motion = compose_sequence(db, best.segments)  # best.polyline is its centre of mass  # doctest: +SKIP
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from scipy.spatial import cKDTree

from dualmotion.compose.sequence import Segment, extend
from dualmotion.errors import StrokeError
from dualmotion.motion.body_frame import yaw_rotation
from dualmotion.motion.mass import centre_of_mass
from dualmotion.retrieval.candidates import candidate_curve, ground_yaw, path_length
from dualmotion.retrieval.frechet import best_prefix
from dualmotion.retrieval.index import ground_candidates
from dualmotion.retrieval.kept import recent
from dualmotion.retrieval.queries import (_check_k, _search, among, ground_query, placeable,
                                          query_global)
from dualmotion.retrieval.timing import pace_weight
from dualmotion.retrieval.trim import SHORTEST  # frames: a segment is at least this long, as a trimmed body
from dualmotion.retrieval.viterbi import k_best, outside_bound
from dualmotion.retrieval.words import matching_windows
from dualmotion.sketch.camera import FAR_PIXELS, Camera
from dualmotion.retrieval.stroke_parts import MAX_PARTS, PART, part_cuts, timed_parts
from dualmotion.sketch.stroke import N_SAMPLES, clean_timed_stroke

CANDIDATES = 64  # windows kept per part: enough that one keeps the pace of its neighbours (32 changed speed by
# over 1.5x at 6-7 % of junctions, 64 at 4-4.5 %, and found a cheaper chain for 3 of 4 20 s strokes)
VELOCITY_TIME = 0.1  # seconds: velocities weigh in the transition cost as offsets over this long
HEADING_METRES = 0.5  # a turn at a junction costs as much as a step this far sideways per radian
PACE_TIME = 0.5  # seconds each side of a junction over which its pace (ground speed) is measured
PACE_METRES = 1.0  # a change of pace by a factor e costs as much as a step this far sideways
# Metres a second added to both speeds before their ratio: standing still and shuffling are one pace.
PACE_FLOOR = 0.2
POSE_SIZE = 33  # numbers in a pose (:func:`_features`): the RMS is their distance over its square root


@dataclass(frozen=True, eq=False)
class SequenceMatch:
    """A sequence of segments for a stroke: its cost (metres), its centre-of-mass path on the canvas
    (``polyline``, what :func:`compose_sequence` gives, for drawing its shadow), the bound below
    which it is provably among the exact best (see the module docstring), and each segment's pace
    (``speeds``, m/s: its centre of mass's ground speed as composed)."""

    segments: list[Segment]
    distance: float
    polyline: np.ndarray
    bound: float  # metres: no sequence using a window outside the parts' candidates costs less
    speeds: tuple[float, ...] = ()

    @property
    def exact(self) -> bool:
        """Whether no sequence outside the parts' candidates can be cheaper: then this is the exact k best."""
        return bool(self.distance <= self.bound)

    def to_json(self) -> dict:
        """The CLI's and the server's form; with ``"limbs": {}`` it is a design ``compose`` takes."""
        return {"segments": [s.to_json() for s in self.segments], "distance": self.distance,
                "polyline": self.polyline.tolist(), "bound": self.bound if math.isfinite(self.bound) else None,
                "exact": self.exact, "speeds": list(self.speeds)}


def query_sequence(db, points_px: np.ndarray, camera: Camera, k: int = 5, partial: bool = False,
                   candidates: int = CANDIDATES, times=None, words=None) -> list[SequenceMatch]:
    """The ``k`` best sequences of clip segments for a stroke on the ground, best first.

    ``points_px (M, 2)`` canvas pixels drawn under ``camera``, optionally at
    ``times (M,)`` seconds (each part then matched at the pace it was drawn);
    ``partial`` (a stroke still being drawn) changes only the one-part case,
    which is the plain global query's partial match; ``words`` keeps the
    windows of clips described by one of them.

    >>> query_sequence(db, stroke, camera, k=5)[0].to_json()["segments"][0]  # doctest: +SKIP
    {'clip': '16_15', 'start': 0, 'stop': 88, 'placement': {'translation': [...], 'yaw': 0.12}}
    """
    _check_k(k)
    stroke_px, seconds = clean_timed_stroke(points_px, times)
    path = placeable(camera.unproject_to_ground(stroke_px))[:, [0, 2]]
    length = path_length(path)
    if length > MAX_PARTS * PART:
        raise StrokeError(f"the stroke is {length:.0f} m long on the ground; a sequence follows at most "
                          f"{MAX_PARTS * PART:.0f} m (a minute of running)")
    cuts = part_cuts(path, seconds, db.window_length / db.fps)
    n = len(cuts) - 1
    if n == 1:
        return [_whole_window(db, m) for m in query_global(db, points_px, camera, "ground", k, partial,
                                                           times=times, words=words)]
    lam = pace_weight(path, seconds)
    allowed = None if words is None else matching_windows(db, words)
    drawn = path if seconds is None else np.column_stack([path, seconds])
    parts = timed_parts(drawn, n, lam, None if seconds is None else cuts)
    options = [_part_options(db, part, candidates, lam, allowed) for part in parts]
    asked = np.ones(n - 1) if seconds is None else paces_asked(path, seconds, cuts)
    ranked, bound = _k_best(db, options, k, candidates, [part[0, :2] for part in parts], asked)
    return _sequence_matches(db, options, ranked, bound, camera)


@dataclass(frozen=True)
class _Option:
    """One window for one part: where it starts, where its best beginning ends, how it is placed."""

    window: int
    stop: int  # frames into the window, exclusive
    distance: float
    translation: tuple[float, float]
    yaw: float


def paces_asked(path: np.ndarray, seconds: np.ndarray, cuts: np.ndarray) -> np.ndarray:
    """``(n - 1,)`` at each junction of a stroke cut at arc lengths ``cuts (n + 1,)``, how much faster the
    pen went over ``PACE_TIME`` after it than before (ground speeds plus ``PACE_FLOOR``, as
    :func:`_pace` measures a segment's): the change of pace the stroke asks for there."""
    arc = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(path, axis=0), axis=1))])
    at = np.interp(cuts[1:-1], arc, seconds)
    def speed(start, stop):  # the stroke's mean ground speed between two times, within its own
        start, stop = np.maximum(start, seconds[0]), np.minimum(stop, seconds[-1])
        covered = np.interp(stop, seconds, arc) - np.interp(start, seconds, arc)
        return covered / np.maximum(stop - start, 1e-9) + PACE_FLOOR
    return speed(at, at + PACE_TIME) / speed(at - PACE_TIME, at)


def _part_options(db, part: np.ndarray, candidates: int, lam: float = 0.0,
                  allowed: np.ndarray | None = None) -> list[_Option]:
    """The ``candidates`` best windows (of the ``allowed`` ones) for one part, each matched to its best
    beginning; a timed part (a third column of ``lam`` × seconds) at the pace it was drawn."""
    index = among(ground_candidates(db), allowed)
    query = ground_query(part, True, True)
    found, distances = _search(index, False, query, part, lam, candidates, True)
    options = []
    for w, distance, arcs in zip(found.tolist(), distances.tolist(), _frame_arcs(db, found)):
        row = index.row_of[w]
        _, j = best_prefix(part, candidate_curve(index.points, index.times, row, False, query, N_SAMPLES, lam))
        # Sample j of N_SAMPLES lies j / (N - 1) of the way along the window's path.
        stop = int(np.searchsorted(arcs, arcs[-1] * j / (N_SAMPLES - 1), side="left")) + 1
        options.append(_Option(w, min(max(SHORTEST, stop), len(arcs)), distance,
                               (float(part[0, 0]), float(part[0, 1])), ground_yaw(index.points[row], query)))
    return options


def _frame_arcs(db, windows: np.ndarray) -> list[np.ndarray]:
    """Per window, the cumulative ground arc length of its centre of mass at each of its real frames
    (differences of :func:`_ground_arcs`, as :func:`_pace` reads them)."""
    arc = _ground_arcs(db)
    firsts = [_row(db, w) for w in windows.tolist()]
    return [arc[first:first + frames] - arc[first] for first, frames in zip(firsts, db.window_frames[windows].tolist())]


def transition_costs(db, previous: list[_Option], following: list[_Option], asked: float = 1.0) -> np.ndarray:
    """Metres ``(len(previous), len(following))``: for each pair, the RMS difference between the pose
    ending the first and the pose starting the second (end effectors relative to the centre of mass in
    the body frame, their velocities and the centre of mass's in the body frame, velocities as offsets
    over ``VELOCITY_TIME``), plus the change of pace other than the ``asked`` one (the second's speed over
    the first's, :func:`paces_asked`; ``PACE_METRES`` per unit of log ratio), plus how far, placed, the
    second starts from where the first would be one frame later, on the ground and in heading
    (``HEADING_METRES`` a radian)."""
    last = np.array([_row(db, o.window) + o.stop - 1 for o in previous])
    first = np.array([_row(db, o.window) for o in following])
    ends, starts = _features(db, last, -1), _features(db, first, 1)
    pose = np.sqrt(np.mean((ends[:, None] - starts[None]) ** 2, axis=2))
    pace = np.abs(np.log(_pace(db, previous, last, -1)[:, None] / _pace(db, following, first, 1)[None])
                  + math.log(asked))
    (end, end_heading), (start, start_heading) = _placed(db, previous, last, 1), _placed(db, following, first, 0)
    gap = np.linalg.norm(end[:, None] - start[None], axis=2)
    turn = np.abs((end_heading[:, None] - start_heading[None] + np.pi) % (2 * np.pi) - np.pi)
    return pose + PACE_METRES * pace + gap + HEADING_METRES * turn


def _pace(db, options: list[_Option], rows: np.ndarray, side: int) -> np.ndarray:
    """Each option's ground speed of the centre of mass (m/s, plus ``PACE_FLOOR``) over ``PACE_TIME``
    from ``rows`` toward ``side`` (the end of a segment looks back, its start forward), within its own
    frames."""
    first = np.array([_row(db, o.window) for o in options])
    last = first + np.array([min(o.stop, int(db.window_frames[o.window])) for o in options]) - 1
    other = np.clip(rows + side * round(PACE_TIME * db.fps), first, last)
    arc = _ground_arcs(db)
    frames = np.maximum(np.abs(other - rows), 1)
    return np.abs(arc[other] - arc[rows]) * db.fps / frames + PACE_FLOOR


def _ground_arcs(db) -> np.ndarray:
    """``(N,)`` the centre of mass's ground arc length at every frame of the database, cumulative over
    all clips (a difference within one clip is the path walked between the two frames)."""
    def build():
        steps = np.linalg.norm(np.diff(np.asarray(db.com, float)[:, [0, 2]], axis=0), axis=1)
        return np.concatenate([[0.0], np.cumsum(steps)])
    return recent(db, "ground arcs", None, build)


def _placed(db, options: list[_Option], rows: np.ndarray, ahead: int) -> tuple[np.ndarray, np.ndarray]:
    """Where each option places its frame ``rows`` centre of mass on the ground ``(n, 2)`` (``ahead``
    frames on at its velocity), and the character's heading there ``(n,)``."""
    first = np.array([_row(db, o.window) for o in options])
    com = np.asarray(db.com[rows], float) - np.asarray(db.com[first], float)
    com += ahead * (np.asarray(db.com[rows], float) - np.asarray(db.com[rows - ahead], float))
    yaws = np.array([o.yaw for o in options])
    turned = yaw_rotation(yaws).apply(com * [1.0, 0.0, 1.0])[:, [0, 2]]
    return turned + np.array([o.translation for o in options]), np.asarray(db.heading[rows], float) + yaws


def _features(db, rows: np.ndarray, side: int) -> np.ndarray:
    """Pose and velocity at ``rows`` ``(n, 33)``, velocities from the neighbouring frame on ``side``
    (the last frame of a segment looks back, the first forward; both stay inside the clip)."""
    limbs = np.asarray(db.limbs[rows], float)
    step = (np.asarray(db.limbs[rows + side], float) - limbs) * side
    unturn = yaw_rotation(-np.asarray(db.heading[rows], float))
    com_step = unturn.apply((np.asarray(db.com[rows + side], float) - np.asarray(db.com[rows], float)) * side)
    scale = db.fps * VELOCITY_TIME
    return np.hstack([limbs.reshape(len(rows), -1), scale * step.reshape(len(rows), -1), scale * com_step])


def _k_best(db, options: list[list[_Option]], k: int, candidates: int, starts: list[np.ndarray],
            asked: np.ndarray) -> tuple[list[tuple[float, list[int]]], float]:
    """The ``k`` cheapest choices of one option per part (cost, option per part), and the bound below
    which they are exact (module docstring); ``starts`` are the parts' first points on the ground,
    ``asked`` the change of pace the stroke asks for at each junction."""
    distances = [np.array([o.distance for o in part]) for part in options]
    transitions = [transition_costs(db, a, b, float(r)) for a, b, r in zip(options, options[1:], asked)]
    full = [len(p) == candidates for p in options]
    enter = [_into_any(db, a, start) for a, start in zip(options, starts[1:])]
    leave = [_out_of_any(db, b) for b in options[1:]]
    return k_best(distances, transitions, k), outside_bound(distances, full, transitions, enter, leave)


def _into_any(db, previous: list[_Option], start: np.ndarray) -> np.ndarray:
    """The least a transition from each of ``previous`` into any window starting at ``start`` can cost:
    its ground gap to ``start``, plus the nearest pose any window starts with (a turn or a change of
    pace may cost nothing)."""
    if not previous:
        return np.zeros(0)
    last = np.array([_row(db, o.window) + o.stop - 1 for o in previous])
    end, _ = _placed(db, previous, last, 1)
    return np.linalg.norm(end - start, axis=1) + _nearest_pose(db, "window starts", last)


def _out_of_any(db, following: list[_Option]) -> np.ndarray:
    """The least a transition into each of ``following`` from any segment can cost: the nearest pose any
    frame of the database ends a segment with."""
    if not following:
        return np.zeros(0)
    return _nearest_pose(db, "frames", np.array([_row(db, o.window) for o in following]))


def _nearest_pose(db, which: str, rows: np.ndarray) -> np.ndarray:
    """For each of ``rows``, the RMS distance (:func:`transition_costs`' pose term) from its pose to the
    nearest of :func:`_poses` ``which``: a segment ending at the row against every window's start, or
    one starting there against every frame's end. Looked up once a row and kept: the k-d trees are
    33-dimensional, so a query visits much of them, and the same windows come back stroke after
    stroke (and while a stroke is drawn)."""
    known = recent(db, "nearest pose", which, lambda: np.full(len(db.com), np.nan))
    missing = np.unique(rows[np.isnan(known[rows])])
    if len(missing):
        poses = _features(db, missing, -1 if which == "window starts" else 1)
        known[missing] = _poses(db, which).query(poses)[0] / math.sqrt(POSE_SIZE)
    return known[rows]


def _poses(db, which: str) -> cKDTree:
    """A k-d tree of the poses (:func:`_features`) every window starts with (``"window starts"``), or
    every frame that can end a segment ends with (``"frames"``), for the nearest-pose bounds."""
    def build() -> cKDTree:
        if which == "window starts":
            return cKDTree(_features(db, np.array([_row(db, w) for w in range(db.n_windows)]), 1))
        ends = np.concatenate([np.arange(c.frame_offset + 1, c.frame_offset + c.frames) for c in db.clips])
        return cKDTree(_features(db, ends, -1))
    return recent(db, "pose tree", which, build)


def _row(db, w: int) -> int:
    """The per-frame row of window ``w``'s first frame."""
    return db.clips[int(db.window_clip[w])].frame_offset + int(db.window_start[w])


def _sequence_matches(db, options: list[list[_Option]], ranked, bound: float, camera: Camera) -> list[SequenceMatch]:
    """The ranked choices as sequences, each segment turned as its part's match turned it and joined
    where the one before leaves off (:func:`~dualmotion.compose.sequence.extend`), with their
    shadows: the centre of mass of the motion they make (shared beginnings made once: joining
    leaves what came before unchanged)."""
    made: dict[tuple, tuple[Segment, object]] = {}
    out = []
    for cost, choice in ranked:
        segments, motion = [], None
        for i, c in enumerate(choice):
            key = tuple(choice[:i + 1])
            if key not in made:
                o = options[i][c]
                start = int(db.window_start[o.window])
                piece = (int(db.window_clip[o.window]), start, start + o.stop)
                made[key] = extend(db, motion, piece, {"translation": [o.translation[0], 0.0, o.translation[1]],
                                                       "yaw": o.yaw})
            segment, motion = made[key]
            segments.append(segment)
        profile = db.profiles[db.clips[int(db.window_clip[options[0][choice[0]].window])].skeleton]
        polyline, speeds = shadow(motion, profile, camera, segments)
        out.append(SequenceMatch(segments, float(cost), polyline, bound, speeds))
    return out


def shadow(motion, profile, camera: Camera, segments: list[Segment]) -> tuple[np.ndarray, tuple[float, ...]]:
    """A sequence's shadow: its motion's centre of mass on the ground in ``camera``'s canvas pixels
    (points behind the eye left out), and each of its ``segments``' pace: the mean ground speed of that
    centre of mass over the segment's frames (m/s)."""
    ground = centre_of_mass(motion.global_positions(), profile) * [1.0, 0.0, 1.0]
    pixels, in_front = camera.project(ground)
    steps = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(ground, axis=0), axis=1))])
    ends = np.cumsum([s.stop - s.start for s in segments])
    starts = np.concatenate([[0], ends[:-1]])
    last = np.minimum(ends, len(steps) - 1)
    speeds = (steps[last] - steps[starts]) * motion.fps / np.maximum(last - starts, 1)
    return np.clip(pixels[in_front], -FAR_PIXELS, FAR_PIXELS), tuple(speeds.tolist())


def _whole_window(db, match) -> SequenceMatch:
    """A global match as a one-segment sequence: its frames (its window's, or a timed stroke's best
    beginning of it), placed where the match says."""
    segment = Segment(match.clip, match.start, match.start + match.frames, match.placement)
    return SequenceMatch([segment], match.distance, match.polyline, np.inf, (match.speed,))
