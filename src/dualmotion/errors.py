"""The errors DualMotion reports to people.

Everything a user can get wrong (a file, a stroke, a camera, a request)
raises a subclass of :class:`DualMotionError` whose message says what was
wrong and where; the CLI and the server print that message, never a
traceback.
"""

from __future__ import annotations

from pathlib import Path


class DualMotionError(Exception):
    """Base of every error caused by input rather than by a bug."""


class MotionFileError(DualMotionError):
    """A motion or skeleton file could not be read.

    >>> str(MotionFileError("walk.bvh", 12, "expected 6 numbers, got 5"))
    'walk.bvh:12: expected 6 numbers, got 5'
    """

    def __init__(self, path: str | Path, line: int | None, message: str):
        self.path = str(path)
        self.line = line
        self.message = message
        where = self.path if line is None else f"{self.path}:{line}"
        super().__init__(f"{where}: {message}")


class ProfileError(DualMotionError):
    """A skeleton's roles (root, head chain, arm chains, feet) could not be found."""


class DatabaseError(DualMotionError):
    """A motion database could not be built, read or queried."""


class StrokeError(DualMotionError):
    """A stroke cannot be matched (too few points, NaN, too many points)."""


class CameraError(DualMotionError):
    """A camera is unusable (singular matrix, bad size, everything behind the eye)."""


class CompositionError(DualMotionError):
    """Windows cannot be combined (unknown window, mismatched skeletons, unknown limb)."""


class DesignError(DualMotionError):
    """A saved design is missing or a design edit is invalid."""
