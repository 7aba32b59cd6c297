"""Write a motion in the format its file name asks for: ``.bvh`` or ``.glb``.

The CLI checks the name before any work (``output_writer``), so a typo in
``-o`` fails at once, not after a long composition.

>>> write = output_writer("out.glb")  # MotionFileError for "out.fbx"  # doctest: +SKIP
>>> write(motion, "out.glb")                                          # doctest: +SKIP
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

from dualmotion.errors import MotionFileError
from dualmotion.io.bvh_writer import write_bvh
from dualmotion.io.gltf_writer import write_gltf
from dualmotion.motion.motion import Motion

OUTPUT_SUFFIXES = {".bvh": write_bvh, ".glb": write_gltf}


def output_writer(path: str | Path) -> Callable[[Motion, str | Path], None]:
    """The writer for ``path``'s suffix (any case); MotionFileError naming the suffixes for any other."""
    writer = OUTPUT_SUFFIXES.get(Path(path).suffix.lower())
    if writer is None:
        raise MotionFileError(path, None, "unknown output type: expected a name ending in "
                              f"{' or '.join(OUTPUT_SUFFIXES)} (BVH, or binary glTF with a mannequin)")
    return writer
