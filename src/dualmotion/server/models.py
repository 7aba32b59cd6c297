"""The HTTP API's request and response shapes (ARCHITECTURE.md, "HTTP API").

Every field is bounded so that a request which passes validation cannot
make the engine overflow, allocate without limit or store garbage: finite
numbers in sane ranges, bounded list lengths, enums for names. Unknown
fields are refused so that a misspelt key is an error, not a silent default.
Numbers and booleans are strict: a number field takes JSON numbers only (an
integer too where a float belongs: JavaScript writes 0.0 as 0), never ``true``
or ``"1"``, which pydantic's lax mode would quietly turn into 1.0.
"""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import AfterValidator, BaseModel, ConfigDict, Field, model_validator

from dualmotion.database import LIMBS
from dualmotion.sketch.camera import FAR_PIXELS
from dualmotion.retrieval.timing import TIME_SCALES
from dualmotion.retrieval.words import MAX_WORD_LENGTH, MAX_WORDS
from dualmotion.sketch.stroke import MAX_STROKE_POINTS

MAX_MATCHES = 50
# Segments in one sequence design: a design is at most a minute long, and a segment at least a third of a second.
MAX_SEGMENTS = 200

Limb = Literal[LIMBS]
Space = Literal["screen", "ground"]
Mode = Literal["two-stage", "one-stage"]
Stage = Literal["global", "local"]

# Shadow polylines are clipped to FAR_PIXELS, so what a query returns can be stored again.
Pixel = Annotated[float, Field(strict=True, allow_inf_nan=False, ge=-FAR_PIXELS, le=FAR_PIXELS)]
Metres = Annotated[float, Field(strict=True, allow_inf_nan=False, ge=-1e4, le=1e4)]
Point = tuple[Pixel, Pixel]
Stroke = Annotated[list[Point], Field(max_length=MAX_STROKE_POINTS)]
QueryStroke = Annotated[list[Point], Field(min_length=1, max_length=MAX_STROKE_POINTS)]
# Seconds, one per stroke point, strictly increasing (checked with the points: the error names the index).
Times = Annotated[list[Annotated[float, Field(strict=True, allow_inf_nan=False, ge=-1e9, le=1e9)]],
                  Field(max_length=MAX_STROKE_POINTS)]
# A state's stroke keeps its times when it has them, and is answered without the key when not (as
# designs were before strokes had times).
KeptTimes = Annotated[Times | None, Field(exclude_if=lambda times: times is None)]
Words = Annotated[list[Annotated[str, Field(min_length=1, max_length=MAX_WORD_LENGTH)]],
                  Field(min_length=1, max_length=MAX_WORDS)]
Speed = Annotated[float, Field(strict=True, allow_inf_nan=False, ge=0, le=1e4)]
WindowId = Annotated[str, Field(min_length=1, max_length=200, examples=["02_01@40"])]
Rank = Annotated[int, Field(strict=True, ge=1, le=MAX_MATCHES)]
Natural = Annotated[int, Field(strict=True, ge=0)]  # a frame or a revision


class Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", populate_by_name=True)


class Camera(Strict):
    """A three.js view-projection matrix (``Matrix4.elements``, column-major) and the canvas size."""

    view_projection: Annotated[list[Annotated[float, Field(strict=True, allow_inf_nan=False, ge=-1e9, le=1e9)]],
                               Field(min_length=16, max_length=16)]
    width: Annotated[int, Field(strict=True, ge=1, le=16384)]
    height: Annotated[int, Field(strict=True, ge=1, le=16384)]


def _on_ground(translation: tuple[float, float, float]) -> tuple[float, float, float]:
    if translation[1] != 0:
        raise ValueError("translation[1] must be 0: a placement moves the character on the ground")
    return translation


class Placement(Strict):
    """Turn the normalised window by ``yaw`` about +Y around the origin, then move it by ``translation``."""

    translation: Annotated[tuple[Metres, Metres, Metres], AfterValidator(_on_ground)] = (0.0, 0.0, 0.0)
    yaw: Annotated[float, Field(strict=True, allow_inf_nan=False, ge=-1e3, le=1e3)] = 0.0


class Match(Strict):
    """One retrieved window (``Match.to_json()``); ``path`` is a limb's in its camera's frame (the body
    frame for a local query, the world for a one-stage one), for drawing its shadow under any camera."""

    window: WindowId
    clip: Annotated[str, Field(max_length=200)]
    description: Annotated[str, Field(max_length=1000)] = ""
    start: Natural
    # How long its motion is (designs saved before matches carried it have none).
    frames: Natural | None = None
    distance: Annotated[float, Field(strict=True, allow_inf_nan=False, ge=0)]
    polyline: Stroke
    placement: Placement | None = None
    path: Annotated[list[tuple[Metres, Metres, Metres]], Field(max_length=MAX_STROKE_POINTS)] | None = None
    # Its pace in m/s (matches saved before strokes had times have none, and are answered so).
    speed: Annotated[Speed | None, Field(exclude_if=lambda speed: speed is None)] = None


Matches = Annotated[list[Match], Field(max_length=MAX_MATCHES)]


class StrokeQuery(Strict):
    """What every query has: the stroke in canvas pixels, the camera it was drawn with, how many matches;
    optionally when each point was drawn, and words its clips' descriptions must have."""

    points: QueryStroke
    camera: Camera
    k: Rank = 5
    partial: bool = Field(False, strict=True, description="match the stroke against the best prefix of each path")
    times: Times | None = Field(None, description="seconds, one per point, strictly increasing: the pace the "
                                                  "stroke was drawn at, which the matches then follow")
    time_scale: Annotated[float, Field(strict=True, allow_inf_nan=False, ge=TIME_SCALES[0], le=TIME_SCALES[1])] = \
        Field(1.0, description="times are multiplied by this (2: the character moves half as fast as drawn)")
    words: Words | None = Field(None, description="only clips whose description has one of these words, "
                                                  "e.g. [\"walk\"] (any case; \"walk\" matches \"walking\")")


class GlobalQuery(StrokeQuery):
    space: Space = "screen"


# A body's frames, when a timed stroke's match keeps only its window's first ones (left out: all of them).
BodyFrames = Annotated[int | None, Field(strict=True, ge=2, le=100_000, exclude_if=lambda frames: frames is None,
                                         description="the window's first frames the body keeps (a timed "
                                                     "stroke's match: as long as the pen drew); all if left out")]


class GlobalChoice(Strict):
    window: WindowId
    placement: Placement = Placement()
    frames: BodyFrames = None


class FollowStroke(Strict):
    """A stroke to follow as it was drawn: canvas pixels and the camera (a limb's: the local camera,
    in the body frame)."""

    points: QueryStroke
    camera: Camera


class SpanFollowStroke(FollowStroke):
    """A limb's stroke to follow over a sequence design, drawn for design frames ``span``
    ``[first, stop)`` (left out: the frames its pieces cover, or all)."""

    span: tuple[Natural, Natural] | None = None


FOLLOW_HELP = ("bend the motion onto this stroke, the path as drawn (its centre of mass then walks on the "
               "line, planted feet pinned, limbs kept: compose.follow)")
LIMBS_FOLLOW_HELP = "pin each of these limbs' ends to its stroke, drawn in the local camera (compose.follow_limb)"


BALANCE_HELP = "balance the composite after grafting (compose.balance); false leaves it as grafted"


class DesignChoice(Strict):
    """Which body window, placed where, which window each limb comes from, and the strokes it follows."""

    global_: GlobalChoice = Field(alias="global")
    limbs: dict[Limb, WindowId] = {}
    follow: FollowStroke | None = Field(None, description=FOLLOW_HELP)
    limbs_follow: dict[Limb, FollowStroke] = Field({}, description=LIMBS_FOLLOW_HELP)
    balance: bool = Field(True, strict=True, description=BALANCE_HELP)


DESIGN_HELP = ("the design the limb will be grafted onto: each window is matched as it will move once grafted "
               "(its own choice for this limb is ignored); without it, each window on its own clip's torso")


class LocalQuery(StrokeQuery):
    limb: Limb
    design: DesignChoice | None = Field(None, description=DESIGN_HELP)


class OneStageLimbQuery(StrokeQuery):
    limb: Limb
    placement: Placement | None = Field(None, description="where the body is (not needed with a design)")
    design: DesignChoice | None = Field(None, description=DESIGN_HELP + "; its placement places the body")

    @model_validator(mode="after")
    def _placed(self):
        if self.placement is None and self.design is None:
            raise ValueError("give the body's placement, or the design")
        return self


class LeftOut(BaseModel):
    windows: int
    reason: str


class QueryResult(BaseModel):
    matches: list[Match]
    elapsed_ms: float
    left_out: LeftOut = Field(description="windows the query could not consider (a design's body they "
                                          "cannot be grafted onto), and why")


class Segment(Strict):
    """Frames ``start:stop`` (database rate, ``stop`` exclusive) of clip ``clip``, placed by ``placement``."""

    clip: Annotated[str, Field(min_length=1, max_length=200, examples=["16_15"])]
    start: Natural
    stop: Natural
    placement: Placement = Placement()


class Piece(Strict):
    """Window ``window``'s limb grafted onto design frames ``at`` .. ``at + frames - 1`` (``frames``
    left out: the whole window, cut at the design's end)."""

    window: WindowId
    at: Natural
    frames: Annotated[int, Field(strict=True, ge=1)] | None = None


Segments = Annotated[list[Segment], Field(min_length=1, max_length=MAX_SEGMENTS)]


class SequenceDesign(Strict):
    """Clip segments, each joined to the one before (what ``POST /api/query/sequence`` returns, less
    its cost and shadow), and per limb its pieces in order of time, not overlapping
    (``compose.pieces``: junctions blended by inertialization)."""

    segments: Segments
    limbs: dict[Limb, Annotated[list[Piece], Field(max_length=MAX_SEGMENTS)]] = {}
    follow: FollowStroke | None = Field(None, description=FOLLOW_HELP)
    limbs_follow: dict[Limb, SpanFollowStroke] = Field({}, description=LIMBS_FOLLOW_HELP)
    balance: bool = Field(True, strict=True, description=BALANCE_HELP)


class SequenceMatch(BaseModel):
    segments: list[Segment]
    distance: float
    polyline: list[Point]
    speeds: list[float] = Field([], exclude_if=lambda speeds: not speeds,
                                description="each segment's pace: its centre of mass's mean ground speed, m/s")
    bound: float | None = Field(description="metres: no sequence outside the parts' candidates costs less "
                                            "(null: every window was a candidate)")
    exact: bool = Field(description="provably among the exact best sequences for the stroke's parts")


class LimbSequenceMatch(SequenceMatch):
    """Pieces of a limb over a span of a sequence design; its ``segments`` and ``limbs`` are the whole
    design with them (``retrieval.limb_sequence``)."""

    limbs: dict[Limb, list[Piece]]
    limb: Limb
    pieces: list[Piece] = Field(description="the new pieces, one per part of the span")
    span: tuple[int, int] = Field(description="design frames [first, stop) the pieces cover")
    path: list[tuple[float, float, float]] = Field(description="the composite's limb over the span, body frame, metres")
    bound: float | None = Field(description="pixels: no sequence outside the parts' candidates costs less "
                                            "(null: every window was a candidate)")


class SequenceResult(BaseModel):
    sequences: list[Annotated[LimbSequenceMatch | SequenceMatch, Field(union_mode="left_to_right")]]
    elapsed_ms: float


class SequenceQuery(StrokeQuery):
    """A long stroke of the centre of mass on the ground; or, with ``limb`` and ``design``, a limb's
    stroke under a local camera over ``span`` of that sequence design."""

    limb: Limb | None = Field(None, description="match this limb's pieces over the design instead of segments")
    design: SequenceDesign | None = Field(None, description="with limb: the sequence design the limb is grafted onto")
    span: tuple[Natural, Natural] | None = Field(None, description="with limb: design frames [first, stop) "
                                                                   "(default: the whole design)")

    @model_validator(mode="after")
    def _limb_needs_design(self):
        if (self.limb is None) != (self.design is None):
            raise ValueError("a limb sequence query needs both limb and design")
        if self.limb is None and self.span is not None:
            raise ValueError("span is for a limb sequence query (with limb and design)")
        if self.limb is not None and self.partial:
            raise ValueError("partial matching is not available for a limb sequence query: send the stroke "
                             "drawn so far with partial false, it is matched over the whole span")
        return self


class SegmentQuery(Strict):
    """Other segments for segment ``index`` of a sequence, the rest kept; shadows under ``camera``."""

    segments: Segments
    index: Natural
    camera: Camera
    k: Rank = 5
    words: Words | None = Field(None, description="only clips whose description has one of these words")

    @model_validator(mode="after")
    def _index_exists(self):
        if self.index >= len(self.segments):
            raise ValueError(f"index {self.index} is past the last segment ({len(self.segments) - 1})")
        return self


class ExtendQuery(StrokeQuery):
    """A stroke drawn on from the end of ``segments``: the sequences that go on along it."""

    segments: Segments


class Info(BaseModel):
    clips: int
    windows: int
    frames: int
    fps: float
    window_length: int
    skeletons: int
    limbs: list[Limb]


# A list of three rather than a tuple: a tuple's schema (prefixItems) is one
# that schemathesis' response checks mistranslate, and this says the same.
Vec3 = Annotated[list[float], Field(min_length=3, max_length=3)]


class Bend(BaseModel):
    """How far a motion was bent onto its follow stroke (``compose.follow.Bend``)."""

    off: float = Field(description="metres: the farthest its path was left from the stroke where the bend was "
                                   "eased (0: it follows it)")
    stretch: float = Field(description="how much longer its path was made")
    asked_stretch: float = Field(description="how much longer the stroke asked for")
    full: bool = Field(description="it follows the whole stroke")
    message: str = Field(description="what was left undone, in words ('' when nothing was)")


class DisplayMotion(BaseModel):
    """A motion ready to draw: world positions (placement applied) and body-frame limb paths; for a
    design that follows a stroke, how far it was bent (``follow``)."""

    fps: float
    frames: int
    names: list[str]
    parents: list[int]
    positions: list[list[Vec3]] = Field(description="[frame][joint] world position, metres")
    com: list[Vec3] = Field(description="[frame] world centre of mass")
    heading: list[float] = Field(description="[frame] yaw about +Y, 0 facing +Z")
    limbs: dict[Limb, list[Vec3]] = Field(description="[frame] body-frame position of each limb's end")
    follow: Bend | None = Field(None, description="with a follow stroke: how far the motion was bent onto it")
