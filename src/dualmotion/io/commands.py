"""``dualmotion convert`` and ``dualmotion inspect``: motion files from the command line."""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from dualmotion.io.asf_reader import read_asf
from dualmotion.io.bvh_reader import parse_bvh
from dualmotion.io.load import motion_format, read_motion, subject_asf
from dualmotion.io.save import output_writer
from dualmotion.io.textfile import read_text
from dualmotion.io.units import bvh_unit_scale, scaled


def register(subparsers) -> None:
    convert = subparsers.add_parser(
        "convert", help="convert a motion file (BVH, CMU ASF/AMC, .gz fine) to BVH or glTF in metres",
        description="Convert a motion file to BVH, or to binary glTF (.glb: the skeleton as a skin with a "
                    "mannequin mesh, the motion as an animation), in metres, Y up. CMU AMC clips need their "
                    "ASF skeleton: given with --asf, or found as <subject>.asf beside the clip.",
        epilog="example: dualmotion convert 02_01.amc.gz --asf 02.asf -o 02_01.glb",
    )
    convert.add_argument("input", metavar="INPUT", help=".bvh, .bvh.gz, .amc or .amc.gz file")
    convert.add_argument("--asf", metavar="ASF", help="the AMC's skeleton (default: <subject>.asf beside it)")
    convert.add_argument("--fps", type=float, metavar="F", help="an AMC's frame rate (default 120, CMU's)")
    convert.add_argument("-o", "--output", required=True, metavar="OUT",
                         help="file to write: .bvh for BVH, .glb for binary glTF")
    convert.set_defaults(run=run_convert)

    inspect = subparsers.add_parser(
        "inspect", help="show a motion file's joints, frames, rate, duration and unit",
        description="Show what a motion file holds: joints, frames, frame rate, duration and the "
                    "unit its lengths were read in (metres per file unit).",
    )
    inspect.add_argument("file", metavar="FILE", help=".bvh, .bvh.gz, .amc or .amc.gz file")
    inspect.add_argument("--asf", metavar="ASF", help="an AMC's skeleton (default: <subject>.asf beside it)")
    inspect.add_argument("--json", action="store_true", help="print JSON instead of text")
    inspect.set_defaults(run=run_inspect)


def run_convert(args: argparse.Namespace) -> None:
    write = output_writer(args.output)
    motion = read_motion(args.input, args.asf, args.fps)
    write(motion, args.output)
    print(f"wrote {args.output}: {len(motion.skeleton)} joints, {motion.n_frames} frames at {motion.fps:g} fps")


def run_inspect(args: argparse.Namespace) -> None:
    summary = inspect_file(args.file, args.asf)
    if args.json:
        print(json.dumps(summary, indent=2))
        return
    print(f"{summary['file']}: {summary['format']}")
    print(f"  frames    {summary['frames']} at {summary['fps']:g} fps ({summary['duration']:.2f} s)")
    print(f"  unit      {summary['unit_scale']:.6g} m per file unit")
    print(f"  joints    {len(summary['joints'])}: {' '.join(summary['joints'])}")


def inspect_file(path: str | Path, asf: str | Path | None = None) -> dict:
    """What ``dualmotion inspect --json`` prints for one file.

    >>> inspect_file("/work/shared/mocap/cmu-bvh/02_01.bvh.gz")["unit_scale"]  # doctest: +SKIP
    0.05644444444444444
    """
    path = Path(path)
    if motion_format(path) == "amc":
        skeleton = read_asf(asf if asf is not None else subject_asf(path))
        motion, unit, kind = read_motion(path, skeleton), skeleton.length_scale, "CMU AMC"
    else:
        # Parsed unscaled first: the unit it infers is part of what inspect shows.
        raw = parse_bvh(read_text(path), path)
        unit = bvh_unit_scale(raw.skeleton)
        motion, kind = scaled(raw, unit), "BVH"
    return {
        "file": str(path),
        "format": kind,
        "joints": list(motion.skeleton.names),
        "frames": motion.n_frames,
        "fps": motion.fps,
        "duration": max(motion.n_frames - 1, 0) / motion.fps,
        "unit_scale": unit,
    }
