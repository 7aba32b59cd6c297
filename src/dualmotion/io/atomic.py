"""Write a file atomically: readers see the old file or the whole new one, never a part.

>>> write_atomically("out.glb", data)  # doctest: +SKIP
"""

from __future__ import annotations

import os
import tempfile
from pathlib import Path

from dualmotion.errors import MotionFileError


def write_atomically(path: str | Path, data: bytes) -> None:
    """Write ``data`` to a temporary file beside ``path``, sync it, then rename it over ``path``."""
    path = Path(path)
    try:
        handle, temporary = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    except OSError as error:
        raise MotionFileError(path, None, f"cannot write here: {error.strerror}") from None
    try:
        with os.fdopen(handle, "wb") as out:
            out.write(data)
            out.flush()
            os.fsync(out.fileno())
        os.replace(temporary, path)
    except OSError as error:
        os.unlink(temporary)
        raise MotionFileError(path, None, f"cannot write: {error.strerror}") from None
    except BaseException:
        os.unlink(temporary)
        raise
