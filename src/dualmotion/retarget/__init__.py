"""Retargeting: a motion moved onto another skeleton by the roles of both profiles.

>>> from dualmotion.retarget import retarget
>>> on_rig = retarget(compose(db, Design("05_01@0")), read_bvh("character.bvh"))  # doctest: +SKIP
"""

from dualmotion.retarget.retarget import retarget

__all__ = ["retarget"]
