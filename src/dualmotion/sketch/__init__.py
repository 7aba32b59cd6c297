"""What the user sketches with: cameras (the views strokes are drawn in), orbits, strokes.

>>> from dualmotion.sketch import Camera, local_camera
>>> camera = Camera.look_at([0, 6, 8], [0, 0, 0], [0, 1, 0], fov_deg=50, width=1280, height=800)
>>> hand_view = local_camera(radius=2.5, azimuth=0.0, elevation=0.2, width=800, height=600)

Retrieval from these strokes is :mod:`dualmotion.retrieval`.
"""

from dualmotion.sketch.camera import Camera
from dualmotion.sketch.orbit import Orbit, local_camera
from dualmotion.sketch.stroke import clean_stroke

__all__ = ["Camera", "Orbit", "clean_stroke", "local_camera"]
