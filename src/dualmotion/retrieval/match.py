"""One retrieval result: which window, how close, where to draw its shadow, how it is placed."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True, eq=False)
class Match:
    """A window retrieved for a stroke.

    ``description`` is its clip's (``''`` when the database has none);
    ``frames`` how long its motion is (a window's, all of a shorter clip's, or for a timed global
    query the first frames it keeps: :mod:`~dualmotion.retrieval.trim`);
    ``distance`` the Fréchet distance to the stroke (pixels, or metres for
    a ground-space query); ``polyline (P, 2)`` the placed candidate's frames
    in the stroke's canvas pixels, for drawing its shadow (points behind the
    eye left out); ``placement`` ``{"translation": [x, 0, z], "yaw": radians}``
    for the global stage and the one-stage baseline, None for a limb;
    ``path (L, 3)`` a limb's frames in the frame its query's camera takes
    (metres: the body frame for a local query, the world for a one-stage
    query about a design), for drawing its shadow under any camera; None for
    the global stage and a one-stage query without a design; ``speed`` its
    pace, the mean speed (m/s) along the path its shadow traces (the centre of
    mass on the ground, or the limb).

    >>> match.to_json()["window"]  # doctest: +SKIP
    '02_01@40'
    """

    window: str
    clip: str
    description: str
    start: int
    frames: int
    distance: float
    polyline: np.ndarray
    placement: dict | None
    path: np.ndarray | None = None
    speed: float = 0.0

    def to_json(self) -> dict:
        """The CLI's and the server's form: plain numbers and lists."""
        return {"window": self.window, "clip": self.clip, "description": self.description, "start": self.start,
                "frames": self.frames, "distance": self.distance, "polyline": self.polyline.tolist(), "placement": self.placement,
                "path": None if self.path is None else np.round(self.path, 6).tolist(), "speed": self.speed}
