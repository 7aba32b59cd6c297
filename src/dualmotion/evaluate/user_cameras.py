"""Where a simulated user puts the camera before drawing, in each stage.

Global stage: the user orbits to see the whole motion from the side, the
body's path on the ground and the limb above it:

- target the centre of the bounding box of the centre of mass's ground
  path and the limb's path in the world;
- azimuth side-on to the path's overall direction (from either side, by
  coin flip), give or take ``N(0, 20°)``;
- elevation uniform in 25° to 50°;
- distance such that that box's diagonal (at least 1.5 m, so a nearly
  still body is not blown up) spans 55% to 80% of the view's height.

Local stage (body frame, the camera following the centre of mass): a
three-quarter front view of the chosen limb's side (azimuth ±40°, the head
straight on, a foot more from the side, ±60°, where a step or a kick shows
its reach), give or take ``N(0, 15°)``; elevation uniform in 0° to 25°;
radius such that the limb's farthest point from the centre of mass sits
27% to 40% of the view's height from its centre (as a user zooms in on a
small movement), within 1.5 m to 4 m. Canvas 1280 × 800 pixels, 50° field
of view, as the page's.

>>> camera = global_camera(reference.com, reference.limb_world, np.random.default_rng(0))  # doctest: +SKIP
"""

from __future__ import annotations

import math

import numpy as np

from dualmotion.sketch import Camera, Orbit, local_camera

WIDTH, HEIGHT, FOV_DEG = 1280, 800, 50.0
MIN_EXTENT = 1.5  # metres
LIMB_AZIMUTH = {"left_hand": math.radians(40.0), "right_hand": math.radians(-40.0), "head": 0.0,
                "left_foot": math.radians(60.0), "right_foot": math.radians(-60.0)}


def global_camera(com: np.ndarray, limb: np.ndarray, rng: np.random.Generator) -> Camera:
    """A user's global view of a motion: its centre of mass ``com (L, 3)`` and a limb ``limb (L, 3)``, in the world."""
    ground = com[:, [0, 2]]
    travel = ground[-1] - ground[0]
    seen = np.vstack([com * [1.0, 0.0, 1.0], limb])
    low, high = seen.min(axis=0), seen.max(axis=0)
    side = rng.choice([-1.0, 1.0])
    azimuth = math.atan2(travel[0], travel[1]) + side * math.pi / 2 + rng.normal(0.0, math.radians(20.0))
    elevation = rng.uniform(math.radians(25.0), math.radians(50.0))
    extent = max(float(np.linalg.norm(high - low)), MIN_EXTENT)
    view = Orbit(tuple((low + high) / 2), azimuth, elevation, _distance(extent, rng.uniform(0.55, 0.8)))
    return view.camera(WIDTH, HEIGHT, FOV_DEG)


def user_local_camera(limb: str, path: np.ndarray, rng: np.random.Generator) -> Camera:
    """A user's local view of ``limb`` moving along ``path (L, 3)``, in body-frame coordinates."""
    azimuth = LIMB_AZIMUTH[limb] + rng.normal(0.0, math.radians(15.0))
    elevation = rng.uniform(0.0, math.radians(25.0))
    reach = float(np.linalg.norm(path, axis=1).max())
    radius = min(max(_distance(2 * reach, rng.uniform(0.55, 0.8)), 1.5), 4.0)
    return local_camera(radius, azimuth, elevation, WIDTH, HEIGHT, FOV_DEG)


def _distance(extent: float, fill: float) -> float:
    """How far from its target a camera sees ``extent`` metres as ``fill`` of the view's height."""
    return extent / fill / (2 * math.tan(math.radians(FOV_DEG) / 2))
