"""The design endpoints: list, create, step, rename, camera, undo, redo, motion, export (BVH, glTF, BVH on
another skeleton), reference.

Each edit returns only after the store has committed it, so the page may
treat an answer as "saved". Edits carry the revision they were based on;
a stale one gets 409 and the current revision in the detail.
"""

from __future__ import annotations

import json
import re
from typing import Annotated, Any

from fastapi import APIRouter, Depends, HTTPException, Path, Request, UploadFile
from fastapi.responses import Response

from dualmotion.compose.compose import Composition
from dualmotion.compose.sequence_design import sequence_profile
from dualmotion.database import Database
from dualmotion.motion.profile import SkeletonProfile
from dualmotion.retarget import retarget
from dualmotion.server import design_models, models, sequence_routes
from dualmotion.server.design_names import design_name
from dualmotion.server.designs import DesignStore
from dualmotion.server.display import display_response
from dualmotion.server.engine_routes import (BVH_RESPONSE, GLB_RESPONSE, Db, bvh_download, check_windows,
                                             choice_composition, glb_download, reference_display, window_index)
from dualmotion.server.reference import base_name, read_upload

router = APIRouter(prefix="/api/designs")


def design_store(request: Request) -> DesignStore:
    return request.app.state.designs


Store = Annotated[DesignStore, Depends(design_store)]
DesignId = Annotated[int, Path(ge=1, le=2**62)]


@router.get("", response_model=list[design_models.DesignSummary])
def list_designs(store: Store) -> list[dict]:
    """Every saved design, most recently edited first."""
    return store.list()


@router.post("", response_model=design_models.Design, status_code=201)
def create_design(store: Store, body: design_models.NewDesign = design_models.NewDesign(),
                  mode: models.Mode = "two-stage") -> dict:
    """A new, empty design (the body may be left out) in ``mode`` (query parameter, two-stage by default):
    its first state carries the mode, so a design kept before its first stroke, or undone back to
    it, reopens in the mode it was made in."""
    return store.create(body.name, design_models.DesignState(mode=mode).model_dump_json(by_alias=True))


@router.get("/{design_id}", response_model=design_models.Design)
def get_design(design_id: DesignId, store: Store) -> dict:
    return store.get(design_id)


@router.post("/{design_id}/steps", response_model=design_models.Design)
def add_step(design_id: DesignId, body: design_models.NewStep, store: Store, db: Db) -> dict:
    """Record a new undo step (a stroke, a choice, a stage or limb switch); drops the redo branch."""
    choice = body.state.choice()
    if choice is not None:
        check_windows(db, choice)
    if body.state.sequence is not None:
        _check_sequence(db, body.state.sequence)
    return store.add_step(design_id, body.base_revision, body.label,
                          body.state.model_dump_json(by_alias=True), _namer(db))


def _namer(db: Database):
    """What names a design the person has not named: its content (server/design_names.py)."""
    return lambda state: design_name(db, state)


@router.put("/{design_id}/name", response_model=design_models.Design)
def rename(design_id: DesignId, body: design_models.Rename, store: Store) -> dict:
    """Call the design ``name`` (not an undo step); from now on steps no longer name it from its content."""
    return store.rename(design_id, body.name)


def _check_sequence(db: Database, sequence: design_models.SequenceState) -> None:
    """422 past ``MAX_SECONDS`` or for frames a clip does not have, 404 for an unknown clip or a
    limb's unknown window."""
    sequence_routes.check_length(db, sequence.segments)
    frames = {clip.id: clip.frames for clip in db.clips}
    for i, s in enumerate(sequence.segments):
        if s.clip not in frames:
            raise HTTPException(404, f"segment {i}: the database has no clip {s.clip!r}")
        if not s.start < s.stop <= frames[s.clip]:
            raise HTTPException(422, f"segment {i}: no frames {s.start}:{s.stop} in clip {s.clip} "
                                     f"({frames[s.clip]} frames)")
    for limb in sequence.limbs.values():
        for piece in limb.pieces:
            window_index(db, piece.window)


@router.put("/{design_id}/camera", response_model=design_models.Design)
def set_camera(design_id: DesignId, body: design_models.CameraUpdate, store: Store) -> dict:
    """Save the page's view at once, without an undo step."""
    return store.set_camera(design_id, body.base_revision, json.dumps(body.camera_state))


@router.post("/{design_id}/undo", response_model=design_models.Design)
def undo(design_id: DesignId, store: Store, db: Db) -> dict:
    return store.undo(design_id, _namer(db))


@router.post("/{design_id}/redo", response_model=design_models.Design)
def redo(design_id: DesignId, store: Store, db: Db) -> dict:
    return store.redo(design_id, _namer(db))


def _composed(store: DesignStore, db: Database, design_id: int) -> tuple[dict[str, Any], Composition, SkeletonProfile]:
    """The design, the motion its current state makes (one window with its limbs, or a sequence,
    bent onto the strokes it follows) and the skeleton profile that motion moves; 404 before the
    first stroke."""
    design = store.get(design_id)
    state = design_models.DesignState.model_validate(design["state"])
    if state.sequence is not None:
        sequence = state.sequence_design()
        return design, sequence_routes.composition(db, sequence), sequence_profile(db, sequence)
    choice = state.choice()
    if choice is None:
        raise HTTPException(404, f"design {design_id} has no motion yet: draw where the character should go")
    return design, choice_composition(db, choice), db.profile_of(window_index(db, choice.global_.window))


@router.get("/{design_id}/motion", response_model=models.DisplayMotion)
def design_motion(design_id: DesignId, store: Store, db: Db) -> Response:
    """The current state's composed motion, ready to draw."""
    _, made, profile = _composed(store, db, design_id)
    return display_response(made.motion, profile, made.bend)


@router.get("/{design_id}/export.bvh", response_class=Response, responses=BVH_RESPONSE)
def export_design(design_id: DesignId, store: Store, db: Db) -> Response:
    """The current state's composed motion as a BVH download named after the design."""
    design, made, _ = _composed(store, db, design_id)
    return bvh_download(made.motion, design["name"])


@router.post("/{design_id}/export.bvh", response_class=Response, responses=BVH_RESPONSE)
def export_design_on(design_id: DesignId, file: UploadFile, store: Store, db: Db) -> Response:
    """The current state's composed motion retargeted onto the skeleton of an uploaded BVH file
    (plain or gzipped, the reference upload's limits; its offsets or first frame are its rest), as a
    BVH download named after the design and the file; 422 for a file that is not a BVH or whose
    roles cannot be found."""
    design, made, _ = _composed(store, db, design_id)
    name = base_name(file.filename or "target.bvh")
    motion = retarget(made.motion, read_upload(file.file.read(), name))
    return bvh_download(motion, f"{design['name']}-on-{re.sub(r'(?i)[.]bvh([.]gz)?$', '', name)}")


@router.get("/{design_id}/export.glb", response_class=Response, responses=GLB_RESPONSE)
def export_design_glb(design_id: DesignId, store: Store, db: Db) -> Response:
    """The current state's composed motion as a binary glTF download (mannequin and animation)."""
    design, made, profile = _composed(store, db, design_id)
    return glb_download(made.motion, profile, design["name"])


@router.put("/{design_id}/reference", response_model=models.DisplayMotion)
def put_reference(design_id: DesignId, file: UploadFile, store: Store, db: Db) -> Response:
    """Keep a BVH file (plain or gzipped) with the design as its reference motion, replacing any
    earlier one; answered once committed, with the motion to show."""
    store.get(design_id)  # an unknown design is a 404 before a large file is parsed
    name = base_name(file.filename or "upload.bvh")
    data = file.file.read()
    shown = reference_display(db, data, name)
    store.set_reference(design_id, name, data)
    return shown


@router.get("/{design_id}/reference", response_model=models.DisplayMotion)
def get_reference(design_id: DesignId, store: Store, db: Db) -> Response:
    """The design's reference motion, ready to draw (404 if it has none)."""
    kept = store.reference(design_id)
    if kept is None:
        raise HTTPException(404, f"design {design_id} has no reference motion")
    name, data = kept
    return reference_display(db, data, name)


@router.delete("/{design_id}/reference", status_code=204, response_class=Response)
def delete_reference(design_id: DesignId, store: Store) -> Response:
    """Forget the design's reference motion (also when it has none)."""
    store.delete_reference(design_id)
    return Response(status_code=204)
