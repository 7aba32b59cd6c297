"""The two stages' cameras: orbiting a point on the ground, or the centre of mass in the body frame.

The global view orbits, pans and zooms around a target on the ground; the
local view sits on a sphere of adjustable radius around the centre of mass,
in body-frame coordinates (origin at the centre of mass, facing +Z), which is
the frame local strokes are matched in.

>>> view = Orbit(target=(0.0, 0.0, 0.0), azimuth=0.0, elevation=0.6, distance=8.0)
>>> camera = view.orbit(0.3, 0.0).pan(1.0, 0.0).zoom(2.0).camera(1280, 800)
>>> camera.width
1280.0
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from dualmotion.errors import CameraError
from dualmotion.sketch.camera import Camera

# Short of the poles, where "up" and the view direction would coincide.
MAX_ELEVATION = math.radians(89.0)


@dataclass(frozen=True)
class Orbit:
    """An eye ``distance`` from ``target``: ``azimuth`` radians about +Y (0 puts the eye on
    the target's +Z side, looking toward -Z), ``elevation`` radians above its horizontal plane."""

    target: tuple[float, float, float]
    azimuth: float
    elevation: float
    distance: float

    def __post_init__(self):
        if not (0 < self.distance < math.inf):
            raise CameraError(f"an orbit's distance must be positive, got {self.distance!r}")
        if not all(map(math.isfinite, (*self.target, self.azimuth, self.elevation))):
            raise CameraError("an orbit's target and angles must be finite")
        object.__setattr__(self, "elevation", min(max(self.elevation, -MAX_ELEVATION), MAX_ELEVATION))

    def eye(self) -> np.ndarray:
        """Where the camera is."""
        flat = math.cos(self.elevation) * self.distance
        return np.asarray(self.target, float) + [flat * math.sin(self.azimuth),
                                                 self.distance * math.sin(self.elevation),
                                                 flat * math.cos(self.azimuth)]

    def orbit(self, d_azimuth: float, d_elevation: float) -> Orbit:
        """Swing the eye around the target (elevation stays short of the poles)."""
        return replace(self, azimuth=self.azimuth + d_azimuth, elevation=self.elevation + d_elevation)

    def pan(self, right: float, forward: float) -> Orbit:
        """Slide the target (and the eye with it) along its horizontal plane, in metres
        to the view's right and away from the eye."""
        s, c = math.sin(self.azimuth), math.cos(self.azimuth)
        x, y, z = self.target
        return replace(self, target=(x + right * c - forward * s, y, z - right * s - forward * c))

    def zoom(self, factor: float) -> Orbit:
        """Move the eye ``factor`` times closer (below 1: farther)."""
        if not (0 < factor < math.inf):
            raise CameraError(f"a zoom factor must be positive, got {factor!r}")
        return replace(self, distance=self.distance / factor)

    def camera(self, width: float, height: float, fov_deg: float = 50.0) -> Camera:
        """The perspective camera at :meth:`eye` looking at the target, +Y up."""
        return Camera.look_at(self.eye(), self.target, (0.0, 1.0, 0.0), fov_deg, width, height)


def local_camera(radius: float, azimuth: float, elevation: float, width: float, height: float,
                 fov_deg: float = 50.0) -> Camera:
    """The local stage's camera: ``radius`` metres from the centre of mass, in the body frame
    (azimuth 0 looks at the character's front).

    >>> local_camera(2.5, 0.0, 0.2, 800, 600).width
    800.0
    """
    return Orbit((0.0, 0.0, 0.0), azimuth, elevation, radius).camera(width, height, fov_deg)
