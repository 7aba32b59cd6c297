"""``dualmotion compose``: a body window with limb windows grafted on, or a sequence of clip segments,
written as BVH or glTF."""

from __future__ import annotations

import argparse
from pathlib import Path

from dualmotion.compose.compose import compose
from dualmotion.compose.design import Design
from dualmotion.compose.sequence_design import compose_design, load_sequence_design
from dualmotion.database import LIMBS, open_database
from dualmotion.errors import CompositionError
from dualmotion.io.save import output_writer


def register(subparsers) -> None:
    parser = subparsers.add_parser(
        "compose", help="graft limb windows onto a body window and write BVH or glTF",
        description="Take the body (root trajectory and every other joint) from the --global window "
                    "and each limb given from its own window, frame by frame, or a --design of clip segments "
                    "joined one after another, and write the result as BVH or glTF.",
        epilog="example: dualmotion compose --global 02_01@0 --left-hand 14_02@120 -o boxing-walk.bvh")
    parser.add_argument("--global", dest="global_window", metavar="CLIP@START",
                        help="the window that gives the body and its path")
    parser.add_argument("--design", type=Path, metavar="DESIGN.json",
                        help='instead of --global: a sequence of clip segments, {"segments": [{"clip", "start", '
                             '"stop", "placement"}, ...], "limbs": {LIMB: [{"window", "at", "frames"?}, ...]}}, '
                             'as dualmotion query --sequence prints them (limb pieces graft a window\'s limb '
                             'onto design frames at .. at + frames - 1)')
    for limb in LIMBS:
        parser.add_argument(f"--{limb.replace('_', '-')}", dest=limb, metavar="CLIP@START",
                            help=f"the window whose {limb.replace('_', ' ')} chain replaces the body's")
    parser.add_argument("--db", type=Path, metavar="FILE", help="database file (default: the embedded one)")
    parser.add_argument("-o", "--output", type=Path, required=True, metavar="OUT",
                        help="file to write: .bvh for BVH, .glb for binary glTF")
    parser.set_defaults(run=run)


def run(args: argparse.Namespace) -> None:
    write = output_writer(args.output)
    limbs = {limb: getattr(args, limb) for limb in LIMBS if getattr(args, limb)}
    if (args.global_window is None) == (args.design is None):
        raise CompositionError("give the body as --global CLIP@START or a sequence as --design DESIGN.json, one of them")
    if args.design is not None and limbs:
        raise CompositionError("limbs (--left-hand, ...) go with --global; a --design gives its own \"limbs\"")
    db = open_database(args.db)
    if args.design is not None:
        motion = compose_design(db, load_sequence_design(args.design), str(args.design))
    else:
        motion = compose(db, Design(args.global_window, limbs=limbs))
    write(motion, args.output)
    print(f"wrote {args.output}: {motion.n_frames} frames at {motion.fps:g} fps ({motion.name})")

