"""A sequence of clip segments as one motion: each segment placed where the one before ends, joined seamlessly.

A segment is a stretch of one database clip, ``clip[start:stop]`` (frames
at the database rate, ``stop`` exclusive), normalised as a window is (its
centre of mass starting above the origin) and placed by its placement
(:func:`~dualmotion.compose.placement.place`). Every segment moves the
first one's skeleton: a clip of another subject of the same rig gives its
local rotations, and its root's path scaled by the ratio of the two legs'
lengths, so the feet keep their stride. :func:`extend` places a segment
to continue a motion (:func:`~dualmotion.compose.transition.align`) and
joins it on so the junction does not show
(:func:`~dualmotion.compose.transition.join`); :func:`compose_sequence`
joins segments placed already, as a design gives them.

>>> first, motion = extend(db, None, (c1, 0, 80), {"translation": [0, 0, 0], "yaw": 0.0})  # doctest: +SKIP
>>> second, motion = extend(db, motion, (c2, 30, 120), {"translation": [0, 0, 0], "yaw": 0.2})  # doctest: +SKIP
>>> compose_sequence(db, [first, second]).n_frames == motion.n_frames                      # doctest: +SKIP
True
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from dualmotion.compose.placement import parse_placement, place
from dualmotion.compose.transition import align, join
from dualmotion.errors import CompositionError, DatabaseError
from dualmotion.motion.motion import Motion
from dualmotion.motion.profile import SkeletonProfile


@dataclass(frozen=True)
class Segment:
    """Frames ``start:stop`` of clip ``clip`` (its id), placed by ``placement``."""

    clip: str
    start: int
    stop: int
    placement: Mapping

    def to_json(self) -> dict:
        return {"clip": self.clip, "start": self.start, "stop": self.stop,
                "placement": {"translation": [float(v) for v in self.placement["translation"]],
                              "yaw": float(self.placement["yaw"])}}


def read_design(data, where: str) -> list[Segment]:
    """The segments of a sequence design, ``{"segments": [{"clip", "start", "stop", "placement"}, ...],
    "limbs": {...}}`` (other keys, such as a query answer's ``distance`` and ``polyline``, are ignored;
    the limbs are :func:`~dualmotion.compose.sequence_design.read_sequence_design`'s), or
    CompositionError naming ``where`` and what is wrong.

    >>> read_design(json.load(open("design.json")), "design.json")[0].clip  # doctest: +SKIP
    '16_15'
    """
    if not isinstance(data, Mapping) or not isinstance(data.get("segments"), list) or not data["segments"]:
        raise CompositionError(f'{where}: a sequence design is {{"segments": [{{"clip", "start", "stop", '
                               f'"placement"}}, ...], "limbs": {{...}}}} with at least one segment')
    segments = []
    for i, s in enumerate(data["segments"]):
        if not isinstance(s, Mapping) or set(s) != {"clip", "start", "stop", "placement"}:
            raise CompositionError(f'{where}: segment {i} must have exactly "clip", "start", "stop" and '
                                   f'"placement", got {s!r}')
        if not isinstance(s["clip"], str) or not all(
                isinstance(s[key], int) and not isinstance(s[key], bool) for key in ("start", "stop")):
            raise CompositionError(f"{where}: segment {i}: clip is a clip id, start and stop whole frame numbers")
        try:
            parse_placement(s["placement"])
        except CompositionError as error:
            raise CompositionError(f"{where}: segment {i}: {error}") from None
        segments.append(Segment(s["clip"], s["start"], s["stop"], dict(s["placement"])))
    return segments


def extend(db, motion: Motion | None, piece: tuple[int, int, int], placement: Mapping) -> tuple[Segment, Motion]:
    """Frames ``start:stop`` of clip ``c`` (``piece``), turned by ``placement``'s yaw, and joined onto
    ``motion``, where it leaves off (:func:`~dualmotion.compose.transition.align`: its planted foot, or
    its centre of mass, a frame on); the first segment (``motion`` None) stands at ``placement``'s
    translation. Returns the segment as placed and the motion it makes.

    >>> segment, motion = extend(db, None, (3, 0, 80), {"translation": [1.0, 0.0, 2.0], "yaw": 0.5})  # doctest: +SKIP
    >>> segment, motion = extend(db, motion, (7, 10, 90), {"translation": [0, 0, 0], "yaw": 0.4})    # doctest: +SKIP
    """
    c, start, stop = piece
    profile = _profile(db, c) if motion is None else motion_profile(db, motion)
    following = _segment(db, c, start, stop, profile)
    if motion is not None:
        placement = align(motion, following, profile, yaw=float(placement["yaw"]))
    segment = Segment(db.clips[c].id, start, stop, dict(placement))
    placed = place(following, placement)
    return segment, placed if motion is None else join(motion, placed, profile)


def compose_sequence(db, segments: Sequence[Segment]) -> Motion:
    """The segments as one motion on the first segment's skeleton, each placed by its placement and
    joined to the one before.

    >>> compose_sequence(db, [Segment("16_15", 0, 80, IDENTITY), Segment("09_12", 10, 95, later)])  # doctest: +SKIP
    """
    if not segments:
        raise CompositionError("a sequence needs at least one segment")
    clips = [segment_clip(db, s) for s in segments]
    profile = _profile(db, clips[0])
    motion = None
    for c, segment in zip(clips, segments):
        parse_placement(segment.placement)
        placed = place(_segment(db, c, segment.start, segment.stop, profile), segment.placement)
        motion = placed if motion is None else join(motion, placed, profile)
    motion.name = " + ".join(f"{s.clip}[{s.start}:{s.stop}]" for s in segments)
    return motion


def _segment(db, c: int, start: int, stop: int, profile: SkeletonProfile) -> Motion:
    """Frames ``start:stop`` of clip ``c`` normalised, on ``profile``'s skeleton."""
    try:
        motion = db.segment_motion(c, start, stop)
    except DatabaseError as error:
        raise CompositionError(f"segment {db.clips[c].id}[{start}:{stop}]: {error}") from None
    own = db.profiles[db.clips[c].skeleton]
    if own.skeleton is profile.skeleton:
        return motion
    if not own.skeleton.same_topology(profile.skeleton):
        raise CompositionError(f"segment {db.clips[c].id}[{start}:{stop}] has another skeleton than the "
                               "sequence's first segment (joint names or hierarchy differ)")
    translations = np.repeat(profile.skeleton.offsets[None], motion.n_frames, axis=0)
    # The root travels as far as this body's legs carry it, from where the segment starts.
    root = motion.translations[:, 0]
    translations[:, 0] = root[0] * [1.0, 0.0, 1.0] + (root - root[0] * [1.0, 0.0, 1.0]) * _legs(profile) / _legs(own)
    return Motion(profile.skeleton, motion.fps, translations, motion.rotations, motion.name)


def _legs(profile: SkeletonProfile) -> float:
    """Hip-to-ankle length of the left leg at rest, through the knee."""
    offsets = profile.skeleton.offsets
    return float(np.linalg.norm(offsets[profile.left_knee]) + np.linalg.norm(offsets[profile.left_ankle]))


def _profile(db, c: int) -> SkeletonProfile:
    return db.profiles[db.clips[c].skeleton]


def motion_profile(db, motion: Motion) -> SkeletonProfile:
    """The profile of the database skeleton ``motion`` moves (a sequence's, composed from the database)."""
    return next(p for p in db.profiles if p.skeleton is motion.skeleton)


def segment_clip(db, segment) -> int:
    """The index of ``segment``'s clip (anything with a ``clip`` id), or CompositionError naming it."""
    try:
        return db.clip_index(segment.clip)
    except DatabaseError:
        raise CompositionError(f"segment of unknown clip {segment.clip!r}: the database has no such clip") from None
