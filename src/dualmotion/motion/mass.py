"""Centre of mass from anthropometric segment tables.

Segment masses and centre-of-mass positions are de Leva (1996), "Adjustments
to Zatsiorsky-Seluyanov's segment inertia parameters", J. Biomech. 29(9),
Table 4, averaged over his female and male columns (a character is either).
Each segment's centre of mass lies on the line between two endpoints, at a
fraction of its length from the first; we place de Leva's endpoints on the
profile's joints:

    segment      de Leva's endpoints     our endpoints       mass % (F / M)  CM % from origin (F / M)
    head+neck    vertex -> C7            vertex* -> neck     6.68 / 6.94    58.94 / 59.76
    trunk        C7 -> mid-hip           neck -> mid-hip    42.57 / 43.46   41.51 / 44.86
    upper arm    shoulder -> elbow       shoulder -> elbow   2.55 / 2.71    57.54 / 57.72
    forearm      elbow -> wrist          elbow -> hand       1.38 / 1.62    45.59 / 45.74
    hand         wrist -> 3rd knuckle    at the hand**       0.56 / 0.61
    thigh        hip -> knee             hip -> knee        14.78 / 14.16   36.12 / 40.95
    shank        knee -> malleolus       knee -> ankle       4.81 / 4.33    44.16 / 44.59
    foot         heel -> toe tip         ankle -> toe***     1.29 / 1.37    40.14 / 44.15

(*) Skeletons have no vertex: we put it as far above the head joint as the
head joint is above the neck (the skull base sits about halfway between C7
and the top of the head). (**) No rig marks the knuckles; the hand is 0.6 %
of the body, so its few centimetres do not matter. (***) The ankle stands
in for the heel and the toe joint (ball of the foot) for the tip, which
puts the foot's centre of mass a few centimetres in front of the ankle, as
in the table.

Every segment centre is a fixed linear combination of joints, so the whole
body's is one weight per joint: ``com = positions @ weights``.
"""

from __future__ import annotations

import numpy as np

from dualmotion.motion.profile import SkeletonProfile

# segment: (origin, other, mass % female, male, CM % of length from origin female, male).
# An endpoint is {role: weight}; the weights of one endpoint sum to 1.
DE_LEVA_1996 = {
    "head": ({"head": 2.0, "neck": -1.0}, {"neck": 1.0}, 6.68, 6.94, 58.94, 59.76),
    "trunk": ({"neck": 1.0}, {"left_hip": 0.5, "right_hip": 0.5}, 42.57, 43.46, 41.51, 44.86),
    **{f"{side}_{segment}": ({f"{side}_{a}": 1.0}, {f"{side}_{b}": 1.0}, *values)
       for side in ("left", "right")
       for segment, a, b, values in (
           ("upper_arm", "shoulder", "elbow", (2.55, 2.71, 57.54, 57.72)),
           ("forearm", "elbow", "hand", (1.38, 1.62, 45.59, 45.74)),
           ("hand", "hand", "hand", (0.56, 0.61, 0.0, 0.0)),
           ("thigh", "hip", "knee", (14.78, 14.16, 36.12, 40.95)),
           ("shank", "knee", "ankle", (4.81, 4.33, 44.16, 44.59)),
           ("foot", "ankle", "toe", (1.29, 1.37, 40.14, 44.15)),
       )},
}


def mass_weights(profile: SkeletonProfile) -> np.ndarray:
    """Per-joint weights ``(J,)`` summing to 1 whose weighted sum of joint
    positions is the centre of mass.

    >>> w = mass_weights(profile)                                   # doctest: +SKIP
    >>> np.allclose(positions @ w, centre_of_mass(positions, profile))  # doctest: +SKIP
    True
    """
    weights = np.zeros(len(profile.skeleton))
    for origin, other, mass_f, mass_m, cm_f, cm_m in DE_LEVA_1996.values():
        mass, along = (mass_f + mass_m) / 2, (cm_f + cm_m) / 200
        for end, share in ((origin, 1 - along), (other, along)):
            for role, w in end.items():
                weights[profile.joint(role)] += mass * share * w
    return weights / weights.sum()


def centre_of_mass(positions: np.ndarray, profile: SkeletonProfile) -> np.ndarray:
    """World centre of mass ``(F, 3)`` of joint positions ``(F, J, 3)``.

    >>> com = centre_of_mass(motion.global_positions(), detect_profile(motion.skeleton))  # doctest: +SKIP
    """
    return np.einsum("...jd,j->...d", positions, mass_weights(profile))
