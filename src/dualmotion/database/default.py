"""The database shipped inside DualMotion, and the record of how it was built.

``data/default.dmdb`` is built from every CMU ASF/AMC clip in
``../shared/mocap/cmu-asfamc`` (paths relative to the repository) of at
least one second: windows of 100 frames at 30 fps (3.3 s) every 10
frames, and one window, the whole clip, for each of the 91 clips of 1 to
3.3 s (walks, runs, jumps and veers of subjects 02, 09, 16 and 127 among
them). Clips under a second would be left out; none is.
``data/default.json`` records the exact command, its parameters, what
came out and the file's SHA-256; a test checks the shipped file against
it. After changing how databases are built, rebuild both from
the repository root with::

    python -m dualmotion.database.default

The CMU data asks to be acknowledged with :data:`CMU_ACKNOWLEDGEMENT`.
"""

from __future__ import annotations

import hashlib
import json
import os
import shlex
from pathlib import Path

from dualmotion.database.build import build_database
from dualmotion.database.database import DEFAULT_PATH
from dualmotion.database.sources import motion_files

RECORD_PATH = DEFAULT_PATH.with_suffix(".json")
REPOSITORY = DEFAULT_PATH.parents[4]
SOURCES = ["../shared/mocap/cmu-asfamc"]
DESCRIPTIONS = "../shared/mocap/cmu-clip-descriptions.tsv"
FPS, WINDOW, STRIDE, SHORTEST = 30.0, 100, 10, 30
CMU_ACKNOWLEDGEMENT = ("The data used in this project was obtained from mocap.cs.cmu.edu. "
                       "The database was created with funding from NSF EIA-0196217.")


def sha256(path: str | Path) -> str:
    """Hex SHA-256 of a file's bytes."""
    digest = hashlib.sha256()
    with open(path, "rb") as stream:
        for block in iter(lambda: stream.read(1 << 20), b""):
            digest.update(block)
    return digest.hexdigest()


def read_record() -> dict:
    """The build record of the shipped database (``data/default.json``)."""
    return json.loads(RECORD_PATH.read_text(encoding="utf-8"))


def rebuild() -> dict:
    """Build the default database from the shared data and write its record."""
    output = DEFAULT_PATH.relative_to(REPOSITORY)
    command = ["dualmotion", "db", "build", *SOURCES, "-o", str(output), "--fps", f"{FPS:g}",
               "--window", str(WINDOW), "--stride", str(STRIDE), "--shortest", str(SHORTEST),
               "--descriptions", DESCRIPTIONS]
    # Sources are stored as given, so build from the repository root for a reproducible file.
    os.chdir(REPOSITORY)
    # strict: a shared file that cannot be read must fail the rebuild, not vanish from the shipped database.
    report = build_database(SOURCES, output, FPS, WINDOW, STRIDE, DESCRIPTIONS, progress=True, strict=True,
                            shortest=SHORTEST)
    db = report.database
    record = {
        "command": shlex.join(command),
        "working_directory": "the repository root",
        "sources": SOURCES, "descriptions": DESCRIPTIONS, "fps": FPS, "window": WINDOW, "stride": STRIDE,
        "shortest": SHORTEST, "source_clips": len(motion_files(SOURCES)), "clips": len(db.clips),
        "left_out_shorter_than_shortest": report.skipped, "one_window_shorter_than_a_window": report.short,
        "frames": int(db.com.shape[0]), "windows": db.n_windows,
        "bytes": output.stat().st_size, "sha256": sha256(output),
        "acknowledgement": CMU_ACKNOWLEDGEMENT,
    }
    RECORD_PATH.write_text(json.dumps(record, indent=2) + "\n", encoding="utf-8")
    return record


if __name__ == "__main__":
    result = rebuild()
    print(f"{RECORD_PATH}: {result['clips']} clips, {result['windows']} windows, {result['bytes'] / 1e6:.1f} MB")
