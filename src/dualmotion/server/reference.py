"""A reference motion uploaded by the page: BVH bytes to a motion, in memory.

The upload is parsed in memory and no client-given path is opened: the
file name only names the file (in messages, and in the designs database
when the page keeps a reference with its design). Compression is told by
the gzip magic bytes; the unzipped text is bounded so a gzip bomb stops
early.
"""

from __future__ import annotations

import gzip
import io
import zlib
from pathlib import PurePath

from dualmotion.errors import MotionFileError
from dualmotion.io import bvh_unit_scale, decode_text, parse_bvh
from dualmotion.io.units import scaled
from dualmotion.motion.motion import Motion
from dualmotion.motion.resample import resample
from dualmotion.server.limits import MB, UPLOAD_LIMIT

GZIP_MAGIC = b"\x1f\x8b"
# Unzipped, an upload may hold as much text as a plain one: repeated frame
# lines compress 200-fold, and 15 MB of BVH text takes 1.3 s and 260 MB to
# parse, while a 0.5 MB gzip of 100 MB took 24 s and 1.25 GB.
MAX_TEXT_BYTES = UPLOAD_LIMIT
SUFFIXES = (".bvh", ".bvh.gz")


def read_reference(data: bytes, filename: str, fps: float) -> Motion:
    """The motion in an uploaded ``.bvh`` / ``.bvh.gz`` file, in metres, resampled to ``fps``.

    Resampling to the database's rate lets the page play the reference in
    step with the designed motion. Errors name the file and line.

    >>> read_reference(Path("02_01.bvh.gz").read_bytes(), "02_01.bvh.gz", 30).fps  # doctest: +SKIP
    30.0
    """
    return resample(read_upload(data, filename), fps)


def read_upload(data: bytes, filename: str) -> Motion:
    """The motion in an uploaded ``.bvh`` / ``.bvh.gz`` file, in metres, at its own rate (a target
    skeleton's file: its skeleton and first frame are what counts).

    >>> read_upload(Path("character.bvh").read_bytes(), "character.bvh").skeleton.names[0]  # doctest: +SKIP
    'mixamorig:Hips'
    """
    name = base_name(filename)
    if not name.lower().endswith(SUFFIXES):
        raise MotionFileError(name, None, "expected a BVH file (.bvh or .bvh.gz)")
    motion = parse_bvh(decode_text(_unzipped(data, name), name), name)
    return scaled(motion, bvh_unit_scale(motion.skeleton))


def base_name(filename: str) -> str:
    """The last part of a client's file name (``C:\\x\\walk.bvh`` -> ``walk.bvh``): never a path to open."""
    return PurePath(filename.replace("\\", "/")).name or "upload.bvh"


def _unzipped(data: bytes, name: str) -> bytes:
    """``data`` gunzipped if it is gzip, stopping past :data:`MAX_TEXT_BYTES` (the reader's own limit is far larger)."""
    if data[:2] != GZIP_MAGIC:
        return data
    try:
        with gzip.GzipFile(fileobj=io.BytesIO(data)) as unzipped:
            data = unzipped.read(MAX_TEXT_BYTES + 1)
    except (gzip.BadGzipFile, EOFError, zlib.error) as error:
        raise MotionFileError(name, None, f"corrupt gzip data ({error or 'truncated'})") from None
    if len(data) > MAX_TEXT_BYTES:
        raise MotionFileError(name, None, f"unzips to more than the {MAX_TEXT_BYTES // MB} MB upload limit")
    return data
