"""The API endpoints that run the engine: database info, windows, queries,
composition, export and reference uploads.

Endpoints are plain functions, so FastAPI runs them in its thread pool: a
query that takes a while never blocks the event loop, and other requests
(static files, design edits) are answered meanwhile.
"""

from __future__ import annotations

import re
from collections.abc import Callable
from time import perf_counter
from typing import Annotated

import numpy as np
from fastapi import APIRouter, Depends, HTTPException, Query, Request, UploadFile
from fastapi.responses import Response

from dualmotion import retrieval
from dualmotion.compose import Design, place
from dualmotion.compose.compose import Composition, composition
from dualmotion.compose.follow import DrawnStroke
from dualmotion.database import LIMBS, Database
from dualmotion.errors import DatabaseError
from dualmotion.io import bvh_text, gltf_bytes
from dualmotion.motion.motion import Motion
from dualmotion.motion.profile import SkeletonProfile, detect_profile
from dualmotion.server import models
from dualmotion.server.display import display_response
from dualmotion.server.reference import read_reference
from dualmotion.server.rest_pose import rest_window
from dualmotion.retrieval import Match
from dualmotion.retrieval.grafted import LeftOut
from dualmotion.retrieval.timing import scaled_times
from dualmotion.sketch import Camera

router = APIRouter(prefix="/api")


def database(request: Request) -> Database:
    return request.app.state.db


Db = Annotated[Database, Depends(database)]
Coordinate = Annotated[float, Query(allow_inf_nan=False, ge=-1e4, le=1e4)]
Yaw = Annotated[float, Query(allow_inf_nan=False, ge=-1e3, le=1e3)]


def window_index(db: Database, window_id: str) -> int:
    """The window's row in ``db``, or 404 naming the unknown id."""
    try:
        return db.window_index(window_id)
    except DatabaseError as error:
        raise HTTPException(404, str(error)) from None


@router.get("/info", response_model=models.Info)
def info(db: Db) -> dict:
    """How much the loaded database holds."""
    return {"clips": len(db.clips), "windows": db.n_windows, "frames": int(db.com.shape[0]),
            "fps": db.fps, "window_length": db.window_length, "skeletons": len(db.skeletons),
            "limbs": list(LIMBS)}


def _camera(camera: models.Camera) -> Camera:
    return Camera.from_matrix(camera.view_projection, camera.width, camera.height)


def _timed(search: Callable[[], list[Match]], left_out: LeftOut = LeftOut(0, "")) -> dict:
    """``{"matches", "elapsed_ms", "left_out"}`` of one search; the time is the search's own, without HTTP."""
    start = perf_counter()
    matches = search()
    return {"matches": [m.to_json() for m in matches], "elapsed_ms": (perf_counter() - start) * 1000,
            "left_out": left_out.to_json()}


def drawn(body: models.StrokeQuery) -> dict:
    """What every query takes of a stroke besides its points: its times (scaled) and words."""
    return {"times": scaled_times(body.times, body.time_scale), "words": body.words}


@router.post("/query/global", response_model=models.QueryResult)
def query_global(body: models.GlobalQuery, db: Db) -> dict:
    """Top-k body windows for a stroke of the centre of mass on the ground (at the pace it was drawn,
    with ``times``; of clips described by one of ``words``)."""
    return _timed(lambda: retrieval.query_global(db, np.asarray(body.points), _camera(body.camera),
                                                 space=body.space, k=body.k, partial=body.partial, **drawn(body)))


@router.post("/query/local", response_model=models.QueryResult)
def query_local(body: models.LocalQuery, db: Db) -> dict:
    """Top-k limb windows for a stroke drawn in the body frame; with ``design``, each window
    judged as it will move once grafted onto that design."""
    design = _design(db, body.design)
    return _timed(lambda: retrieval.query_local(db, body.limb, np.asarray(body.points), _camera(body.camera),
                                                k=body.k, partial=body.partial, design=design, **drawn(body)),
                  retrieval.left_out(db, body.limb, design))


@router.post("/query/one-stage-limb", response_model=models.QueryResult)
def query_one_stage_limb(body: models.OneStageLimbQuery, db: Db) -> dict:
    """The paper's one-stage baseline: a limb's world path on the placed character, in the global view."""
    design = _design(db, body.design)
    placement = None if body.placement is None else body.placement.model_dump()
    return _timed(lambda: retrieval.query_one_stage_limb(db, body.limb, np.asarray(body.points),
                                                         _camera(body.camera), placement, k=body.k,
                                                         partial=body.partial, design=design, **drawn(body)),
                  retrieval.left_out(db, body.limb, design))


def _design(db: Database, choice: models.DesignChoice | None) -> Design | None:
    """The design a choice names (404 for an unknown window), or None."""
    if choice is None:
        return None
    check_windows(db, choice)
    return Design(choice.global_.window, choice.global_.placement.model_dump(), dict(choice.limbs),
                  *followed(choice), balance=choice.balance, frames=choice.global_.frames)


def followed(design: models.DesignChoice | models.SequenceDesign) -> tuple[DrawnStroke | None, dict[str, DrawnStroke]]:
    """``(follow, limbs_follow)``: the strokes a design follows, as the engine takes them."""
    def engine(stroke: models.FollowStroke) -> DrawnStroke:
        span = getattr(stroke, "span", None)
        return DrawnStroke(np.asarray(stroke.points, float), _camera(stroke.camera), None if span is None else tuple(span))
    return (None if design.follow is None else engine(design.follow),
            {limb: engine(stroke) for limb, stroke in design.limbs_follow.items()})


@router.get("/windows/{window_id}/motion", response_model=models.DisplayMotion)
def window_motion(window_id: str, db: Db, x: Coordinate = 0.0, z: Coordinate = 0.0, yaw: Yaw = 0.0) -> Response:
    """One database window, placed at ``(x, 0, z)`` and turned by ``yaw``."""
    w = window_index(db, window_id)
    placement = {"translation": [x, 0.0, z], "yaw": yaw}
    return display_response(place(db.window_motion(w), placement), db.profile_of(w))


def check_windows(db: Database, choice: models.DesignChoice) -> None:
    """404 naming the first window of ``choice`` the database does not have; 422 for a body keeping more
    frames than its window has."""
    has = int(db.window_frames[window_index(db, choice.global_.window)])
    for window in choice.limbs.values():
        window_index(db, window)
    frames = choice.global_.frames
    if frames is not None and frames > has:
        raise HTTPException(422, f"global.frames is {frames}: window {choice.global_.window} has {has} frames")


def choice_composition(db: Database, choice: models.DesignChoice) -> Composition:
    """The motion a choice of windows makes, and how far it was bent onto its follow stroke (404 for
    an unknown window)."""
    return composition(db, _design(db, choice))


def composed(db: Database, choice: models.DesignChoice) -> Motion:
    """The motion a choice of windows makes (:func:`choice_composition`'s)."""
    return choice_composition(db, choice).motion


def composed_display(db: Database, choice: models.DesignChoice) -> Response:
    """The composed motion as DisplayMotion (with how far it was bent onto a follow stroke); the
    composite has the body window's skeleton."""
    made = choice_composition(db, choice)
    return display_response(made.motion, db.profile_of(window_index(db, choice.global_.window)), made.bend)


@router.post("/compose", response_model=models.DisplayMotion)
def compose_choice(choice: models.DesignChoice, db: Db) -> Response:
    """The body window with the chosen limb windows grafted on, ready to draw."""
    return composed_display(db, choice)


def _attachment(name: str, suffix: str) -> dict:
    filename = re.sub(r"[^A-Za-z0-9._-]+", "-", name).strip("-.") or "dualmotion"
    return {"Content-Disposition": f'attachment; filename="{filename}{suffix}"'}


def bvh_download(motion: Motion, name: str) -> Response:
    """BVH text offered as a file called after ``name``."""
    return Response(bvh_text(motion), media_type="text/plain; charset=utf-8", headers=_attachment(name, ".bvh"))


def glb_download(motion: Motion, profile: SkeletonProfile, name: str) -> Response:
    """The motion as binary glTF with its mannequin, offered as a file called after ``name``."""
    return Response(gltf_bytes(motion, profile), media_type=GLB_TYPE, headers=_attachment(name, ".glb"))


BVH_RESPONSE = {200: {"content": {"text/plain": {}}, "description": "BVH file (attachment)"}}
GLB_TYPE = "model/gltf-binary"
GLB_RESPONSE = {200: {"content": {GLB_TYPE: {}}, "description": "binary glTF file (attachment)"}}


@router.post("/export", response_class=Response, responses=BVH_RESPONSE)
def export(choice: models.DesignChoice, db: Db) -> Response:
    """The composed motion as a BVH download."""
    return bvh_download(composed(db, choice), f"dualmotion-{choice.global_.window}")


def composed_glb(db: Database, choice: models.DesignChoice, name: str) -> Response:
    """The composed motion as a ``.glb`` download; the mannequin has the body window's skeleton."""
    return glb_download(composed(db, choice), db.profile_of(window_index(db, choice.global_.window)), name)


@router.post("/export.glb", response_class=Response, responses=GLB_RESPONSE)
def export_glb(choice: models.DesignChoice, db: Db) -> Response:
    """The composed motion as binary glTF: skeleton, mannequin mesh and animation (what the page's
    mannequin shows, and a download)."""
    return composed_glb(db, choice, f"dualmotion-{choice.global_.window}")


def reference_display(db: Database, data: bytes, filename: str) -> Response:
    """The DisplayMotion of an uploaded BVH file, at the database's rate (422 naming the file and line)."""
    motion = read_reference(data, filename, db.fps)
    return display_response(motion, detect_profile(motion.skeleton))


@router.post("/reference", response_model=models.DisplayMotion)
def reference(file: UploadFile, db: Db) -> Response:
    """A BVH file (plain or gzipped) to show beside the character; parsed in memory, not stored
    (``PUT /api/designs/{id}/reference`` keeps one with a design)."""
    return reference_display(db, file.file.read(), file.filename or "upload.bvh")


@router.get("/rest-pose", response_model=models.DisplayMotion)
def rest_pose(db: Db) -> Response:
    """The character before the first stroke: one standing frame of the database, at the origin."""
    w = rest_window(db)
    return display_response(db.window_motion(w).window(0, 1), db.profile_of(w))


@router.get("/rest-pose.glb", response_class=Response, responses=GLB_RESPONSE)
def rest_pose_glb(db: Db) -> Response:
    """``/api/rest-pose`` as binary glTF with its mannequin (one frame)."""
    w = rest_window(db)
    return glb_download(db.window_motion(w).window(0, 1), db.profile_of(w), "rest-pose")
