"""Join consecutive segments of a long motion so the junction does not show.

Two steps per junction. :func:`align` places the following segment on the
ground so that it continues the previous one (position and heading).
:func:`join` then removes what is left of the jump, the pose, by
inertialization (:mod:`~dualmotion.compose.inertialization`), and keeps a
foot planted across the junction where it was planted: two-bone IK on the
leg (:mod:`~dualmotion.compose.two_bone_ik`) holds it until the following
segment lifts it, then lets go smoothly.

>>> placement = align(previous, following, profile)                      # doctest: +SKIP
>>> motion = join(previous, place(following, placement), profile)        # doctest: +SKIP
>>> motion = join_all([walk, turn, run], profile)  # aligns and joins each junction  # doctest: +SKIP
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from scipy.spatial.transform import Rotation

from dualmotion.compose.contacts import SIDES, foot_contacts, foot_joints
from dualmotion.compose.inertialization import decay, half_past, half_turn_past, inertialize, schedule, turns
from dualmotion.compose.placement import place
from dualmotion.compose.two_bone_ik import leg_ik
from dualmotion.errors import CompositionError
from dualmotion.motion.body_frame import heading, yaw_rotation
from dualmotion.motion.kinematics import forward_kinematics
from dualmotion.motion.mass import centre_of_mass
from dualmotion.motion.motion import Motion
from dualmotion.motion.profile import SkeletonProfile

BLEND = 0.3  # seconds over which the pose offset decays
RELEASE = 0.2  # seconds, at the least, over which a held foot is let go once it lifts
REACH = 0.999  # of a held leg's length, at most, from hip to ankle: the knee stays bent


def align(previous: Motion, following: Motion, profile: SkeletonProfile, yaw: float | None = None) -> dict:
    """The placement (as :func:`~dualmotion.compose.placement.place` takes it) that makes ``following``'s
    first frame continue ``previous``'s last on the ground.

    Turned by the placement (by ``yaw`` if given: a turn the caller chose, say to follow a stroke;
    the rest of the heading jump is then :func:`join`'s to blend), ``following`` starts with the
    heading ``previous`` ends with. Its first
    frame stands where ``previous``'s last would be one frame later at its last ground velocity, so
    the character neither stops nor jumps: measured on the feet planted in both (the mean of
    their ankles), else on the centre of mass. ``following`` may be placed anywhere (normalised,
    as ``db.window_motion`` gives it, or not).

    Why those points. Without a planted foot, the centre of mass: it is what the search matches and
    places segments by (database paths, placements), and where the body's mass goes is what the
    eye follows; the root swings with the pose, and that difference is the pose's, which
    :func:`join` blends. With a foot planted across the junction, that foot: two strides rarely
    put a foot at the same place under the centre of mass (10 cm apart is common), and a foot
    held where the centre of mass puts it would have to slide or out-reach its leg, while the
    body shifting those centimetres over the blend reads as a shift of weight.

    >>> placement = align(db.clip_motion(c, 0, 60), db.window_motion(w), profile)  # doctest: +SKIP
    """
    before, after = _tail(previous), following.window(0, min(following.n_frames, 3))
    points = [before.global_positions(), after.global_positions()]
    planted = [foot_contacts(p, profile, previous.fps) for p in points]
    planted = planted[0][-1] & planted[1][0]
    ankles = [profile.joint(f"{name}_ankle") for name, down in zip(SIDES, planted) if down]
    anchor = [p[:, ankles].mean(axis=1) if ankles else centre_of_mass(p, profile) for p in points]
    headings = [heading(forward_kinematics(m.skeleton.parents, m.translations, m.rotations)[1], profile)
                for m in (before, after)]
    turn = float(headings[0][-1] - headings[1][0]) if yaw is None else float(yaw)
    turn = (turn + np.pi) % (2 * np.pi) - np.pi
    translation = _extrapolate(anchor[0]) - yaw_rotation(turn).apply(anchor[1][0])
    return {"translation": [float(translation[0]), 0.0, float(translation[2])], "yaw": turn}


def join(previous: Motion, following: Motion, profile: SkeletonProfile, blend: int | None = None) -> Motion:
    """``previous`` then ``following`` (already placed, e.g. by :func:`align`) as one motion.

    ``following``'s first frames carry the offset from ``previous``'s pose, decaying over
    ``blend`` frames (default ``BLEND`` seconds) or longer for a joint that moves too fast then
    (:func:`~dualmotion.compose.inertialization.inertialize`). A foot planted across the
    junction stays where ``previous`` planted it until ``following`` lifts it, the body lowered
    a little where the leg could not reach otherwise. ``previous`` is unchanged. Both need the
    same joints and frame rate.

    >>> motion = join(walk, place(run, align(walk, run, profile)), profile)  # doctest: +SKIP
    >>> motion.n_frames == walk.n_frames + run.n_frames                     # doctest: +SKIP
    True
    """
    if not previous.skeleton.same_topology(following.skeleton) or previous.fps != following.fps:
        raise CompositionError(
            f"cannot join {following.name!r} to {previous.name!r}: their joints or frame rates differ")
    if previous.n_frames == 0:
        return following.window(0, following.n_frames)
    blend = round(BLEND * previous.fps) if blend is None else blend
    blended = _hold_feet(previous, following, inertialize(previous, following, blend), profile)
    return Motion(previous.skeleton, previous.fps,
                  np.concatenate([previous.translations, blended.translations]),
                  np.concatenate([previous.rotations, blended.rotations]), previous.name)


def join_all(segments: Sequence[Motion], profile: SkeletonProfile, blend: int | None = None) -> Motion:
    """The segments one after another, each aligned to the one before and joined.

    >>> motion = join_all([db.clip_motion(a, 0, 60), db.clip_motion(b, 30, 90)], profile)  # doctest: +SKIP
    """
    if not segments:
        raise CompositionError("nothing to join: no segments")
    motion = segments[0]
    for following in segments[1:]:
        motion = join(motion, place(following, align(motion, following, profile)), profile, blend)
    return motion


def _hold_feet(previous: Motion, following: Motion, blended: Motion, profile: SkeletonProfile) -> Motion:
    """``blended`` with each foot planted across the junction kept where ``previous`` put it.

    Planted across the junction: on ``previous``'s last frame and ``following``'s first, read on
    the two placed one after the other (speeds across the junction), with ``following`` as it
    is or as blended. While either keeps it down, two-bone IK moves the foot (ankle position,
    foot orientation) from where ``previous`` left it as ``following`` moves its own (a heel
    rolling up), less the slip of its contact over the ground, so the foot neither slides nor
    turns with the blend. Where the blended hip is too far for the leg to reach, the body is
    lowered (:func:`_drop`). When the foot lifts, what the IK changed in the leg's rotations is
    an offset like any other and decays as inertialization does
    (:func:`~dualmotion.compose.inertialization.schedule`: no faster than the leg moves).
    """
    parents = following.skeleton.parents
    tail = _tail(previous)
    raw, world = forward_kinematics(parents, following.translations, following.rotations)
    last, last_world = forward_kinematics(parents, tail.translations, tail.rotations)
    mixed = blended.global_positions()
    planted = foot_contacts(np.concatenate([last, raw]), profile, following.fps)[len(last) - 1:]
    planted |= foot_contacts(np.concatenate([last, mixed]), profile, following.fps)[len(last) - 1:]
    release = max(round(RELEASE * following.fps), 1)
    holds = []
    for side, name in enumerate(SIDES):
        if not planted[:2, side].all():
            continue
        leg = tuple(profile.joint(f"{name}_{role}") for role in ("hip", "knee", "ankle"))
        lift = int(np.argmin(planted[1:, side])) if not planted[1:, side].all() else len(raw)
        targets = raw[:lift, leg[2]] + (half_past(last[::-1, leg[2]]) - half_past(raw[:, leg[2]]))
        targets -= _slip(raw[:lift, foot_joints(profile, name)])
        step = half_turn_past(world[:, leg[2]]).inv() * half_turn_past(last_world[::-1, leg[2]])
        holds.append((leg, lift, targets, (Rotation.from_quat(world[:lift, leg[2]]) * step).as_quat()))
    if not holds:
        return blended
    translations = blended.translations.copy()
    translations[:, 0, 1] -= _drop(mixed, holds, release)
    positions, now = forward_kinematics(parents, translations, blended.rotations)
    rotations = blended.rotations.copy()
    for leg, lift, targets, foot in holds:
        rotations[:lift] = leg_ik(rotations[:lift], positions[:lift], now[:lift], parents, leg, targets, foot)
        if lift == len(raw):
            continue
        leg = list(leg)
        held, free = (Rotation.from_quat(r[lift - 1:, leg]) for r in (rotations, blended.rotations))
        correction = (held[0] * free[0].inv()).as_rotvec()
        before, steps = turns(rotations[:lift, leg]), turns(blended.rotations[lift - 1:, leg])
        share = schedule(correction, before, steps, release)
        rotations[lift:, leg] = (Rotation.from_rotvec(share[1:, :, None] * correction) * free[1:]).as_quat()
    return Motion(blended.skeleton, blended.fps, translations, rotations, blended.name)


def _drop(positions: np.ndarray, holds: list, release: int) -> np.ndarray:
    """How far ``(F,)`` to lower the body so each held leg reaches its targets with its knee bent
    (``REACH`` of its length at most); after a leg lifts, what it needed decays over ``release``.

    A hip ``dx`` from its target on the ground and ``dy`` above it is within ``R`` of it once
    lowered by ``dy - sqrt(R² - dx²)``.
    """
    drop = np.zeros(len(positions))
    for (hip, knee, ankle), lift, targets, _ in holds:
        p = positions[:lift]
        reach = REACH * sum(np.linalg.norm(p[:, b] - p[:, a], axis=1) for a, b in ((hip, knee), (knee, ankle)))
        apart = p[:, hip] - targets
        ground = np.minimum(np.linalg.norm(apart[:, [0, 2]], axis=1), reach)
        need = np.maximum(apart[:, 1] - np.sqrt(reach ** 2 - ground ** 2), 0.0)
        after = need[-1] * decay(np.arange(1, len(drop) - lift + 1), release)
        drop = np.maximum(drop, np.concatenate([need, after]))
    return drop


def _slip(feet: np.ndarray) -> np.ndarray:
    """How far ``(F, 3)`` the ground contact of a planted foot (its lowest joint on each frame, of
    ``feet (F, k, 3)``) has slipped over the ground since the first frame: the capture's own slip."""
    rows = np.arange(len(feet) - 1)
    low = np.argmin(feet[:-1, :, 1], axis=1)
    steps = feet[rows + 1, low] - feet[rows, low]
    steps[:, 1] = 0.0
    return np.concatenate([np.zeros((1, 3)), np.cumsum(steps, axis=0)])


def _tail(motion: Motion) -> Motion:
    """The last (up to) three frames: enough for a velocity at the end."""
    return motion.window(max(motion.n_frames - 3, 0), motion.n_frames)


def _extrapolate(points: np.ndarray) -> np.ndarray:
    """Where the last of ``points (F, 3)`` goes one frame later at its last velocity."""
    return 2 * points[-1] - points[-2] if len(points) > 1 else points[-1]
