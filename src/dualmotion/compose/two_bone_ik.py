"""Two-bone IK: turn the hip and knee so the ankle reaches a target.

The analytic solution for a chain of two bones (Holden, "Simple Two Joint
IK"): the knee bends about the normal of the hip-knee-ankle plane until
the hip-ankle distance is the target's, the hip turns about the same
normal to bring the ankle back on its old line, then about the axis
between the old and the target line. The knee therefore turns as a hinge
in its own bend plane, and the knee keeps pointing where it pointed. A
target out of reach is moved onto the nearest reachable distance (leg
straight, or folded; a leg straighter than that already may stay as
straight, so a target where its ankle is leaves it as it was). The foot
keeps its world orientation, or takes the one given, so a planted foot
stays as it was on the floor.

A leg passing through straight (a blend can take it there for a frame)
has no bend plane of its own, and just past it the plane's normal points
the other way: bending about that normal would fold the knee backwards.
So the knee's hinge is the plane's normal in the knee's own frame,
averaged over the frames where the knee is clearly bent (sine of the bend
above ``BENT``); a frame straight or bent the other way bends about that
hinge, its angles counted through straight, and one nearly straight
(within ``STRAIGHT``) about its plane's normal leaning toward the hinge,
so the axis turns smoothly into it. The knee's turn is solved exactly for
whichever axis (:func:`_bend_angle`), so the ankle reaches the target.

>>> rotations = leg_ik(motion.rotations, positions, world, skeleton.parents,
...                    (hip, knee, ankle), targets)  # doctest: +SKIP
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

REACH = 1e-4  # metres kept from a straight (or folded) leg: its bend plane stays defined
BENT = 0.1  # sine of the knee's bend above which a frame shows which way the knee hinges
STRAIGHT = math.sin(math.radians(5.0))  # a leg bent less than about this leans its axis toward the hinge


def leg_ik(rotations: np.ndarray, positions: np.ndarray, world: np.ndarray, parents: np.ndarray,
           leg: tuple[int, int, int], targets: np.ndarray, foot: np.ndarray | None = None) -> np.ndarray:
    """Local rotations ``(F, J, 4)`` with ``leg`` = (hip, knee, ankle) turned to put the ankle at ``targets (F, 3)``.

    ``positions`` and ``world`` are the frames' world joint positions and rotations (forward
    kinematics of ``rotations``); the knee must be the ankle's parent and the hip the knee's.
    The ankle's world rotation becomes ``foot (F, 4)``, by default the one it had.
    """
    hip, knee, ankle = leg
    f64 = lambda v: np.ascontiguousarray(v, dtype=np.float64)  # noqa: E731
    solved = _solve(*(f64(v) for v in (positions[:, hip], positions[:, knee], positions[:, ankle], targets,
                                       world[:, parents[hip]], world[:, hip], world[:, knee],
                                       world[:, ankle] if foot is None else foot)))
    result = rotations.copy()
    result[:, hip], result[:, knee], result[:, ankle] = solved
    return result


# Compiled: bending a sequence solves both legs on every planted frame twice, and the same steps
# in numpy arrays cost a hundred small calls a solve.
@njit(cache=True)
def _solve(a, b, c, targets, parent, hip, knee, foot):
    """Local rotations ``(3, F, 4)`` of hip, knee and ankle: the module docstring's steps, frame by frame."""
    n = a.shape[0]
    # The hinge: the bend plane's normal in the knee's frame, summed over the frames clearly bent
    # (over all of them if none is).
    hinge = (0.0, 0.0, 0.0)
    for clear_only in (True, False):
        hx = hy = hz = 0.0
        for f in range(n):
            whole, thigh_v = _sub(c[f], a[f]), _sub(b[f], a[f])
            normal = _cross(whole, thigh_v)
            if clear_only and _norm(normal) <= BENT * _norm(whole) * _norm(thigh_v):
                continue
            local = _rotate(_conjugate(_q(knee[f])), _unit(normal))
            hx, hy, hz = hx + local[0], hy + local[1], hz + local[2]
        hinge = _unit((hx, hy, hz))
        if _norm(hinge) > 0:
            break
    out = np.empty((3, n, 4))
    for f in range(n):
        thigh_v, shin_v, whole = _sub(b[f], a[f]), _sub(c[f], b[f]), _sub(c[f], a[f])
        aim_v = _sub(targets[f], a[f])
        thigh, shin = _norm(thigh_v), _norm(shin_v)
        # A leg straighter than the guard already may stay as straight: a target where its ankle is
        # leaves it as it was (the guard would bend it).
        straightest = max(thigh + shin - REACH, _norm(whole))
        reach = min(max(_norm(aim_v), abs(thigh - shin) + REACH), straightest)
        normal = _cross(whole, thigh_v)
        turned_hinge = _rotate(_q(knee[f]), hinge)
        knee_now = _angle(_neg(thigh_v), shin_v)
        if _dot(normal, turned_hinge) > 0:  # bent the way the knee bends: about its plane's normal
            size = STRAIGHT * _norm(whole) * thigh
            axis = _unit((normal[0] + size * turned_hinge[0], normal[1] + size * turned_hinge[1],
                          normal[2] + size * turned_hinge[2]))
        else:  # straight or bent the other way: about the hinge, the angle counted through straight
            axis, knee_now = turned_hinge, 2 * math.pi - knee_now
        knee_angle = _cosine_angle((thigh * thigh + shin * shin - reach * reach) / (2 * thigh * shin))
        guess = knee_angle - knee_now
        bend = _about(axis, _bend_angle(thigh_v, shin_v, axis, reach, guess))
        bent = _add(thigh_v, _rotate(bend, shin_v))  # hip to ankle once the knee has bent
        lift = _about(axis, _turn_about(axis, bent, whole))
        lifted = _rotate(lift, bent)
        aim = _about(_unit(_cross(lifted, aim_v)), _angle(lifted, aim_v))
        turn = _multiply(aim, lift)
        new_hip = _multiply(turn, _q(hip[f]))
        new_knee = _multiply(_multiply(turn, bend), _q(knee[f]))
        for k, q in enumerate((_multiply(_conjugate(_q(parent[f])), new_hip),
                               _multiply(_conjugate(new_hip), new_knee),
                               _multiply(_conjugate(new_knee), _q(foot[f])))):
            out[k, f, 0], out[k, f, 1], out[k, f, 2], out[k, f, 3] = q
    return out


@njit(cache=True)
def _bend_angle(thigh, shin, axis, reach, guess):
    """The turn of ``shin`` about ``axis`` that puts the ankle ``reach`` from the hip, the solution
    nearest ``guess``: ``thigh . R(angle) shin = A + B cos + C sin`` must be ``D``. Exact whatever
    the axis, so a hinge axis a little off the bend plane's normal still reaches the target."""
    s_along = _dot(shin, axis)
    A = s_along * _dot(thigh, axis)
    B = _dot(thigh, shin) - A
    C = _dot(thigh, _cross(axis, shin))
    D = (reach * reach - _dot(thigh, thigh) - _dot(shin, shin)) / 2
    phase = math.atan2(C, B)
    spread = _cosine_angle((D - A) / max(math.hypot(B, C), 1e-12))
    best, gap = 0.0, math.inf
    for root in (phase + spread, phase - spread):
        root += 2 * math.pi * round((guess - root) / (2 * math.pi))
        if abs(root - guess) < gap:
            best, gap = root, abs(root - guess)
    return best


@njit(cache=True)
def _turn_about(axis, u, v):
    """The signed turn about ``axis`` taking ``u``'s projection off the axis to ``v``'s."""
    return math.atan2(_dot(axis, _cross(u, v)), _dot(u, v) - _dot(u, axis) * _dot(v, axis))


# Small vector and quaternion helpers on tuples ((x, y, z), (x, y, z, w)): no arrays in the loop.
@njit(cache=True)
def _q(row):
    return row[0], row[1], row[2], row[3]


@njit(cache=True)
def _sub(u, v):
    return u[0] - v[0], u[1] - v[1], u[2] - v[2]


@njit(cache=True)
def _add(u, v):
    return u[0] + v[0], u[1] + v[1], u[2] + v[2]


@njit(cache=True)
def _neg(u):
    return -u[0], -u[1], -u[2]


@njit(cache=True)
def _dot(u, v):
    return u[0] * v[0] + u[1] * v[1] + u[2] * v[2]


@njit(cache=True)
def _cross(u, v):
    return u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]


@njit(cache=True)
def _norm(u):
    return math.sqrt(_dot(u, u))


@njit(cache=True)
def _unit(u):
    size = _norm(u)
    return (u[0] / size, u[1] / size, u[2] / size) if size > 1e-12 else (0.0, 0.0, 0.0)


@njit(cache=True)
def _angle(u, v):
    return math.atan2(_norm(_cross(u, v)), _dot(u, v))


@njit(cache=True)
def _cosine_angle(cosine):
    return math.acos(min(max(cosine, -1.0), 1.0))


@njit(cache=True)
def _about(axis, angle):
    s = math.sin(0.5 * angle)
    return axis[0] * s, axis[1] * s, axis[2] * s, math.cos(0.5 * angle)


@njit(cache=True)
def _conjugate(q):
    return -q[0], -q[1], -q[2], q[3]


@njit(cache=True)
def _multiply(a, b):
    ax, ay, az, aw = a
    bx, by, bz, bw = b
    return (aw * bx + ax * bw + ay * bz - az * by, aw * by - ax * bz + ay * bw + az * bx,
            aw * bz + ax * by - ay * bx + az * bw, aw * bw - ax * bx - ay * by - az * bz)


@njit(cache=True)
def _rotate(q, v):
    """``v`` turned by unit quaternion ``q``: ``v + 2 w (u x v) + 2 u x (u x v)``."""
    u, w = (q[0], q[1], q[2]), q[3]
    uv = _cross(u, v)
    uuv = _cross(u, uv)
    return v[0] + 2 * (w * uv[0] + uuv[0]), v[1] + 2 * (w * uv[1] + uuv[1]), v[2] + 2 * (w * uv[2] + uuv[2])
