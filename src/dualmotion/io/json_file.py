"""Read a small JSON file a user gives (a stroke, a design), every failure an error naming the file.

>>> read_json("design.json", "design", CompositionError)["segments"][0]["clip"]  # doctest: +SKIP
'16_15'
"""

from __future__ import annotations

import json
from pathlib import Path


def read_json(path: str | Path, what: str, error: type[Exception]):
    """The JSON value in ``path``, or ``error`` naming the file (and the line) and what is wrong: it
    cannot be read, is not text, or is not JSON. ``what`` names the file's kind in the message."""
    try:
        text = Path(path).read_text(encoding="utf-8")
    except OSError as failure:
        raise error(f"{path}: cannot read the {what} file ({failure.strerror or failure})") from None
    except UnicodeDecodeError:
        raise error(f"{path}: not a text file") from None
    try:
        return json.loads(text)
    except json.JSONDecodeError as failure:
        raise error(f"{path}:{failure.lineno}: not valid JSON ({failure.msg}, column {failure.colno})") from None
