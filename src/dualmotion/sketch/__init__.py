"""Sketch retrieval: cameras, strokes, exact top-k Fréchet search, the global and local stages.

>>> from dualmotion.sketch import Camera, query_global, query_local
>>> camera = Camera.look_at([0, 6, 8], [0, 0, 0], [0, 1, 0], fov_deg=50, width=1280, height=800)
>>> matches = query_global(db, points_px, camera, space="screen", k=5)  # doctest: +SKIP
>>> matches[0].to_json()["window"]                                     # doctest: +SKIP
'02_01@40'
"""

from dualmotion.sketch.camera import Camera
from dualmotion.sketch.frechet import frechet
from dualmotion.sketch.match import Match
from dualmotion.sketch.orbit import Orbit, local_camera
from dualmotion.sketch.retrieve import query_global, query_local, query_one_stage_limb

__all__ = ["Camera", "Match", "Orbit", "frechet", "local_camera", "query_global", "query_local",
           "query_one_stage_limb"]
