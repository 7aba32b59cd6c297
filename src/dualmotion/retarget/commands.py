"""``dualmotion retarget``: a motion file moved onto the skeleton of a BVH file."""

from __future__ import annotations

import argparse
from pathlib import Path

from dualmotion.database.floor import floor_height
from dualmotion.errors import MotionFileError
from dualmotion.io import read_motion, write_bvh
from dualmotion.io.load import motion_format
from dualmotion.motion.profile import detect_profile, read_mapping
from dualmotion.motion.motion import Motion
from dualmotion.retarget.rest import RESTS
from dualmotion.retarget.retarget import retarget


def register(subparsers) -> None:
    parser = subparsers.add_parser(
        "retarget", help="move a motion onto another skeleton (a BVH of your character)",
        description="Move MOTION onto the skeleton of TARGET.bvh: the joints of both are paired by "
                    "their roles (root, spine, neck, head, clavicles, arms, hands, hips, knees, feet, "
                    "toes), every paired bone points as in MOTION on every frame, the root's path is "
                    "scaled by the ratio of leg lengths and feet that touched the floor still touch it. "
                    "Joints no role covers keep their rest rotation; the output has the target's "
                    "names, hierarchy and offsets. The target's rest is its offsets when they stand, "
                    "else its first frame (--rest chooses).",
        epilog="example: dualmotion retarget boxing-walk.bvh --to my-character.bvh -o boxing-walk-mine.bvh")
    parser.add_argument("motion", type=Path, metavar="MOTION", help=".bvh, .bvh.gz, .amc or .amc.gz motion")
    parser.add_argument("--to", dest="target", type=Path, required=True, metavar="TARGET.bvh",
                        help="BVH file (.bvh or .bvh.gz) whose skeleton the motion moves onto")
    parser.add_argument("--map", type=Path, metavar="FILE",
                        help="JSON role -> joint name of the target, for roles its names do not give")
    parser.add_argument("--source-map", type=Path, metavar="FILE", help="the same for MOTION's skeleton")
    parser.add_argument("--rest", choices=RESTS, default="auto",
                        help="the target's rest pose: its offsets, its first frame, or auto (default)")
    parser.add_argument("-o", "--output", type=Path, required=True, metavar="OUT.bvh", help="BVH file to write")
    parser.set_defaults(run=run)


def run(args: argparse.Namespace) -> None:
    target = read_target(args.target)
    motion = read_motion(args.motion)
    source_map = read_mapping(args.source_map) if args.source_map else None
    # A file's floor is wherever its capture put it; the retargeted feet stay on that one.
    floor = floor_height(motion.global_positions(), detect_profile(motion.skeleton, source_map))
    moved = retarget(motion, target, read_mapping(args.map) if args.map else None, source_map, args.rest, floor)
    write_bvh(moved, args.output)
    print(f"wrote {args.output}: {moved.n_frames} frames at {moved.fps:g} fps on the "
          f"{len(moved.skeleton)} joints of {args.target.name}")


def read_target(path: Path) -> Motion:
    """The target skeleton's BVH file (MotionFileError for any other kind of file)."""
    if motion_format(path) != "bvh":
        raise MotionFileError(path, None, "a target skeleton is a BVH file (.bvh or .bvh.gz)")
    return read_motion(path)
