"""``dualmotion compose``: a body window with limb windows grafted on, or a sequence of clip segments,
written as BVH or glTF."""

from __future__ import annotations

import argparse
from dataclasses import replace
from pathlib import Path

from dualmotion.compose.compose import composition
from dualmotion.compose.design import Design, require_limb
from dualmotion.compose.follow import DrawnStroke
from dualmotion.compose.sequence_design import design_composition, read_sequence_design
from dualmotion.database import LIMBS, open_database
from dualmotion.errors import CompositionError, StrokeError
from dualmotion.io.json_file import read_json
from dualmotion.io.save import output_writer
from dualmotion.sketch.stroke_file import stroke_fields


def register(subparsers) -> None:
    parser = subparsers.add_parser(
        "compose", help="graft limb windows onto a body window and write BVH or glTF",
        description="Take the body (root trajectory and every other joint) from the --global window "
                    "and each limb given from its own window, frame by frame, or a --design of clip segments "
                    "joined one after another, and write the result as BVH or glTF.",
        epilog="example: dualmotion compose --global 02_01@0 --left-hand 14_02@120 -o boxing-walk.bvh; "
               "dualmotion compose --design long.json --follow stroke.json -o long.glb")
    parser.add_argument("--global", dest="global_window", metavar="CLIP@START",
                        help="the window that gives the body and its path")
    parser.add_argument("--frames", type=int, metavar="N",
                        help="with --global: the window's first N frames only (a timed stroke's match lasts what "
                             "the pen drew: dualmotion query --json gives its frames)")
    parser.add_argument("--design", type=Path, metavar="DESIGN.json",
                        help='instead of --global: a sequence of clip segments, {"segments": [{"clip", "start", '
                             '"stop", "placement"}, ...], "limbs": {LIMB: [{"window", "at", "frames"?}, ...]}}, '
                             'as dualmotion query --sequence prints them (limb pieces graft a window\'s limb '
                             'onto design frames at .. at + frames - 1); the strokes it follows, as the HTTP API '
                             'takes them, "follow": {"points", "camera"} and "limbs_follow": {LIMB: {"points", '
                             '"camera", "span"?}}, bend it (--follow and --follow-limb take their place)')
    for limb in LIMBS:
        parser.add_argument(f"--{limb.replace('_', '-')}", dest=limb, metavar="CLIP@START",
                            help=f"the window whose {limb.replace('_', ' ')} chain replaces the body's")
    parser.add_argument("--follow", type=Path, metavar="STROKE.json",
                        help="bend the motion onto this stroke (the file dualmotion query takes: points, camera, "
                             "optional times): its centre of mass walks on the drawn line, planted feet pinned, "
                             "limbs kept; a bend too sharp is eased and the command says by how much")
    parser.add_argument("--follow-limb", dest="follow_limbs", action="append", default=[], metavar="LIMB=STROKE.json",
                        help="pin a limb's end to its stroke drawn in the local camera (body frame), by two-bone IK "
                             "(repeatable); over a --design it covers the frames of the limb's pieces")
    parser.add_argument("--no-balance", dest="balance", action="store_false",
                        help="leave the composite as grafted: no balance correction of the pelvis and trunk "
                             "(by default the character stands over its feet as its body did)")
    parser.add_argument("--db", type=Path, metavar="FILE", help="database file (default: the embedded one)")
    parser.add_argument("-o", "--output", type=Path, required=True, metavar="OUT",
                        help="file to write: .bvh for BVH, .glb for binary glTF")
    parser.set_defaults(run=run)


def run(args: argparse.Namespace) -> None:
    write = output_writer(args.output)
    limbs = {limb: getattr(args, limb) for limb in LIMBS if getattr(args, limb)}
    if (args.global_window is None) == (args.design is None):
        raise CompositionError("give the body as --global CLIP@START or a sequence as --design DESIGN.json, one of them")
    if args.design is not None and (limbs or args.frames is not None):
        raise CompositionError("limbs (--left-hand, ...) and --frames go with --global; a --design gives its own "
                               "\"limbs\" and segments")
    follow = None if args.follow is None else drawn_stroke(args.follow)
    limbs_follow = dict(_limb_stroke(given) for given in args.follow_limbs)
    db = open_database(args.db)
    if args.design is not None:
        where = str(args.design)
        data = read_json(args.design, "design", CompositionError)
        design = read_sequence_design(data, where)
        # The strokes the design file follows, as the HTTP API's sequence designs carry them; --follow and
        # --follow-limb take the place of its own.
        own, own_limbs = _design_strokes(data, where)
        design = replace(design, follow=own if follow is None else follow, limbs_follow={**own_limbs, **limbs_follow})
        # --no-balance turns it off; without it, the design file says ("balance": false, or on).
        made = design_composition(db, design if args.balance else replace(design, balance=False), str(args.design))
    else:
        made = composition(db, Design(args.global_window, limbs=limbs, follow=follow, limbs_follow=limbs_follow,
                                      balance=args.balance, frames=args.frames))
    motion = made.motion
    write(motion, args.output)
    print(f"wrote {args.output}: {motion.n_frames} frames at {motion.fps:g} fps ({motion.name})")
    if made.bend is not None and not made.bend.full:
        print(f"bent less than the stroke asked: {made.bend.describe()}")


def drawn_stroke(path: Path) -> DrawnStroke:
    """The stroke of a stroke file (as ``dualmotion query`` takes it), or StrokeError naming the file."""
    return _drawn(read_json(path, "stroke", StrokeError), str(path), "stroke file")


def _drawn(data, where: str, what: str = "stroke", span: tuple[int, int] | None = None) -> DrawnStroke:
    """A stroke to follow from its JSON ``data`` (points, camera, optional times), or an error naming ``where``."""
    points, _, camera = stroke_fields(data, where, what)
    if points is None:
        raise StrokeError(f'{where}: a stroke to follow needs "points"')
    return DrawnStroke(points, camera, span)


def _design_strokes(data: dict, where: str) -> tuple[DrawnStroke | None, dict[str, DrawnStroke]]:
    """A design file's ``"follow"`` (``{"points", "camera"}``) and ``"limbs_follow"`` (``{LIMB: {"points",
    "camera", "span"?}}``, a span ``[first, stop)`` of design frames), or an error naming the key."""
    follow = None if data.get("follow") is None else _drawn(data["follow"], f'{where}: "follow"')
    given = data.get("limbs_follow") or {}
    if not isinstance(given, dict):
        raise CompositionError(f'{where}: "limbs_follow" maps a limb to the stroke it follows, got {given!r}')
    limbs = {}
    for limb, stroke in given.items():
        at = f'{where}: "limbs_follow": {limb!r}'
        try:
            require_limb(limb)
        except CompositionError as error:
            raise CompositionError(f'{where}: "limbs_follow": {error}') from None
        span = stroke.get("span") if isinstance(stroke, dict) else None
        if span is not None and not (isinstance(span, list) and len(span) == 2 and all(
                isinstance(v, int) and not isinstance(v, bool) and v >= 0 for v in span)):
            raise CompositionError(f'{at}: "span" is [first, stop), two design frames, got {span!r}')
        limbs[limb] = _drawn(stroke, at, span=None if span is None else tuple(span))
    return follow, limbs


def _limb_stroke(given: str) -> tuple[str, DrawnStroke]:
    limb, equals, path = given.partition("=")
    if not equals or not path:
        raise CompositionError(f"--follow-limb {given!r}: give LIMB=STROKE.json, for example left_hand=hand.json")
    return require_limb(limb), drawn_stroke(Path(path))

