"""Transitions between segments of real clips (the default database): align, then join.

Each junction is one a sequence search would make: a stretch of one clip, then the stretch of
another whose first frames best match its last pose (walks, a turn, a walk into a run).
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from dualmotion.compose.contacts import SIDES, foot_contacts, foot_joints
from dualmotion.compose.inertialization import inertialize
from dualmotion.compose.placement import place
from dualmotion.compose.transition import BLEND, align, join, join_all
from dualmotion.compose.two_bone_ik import leg_ik
from dualmotion.errors import CompositionError
from dualmotion.motion.body_frame import heading, to_body_frame
from dualmotion.motion.kinematics import forward_kinematics
from dualmotion.motion.mass import centre_of_mass
from dualmotion.motion.motion import Motion

# (clip, start, stop) then the clip that follows, searched over starts [0, 60) for 60 frames.
JUNCTIONS = [
    (("16_15", 0, 60), "16_31"),   # walk, walk
    (("16_15", 0, 60), "16_17"),   # walk, walk with a 90-degree left turn
    (("16_20", 30, 90), "16_15"),  # out of a 90-degree right turn, walk
    (("16_32", 0, 70), "16_47"),   # walk, walk
    (("16_12", 20, 80), "16_14"),  # veering left, veering right
    (("127_04", 45, 75), "127_19"),  # walking (speeding up), run
]
AROUND = 30  # frames after the junction that count as around it


def segment(db, clip_id, start, stop):
    """Frames start:stop of a clip, normalised as a window is (centre of mass starting above the origin)."""
    c = next(i for i, clip in enumerate(db.clips) if clip.id == clip_id)
    motion, profile = db.clip_motion(c, start, stop), db.profiles[db.clips[c].skeleton]
    motion.translations[:, 0, [0, 2]] -= centre_of_mass(motion.window(0, 1).global_positions(), profile)[0, [0, 2]]
    return motion, profile


def body_pose(motion, profile):
    """Joint positions in the body frame of the root (on the ground, turned with the heading)."""
    positions, world = forward_kinematics(motion.skeleton.parents, motion.translations, motion.rotations)
    ground = positions[:, 0] * [1, 0, 1]
    yaw = heading(world, profile)
    return np.stack([to_body_frame(positions[:, j], ground, yaw) for j in range(positions.shape[1])], axis=1)


def matching_start(db, previous, profile, clip_id, length):
    """The start in [0, 60) whose first two frames best match previous's last two (body-frame poses)."""
    end = body_pose(previous.window(previous.n_frames - 2, previous.n_frames), profile)
    whole, _ = segment(db, clip_id, 0, None)
    pose = body_pose(whole, profile)
    costs = [np.linalg.norm(pose[s:s + 2] - end) for s in range(min(60, whole.n_frames - length))]
    return int(np.argmin(costs))


def speeds(motion):
    """Each joint's local rotation change per frame, degrees (F - 1, J)."""
    r = Rotation.from_quat(motion.rotations)
    return np.degrees((r[1:] * r[:-1].inv()).magnitude())


def concatenated(a, b):
    return Motion(a.skeleton, a.fps, np.concatenate([a.translations, b.translations]),
                  np.concatenate([a.rotations, b.rotations]))


def junction_slides(motion, profile, j, frames):
    """For each foot planted on frames j - 1 and j: how far (m, on the ground) its contact joint at
    j - 1 (the lowest of its foot joints) moves from there while the foot stays planted, over
    the following ``frames`` frames at most."""
    positions = motion.global_positions()
    planted = foot_contacts(positions, profile, motion.fps)
    slides = {}
    for side, name in enumerate(SIDES):
        if not planted[j - 1:j + 1, side].all():
            continue
        end = j
        while end + 1 < len(planted) and planted[end + 1, side] and end < j + frames:
            end += 1
        feet = positions[j - 1:end + 1][:, foot_joints(profile, name)]
        contact = np.argmin(feet[0, :, 1])
        slides[name] = float(np.linalg.norm((feet[:, contact] - feet[0, contact])[:, [0, 2]], axis=1).max())
    return slides


@pytest.fixture(scope="module")
def junctions(db):
    """Per junction: (name, profile, a, b placed by align, joined, plain concatenation)."""
    found = []
    for (clip, start, stop), following in JUNCTIONS:
        a, profile = segment(db, clip, start, stop)
        s = matching_start(db, a, profile, following, 60)
        b, _ = segment(db, following, s, s + 60)
        placed = place(b, align(a, b, profile))
        found.append((f"{clip}[{start}:{stop}] + {following}[{s}:{s + 60}]", profile, a, placed,
                      join(a, placed, profile), concatenated(a, placed)))
    return found


def test_join_keeps_frames_skeleton_and_previous(junctions):
    for _, _, a, b, joined, _ in junctions:
        assert joined.n_frames == a.n_frames + b.n_frames
        assert joined.skeleton is a.skeleton and joined.fps == a.fps
        np.testing.assert_array_equal(joined.rotations[:a.n_frames], a.rotations)
        np.testing.assert_array_equal(joined.translations[:a.n_frames], a.translations)
        # Far from the junction the following segment is itself again.
        np.testing.assert_allclose(joined.rotations[-5:], b.rotations[-5:], atol=1e-9)


def test_align_continues_heading_and_ground_position(junctions):
    for name, profile, a, b, _, _ in junctions:
        both = concatenated(a.window(a.n_frames - 3, a.n_frames), b.window(0, 3))
        positions, world = forward_kinematics(both.skeleton.parents, both.translations, both.rotations)
        yaw = heading(world, profile)
        assert abs(np.angle(np.exp(1j * (yaw[3] - yaw[2])))) < 1e-6, name
        planted = foot_contacts(positions[:3], profile, a.fps)[-1] & foot_contacts(positions[3:], profile, a.fps)[0]
        ankles = [profile.joint(f"{side}_ankle") for side, down in zip(SIDES, planted) if down]
        point = positions[:, ankles].mean(axis=1) if ankles else centre_of_mass(positions, profile)
        # The first frame stands where the last would be one frame later at its last velocity.
        np.testing.assert_allclose(point[3, [0, 2]], (2 * point[2] - point[1])[[0, 2]], atol=1e-9, err_msg=name)


def test_centre_of_mass_and_heading_continuous(junctions):
    for name, profile, a, b, joined, _ in junctions:
        j = a.n_frames
        positions, world = forward_kinematics(joined.skeleton.parents, joined.translations, joined.rotations)
        com = centre_of_mass(positions, profile)[:, [0, 2]]
        steps = np.linalg.norm(np.diff(com, axis=0), axis=1)
        turns = np.abs(np.angle(np.exp(1j * np.diff(heading(world, profile)))))
        for values, unit in ((steps, "m"), (turns, "rad")):
            own = max(values[:j - 1].max(), values[j:].max())
            around = values[j - 1:j + AROUND].max()
            assert around <= 1.5 * own, f"{name}: {unit} {around} > 1.5 × {own}"


def test_planted_feet_do_not_slide(junctions):
    held = 0
    for name, profile, a, _, joined, _ in junctions:
        slides = junction_slides(joined, profile, a.n_frames, round(BLEND * a.fps))
        held += len(slides)
        assert all(s < 0.02 for s in slides.values()), f"{name}: {slides}"
    assert held >= 4  # most junctions of a walk have a foot down


def test_blend_alone_lets_planted_feet_slide(junctions):
    """Without holding the feet the inertialized legs drag a planted foot along."""
    frames = round(BLEND * 30)
    blended = [(profile, a, concatenated(a, inertialize(a, b, frames))) for _, profile, a, b, _, _ in junctions]
    worst = max(max(junction_slides(m, profile, a.n_frames, frames).values(), default=0.0) for profile, a, m in blended)
    assert worst > 0.02


def junction_speed_ratio(a, b, motion):
    """Per joint, its fastest turn around the junction over its fastest inside the two segments."""
    j = a.n_frames
    own = np.maximum(speeds(a).max(axis=0), speeds(b).max(axis=0))
    return speeds(motion)[j - 1:j + AROUND].max(axis=0) / np.maximum(own, 1e-9), own


def test_no_joint_turns_faster_than_inside_the_segments(junctions):
    for name, _, a, b, joined, _ in junctions:
        ratio, own = junction_speed_ratio(a, b, joined)
        # Every joint is below the fastest any joint turns inside the segments, and within a
        # few per cent of its own fastest (the decay may be forced to end within the segment).
        assert speeds(joined)[a.n_frames - 1:a.n_frames + AROUND].max() <= own.max() + 1e-9, name
        worst = int(np.argmax(ratio))
        assert ratio[worst] <= 1.05, f"{name}: {a.skeleton.names[worst]} at {ratio[worst]:.2f}× its own top speed"


def test_plain_concatenation_shows(junctions):
    """The same junctions without join: some joint turns far faster than it ever does inside."""
    for name, _, a, b, joined, plain in junctions:
        assert junction_speed_ratio(a, b, plain)[0].max() > 1.3, name
        assert junction_speed_ratio(a, b, plain)[0].max() > junction_speed_ratio(a, b, joined)[0].max(), name


def test_a_clip_cut_in_two_and_joined_is_itself(db):
    """Joining a clip's two halves gives the clip back, but for the planted foot, which is held
    exactly where the capture lets it slip a little."""
    whole, profile = segment(db, "16_15", 0, 120)
    joined = join(whole.window(0, 60), whole.window(60, 120), profile)
    error = np.linalg.norm(joined.global_positions() - whole.global_positions(), axis=-1)
    legs = set(profile.chain("left_foot") + profile.chain("right_foot"))
    body = [j for j in range(len(whole.skeleton)) if j not in legs]
    assert error[:, body].max() < 0.01
    assert error.max() < 0.05


def test_join_all_aligns_and_joins_each_junction(db):
    pieces = [segment(db, *piece)[0] for piece in (("16_15", 0, 40), ("16_31", 20, 60), ("16_17", 10, 70))]
    profile = segment(db, "16_15", 0, 1)[1]
    motion = join_all(pieces, profile)
    assert motion.n_frames == 140
    com = centre_of_mass(motion.global_positions(), profile)[:, [0, 2]]
    assert np.linalg.norm(np.diff(com, axis=0), axis=1).max() < 0.1  # walking, never a jump
    with pytest.raises(CompositionError):
        join_all([], profile)


def test_join_refuses_other_rates(db):
    a, profile = segment(db, "16_15", 0, 10)
    b = Motion(a.skeleton, 60.0, a.translations, a.rotations)
    with pytest.raises(CompositionError):
        join(a, b, profile)


def test_leg_ik_reaches_and_keeps_the_foot(db):
    motion, profile = segment(db, "16_15", 0, 40)
    parents = motion.skeleton.parents
    positions, world = forward_kinematics(parents, motion.translations, motion.rotations)
    leg = (profile.left_hip, profile.left_knee, profile.left_ankle)
    thigh = np.linalg.norm(positions[:, leg[1]] - positions[:, leg[0]], axis=1)
    shin = np.linalg.norm(positions[:, leg[2]] - positions[:, leg[1]], axis=1)
    # Targets 3 cm from the ankle toward the hip: always within reach.
    towards = positions[:, leg[0]] - positions[:, leg[2]]
    targets = positions[:, leg[2]] + 0.03 * towards / np.linalg.norm(towards, axis=1, keepdims=True)
    solved = leg_ik(motion.rotations, positions, world, parents, leg, targets)
    after, after_world = forward_kinematics(parents, motion.translations, solved)
    np.testing.assert_allclose(after[:, leg[2]], targets, atol=1e-9)
    same = np.abs(np.einsum("fd,fd->f", after_world[:, leg[2]], world[:, leg[2]]))
    np.testing.assert_allclose(same, 1.0, atol=1e-9)  # the foot turned not at all
    others = [j for j in range(len(motion.skeleton)) if j not in leg]
    np.testing.assert_array_equal(solved[:, others], motion.rotations[:, others])
    # Out of reach: the ankle goes as far as the straight leg allows, toward the target.
    far = positions[:, leg[0]] - 2 * towards
    stretched = leg_ik(motion.rotations, positions, world, parents, leg, far)
    reached = forward_kinematics(parents, motion.translations, stretched)[0]
    reach = np.linalg.norm(reached[:, leg[2]] - positions[:, leg[0]], axis=1)
    np.testing.assert_allclose(reach, thigh + shin, atol=2e-4)
    direction = (reached[:, leg[2]] - positions[:, leg[0]]) / reach[:, None]
    wanted = -towards / np.linalg.norm(towards, axis=1, keepdims=True)
    np.testing.assert_allclose(np.einsum("fd,fd->f", direction, wanted), 1.0, atol=1e-9)
