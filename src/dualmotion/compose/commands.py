"""``dualmotion compose``: a body window with limb windows grafted on, written as BVH or glTF."""

from __future__ import annotations

import argparse
from pathlib import Path

from dualmotion.compose.compose import compose
from dualmotion.compose.design import Design
from dualmotion.database import LIMBS, open_database
from dualmotion.io.save import output_writer


def register(subparsers) -> None:
    parser = subparsers.add_parser(
        "compose", help="graft limb windows onto a body window and write BVH or glTF",
        description="Take the body (root trajectory and every other joint) from the --global window "
                    "and each limb given from its own window, frame by frame, and write the result as BVH.",
        epilog="example: dualmotion compose --global 02_01@0 --left-hand 14_02@120 -o boxing-walk.bvh")
    parser.add_argument("--global", dest="global_window", required=True, metavar="CLIP@START",
                        help="the window that gives the body and its path")
    for limb in LIMBS:
        parser.add_argument(f"--{limb.replace('_', '-')}", dest=limb, metavar="CLIP@START",
                            help=f"the window whose {limb.replace('_', ' ')} chain replaces the body's")
    parser.add_argument("--db", type=Path, metavar="FILE", help="database file (default: the embedded one)")
    parser.add_argument("-o", "--output", type=Path, required=True, metavar="OUT",
                        help="file to write: .bvh for BVH, .glb for binary glTF")
    parser.set_defaults(run=run)


def run(args: argparse.Namespace) -> None:
    write = output_writer(args.output)
    db = open_database(args.db)
    limbs = {limb: getattr(args, limb) for limb in LIMBS if getattr(args, limb)}
    motion = compose(db, Design(args.global_window, limbs=limbs))
    write(motion, args.output)
    print(f"wrote {args.output}: {motion.n_frames} frames at {motion.fps:g} fps ({motion.name})")
