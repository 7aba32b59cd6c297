"""The API endpoints for long motions: sequences of clip segments retrieved for a long stroke, composed,
exported (BVH, binary glTF).

A sequence design is at most ``MAX_SECONDS`` long (the sum of its segments' frames at the database rate).
"""

from __future__ import annotations

from time import perf_counter

import numpy as np
from fastapi import APIRouter, HTTPException
from fastapi.responses import Response

from dualmotion.compose.sequence import Segment, compose_sequence
from dualmotion.database import Database
from dualmotion.motion.profile import SkeletonProfile
from dualmotion.server import models
from dualmotion.server.display import display_response
from dualmotion.server.engine_routes import BVH_RESPONSE, GLB_RESPONSE, Db, _camera, bvh_download, glb_download
from dualmotion.retrieval.sequence import query_sequence

MAX_SECONDS = 60.0

router = APIRouter(prefix="/api")


@router.post("/query/sequence", response_model=models.SequenceResult)
def query(body: models.StrokeQuery, db: Db) -> dict:
    """The best sequences of clip segments for a long stroke of the centre of mass on the ground."""
    start = perf_counter()
    sequences = query_sequence(db, np.asarray(body.points), _camera(body.camera), k=body.k, partial=body.partial)
    return {"sequences": [s.to_json() for s in sequences], "elapsed_ms": (perf_counter() - start) * 1000}


def check_length(db: Database, segments: list[models.Segment]) -> None:
    """422 for segments longer than ``MAX_SECONDS`` together."""
    frames = sum(s.stop - s.start for s in segments)
    if frames > MAX_SECONDS * db.fps:
        raise HTTPException(422, f"the sequence is {frames / db.fps:.1f} s long; designs are at most "
                                 f"{MAX_SECONDS:g} s ({MAX_SECONDS * db.fps:.0f} frames at {db.fps:g} fps)")


def composed(db: Database, design: models.SequenceDesign):
    """The motion of a sequence design (422 past ``MAX_SECONDS`` or for an unknown clip or frames)."""
    check_length(db, design.segments)
    segments = [Segment(s.clip, s.start, s.stop, s.placement.model_dump()) for s in design.segments]
    return compose_sequence(db, segments)


def profile_of(db: Database, design: models.SequenceDesign) -> SkeletonProfile:
    """The skeleton profile a sequence design moves: its first segment's."""
    clip = next(c for c in db.clips if c.id == design.segments[0].clip)
    return db.profiles[clip.skeleton]


@router.post("/compose/sequence", response_model=models.DisplayMotion)
def compose(design: models.SequenceDesign, db: Db) -> Response:
    """A sequence design ready to draw."""
    motion = composed(db, design)
    return display_response(motion, profile_of(db, design))


@router.post("/export/sequence", response_class=Response, responses=BVH_RESPONSE)
def export(design: models.SequenceDesign, db: Db) -> Response:
    """A sequence design as a BVH download."""
    return bvh_download(composed(db, design), f"dualmotion-sequence-{design.segments[0].clip}")


@router.post("/export/sequence.glb", response_class=Response, responses=GLB_RESPONSE)
def export_glb(design: models.SequenceDesign, db: Db) -> Response:
    """A sequence design as binary glTF: skeleton, mannequin mesh and animation."""
    motion = composed(db, design)
    return glb_download(motion, profile_of(db, design), f"dualmotion-sequence-{design.segments[0].clip}")
