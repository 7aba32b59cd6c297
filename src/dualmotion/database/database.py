"""A windowed motion database, read from one memory-mapped ``.dmdb`` file.

Per-frame data is stored once per clip and concatenated over clips: clip
``c`` owns rows ``clips[c].frame_offset : clips[c].frame_offset +
clips[c].frames`` of ``com``, ``heading`` and ``limbs``. A window is an
index range, ``window_start[w]`` frames into clip ``window_clip[w]``, so
memory grows with the frames, not with the windows. Everything is in
metres with the floor at y = 0 (estimated per clip from the feet).

Windows are ``window_length`` frames, except in a clip shorter than that
(but at least ``shortest`` frames, one second by default): its one window
is all of it, ``window_frames[w]`` real frames. Every path array
stays ``(W, window_length, ...)``: a short window's rows list its frames at
an even pace, some twice, which traces the same polyline, and retrieval
resamples every path by arc length, so it sees the real path. What makes a
motion (``window_motion``) takes the real frames only.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from dualmotion.database.header import LIMBS, Clip, decode
from dualmotion.database.storage import read_dmdb
from dualmotion.errors import DatabaseError
from dualmotion.motion.motion import Motion
from dualmotion.motion.profile import SkeletonProfile

# Local rotations are stored as int16 quaternions, component x QUATERNION_SCALE:
# half the size of float32, and a turn of at most 6e-5 rad per joint, which
# moves a hand less than 0.3 mm at the end of the whole chain.
QUATERNION_SCALE = 32767
DEFAULT_PATH = Path(__file__).resolve().parent / "data" / "default.dmdb"


class Database:
    """Windows of ``window_length`` frames over every clip (a short clip's one window is all of it),
    with what retrieval reads.

    >>> db = Database.open_default()
    >>> db.fps, db.window_length, db.shortest, db.window_ids[0]  # doctest: +SKIP
    (30.0, 100, 30, '01_01@0')
    >>> db.global_trajectories().shape                            # doctest: +SKIP
    (W, 100, 2)
    >>> db.window_motion(db.window_index("05_01@10")).n_frames    # doctest: +SKIP
    100
    >>> w = db.window_index("02_01@0")  # a clip of 86 frames: its one window  # doctest: +SKIP
    >>> db.window_frames[w], db.window_motion(w).n_frames         # doctest: +SKIP
    (86, 86)
    """

    def __init__(self, path: Path, header: dict, arrays: dict[str, np.ndarray]):
        self.path = path
        try:
            contents = decode(header, arrays)
        except ValueError as error:
            raise DatabaseError(f"{path}: damaged database ({error})") from None
        self.fps, self.window_length, self.stride = contents.fps, contents.window_length, contents.stride
        self.shortest = contents.shortest
        self.sources, self.skeletons, self.profiles = contents.sources, contents.skeletons, contents.profiles
        self.clips = contents.clips
        self._moving = contents.moving
        self._rotation_offset, self._translation_offset = contents.rotation_offset, contents.translation_offset
        arrays = contents.arrays
        self.com, self.heading, self.limbs = arrays["com"], arrays["heading"], arrays["limbs"]
        self._rotations, self._translations = arrays["rotations"], arrays["translations"]
        self.window_clip, self.window_start = arrays["window_clip"], arrays["window_start"]
        self.n_windows = len(self.window_clip)
        frames = np.array([c.frames for c in self.clips], np.int64)
        # Real frames of each window: window_length, or all of a clip shorter than that.
        self.window_frames = np.minimum(self.window_length, frames[self.window_clip] - self.window_start)
        self.window_ids = [f"{self.clips[c].id}@{start}"
                           for c, start in zip(self.window_clip.tolist(), self.window_start.tolist())]
        self._window_of = {w: i for i, w in enumerate(self.window_ids)}
        self._clip_of = {c.id: i for i, c in enumerate(self.clips)}

    @classmethod
    def open(cls, path: str | Path) -> Database:
        """The database in ``path`` (raises :class:`DatabaseError` if it is not a readable one)."""
        path = Path(path)
        return cls(path, *read_dmdb(path))

    @classmethod
    def open_default(cls) -> Database:
        """The database shipped with DualMotion: every CMU ASF/AMC clip of at least one second."""
        if not DEFAULT_PATH.is_file():
            raise DatabaseError(f"the default database {DEFAULT_PATH} is missing; "
                                "rebuild it with 'python -m dualmotion.database.default'")
        return cls.open(DEFAULT_PATH)

    def clip_index(self, clip_id: str) -> int:
        """Index of the clip called ``clip_id`` in ``clips``.

        >>> db.clips[db.clip_index("02_01")].frames  # doctest: +SKIP
        """
        if clip_id not in self._clip_of:
            raise DatabaseError(f"unknown clip {clip_id!r}: the database has no such clip")
        return self._clip_of[clip_id]

    def window_index(self, window_id: str) -> int:
        """Index of the window called ``clip_id@start_frame``.

        >>> db.window_index("02_01@20")  # doctest: +SKIP
        """
        w = self._window_of.get(window_id)
        if w is not None:
            return w
        clip, _, start = window_id.rpartition("@")
        if clip not in self._clip_of:
            raise DatabaseError(f"unknown window {window_id!r}: no clip {clip or window_id!r} in the database")
        c = self._clip_of[clip]
        last = self.clips[c].frames - self.window_length
        if last < 0:
            raise DatabaseError(f"unknown window {window_id!r}: clip {clip!r} is shorter than a window "
                                f"({self.clips[c].frames} frames), its one window is {clip}@0")
        raise DatabaseError(f"unknown window {window_id!r}: windows of clip {clip!r} start at frames "
                            f"0, {self.stride}, ... up to {last - last % self.stride}, not {start!r}")

    def window_rows(self, frames: int | None = None) -> np.ndarray:
        """Rows ``(W, L)`` of every window's frames in the per-frame arrays; a short window's
        ``n`` frames at an even pace, first and last included (row ``t`` is frame ``t n // L``).
        With ``frames``, ``(W, frames)`` rows of each window's first ``frames`` frames (all of a
        shorter one's, at an even pace): the beginnings a timed stroke is matched to.

        >>> rows = db.window_rows()[db.window_index("09_03@0")]  # a clip of 32 frames  # doctest: +SKIP
        >>> (rows - rows[0])[:6].tolist(), int(rows[-1] - rows[0])                       # doctest: +SKIP
        ([0, 0, 0, 0, 1, 1], 31)
        """
        length = self.window_length if frames is None else frames
        offsets = np.array([c.frame_offset for c in self.clips], np.int64)
        first = offsets[self.window_clip] + self.window_start
        steps = np.arange(length) * np.minimum(self.window_frames, length)[:, None] // length
        return first[:, None] + steps

    def global_trajectories(self, frames: int | None = None) -> np.ndarray:
        """Ground-plane ``(x, z)`` of the centre of mass ``(W, L, 2)``, each window
        starting at the origin (``(W, frames, 2)`` of its first ``frames``, as :meth:`window_rows`)."""
        path = self.com[self.window_rows(frames)][..., [0, 2]]
        return path - path[:, :1]

    def limb_trajectories(self, limb: str) -> np.ndarray:
        """``(W, L, 3)`` path of ``limb`` (one of :data:`LIMBS`) relative to the
        centre of mass, in the body frame."""
        if limb not in LIMBS:
            raise DatabaseError(f"unknown limb {limb!r}; limbs are {', '.join(LIMBS)}")
        return self.limbs[self.window_rows(), LIMBS.index(limb)]

    def clip_motion(self, c: int, start: int = 0, stop: int | None = None) -> Motion:
        """Frames ``start:stop`` of clip ``c`` as stored: world placement, floor at y = 0."""
        clip = self.clips[c]
        skeleton = self.skeletons[clip.skeleton]
        n, j, moving = clip.frames, len(skeleton), self._moving[c]
        start, stop, _ = slice(start, stop).indices(n)
        first = self._rotation_offset[c]
        rotations = self._rotations[first:first + n * j].reshape(n, j, 4)[start:stop].astype(float)
        norms = np.linalg.norm(rotations, axis=-1, keepdims=True)
        if not norms.all():
            raise DatabaseError(f"{self.path}: damaged database (clip {clip.id!r} has zero rotations)")
        rotations /= norms  # which also undoes QUATERNION_SCALE
        translations = np.repeat(skeleton.offsets[None], stop - start, axis=0)
        first = self._translation_offset[c]
        stored = self._translations[first:first + n * len(moving)].reshape(n, len(moving), 3)
        translations[:, moving] = stored[start:stop]
        return Motion(skeleton, self.fps, translations, rotations, clip.id)

    def joint_rotations(self, skeleton: int, joints: list[int]) -> tuple[np.ndarray, np.ndarray]:
        """Every frame of every clip of skeleton ``skeleton``: their rows ``(n,)`` in the per-frame
        arrays and the local rotations ``(n, len(joints), 4)`` of ``joints`` (unit float32 quaternions).

        >>> rows, quats = db.joint_rotations(0, db.profiles[0].chain("left_hand"))  # doctest: +SKIP
        """
        clips = [c for c, clip in enumerate(self.clips) if clip.skeleton == skeleton]
        size = len(self.skeletons[skeleton])
        rows = [np.arange(self.clips[c].frame_offset, self.clips[c].frame_offset + self.clips[c].frames)
                for c in clips]
        stored = [self._rotations[self._rotation_offset[c]:self._rotation_offset[c] + self.clips[c].frames * size]
                  .reshape(-1, size, 4)[:, joints] for c in clips]
        if not clips:
            return np.zeros(0, np.int64), np.zeros((0, len(joints), 4), np.float32)
        quats = np.concatenate(stored).astype(np.float32)
        norms = np.linalg.norm(quats, axis=-1, keepdims=True)
        if not norms.all():
            raise DatabaseError(f"{self.path}: damaged database (zero rotations)")
        return np.concatenate(rows), quats / norms

    def window_motion(self, w: int) -> Motion:
        """Window ``w``'s ``window_frames[w]`` frames normalised: its centre of mass starts above
        the origin (x = z = 0), floor at y = 0, heading as captured."""
        if not 0 <= w < self.n_windows:
            raise DatabaseError(f"no window {w}: the database has windows 0 to {self.n_windows - 1}")
        c, start = int(self.window_clip[w]), int(self.window_start[w])
        motion = self.segment_motion(c, start, start + int(self.window_frames[w]))
        motion.name = self.window_ids[w]
        return motion

    def segment_motion(self, c: int, start: int, stop: int) -> Motion:
        """Frames ``start:stop`` of clip ``c`` normalised as a window is: its centre of mass starts
        above the origin (x = z = 0), floor at y = 0, heading as captured.

        >>> db.segment_motion(0, 30, 75).n_frames  # doctest: +SKIP
        45
        """
        frames = self.clips[c].frames if 0 <= c < len(self.clips) else 0
        if not 0 <= start < stop <= frames:
            raise DatabaseError(f"no frames {start}:{stop} in clip {c} ({frames} frames)")
        motion = self.clip_motion(c, start, stop)
        # Joint 0 is the root of the hierarchy: moving it moves the whole body.
        motion.translations[:, 0, [0, 2]] -= self.com[self.clips[c].frame_offset + start, [0, 2]]
        motion.name = f"{self.clips[c].id}[{start}:{stop}]"
        return motion

    def profile_of(self, w: int) -> SkeletonProfile:
        """The skeleton profile of window ``w``."""
        return self.profiles[self.clips[int(self.window_clip[w])].skeleton]


def open_database(path: str | Path | None) -> Database:
    """``Database.open(path)``, or the shipped default when ``path`` is None (every ``--db`` option).

    >>> open_database(None).n_windows  # doctest: +SKIP
    6760
    """
    return Database.open(path) if path else Database.open_default()
