"""The character before the first stroke: a real pose of the database, standing relaxed.

The page shows it at the origin, where the first-run hint says "draw where
the character should go", so it should look like someone waiting to be told
where to go: upright, still, arms down, turned toward the viewer. Among the
most upright tenth of windows (head highest above the centre of mass), the
first frame of the stillest window (least centre-of-mass travel plus head
and hand movement in the body frame, per frame) whose hands hang down and that faces
the page's default camera. A database with no such window still gets a
standing person: arms down counts before facing, facing before stillness.

>>> db.window_ids[rest_window(db)]                # doctest: +SKIP
'16_02@0'
>>> standing = db.window_motion(rest_window(db)).window(0, 1)  # doctest: +SKIP
"""

from __future__ import annotations

from functools import cache

import numpy as np

from dualmotion.database import LIMBS, Database
from dualmotion.motion.body_paths import path_lengths
from dualmotion.motion.kinematics import forward_kinematics
from dualmotion.motion.mass import centre_of_mass
from dualmotion.motion.profile import SkeletonProfile

# The share of windows, by head height, counted as upright.
UPRIGHT_SHARE = 0.1
# The page's default global camera (web/js/global_camera.js) looks at (0, 0.5, 1) from
# azimuth 0.55, elevation 0.7, distance 7.5; seen from the origin its eye lies at this
# heading (yaw about +Y, 0 facing +Z): a character with this heading faces it.
_EYE_X, _EYE_Z = 7.5 * np.cos(0.7) * np.sin(0.55), 1 + 7.5 * np.cos(0.7) * np.cos(0.55)
CAMERA_HEADING = float(np.arctan2(_EYE_X, _EYE_Z))  # about 0.47 rad
# How far from that heading still counts as facing the camera.
FACING_TOLERANCE = np.radians(30)


def hand_centres(positions: np.ndarray, profile: SkeletonProfile) -> np.ndarray:
    """``(F, 2, 3)`` left and right hand in frames ``(F, J, 3)``: the mean of the hand joint
    and the joints below it.

    The profile's hand joint is the wrist, which hangs at the height of the hip
    joints when the arms are down (CMU), so the wrist alone would never count
    as "below the hips"; the hand's own joints (palm, fingers) do.
    """
    skeleton = profile.skeleton
    return np.stack([positions[:, skeleton.descendants(profile.joint(f"{side}_hand"))].mean(axis=1)
                     for side in ("left", "right")], axis=1)


def arms_down(positions: np.ndarray, com: np.ndarray, profile: SkeletonProfile) -> np.ndarray:
    """``(F,)`` whether both hands are lower than both hip joints and than the centre of mass."""
    hips = positions[:, [profile.joint("left_hip"), profile.joint("right_hip")], 1].min(axis=1)
    return hand_centres(positions, profile)[..., 1].max(axis=1) < np.minimum(hips, com[:, 1])


def first_frames_arms_down(db: Database, windows: np.ndarray) -> np.ndarray:
    """``arms_down`` of each window's first frame: one forward-kinematics pass per skeleton."""
    clips = db.window_clip[windows]
    skeleton_of = np.array([db.clips[int(c)].skeleton for c in clips])
    down = np.zeros(len(windows), bool)
    for s in np.unique(skeleton_of):
        mine = skeleton_of == s
        frames = [db.clip_motion(int(c), int(f), int(f) + 1) for c, f in zip(clips[mine], db.window_start[windows[mine]])]
        skeleton, profile = db.skeletons[s], db.profiles[s]
        positions, _ = forward_kinematics(skeleton.parents, np.concatenate([m.translations for m in frames]),
                                          np.concatenate([m.rotations for m in frames]))
        down[mine] = arms_down(positions, centre_of_mass(positions, profile), profile)
    return down


@cache  # a scan of every window (~0.15 s); a database never changes once open
def rest_window(db: Database) -> int:
    """The index of the window whose first frame stands upright, still, arms down, facing the camera."""
    movement = path_lengths(db.global_trajectories())
    for limb in LIMBS:
        movement = movement + path_lengths(db.limb_trajectories(limb))
    movement = movement / db.window_frames  # per frame: a short clip's window is not stiller for being short
    first = db.window_rows()[:, 0]
    head_height = db.limbs[first, LIMBS.index("head"), 1]
    upright = np.flatnonzero(head_height >= np.quantile(head_height, 1 - UPRIGHT_SHARE))
    down = first_frames_arms_down(db, upright)
    turn = np.angle(np.exp(1j * (db.heading[first[upright]] - CAMERA_HEADING)))
    facing = np.abs(turn) <= FACING_TOLERANCE
    # lexsort: the last key is the primary one.
    return int(upright[np.lexsort((movement[upright], ~facing, ~down))[0]])
