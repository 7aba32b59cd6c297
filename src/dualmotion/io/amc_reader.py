"""Read CMU/Acclaim AMC motions against their ASF skeleton.

An AMC frame is a frame number, then one line per bone: its name and the
values of its ``dof`` channels, in the ASF's listed order. A bone's AMC
rotation M (its rotation dofs applied in the listed order) acts in the
bone's axis frame C, so its parent-relative rotation is ``C · M · C⁻¹``:
the rest pose is all identities and the result is an ordinary
:class:`~dualmotion.motion.motion.Motion`.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from scipy.spatial.transform import Rotation

from dualmotion.errors import MotionFileError
from dualmotion.io.asf_reader import AsfSkeleton
from dualmotion.io.quaternions import axis_angle_quats, quat_multiply
from dualmotion.io.textfile import check_value_budget, clip_name, read_text
from dualmotion.motion.motion import Motion


def read_amc(path: str | Path, asf: AsfSkeleton, fps: float = 120.0) -> Motion:
    """The motion in an AMC file (plain or gzip), on ``asf``'s skeleton, in metres.

    CMU captures at 120 fps; AMC files do not say, so pass ``fps`` for others.

    >>> asf = read_asf("/work/shared/mocap/cmu-asfamc/02.asf")                  # doctest: +SKIP
    >>> read_amc("/work/shared/mocap/cmu-asfamc/02_01.amc.gz", asf).n_frames     # doctest: +SKIP
    343
    """
    if not fps > 0:
        raise MotionFileError(path, None, f"frame rate must be positive, got {fps}")
    lines = read_text(path).split("\n")
    start, degrees = _header(lines, asf.degrees)
    values = _regular_frames(lines, start, asf, path)
    if values is None:
        values = _frames_line_by_line(lines, start, asf, path)
    translations, rotations = _pose(asf, values, degrees)
    return Motion(asf.skeleton, float(fps), translations, rotations, clip_name(path))


def _header(lines: list[str], degrees: bool) -> tuple[int, bool]:
    """Index of the first frame line, and whether angles are degrees (``:DEGREES``/``:RADIANS``)."""
    n = 0
    while n < len(lines) and (not lines[n].strip() or lines[n].lstrip()[0] in "#:"):
        word = lines[n].strip().upper()
        degrees = True if word == ":DEGREES" else False if word == ":RADIANS" else degrees
        n += 1
    return n, degrees


def _columns(asf: AsfSkeleton) -> list[slice]:
    """Where each joint's dof values sit in a frame's row of values."""
    ends = np.cumsum([len(d) for d in asf.dofs])
    return [slice(int(e) - len(d), int(e)) for e, d in zip(ends, asf.dofs)]


def _regular_frames(lines: list[str], start: int, asf: AsfSkeleton, path) -> np.ndarray | None:
    """All frames at numpy speed when every frame repeats the first one's layout, else None.

    The layout (bone order) is learnt from the first frame and checked on
    every frame: frame numbers counting up, the same bone name at the same
    place, finite numbers elsewhere. Anything else falls back to the
    line-by-line reader, which accepts any bone order and names the bad line.
    """
    tokens = " ".join(lines[start:]).split()
    dofs = dict(zip(asf.skeleton.names, asf.dofs))
    names: list[str] = []
    at = 1  # token 0 is the first frame number; then each bone's name and values
    while at < len(tokens) and not _is_count(tokens[at]):
        name = tokens[at]
        if name not in dofs or name in names:
            return None
        names.append(name)
        at += 1 + len(dofs[name])
    width = at
    if not names or len(tokens) % width or {n for n, d in dofs.items() if d} - set(names):
        return None
    frames = len(tokens) // width
    check_value_budget(path, start + 1, frames, width)
    columns = _columns(asf)
    values = np.zeros((frames, columns[-1].stop))
    try:
        numbers = np.array(tokens[0::width], dtype=float)
        at = 1
        for name in names:
            if set(tokens[at::width]) != {name}:
                return None
            j = asf.skeleton.index(name)
            for k in range(len(dofs[name])):
                values[:, columns[j].start + k] = np.array(tokens[at + 1 + k::width], dtype=float)
            at += 1 + len(dofs[name])
    except ValueError:
        return None
    if not np.array_equal(numbers, numbers[0] + np.arange(frames)) or not np.isfinite(values).all():
        return None
    return values


def _frames_line_by_line(lines: list[str], start: int, asf: AsfSkeleton, path) -> np.ndarray:
    """Every frame, one line at a time: any bone order, precise errors."""
    index = {n: j for j, n in enumerate(asf.skeleton.names)}
    columns = _columns(asf)
    required = {n for n, d in zip(asf.skeleton.names, asf.dofs) if d}
    rows: list[np.ndarray] = []
    seen: set[str] = set()
    frame_line = number = None
    asf_name = Path(asf.path).name

    def close_frame(line: int) -> None:
        missing = sorted(required - seen)
        if missing:
            raise MotionFileError(path, line, f"frame {number} (line {frame_line}) has no line for bone "
                                              f"{', '.join(repr(m) for m in missing)}")

    for n, text in enumerate(lines[start:], start + 1):
        tokens = text.split()
        if not tokens:
            continue
        if len(tokens) == 1 and _is_count(tokens[0]):
            if number is not None:
                close_frame(n)
                if int(tokens[0]) != number + 1:
                    raise MotionFileError(path, n, f"expected frame number {number + 1}, got {tokens[0]}")
            number, frame_line, seen = int(tokens[0]), n, set()
            rows.append(np.zeros(columns[-1].stop))
            continue
        name = tokens[0]
        if number is None:
            raise MotionFileError(path, n, f"expected a frame number before bone lines, got '{name}'")
        if name not in index:
            raise MotionFileError(path, n, f"unknown bone '{name}': not in the ASF skeleton {asf_name}")
        dofs = asf.dofs[index[name]]
        if len(tokens) - 1 != len(dofs):
            raise MotionFileError(path, n, f"bone '{name}' has dof {' '.join(dofs) or '(none)'}: "
                                           f"expected {len(dofs)} values, got {len(tokens) - 1}")
        if name in seen:
            raise MotionFileError(path, n, f"bone '{name}' appears twice in frame {number}")
        seen.add(name)
        try:
            row = np.array(tokens[1:], dtype=float)
        except ValueError:
            bad = next(t for t in tokens[1:] if not _is_number(t))
            raise MotionFileError(path, n, f"expected a number for bone '{name}', got '{bad}'") from None
        if not np.isfinite(row).all():
            raise MotionFileError(path, n, f"expected finite numbers for bone '{name}', got '{' '.join(tokens[1:])}'")
        rows[-1][columns[index[name]]] = row
    if number is not None:
        close_frame(len(lines))
    return np.array(rows).reshape(len(rows), columns[-1].stop)


def _is_count(token: str) -> bool:
    """A frame number: ASCII digits, short enough for int() (which also takes '²' and refuses 4,300 digits)."""
    return token.isascii() and token.isdigit() and len(token) <= 18


def _is_number(token: str) -> bool:
    try:
        float(token)
    except ValueError:
        return False
    return True


def _pose(asf: AsfSkeleton, values: np.ndarray, degrees: bool) -> tuple[np.ndarray, np.ndarray]:
    """Local translations and quaternions from AMC dof values."""
    skeleton = asf.skeleton
    frames = len(values)
    translations = np.repeat(skeleton.offsets[None], frames, axis=0)
    rotations = np.zeros((frames, len(skeleton), 4))
    rotations[..., 3] = 1.0
    unit = np.pi / 180 if degrees else 1.0
    for j, (dofs, columns) in enumerate(zip(asf.dofs, _columns(asf))):
        v = values[:, columns]
        axis = Rotation.from_quat(asf.axes[j])
        frame_axes = axis.as_matrix()  # columns: the bone's x, y, z axes in its parent's frame
        shift = np.zeros((frames, 3))
        turned = False
        for k, d in enumerate(dofs):
            if d[0] == "r":
                # C·R_e(θ)·C⁻¹ is the turn by θ about C·e; dofs apply in the listed order.
                turn = axis_angle_quats(frame_axes[:, "xyz".index(d[1])], v[:, k] * unit)
                rotations[:, j] = quat_multiply(turn, rotations[:, j]) if turned else turn
                turned = True
            elif d[0] == "t":
                shift[:, "xyz".index(d[1])] = v[:, k] * asf.length_scale
            else:  # "l": the bone stretches along its direction, moving its children
                for child in skeleton.children(j):
                    translations[:, child] += v[:, k, None] * asf.length_scale * asf.directions[j]
        if j == 0:
            translations[:, 0] = shift  # the root's translation is absolute, replacing its rest position
        else:
            translations[:, j] += shift @ frame_axes.T
    return translations, rotations
