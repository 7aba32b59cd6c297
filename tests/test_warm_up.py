"""The warm-up runs every kind of query once and builds the indexes the first queries read."""

from __future__ import annotations

from dualmotion.database import LIMBS, Database
from dualmotion.retrieval import index, kept
from dualmotion.server.warm_up import warm_up


def test_warm_up_builds_every_index_a_first_query_reads():
    db = Database.open_default()  # an object of its own: nothing built for it yet
    assert db not in index._kept
    warm_up(db)
    assert {("global", None), ("ground", None), *LIMBS} <= set(index._kept[db])
    frames = kept._kept[db]["chain frames"]
    assert {limb for limb, _ in frames} == set(LIMBS)
