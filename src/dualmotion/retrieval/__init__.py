"""Retrieval: exact top-k Fréchet search of a stroke over every window, the global and local queries.

>>> from dualmotion.sketch import Camera
>>> from dualmotion.retrieval import query_global, query_local
>>> camera = Camera.look_at([0, 6, 8], [0, 0, 0], [0, 1, 0], fov_deg=50, width=1280, height=800)
>>> matches = query_global(db, points_px, camera, space="screen", k=5)  # doctest: +SKIP
>>> matches[0].to_json()["window"]                                     # doctest: +SKIP
'02_01@40'
"""

from dualmotion.retrieval.frechet import frechet
from dualmotion.retrieval.match import Match
from dualmotion.retrieval.queries import left_out, query_global, query_local, query_one_stage_limb

__all__ = ["Match", "frechet", "left_out", "query_global", "query_local", "query_one_stage_limb"]
