"""What a database is built from: motion files found in files and folders, and
the CMU clip descriptions.

Folders are searched recursively for BVH and AMC files (plain or ``.gz``);
ASF skeletons are not clips and are found beside their AMC files by
:func:`dualmotion.io.read_motion`. A clip's id is its file name without
suffixes (``02_01.amc.gz`` -> ``02_01``); when two sources share one, the
later ones get ``-2``, ``-3``, ... so that window ids stay unique.

Descriptions come from a TSV of ``clip<TAB>description<TAB>framerate`` lines
under a header line, like ``cmu-clip-descriptions.tsv``. Without one given,
the build looks for a file of that name in each source folder and in its
parent (where the shared data keeps it), and builds without descriptions if
there is none.
"""

from __future__ import annotations

from pathlib import Path

from dualmotion.errors import DatabaseError
from dualmotion.io import MOTION_SUFFIXES
from dualmotion.io.textfile import clip_name

DESCRIPTIONS_NAME = "cmu-clip-descriptions.tsv"


def motion_files(sources: list[str | Path]) -> list[Path]:
    """Every motion file named by ``sources`` (files, or folders searched recursively), in order.

    >>> motion_files(["../shared/mocap/cmu-asfamc"])[:2]  # doctest: +SKIP
    [PosixPath('../shared/mocap/cmu-asfamc/01_01.amc.gz'), PosixPath('../shared/mocap/cmu-asfamc/01_02.amc.gz')]
    """
    found: list[Path] = []
    for source in map(Path, sources):
        if source.is_dir():
            inside = sorted(p for p in source.rglob("*") if p.is_file() and _is_motion(p))
            if not inside:
                raise DatabaseError(f"{source}: no motion files ({', '.join(MOTION_SUFFIXES)}) in this folder")
            found += inside
        elif source.is_file():
            if not _is_motion(source):
                raise DatabaseError(f"{source}: not a motion file (expected a name ending in "
                                    f"{', '.join(MOTION_SUFFIXES)})")
            found.append(source)
        else:
            raise DatabaseError(f"{source}: no such file or folder")
    if not found:
        raise DatabaseError("no sources given: name motion files or folders to build from")
    return list(dict.fromkeys(found))


def clip_ids(files: list[Path]) -> list[str]:
    """A unique id per file: its name without suffixes, ``-2``, ``-3``, ... on repeats."""
    ids, seen = [], {}
    for path in files:
        name = clip_name(path)
        seen[name] = seen.get(name, 0) + 1
        ids.append(name if seen[name] == 1 else f"{name}-{seen[name]}")
    return ids


def find_descriptions(sources: list[str | Path]) -> Path | None:
    """The clip descriptions file in or above the first source folder that has one."""
    for source in map(Path, sources):
        folder = source if source.is_dir() else source.parent
        for candidate in (folder / DESCRIPTIONS_NAME, folder.parent / DESCRIPTIONS_NAME):
            if candidate.is_file():
                return candidate
    return None


def read_descriptions(path: str | Path) -> dict[str, str]:
    """Clip id -> description from a TSV of ``clip<TAB>description<TAB>framerate``.

    >>> read_descriptions("../shared/mocap/cmu-clip-descriptions.tsv")["02_01"]  # doctest: +SKIP
    'walk'
    """
    try:
        lines = Path(path).read_text(encoding="utf-8").splitlines()
    except (OSError, UnicodeDecodeError) as error:
        raise DatabaseError(f"{path}: cannot read clip descriptions ({error})") from None
    descriptions = {}
    for number, line in enumerate(lines[1:], 2):
        if not line.strip():
            continue
        fields = line.split("\t")
        if len(fields) < 2 or not fields[0].strip():
            raise DatabaseError(f"{path}:{number}: expected 'clip<TAB>description<TAB>framerate', got {line!r}")
        descriptions[fields[0].strip()] = fields[1].strip()
    return descriptions


def _is_motion(path: Path) -> bool:
    return path.name.lower().endswith(MOTION_SUFFIXES)
