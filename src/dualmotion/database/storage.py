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
import os
import struct
from pathlib import Path

import numpy as np

from dualmotion.errors import DatabaseError

MAGIC = b"DMDB\r\n\x1a\n"
FORMAT_VERSION = 1
PREAMBLE = struct.Struct("<8sIQ")
ALIGN = 64
# A header beyond this is not one of ours (ours are well under a megabyte per thousand clips).
MAX_HEADER_BYTES = 1 << 28


def write_dmdb(path: str | Path, header: dict, arrays: dict[str, np.ndarray]) -> None:
    """Write ``header`` (JSON-able) and ``arrays`` to ``path`` atomically.

    >>> write_dmdb(tmp_path / "x.dmdb", {"fps": 30}, {"com": np.zeros((5, 3), np.float32)})  # doctest: +SKIP
    """
    path = Path(path)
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
                out.write(np.ascontiguousarray(array).tobytes())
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
        expected = start + int(header["data_bytes"])
        layout = header["arrays"]
    except (ValueError, KeyError, TypeError) as error:
        raise DatabaseError(f"{path}: damaged header ({error})") from None
    if size < expected:
        raise DatabaseError(f"{path}: truncated ({size} bytes of {expected})")
    if size == start:  # nothing to map: every array is empty
        return header, {name: np.empty(spec["shape"], spec["dtype"]) for name, spec in layout.items()}
    data = np.memmap(path, dtype=np.uint8, mode="r")
    arrays = {}
    for name, spec in layout.items():
        dtype, shape = np.dtype(spec["dtype"]), tuple(spec["shape"])
        first = start + spec["offset"]
        count = int(np.prod(shape)) * dtype.itemsize
        arrays[name] = data[first:first + count].view(dtype).reshape(shape)
    return header, arrays


def _aligned(n: int) -> int:
    return -(-n // ALIGN) * ALIGN
