"""A design as data: the body's window and placement, and a window per replaced limb.

Designs are immutable; each choice gives a new design, which is what undo
and the saved history need. Choosing another body keeps the limb choices,
so they are grafted onto the new body; clearing a limb gives it back the
body's own movement. A design may also carry the strokes it follows
(:mod:`~dualmotion.compose.follow`: ``follow``, the path as drawn, and
``limbs_follow``, a limb's stroke to pin it to), kept across those choices
(a limb's goes with the limb when it is cleared). ``balance`` (default on)
corrects the composite's balance after grafting
(:mod:`~dualmotion.compose.balance`).

>>> d = Design("02_01@0").with_limb("left_hand", "14_02@120")
>>> d = d.with_global("09_01@30", {"translation": [1.0, 0.0, 0.0], "yaw": 0.0})
>>> d.limbs
{'left_hand': '14_02@120'}
>>> d.without_limb("left_hand").limbs
{}
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field, replace

from dualmotion.compose.follow import DrawnStroke
from dualmotion.compose.placement import IDENTITY, parse_placement
from dualmotion.database import LIMBS
from dualmotion.errors import CompositionError

# The limbs whose chains are legs: grafting one keeps the body on the floor.
FEET = frozenset({"left_foot", "right_foot"})


@dataclass(frozen=True)
class Design:
    """``global_window`` placed by ``placement``, its first ``frames`` frames (None: all of them: a timed
    stroke's match lasts as long as the pen drew); ``limbs`` maps a limb to its window id; ``balance``:
    the composite is balanced after grafting."""

    global_window: str
    placement: Mapping = field(default_factory=lambda: dict(IDENTITY))
    limbs: Mapping[str, str] = field(default_factory=dict)
    follow: DrawnStroke | None = None
    limbs_follow: Mapping[str, DrawnStroke] = field(default_factory=dict)
    balance: bool = True
    frames: int | None = None

    def __post_init__(self):
        parse_placement(self.placement)
        for limb in [*self.limbs, *self.limbs_follow]:
            require_limb(limb)
        if self.frames is not None and (isinstance(self.frames, bool) or not isinstance(self.frames, int)
                                        or self.frames < 2):
            raise CompositionError(f"frames is {self.frames!r}: a body lasts a whole number of at least 2 frames")

    def with_global(self, window: str, placement: Mapping = IDENTITY, frames: int | None = None) -> Design:
        """Another body (its first ``frames``, or all), the same limb choices."""
        return replace(self, global_window=window, placement=dict(placement), frames=frames)

    def with_limb(self, limb: str, window: str) -> Design:
        """``limb`` taken from ``window``."""
        return replace(self, limbs={**self.limbs, require_limb(limb): window})

    def without_limb(self, limb: str) -> Design:
        """``limb`` moving as the body's own window moves it."""
        require_limb(limb)
        return replace(self, limbs={k: v for k, v in self.limbs.items() if k != limb},
                       limbs_follow={k: v for k, v in self.limbs_follow.items() if k != limb})


def require_limb(limb: str) -> str:
    """``limb`` if it is one the local stage can replace, else CompositionError."""
    if limb not in LIMBS:
        raise CompositionError(f"unknown limb {limb!r}: choose one of {', '.join(LIMBS)}")
    return limb
