"""A camera as the browser renders with it: a three.js view-projection matrix and a canvas.

The matrix maps homogeneous world points ``[x, y, z, 1]`` (column vectors)
to OpenGL clip space; serialised it is three.js's ``Matrix4.elements``,
column-major. A point lands on the canvas at
``x_px = (ndc_x + 1) / 2 * width``, ``y_px = (1 - ndc_y) / 2 * height``
(origin top-left, y down), and is visible only in front of the eye (``w > 0``).
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field

import numpy as np
from numba import njit

from dualmotion.errors import CameraError, StrokeError

# A view-projection matrix is inverted to cast rays; beyond this condition
# number the rays are numerical noise, so the matrix counts as singular.
MAX_CONDITION = 1e12
# Canvas coordinates beyond this are off any screen; clamping keeps shadows finite.
FAR_PIXELS = 1e6


@dataclass(frozen=True, eq=False)
class Camera:
    """A 4×4 view-projection matrix (``view_projection @ [x, y, z, 1]``) and the canvas size in pixels.

    >>> camera = Camera.look_at(eye=[0, 3, 6], target=[0, 0, 0], up=[0, 1, 0],
    ...                         fov_deg=50, width=1280, height=800)
    >>> pixels, in_front = camera.project([[0.0, 0.0, 0.0]])
    >>> pixels.round(6).tolist(), in_front.tolist()
    ([[640.0, 400.0]], [True])
    >>> camera.unproject_to_ground([[640.0, 600.0]]).round(3).tolist()
    [[0.0, 0.0, 2.385]]
    """

    view_projection: np.ndarray
    width: float
    height: float
    _inverse: np.ndarray = field(init=False, repr=False)

    def __post_init__(self):
        m = np.array(self.view_projection, dtype=float)
        if m.shape != (4, 4):
            raise CameraError(f"a camera matrix has 16 numbers, got shape {m.shape}")
        if not np.all(np.isfinite(m)):
            raise CameraError("the camera matrix has NaN or infinite entries")
        singular = CameraError("the camera matrix is singular: it cannot be inverted to cast rays")
        try:
            inverse = np.linalg.inv(m)
        except np.linalg.LinAlgError:
            raise singular from None
        # Frobenius norms overestimate the condition number, never underestimate it;
        # a nearly singular matrix may overflow them to inf, which is just as refused.
        with np.errstate(over="ignore", invalid="ignore"):
            well_conditioned = np.linalg.norm(m) * np.linalg.norm(inverse) < MAX_CONDITION
        if not well_conditioned:
            raise singular
        _check_canvas(self.width, self.height)
        object.__setattr__(self, "view_projection", m)
        object.__setattr__(self, "_inverse", inverse)
        object.__setattr__(self, "width", float(self.width))
        object.__setattr__(self, "height", float(self.height))

    @classmethod
    def look_at(cls, eye: Sequence[float], target: Sequence[float], up: Sequence[float],
                fov_deg: float, width: float, height: float,
                near: float = 0.1, far: float = 1000.0) -> Camera:
        """three.js's ``PerspectiveCamera(fov_deg, width / height, near, far)`` at ``eye`` looking at ``target``.

        >>> round(Camera.look_at([0, 0, 5], [0, 0, 0], [0, 1, 0], 90, 100, 100).elements()[14], 6)
        4.80098
        """
        eye, target, up = (_vector3(v, name) for v, name in ((eye, "eye"), (target, "target"), (up, "up")))
        if not (0 < fov_deg < 180):
            raise CameraError(f"the field of view must be between 0 and 180 degrees, got {fov_deg!r}")
        if not (0 < near < far < math.inf):
            raise CameraError(f"clipping planes need 0 < near < far, got near={near!r}, far={far!r}")
        _check_canvas(width, height)
        return cls(perspective(fov_deg, width / height, near, far) @ view_matrix(eye, target, up), width, height)

    @classmethod
    def from_matrix(cls, elements: Sequence[float], width: float, height: float) -> Camera:
        """The camera of a three.js ``Matrix4.elements`` list (16 numbers, column-major).

        >>> Camera.from_matrix(list(np.eye(4).ravel()), 640, 480).width
        640.0
        """
        try:
            flat = np.asarray(elements, dtype=float)
        except (TypeError, ValueError):
            raise CameraError("the camera matrix must be 16 numbers") from None
        if flat.shape != (16,):
            raise CameraError(f"the camera matrix must be 16 numbers, got shape {flat.shape}")
        return cls(flat.reshape(4, 4).T, width, height)

    @classmethod
    def from_json(cls, data: Mapping) -> Camera:
        """A camera from ``{"view_projection": [16], "width", "height"}`` or
        ``{"eye", "target", "up", "fov_deg", "width", "height"}`` (``up`` defaults to +Y).

        >>> Camera.from_json({"eye": [0, 2, 5], "target": [0, 0, 0], "fov_deg": 50,
        ...                   "width": 800, "height": 600}).height
        600.0
        """
        if not isinstance(data, Mapping):
            raise CameraError(f"a camera is a JSON object, got {type(data).__name__}")
        missing = [key for key in ("width", "height") if key not in data]
        if "view_projection" in data:
            if missing:
                raise CameraError(f"the camera lacks {', '.join(missing)}")
            return cls.from_matrix(data["view_projection"], data["width"], data["height"])
        missing += [key for key in ("eye", "target", "fov_deg") if key not in data]
        if missing:
            raise CameraError("a camera needs view_projection, width, height or eye, target, fov_deg, "
                              f"width, height; this one lacks {', '.join(missing)}")
        for key in ("fov_deg", "near", "far", "width", "height"):
            if key in data and (isinstance(data[key], bool) or not isinstance(data[key], (int, float))):
                raise CameraError(f"the camera's {key} must be a number, got {data[key]!r}")
        planes = {key: data[key] for key in ("near", "far") if key in data}
        return cls.look_at(data["eye"], data["target"], data.get("up", (0.0, 1.0, 0.0)), data["fov_deg"],
                           data["width"], data["height"], **planes)

    def elements(self) -> list[float]:
        """The matrix as three.js's ``Matrix4.elements`` (column-major)."""
        return self.view_projection.T.ravel().tolist()

    def to_json(self) -> dict:
        """``{"view_projection": [16, column-major], "width", "height"}``, a whole canvas size as integers
        (as the HTTP API takes it)."""
        size = [int(v) if float(v).is_integer() else v for v in (self.width, self.height)]
        return {"view_projection": self.elements(), "width": size[0], "height": size[1]}

    def project(self, points: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Canvas pixels ``(N, 2)`` of world points ``(N, 3)``, and which of them are in front of the eye.

        Pixels of points behind the eye (``in_front`` False) are meaningless.
        """
        points = np.ascontiguousarray(np.asarray(points, dtype=float).reshape(-1, 3))
        pixels = np.empty((len(points), 2))
        w = np.empty(len(points))
        project_points(flat_view(self.view_projection, self.width, self.height), points, pixels, w)
        return pixels, w > 0

    def unproject_to_ground(self, pixels: np.ndarray) -> np.ndarray:
        """Where the rays through canvas pixels ``(N, 2)`` meet the ground ``y = 0``, ``(N, 3)``.

        Raises StrokeError naming the first pixel whose ray misses the ground
        (parallel to it, meeting it behind the eye or beyond the far plane).
        """
        pixels = np.ascontiguousarray(np.asarray(pixels, dtype=float).reshape(-1, 2))
        hits = np.empty((len(pixels), 3))
        bad = cast_to_ground(self._inverse, self.view_projection, self.width, self.height, pixels, hits)
        if bad >= 0:
            raise StrokeError(f"stroke point {bad} at ({pixels[bad, 0]:.1f}, {pixels[bad, 1]:.1f}) px is above the "
                              "horizon: its ray through the camera never reaches the ground (y = 0)")
        return hits


# A ray or point at w = 0 (on the eye's plane) divides by zero: let it give inf, which
# the callers treat as a miss, rather than a ZeroDivisionError.
@njit(cache=True, error_model="numpy")
def cast_to_ground(inverse, m, width, height, pixels, hits):
    """Fill ``hits (N, 3)`` with where rays through ``pixels`` meet ``y = 0``; the first miss's index, or -1."""
    for i in range(pixels.shape[0]):
        nx = 2.0 * pixels[i, 0] / width - 1.0
        ny = 1.0 - 2.0 * pixels[i, 1] / height
        ends = np.empty((2, 3))
        for e in range(2):  # the ray's points on the near (-1) and far (+1) planes
            nz = 2.0 * e - 1.0
            w = inverse[3, 0] * nx + inverse[3, 1] * ny + inverse[3, 2] * nz + inverse[3, 3]
            for a in range(3):
                ends[e, a] = (inverse[a, 0] * nx + inverse[a, 1] * ny + inverse[a, 2] * nz + inverse[a, 3]) / w
        dy = ends[1, 1] - ends[0, 1]
        t = -ends[0, 1] / dy if dy != 0 else np.inf
        x = ends[0, 0] + t * (ends[1, 0] - ends[0, 0])
        z = ends[0, 2] + t * (ends[1, 2] - ends[0, 2])
        # Seen, the hit is in front of the eye and not beyond the far plane (ndc z <= 1).
        cz = m[2, 0] * x + m[2, 2] * z + m[2, 3]
        cw = m[3, 0] * x + m[3, 2] * z + m[3, 3]
        if not (np.isfinite(x) and np.isfinite(z) and cw > 0 and cz <= cw):
            return i
        hits[i, 0], hits[i, 1], hits[i, 2] = x, 0.0, z
    return -1


def flat_view(matrix: np.ndarray, width: float, height: float) -> np.ndarray:
    """``[matrix (16, row-major), width, height]``: a view-projection and its canvas as the compiled
    projections read them.

    >>> flat_view(np.eye(4), 800, 600).shape
    (18,)
    """
    return np.concatenate([np.asarray(matrix, dtype=float).ravel(), [width, height]])


@njit(cache=True, error_model="numpy")
def project_point(view, x, y, z):
    """Canvas pixel ``(x_px, y_px)`` and clip ``w`` of world point ``(x, y, z)`` through ``view``
    (:func:`flat_view`).

    Compiled so that the search kernels project candidates with exactly the
    arithmetic of ``Camera.project``; the view is flat so that hot loops read
    it without making an array of it each time.
    """
    cx = view[0] * x + view[1] * y + view[2] * z + view[3]
    cy = view[4] * x + view[5] * y + view[6] * z + view[7]
    cw = view[12] * x + view[13] * y + view[14] * z + view[15]
    return (cx / cw + 1.0) * 0.5 * view[16], (1.0 - cy / cw) * 0.5 * view[17], cw


@njit(cache=True, error_model="numpy")
def project_points(view, points, pixels, w):
    """Fill ``pixels (N, 2)`` and clip ``w (N,)`` for ``points (N, 3)`` through ``view`` (:func:`flat_view`)."""
    for i in range(points.shape[0]):
        pixels[i, 0], pixels[i, 1], w[i] = project_point(view, points[i, 0], points[i, 1], points[i, 2])


def perspective(fov_deg: float, aspect: float, near: float, far: float) -> np.ndarray:
    """three.js ``PerspectiveCamera.projectionMatrix`` (``makePerspective``, WebGL clip space, zoom 1)."""
    top = near * math.tan(math.radians(fov_deg) / 2)
    left = -aspect * top
    x, y = near / -left, near / top  # 2 near / (right - left), 2 near / (top - bottom)
    c, d = -(far + near) / (far - near), -2 * far * near / (far - near)
    return np.array([[x, 0, 0, 0], [0, y, 0, 0], [0, 0, c, d], [0, 0, -1, 0]], dtype=float)


def view_matrix(eye: np.ndarray, target: np.ndarray, up: np.ndarray) -> np.ndarray:
    """three.js ``camera.matrixWorldInverse`` after ``camera.position = eye; camera.lookAt(target)``."""
    z = eye - target
    if not z.any():
        z = np.array([0.0, 0.0, 1.0])
    z = z / np.linalg.norm(z)
    x = np.cross(up, z)
    if not x.any():
        # three.js nudges z off an up-parallel view direction the same way.
        z = z + (np.array([0.0001, 0, 0]) if abs(up[2]) == 1 else np.array([0, 0, 0.0001]))
        z = z / np.linalg.norm(z)
        x = np.cross(up, z)
    x = x / np.linalg.norm(x)
    y = np.cross(z, x)
    rotation = np.column_stack([x, y, z])
    view = np.eye(4)
    view[:3, :3] = rotation.T
    view[:3, 3] = -rotation.T @ eye
    return view


def _check_canvas(width: float, height: float) -> None:
    for name, size in (("width", width), ("height", height)):
        if isinstance(size, bool) or not isinstance(size, (int, float)) or not (0 < size < math.inf):
            raise CameraError(f"the canvas {name} must be a positive number of pixels, got {size!r}")


def _vector3(value: Sequence[float], name: str) -> np.ndarray:
    try:
        v = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise CameraError(f"camera {name} must be 3 numbers, got {value!r}") from None
    if v.shape != (3,) or not np.all(np.isfinite(v)):
        raise CameraError(f"camera {name} must be 3 finite numbers, got {value!r}")
    return v
