"""Read motion capture (BVH, CMU ASF/AMC, plain or gzipped); write BVH and binary glTF.

>>> from dualmotion.io import read_motion
>>> walk = read_motion("/work/shared/mocap/cmu-asfamc/02_01.amc.gz")  # doctest: +SKIP
>>> walk_bvh = read_motion("/work/shared/mocap/cmu-bvh/02_01.bvh.gz") # doctest: +SKIP
>>> write_bvh(walk, "02_01.bvh")                                      # doctest: +SKIP
>>> write_gltf(walk, "02_01.glb")  # skin, mannequin mesh, animation   # doctest: +SKIP
"""

from dualmotion.io.amc_reader import read_amc
from dualmotion.io.asf_reader import AsfSkeleton, read_asf
from dualmotion.io.bvh_reader import parse_bvh, read_bvh
from dualmotion.io.bvh_writer import bvh_text, write_bvh
from dualmotion.io.gltf_writer import gltf_bytes, write_gltf
from dualmotion.io.load import MOTION_SUFFIXES, read_motion, subject_asf
from dualmotion.io.textfile import decode_text, read_text
from dualmotion.io.units import bvh_unit_scale

__all__ = [
    "MOTION_SUFFIXES", "AsfSkeleton", "bvh_text", "bvh_unit_scale", "decode_text", "parse_bvh", "read_amc",
    "gltf_bytes", "read_asf", "read_bvh", "read_motion", "read_text", "subject_asf", "write_bvh", "write_gltf",
]
