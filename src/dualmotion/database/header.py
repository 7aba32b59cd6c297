"""The JSON header of a ``.dmdb`` file: written by the build, checked on open.

A database file may be damaged or hand-edited, so :func:`decode` trusts no
field: every number is checked for its type and range and every array for
its dtype, shape and the rows the clips claim, before anything is indexed.
Whatever is wrong raises ValueError naming the field; the caller turns
it into a :class:`~dualmotion.errors.DatabaseError` naming the file.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from dualmotion.errors import ProfileError
from dualmotion.motion.profile import SkeletonProfile, detect_profile
from dualmotion.motion.skeleton import Skeleton
from dualmotion.motion.body_paths import LIMBS

# name: (dtype, trailing shape) of every stored array.
KINDS = {str: "text", list: "a list", dict: "a JSON object"}
ARRAYS = {
    "com": ("<f4", (3,)), "heading": ("<f4", ()), "limbs": ("<f4", (len(LIMBS), 3)),
    "rotations": ("<i2", (4,)), "translations": ("<f4", (3,)),
    "window_clip": ("<i4", ()), "window_start": ("<i4", ()),
}


@dataclass(frozen=True)
class Clip:
    """One source motion in a database."""

    id: str  # the source's file name without suffixes, e.g. '02_01'
    source: str  # the file it was built from, as the build was given it
    description: str  # from the CMU clip descriptions, '' when there is none
    skeleton: int  # index into Database.skeletons and Database.profiles
    frames: int
    frame_offset: int  # its first row in the per-frame arrays


@dataclass
class Contents:
    """A checked header with its arrays."""

    fps: float
    window_length: int
    stride: int
    shortest: int  # frames of the shortest window: a clip shorter than one window has one window, all of it
    sources: list[str]
    skeletons: list[Skeleton]
    profiles: list[SkeletonProfile]
    clips: list[Clip]
    moving: list[np.ndarray]  # per clip, the joints whose translations are stored
    rotation_offset: list[int]  # per clip, its first row in "rotations"
    translation_offset: list[int]  # per clip, its first row in "translations"
    arrays: dict[str, np.ndarray]


def skeleton_json(skeleton: Skeleton, profile: SkeletonProfile) -> dict:
    """The header form of a skeleton and its profile (floats kept exactly)."""
    return {
        "names": list(skeleton.names),
        "parents": skeleton.parents.tolist(),
        "offsets": skeleton.offsets.tolist(),
        "channels": [list(c) for c in skeleton.channels],
        "end_sites": {str(j): e.tolist() for j, e in skeleton.end_sites.items()},
        "profile": profile.names(),
    }


def decode(header: dict, arrays: dict[str, np.ndarray]) -> Contents:
    """The checked contents of a header and its arrays (ValueError naming what is wrong)."""
    try:
        return _decode(_typed(dict, header, "header"), arrays)
    except (KeyError, TypeError, IndexError, ProfileError) as error:
        raise ValueError(f"{type(error).__name__}: {error}") from None


def _decode(header: dict, arrays: dict[str, np.ndarray]) -> Contents:
    fps = header["fps"]
    if isinstance(fps, bool) or not isinstance(fps, (int, float)) or not math.isfinite(fps) or fps <= 0:
        raise ValueError(f"fps is {fps!r}, expected a positive number")
    window_length = _whole(header["window_length"], "window_length", 1)
    stride = _whole(header["stride"], "stride", 1)
    # Files written before short clips were kept have no "shortest": every window is whole.
    shortest = _whole(header.get("shortest", window_length), "shortest", 1, window_length)
    sources = [_typed(str, s, "a source") for s in _typed(list, header["sources"], "sources")]
    if header["limbs"] != list(LIMBS):
        raise ValueError(f"it stores the paths of {header['limbs']!r}, this DualMotion needs {list(LIMBS)}: "
                         "an older build; build it again with 'dualmotion db build'")
    for name, (dtype, trailing) in ARRAYS.items():
        if name not in arrays or arrays[name].dtype != np.dtype(dtype) or arrays[name].shape[1:] != trailing:
            raise ValueError(f"array {name!r} is missing or not {dtype} (N, {', '.join(map(str, trailing))})")
    frames = len(arrays["com"])
    for name in ("heading", "limbs"):
        if len(arrays[name]) != frames:
            raise ValueError(f"array {name!r} has {len(arrays[name])} rows, com has {frames}")
    skeletons, profiles = [], []
    for k, data in enumerate(_typed(list, header["skeletons"], "skeletons")):
        skeleton = _skeleton(_typed(dict, data, f"skeleton {k}"), k)
        mapping = _typed(dict, data["profile"], f"skeleton {k}'s profile")
        skeletons.append(skeleton)
        roles = {role: _typed(str, name, f"skeleton {k}'s {role}") for role, name in mapping.items()}
        profiles.append(detect_profile(skeleton, roles))
    clips, moving, rotation_offset, translation_offset = [], [], [], []
    for c, data in enumerate(_typed(list, header["clips"], "clips")):
        data, what = _typed(dict, data, f"clip {c}"), f"clip {c}"
        skeleton = _whole(data["skeleton"], f"{what} skeleton", 0, len(skeletons) - 1)
        joints = len(skeletons[skeleton])
        n = _whole(data["frames"], f"{what} frames", 0)
        first = _whole(data["frame_offset"], f"{what} frame_offset", 0, frames - n)
        stored = [_whole(j, f"{what} moving joint", 0, joints - 1)
                  for j in _typed(list, data["moving_joints"], f"{what} moving_joints")]
        if len(set(stored)) != len(stored):
            raise ValueError(f"{what} lists a moving joint twice")
        rotation_offset.append(_whole(data["rotation_offset"], f"{what} rotation_offset", 0,
                                      len(arrays["rotations"]) - n * joints))
        translation_offset.append(_whole(data["translation_offset"], f"{what} translation_offset", 0,
                                         len(arrays["translations"]) - n * len(stored)))
        clips.append(Clip(_typed(str, data["id"], f"{what} id"), _typed(str, data["source"], f"{what} source"),
                          _typed(str, data["description"], f"{what} description"), skeleton, n, first))
        moving.append(np.array(stored, dtype=int))
    window_clip, window_start = arrays["window_clip"], arrays["window_start"]
    if len(window_clip) != len(window_start):
        raise ValueError("window_clip and window_start differ in length")
    if len(window_clip):
        if window_clip.min() < 0 or window_clip.max() >= len(clips):
            raise ValueError("windows refer to clips that do not exist")
        lengths = np.array([clip.frames for clip in clips])[window_clip]
        start = window_start.astype(np.int64)
        # A window runs past its clip's end only as the one window of a clip shorter than a window.
        all_of_clip = (start == 0) & (lengths >= shortest)
        if start.min() < 0 or np.any((start + window_length > lengths) & ~all_of_clip):
            raise ValueError("windows run past the end of their clips")
    return Contents(float(fps), window_length, stride, shortest, sources, skeletons, profiles, clips, moving,
                    rotation_offset, translation_offset, arrays)


def _skeleton(data: dict, k: int) -> Skeleton:
    what = f"skeleton {k}"
    names = [_typed(str, n, f"{what} joint name") for n in _typed(list, data["names"], "names")]
    parents = [_whole(p, f"{what} parent", -1, len(names) - 1) for p in _typed(list, data["parents"], "parents")]
    offsets = _vectors(data["offsets"], f"{what} offsets")
    channels = tuple(tuple(_typed(str, c, f"{what} channel") for c in _typed(list, cs, "channels"))
                     for cs in _typed(list, data["channels"], "channels"))
    end_sites = {}
    for j, offset in _typed(dict, data["end_sites"], f"{what} end_sites").items():
        if not (j.isdigit() and int(j) < len(names)):
            raise ValueError(f"{what} has an End Site on joint {j!r}, which does not exist")
        end_sites[int(j)] = _vectors([offset], f"{what} End Site")[0]
    return Skeleton(tuple(names), np.array(parents, dtype=int), offsets, channels, end_sites)


def _vectors(value, what: str) -> np.ndarray:
    rows = _typed(list, value, what)
    if not all(isinstance(r, list) and len(r) == 3 and all(_is_number(x) for x in r) for r in rows):
        raise ValueError(f"{what} must be [x, y, z] numbers")
    return np.array(rows, dtype=float).reshape(-1, 3)


def _is_number(x) -> bool:
    return isinstance(x, (int, float)) and not isinstance(x, bool) and math.isfinite(x)


def _whole(value, what: str, low: int, high: int | None = None) -> int:
    if isinstance(value, bool) or not isinstance(value, int) or value < low or (high is not None and value > high):
        bounds = f"from {low} to {high}" if high is not None else f"of at least {low}"
        raise ValueError(f"{what} is {value!r}, expected a whole number {bounds}")
    return value


def _typed(kind: type, value, what: str):
    """``value`` if it is a ``kind`` (str, list or dict), else ValueError naming ``what``."""
    if not isinstance(value, kind):
        raise ValueError(f"{what} is {value!r}, expected {KINDS[kind]}")
    return value
