"""A limb stroke over a sequence design: which limb windows, one after another, move the limb along it.

The local stage of a long motion. The design (its segments and the limbs
already grafted on, :mod:`~dualmotion.compose.sequence_design`) is the body;
the stroke is drawn under a local camera in the body frame of that
composite (origin at its centre of mass, facing +Z, each frame its own), as
for one window. A span of design frames ``[first, stop)`` (default: all of
them) is cut into ``n`` equal parts of at most one window (``db.window_length``
frames), and the stroke into ``n`` parts: by arc length into equal ones, or, timed, at
equal shares of its time (what the pen drew while the body went through each
stretch, :func:`~dualmotion.retrieval.stroke_parts.stretch_parts`). Part ``p``'s
candidates are every window's first frames grafted onto the composite's
frames of that part (:func:`~dualmotion.retrieval.grafted.on_body`: the same
affine maps as for one window, so each is the limb's path exactly as
grafting that piece alone makes it), searched exactly for the ``candidates``
best by Fréchet distance in the local camera's pixels.

A sequence takes one piece per part. Its cost is the sum of its parts'
Fréchet distances plus, at each junction, a transition cost in the same
pixels: how far the next piece's limb starts from where the one before
would be a frame later, and how much its velocity differs
(``VELOCITY_TIME`` seconds of it), on the canvas. The ``k`` cheapest are
found by a k-best Viterbi over the parts (:mod:`~dualmotion.retrieval.viterbi`), so they are exactly the ``k``
cheapest of every choice of one candidate per part (brute force over those
gives the same). No sequence using a window outside a part's candidates
costs less than ``bound``: the cheapest chain through the candidates with,
in some part, a window left out at that part's ``candidates``-th distance
(the junctions between candidates as they cost, those of a left-out window
at least nothing); a match with ``distance <= bound`` is provably among the
exact best (``exact``). A part with fewer graftable windows than
``candidates`` has them all, and bounds nothing. A timed stroke's parts
carry its times (:mod:`~dualmotion.retrieval.timing`), so each piece is
matched at the pace its part was drawn.

Where one piece follows another (or the body's own limb), compose removes
the pose jump in the following piece's first frames
(:mod:`~dualmotion.compose.pieces`), so there the composite's limb departs
from the piece's own path by what the transition cost measured; from the
end of each blend on they agree within float32 (1e-4 m). What a match
reports (``path``, ``polyline``) is the composite's own: the design with
the match's pieces, composed, floor lift and balance included (the parts'
candidates are ranked before the balance, which depends on the pieces:
:mod:`~dualmotion.retrieval.balanced_matches`).

>>> best = query_limb_sequence(db, "left_hand", stroke_px, hand_view, design)[0]  # doctest: +SKIP
>>> motion = compose_design(db, best.design)  # its left hand follows best.path    # doctest: +SKIP
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass

import numpy as np

from dualmotion.compose.design import require_limb
from dualmotion.compose.pieces import Piece, check_pieces, graft_pieces
from dualmotion.compose.sequence import compose_sequence, segment_clip
from dualmotion.compose.sequence_design import SequenceDesign, finished, graft_limbs, sequence_profile
from dualmotion.database import LIMBS
from dualmotion.errors import StrokeError
from dualmotion.motion.body_paths import body_paths
from dualmotion.retrieval.grafted import on_body
from dualmotion.retrieval.kept import recent
from dualmotion.retrieval.queries import _check_k, _search, among, projection_query
from dualmotion.retrieval.stroke_parts import stretch_parts
from dualmotion.retrieval.timing import pace_weight
from dualmotion.retrieval.viterbi import k_best, outside_bound
from dualmotion.retrieval.words import matching_windows
from dualmotion.sketch.camera import FAR_PIXELS, Camera
from dualmotion.sketch.stroke import clean_timed_stroke

CANDIDATES = 16  # windows kept per part
SHORTEST = 10  # frames: a span is at least this long (a third of a second)
VELOCITY_TIME = 0.1  # seconds: velocities weigh in the transition cost as offsets over this long
# (Design, limb) pairs whose bodies and parts' candidates are kept: a 20 s design's parts take about
# 50 MB (8 MB a part), so a few: this limb, the one before, the design undo goes back to.
DESIGNS_KEPT = 3


@dataclass(frozen=True, eq=False)
class LimbSequenceMatch:
    """Pieces of ``limb`` over a span of a design: the new ``pieces``, the whole ``design`` with them
    (the limb's pieces outside the span kept), the cost (pixels) and the bound below which it is
    provably among the exact best (module docstring), and the composite's limb over the span:
    ``path (n, 3)`` in its body frame, metres, and ``polyline`` its pixels under the query's camera."""

    limb: str
    pieces: tuple[Piece, ...]
    design: SequenceDesign
    span: tuple[int, int]
    distance: float
    polyline: np.ndarray
    path: np.ndarray
    bound: float

    @property
    def exact(self) -> bool:
        return bool(self.distance <= self.bound)

    def to_json(self) -> dict:
        """The CLI's and the server's form; its ``segments`` and ``limbs`` are a design ``compose`` takes."""
        return {**self.design.to_json(), "limb": self.limb, "pieces": [p.to_json() for p in self.pieces],
                "span": list(self.span), "distance": self.distance, "polyline": self.polyline.tolist(),
                "path": np.round(self.path, 6).tolist(),
                "bound": self.bound if math.isfinite(self.bound) else None, "exact": self.exact}


@dataclass(frozen=True, eq=False)
class _Body:
    """A design without one limb, composed: the motion its pieces are grafted onto, and its skeleton."""

    motion: object
    profile: object
    window: int  # a window of the design's skeleton, which chain_vectors reads it by
    joined: object  # the segments joined, no limb grafted: the body the balance measures against


def query_limb_sequence(db, limb: str, points_px: np.ndarray, camera: Camera, design: SequenceDesign,
                        span: tuple[int, int] | None = None, k: int = 5,
                        candidates: int = CANDIDATES, times=None, words=None) -> list[LimbSequenceMatch]:
    """The ``k`` best sequences of ``limb`` pieces over ``span`` of ``design`` for a stroke drawn under a
    local ``camera`` (its matrix in the composite's body frame), best first. The design's own pieces
    of ``limb`` inside the span are what is being chosen and are ignored; those outside it stay.
    ``times`` (seconds, one per point) and ``words`` as for :func:`~dualmotion.retrieval.query_local`.

    >>> matches = query_limb_sequence(db, "left_hand", stroke, hand_view, design, span=(60, 240))  # doctest: +SKIP
    >>> [p.to_json() for p in matches[0].pieces]                                                   # doctest: +SKIP
    [{'window': '14_02@10', 'at': 60, 'frames': 90}, {'window': '86_04@120', 'at': 150, 'frames': 90}]
    """
    _check_k(k)
    require_limb(limb)
    body = _body(db, design, limb)
    first, stop = _span(span, body.motion.n_frames)
    n = math.ceil((stop - first) / db.window_length)
    at = [first + round(i * (stop - first) / n) for i in range(n + 1)]
    stretches = list(zip(at[:-1], at[1:]))
    stroke, seconds = clean_timed_stroke(points_px, times)
    lam = pace_weight(stroke, seconds)
    key = (limb, _key(design, limb), first, stop)
    parts = recent(db, "limb sequence parts", key, lambda: [
        on_body(db, body.window, body.motion.window(a, b), body.motion.window(a, b), limb).candidates
        for a, b in stretches], DESIGNS_KEPT)
    allowed = None if words is None else matching_windows(db, words)
    options = part_options([among(p, allowed) for p in parts], camera, stretch_parts(stroke, seconds, at, lam),
                           candidates, lam)
    distances = [o[1] for o in options]
    transitions = [_transitions(camera, a[2], b[2], db.fps) for a, b in zip(options, options[1:])]
    ranked = k_best(distances, transitions, k)
    bound = outside_bound(distances, [o[3] for o in options], transitions)
    return [_match(db, body, design, limb, (first, stop), stretches, [options[p][0][c] for p, c in enumerate(choice)],
                   cost, bound, camera) for cost, choice in ranked]


def part_options(parts, camera: Camera, strokes, candidates: int, lam: float = 0.0):
    """Per part, ``(windows, distances, paths (C, n, 3), full)``: its ``candidates`` best windows for its
    piece of the stroke (timed by ``lam`` when the strokes have a time column), and whether there were
    that many (else every graftable window is there)."""
    query = projection_query(camera.view_projection, camera)
    options = []
    for paths, stroke in zip(parts, strokes):
        found, distances = _search(paths, True, query, stroke, lam, candidates, False)
        options.append((found, distances, paths.points[paths.row_of[found]].astype(float), len(found) == candidates))
    return options


def _transitions(camera: Camera, before: np.ndarray, after: np.ndarray, fps: float) -> np.ndarray:
    """Pixels ``(len(before), len(after))``: for each pair of paths ``(n, 3)`` on consecutive parts, how
    far the second starts from where the first would be a frame later, plus how much their
    velocities differ there (as offsets over ``VELOCITY_TIME``), on the canvas."""
    end, last = camera.project(before[:, -1])[0], camera.project(before[:, -2])[0]
    start, second = camera.project(after[:, 0])[0], camera.project(after[:, 1])[0]
    ahead = 2 * end - last
    gap = np.linalg.norm(ahead[:, None] - start[None], axis=2)
    velocity = np.linalg.norm((end - last)[:, None] - (second - start)[None], axis=2)
    return gap + fps * VELOCITY_TIME * velocity


def _match(db, body: _Body, design: SequenceDesign, limb: str, span, stretches, windows, cost: float,
           bound: float, camera: Camera) -> LimbSequenceMatch:
    """A choice as pieces, the design they make and the composite's limb over the span."""
    first, stop = span
    pieces = tuple(Piece(db.window_ids[int(w)], a, b - a) for w, (a, b) in zip(windows, stretches))
    frames = body.motion.n_frames
    own = design.limbs.get(limb, ())
    kept = [p for p, (_, at, n) in zip(own, check_pieces(db, body.profile, limb, own, frames, "design"))
            if at + n <= first or at >= stop]
    chosen = design.with_pieces(limb, sorted([*kept, *pieces], key=lambda p: p.at))
    spans = check_pieces(db, body.profile, limb, chosen.limbs[limb], frames, "design")
    # What compose_design makes after grafting (the floor lift, the balance): the limb as the user gets it.
    motion = finished(db, body.joined, graft_pieces(db, body.motion, body.profile, limb, spans), body.profile,
                      chosen).motion
    path = body_paths(motion.window(first, stop), body.profile).limbs[:, LIMBS.index(limb)]
    pixels, in_front = camera.project(path)
    return LimbSequenceMatch(limb, pieces, chosen, span, cost, np.clip(pixels[in_front], -FAR_PIXELS, FAR_PIXELS),
                             path, bound)


def _body(db, design: SequenceDesign, limb: str) -> _Body:
    """The design composed without ``limb`` (before any floor lift, which body-frame paths do not see)."""
    def build() -> _Body:
        profile = sequence_profile(db, design)
        others = {other: pieces for other, pieces in design.limbs.items() if other != limb}
        joined = compose_sequence(db, design.segments)
        motion = graft_limbs(db, joined, profile, others)
        own = np.flatnonzero(db.window_clip == segment_clip(db, design.segments[0]))
        window = int(own[0]) if len(own) else next(w for w in range(db.n_windows)
                                                   if db.profile_of(w).skeleton is profile.skeleton)
        return _Body(motion, profile, window, joined)
    return recent(db, "limb sequence bodies", (limb, _key(design, limb)), build, DESIGNS_KEPT)


def _key(design: SequenceDesign, limb: str) -> str:
    """What the body for ``limb`` depends on: the design less that limb's pieces."""
    return json.dumps(design.with_pieces(limb, ()).to_json(), sort_keys=True)


def _span(span, frames: int) -> tuple[int, int]:
    """``(first, stop)`` of a span of a design of ``frames`` frames, or StrokeError saying what is wrong."""
    first, stop = (0, frames) if span is None else (int(span[0]), int(span[1]))
    if not 0 <= first < stop <= frames or stop - first < SHORTEST:
        raise StrokeError(f"span [{first}, {stop}) must lie within the design's frames 0 to {frames} "
                          f"(stop exclusive) and cover at least {SHORTEST} frames")
    return first, stop
