"""``dualmotion eval`` (how far a motion is from a reference) and ``dualmotion study``."""

from __future__ import annotations

import argparse

from dualmotion.evaluate.metrics import motion_errors
from dualmotion.io import read_motion


def register(subparsers) -> None:
    evaluate = subparsers.add_parser(
        "eval", help="compare a motion with a reference: Euler MSE, geodesic angle, position error",
        description="Compare two motions of the same skeleton, frame count and rate, frame by frame: "
                    "the paper's mean squared Euler-angle difference (eq. 5, degrees squared, each "
                    "difference wrapped to (-180, 180]), the mean geodesic angle between joint rotations "
                    "(degrees) and the mean distance between world joint positions (metres, root path included).",
        epilog="example: dualmotion eval designed.bvh reference.bvh")
    evaluate.add_argument("motion", metavar="MOTION", help="the motion to judge (.bvh, .amc, .gz fine)")
    evaluate.add_argument("reference", metavar="REFERENCE", help="the motion it should match")
    evaluate.set_defaults(run=run_eval)


def run_eval(args: argparse.Namespace) -> None:
    errors = motion_errors(read_motion(args.motion), read_motion(args.reference))
    rows = [("euler_mse", f"{errors.euler_mse:.3f}", "deg^2", "mean squared Euler-angle difference (paper eq. 5)"),
            ("geodesic", f"{errors.geodesic_deg:.3f}", "deg", "mean angle between joint rotations"),
            ("position", f"{errors.position_m:.4f}", "m", "mean distance between world joint positions")]
    for name, value, unit, meaning in rows:
        print(f"{name:<10} {value:>12} {unit:<6} {meaning}")
