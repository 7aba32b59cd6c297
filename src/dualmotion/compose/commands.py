"""``dualmotion compose``: a body window with limb windows grafted on, or a sequence of clip segments,
written as BVH or glTF."""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from dualmotion.compose.compose import compose
from dualmotion.compose.design import Design
from dualmotion.compose.sequence import compose_sequence, read_design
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
                             '"stop", "placement"}, ...], "limbs": {}}, as dualmotion query --sequence prints them')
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
        motion = compose_sequence(db, read_design(_json(args.design), str(args.design)))
    else:
        motion = compose(db, Design(args.global_window, limbs=limbs))
    write(motion, args.output)
    print(f"wrote {args.output}: {motion.n_frames} frames at {motion.fps:g} fps ({motion.name})")


def _json(path: Path):
    try:
        return json.loads(path.read_text(encoding="utf-8"))
    except OSError as error:
        raise CompositionError(f"{path}: cannot read the design ({error.strerror or error})") from None
    except (UnicodeDecodeError, json.JSONDecodeError) as error:
        raise CompositionError(f"{path}: not a JSON design ({error})") from None
