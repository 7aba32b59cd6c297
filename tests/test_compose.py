"""Composition on a small database of real clips: Bandai Namco walk, punch and bye, and a CMU BVH."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from dualmotion.cli import main
from dualmotion.compose import Design, compose
from dualmotion.database.build import build_database
from dualmotion.errors import CompositionError
from dualmotion.io import read_bvh
from dualmotion.motion.kinematics import forward_kinematics

WALK, PUNCH, BYE = "dataset-1_walk_normal_001@0", "dataset-1_punch_normal_001@60", "dataset-1_bye_normal_001@0"
CMU = "01_01@100"


@pytest.fixture(scope="module")
def db(mocap, tmp_path_factory):
    bandai = mocap / "bandai-namco" / "dataset-1"
    files = [bandai / f"dataset-1_{name}_normal_001.bvh.gz" for name in ("walk", "punch", "bye")]
    return build_database([*files, mocap / "cmu-bvh" / "01_01.bvh.gz"],
                          tmp_path_factory.mktemp("db") / "mixed.dmdb").database


def window(db, window_id):
    return db.window_motion(db.window_index(window_id))


def world(motion):
    return forward_kinematics(motion.skeleton.parents, motion.translations, motion.rotations)


def in_parent_frame(motion, chain):
    """Positions of a chain's joints in the world frame of the chain's parent joint."""
    positions, quats = world(motion)
    parent = motion.skeleton.parents[chain[0]]
    relative = positions[:, chain] - positions[:, parent, None]
    return Rotation.from_quat(np.repeat(quats[:, parent], len(chain), axis=0)).inv().apply(
        relative.reshape(-1, 3)).reshape(relative.shape)


def test_body_alone_is_the_normalised_window(db):
    body = window(db, WALK)
    motion = compose(db, Design(WALK))
    assert motion.n_frames == db.window_length
    np.testing.assert_array_equal(motion.rotations, body.rotations)
    np.testing.assert_array_equal(motion.translations, body.translations)


@pytest.mark.parametrize("limb", ["left_hand", "right_hand", "head"])
def test_limb_chain_comes_from_its_window_and_the_rest_from_the_body(db, limb):
    body, donor = window(db, WALK), window(db, PUNCH)
    chain = db.profile_of(db.window_index(WALK)).chain(limb)
    rest = [j for j in range(len(body.skeleton)) if j not in chain]
    # Grafting alone: the balance that follows it moves the pelvis and the legs (test_balance.py).
    motion = compose(db, Design(WALK, limbs={limb: PUNCH}, balance=False))

    np.testing.assert_array_equal(motion.rotations[:, chain], donor.rotations[:, chain])
    np.testing.assert_array_equal(motion.rotations[:, rest], body.rotations[:, rest])
    np.testing.assert_array_equal(motion.translations, body.translations)
    # Forward kinematics: the body's joints stay where they were, the limb
    # moves relative to its parent exactly as in its own window.
    np.testing.assert_allclose(world(motion)[0][:, rest], world(body)[0][:, rest], atol=1e-12)
    np.testing.assert_allclose(in_parent_frame(motion, chain), in_parent_frame(donor, chain), atol=1e-9)
    assert not np.allclose(in_parent_frame(motion, chain), in_parent_frame(body, chain), atol=1e-3)


def test_placement_moves_the_body_rigidly_and_keeps_the_limbs(db):
    placement = {"translation": [2.0, 0.0, -1.5], "yaw": 0.7}
    plain = compose(db, Design(WALK, limbs={"left_hand": PUNCH}, balance=False))
    placed = compose(db, Design(WALK, placement, {"left_hand": PUNCH}, balance=False))
    turn = Rotation.from_rotvec([0.0, 0.7, 0.0])
    (p0, q0), (p1, q1) = world(plain), world(placed)
    np.testing.assert_allclose(p1, turn.apply(p0.reshape(-1, 3)).reshape(p0.shape) + [2.0, 0.0, -1.5], atol=1e-9)
    root = db.profile_of(db.window_index(WALK)).root
    np.testing.assert_allclose((turn * Rotation.from_quat(q0[:, root])).as_matrix(),
                               Rotation.from_quat(q1[:, root]).as_matrix(), atol=1e-12)
    # Only the top joint changes locally.
    np.testing.assert_array_equal(placed.rotations[:, 1:], plain.rotations[:, 1:])
    np.testing.assert_array_equal(placed.translations[:, 1:], plain.translations[:, 1:])


def test_new_body_keeps_the_limb_choices_and_clearing_restores_the_body(db):
    later_walk = "dataset-1_walk_normal_001@90"
    first = Design(WALK, limbs={"left_hand": PUNCH, "head": BYE})
    second = first.with_global(later_walk, {"translation": [0.5, 0.0, 0.0], "yaw": -1.0})
    assert second.limbs == first.limbs
    new_body, punch, bye = window(db, later_walk), window(db, PUNCH), window(db, BYE)
    profile = db.profile_of(db.window_index(later_walk))
    left, head, right = (profile.chain(limb) for limb in ("left_hand", "head", "right_hand"))
    motion = compose(db, second)
    np.testing.assert_array_equal(motion.rotations[:, left], punch.rotations[:, left])
    np.testing.assert_array_equal(motion.rotations[:, head], bye.rotations[:, head])
    np.testing.assert_array_equal(motion.rotations[:, right], new_body.rotations[:, right])
    assert not np.allclose(motion.rotations[:, left], new_body.rotations[:, left])

    cleared = compose(db, second.without_limb("head").without_limb("left_hand"))
    placed_alone = compose(db, Design(later_walk, second.placement))
    np.testing.assert_array_equal(cleared.rotations, placed_alone.rotations)
    np.testing.assert_array_equal(cleared.translations, placed_alone.translations)
    np.testing.assert_array_equal(cleared.rotations[:, 1:], new_body.rotations[:, 1:])


def test_limb_from_another_subject_of_the_same_rig_keeps_the_body_bone_lengths(db):
    assert db.clips[db.window_clip[db.window_index(BYE)]].skeleton != db.clips[0].skeleton
    motion = compose(db, Design(WALK, limbs={"right_hand": BYE}))
    assert motion.skeleton is window(db, WALK).skeleton


def test_mismatched_skeletons_name_both(db):
    with pytest.raises(CompositionError, match=r"01_01 .*cmu-bvh/01_01\.bvh\.gz.*31 joints.*"
                                               r"dataset-1_walk_normal_001 .*22 joints"):
        compose(db, Design(WALK, limbs={"left_hand": CMU}))


def test_unknown_windows_and_limbs_are_errors(db):
    with pytest.raises(CompositionError, match="global window: unknown window 'nope@0'"):
        compose(db, Design("nope@0"))
    with pytest.raises(CompositionError, match="left_hand window: unknown window .*start at frames 0, 10"):
        compose(db, Design(WALK, limbs={"left_hand": "dataset-1_punch_normal_001@5"}))
    with pytest.raises(CompositionError, match="unknown limb 'tail'"):
        Design(WALK, limbs={"tail": PUNCH})
    with pytest.raises(CompositionError, match="unknown limb 'left_leg'"):
        Design(WALK).with_limb("left_leg", PUNCH)
    with pytest.raises(CompositionError, match="placement"):
        Design(WALK, {"translation": [0, 0], "yaw": 0})


def test_compose_command_writes_the_design_as_bvh(db, tmp_path, capsys):
    out = tmp_path / "boxing-walk.bvh"
    assert main(["compose", "--db", str(db.path), "--global", WALK, "--left-hand", PUNCH, "-o", str(out)]) == 0
    assert "100 frames" in capsys.readouterr().out
    written = read_bvh(out)
    expected = compose(db, Design(WALK, limbs={"left_hand": PUNCH}))
    np.testing.assert_allclose(written.global_positions(), expected.global_positions(), atol=1e-4)
    assert main(["compose", "--db", str(db.path), "--global", WALK, "--head", CMU, "-o", str(out)]) == 1
    assert "differ in joints or roles" in capsys.readouterr().err
