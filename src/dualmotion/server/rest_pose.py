"""The character before the first stroke: a real pose of the database, standing still.

The page shows it at the origin, where the first-run hint says "draw where
the character should go". It is the first frame of the stillest window
(least centre-of-mass travel plus head and hand movement in the body frame)
among the most upright tenth (head highest above the centre of mass), so
any database gives a standing person of its own skeleton.

>>> db.window_ids[rest_window(db)]                # doctest: +SKIP
'29_08@0'
>>> standing = db.window_motion(rest_window(db)).window(0, 1)  # doctest: +SKIP
"""

from __future__ import annotations

from functools import cache

import numpy as np

from dualmotion.database import LIMBS, Database
from dualmotion.motion.body_paths import path_lengths

# The share of windows, by head height, counted as upright.
UPRIGHT_SHARE = 0.1


@cache  # a scan of every window (~0.1 s); a database never changes once open
def rest_window(db: Database) -> int:
    """The index of the window whose first frame stands still and upright."""
    movement = path_lengths(db.global_trajectories())
    for limb in LIMBS:
        movement = movement + path_lengths(db.limb_trajectories(limb))
    head_height = db.limbs[db.window_rows()[:, 0], LIMBS.index("head"), 1]
    upright = head_height >= np.quantile(head_height, 1 - UPRIGHT_SHARE)
    return int(np.flatnonzero(upright)[np.argmin(movement[upright])])

