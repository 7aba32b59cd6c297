"""Inertialization: remove the pose jump where one motion follows another.

Bollo ("Inertialization: High-Performance Animation Transitions in Gears
of War", GDC 2018) switches to the new motion at once and adds to it the
offset between the old and the new pose, decaying to zero over a short
time. The new motion is untouched after the decay and nothing is ever a
mix of two poses, so fast limbs do not smear as in a cross-fade.

The offset is per joint: local rotations as rotation vectors
(``log(source · target⁻¹)``, shortest arc), local translations as
vectors. It is measured half a frame before ``following`` starts, between
``previous`` moved on by half its last step and ``following`` moved back
by half its first: so the junction frame steps by the mean of the two
velocities, and a junction inside one clip (``following`` continuing
``previous``) is left as it was up to third differences of the capture.
The offset's own velocity is not carried: extrapolating the capture's
velocity, as Bollo does, overshoots where a joint turns back at the
junction (a knee at heel strike, a jittery wrist): on junctions of the
default database, with a fixed-length decay, carrying it turned joints up
to 2.7× their own top speed against 1.4× without, and moved a junction
inside one clip by 3–7 cm against under 1.4 cm. The offset decays along
Bollo's quintic, which falls monotonically and reaches zero with zero
velocity and acceleration, at a pace each joint's own speed allows
(:func:`schedule`).

>>> blended = inertialize(previous, following, 9)             # doctest: +SKIP
>>> blended.n_frames == following.n_frames                    # doctest: +SKIP
True
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit
from scipy.spatial.transform import Rotation

from dualmotion.motion.motion import Motion

PEAK = 20 * 0.25 * 0.75 ** 3  # the steepest fall of decay(), per unit of its length


def decay(frames: np.ndarray, length: np.ndarray) -> np.ndarray:
    """The share of the offset left after ``frames``: 1 at 0, falling to 0 at ``length`` (broadcast).

    Bollo's quintic for an offset without velocity: zero velocity at both ends, zero
    acceleration at the end, steepest (``PEAK / length`` per frame) at a quarter, past
    four fifths of the way down by half-time.

    >>> decay(np.array([0, 5, 10]), 10).round(4).tolist()
    [1.0, 0.1875, 0.0]
    """
    t = np.minimum(frames, length) / length
    return (1 - t) ** 4 * (1 + 4 * t)  # = 1 - 10 t² + 20 t³ - 15 t⁴ + 4 t⁵


def inertialize(previous: Motion, following: Motion, length: int) -> Motion:
    """``following`` with the offset from ``previous``'s pose added to its first frames, decaying.

    Each joint's offset (rotation and translation) decays no faster than over ``length`` frames,
    and slower where the decay would move the joint faster than it moves anywhere in
    ``following`` or in ``previous``'s last ``len(following)`` frames: the decay advances, frame
    by frame, only as far as the room left between the joint's own speed there and that top
    speed allows (:func:`schedule`). A neck that hardly moves takes a large offset slowly, a knee
    takes its offset while it slows down, never while it swings at full speed. ``following``
    is assumed placed already; both have the same joints.
    """
    n = following.n_frames
    if n == 0 or previous.n_frames == 0:
        return following.window(0, n)
    offset = half_past(previous.translations[::-1]) - half_past(following.translations)
    steps = [np.linalg.norm(np.diff(m.translations[-n:], axis=0), axis=-1) for m in (previous, following)]
    translations = following.translations + schedule(offset, *steps, length)[..., None] * offset

    offset = (half_turn_past(previous.rotations[::-1]) * half_turn_past(following.rotations).inv()).as_rotvec()
    steps = [turns(m.rotations[-n:]) for m in (previous, following)]
    correction = Rotation.from_rotvec(schedule(offset, *steps, length)[..., None] * offset)
    rotations = (correction * Rotation.from_quat(following.rotations)).as_quat()
    return Motion(following.skeleton, following.fps, translations, rotations, following.name)


def schedule(offset: np.ndarray, before: np.ndarray, steps: np.ndarray, length: int) -> np.ndarray:
    """Share ``(n, J)`` of each joint's ``offset (J, k)`` left on each of ``following``'s ``n`` frames.

    ``steps (n - 1, J)`` is how far each joint moves from one frame of ``following`` to the next,
    ``before`` the same for the end of ``previous``. The offset moves a joint by ``|offset| ·
    Δshare`` per frame on top of its own step, so the decay's progress per frame is held to
    ``(top - step) / (PEAK |offset|)`` (``top`` the largest step of either): the joint then
    never moves farther in a frame than at its fastest without the offset. Progress is at
    most ``1 / length`` (Bollo's quintic over ``length`` frames) and at least what ends it on
    ``following``'s last frame.

    A joint moving at a fifth of its top speed takes its offset in four frames, the shortest;
    one at its top speed takes all the frames there are:

    >>> before, offset = np.full((4, 1), 0.5), np.array([[1.0, 0.0, 0.0]])
    >>> schedule(offset, before, np.full((9, 1), 0.1), 4)[:, 0].round(2).tolist()
    [1.0, 0.76, 0.37, 0.11, 0.01, 0.0, 0.0, 0.0, 0.0, 0.0]
    >>> schedule(offset, before, np.full((9, 1), 0.5), 4)[:, 0].round(2).tolist()
    [1.0, 0.9, 0.69, 0.46, 0.26, 0.13, 0.05, 0.01, 0.0, 0.0]
    """
    n = len(steps) + 1
    if n == 1:
        return np.ones((1, offset.shape[0]))
    top = np.max(np.concatenate([before, steps]), axis=0, initial=0.0)
    size = np.maximum(np.linalg.norm(offset, axis=-1), 1e-12)
    rate = np.clip((top - steps) / (PEAK * size), 1 / (n - 1), 1 / max(length, 1))
    progress = np.concatenate([np.zeros((1, len(size))), np.cumsum(rate, axis=0)])
    return decay(progress, 1.0)


def turns(rotations: np.ndarray) -> np.ndarray:
    """How far each joint turns from one frame to the next, radians ``(F - 1, J)``: the angle of
    ``q[f + 1] q[f]^-1``, ``2 atan2(|v|, |w|)`` as scipy measures it, from quaternions ``(x, y, z, w)``
    ``(F, J, 4)``, compiled (this runs for every joint at every join, and numpy's temporaries cost
    ten times the arithmetic)."""
    if len(rotations) < 2:
        return np.zeros((0, rotations.shape[1]))
    return _turns(np.ascontiguousarray(rotations, dtype=np.float64))


@njit(cache=True)
def _turns(q):
    out = np.empty((q.shape[0] - 1, q.shape[1]))
    for f in range(q.shape[0] - 1):
        for j in range(q.shape[1]):
            ax, ay, az, aw = q[f, j, 0], q[f, j, 1], q[f, j, 2], q[f, j, 3]
            bx, by, bz, bw = q[f + 1, j, 0], q[f + 1, j, 1], q[f + 1, j, 2], q[f + 1, j, 3]
            # Vector and scalar parts of b * conj(a), scaled back to unit quaternions.
            vx = aw * bx - bw * ax - (by * az - bz * ay)
            vy = aw * by - bw * ay - (bz * ax - bx * az)
            vz = aw * bz - bw * az - (bx * ay - by * ax)
            w = ax * bx + ay * by + az * bz + aw * bw
            norms = math.sqrt((ax * ax + ay * ay + az * az + aw * aw) * (bx * bx + by * by + bz * bz + bw * bw))
            out[f, j] = 2 * math.atan2(math.sqrt(vx * vx + vy * vy + vz * vz) / norms, abs(w) / norms)
    return out


def half_past(frames: np.ndarray) -> np.ndarray:
    """Half a frame before ``frames[0]``, away from ``frames[1]``: ``1.5 f0 - 0.5 f1`` (``f0`` alone if
    there is one frame). Pass a motion's frames reversed for half a frame after its end."""
    return 1.5 * frames[0] - 0.5 * frames[1] if len(frames) > 1 else frames[0]


def half_turn_past(quats: np.ndarray) -> Rotation:
    """:func:`half_past` for rotations ``(F, ..., 4)``: ``q0`` turned on by half the turn from ``q1`` to it."""
    first = Rotation.from_quat(quats[0])
    if len(quats) < 2:
        return first
    return Rotation.from_rotvec(0.5 * (first * Rotation.from_quat(quats[1]).inv()).as_rotvec()) * first
