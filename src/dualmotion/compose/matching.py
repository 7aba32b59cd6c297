"""Whether two motions can be combined or compared joint by joint, frame by frame."""

from __future__ import annotations

from dualmotion.errors import CompositionError
from dualmotion.motion.motion import Motion


def require_matching(a: Motion, b: Motion, action: str, same_skeleton: bool = True) -> None:
    """CompositionError unless ``a`` and ``b`` share a frame count, a rate and (``same_skeleton``) a
    skeleton topology.

    ``action`` says what was being attempted, for the message:

    >>> require_matching(walk, cmu_run, "graft 'run' onto 'walk'")  # doctest: +SKIP
    CompositionError: cannot graft 'run' onto 'walk': skeleton of 'run' (31 joints, root 'Hips') ...
    """
    if same_skeleton and not a.skeleton.same_topology(b.skeleton):
        raise CompositionError(
            f"cannot {action}: skeleton of {_describe(a)} and skeleton of {_describe(b)} "
            "differ in joint names or hierarchy")
    if a.n_frames != b.n_frames:
        raise CompositionError(
            f"cannot {action}: {a.name or 'motion'!r} has {a.n_frames} frames, "
            f"{b.name or 'motion'!r} has {b.n_frames} frames")
    if a.fps != b.fps:
        raise CompositionError(
            f"cannot {action}: {a.name or 'motion'!r} is at {a.fps:g} fps, "
            f"{b.name or 'motion'!r} at {b.fps:g} fps (resample one first)")


def _describe(motion: Motion) -> str:
    s = motion.skeleton
    return f"{motion.name or 'motion'!r} ({len(s)} joints, root {s.names[0]!r})"
