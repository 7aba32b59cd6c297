"""Motion -> DisplayMotion: what the page needs to draw a motion, as JSON.

World positions of every joint, the centre of mass, the heading and the
head's and hands' paths in the body frame, each frame. Numbers are rounded
to 1e-5 (10 µm, far below what a screen shows) so payloads stay small.
"""

from __future__ import annotations

import json

import numpy as np
from fastapi.responses import Response

from dualmotion.database import LIMBS
from dualmotion.motion.body_frame import heading, to_body_frame
from dualmotion.motion.kinematics import forward_kinematics
from dualmotion.motion.mass import centre_of_mass
from dualmotion.motion.motion import Motion
from dualmotion.motion.profile import SkeletonProfile

DECIMALS = 5


def display_motion(motion: Motion, profile: SkeletonProfile) -> dict:
    """The ``DisplayMotion`` JSON of ``motion`` as it stands in the world (place it first).

    >>> d = display_motion(place(db.window_motion(0), placement), profile)  # doctest: +SKIP
    >>> len(d["positions"]), len(d["positions"][0]), len(d["limbs"]["head"])  # doctest: +SKIP
    (100, 31, 100)
    """
    skeleton = motion.skeleton
    positions, world = forward_kinematics(skeleton.parents, motion.translations, motion.rotations)
    com = centre_of_mass(positions, profile)
    yaw = heading(world, profile, skeleton)
    limbs = {limb: to_body_frame(positions[:, getattr(profile, limb)], com, yaw) for limb in LIMBS}
    return {
        "fps": motion.fps,
        "frames": motion.n_frames,
        "names": list(skeleton.names),
        "parents": skeleton.parents.tolist(),
        "positions": _rounded(positions),
        "com": _rounded(com),
        "heading": _rounded(yaw),
        "limbs": {limb: _rounded(path) for limb, path in limbs.items()},
    }


def display_response(motion: Motion, profile: SkeletonProfile) -> Response:
    """:func:`display_motion` as a JSON response, serialised once (no re-validation of every number)."""
    return Response(json.dumps(display_motion(motion, profile), separators=(",", ":")),
                    media_type="application/json")


def _rounded(values: np.ndarray) -> list:
    # +0.0 turns the -0.0 that rounding leaves into 0.0: shorter and tidier JSON.
    return (np.round(values, DECIMALS) + 0.0).tolist()
