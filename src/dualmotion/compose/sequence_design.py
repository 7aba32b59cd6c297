"""A sequence design as data, and its motion: clip segments joined, then limbs grafted over the whole of it.

The JSON form (``dualmotion compose --design``, ``POST /api/compose/sequence``)::

    {"segments": [{"clip": "16_15", "start": 0, "stop": 88, "placement": {"translation": [0, 0, 0], "yaw": 0}},
                  {"clip": "09_12", "start": 10, "stop": 95, "placement": {...}}],
     "limbs": {"left_hand": [{"window": "14_02@10", "at": 60}, {"window": "15_04@30", "at": 100, "frames": 73}]}}

Design frames are the joined segments' frames, counted from 0 (here 0 to
172). Each limb's pieces are :mod:`~dualmotion.compose.pieces`'; ``"limbs":
{}`` is the body alone, as the sequence query prints it. A design may also
follow strokes, as a one-window design does (``follow``, ``limbs_follow``:
:mod:`~dualmotion.compose.follow`), a limb's over the span of design frames
it was drawn for. An optional ``"balance": false`` leaves the composite as
grafted (by default it is balanced, :mod:`~dualmotion.compose.balance`).

>>> design = read_sequence_design(json.load(open("design.json")), "design.json")  # doctest: +SKIP
>>> write_bvh(compose_design(db, design), "long.bvh")                              # doctest: +SKIP
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field, replace
from pathlib import Path

from dualmotion.compose.balance import balanced, own_legs
from dualmotion.compose.compose import Composition
from dualmotion.compose.design import FEET, require_limb
from dualmotion.compose.floor_contact import floor_lift, lifted, lowest_foot
from dualmotion.compose.follow import DrawnStroke, follow_stroke, kept_legs
from dualmotion.compose.follow_limb import follow_limbs
from dualmotion.compose.pieces import Piece, check_pieces, graft_pieces, read_pieces
from dualmotion.compose.sequence import Segment, compose_sequence, read_design, segment_clip
from dualmotion.errors import CompositionError
from dualmotion.io.json_file import read_json
from dualmotion.motion.motion import Motion
from dualmotion.motion.profile import SkeletonProfile


@dataclass(frozen=True)
class SequenceDesign:
    """Segments joined one after another and, per limb, pieces grafted over them; ``balance``: the
    composite is balanced after grafting."""

    segments: tuple[Segment, ...]
    limbs: Mapping[str, tuple[Piece, ...]] = field(default_factory=dict)
    follow: DrawnStroke | None = None
    limbs_follow: Mapping[str, DrawnStroke] = field(default_factory=dict)
    balance: bool = True

    def with_pieces(self, limb: str, pieces) -> SequenceDesign:
        """``limb`` given ``pieces`` (none: the body's own movement)."""
        others = {k: v for k, v in self.limbs.items() if k != limb}
        return replace(self, limbs={**others, **({require_limb(limb): tuple(pieces)} if pieces else {})})

    def to_json(self) -> dict:
        return {"segments": [s.to_json() for s in self.segments],
                "limbs": {limb: [p.to_json() for p in pieces] for limb, pieces in self.limbs.items()},
                **({} if self.balance else {"balance": False})}


def read_sequence_design(data, where: str) -> SequenceDesign:
    """A sequence design from JSON (module docstring; other keys, such as a query answer's ``distance``,
    are ignored), or CompositionError naming ``where`` and what is wrong. How its pieces fit the
    segments is checked when it is composed."""
    segments = read_design(data, where)
    limbs, balance = data.get("limbs", {}), data.get("balance", True)
    if not isinstance(balance, bool):
        raise CompositionError(f'{where}: "balance" is true or false, got {balance!r}')
    if not isinstance(limbs, Mapping):
        raise CompositionError(f'{where}: "limbs" maps a limb to its pieces, got {limbs!r}')
    for limb in limbs:
        try:
            require_limb(limb)
        except CompositionError as error:
            raise CompositionError(f'{where}: "limbs": {error}') from None
    return SequenceDesign(tuple(segments), {limb: read_pieces(p, limb, where) for limb, p in limbs.items() if p},
                          balance=balance)


def load_sequence_design(path: Path) -> SequenceDesign:
    """:func:`read_sequence_design` of a JSON file, or CompositionError naming it."""
    return read_sequence_design(read_json(path, "design", CompositionError), str(path))


def compose_design(db, design: SequenceDesign, where: str = "design") -> Motion:
    """The design's motion: its segments joined (:func:`~dualmotion.compose.sequence.compose_sequence`),
    each limb's pieces grafted on, and then :func:`finished`. CompositionError names a piece that does
    not fit.

    >>> compose_design(db, SequenceDesign(segments, {"left_hand": (Piece("14_02@10", 60),)})).n_frames  # doctest: +SKIP
    """
    return design_composition(db, design, where).motion


def design_composition(db, design: SequenceDesign, where: str = "design") -> Composition:
    """:func:`compose_design`'s motion and how far it was bent onto its follow stroke: the steps in order."""
    body = compose_sequence(db, design.segments)
    profile = sequence_profile(db, design)
    return finished(db, body, graft_limbs(db, body, profile, design.limbs, where), profile, design, where)


def finished(db, body: Motion, motion: Motion, profile: SkeletonProfile, design: SequenceDesign,
             where: str = "design") -> Composition:
    """What follows grafting, in order (as :func:`~dualmotion.compose.compose.composition`'s): ``motion``
    (``body``, the joined segments, with ``design``'s limbs grafted) keeps the body's floor contact where a
    leg is grafted (:mod:`~dualmotion.compose.floor_contact`), stands over its feet as the body did unless
    the design says not (:mod:`~dualmotion.compose.balance`: a grafted leg's pieces are the frames it is
    let go), is bent onto the stroke it follows and has its limbs pinned to theirs. The limb sequence
    query repeats it for its matches."""
    if FEET & design.limbs.keys():
        motion = lifted(motion, floor_lift(lowest_foot(motion, profile), lowest_foot(body, profile)))
    grafted = {limb: [(at, n) for _, at, n in check_pieces(db, profile, limb, pieces, motion.n_frames, where)]
               for limb, pieces in design.limbs.items()}
    kept = kept_legs(grafted, motion.n_frames)
    if design.balance and design.limbs:
        motion = balanced(motion, body, profile, own_legs(kept, body.fps))
    motion, bend = follow_stroke(motion, profile, design.follow, kept)
    # A limb's stroke without a span was drawn for the frames its pieces cover, or for all of them.
    spans = {limb: (stretches[0][0], sum(stretches[-1])) for limb, stretches in grafted.items() if stretches}
    motion = follow_limbs(motion, profile, {limb: drawn if drawn.span is not None or limb not in spans
                                            else replace(drawn, span=spans[limb])
                                            for limb, drawn in design.limbs_follow.items()})
    return Composition(motion, bend)


def graft_limbs(db, body: Motion, profile: SkeletonProfile, limbs: Mapping[str, tuple[Piece, ...]],
                where: str = "design") -> Motion:
    """``body`` (joined segments) with each limb's pieces grafted, before the floor lift."""
    motion = body
    for limb, pieces in limbs.items():
        spans = check_pieces(db, profile, limb, pieces, body.n_frames, where)
        motion = graft_pieces(db, motion, profile, limb, spans)
    picks = "".join(f" + {limb} {', '.join(p.window for p in pieces)}" for limb, pieces in limbs.items())
    return replace(motion, name=body.name + picks)


def sequence_profile(db, design: SequenceDesign) -> SkeletonProfile:
    """The skeleton profile every segment of ``design`` moves: its first clip's."""
    return db.profiles[db.clips[segment_clip(db, design.segments[0])].skeleton]
