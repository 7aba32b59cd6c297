"""``dualmotion query`` and ``dualmotion trajectory``: retrieval from scripts and the shell.

``query`` reads a stroke file (:mod:`dualmotion.sketch.stroke_file`); with its ``times``, matches
follow the pace the stroke was drawn at (``--time-scale`` multiplies them). ``trajectory``
prints a window's path in such a file's canvas, in the same format, so a
real trajectory (edited or not) can be queried back.
"""

from __future__ import annotations

import argparse
import json
from dataclasses import replace
from pathlib import Path

import numpy as np

from dualmotion.compose import Design, compose
from dualmotion.database import LIMBS, Database, open_database
from dualmotion.errors import CameraError, CompositionError, DatabaseError, StrokeError
from dualmotion.motion.body_paths import body_paths
from dualmotion.sketch.camera import Camera
from dualmotion.retrieval.queries import SPACES, left_out, query_global, query_local
from dualmotion.compose.sequence_design import load_sequence_design
from dualmotion.retrieval.limb_sequence import query_limb_sequence
from dualmotion.retrieval.sequence import query_sequence
from dualmotion.retrieval.timing import scaled_times
from dualmotion.sketch.stroke_file import load_stroke, read_stroke

STAGES = ("global", "local")


def register(subparsers) -> None:
    query = subparsers.add_parser(
        "query", help="the windows whose trajectory best matches a stroke",
        description="Retrieve the k windows whose trajectory best matches a stroke (discrete Fréchet distance, "
                    "exact top-k). Global: the centre of mass on the ground; local: a limb in the body frame.")
    _common(query)
    query.add_argument("--space", choices=SPACES, default="screen",
                       help="global stage: compare in canvas pixels (the paper) or on the ground in metres, "
                            "candidates turned to the stroke's direction (default: screen)")
    query.add_argument("-k", type=int, default=5, help="how many matches (default: 5)")
    query.add_argument("--sequence", action="store_true",
                       help="global stage: match a long stroke with a sequence of clip segments, each joined to "
                            "the one before (a stroke one window covers gives one-segment sequences); local stage, "
                            "with --limb and --design: a sequence of that limb's pieces over the design")
    query.add_argument("--design", type=Path, metavar="DESIGN.json",
                       help="local stage with --sequence: the sequence design the limb is grafted onto, as "
                            "dualmotion compose --design takes it")
    query.add_argument("--span", metavar="FIRST:STOP",
                       help="with --design: the design frames the limb's stroke covers, STOP exclusive "
                            "(default: all of them)")
    query.add_argument("--partial", action="store_true",
                       help="match the stroke to the best beginning of each trajectory (a stroke being drawn; "
                            "a timed global stroke is matched to beginnings as long as drawn either way)")
    query.add_argument("--stroke", type=Path, required=True, metavar="STROKE.json",
                       help='{"points": [[x, y], ...], "times": [seconds, ...] (optional), "camera": {...}}')
    query.add_argument("--time-scale", type=float, default=1.0, metavar="X",
                       help="multiply the stroke's times by X (2: the character moves half as fast as drawn; "
                            "default 1)")
    query.add_argument("--words", type=_words, metavar="WORD,WORD",
                       help="only clips whose description has one of these words, e.g. walk,run "
                            "(dualmotion db clips lists the descriptions)")
    query.set_defaults(run=run_query)

    trajectory = subparsers.add_parser(
        "trajectory", help="a window's trajectory in a stroke file's canvas pixels",
        description="Print a window's trajectory in canvas pixels as a stroke file, each frame timed, to make "
                    "test strokes from real motion. Global: the centre of mass on the ground, starting where the file's first "
                    "point meets the ground, or at the origin if the file has no points.")
    _common(trajectory)
    trajectory.add_argument("--window", required=True, metavar="CLIP@START", help="e.g. 02_01@40")
    trajectory.add_argument("--stroke-camera", type=Path, required=True, metavar="STROKE.json",
                            help="a stroke file (or one with only a camera) giving the canvas")
    trajectory.set_defaults(run=run_trajectory)


def _common(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--stage", choices=STAGES, required=True)
    parser.add_argument("--limb", choices=LIMBS, help="local stage: which limb")
    parser.add_argument("--body", metavar="CLIP@START",
                        help="local stage: the body window the limb will be grafted onto; each window's limb is "
                             "then taken as it moves once grafted (without it, on its own clip's torso)")
    parser.add_argument("--body-frames", type=int, metavar="N",
                        help="with --body: its window's first N frames only (a timed global match's frames)")
    parser.add_argument("--with", dest="with_limbs", action="append", default=[], metavar="LIMB=CLIP@START",
                        help="with --body: a limb already chosen for the design (repeatable)")
    parser.add_argument("--no-balance", dest="balance", action="store_false",
                        help="with --body or --design: the composite as grafted, without the balance correction")
    parser.add_argument("--db", type=Path, metavar="FILE", help="a .dmdb database (default: the shipped one)")
    parser.add_argument("--json", action="store_true", help="print JSON instead of a table")


def run_query(args: argparse.Namespace) -> None:
    points, times, camera = read_stroke(args.stroke)
    if points is None:
        raise StrokeError(f"{args.stroke}: a query needs \"points\"")
    drawn = {"times": scaled_times(times, args.time_scale), "words": args.words}
    db = _database(args)
    design = _design(args)
    if args.design is not None and not (args.sequence and args.stage == "local"):
        raise CompositionError("--design is for --stage local --sequence: a limb's pieces over a sequence design")
    if args.sequence and args.stage == "local":
        if args.design is None or design is not None:
            raise StrokeError("--stage local --sequence needs --design DESIGN.json (a sequence design), "
                              "not --body: the limb's pieces are matched over it")
        sequence_design = load_sequence_design(args.design)
        sequence_design = sequence_design if args.balance else replace(sequence_design, balance=False)
        _print_sequences(args, query_limb_sequence(db, _limb(args), points, camera, sequence_design,
                                                   span=_span(args.span), k=args.k, **drawn), limb=True)
        return
    if args.span is not None:
        raise StrokeError("--span goes with --stage local --sequence --design")
    if args.sequence:
        _print_sequences(args, query_sequence(db, points, camera, k=args.k, partial=args.partial, **drawn))
        return
    if args.stage == "global":
        matches = query_global(db, points, camera, space=args.space, k=args.k, partial=args.partial, **drawn)
    else:
        matches = query_local(db, _limb(args), points, camera, k=args.k, partial=args.partial, design=design,
                              **drawn)
    if args.json:
        print(json.dumps([m.to_json() for m in matches]))
        return
    unit = "m" if args.stage == "global" and args.space == "ground" else "px"
    print(f"{'rank':>4}  {'window':<16} {'distance':>12}  {'seconds':>7} {'m/s':>5}  {'placement':<28} description")
    for rank, m in enumerate(matches, 1):
        where = "-" if m.placement is None else (
            "x={:.2f} z={:.2f} yaw={:.1f}°".format(m.placement["translation"][0], m.placement["translation"][2],
                                                  np.degrees(m.placement["yaw"])))
        print(f"{rank:>4}  {m.window:<16} {m.distance:>9.3f} {unit:<2}  {m.frames / db.fps:>7.1f} {m.speed:>5.2f}  "
              f"{where:<28} {m.description}")
    if design is not None and (missing := left_out(db, args.limb, design)).windows:
        print(f"left out: {missing.reason}")


def run_trajectory(args: argparse.Namespace) -> None:
    points, camera = load_stroke(args.stroke_camera)
    db = _database(args)
    w = db.window_index(args.window)
    # A short clip's window lists some frames twice: each real frame once.
    real = np.unique(db.window_rows()[w], return_index=True)[1]
    if args.stage == "global":
        start = np.zeros(3) if points is None else camera.unproject_to_ground(points[:1])[0]
        path = db.global_trajectories()[w][real].astype(float)
        world = np.column_stack([path[:, 0] + start[0], np.zeros(len(path)), path[:, 1] + start[2]])
    elif (design := _design(args)) is None:
        world = db.limb_trajectories(_limb(args))[w][real].astype(float)
    else:
        limb = _limb(args)
        body = design.without_limb(limb)
        motion = compose(db, body.with_limb(limb, args.window))
        world = body_paths(motion, db.profile_of(db.window_index(body.global_window))).limbs[:, LIMBS.index(limb)]
    pixels, in_front = camera.project(world)
    if not in_front.all():
        raise CameraError(f"{args.stroke_camera}: window {args.window}'s trajectory passes behind the camera's eye "
                          f"(frame {int(np.argmin(in_front))})")
    seconds = np.arange(len(pixels)) / db.fps  # each real frame, at the pace it moves
    if args.json:
        print(json.dumps({"window": args.window, "stage": args.stage, "limb": args.limb,
                          "points": pixels.tolist(), "times": seconds.tolist(), "camera": camera.to_json()}))
        return
    print(f"{'frame':>5} {'x_px':>10} {'y_px':>10}")
    for frame, (x, y) in enumerate(pixels):
        print(f"{frame:>5} {x:>10.2f} {y:>10.2f}")


def _words(given: str) -> list[str]:
    words = [w.strip() for w in given.split(",") if w.strip()]
    if not words:
        raise argparse.ArgumentTypeError(f"{given!r}: give words separated by commas, for example walk,run")
    return words


def _database(args: argparse.Namespace) -> Database:
    return open_database(args.db)


def _print_sequences(args: argparse.Namespace, sequences, limb: bool = False) -> None:
    """Clip sequences (cost in metres), or with ``limb`` a limb's pieces over a design (pixels)."""
    if args.json:
        print(json.dumps([s.to_json() for s in sequences]))
        return
    print(f"{'rank':>4}  {'cost ' + ('px' if limb else 'm'):>8}  {'frames':>6}  {'pieces' if limb else 'segments'}")
    for rank, s in enumerate(sequences, 1):
        if limb:
            frames = s.span[1] - s.span[0]
            parts = ", ".join(f"{p.window} at {p.at}" for p in s.pieces)
        else:
            frames = sum(segment.stop - segment.start for segment in s.segments)
            parts = ", ".join(f"{segment.clip}[{segment.start}:{segment.stop}]" for segment in s.segments)
        print(f"{rank:>4}  {s.distance:>8.3f}  {frames:>6}  {parts}{'' if s.exact else '  (within the bound)'}")


def _span(given: str | None) -> tuple[int, int] | None:
    if given is None:
        return None
    first, colon, stop = given.partition(":")
    if not colon or not first.isdigit() or not stop.isdigit():
        raise StrokeError(f"--span {given!r}: give FIRST:STOP, design frames, for example 60:240")
    return int(first), int(stop)


def _design(args: argparse.Namespace) -> Design | None:
    """The design ``--body`` and ``--with`` name (local stage), or None."""
    if args.body is None:
        if args.with_limbs or args.body_frames is not None:
            raise CompositionError("--with and --body-frames need --body: the limbs are chosen for a body")
        return None
    if args.stage != "local":
        raise CompositionError("--body is for --stage local: the global stage chooses the body")
    limbs = {}
    for given in args.with_limbs:
        limb, equals, window = given.partition("=")
        if not equals or not window:
            raise CompositionError(f"--with {given!r}: give LIMB=CLIP@START, for example left_hand=14_02@10")
        limbs[limb] = window
    return Design(args.body, limbs=limbs, balance=args.balance, frames=args.body_frames)


def _limb(args: argparse.Namespace) -> str:
    if args.limb is None:
        raise DatabaseError(f"--stage local needs --limb ({' | '.join(LIMBS)})")
    return args.limb
