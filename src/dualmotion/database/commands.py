"""``dualmotion db build``, ``dualmotion db info`` and ``dualmotion db clips``."""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

from dualmotion.database.build import build_database
from dualmotion.database.database import Database, open_database
from dualmotion.database.storage import FORMAT_VERSION
from dualmotion.motion.profile import read_mapping


def register(subparsers) -> None:
    db = subparsers.add_parser("db", help="build and inspect motion databases",
                               description="Build windowed motion databases from mocap files, and inspect them.")
    commands = db.add_subparsers(dest="db_command", metavar="COMMAND", required=True)

    build = commands.add_parser(
        "build", help="build a database from BVH and ASF/AMC files and folders",
        description="Import motion files (BVH, CMU AMC with the <subject>.asf beside it; plain or .gz; "
                    "folders are searched recursively), resample them, cut sliding windows and "
                    "precompute what retrieval reads, into one .dmdb file.",
        epilog="example: dualmotion db build ../shared/mocap/cmu-asfamc -o cmu.dmdb")
    build.add_argument("sources", nargs="+", type=Path, metavar="SOURCE", help="motion file or folder")
    build.add_argument("-o", "--output", type=Path, required=True, metavar="FILE", help="database file to write")
    build.add_argument("--fps", type=float, default=30.0, help="frame rate to resample to (default: 30)")
    build.add_argument("--window", type=int, default=100, metavar="L", help="window length in frames (default: 100)")
    build.add_argument("--stride", type=int, default=10, help="frames between window starts (default: 10)")
    build.add_argument("--shortest", type=int, metavar="FRAMES",
                       help="shortest clip kept: a clip shorter than a window has one window, all of it "
                            "(default: one second, at most a window)")
    build.add_argument("--descriptions", type=Path, metavar="TSV",
                       help="clip descriptions (clip<TAB>description<TAB>fps); default: "
                            "cmu-clip-descriptions.tsv in or above a source folder, if any")
    build.add_argument("--mapping", type=Path, metavar="JSON",
                       help="skeleton roles for rigs DualMotion does not recognise: a JSON object "
                            'from role to joint name, e.g. {"root": "pelvis", "head": "head", ...}')
    build.add_argument("--strict", action="store_true",
                       help="stop at the first file that cannot be read (default: leave it out, list it at the end)")
    build.set_defaults(run=run_build)

    info = commands.add_parser("info", help="describe a database: clips, frames, windows, skeletons, size",
                               description="Describe a motion database (default: the embedded CMU database).")
    info.add_argument("--db", type=Path, metavar="FILE", help="database file (default: the embedded one)")
    info.add_argument("--json", action="store_true", help="print JSON instead of a table")
    info.set_defaults(run=run_info)

    clips = commands.add_parser("clips", help="list a database's clips: description, frames, seconds, windows",
                                description="List the clips of a motion database (default: the embedded CMU "
                                            "database) with their description, length and window ids, "
                                            "to find the motions a query can return.",
                                epilog="example: dualmotion db clips --grep walk")
    clips.add_argument("--db", type=Path, metavar="FILE", help="database file (default: the embedded one)")
    clips.add_argument("--grep", metavar="TEXT", help="only clips whose id or description contains TEXT "
                                                      "(case-insensitive)")
    clips.add_argument("--json", action="store_true", help="print JSON instead of a table")
    clips.set_defaults(run=run_clips)


def run_build(args: argparse.Namespace) -> None:
    began = time.perf_counter()
    mapping = read_mapping(args.mapping) if args.mapping else None
    report = build_database(args.sources, args.output, args.fps, args.window, args.stride,
                            args.descriptions, mapping, progress=True, strict=args.strict, shortest=args.shortest)
    db = report.database
    print(f"wrote {args.output}: {len(db.clips)} clips, {db.com.shape[0]:,} frames, {db.n_windows:,} windows, "
          f"{_megabytes(args.output)} in {time.perf_counter() - began:.1f} s")
    if report.short:
        print(f"{len(report.short)} clips shorter than a window ({db.window_length} frames) have one window, "
              f"all of their frames: {', '.join(report.short)}")
    if report.skipped:
        print(f"left out {len(report.skipped)} clips shorter than {db.shortest} frames at {db.fps:g} fps: "
              f"{', '.join(report.skipped)}")
    if report.tposes_dropped:
        print(f"dropped the leading T-pose frame of {', '.join(report.tposes_dropped)}")
    print(f"descriptions: {report.descriptions or 'none found'}")
    if report.unreadable:
        print(f"left out {len(report.unreadable)} files that could not be read (--strict stops at the first):")
        for error in report.unreadable:
            print(f"  {error}")


def run_info(args: argparse.Namespace) -> None:
    db = open_database(args.db)
    info = describe(db)
    if args.json:
        print(json.dumps(info, indent=2))
        return
    print(f"database   {info['path']} ({_megabytes(db.path)}, format {info['format_version']})")
    print(f"clips      {info['clips']} from {', '.join(info['sources'])}")
    print(f"frames     {info['frames']:,} at {info['fps']:g} fps ({info['frames'] / info['fps'] / 60:.1f} min)")
    length, short = info["window_length"], info["short_windows"]
    whole = f"{info['windows'] - short:,} of {length} frames every {info['stride']}"
    print(f"windows    {info['windows']:,}: {whole}, {short} shorter (the whole of each clip of "
          f"{info['shortest']} to {length - 1} frames)" if short else f"windows    {whole}")
    print(f"skeletons  {len(info['skeletons'])}")
    for k, s in enumerate(info["skeletons"]):
        clips = s["clips"]
        print(f"  {k:>3}  {s['joints']:>3} joints, root {s['root']!r}, {len(clips)} clips "
              f"({', '.join(clips[:3])}{', ...' if len(clips) > 3 else ''})")


def run_clips(args: argparse.Namespace) -> None:
    db = open_database(args.db)
    rows = clip_rows(db, args.grep)
    if args.json:
        print(json.dumps(rows, indent=2))
        return
    if not rows:
        print(f"no clip of {db.path} matches {args.grep!r} ({len(db.clips)} clips; try a shorter TEXT)")
        return
    width = max(len("clip"), *(len(r["id"]) for r in rows))
    print(f"{'clip':<{width}}  {'frames':>6}  {'seconds':>7}  {'windows':<22}  description")
    for r in rows:
        ids = r["window_ids"]
        windows = f"{len(ids)}: {ids[0]}" + (f" … @{ids[-1].rpartition('@')[2]}" if len(ids) > 1 else
                                             " (all of it)" if r["frames"] < db.window_length else "")
        print(f"{r['id']:<{width}}  {r['frames']:>6}  {r['seconds']:>7.1f}  {windows:<22}  {r['description']}")
    print(f"{len(rows)} of {len(db.clips)} clips; window ids are clip@start, every {db.stride} frames")


def clip_rows(db: Database, grep: str | None = None) -> list[dict]:
    """What ``db clips --json`` prints: each clip whose id or description contains ``grep``
    (any case), with its description, frames, seconds, window ids and frames per window
    (``window_frames``: the window length, or all of a clip shorter than a window).

    >>> [r["id"] for r in clip_rows(Database.open_default(), "veer left")]  # doctest: +SKIP
    ['16_11', '16_12', '16_23', '16_24', '16_37', '16_38', '16_48']
    """
    needle = (grep or "").casefold()
    windows = [[] for _ in db.clips]
    for w, c in enumerate(db.window_clip):
        windows[c].append(db.window_ids[w])
    return [{"id": clip.id, "description": clip.description, "source": clip.source, "frames": clip.frames,
             "seconds": round(clip.frames / db.fps, 3), "window_ids": windows[c],
             "window_frames": min(clip.frames, db.window_length)}
            for c, clip in enumerate(db.clips)
            if needle in clip.id.casefold() or needle in clip.description.casefold()]


def describe(db: Database) -> dict:
    """What ``db info --json`` prints: ``short_windows`` are the windows of fewer than ``window_length``
    frames (at least ``shortest``), one for each clip of ``short_clips``."""
    short = db.window_frames < db.window_length
    return {
        "path": str(db.path), "bytes": db.path.stat().st_size, "format_version": FORMAT_VERSION,
        "clips": len(db.clips), "frames": int(db.com.shape[0]), "windows": db.n_windows,
        "fps": db.fps, "window_length": db.window_length, "stride": db.stride, "shortest": db.shortest,
        "short_windows": int(short.sum()),
        "short_clips": [db.clips[int(c)].id for c in db.window_clip[short]],
        "sources": db.sources,
        "skeletons": [{"joints": len(s), "root": s.names[p.root],
                       "clips": [c.id for c in db.clips if c.skeleton == k]}
                      for k, (s, p) in enumerate(zip(db.skeletons, db.profiles))],
        "clip_list": [{"id": r["id"], "frames": r["frames"], "windows": len(r["window_ids"]),
                       "window_frames": r["window_frames"]} for r in clip_rows(db)],
    }


def _megabytes(path: Path) -> str:
    return f"{Path(path).stat().st_size / 1e6:.1f} MB"
