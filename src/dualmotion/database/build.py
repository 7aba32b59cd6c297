"""Build a windowed motion database from motion files.

Per clip: read it, drop a leading T-pose frame (:mod:`~dualmotion.database.tpose`),
resample to one rate (rotations by slerp), find the skeleton's profile,
put the floor at y = 0 (:mod:`~dualmotion.database.floor`), and precompute
per frame what retrieval reads: the world centre of mass, the heading, and
the head and hands relative to the centre of mass in the body frame. Windows
start every ``stride`` frames while a whole window fits. A clip shorter than
one window but at least ``shortest`` frames (one second by default) has one
window, all of it; shorter clips are left out. Windows that end where their
clip ends rather than windows of several lengths: each short clip costs one
window, long clips keep exactly the windows they had, and every per-window
path keeps one shape (see :mod:`~dualmotion.database.database`). A file
that cannot be read (an AMC without its ASF, a binary file named ``.bvh``)
is left out and reported, so one bad file in a folder does not cost the
rest; ``strict`` stops at it.

Motion is kept exact enough to rebuild every pose within a millimetre
(a fraction of one in practice): int16 local rotations of every joint
(:data:`~dualmotion.database.database.QUATERNION_SCALE`), and float32
translations of joint 0 and of every other joint whose translation ever
leaves its rest offset (Bandai Namco's Hips); the rest come from the
skeleton's offsets.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from rich.console import Console
from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn

from dualmotion import __version__
from dualmotion.database.database import QUATERNION_SCALE, Database
from dualmotion.database.header import LIMBS, skeleton_json
from dualmotion.database.floor import floor_height
from dualmotion.database.sources import clip_ids, find_descriptions, motion_files, read_descriptions
from dualmotion.database.storage import write_dmdb
from dualmotion.database.tpose import drop_leading_tpose
from dualmotion.errors import DatabaseError, MotionFileError, ProfileError
from dualmotion.io import read_motion
from dualmotion.motion.body_paths import body_paths
from dualmotion.motion.profile import detect_profile
from dualmotion.motion.resample import resample

# A joint whose translation stays this close to its offset is rebuilt from the offset.
TRANSLATION_TOLERANCE = 1e-6  # metres
# Per-frame arrays, concatenated over clips.
COLUMNS = ("com", "heading", "limbs", "rotations", "translations")


@dataclass
class BuildReport:
    """What a build did, for the command line to tell."""

    database: Database
    skipped: list[str]  # clips shorter than the shortest window
    short: list[str]  # clips shorter than one window, each with one window of all its frames
    tposes_dropped: list[str]  # clips whose leading T-pose frame was dropped
    descriptions: Path | None
    unreadable: list[MotionFileError]  # files left out, each with why (its path, line, message)


def build_database(sources: list[str | Path], output: str | Path, fps: float = 30.0, window_length: int = 100,
                   stride: int = 10, descriptions: str | Path | None = None,
                   mapping: dict[str, str] | None = None, progress: bool = False,
                   strict: bool = False, shortest: int | None = None) -> BuildReport:
    """Build the database of every motion file in ``sources`` into ``output``.

    Clips of ``shortest`` frames (default: one second at ``fps``, at most a
    window) to ``window_length`` have one window, all of them (``report.short``);
    shorter ones are left out (``report.skipped``).

    ``descriptions`` is a clip descriptions TSV (default: found beside the
    sources, see :mod:`~dualmotion.database.sources`); ``mapping`` gives
    profile roles for every skeleton (see :mod:`~dualmotion.motion.profile`).
    Files that cannot be read are left out (``report.unreadable``) unless
    ``strict``, which raises the first one's :class:`MotionFileError`; a
    build with no readable file raises :class:`DatabaseError` listing them.

    >>> report = build_database(["../shared/mocap/cmu-asfamc"], "cmu.dmdb")  # doctest: +SKIP
    >>> report.database.n_windows                                           # doctest: +SKIP
    """
    if not fps > 0 or window_length < 2 or stride < 1:
        raise DatabaseError(f"need fps > 0, a window of at least 2 frames and a stride of at least 1; "
                            f"got fps {fps}, window {window_length}, stride {stride}")
    shortest = min(max(2, round(fps)), window_length) if shortest is None else shortest
    if not 2 <= shortest <= window_length:
        raise DatabaseError(f"the shortest window must be from 2 frames to a window ({window_length}), got {shortest}")
    files = motion_files(sources)
    descriptions = Path(descriptions) if descriptions is not None else find_descriptions(sources)
    described = read_descriptions(descriptions) if descriptions is not None else {}
    skeletons: dict[str, int] = {}  # header form as JSON text -> index
    clips, columns, skipped, tposes, unreadable = [], {name: [] for name in COLUMNS}, [], [], []
    with _progress(progress) as bar:
        task = bar.add_task("building", total=len(files))
        for path, clip_id in zip(files, clip_ids(files)):
            bar.update(task, description=clip_id)
            try:
                captured = read_motion(path)
            except MotionFileError as error:
                if strict:
                    raise
                unreadable.append(error)
                bar.advance(task)
                continue
            trimmed = drop_leading_tpose(captured)
            motion = resample(trimmed, fps)
            if trimmed is not captured:
                tposes.append(clip_id)
            if motion.n_frames < shortest:
                skipped.append(clip_id)
            else:
                data, skeleton, floor, moving = _clip_data(motion, path, mapping)
                for name in COLUMNS:
                    columns[name].append(data[name])
                clips.append({"id": clip_id, "source": str(path), "description": described.get(clip_id, ""),
                              "skeleton": skeletons.setdefault(json.dumps(skeleton), len(skeletons)),
                              "frames": motion.n_frames, "moving_joints": moving, "floor": floor,
                              "source_fps": captured.fps, "source_frames": captured.n_frames,
                              "tpose_dropped": trimmed is not captured})
            bar.advance(task)
    if len(unreadable) == len(files):
        raise DatabaseError(f"could not read any of the {len(files)} motion files, nothing to build:\n"
                            + "\n".join(f"  {error}" for error in unreadable))
    if not clips:
        raise DatabaseError(f"no clip is at least {shortest} frames long at {fps:g} fps: nothing to build"
                            + (f" ({len(unreadable)} other files could not be read)" if unreadable else ""))
    for key, name in (("frame_offset", "com"), ("rotation_offset", "rotations"),
                      ("translation_offset", "translations")):
        rows = np.cumsum([0] + [len(part) for part in columns[name]]).tolist()
        for clip, first in zip(clips, rows):
            clip[key] = first
    starts = [np.arange(0, max(clip["frames"] - window_length, 0) + 1, stride) for clip in clips]
    arrays = {name: np.concatenate(parts) for name, parts in columns.items()}
    arrays["window_clip"] = np.repeat(np.arange(len(clips)), [len(s) for s in starts]).astype(np.int32)
    arrays["window_start"] = np.concatenate(starts).astype(np.int32)
    header = {
        "created_by": f"dualmotion {__version__}",
        "fps": float(fps), "window_length": window_length, "stride": stride, "shortest": shortest,
        "limbs": list(LIMBS),
        "sources": [str(s) for s in sources],
        "descriptions": str(descriptions) if descriptions is not None else None,
        "skeletons": [json.loads(text) for text in skeletons],
        "clips": clips,
    }
    write_dmdb(output, header, arrays)
    short = [clip["id"] for clip in clips if clip["frames"] < window_length]
    return BuildReport(Database.open(output), skipped, short, tposes, descriptions, unreadable)


def _clip_data(motion, path: Path, mapping: dict[str, str] | None) -> tuple[dict, dict, float, list[int]]:
    """One clip's stored arrays (floor at y = 0), its skeleton's header form, its floor
    height and the joints whose translations are stored."""
    skeleton = motion.skeleton
    try:
        profile = detect_profile(skeleton, mapping)
    except ProfileError as error:
        raise ProfileError(f"{path}: {error}") from None
    paths = body_paths(motion, profile)
    floor = floor_height(paths.positions, profile)
    translations = motion.translations.copy()
    translations[:, 0, 1] -= floor
    com = paths.com - [0.0, floor, 0.0]  # heading and body-frame limbs do not see the floor
    still = np.abs(translations - skeleton.offsets).max(axis=(0, 2)) <= TRANSLATION_TOLERANCE
    moving = [0] + [j for j in range(1, len(skeleton)) if not still[j]]
    data = {
        "com": com.astype(np.float32), "heading": paths.heading.astype(np.float32), "limbs": paths.limbs.astype(np.float32),
        "rotations": np.round(motion.rotations.reshape(-1, 4) * QUATERNION_SCALE).astype(np.int16),
        "translations": translations[:, moving].reshape(-1, 3).astype(np.float32),
    }
    return data, skeleton_json(skeleton, profile), floor, moving


def _progress(enabled: bool) -> Progress:
    return Progress(TextColumn("{task.description:>12}"), BarColumn(), MofNCompleteColumn(), TimeElapsedColumn(),
                    console=Console(stderr=True), disable=not enabled)
