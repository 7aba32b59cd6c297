"""Read motion capture (BVH, CMU ASF/AMC, plain or gzipped) and write BVH.

>>> from dualmotion.io import read_bvh
>>> motion = read_bvh("/work/shared/mocap/cmu-bvh/02_01.bvh.gz")  # doctest: +SKIP
"""

from dualmotion.io.bvh_reader import parse_bvh, read_bvh
from dualmotion.io.units import bvh_unit_scale

__all__ = ["bvh_unit_scale", "parse_bvh", "read_bvh"]
