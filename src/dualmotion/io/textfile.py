"""Read a motion file's text, plain or gzip-compressed.

Mocap archives ship files gzipped under any name, so compression is told by
the gzip magic bytes, never by the suffix. Every way a file can fail to be
text (missing, empty, corrupt gzip, not UTF-8, absurdly large) becomes a
:class:`~dualmotion.errors.MotionFileError` naming the file.
"""

from __future__ import annotations

import gzip
import zlib
from pathlib import Path

from dualmotion.errors import MotionFileError

GZIP_MAGIC = b"\x1f\x8b"
# Refuse anything bigger before it fills memory: a gzip bomb or a wrong file.
# 50 million values (MAX_VALUES) at ~10 characters each fit well inside this.
MAX_TEXT_BYTES = 1 << 30
# Frames x channels a file may declare; 50 M float64 values are 400 MB.
MAX_VALUES = 50_000_000


def read_text(path: str | Path) -> str:
    """The text of ``path`` with line endings normalised to ``\\n``.

    >>> read_text("/work/shared/mocap/cmu-bvh/02_01.bvh.gz")[:9]  # doctest: +SKIP
    'HIERARCHY'
    """
    path = Path(path)
    try:
        with open(path, "rb") as raw:
            magic = raw.read(2)
            raw.seek(0)
            if magic == GZIP_MAGIC:
                with gzip.GzipFile(fileobj=raw) as unzipped:
                    data = _read_at_most(unzipped, MAX_TEXT_BYTES + 1)
            else:
                data = _read_at_most(raw, MAX_TEXT_BYTES + 1)
    except FileNotFoundError:
        raise MotionFileError(path, None, "no such file") from None
    except IsADirectoryError:
        raise MotionFileError(path, None, "is a directory, not a motion file") from None
    except PermissionError:
        raise MotionFileError(path, None, "permission denied") from None
    except (gzip.BadGzipFile, EOFError, zlib.error) as error:
        raise MotionFileError(path, None, f"corrupt gzip data ({error or 'truncated'})") from None
    if len(data) > MAX_TEXT_BYTES:
        raise MotionFileError(path, None, f"larger than the {MAX_TEXT_BYTES >> 20} MiB limit for a motion file")
    if not data.strip():
        raise MotionFileError(path, None, "file is empty")
    try:
        text = data.decode("utf-8-sig")
    except UnicodeDecodeError as error:
        line = data.count(b"\n", 0, error.start) + 1
        raise MotionFileError(path, line, f"not UTF-8 text (byte 0x{data[error.start]:02x})") from None
    return text.replace("\r\n", "\n").replace("\r", "\n") if "\r" in text else text


def _read_at_most(stream, limit: int) -> bytes:
    """Up to ``limit`` bytes of ``stream``, in chunks: ``read(limit)`` would reserve all of them up front."""
    chunks, size = [], 0
    while size < limit and (chunk := stream.read(min(1 << 20, limit - size))):
        chunks.append(chunk)
        size += len(chunk)
    return b"".join(chunks)


def check_value_budget(path: str | Path, line: int, frames: int, per_frame: int) -> None:
    """Refuse a declared ``frames × per_frame`` above :data:`MAX_VALUES` before parsing frames."""
    if frames * per_frame > MAX_VALUES:
        raise MotionFileError(
            path, line,
            f"{frames} frames x {per_frame} values exceeds the limit of {MAX_VALUES:,} values per file",
        )


def clip_name(path: str | Path) -> str:
    """A clip's name from its file name: ``02_01.amc.gz`` -> ``'02_01'``."""
    name = Path(path).name
    if name.lower().endswith(".gz"):
        name = name[:-3]
    return name.rsplit(".", 1)[0] if "." in name else name
