"""Turn a design into one motion: place the body's window, graft the limbs' windows, keep it on the floor,
bend it onto the strokes it follows, keep it balanced."""

from __future__ import annotations

from dataclasses import dataclass, replace

from dualmotion.compose.balance import balanced, own_legs
from dualmotion.compose.design import FEET, Design
from dualmotion.compose.floor_contact import floor_lift, lifted, lowest_foot
from dualmotion.compose.follow import follow_stroke, kept_legs
from dualmotion.compose.path_bend import Bend
from dualmotion.compose.follow_limb import follow_limbs
from dualmotion.compose.graft import graft
from dualmotion.compose.placement import place
from dualmotion.database import Database
from dualmotion.errors import CompositionError, DatabaseError
from dualmotion.motion.motion import Motion


def compose(db: Database, design: Design) -> Motion:
    """The design's motion: the placed body window's frames, each chosen limb from its window.

    The body keeps its root trajectory and every joint outside the replaced
    chains; each chain (``profile.chain(limb)``) takes its window's local
    rotations frame by frame, joint for joint by role when the window has
    another skeleton. A grafted leg keeps the body's floor contact
    (:mod:`~dualmotion.compose.floor_contact`). A limb covers the body's
    frames, its window's first ones: a body window of a short clip takes
    the start of a longer limb window, and a limb window shorter than the
    body raises :class:`CompositionError`, as do windows whose chains'
    roles differ from the body's, naming both.

    With ``balance`` (the default) it then stands over its feet as the body did
    (:mod:`~dualmotion.compose.balance`), with a ``follow`` stroke it is bent onto it, and with
    ``limbs_follow`` each of those limbs is pinned to its stroke (:mod:`~dualmotion.compose.follow`,
    :mod:`~dualmotion.compose.follow_limb`); :func:`composition` says how far it was bent. The
    balance comes before the bend: the bend has the last word on where the centre of mass goes
    (on the stroke) and pins the planted feet it stands on, so it keeps the balance, where a
    balance after it would move the centre of mass off the stroke.

    >>> db = Database.open_default()                                               # doctest: +SKIP
    >>> motion = compose(db, Design("02_01@0", limbs={"left_hand": "14_02@120"}))  # doctest: +SKIP
    >>> write_bvh(motion, "boxing-walk.bvh")                                       # doctest: +SKIP
    """
    return composition(db, design).motion


@dataclass(frozen=True)
class Composition:
    """A design's motion, and how far it was bent onto its follow stroke (None: it has none)."""

    motion: Motion
    bend: Bend | None = None


def composition(db: Database, design: Design) -> Composition:
    """:func:`compose`'s motion and its :class:`~dualmotion.compose.follow.Bend`: the steps in order.

    >>> composition(db, Design("16_15@0", follow=DrawnStroke(points, camera))).bend.full  # doctest: +SKIP
    True
    """
    body, motion = assemble(db, design)
    profile = db.profile_of(db.window_index(design.global_window))
    if FEET & design.limbs.keys():
        motion = lifted(motion, floor_lift(lowest_foot(motion, profile), lowest_foot(body, profile)))
    grafted = {limb: [(0, motion.n_frames)] for limb in design.limbs}
    kept = kept_legs(grafted, motion.n_frames)
    if design.balance and design.limbs:
        motion = balanced(motion, body, profile, own_legs(kept, body.fps))
    motion, bend = follow_stroke(motion, profile, design.follow, kept)
    motion = follow_limbs(motion, profile, design.limbs_follow)
    return Composition(motion, bend)


def assemble(db: Database, design: Design) -> tuple[Motion, Motion]:
    """``(body, grafted)``: the placed body window, and it with the design's limbs grafted, not yet lifted."""
    g = _window_index(db, design.global_window, "global")
    profile = db.profile_of(g)
    body = place(_frames(db.window_motion(g), design.frames), design.placement)
    motion = body
    for limb, window in design.limbs.items():
        w = _window_index(db, window, limb)
        donor_profile = db.profile_of(w)
        if donor_profile.chain_roles(limb) != profile.chain_roles(limb):
            raise CompositionError(
                f"cannot graft the {limb} of {window} onto {design.global_window}: the {limb} chain of "
                f"{_skeleton_source(db, w)} and that of {_skeleton_source(db, g)} differ in joints or roles")
        donor = db.window_motion(w)
        if donor.n_frames < body.n_frames:
            raise CompositionError(
                f"cannot graft the {limb} of {window} onto {design.global_window}: the {limb} window is "
                f"{donor.n_frames} frames, shorter than the body's {body.n_frames}")
        motion = graft(motion, donor.window(0, body.n_frames), profile.chain(limb), donor_profile.chain(limb))
    picks = "".join(f" + {limb} {window}" for limb, window in design.limbs.items())
    return body, replace(motion, name=f"{design.global_window}{picks}")


def _frames(window: Motion, frames: int | None) -> Motion:
    """The first ``frames`` of ``window`` (all for None), or CompositionError if it has fewer."""
    if frames is None:
        return window
    if frames > window.n_frames:
        raise CompositionError(f"the body window {window.name} has {window.n_frames} frames, not {frames}")
    return window.window(0, frames)


def _window_index(db: Database, window_id: str, role: str) -> int:
    try:
        return db.window_index(window_id)
    except DatabaseError as error:
        raise CompositionError(f"{role} window: {error}") from None


def _skeleton_source(db: Database, w: int) -> str:
    clip = db.clips[int(db.window_clip[w])]
    skeleton = db.skeletons[clip.skeleton]
    return f"{clip.id} ({clip.source}: {len(skeleton)} joints, root {skeleton.names[0]!r})"
