"""A design's name from what it holds, so that two past designs can be told apart in the list.

The body's motion by its clips' descriptions (a sequence's segments in turn, a
repeat said once), then each grafted limb's, in the order of ``LIMBS``:
``walk, veer right + left hand: wave``. A clip without a description is named
by its id. The store gives a design this name after every step, undo and
redo until the person names it (:meth:`~dualmotion.server.designs.DesignStore.rename`).

>>> design_name(db, {"global": {"window": "07_01@20"}, "limbs": {"left_hand": {"window": "143_14@0"}}})  # doctest: +SKIP
'walk + left hand: waving'
"""

from __future__ import annotations

from collections.abc import Mapping

from dualmotion.database import LIMBS, Database
from dualmotion.server.designs import UNNAMED
LONGEST = 120  # characters: the list and the status line show a name whole up to about this


def design_name(db: Database, state: Mapping) -> str:
    """The name of a design whose current state is ``state`` (the API's design state as JSON)."""
    sequence = state.get("sequence")
    if sequence:
        body = [segment["clip"] for segment in sequence["segments"]]
        limbs = {limb: [_clip(p["window"]) for p in r["pieces"]] for limb, r in sequence.get("limbs", {}).items()}
    elif state.get("global"):
        body = [_clip(state["global"]["window"])]
        limbs = {limb: [_clip(r["window"])] for limb, r in state.get("limbs", {}).items()}
    else:
        return UNNAMED
    words = {clip.id: clip.description or clip.id for clip in db.clips}
    parts = [_listed(words, body)] + [f"{limb.replace('_', ' ')}: {_listed(words, limbs[limb])}"
                                      for limb in LIMBS if limbs.get(limb)]
    name = " + ".join(parts)
    return name if len(name) <= LONGEST else name[: LONGEST - 1].rstrip(" ,+:") + "…"


def _clip(window: str) -> str:
    return window.rsplit("@", 1)[0]


def _listed(words: Mapping[str, str], clips: list[str]) -> str:
    """The clips' descriptions in turn, a description repeated next to itself said once."""
    said: list[str] = []
    for clip in clips:
        word = words.get(clip, clip)
        if not said or said[-1] != word:
            said.append(word)
    return ", ".join(said)
