"""Write a :class:`~dualmotion.motion.motion.Motion` as BVH, in metres.

Each joint keeps its channel layout (``Skeleton.channels``), so a motion read
from BVH is written back the way it came. Where the motion needs channels
its layout lacks (a joint that moves away from its OFFSET, or turns without
three rotation channels), the writer adds them rather than drop the motion.
Euler angles come from scipy in each joint's own intrinsic order.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from dualmotion.errors import MotionFileError
from dualmotion.io.atomic import write_atomically
from dualmotion.motion.euler import euler_degrees
from dualmotion.motion.motion import Motion
from dualmotion.motion.skeleton import POSITION_CHANNELS, ROTATION_CHANNELS, Skeleton

# Six decimals: 1 µm and 1e-6 degree, far inside the 1e-4 m round-trip promise.
NUMBER = "%.6f"
# A joint whose translations stay this close to its OFFSET does not move (float noise).
STILL = 1e-9
# Rotation channels a joint lacks are added after its own in this order (BVH's usual ZXY).
ADDED_ORDER = "ZXY"


def write_bvh(motion: Motion, path: str | Path) -> None:
    """Write ``motion`` to ``path`` as BVH, atomically: a failed write leaves no partial file.

    The file is in metres; read it back with ``read_bvh(path, scale=1.0)`` to
    skip unit inference.

    >>> write_bvh(read_motion("02_01.amc.gz"), "02_01.bvh")  # doctest: +SKIP
    """
    write_atomically(path, bvh_text(motion).encode("utf-8"))


def bvh_text(motion: Motion) -> str:
    """``motion`` as BVH text.

    >>> bvh_text(motion).splitlines()[:2]  # doctest: +SKIP
    ['HIERARCHY', 'ROOT Hips']
    """
    refuse_non_finite(motion)
    skeleton = motion.skeleton
    channels = written_channels(motion)
    order = depth_first(skeleton)
    lines = ["HIERARCHY"]
    _hierarchy(skeleton, channels, order, lines)
    lines += ["MOTION", f"Frames: {motion.n_frames}", f"Frame Time: {1.0 / motion.fps:.10g}"]
    values = np.concatenate([_channel_values(motion, j, channels[j]) for j in order], axis=1)
    row = " ".join([NUMBER] * values.shape[1])
    lines.extend(row % tuple(r) for r in values)
    return "\n".join(lines) + "\n"


def refuse_non_finite(motion: Motion) -> None:
    """Raise ``MotionFileError`` naming the first frame and joint with a NaN or infinite value."""
    for name, array in (("translations", motion.translations), ("rotations", motion.rotations)):
        bad = np.argwhere(~np.isfinite(array))
        if len(bad):
            f, j = bad[0][:2]
            raise MotionFileError(motion.name or "<motion>", None,
                                  f"cannot write non-finite {name} (frame {f}, joint '{motion.skeleton.names[j]}')")


def written_channels(motion: Motion) -> list[tuple[str, ...]]:
    """Each joint's channels: its skeleton layout, plus whatever its motion needs."""
    skeleton = motion.skeleton
    result = []
    for j, channels in enumerate(skeleton.channels):
        moves = np.abs(motion.translations[:, j] - skeleton.offsets[j]).max(initial=0.0) > STILL
        if moves and not skeleton.has_positions(j):
            channels = POSITION_CHANNELS + channels
        elif skeleton.has_positions(j) and not all(c in channels for c in POSITION_CHANNELS):
            channels = POSITION_CHANNELS + tuple(c for c in channels if c not in POSITION_CHANNELS)
        if len(skeleton.rotation_order(j)) < 3 and not _expressible(motion.rotations[:, j], skeleton.rotation_order(j)):
            present = [c for c in channels if c in ROTATION_CHANNELS]
            missing = [f"{axis}rotation" for axis in ADDED_ORDER if f"{axis}rotation" not in present]
            channels = tuple(c for c in channels if c not in ROTATION_CHANNELS) + tuple(present + missing)
        result.append(tuple(channels))
    return result


def _expressible(quats: np.ndarray, order: str) -> bool:
    """True when every rotation turns only about the axes in ``order`` (so fewer channels lose nothing)."""
    if not len(quats):
        return True
    return bool(np.abs(euler_degrees(quats, order, ADDED_ORDER)[:, len(order):]).max() < 1e-7)


def depth_first(skeleton: Skeleton) -> list[int]:
    """Joints in the order BVH lists them: depth first, children in skeleton order."""
    children = [[] for _ in range(len(skeleton))]
    for j in range(1, len(skeleton)):
        children[skeleton.parents[j]].append(j)
    order, stack = [], [0]
    while stack:
        j = stack.pop()
        order.append(j)
        stack.extend(reversed(children[j]))
    return order


def _hierarchy(skeleton: Skeleton, channels, order: list[int], lines: list[str]) -> None:
    depth = np.zeros(len(skeleton), int)
    for j in range(1, len(skeleton)):
        depth[j] = depth[skeleton.parents[j]] + 1
    open_depths: list[int] = []

    def close_to(d: int) -> None:
        while open_depths and open_depths[-1] >= d:
            lines.append("\t" * open_depths.pop() + "}")

    for j in order:
        close_to(depth[j])
        pad = "\t" * depth[j]
        lines.append(f"{pad}{'ROOT' if j == 0 else 'JOINT'} {skeleton.names[j]}")
        lines.append(pad + "{")
        lines.append(f"{pad}\tOFFSET {_triple(skeleton.offsets[j])}")
        lines.append(f"{pad}\tCHANNELS {len(channels[j])}" + "".join(f" {c}" for c in channels[j]))
        if j in skeleton.end_sites:
            lines += [f"{pad}\tEnd Site", f"{pad}\t{{", f"{pad}\t\tOFFSET {_triple(skeleton.end_sites[j])}", f"{pad}\t}}"]
        open_depths.append(depth[j])
    close_to(0)


def _triple(v: np.ndarray) -> str:
    return " ".join(NUMBER % x for x in v)


def _channel_values(motion: Motion, j: int, channels: tuple[str, ...]) -> np.ndarray:
    """``(F, len(channels))`` values of joint ``j`` in its channel order."""
    columns = {}
    for axis, c in enumerate(POSITION_CHANNELS):
        columns[c] = motion.translations[:, j, axis]
    order = "".join(c[0] for c in channels if c in ROTATION_CHANNELS)
    if order and motion.n_frames:
        angles = euler_degrees(motion.rotations[:, j], order, ADDED_ORDER)
        for k, axis in enumerate(order):
            columns[f"{axis}rotation"] = angles[:, k]
    return np.stack([columns[c] for c in channels], axis=1) if channels else np.zeros((motion.n_frames, 0))
