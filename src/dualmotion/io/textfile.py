"""Read a motion file's text, plain or gzip-compressed.

Mocap archives ship files gzipped under any name, so compression is told by
the gzip magic bytes, never by the suffix. Every way a file can fail to be
text (missing, empty, corrupt gzip, not UTF-8, absurdly large) becomes a
:class:`~dualmotion.errors.MotionFileError` naming the file.
"""

from __future__ import annotations

import gzip
import io
import os
import zlib
from collections.abc import Iterator
from pathlib import Path

from dualmotion.errors import MotionFileError

GZIP_MAGIC = b"\x1f\x8b"
# Refuse anything bigger before it fills memory: a gzip bomb or a wrong file.
# 50 million values (MAX_VALUES) at ~10 characters each fit well inside this.
MAX_TEXT_BYTES = 1 << 30
# Frames x channels a file may declare; 50 M float64 values are 400 MB.
MAX_VALUES = 50_000_000
# line_chunks splits this much text at a time (plus the rest of a line): 64 kB.
LINES_CHUNK = 1 << 16
# The readers convert and pose this many values at a time; as a list of
# strings their text takes ~60 bytes a value, 4 MB.
CHUNK_VALUES = 1 << 16


def read_text(path: str | Path) -> str:
    """The text of the file at ``path`` with line endings normalised to ``\\n``.

    >>> read_text("/work/shared/mocap/cmu-bvh/02_01.bvh.gz")[:9]  # doctest: +SKIP
    'HIERARCHY'
    """
    path = Path(path)
    try:
        with open(path, "rb") as raw:
            # Sized first: read(n) would allocate n bytes up front.
            if os.fstat(raw.fileno()).st_size > MAX_TEXT_BYTES:
                raise MotionFileError(path, None, f"larger than the {MAX_TEXT_BYTES >> 20} MiB limit for a motion file")
            data = raw.read()
    except FileNotFoundError:
        raise MotionFileError(path, None, "no such file") from None
    except IsADirectoryError:
        raise MotionFileError(path, None, "is a directory, not a motion file") from None
    except PermissionError:
        raise MotionFileError(path, None, "permission denied") from None
    return decode_text(data, path)


def decode_text(data: bytes, name: str | Path) -> str:
    """The text of a motion file's bytes (read from disk or uploaded), gunzipped if they are gzip.

    ``name`` only names the file in errors.

    >>> decode_text(b"HIERARCHY\\r\\nROOT Hips\\r\\n", "upload.bvh")
    'HIERARCHY\\nROOT Hips\\n'
    """
    if data[:2] == GZIP_MAGIC:
        try:
            data = _gunzip(data, name)
        except (gzip.BadGzipFile, EOFError, zlib.error) as error:
            raise MotionFileError(name, None, f"corrupt gzip data ({error or 'truncated'})") from None
    if len(data) > MAX_TEXT_BYTES:
        raise MotionFileError(name, None, f"larger than the {MAX_TEXT_BYTES >> 20} MiB limit for a motion file")
    if not data.strip():
        raise MotionFileError(name, None, "file is empty")
    try:
        text = data.decode("utf-8-sig")
    except UnicodeDecodeError as error:
        line = data.count(b"\n", 0, error.start) + 1
        raise MotionFileError(name, line, f"not UTF-8 text (byte 0x{data[error.start]:02x})") from None
    return text.replace("\r\n", "\n").replace("\r", "\n") if "\r" in text else text


def _gunzip(data: bytes, name: str | Path) -> bytes:
    """Decompress in chunks, stopping at the size limit: a gzip bomb never fills memory."""
    chunks, size = [], 0
    with gzip.GzipFile(fileobj=io.BytesIO(data)) as unzipped:
        while chunk := unzipped.read(1 << 20):
            size += len(chunk)
            if size > MAX_TEXT_BYTES:
                raise MotionFileError(name, None, f"unzips to more than the {MAX_TEXT_BYTES >> 20} MiB limit for a motion file")
            chunks.append(chunk)
    return b"".join(chunks)


def line_chunks(text: str, start: int = 0) -> Iterator[str]:
    """``text[start:]`` in pieces of whole lines, about :data:`LINES_CHUNK` characters each.

    The newline between two pieces is left out, so splitting each piece on
    ``"\\n"`` gives the lines of ``text[start:]``, and ``piece.split()`` its
    tokens: a reader walks a large file without holding a list of all its
    lines or tokens (which would take several times the text's memory).
    """
    while (stop := text.find("\n", start + LINES_CHUNK)) >= 0:
        yield text[start:stop]
        start = stop + 1
    yield text[start:]


def numbered_lines(text: str, start: int = 0, number: int = 1) -> Iterator[tuple[int, int, str]]:
    """``(line number, end, line)`` for each line of ``text[start:]``, ``number`` being the first's.

    The lines are ``text[start:].split("\\n")``'s, a :func:`line_chunks` piece
    at a time; ``end`` is the offset just past the line's newline, where a
    second walk can start.

    >>> list(numbered_lines("MOTION\\nFrames: 1\\n"))
    [(1, 7, 'MOTION'), (2, 17, 'Frames: 1'), (3, 18, '')]
    """
    if start > len(text):
        return
    for piece in line_chunks(text, start):
        for line in piece.split("\n"):
            start += len(line) + 1
            yield number, start, line
            number += 1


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
