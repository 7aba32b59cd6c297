"""Balance after grafting: the composite stands over its feet as its body did.

Grafting a limb moves the centre of mass (a kick's leg, a punch's arms) and,
for a leg, the support itself; the paper names the result, "unnatural body
balance", as its own limit. This step corrects it kinematically, after the
floor lift, with two controls, each a horizontal vector per frame:

- the **pelvis shift** moves the whole body over the ground (joint 0's
  translation). The body's own legs are held by two-bone IK
  (:mod:`~dualmotion.compose.two_bone_ik`): a planted foot stays where it
  was, and a foot in its swing, after ``RELEASE`` seconds of letting go,
  moves with the pelvis, so that leg turns as it did. A grafted leg moves
  with the pelvis and keeps its donor's rotations. Where a held leg would
  straighten more than it was (or than ``STRAIGHT`` of its length), the
  body is lowered a little, as a person lowers to shift their hips: a knee
  near its full length turns fast for a small move.
- the **trunk lean** turns the spine joints between the root and the neck,
  evenly, moving the upper body's mass and no foot; the chains above (head,
  arms) keep their local rotations.

What it aims at (the model; ARCHITECTURE.md says why this one). The body's
own motion is real capture, so its centre of mass is where a person's is
over those feet, statically and dynamically. Where no leg is grafted the
support is the body's own, and the composite's centre of mass is taken back
to the body's (relative to its root and heading, so a path bent after
grafting carries it along): the pelvis shifts against what the grafted arms
or head moved. Wherever the composite stands on planted foot joints
(:mod:`~dualmotion.compose.support`), its centre of mass may be no farther
outside their hull than the body's was outside its own, and where the body
was inside, or the composite stands on more than one foot while the body
stood on one, it is inside, ``MARGIN`` deep (or as deep as the body was). A
hull of one or two joints (one foot) stands for a foot ``FOOT`` wide. A
correction is shared between the controls as the cheapest pair in
``(shift / SHIFT)² + (lean / LEAN)²``, given what each moves the centre of
mass by over the support: a pelvis that carries a planted grafted foot
moves that part of the support along, and does little.

How it stays smooth and quiet. The controls are planned on a linear model
(the centre of mass moves ``k`` times a pelvis shift, ``k`` below one for
the mass of the held legs; a grafted foot moves with it; a lean moves the
centre of mass by what it asks) for ``PLANS`` rounds, each smoothed by a
Whittaker low-pass (:mod:`~dualmotion.compose.low_pass`) over ``CUTOFF``
seconds (the lean over ``LEAN_CUTOFF``: spines hardly turn in capture) that
follows the frames needing a correction and bridges the others; a pelvis
carrying a planted grafted foot is held still, so the foot slides no more
than it did. The model's error is then measured on the corrected body and
planned away (``CHECKS`` times). Last, no held leg joint and no spine joint
may turn faster than ``TOP`` times its own top speed in the uncorrected
motion: where one does, the correction there is made slower (a stiffer
low-pass) and smaller (by as much as the joint was too fast), for up to
``ROUNDS`` rounds, and what is still too fast then is scaled down as a
whole. A body with nothing to correct is returned as it is.

>>> motion = balanced(lifted_composite, body, profile, own_legs(kept_legs(grafted, frames), fps))  # doctest: +SKIP
"""

from __future__ import annotations

import numpy as np
from scipy.spatial.transform import Rotation

from dualmotion.compose.inertialization import decay, turns
from dualmotion.compose.low_pass import speed_limited, stiffness, whittaker
from dualmotion.compose.placement import place
from dualmotion.compose.support import HEIGHT, SPEED, SUPPORTED, support, support_distance
from dualmotion.compose.two_bone_ik import leg_ik
from dualmotion.motion.body_frame import heading, yaw_rotation
from dualmotion.motion.kinematics import forward_kinematics
from dualmotion.motion.mass import centre_of_mass, mass_weights
from dualmotion.motion.motion import Motion
from dualmotion.motion.profile import SkeletonProfile

SIDES = ("left", "right")
UP = np.array([0.0, 1.0, 0.0])
MARGIN = 0.02  # metres inside the support, at most, where the composite must be inside
FOOT = 0.04  # metres: half a foot's width, around a support of one or two joints
SHIFT = 0.08  # metres of pelvis shift that cost as much as
LEAN = 0.25  # radians of lean, when the two share a correction
MAX_SHIFT = 0.25  # metres the pelvis moves at most
MAX_LEAN = 0.5  # radians the trunk leans at most
RELEASE = 0.2  # seconds over which a held foot is let go into its swing
STRAIGHT = 0.9  # of a held leg's length: straighter than this, or than it was, the body is lowered instead
CUTOFF = 0.3  # seconds: the pelvis shift's low-pass, the half-amplitude period where a correction is needed
LEAN_CUTOFF = 0.6  # seconds: the lean's
FIRM = 30.0  # the weight of a frame that needs a correction, against 1 for following the body's centre of mass
IDLE = 0.01  # the weight that pulls a control back to zero where nothing asks for it
HOLD = 100.0  # how firmly the pelvis stays put while it carries a planted grafted foot
PLANS = 6  # rounds of the linear model
CHECKS = 2  # rounds that measure the model's error on the corrected body and plan again
CLOSE = 1e-3  # metres: a model this near, or a plan that moves this little, is done
TOP = 1.1  # times a joint's own top speed that the correction may turn it
MAX_SPEED = 0.5  # metres per second the pelvis shift moves at most, over the body's own motion
ROUNDS = 8  # rounds of slowing and shrinking the correction where a joint turns too fast
STIFFER = 3.0  # how much stiffer the low-pass gets there, each round
SHRINK = 0.6  # and how much smaller the correction, at most, each round
NOTHING = 1e-9  # metres: controls below this correct nothing (a body alone, rounding apart)


def balanced(motion: Motion, body: Motion, profile: SkeletonProfile, own: np.ndarray) -> Motion:
    """``motion`` (a composite, floor lift included) with its pelvis shifted and its trunk leant so that it
    stands over its feet as ``body`` (the same frames before grafting) did (module docstring).

    ``own (F, 2)`` says, per frame, how much each leg (left, right) is the body's own (:func:`own_legs`):
    1 where it is (IK holds it), 0 where it is grafted (it moves with the pelvis, its donor's rotations
    kept), in between where a graft blends in. Both motions move ``profile``'s skeleton at one rate.

    >>> own = own_legs(kept_legs({"left_foot": [(0, motion.n_frames)]}, motion.n_frames), motion.fps)  # doctest: +SKIP
    >>> fixed = balanced(motion, body, profile, own)                                                # doctest: +SKIP
    >>> np.array_equal(fixed.rotations[:, profile.chain("left_foot")], motion.rotations[:, profile.chain("left_foot")])  # doctest: +SKIP
    True
    """
    if motion.n_frames < 3:
        return motion
    # Where a design stands must not change how it balances, but floats a few metres away round
    # otherwise, and the plan's thresholds (contacts, a joint too fast) can tip on the last bit: work
    # with the body's first frame at the origin, facing +Z, and put the result back.
    there = _standing(body, profile)
    here = {"translation": list(-yaw_rotation(-there["yaw"]).apply(there["translation"])), "yaw": -there["yaw"]}
    fixed = _balanced(place(motion, here), place(body, here), profile, own)
    return motion if fixed is None else place(fixed, there)


def _standing(body: Motion, profile: SkeletonProfile) -> dict:
    """The placement of ``body``'s first frame: its root on the ground, its heading."""
    first = body.window(0, 1)
    positions, world = forward_kinematics(first.skeleton.parents, first.translations, first.rotations)
    root = positions[0, profile.root]
    return {"translation": [float(root[0]), 0.0, float(root[2])], "yaw": float(heading(world, profile)[0])}


def _balanced(motion: Motion, body: Motion, profile: SkeletonProfile, own: np.ndarray) -> Motion | None:
    """:func:`balanced` where the body stands (None: nothing to correct)."""
    positions, world = forward_kinematics(motion.skeleton.parents, motion.translations, motion.rotations)
    held = own * _held(positions, profile, motion.fps)
    plan = _Plan(positions, world, body, profile, own, held)
    shift, lean = plan.controls()
    if max(np.abs(shift).max(), np.abs(lean).max()) < NOTHING:
        return None
    legs = [tuple(profile.joint(f"{side}_{role}") for role in ("hip", "knee", "ankle")) for side in SIDES]
    feet_of = [_feet(profile, side) for side in SIDES]

    def apply(shift: np.ndarray, lean: np.ndarray) -> Motion:
        turn = np.cross(UP, _lift(lean)) / (plan.lean_gain[:, None] * max(len(plan.spine), 1))
        return _applied(motion, positions, world, legs, feet_of, held, shift, plan.spine_frames, turn)

    result = apply(shift, lean)
    for _ in range(CHECKS):
        if plan.corrected(result, shift, lean) < CLOSE:
            break
        shift, lean = plan.controls(shift, lean)
        result = apply(shift, lean)

    own_speed = turns(motion.rotations)
    top = TOP * own_speed.max(axis=0, initial=0.0)
    joints = ([j for side, leg in enumerate(legs) if held[:, side].any() for j in leg], plan.spine)
    n, reach = motion.n_frames, round(CUTOFF * motion.fps)
    stiff, share = [np.ones(n - 2), np.ones(n - 2)], [np.ones(n), np.ones(n)]
    for _ in range(ROUNDS):
        speeds = turns(result.rotations)
        fast = [_too_fast(speeds, own_speed, top, group) for group in joints]
        if not any(f.any() for f in fast):
            return result
        for group, f in enumerate(fast):
            if f.any():  # slower around it, and smaller by as much as the joint turned too fast
                stiff[group][_around(f, reach)[1:-1]] *= STIFFER
                for t, factor in zip(*_shrink(speeds, own_speed, top, joints[group], f)):
                    share[group][max(t - reach, 0):t + reach + 2] *= max(factor, SHRINK)
        shift, lean = (c * _smooth_share(s, motion.fps)[:, None] for c, s in zip(plan.smoothed(stiff), share))
        shift = speed_limited(shift, MAX_SPEED / motion.fps)
        result = apply(shift, lean)
    scale = _scale(lambda s: apply(s * shift, s * lean), own_speed, top, joints)
    return result if scale == 1.0 else apply(scale * shift, scale * lean)


def own_legs(kept: np.ndarray, fps: float) -> np.ndarray:
    """``(F, 2)``: how much each leg (left, right) is the body's own on each frame, from where it is grafted
    (``kept (F, 2)``, :func:`~dualmotion.compose.follow.kept_legs`): 0 there, rising back to 1 over
    ``RELEASE`` seconds on either side, so a held foot is let go and taken back smoothly.

    >>> own_legs(np.array([[0, 0], [0, 0], [0, 0], [1, 0], [1, 0], [1, 0]], bool), 10.0)[:, 0].round(3).tolist()
    [1.0, 1.0, 0.812, 0.0, 0.0, 0.0]
    """
    return 1.0 - np.stack([_nearness(side, RELEASE * fps) for side in np.asarray(kept, bool).T], axis=1)


def _nearness(marked: np.ndarray, length: float) -> np.ndarray:
    """``(F,)``: 1 on the ``marked`` frames, falling to 0 over ``length`` frames away from them along Bollo's
    quintic (:func:`~dualmotion.compose.inertialization.decay`); 0 everywhere when none is marked."""
    at = np.flatnonzero(marked)
    if not len(at):
        return np.zeros(len(marked))
    frames = np.arange(len(marked))
    after = np.minimum(np.searchsorted(at, frames), len(at) - 1)
    gap = np.minimum(np.abs(frames - at[after]), np.abs(frames - at[np.maximum(after - 1, 0)]))
    return decay(gap, max(length, 1.0))


class _Plan:
    """The controls on the linear model (module docstring): what each frame needs, and the smooth curves."""

    def __init__(self, positions, world, body: Motion, profile: SkeletonProfile, own, held):
        self.profile, self.fps = profile, body.fps
        body_positions, body_world = forward_kinematics(body.skeleton.parents, body.translations, body.rotations)
        root = profile.root
        points, planted, com = support(body_positions, profile, body.fps)
        # The body's centre of mass relative to its root, in its heading, carried by the composite's root.
        offset = yaw_rotation(-heading(body_world, profile)).apply(_lift(com - body_positions[:, root, [0, 2]]))
        self.yaw = heading(world, profile)
        self.target = positions[:, root, [0, 2]] + _turned(offset[:, [0, 2]], self.yaw)
        distance, _, corners, _ = support_distance(points, planted, com)
        self.allowed = np.maximum(_footprint(distance, corners), -MARGIN)
        self.one_foot = corners < SUPPORTED  # the body stood on one foot (or none)
        self.points, self.planted, self.com = support(positions, profile, body.fps)
        self.heights = positions[:, _feet(profile), 1]
        counts = [len(_feet(profile, side)) for side in SIDES]
        self.moving = np.repeat(1 - held, counts, axis=1)  # foot joints carried by the pelvis
        self.grafted = np.repeat(own < 1, counts, axis=1)  # foot joints of a grafted leg
        self.k = _response(profile, held)
        self.base = np.prod(own, axis=1)  # no leg grafted: follow the body's centre of mass
        self.spine = _spine(profile)
        self.lean_gain = _lean_gain(positions, profile, self.spine)
        # A lean turns each spine joint about an axis fixed in its parent's usual frame (the mean turn from
        # the heading frame), not in the world: a lean that keeps its direction to the body then keeps the
        # spine's local rotations, where a world axis conjugated by the parent's every turn would add to
        # them as the hips yaw, pitch and roll.
        unturn = yaw_rotation(-self.yaw)
        self.spine_frames = [(j, (unturn * Rotation.from_quat(world[:, int(profile.skeleton.parents[j])])).mean())
                             for j in self.spine]

    def predicted(self, shift: np.ndarray, lean: np.ndarray) -> np.ndarray:
        """The model's ground centre of mass ``(F, 2)`` for the controls (the lean in the heading frame)."""
        return self.com + self.k[:, None] * shift + _turned(lean, self.yaw)

    def corrected(self, result: Motion, shift: np.ndarray, lean: np.ndarray) -> float:
        """Take where ``result`` (the controls applied) put the centre of mass as the model's error, so that
        the next :meth:`controls` aim from where the body really is; returns the largest error, metres."""
        error = centre_of_mass(result.global_positions(), self.profile)[:, [0, 2]] - self.predicted(shift, lean)
        self.com = self.com + error
        return float(np.abs(error).max())

    def controls(self, shift=None, lean=None, rounds: int = PLANS) -> tuple[np.ndarray, np.ndarray]:
        """``(shift, lean)``, each ``(F, 2)`` metres, planned for ``rounds`` from the given ones (default
        none): the pelvis's move, and what the lean moves the centre of mass by in the heading frame."""
        n = len(self.com)
        shift = np.zeros((n, 2)) if shift is None else shift
        lean = np.zeros((n, 2)) if lean is None else lean
        for _ in range(rounds):
            before = shift
            feet = self.points + self.moving[..., None] * shift[:, None]
            # A grafted foot carried by the pelvis is planted as it then moves; the body's own feet are
            # planted where they were (a swinging one the pelvis carries does not land by it).
            planted = np.where(self.grafted, _planted(feet, self.heights, self.fps), self.planted)
            carried = (planted & (self.moving > 0)).any(axis=1)  # the pelvis carries a planted foot
            centre = self.predicted(shift, lean)
            follow = self.base[:, None] * (self.target - centre)
            distance, nearest, corners, share = support_distance(feet, planted, centre + follow, self.moving)
            distance = _footprint(distance, corners)
            stricter = (corners >= SUPPORTED) & self.one_foot  # on two feet where the body stood on one
            allowed = np.where(stricter, np.minimum(self.allowed, -MARGIN), self.allowed)
            over = np.isfinite(distance) & np.isfinite(allowed) & (distance > allowed)
            inward = _unit(nearest - centre - follow) * np.where(distance < 0, -1.0, 1.0)[:, None]
            need = inward * np.where(over, distance - allowed, 0.0)[:, None]
            # What a shift moves the centre of mass by over the support (less the carried joints' part
            # of it), and what each control then takes of the need: the cheapest pair.
            gain = self.k - np.nan_to_num(share)
            cheap = (gain * SHIFT) ** 2 + (self.lean_gain * LEAN) ** 2
            wanted = _capped(shift + follow / self.k[:, None] + (gain * SHIFT ** 2 / cheap)[:, None] * need, MAX_SHIFT)
            rest = need - (wanted - shift - follow / self.k[:, None]) * gain[:, None]
            self.wanted = (wanted, np.where(over, FIRM, np.maximum(self.base, IDLE)),
                           lean + _turned(rest, -self.yaw), np.where(over, FIRM, IDLE),
                           np.minimum(carried[:-1], carried[1:]) * HOLD)
            shift, lean = self.smoothed()
            if not over.any() and np.abs(shift - before).max() < CLOSE:  # following the body, and there
                break
        return shift, lean

    def smoothed(self, stiff=(1.0, 1.0)) -> tuple[np.ndarray, np.ndarray]:
        """The last round's wanted controls through the low-pass, ``stiff`` times stiffer (per control: a
        number, or one per second difference), the shift no faster than ``MAX_SPEED``."""
        shift, shift_weights, lean, lean_weights, still = self.wanted
        shift = whittaker(shift, shift_weights, stiffness(CUTOFF, self.fps, FIRM) * stiff[0], still)
        return (speed_limited(shift, MAX_SPEED / self.fps),
                _capped(whittaker(lean, lean_weights, stiffness(LEAN_CUTOFF, self.fps, FIRM) * stiff[1]),
                        MAX_LEAN * self.lean_gain))


def _applied(motion: Motion, positions, world, legs, feet_of, held, shift, spine_frames, turn) -> Motion:
    """``motion`` with joint 0 moved by ``shift``, each spine joint turned by the rotation vector ``turn``
    (heading frame) in its parent's usual frame, the body lowered where a held leg would be too straight
    (but no foot it carries, ``feet_of`` each side's, into the floor), and each leg's ankle where it was, or
    ``1 - held`` of the shift along."""
    translations = motion.translations.copy()
    translations[:, 0, [0, 2]] += shift
    rotations = motion.rotations.copy()
    parents = motion.skeleton.parents
    for j, frame in spine_frames:
        rotations[:, j] = (Rotation.from_rotvec(frame.inv().apply(turn)) * Rotation.from_quat(rotations[:, j])).as_quat()
    targets = [positions[:, leg[2]] + (1 - held[:, [side]]) * _lift(shift) for side, leg in enumerate(legs)]
    drop = _drop(forward_kinematics(parents, translations, rotations)[0], positions, legs, held, targets)
    # Never into the floor: a foot that moves with the body (grafted, or swinging) goes down with it.
    for side, feet in enumerate(feet_of):
        drop = np.where(held[:, side] < 1, np.minimum(drop, np.maximum(positions[:, feet, 1].min(axis=1), 0.0)), drop)
    translations[:, 0, 1] -= drop
    now, now_world = forward_kinematics(parents, translations, rotations)
    for side, leg in enumerate(legs):
        on = held[:, side] > 0
        if on.any():
            rotations[on] = leg_ik(rotations[on], now[on], now_world[on], parents, leg, targets[side][on],
                                   world[on, leg[2]])
    return Motion(motion.skeleton, motion.fps, translations, rotations, motion.name)


def _drop(now, positions, legs, held, targets) -> np.ndarray:
    """How far ``(F,)`` to lower the shifted body (joint positions ``now``) so that each held leg reaches its
    target no straighter than it was at ``positions``, or than ``STRAIGHT`` of its length: a hip ``dx`` from
    the target on the ground and ``dy`` above it is within ``R`` once lowered by ``dy - sqrt(R² - dx²)``, as
    :mod:`~dualmotion.compose.transition` lowers a body over a held foot."""
    drop = np.zeros(len(now))
    for (hip, knee, ankle), on, target in zip(legs, held.T > 0, targets):
        length = np.linalg.norm(now[:, knee] - now[:, hip], axis=1) + np.linalg.norm(now[:, ankle] - now[:, knee], axis=1)
        reach = np.maximum(np.linalg.norm(positions[:, hip] - positions[:, ankle], axis=1), STRAIGHT * length)
        apart = now[:, hip] - target
        ground = np.minimum(np.linalg.norm(apart[:, [0, 2]], axis=1), reach)
        drop = np.maximum(drop, np.where(on, np.maximum(apart[:, 1] - np.sqrt(reach ** 2 - ground ** 2), 0.0), 0.0))
    return drop


def _held(positions: np.ndarray, profile: SkeletonProfile, fps: float) -> np.ndarray:
    """``(F, 2)``: 1 where a foot (left, right) is planted, falling to 0 over ``RELEASE`` seconds into its
    swing."""
    planted = support(positions, profile, fps)[1]
    counts = np.cumsum([len(_feet(profile, side)) for side in SIDES])[:-1]
    return np.stack([_nearness(down.any(axis=1), RELEASE * fps) for down in np.split(planted, counts, axis=1)],
                    axis=1)


def _too_fast(speeds, own_speed, top, joints) -> np.ndarray:
    """Frame pairs ``(F - 1,)`` where one of ``joints`` turns faster than its limit and than it did."""
    if not len(joints):
        return np.zeros(len(speeds), bool)
    j = list(joints)
    return ((speeds[:, j] > top[j] + 1e-9) & (speeds[:, j] > own_speed[:, j])).any(axis=1)


def _shrink(speeds, own_speed, top, joints, fast) -> tuple[np.ndarray, np.ndarray]:
    """The ``fast`` frame pairs, and how much smaller their joints' extra turn must be to fit their limits."""
    j, t = list(joints), np.flatnonzero(fast)
    extra = speeds[np.ix_(t, j)] - own_speed[np.ix_(t, j)]
    room = top[j][None] - own_speed[np.ix_(t, j)]
    return t, np.where(extra > 0, np.clip(room / np.maximum(extra, 1e-12), 0.0, 1.0), 1.0).min(axis=1)


def _around(pairs: np.ndarray, reach: int) -> np.ndarray:
    """Frames ``(F,)`` within ``reach`` of a frame pair ``(F - 1,)`` in ``pairs``."""
    frames = np.zeros(len(pairs) + 1, bool)
    frames[:-1] |= pairs
    frames[1:] |= pairs
    return np.convolve(frames, np.ones(2 * reach + 1), mode="same") > 0


def _smooth_share(share: np.ndarray, fps: float) -> np.ndarray:
    """``share (F,)`` through the pelvis's low-pass, within [0, 1]."""
    return np.clip(whittaker(share[:, None], np.ones(len(share)), stiffness(CUTOFF, fps))[:, 0], 0.0, 1.0)


def _scale(apply, own_speed, top, joints, rounds: int = 5) -> float:
    """The largest share (1, or halving toward it ``rounds`` times) of the controls with no joint too fast."""
    def fits(s):
        return not any(_too_fast(turns(apply(s).rotations), own_speed, top, j).any() for j in joints)
    if fits(1.0):
        return 1.0
    low, high = 0.0, 1.0
    for _ in range(rounds):
        middle = (low + high) / 2
        low, high = (middle, high) if fits(middle) else (low, middle)
    return low


def _capped(x: np.ndarray, most) -> np.ndarray:
    """Vectors ``(F, 2)`` no longer than ``most`` (a number or ``(F,)``)."""
    size = np.linalg.norm(x, axis=1)
    return x * np.minimum(1.0, most / np.maximum(size, 1e-12))[:, None]


def _unit(v: np.ndarray) -> np.ndarray:
    norm = np.linalg.norm(v, axis=-1, keepdims=True)
    return np.divide(v, norm, out=np.zeros_like(v), where=norm > 1e-9)


def _turned(ground: np.ndarray, yaw: np.ndarray) -> np.ndarray:
    """Ground vectors ``(F, 2)`` (x, z) turned by ``yaw (F,)`` about +Y (``yaw_rotation``'s turn, written out:
    the plan turns vectors a dozen times)."""
    c, s = np.cos(yaw), np.sin(yaw)
    return np.stack([c * ground[:, 0] + s * ground[:, 1], c * ground[:, 1] - s * ground[:, 0]], axis=1)


def _lift(ground: np.ndarray) -> np.ndarray:
    """Ground vectors ``(F, 2)`` (x, z) as ``(F, 3)``."""
    return np.stack([ground[:, 0], np.zeros(len(ground)), ground[:, 1]], axis=1)


def _footprint(distance: np.ndarray, corners: np.ndarray) -> np.ndarray:
    """Distances to a support, one of one or two joints (one foot) taken as ``FOOT`` wide."""
    return np.where(corners >= SUPPORTED, distance, distance - FOOT)


def _planted(points: np.ndarray, heights: np.ndarray, fps: float) -> np.ndarray:
    """:func:`~dualmotion.compose.support.support`'s planted joints, for ground points moved by a shift."""
    speed = np.linalg.norm(np.gradient(points, axis=0), axis=-1) * fps
    return (heights < HEIGHT) & (speed < SPEED)


def _feet(profile: SkeletonProfile, side: str | None = None) -> list[int]:
    """Foot joints (ankle and below) of one side, or of both, left first."""
    return [j for s in ((side,) if side else SIDES) for j in profile.skeleton.descendants(profile.joint(f"{s}_ankle"))]


def _response(profile: SkeletonProfile, held: np.ndarray) -> np.ndarray:
    """How far ``(F,)`` the centre of mass moves per metre of pelvis shift: all of it but what the held legs
    keep (their feet stay, their knees move about half as far)."""
    weights = mass_weights(profile)
    k = np.ones(len(held))
    for side, name in enumerate(SIDES):
        k -= held[:, side] * (0.5 * weights[profile.joint(f"{name}_knee")] + weights[_feet(profile, name)].sum())
    return k


def _spine(profile: SkeletonProfile) -> list[int]:
    """The joints between the root and the neck, bottom up (none on a rig whose neck hangs from the root)."""
    parents, path = profile.skeleton.parents, []
    j = int(parents[profile.neck])
    while j >= 0 and j != profile.root:
        path.append(j)
        j = int(parents[j])
    return path[::-1] if j == profile.root else []


def _lean_gain(positions: np.ndarray, profile: SkeletonProfile, spine: list[int]) -> np.ndarray:
    """Metres ``(F,)`` the centre of mass moves over the ground per radian of lean spread over ``spine``:
    each joint's share turns the mass above it about it, which moves it by its height above the joint."""
    gain = np.zeros(len(positions))
    weights = mass_weights(profile)
    for j in spine:
        above = profile.skeleton.descendants(j)
        gain += (positions[:, above, 1] - positions[:, [j], 1]) @ weights[above]
    return np.maximum(gain / max(len(spine), 1), 1e-6)
