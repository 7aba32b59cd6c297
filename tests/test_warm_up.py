"""The warm-up runs every kind of query once, builds the indexes the first queries read and says when it is done."""

from __future__ import annotations

from dualmotion.database import LIMBS, Database
from dualmotion.retrieval import index, kept
from dualmotion.server.readiness import warming
from dualmotion.server.warm_up import STEPS, warm_up


def test_warm_up_builds_every_index_a_first_query_reads_and_is_warming_meanwhile():
    db = Database.open_default()  # an object of its own: nothing built for it yet
    assert db not in index._kept and not warming(db)
    seen = []
    warm_up(db, lambda label: seen.append((label, warming(db))))
    assert seen == [(label, True) for label, _ in STEPS]  # every step, each while the engine says it warms
    assert not warming(db)
    assert {"global", "ground", *LIMBS} <= set(index._kept[db])
    frames = kept._kept[db]["chain frames"]
    assert {limb for limb, _ in frames} == set(LIMBS)
