"""The API endpoints for long motions: sequences of clip segments retrieved for a long stroke, composed,
exported (BVH, binary glTF).

A sequence design is at most ``MAX_SECONDS`` long (the sum of its segments' frames at the database rate).
"""

from __future__ import annotations

from dataclasses import replace
from time import perf_counter

import numpy as np
from fastapi import APIRouter, HTTPException
from fastapi.responses import Response

from dualmotion.compose.compose import Composition
from dualmotion.compose.sequence_design import (SequenceDesign, design_composition, read_sequence_design,
                                                sequence_profile)
from dualmotion.database import Database
from dualmotion.server import models
from dualmotion.server.display import display_response
from dualmotion.server.engine_routes import (BVH_RESPONSE, GLB_RESPONSE, Db, _camera, bvh_download, drawn,
                                            followed, glb_download)
from dualmotion.retrieval.limb_sequence import query_limb_sequence
from dualmotion.retrieval.sequence import query_sequence
from dualmotion.sketch.stroke import clean_timed_stroke

MAX_SECONDS = 60.0

router = APIRouter(prefix="/api")


@router.post("/query/sequence", response_model=models.SequenceResult)
def query(body: models.SequenceQuery, db: Db) -> dict:
    """The best sequences of clip segments for a long stroke of the centre of mass on the ground:
    ``{"sequences": [{"segments", "distance", "polyline", "bound", "exact"}], "elapsed_ms"}``, those
    longer than ``MAX_SECONDS`` left out (422 when every one is).

    With ``"limb"`` and ``"design"`` (a sequence design, as ``/api/compose/sequence`` takes it) and
    optionally ``"span": [first, stop]`` (design frames, default all): the best sequences of that
    limb's pieces over the span, for a stroke drawn under a local camera (the composite's body
    frame), best first: ``{"sequences": [{"segments", "limbs" (the whole design with the pieces:
    post it to compose), "limb", "pieces": [{"window", "at", "frames"}], "span", "distance" (pixels),
    "polyline" (the composite's limb on the canvas), "path" (its body-frame metres, one per frame of
    the span), "bound", "exact"}], "elapsed_ms"}`` (``retrieval.limb_sequence``; 422 for a design that
    does not compose or a span outside it, ``partial`` refused).
    """
    start = perf_counter()
    points, camera = np.asarray(body.points), _camera(body.camera)
    if body.limb is None:
        how = drawn(body)
        check_duration(points, how["times"], body.time_scale)
        sequences = fitting(db, query_sequence(db, points, camera, k=body.k, partial=body.partial, **how))
    else:
        check_length(db, body.design.segments)
        sequences = query_limb_sequence(db, body.limb, points, camera, sequence_design(body.design),
                                        span=body.span, k=body.k, **drawn(body))
    return {"sequences": [s.to_json() for s in sequences], "elapsed_ms": (perf_counter() - start) * 1000}


def check_duration(points: np.ndarray, times: np.ndarray | None, time_scale: float) -> None:
    """422 for a stroke drawn for longer than ``MAX_SECONDS`` at ``time_scale`` (its times validated
    first): a sequence at the pace it was drawn would be longer too."""
    seconds = clean_timed_stroke(points, times)[1]
    if seconds is not None and seconds[-1] > MAX_SECONDS:
        raise HTTPException(422, f"the stroke lasts {seconds[-1]:.1f} s as timed; designs are at most "
                                 f"{MAX_SECONDS:g} s: draw it faster, give a time_scale of at most "
                                 f"{time_scale * MAX_SECONDS / seconds[-1]:.2f}, or leave its times out")


def fitting(db: Database, found: list) -> list:
    """The sequences of ``found`` no longer than ``MAX_SECONDS``, which the server composes (422 naming
    the length when every one is longer: a stroke drawn slowly over a long way)."""
    kept = [s for s in found if sum(g.stop - g.start for g in s.segments) <= MAX_SECONDS * db.fps]
    if found and not kept:
        check_length(db, found[0].segments)
    return kept


def check_length(db: Database, segments: list[models.Segment]) -> None:
    """422 for segments longer than ``MAX_SECONDS`` together."""
    frames = sum(s.stop - s.start for s in segments)
    if frames > MAX_SECONDS * db.fps:
        raise HTTPException(422, f"the sequence is {frames / db.fps:.1f} s long; designs are at most "
                                 f"{MAX_SECONDS:g} s ({MAX_SECONDS * db.fps:.0f} frames at {db.fps:g} fps)")


def composition(db: Database, design: models.SequenceDesign) -> Composition:
    """The motion of a sequence design and how far it was bent onto its follow stroke (422 past
    ``MAX_SECONDS`` or for an unknown clip or frames)."""
    check_length(db, design.segments)
    return design_composition(db, sequence_design(design))


def composed(db: Database, design: models.SequenceDesign):
    """The motion of a sequence design (:func:`composition`'s)."""
    return composition(db, design).motion


def sequence_design(design: models.SequenceDesign) -> SequenceDesign:
    """The engine's form of a sequence design (CompositionError, a 422, naming what is wrong)."""
    follow, limbs_follow = followed(design)
    engine = read_sequence_design(design.model_dump(exclude_none=True, include={"segments", "limbs"}), "design")
    return replace(engine, follow=follow, limbs_follow=limbs_follow)


@router.post("/compose/sequence", response_model=models.DisplayMotion)
def compose(design: models.SequenceDesign, db: Db) -> Response:
    """A sequence design ready to draw (with ``follow``, bent onto that stroke: how far is its ``follow``)."""
    made = composition(db, design)
    return display_response(made.motion, sequence_profile(db, design), made.bend)


@router.post("/export/sequence", response_class=Response, responses=BVH_RESPONSE)
def export(design: models.SequenceDesign, db: Db) -> Response:
    """A sequence design as a BVH download."""
    return bvh_download(composed(db, design), f"dualmotion-sequence-{design.segments[0].clip}")


@router.post("/export/sequence.glb", response_class=Response, responses=GLB_RESPONSE)
def export_glb(design: models.SequenceDesign, db: Db) -> Response:
    """A sequence design as binary glTF: skeleton, mannequin mesh and animation."""
    motion = composed(db, design)
    return glb_download(motion, sequence_profile(db, design), f"dualmotion-sequence-{design.segments[0].clip}")
