"""Graft a limb: one motion's local rotations on a chain of joints, frame by frame.

The paper's composition (section 4.4): assign the rotations of the chosen
local window's limb chain to the body motion. Local rotations are copied,
so the limb moves relative to its parent exactly as in its own clip, while
the bone lengths stay the body's.
"""

from __future__ import annotations

from collections.abc import Sequence

from dualmotion.compose.matching import require_matching
from dualmotion.motion.motion import Motion


def graft(body: Motion, donor: Motion, chain: Sequence[int]) -> Motion:
    """``body`` with ``donor``'s local rotations on the joints in ``chain``.

    Both motions must share a skeleton topology, a frame count and a rate.

    >>> boxing_walk = graft(walk, boxing, profile.chain("left_hand"))  # doctest: +SKIP
    """
    require_matching(body, donor, f"graft {donor.name or 'a motion'!r} onto {body.name or 'a motion'!r}")
    chain = list(chain)
    rotations = body.rotations.copy()
    rotations[:, chain] = donor.rotations[:, chain]
    return Motion(body.skeleton, body.fps, body.translations.copy(), rotations, body.name)
