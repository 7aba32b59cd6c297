"""The ``.dmdb`` file: one JSON header and raw arrays, read with ``numpy.memmap``.

Layout (little-endian)::

    bytes 0-7    magic b"DMDB\\r\\n\\x1a\\n" (the \\r\\n and \\x1a catch text-mode mangling)
    bytes 8-11   uint32 format version (FORMAT_VERSION)
    bytes 12-19  uint64 length of the JSON header in bytes
    then         the header, UTF-8 JSON; "arrays" maps each array's name to
                 {"dtype", "shape", "offset"}, offsets counted from the data start
    data start   the header's end rounded up to ALIGN bytes; each array starts
                 on an ALIGN boundary, C order

Files are written to a temporary name beside the target and renamed over it,
so a reader never sees half a database.
"""

from __future__ import annotations

import json
import math
import os
import struct
from pathlib import Path

import numpy as np

from dualmotion.errors import DatabaseError

MAGIC = b"DMDB\r\n\x1a\n"
FORMAT_VERSION = 1
PREAMBLE = struct.Struct("<8sIQ")
ALIGN = 64
# Little-endian numbers: what databases hold (no objects, strings or other byte orders).
NUMERIC = ("<f4", "<f8", "<i2", "<i4", "<i8", "|u1", "|i1")
# A header beyond this is not one of ours (ours are well under a megabyte per thousand clips).
MAX_HEADER_BYTES = 1 << 28


def write_dmdb(path: str | Path, header: dict, arrays: dict[str, np.ndarray]) -> None:
    """Write ``header`` (JSON-able) and ``arrays`` to ``path`` atomically.

    >>> write_dmdb(tmp_path / "x.dmdb", {"fps": 30}, {"com": np.zeros((5, 3), np.float32)})  # doctest: +SKIP
    """
    path = Path(path)
    arrays = {name: np.ascontiguousarray(a, a.dtype.newbyteorder("<")) for name, a in arrays.items()}
    layout, offset = {}, 0
    for name, array in arrays.items():
        layout[name] = {"dtype": array.dtype.str, "shape": list(array.shape), "offset": offset}
        offset = _aligned(offset + array.nbytes)
    text = json.dumps({**header, "arrays": layout, "data_bytes": offset}, separators=(",", ":")).encode()
    start = _aligned(PREAMBLE.size + len(text))
    temporary = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    try:
        with open(temporary, "wb") as out:
            out.write(PREAMBLE.pack(MAGIC, FORMAT_VERSION, len(text)) + text)
            for name, array in arrays.items():
                out.seek(start + layout[name]["offset"])
                out.write(array.tobytes())
            out.truncate(start + offset)
            out.flush()
            os.fsync(out.fileno())
        os.replace(temporary, path)
    except OSError as error:
        raise DatabaseError(f"cannot write the database {path}: {error.strerror or error}") from None
    finally:
        temporary.unlink(missing_ok=True)


def read_dmdb(path: str | Path) -> tuple[dict, dict[str, np.ndarray]]:
    """The header and read-only memory-mapped arrays of the database at ``path``.

    Raises :class:`DatabaseError` for a missing file, a wrong magic or version,
    a damaged header or a truncated file.
    """
    path = Path(path)
    try:
        size = path.stat().st_size
        with open(path, "rb") as stream:
            preamble = stream.read(PREAMBLE.size)
            if len(preamble) < PREAMBLE.size or preamble[:8] != MAGIC:
                raise DatabaseError(f"{path}: not a DualMotion database (wrong magic bytes)")
            _, version, header_bytes = PREAMBLE.unpack(preamble)
            if version != FORMAT_VERSION:
                raise DatabaseError(f"{path}: database format version {version}, but this DualMotion "
                                    f"reads version {FORMAT_VERSION}; rebuild it with 'dualmotion db build'")
            if header_bytes > min(size - PREAMBLE.size, MAX_HEADER_BYTES):
                raise DatabaseError(f"{path}: truncated ({size} bytes, the header alone needs "
                                    f"{PREAMBLE.size + header_bytes})")
            text = stream.read(header_bytes)
    except FileNotFoundError:
        raise DatabaseError(f"{path}: no such database file") from None
    except IsADirectoryError:
        raise DatabaseError(f"{path}: is a directory, not a database file") from None
    except OSError as error:
        raise DatabaseError(f"{path}: cannot read ({error.strerror or error})") from None
    try:
        header = json.loads(text)
        start = _aligned(PREAMBLE.size + header_bytes)
        data_bytes, layout = _layout(header)
    except (ValueError, UnicodeDecodeError) as error:
        raise DatabaseError(f"{path}: damaged header ({error})") from None
    if size < start + data_bytes:
        raise DatabaseError(f"{path}: truncated ({size} bytes of {start + data_bytes})")
    if size == start:  # nothing to map: every array is empty
        return header, {name: np.empty(shape, dtype) for name, (dtype, shape, _) in layout.items()}
    data = np.memmap(path, dtype=np.uint8, mode="r")
    arrays = {}
    for name, (dtype, shape, offset) in layout.items():
        first = start + offset
        arrays[name] = data[first:first + math.prod(shape) * dtype.itemsize].view(dtype).reshape(shape)
    return header, arrays


def _layout(header) -> tuple[int, dict[str, tuple[np.dtype, tuple[int, ...], int]]]:
    """``data_bytes`` and name -> (dtype, shape, offset) of every array, checked to fit (else ValueError)."""
    if not isinstance(header, dict) or not isinstance(header.get("arrays"), dict):
        raise ValueError("no array layout")
    data_bytes = header.get("data_bytes")
    if not _count(data_bytes):
        raise ValueError(f"data_bytes is {data_bytes!r}")
    layout = {}
    for name, spec in header["arrays"].items():
        if not (isinstance(spec, dict) and spec.get("dtype") in NUMERIC and isinstance(spec.get("shape"), list)
                and all(_count(n) for n in spec["shape"]) and _count(spec.get("offset"))
                and spec["offset"] % ALIGN == 0):
            raise ValueError(f"array {name!r} has a bad layout {spec!r}")
        dtype, shape = np.dtype(spec["dtype"]), tuple(spec["shape"])
        if spec["offset"] + math.prod(shape) * dtype.itemsize > data_bytes:
            raise ValueError(f"array {name!r} runs past the data")
        layout[name] = dtype, shape, spec["offset"]
    return data_bytes, layout


def _count(value) -> bool:
    """True for a JSON whole number of at least 0."""
    return isinstance(value, int) and not isinstance(value, bool) and value >= 0


def _aligned(n: int) -> int:
    return -(-n // ALIGN) * ALIGN
