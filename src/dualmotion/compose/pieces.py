"""Limbs over a whole sequence: pieces of limb windows grafted onto stretches of a composed motion.

A sequence design's ``"limbs"`` maps a limb to its pieces, in order of time::

    "limbs": {"left_hand": [{"window": "14_02@10", "at": 40},
                            {"window": "16_15@0", "at": 140, "frames": 60}]}

A piece takes its window's local rotations along the limb's chain (joint for
joint by role, by :func:`~dualmotion.compose.graft.graft`, the bones
keeping the body's lengths) onto design frames ``at .. at + frames - 1``:
frame ``at + i`` gets the window's frame ``i``. ``frames`` defaults to the
window's length, cut at the design's end; given, it must fit in both. Pieces
of one limb do not overlap. Outside them the chain moves as the body's own.

Wherever the chain's source changes (a piece begins after the body's own
movement or right after another piece, or the body's own takes over again
after a piece), the pose jump is removed as segments' junctions are
(:func:`~dualmotion.compose.inertialization.inertialize`): the incoming
stretch starts from where the chain was and the offset decays over
``BLEND`` seconds or longer, never turning a joint faster than it turns
around there anyway. Only the chain's rotations are touched.

>>> pieces = read_pieces([{"window": "14_02@10", "at": 40}], "left_hand", "design.json")   # doctest: +SKIP
>>> check_pieces(db, profile, "left_hand", pieces, motion.n_frames, "design.json")        # doctest: +SKIP
>>> motion = graft_pieces(db, motion, profile, "left_hand", pieces)                        # doctest: +SKIP
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass


from dualmotion.compose.graft import graft
from dualmotion.compose.inertialization import inertialize
from dualmotion.compose.transition import BLEND
from dualmotion.errors import CompositionError, DatabaseError
from dualmotion.motion.motion import Motion
from dualmotion.motion.profile import SkeletonProfile

KEYS = {"window", "at", "frames"}


@dataclass(frozen=True)
class Piece:
    """Window ``window``'s ``limb`` on design frames ``at`` onwards, ``frames`` of them (None: as many as
    the window has, up to the design's end)."""

    window: str
    at: int
    frames: int | None = None

    def to_json(self) -> dict:
        return {"window": self.window, "at": self.at, **({} if self.frames is None else {"frames": self.frames})}


def read_pieces(data, limb: str, where: str) -> tuple[Piece, ...]:
    """A limb's pieces from JSON (a list of ``{"window", "at", "frames"?}``), or CompositionError naming
    ``where``, the limb, the piece and what is wrong. Their fit to a design is :func:`check_pieces`'s."""
    if not isinstance(data, list):
        raise CompositionError(f'{where}: "limbs" maps {limb} to a list of pieces '
                               f'[{{"window": "CLIP@START", "at": FRAME}}, ...], got {data!r}')
    pieces = []
    for i, p in enumerate(data):
        if not isinstance(p, Mapping) or not {"window", "at"} <= set(p) <= KEYS:
            raise CompositionError(f'{where}: {limb} piece {i} must have "window" and "at" (and "frames" '
                                   f"if not the whole window), got {p!r}")
        whole = [p[key] for key in ("at", "frames") if key in p]
        if not isinstance(p["window"], str) or not all(isinstance(v, int) and not isinstance(v, bool) for v in whole):
            raise CompositionError(f"{where}: {limb} piece {i}: window is a window id (CLIP@START), at and frames "
                                   "whole frame numbers")
        pieces.append(Piece(p["window"], p["at"], p.get("frames")))
    return tuple(pieces)


def check_pieces(db, profile: SkeletonProfile, limb: str, pieces: Sequence[Piece], frames: int,
                 where: str) -> list[tuple[int, int, int]]:
    """``(window index, first design frame, frame count)`` of each piece on a design of ``frames`` frames
    moving ``profile``'s skeleton, or CompositionError: an unknown window, a chain that cannot be
    grafted, a piece that starts outside the design or runs past its end or its window's, pieces out
    of order or overlapping."""
    spans, end = [], 0
    for i, piece in enumerate(pieces):
        name = f"{where}: {limb} piece {i} ({piece.window} at frame {piece.at})"
        try:
            w = db.window_index(piece.window)
        except DatabaseError as error:
            raise CompositionError(f"{name}: {error}") from None
        if db.profile_of(w).chain_roles(limb) != profile.chain_roles(limb):
            raise CompositionError(f"{name}: its {limb} chain differs in joints or roles from the design's "
                                   "skeleton, so it cannot be grafted onto it")
        if not 0 <= piece.at < frames:
            raise CompositionError(f"{name}: starts beyond the design, whose frames are 0 to {frames - 1}")
        length = int(db.window_frames[w])  # a short clip's window has fewer frames than others
        n = min(length, frames - piece.at) if piece.frames is None else piece.frames
        if not 1 <= n <= length:
            raise CompositionError(f"{name}: frames must be 1 to {length}, the window's length, got {n}")
        if piece.at + n > frames:
            raise CompositionError(f"{name}: its {n} frames run past the design's end (frame {frames - 1}); "
                                   f"give at most {frames - piece.at}")
        if piece.at < end:
            raise CompositionError(f"{name}: starts inside the piece before it, which runs to frame {end - 1}; "
                                   "pieces of one limb go in order and do not overlap")
        spans.append((w, piece.at, n))
        end = piece.at + n
    return spans


def graft_pieces(db, motion: Motion, profile: SkeletonProfile, limb: str,
                 spans: Sequence[tuple[int, int, int]]) -> Motion:
    """``motion`` (on ``profile``'s skeleton) with each of ``spans`` (:func:`check_pieces`) on ``limb``'s
    chain, the junctions inertialized (module docstring)."""
    chain = profile.chain(limb)
    rotations, translations = motion.rotations.copy(), motion.translations.copy()
    for start, stop, donor in _stretches(db, limb, spans, motion.n_frames):
        following = motion.window(start, stop)
        if donor is not None:
            following = graft(following, donor[0], chain, donor[1])
        if start > 0:  # the stretch starts from the chain's pose so far
            previous = Motion(motion.skeleton, motion.fps, translations[:start], rotations[:start])
            blended = inertialize(previous, following, round(BLEND * motion.fps))
            following.rotations[:, chain] = blended.rotations[:, chain]
        rotations[start:stop, chain] = following.rotations[:, chain]
        translations[start:stop, chain] = following.translations[:, chain]
    return Motion(motion.skeleton, motion.fps, translations, rotations, motion.name)


def _stretches(db, limb: str, spans, frames: int):
    """``(start, stop, donor)`` covering frames ``0:frames`` where the chain's source changes: each
    piece (``donor`` its window's first frames and that window's chain), and the body's own movement
    (``donor`` None) between, before and after them."""
    out, at = [], 0
    for w, start, n in spans:
        if start > at:
            out.append((at, start, None))
        out.append((start, start + n, (db.window_motion(w).window(0, n), db.profile_of(w).chain(limb))))
        at = start + n
    if at < frames and out:
        out.append((at, frames, None))
    return out
