"""Motion metrics against hand-computed values on tiny skeletons."""

from __future__ import annotations

import json
from dataclasses import asdict, fields

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from dualmotion.cli import main
from dualmotion.errors import CompositionError
from dualmotion.evaluate.metrics import (UNITS, MotionErrors, euler_mse, geodesic_error, motion_errors,
                                         position_error, wrap_degrees)
from dualmotion.evaluate.study import INTERFACES, Trial
from dualmotion.evaluate.summary import summarise
from dualmotion.io import write_bvh
from dualmotion.motion.motion import Motion
from dualmotion.motion.skeleton import Skeleton

ROOT = ("Xposition", "Yposition", "Zposition", "Zrotation", "Xrotation", "Yrotation")
ZXY = ("Zrotation", "Xrotation", "Yrotation")
XYZ = ("Xrotation", "Yrotation", "Zrotation")


def chain_skeleton(names=("hips", "spine", "neck"), child_channels=(ZXY, ZXY)) -> Skeleton:
    """Joints stacked one metre apart up +Y."""
    n = len(names)
    return Skeleton(tuple(names), np.arange(-1, n - 1), np.array([[0.0, 1.0, 0.0]] * n),
                    (ROOT, *child_channels))


def posed(skeleton: Skeleton, eulers: dict[int, tuple[str, list]], frames: int = 1,
          root=(0.0, 1.0, 0.0)) -> Motion:
    """A motion whose joint ``j`` has Euler angles ``eulers[j] = (order, degrees)``, the rest identity."""
    rotations = np.tile([0.0, 0.0, 0.0, 1.0], (frames, len(skeleton), 1))
    for j, (order, degrees) in eulers.items():
        rotations[:, j] = Rotation.from_euler(order, np.broadcast_to(degrees, (frames, 3)), degrees=True).as_quat()
    return Motion.from_root(skeleton, 30, np.tile(root, (frames, 1)), rotations, name="m")


def test_identical_motions_have_zero_error():
    s = chain_skeleton()
    m = posed(s, {0: ("ZXY", [40, -20, 170]), 1: ("ZXY", [10, 80, -5])}, frames=4)
    errors = motion_errors(m, m)
    assert errors.euler_mse == 0.0 and errors.geodesic_deg == 0.0 and errors.position_m == 0.0


def test_one_joint_bent_ninety_degrees():
    s = chain_skeleton()
    bent = posed(s, {1: ("ZXY", [90, 0, 0])})
    rest = posed(s, {})
    # Three joints, one differs by 90° about its first channel.
    assert euler_mse(bent, rest) == pytest.approx(90**2 / 3)
    assert geodesic_error(bent, rest) == pytest.approx(90 / 3)
    # The neck swings from (0, 3, 0) to (-1, 2, 0); the other two stay.
    assert position_error(bent, rest) == pytest.approx(np.sqrt(2) / 3)


def test_angles_are_read_in_each_joints_channel_order():
    zxy = chain_skeleton(child_channels=(ZXY, ZXY))
    xyz = chain_skeleton(child_channels=(XYZ, ZXY))
    angles = {1: ("ZXY", [10, 20, 30])}
    # Read as ZXY the pose is exactly (10, 20, 30): 100 + 400 + 900 over 3 joints.
    assert euler_mse(posed(zxy, angles), posed(zxy, {})) == pytest.approx(1400 / 3)
    as_xyz = Rotation.from_euler("ZXY", [10, 20, 30], degrees=True).as_euler("XYZ", degrees=True)
    assert euler_mse(posed(xyz, angles), posed(xyz, {})) == pytest.approx(np.sum(as_xyz**2) / 3)
    assert np.sum(as_xyz**2) != pytest.approx(1400)


def test_differences_wrap_around_180_degrees():
    s = chain_skeleton()
    a = posed(s, {1: ("ZXY", [179, 0, 0])})
    b = posed(s, {1: ("ZXY", [-179, 0, 0])})
    assert euler_mse(a, b) == pytest.approx(2**2 / 3)
    assert geodesic_error(a, b) == pytest.approx(2 / 3)
    np.testing.assert_array_equal(wrap_degrees(np.array([358.0, -358.0, 180.0, -180.0, 540.0])),
                                  [-2.0, 2.0, 180.0, 180.0, 180.0])


def test_mean_is_over_frames_as_well_as_joints():
    s = chain_skeleton()
    rest = posed(s, {}, frames=2)
    half = rest.window(0, 2)
    half.rotations[1, 2] = Rotation.from_euler("ZXY", [0, 0, 60], degrees=True).as_quat()
    assert euler_mse(half, rest) == pytest.approx(60**2 / 6)
    assert geodesic_error(half, rest) == pytest.approx(60 / 6)


def test_root_translation_counts_in_position_error_only():
    s = chain_skeleton()
    here = posed(s, {1: ("ZXY", [0, 30, 0])})
    there = posed(s, {1: ("ZXY", [0, 30, 0])}, root=(1.0, 1.0, 0.0))
    assert position_error(here, there) == pytest.approx(1.0)
    assert euler_mse(here, there) == 0.0 and geodesic_error(here, there) == 0.0


def test_metrics_are_symmetric():
    s = chain_skeleton()
    rng = np.random.default_rng(3)
    a, b = (Motion.from_root(s, 30, rng.normal(size=(5, 3)), Rotation.random(15, rng).as_quat().reshape(5, 3, 4))
            for _ in range(2))
    assert euler_mse(a, b) == pytest.approx(euler_mse(b, a))
    assert geodesic_error(a, b) == pytest.approx(geodesic_error(b, a))
    assert position_error(a, b) == pytest.approx(position_error(b, a))
    assert euler_mse(a, b) > 0 and geodesic_error(a, b) > 0 and position_error(a, b) > 0


def test_mismatched_skeletons_and_lengths_are_errors():
    a = posed(chain_skeleton(), {}, frames=3)
    renamed = posed(chain_skeleton(names=("hips", "spine", "head")), {}, frames=3)
    with pytest.raises(CompositionError, match="differ in joint names"):
        euler_mse(a, renamed)
    with pytest.raises(CompositionError, match="has 3 frames.*has 2 frames"):
        position_error(a, a.window(0, 2))
    slow = Motion(a.skeleton, 60, a.translations, a.rotations, "slow")
    with pytest.raises(CompositionError, match="60 fps"):
        geodesic_error(slow, a)


@pytest.fixture
def bent_and_rest(tmp_path) -> list[str]:
    """Two BVH files of a three-joint chain: the spine bent 90° about Z, and at rest."""
    s = chain_skeleton()
    paths = tmp_path / "bent.bvh", tmp_path / "rest.bvh"
    write_bvh(posed(s, {1: ("ZXY", [90, 0, 0])}, frames=2), paths[0])
    write_bvh(posed(s, {}, frames=2), paths[1])
    return [str(p) for p in paths]


EXPECTED = {"euler_mse": 2700.0, "geodesic_deg": 30.0, "position_m": np.sqrt(2) / 3}


def test_eval_command_prints_all_three_with_their_units(bent_and_rest, capsys):
    assert main(["eval", *bent_and_rest]) == 0
    rows = [line.split()[:3] for line in capsys.readouterr().out.splitlines()]
    assert {name: float(value) for name, value, _ in rows} == pytest.approx(EXPECTED, abs=1e-3)
    assert [(name, unit) for name, _, unit in rows] == [("euler_mse", "deg²"), ("geodesic_deg", "deg"),
                                                        ("position_m", "m")]


def test_eval_json_has_the_same_names(bent_and_rest, capsys):
    assert main(["eval", "--json", *bent_and_rest]) == 0
    assert json.loads(capsys.readouterr().out) == pytest.approx(EXPECTED, abs=1e-3)


def test_eval_names_are_the_study_csv_columns():
    """``dualmotion eval``'s names are trials.csv's columns and results.csv's column stems."""
    blank = {f.name: {"int": 1, "str": "", "float": 0.0}[f.type] for f in fields(Trial)}
    trials = [Trial(**{**blank, "reference": "R1", "user": user, "interface": interface, "euler_mse": 100.0 * user + k,
                       "geodesic_deg": 10.0 + k, "position_m": 0.1 + k})
              for user in (0, 1, 2) for k, interface in enumerate(INTERFACES)]
    assert set(UNITS) == {f.name for f in fields(MotionErrors)}
    assert set(UNITS) <= set(asdict(trials[0]))
    results_columns = set(summarise(trials, ["R1"])[0])
    assert {f"{name}_{interface}_mean" for name in UNITS for interface in INTERFACES} <= results_columns
