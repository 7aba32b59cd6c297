"""How far a designed motion is from a reference, three ways.

The paper's measure (eq. 5) is the mean squared difference of Euler angles.
Euler differences exaggerate near gimbal lock (a tiny rotation can flip two
angles by 180°), so beside it we report the mean geodesic angle between the
joints' rotations and the mean distance between the joints' world positions.

>>> errors = motion_errors(design, reference)        # doctest: +SKIP
>>> errors.euler_mse, errors.geodesic_deg, errors.position_m  # doctest: +SKIP
(412.7, 9.8, 0.21)
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.spatial.transform import Rotation

from dualmotion.compose.matching import require_matching
from dualmotion.errors import CompositionError
from dualmotion.motion.euler import euler_degrees
from dualmotion.motion.motion import Motion

# Each error's unit, by the one name the error has everywhere: a MotionErrors
# field, a column of the study's CSV files, a row of `dualmotion eval` and a
# key of its --json (the name ends in the unit, but for the MSE's deg²).
UNITS = {"euler_mse": "deg²", "geodesic_deg": "deg", "position_m": "m"}


@dataclass(frozen=True)
class MotionErrors:
    """The three errors of a motion against a reference (see the functions below)."""

    euler_mse: float  # degrees squared
    geodesic_deg: float  # degrees
    position_m: float  # metres


def motion_errors(motion: Motion, reference: Motion) -> MotionErrors:
    """All three errors of ``motion`` against ``reference``.

    >>> motion_errors(compose(db, design), reference.motion).position_m  # doctest: +SKIP
    """
    return MotionErrors(euler_mse(motion, reference), geodesic_error(motion, reference),
                        position_error(motion, reference))


def euler_mse(motion: Motion, reference: Motion) -> float:
    """The paper's eq. 5: ``1/(T N) Σ_t Σ_i ‖x_i(t) − x'_i(t)‖²`` in degrees².

    ``x_i(t)`` are joint ``i``'s three Euler angles on frame ``t``, read in
    that joint's own channel order (``Skeleton.rotation_order``, intrinsic, as
    BVH writes them; a joint with fewer than three rotation channels gets the
    missing axes appended in X, Y, Z order, and one with none is read as
    ``XYZ``). Each angle difference is wrapped to (−180°, 180°] before
    squaring, so 179° against −179° counts as 2°, not 358°. The squared norm
    is over the three angles; the mean is over all ``T`` frames and all ``N``
    joints, the root's rotation included.

    >>> euler_mse(walk, walk)  # doctest: +SKIP
    0.0
    """
    _check_comparable(motion, reference)
    skeleton = motion.skeleton
    total = 0.0
    for j in range(len(skeleton)):
        order = skeleton.rotation_order(j)
        a = euler_degrees(motion.rotations[:, j], order, "XYZ")
        b = euler_degrees(reference.rotations[:, j], order, "XYZ")
        total += float(np.sum(wrap_degrees(a - b) ** 2))
    return total / (motion.n_frames * len(skeleton))


def geodesic_error(motion: Motion, reference: Motion) -> float:
    """Mean over frames and joints of the angle (degrees, in [0, 180]) of the
    rotation taking each local joint rotation of ``reference`` to ``motion``'s.

    >>> geodesic_error(walk, walk)  # doctest: +SKIP
    0.0
    """
    _check_comparable(motion, reference)
    a = Rotation.from_quat(motion.rotations.reshape(-1, 4))
    b = Rotation.from_quat(reference.rotations.reshape(-1, 4))
    return float(np.degrees(np.mean((b.inv() * a).magnitude())))


def position_error(motion: Motion, reference: Motion) -> float:
    """Mean over frames and joints of the distance (metres) between world joint positions.

    The root's translation is included: where the character goes is part of
    a design (the global stage chooses it), so a body that walks the wrong
    way is a worse design even with a perfect pose.

    >>> position_error(walk, walk)  # doctest: +SKIP
    0.0
    """
    _check_comparable(motion, reference)
    delta = motion.global_positions() - reference.global_positions()
    return float(np.mean(np.linalg.norm(delta, axis=-1)))


def wrap_degrees(angles: np.ndarray) -> np.ndarray:
    """Angles wrapped to (−180°, 180°].

    >>> wrap_degrees(np.array([358.0, -180.0, 180.0, 181.0]))
    array([  -2.,  180.,  180., -179.])
    """
    return 180.0 - np.mod(180.0 - angles, 360.0)


def _check_comparable(motion: Motion, reference: Motion) -> None:
    require_matching(motion, reference,
                     f"compare {motion.name or 'a motion'!r} with {reference.name or 'a reference'!r}")
    if motion.n_frames == 0:
        raise CompositionError(f"cannot compare {motion.name or 'a motion'!r}: it has no frames")
