"""Length units of BVH files, which do not say what unit they use.

Every unit a BVH in the wild uses is one of :data:`UNITS`. The body tells
them apart: :func:`bvh_unit_scale` measures the skeleton's span (the longest
path between two ends of the tree, summing bone lengths: fingertip to
fingertip or head to toe) and picks the unit that makes it a human's.
"""

from __future__ import annotations

import numpy as np

from dualmotion.motion.motion import Motion
from dualmotion.motion.skeleton import Skeleton

# Metres per file unit. CMU's ASF unit is 1/0.45 inch; the community BVH
# conversions of CMU kept it.
UNITS = {
    "m": 1.0,
    "cm": 0.01,
    "mm": 0.001,
    "inch": 0.0254,
    "cmu": 0.0254 / 0.45,
}
# A human's span in metres: body height is 1.4-2.0 m, and the longest path
# along the bones (fingertip to fingertip, or to a toe) is 1.1-1.4 times it.
# Narrower than the 2.2x between neighbouring units, so never ambiguous.
SPAN_RANGE = (1.3, 2.8)


def skeleton_span(skeleton: Skeleton) -> float:
    """Longest path between two ends of the rest skeleton, in its own units.

    A joint with position channels directly under the root is placed by the
    animation (Bandai Namco's Hips under a static ``joint_Root``), so its
    OFFSET is a placement, not a bone, and does not count.
    """
    n = len(skeleton)
    bone = np.linalg.norm(skeleton.offsets, axis=1)
    bone[0] = 0.0
    placed = (skeleton.parents == 0) & np.array([skeleton.has_positions(j) for j in range(n)])
    bone[placed] = 0.0
    reach = np.zeros(n)  # longest way down from each joint to an end
    for j, end in skeleton.end_sites.items():
        reach[j] = np.linalg.norm(end)
    span = 0.0
    for j in range(n - 1, -1, -1):
        span = max(span, reach[j])
        p = skeleton.parents[j]
        if p >= 0:
            down = reach[j] + bone[j]
            span = max(span, reach[p] + down)  # two branches meeting at p
            reach[p] = max(reach[p], down)
    return float(span)


def bvh_unit_scale(skeleton: Skeleton) -> float:
    """Metres per file unit for a BVH skeleton, one of :data:`UNITS`.

    Picks the unit that puts the skeleton's span (:func:`skeleton_span`)
    inside :data:`SPAN_RANGE` (or nearest to it, on a log scale). Spans of
    the shared data: CMU BVH 39 units (cmu, 2.2 m), Bandai Namco 197 (cm),
    the CC_Base game rig 257 (cm).

    >>> raw = parse_bvh(read_text("dataset-1_walk_normal_001.bvh.gz"))  # doctest: +SKIP
    >>> bvh_unit_scale(raw.skeleton)                                   # doctest: +SKIP
    0.01
    """
    span = skeleton_span(skeleton)
    if span <= 0:
        return 1.0
    low, high = SPAN_RANGE

    def miss(scale: float) -> float:
        metres = span * scale
        return max(np.log(low / metres), np.log(metres / high), 0.0)

    return min(UNITS.values(), key=miss)


def scaled(motion: Motion, factor: float) -> Motion:
    """``motion`` with every length multiplied by ``factor`` (e.g. 0.01 for centimetres)."""
    s = motion.skeleton
    skeleton = Skeleton(s.names, s.parents, s.offsets * factor, s.channels,
                        {j: e * factor for j, e in s.end_sites.items()})
    return Motion(skeleton, motion.fps, motion.translations * factor, motion.rotations, motion.name)
