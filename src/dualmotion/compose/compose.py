"""Turn a design into one motion: place the body's window, graft the limbs' windows."""

from __future__ import annotations

from dataclasses import replace

from dualmotion.compose.design import Design
from dualmotion.compose.graft import graft
from dualmotion.compose.placement import place
from dualmotion.database import Database
from dualmotion.errors import CompositionError, DatabaseError
from dualmotion.motion.motion import Motion


def compose(db: Database, design: Design) -> Motion:
    """The design's motion: ``L`` frames of the placed body, each chosen limb from its window.

    The body keeps its root trajectory and every joint outside the replaced
    chains; each chain (``profile.chain(limb)``) takes its window's local
    rotations frame by frame. Windows whose skeletons differ in topology
    raise :class:`CompositionError` naming both.

    >>> db = Database.open_default()                                               # doctest: +SKIP
    >>> motion = compose(db, Design("02_01@0", limbs={"left_hand": "14_02@120"}))  # doctest: +SKIP
    >>> write_bvh(motion, "boxing-walk.bvh")                                       # doctest: +SKIP
    """
    g = _window_index(db, design.global_window, "global")
    profile = db.profile_of(g)
    motion = place(db.window_motion(g), design.placement)
    for limb, window in design.limbs.items():
        w = _window_index(db, window, limb)
        donor = db.window_motion(w)
        if not donor.skeleton.same_topology(motion.skeleton):
            raise CompositionError(
                f"cannot graft the {limb} of {window} onto {design.global_window}: the skeleton of "
                f"{_skeleton_source(db, w)} and the skeleton of {_skeleton_source(db, g)} differ "
                "in joint names or hierarchy")
        motion = graft(motion, donor, profile.chain(limb))
    picks = "".join(f" + {limb} {window}" for limb, window in design.limbs.items())
    return replace(motion, name=f"{design.global_window}{picks}")


def _window_index(db: Database, window_id: str, role: str) -> int:
    try:
        return db.window_index(window_id)
    except DatabaseError as error:
        raise CompositionError(f"{role} window: {error}") from None


def _skeleton_source(db: Database, w: int) -> str:
    clip = db.clips[int(db.window_clip[w])]
    skeleton = db.skeletons[clip.skeleton]
    return f"{clip.id} ({clip.source}: {len(skeleton)} joints, root {skeleton.names[0]!r})"
