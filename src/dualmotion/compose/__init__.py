"""Composition: graft limb windows onto a placed body window; designs as data.

>>> from dualmotion.compose import Design, compose
>>> design = Design("02_01@0", {"translation": [1.0, 0.0, 2.0], "yaw": 0.3}, {"left_hand": "14_02@120"})
>>> motion = compose(db, design)  # doctest: +SKIP
"""

from dualmotion.compose.compose import compose
from dualmotion.compose.design import LIMBS, Design
from dualmotion.compose.graft import graft
from dualmotion.compose.placement import place

__all__ = ["LIMBS", "Design", "compose", "graft", "place"]
