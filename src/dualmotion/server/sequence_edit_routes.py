"""The API endpoints that edit a sequence design: other segments for one segment, and more segments
after its end (:mod:`dualmotion.retrieval.sequence_edit`). Both answer as ``POST /api/query/sequence``
does, every sequence whole, and refuse segments past ``MAX_SECONDS`` (422).
"""

from __future__ import annotations

from time import perf_counter

import numpy as np
from fastapi import APIRouter

from dualmotion.compose.sequence import Segment
from dualmotion.database import Database
from dualmotion.retrieval.sequence_edit import extend_sequence, segment_alternatives
from dualmotion.server import models
from dualmotion.server.engine_routes import Db, _camera, drawn
from dualmotion.server.sequence_routes import check_length, fitting

router = APIRouter(prefix="/api/query")


def _segments(db: Database, segments: list[models.Segment]) -> list[Segment]:
    check_length(db, segments)
    return [Segment(s.clip, s.start, s.stop, s.placement.model_dump()) for s in segments]


@router.post("/segment", response_model=models.SequenceResult)
def segment(body: models.SegmentQuery, db: Db) -> dict:
    """Up to ``k`` sequences that differ from ``segments`` only at ``index``: other windows walking
    where that segment walks, later segments re-joined where the new one leaves off."""
    start = perf_counter()
    found = segment_alternatives(db, _segments(db, body.segments), body.index, _camera(body.camera), k=body.k,
                                 words=body.words)
    return {"sequences": [s.to_json() for s in found], "elapsed_ms": (perf_counter() - start) * 1000}


@router.post("/extend", response_model=models.SequenceResult)
def extend(body: models.ExtendQuery, db: Db) -> dict:
    """The best sequences going on from the end of ``segments`` along a stroke drawn from there, each
    the whole motion (the old segments unchanged); those that would pass ``MAX_SECONDS`` are left
    out (422 when every one would)."""
    start = perf_counter()
    found = extend_sequence(db, _segments(db, body.segments), np.asarray(body.points), _camera(body.camera),
                            k=body.k, partial=body.partial, **drawn(body))
    return {"sequences": [s.to_json() for s in fitting(db, found)], "elapsed_ms": (perf_counter() - start) * 1000}
