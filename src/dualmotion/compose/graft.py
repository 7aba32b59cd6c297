"""Graft a limb: one motion's local rotations on a chain of joints, frame by frame.

The paper's composition (section 4.4): assign the rotations of the chosen
local window's limb chain to the body motion. Local rotations are copied,
so the limb moves relative to its parent exactly as in its own clip, while
the bones keep the body's rest lengths (its skeleton's offsets). A donor of
another skeleton gives its chain joint for joint, where both chains have the
same roles (:meth:`~dualmotion.motion.profile.SkeletonProfile.chain_roles`).
"""

from __future__ import annotations

from collections.abc import Sequence

from dualmotion.compose.matching import require_matching
from dualmotion.motion.motion import Motion


def graft(body: Motion, donor: Motion, chain: Sequence[int], donor_chain: Sequence[int] | None = None) -> Motion:
    """``body`` with ``donor``'s local rotations of ``donor_chain`` on the joints of ``chain``, position for
    position (``donor_chain`` defaults to ``chain``: the same skeleton), and the body's offsets on ``chain``.

    Both motions must share a frame count and a rate, and without ``donor_chain`` a skeleton topology.

    >>> boxing_walk = graft(walk, boxing, profile.chain("left_hand"))                       # doctest: +SKIP
    >>> graft(cmu_walk, other_subject, body_profile.chain("left_foot"), donor_profile.chain("left_foot"))  # doctest: +SKIP
    """
    action = f"graft {donor.name or 'a motion'!r} onto {body.name or 'a motion'!r}"
    require_matching(body, donor, action, same_skeleton=donor_chain is None)
    chain = list(chain)
    rotations = body.rotations.copy()
    rotations[:, chain] = donor.rotations[:, chain if donor_chain is None else list(donor_chain)]
    translations = body.translations.copy()
    translations[:, chain] = body.skeleton.offsets[chain]
    return Motion(body.skeleton, body.fps, translations, rotations, body.name)
