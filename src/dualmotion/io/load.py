"""Read any supported motion file by its name: BVH or CMU AMC, plain or gzipped."""

from __future__ import annotations

from pathlib import Path

from dualmotion.errors import MotionFileError
from dualmotion.io.amc_reader import read_amc
from dualmotion.io.asf_reader import AsfSkeleton, read_asf
from dualmotion.io.bvh_reader import read_bvh
from dualmotion.motion.motion import Motion

MOTION_SUFFIXES = (".bvh", ".bvh.gz", ".amc", ".amc.gz")


def read_motion(path: str | Path, asf: str | Path | AsfSkeleton | None = None,
                fps: float | None = None) -> Motion:
    """The motion in ``path`` (``.bvh``, ``.bvh.gz``, ``.amc``, ``.amc.gz``), in metres.

    An AMC's skeleton is ``asf`` (a path or a read :class:`AsfSkeleton`),
    by default ``<subject>.asf`` beside it, the subject being the part of the
    name before the first ``_`` (``02_01.amc.gz`` -> ``02.asf``). ``fps`` is
    an AMC's rate (default 120, CMU's); a BVH carries its own skeleton and
    rate, so giving ``asf`` or ``fps`` for one is an error.

    >>> read_motion("/work/shared/mocap/cmu-asfamc/02_01.amc.gz").fps  # doctest: +SKIP
    120.0
    """
    path = Path(path)
    if motion_format(path) == "bvh":
        if asf is not None or fps is not None:
            raise MotionFileError(path, None, "a BVH file carries its own skeleton and frame rate: "
                                              "--asf and --fps are for AMC files")
        return read_bvh(path)
    if not isinstance(asf, AsfSkeleton):
        asf = read_asf(asf if asf is not None else subject_asf(path))
    return read_amc(path, asf, 120.0 if fps is None else fps)


def motion_format(path: str | Path) -> str:
    """``"bvh"`` or ``"amc"``, told by the file's name (MotionFileError for any other).

    >>> motion_format("02_01.amc.gz")
    'amc'
    """
    name = Path(path).name.lower()
    if name.endswith((".bvh", ".bvh.gz")):
        return "bvh"
    if name.endswith((".amc", ".amc.gz")):
        return "amc"
    raise MotionFileError(path, None, f"unknown motion file type: expected a name ending in {', '.join(MOTION_SUFFIXES)}")


def subject_asf(amc: str | Path) -> Path:
    """The ASF skeleton that goes with a CMU AMC file: ``<subject>.asf`` beside it.

    >>> subject_asf("/work/shared/mocap/cmu-asfamc/02_01.amc.gz").name  # doctest: +SKIP
    '02.asf'
    """
    amc = Path(amc)
    if not amc.is_file():
        raise MotionFileError(amc, None, "no such file")
    subject = amc.name.split("_", 1)[0].split(".", 1)[0]
    asf = amc.with_name(f"{subject}.asf")
    if not asf.is_file():
        raise MotionFileError(amc, None, f"no skeleton for this AMC: expected {asf} (or give the ASF file)")
    return asf
