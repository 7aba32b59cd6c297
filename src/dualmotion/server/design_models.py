"""The HTTP API's shapes for saved designs: the state the page keeps of a design (every stroke, match
and choice, to show it again exactly), and the design store's requests and answers
(``/api/designs``). Bounded and strict as :mod:`dualmotion.server.models`, whose shapes they use.
"""

from __future__ import annotations

import json
from typing import Annotated, Any

from pydantic import AfterValidator, BaseModel, Field, JsonValue, StringConstraints, model_serializer, model_validator

from dualmotion.server.models import (MAX_MATCHES, MAX_SEGMENTS, BodyFrames, Camera, DesignChoice, GlobalChoice,
                                      KeptTimes, Limb, Matches, Metres, Mode, Natural, Piece, Placement, Segments,
                                      SequenceDesign, Speed, Stage, Stroke, Strict, WindowId)
from dualmotion.sketch.stroke import MAX_STROKE_POINTS

# The page's own view state (orbit target, distances, ...): small by nature.
MAX_CAMERA_STATE_BYTES = 16_384


def _small_json(value: dict[str, Any]) -> dict[str, Any]:
    # allow_nan=False also refuses NaN, which Python's JSON reader lets through.
    if len(json.dumps(value, allow_nan=False)) > MAX_CAMERA_STATE_BYTES:
        raise ValueError(f"camera_state is larger than {MAX_CAMERA_STATE_BYTES} bytes of JSON")
    return value


CameraState = Annotated[dict[str, JsonValue], AfterValidator(_small_json)]


class LimbState(Strict):
    """A stage's stroke as drawn (its times, if timed, and its camera), its matches and the window chosen."""

    window: WindowId
    stroke: Stroke
    times: KeptTimes = None
    camera: Camera
    matches: Matches = []


class GlobalState(LimbState):
    """The body's stage: a limb's state, where the chosen window is placed, and how many of its first
    frames it keeps (a timed stroke's match; all of them if left out)."""

    placement: Placement
    frames: BodyFrames = None


class SequenceShadow(Strict):
    """A sequence match as a design keeps it (what the sequence queries return)."""

    segments: Segments
    distance: Annotated[float, Field(strict=True, allow_inf_nan=False, ge=0)]
    polyline: Stroke
    bound: Annotated[float, Field(strict=True, allow_inf_nan=False, ge=0)] | None = None
    exact: bool = Field(False, strict=True)
    speeds: Annotated[list[Speed], Field(max_length=MAX_SEGMENTS, exclude_if=lambda speeds: not speeds)] = []


Pieces = Annotated[list[Piece], Field(min_length=1, max_length=MAX_SEGMENTS)]


class LimbSequenceShadow(Strict):
    """A limb sequence match as a design keeps it (``POST /api/query/sequence`` with a limb)."""

    segments: Segments
    limbs: dict[Limb, Annotated[list[Piece], Field(max_length=MAX_SEGMENTS)]]
    limb: Limb
    pieces: Pieces
    span: tuple[Natural, Natural]
    distance: Annotated[float, Field(strict=True, allow_inf_nan=False, ge=0)]
    polyline: Stroke
    path: Annotated[list[tuple[Metres, Metres, Metres]], Field(max_length=MAX_STROKE_POINTS)]
    bound: Annotated[float, Field(strict=True, allow_inf_nan=False, ge=0)] | None = None
    exact: bool = Field(False, strict=True)
    speeds: Annotated[list[Speed], Field(max_length=MAX_SEGMENTS, exclude_if=lambda speeds: not speeds)] = []


class SequenceLimbState(Strict):
    """A limb grafted over a sequence design: its pieces, the stroke and camera its shadows answer."""

    pieces: Pieces
    stroke: Stroke
    times: KeptTimes = None
    camera: Camera
    matches: Annotated[list[LimbSequenceShadow], Field(max_length=MAX_MATCHES)] = []


class SequenceState(Strict):
    """A design that is a sequence of clip segments: the segments applied, the stroke and camera the
    shadows answer, the shadows (``matches``: whole sequences; the chosen one is the match whose
    segments are ``segments``), ``segment``, the index whose alternatives the matches are (None:
    they are sequences for the whole stroke), and the limbs grafted over it (their pieces)."""

    segments: Segments
    stroke: Stroke
    times: KeptTimes = None
    camera: Camera
    matches: Annotated[list[SequenceShadow], Field(max_length=MAX_MATCHES)] = []
    segment: Natural | None = None
    limbs: dict[Limb, SequenceLimbState] = {}

    @model_validator(mode="after")
    def _segment_exists(self):
        if self.segment is not None and self.segment >= len(self.segments):
            raise ValueError(f"segment {self.segment} does not exist: the sequence has {len(self.segments)}")
        return self

    def design(self, follow: bool = False, balance: bool = True) -> SequenceDesign:
        """The design these segments and pieces make; with ``follow`` it follows the stroke of the
        path (``stroke`` and ``camera``) and each limb its own; ``balance`` as the state says."""
        return SequenceDesign(
            segments=self.segments, limbs={limb: s.pieces for limb, s in self.limbs.items()},
            follow=_followed(self.stroke, self.camera) if follow else None,
            limbs_follow=_limbs_followed(self.limbs) if follow else {}, balance=balance)


def _followed(stroke: list, camera: Camera) -> dict | None:
    """A stroke kept with a design as a stroke to follow, ``{"points", "camera"}`` (None if it has too
    few points to be one)."""
    return {"points": stroke, "camera": camera} if len(stroke) >= 2 else None


def _limbs_followed(limbs: dict) -> dict:
    """Each limb's stroke (of its state's ``stroke`` and ``camera``) to follow, those that are strokes."""
    followed = {limb: _followed(r.stroke, r.camera) for limb, r in limbs.items()}
    return {limb: f for limb, f in followed.items() if f is not None}


class DesignState(Strict):
    """Everything the page needs to show a design again exactly: one body window (``global``, with
    limbs grafted on) or a sequence of clip segments (``sequence``), or neither before the first stroke."""

    mode: Mode = "two-stage"
    stage: Stage = "global"
    limb: Limb = "left_hand"
    global_: GlobalState | None = Field(default=None, alias="global")
    limbs: dict[Limb, LimbState] = {}
    sequence: SequenceState | None = None
    follow: bool = Field(False, strict=True, description="the motion follows the path's stroke as drawn, and "
                                                         "each limb its own (two-stage: the one-stage baseline "
                                                         "stays the paper's); left out: it does not")
    balance: bool = Field(True, strict=True, description="the design's motion is balanced after grafting (the "
                                                         "page's Balance toggle); kept only when false")
    camera_state: CameraState = {}

    @model_validator(mode="after")
    def _one_kind(self):
        if self.sequence is not None and self.global_ is not None:
            raise ValueError("a design is one window (global) or a sequence, not both")
        if self.sequence is not None and self.limbs:
            raise ValueError("a sequence design keeps its limbs (pieces) in sequence.limbs: give limbs {}")
        return self

    @model_serializer(mode="wrap")
    def _without_no_sequence(self, handler):
        # A state of one window is kept and answered as it was before designs could be sequences,
        # and one that does not follow its strokes as before it could.
        data = handler(self)
        if data.get("sequence", ...) is None:
            del data["sequence"]
        if data.get("follow") is False:
            del data["follow"]
        if data.get("balance") is True:  # and one balanced, as before there was a choice
            del data["balance"]
        return data

    def choice(self) -> DesignChoice | None:
        """The windows this state has chosen, and the strokes it follows, or None before a body window
        is chosen (or for a sequence: :meth:`sequence_design`)."""
        if self.global_ is None:
            return None
        follows = self.follow and self.mode == "two-stage"
        return DesignChoice(global_=GlobalChoice(window=self.global_.window, placement=self.global_.placement,
                                                 frames=self.global_.frames),
                            limbs={limb: s.window for limb, s in self.limbs.items()},
                            follow=_followed(self.global_.stroke, self.global_.camera) if follows else None,
                            limbs_follow=_limbs_followed(self.limbs) if follows else {}, balance=self.balance)

    def sequence_design(self) -> SequenceDesign | None:
        """The sequence design this state has applied, with the strokes it follows, or None."""
        if self.sequence is None:
            return None
        return self.sequence.design(self.follow and self.mode == "two-stage", self.balance)


class NewDesign(Strict):
    # Empty: each step names the design from its content until it is renamed.
    name: Annotated[str, Field(max_length=200)] = ""


class Rename(Strict):
    name: Annotated[str, StringConstraints(strip_whitespace=True, min_length=1, max_length=200)]


class NewStep(Strict):
    base_revision: Natural
    label: Annotated[str, Field(max_length=200)] = ""
    state: DesignState


class CameraUpdate(Strict):
    base_revision: Natural
    camera_state: CameraState


class DesignSummary(BaseModel):
    id: int
    name: str
    created: str
    updated: str
    revision: int


class Design(DesignSummary):
    state: DesignState
    can_undo: bool
    can_redo: bool
    # Whether GET /api/designs/{id}/reference has a motion to answer (else it answers 404).
    has_reference: bool
