"""Camera: eye, centre, up and projection, with OpenSCAD's gimbal and vector cameras.

Angles are OpenSCAD's viewport rotation `$vpr` in degrees: [0, 0, 0] looks
straight down with +Y up the picture; the default [55, 0, 25] looks down
from the front right, so +X runs to the lower right, +Y to the upper right
and +Z up.
"""

from __future__ import annotations

import math
import re
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from solidgen.errors import InvalidArgument

DEFAULT_ROTATION = (55.0, 0.0, 25.0)  # OpenSCAD's default $vpr
TOP_ROTATION = (0.0, 0.0, 0.0)        # looking down -Z, +Y up the picture
DEFAULT_FOV = 22.5                    # OpenSCAD's default $vpf, vertical, degrees
DEFAULT_DISTANCE = 140.0              # OpenSCAD's default $vpd
PROJECTIONS = ("perspective", "ortho")

_NUMBER = re.compile(r"[+-]?(\d+\.?\d*|\.\d+)([eE][+-]?\d+)?")


def _rotation(axis: int, degrees: float) -> np.ndarray:
    """Right-handed rotation about a coordinate axis (as OpenGL's glRotated)."""
    c, s = math.cos(math.radians(degrees)), math.sin(math.radians(degrees))
    i, j = [(1, 2), (2, 0), (0, 1)][axis]
    m = np.eye(3)
    m[i, i], m[i, j], m[j, i], m[j, j] = c, -s, s, c
    return m


def gimbal_basis(rotate: Sequence[float]) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """World directions (right, up, back toward the eye) of a camera with OpenSCAD rotation `rotate`.

    OpenSCAD's view is lookAt((0, -d, 0) -> origin, up +Z) after rotating the
    world by Rx(90 - rx) Ry(-ry) Rz(-rz); the camera axes in world space are
    that rotation's inverse applied to +X, +Z and -Y.
    """
    rx, ry, rz = (float(a) for a in rotate)
    inverse = (_rotation(0, 90 - rx) @ _rotation(1, -ry) @ _rotation(2, -rz)).T
    return inverse[:, 0], inverse[:, 2], -inverse[:, 1]


@dataclass(frozen=True, eq=False)
class Camera:
    """A pinhole (or orthographic) camera; immutable.

    Attributes:
        eye: (3,) position of the eye.
        center: (3,) the point looked at, in the middle of the picture.
        up: (3,) a direction that points up the picture (need not be orthogonal).
        fov: vertical field of view in degrees. An orthographic camera shows a
            height of 2 * distance * tan(fov / 2), as OpenSCAD's does.
        projection: 'perspective' or 'ortho'.
    """

    eye: np.ndarray
    center: np.ndarray
    up: np.ndarray = (0.0, 0.0, 1.0)  # type: ignore[assignment]
    fov: float = DEFAULT_FOV
    projection: str = "perspective"

    def __post_init__(self) -> None:
        arrays = {}
        for name in ("eye", "center", "up"):
            a = np.array(getattr(self, name), dtype=np.float64).reshape(-1)
            if a.shape != (3,) or not np.all(np.isfinite(a)):
                raise InvalidArgument(f"camera {name} must be 3 finite numbers, got {getattr(self, name)!r}")
            a.setflags(write=False)
            arrays[name] = a
        if not 0 < self.fov < 180:
            raise InvalidArgument(f"camera fov must be between 0 and 180 degrees, got {self.fov}")
        if self.projection not in PROJECTIONS:
            raise InvalidArgument(f"camera projection must be one of {PROJECTIONS}, got {self.projection!r}")
        forward = arrays["center"] - arrays["eye"]
        if not np.linalg.norm(forward) > 0:
            raise InvalidArgument("camera eye and center must differ")
        up = arrays["up"]
        if np.linalg.norm(np.cross(forward, up)) <= 1e-12 * np.linalg.norm(forward) * np.linalg.norm(up):
            raise InvalidArgument("camera up must not be parallel to the viewing direction")
        for name, a in arrays.items():
            object.__setattr__(self, name, a)
        object.__setattr__(self, "fov", float(self.fov))

    # -- construction -------------------------------------------------------------

    @classmethod
    def gimbal(cls, translate: Sequence[float] = (0.0, 0.0, 0.0), rotate: Sequence[float] = DEFAULT_ROTATION,
               distance: float = DEFAULT_DISTANCE, *, fov: float = DEFAULT_FOV,
               projection: str = "perspective") -> Camera:
        """OpenSCAD's gimbal camera: looks at `translate` ($vpt) from `distance` ($vpd) at `rotate` ($vpr)."""
        if not (distance > 0 and math.isfinite(distance)):
            raise InvalidArgument(f"camera distance must be positive, got {distance}")
        _, up, back = gimbal_basis(rotate)
        center = np.asarray(translate, dtype=np.float64)
        return cls(center + distance * back, center, up, fov, projection)

    @classmethod
    def from_openscad(cls, spec: str, *, fov: float = DEFAULT_FOV, projection: str = "perspective") -> Camera:
        """Parse OpenSCAD's `--camera` value.

        Seven numbers `translate_x,y,z,rot_x,y,z,dist` give a gimbal camera;
        six numbers `eye_x,y,z,center_x,y,z` a vector camera, which OpenSCAD
        turns into the gimbal camera with no roll that has that eye and centre.

        Raises:
            InvalidArgument: if `spec` is not 6 or 7 comma-separated numbers, or
                describes no camera (zero distance, eye at centre).
        """
        expected = ("expected 7 numbers translate_x,y,z,rot_x,y,z,dist (gimbal camera) "
                    "or 6 numbers eye_x,y,z,center_x,y,z (vector camera)")
        if not isinstance(spec, str):
            raise InvalidArgument(f"camera must be a string, got {type(spec).__name__}; {expected}")
        fields = [f.strip() for f in spec.split(",")]
        for i, field in enumerate(fields):
            if not _NUMBER.fullmatch(field):
                raise InvalidArgument(f"camera {spec!r}: field {i + 1} {field!r} is not a number; {expected}")
        values = [float(f) for f in fields]
        if not all(math.isfinite(v) for v in values):
            raise InvalidArgument(f"camera {spec!r}: numbers must be finite; {expected}")
        if len(values) == 7:
            if values[6] <= 0:
                raise InvalidArgument(f"camera {spec!r}: distance must be positive, got {fields[6]}")
            return cls.gimbal(values[:3], values[3:6], values[6], fov=fov, projection=projection)
        if len(values) == 6:
            eye, center = np.array(values[:3]), np.array(values[3:])
            direction = center - eye
            distance = float(np.linalg.norm(direction))
            if distance == 0:
                raise InvalidArgument(f"camera {spec!r}: eye and center must differ")
            # OpenSCAD's Camera::setup: azimuth from the horizontal direction, then elevation.
            dx, dy, dz = direction
            if dx == 0 and dy == 0:
                rot_z = 0.0 if dz < 0 else 180.0
            else:
                rot_z = -math.degrees(math.atan2(dy, dx)) + 90
            rot_x = -math.degrees(math.atan2(dz, math.hypot(dx, dy)))
            return cls.gimbal(center, (90 - rot_x, 0.0, -rot_z), distance, fov=fov, projection=projection)
        raise InvalidArgument(f"camera {spec!r} has {len(values)} numbers; {expected}")

    @classmethod
    def frame(cls, bounds_min: Sequence[float], bounds_max: Sequence[float], *, width: int, height: int,
              rotate: Sequence[float] = DEFAULT_ROTATION, fov: float = DEFAULT_FOV,
              projection: str = "perspective", margin: float = 0.08) -> Camera:
        """A camera at rotation `rotate` that shows the whole box, centred, with `margin` to spare.

        The distance is the least at which all eight corners of the box fall
        inside the picture shrunk by `margin` (a fraction of its half-size);
        since the box is convex, so does everything in it. 2D bounds are taken
        at z = 0; an empty or point box is shown as a unit box around it.
        """
        lo = np.zeros(3)
        hi = np.zeros(3)
        lo[:len(bounds_min)] = bounds_min
        hi[:len(bounds_max)] = bounds_max
        if not (np.all(np.isfinite(lo)) and np.all(np.isfinite(hi)) and np.all(hi >= lo)):
            raise InvalidArgument(
                f"bounds must be finite with min <= max, got {lo.tolist()} .. {hi.tolist()}")
        if width < 1 or height < 1:
            raise InvalidArgument(f"picture size must be positive, got {width}x{height}")
        if not 0 <= margin < 1:
            raise InvalidArgument(f"margin must be in [0, 1), got {margin}")
        center = (lo + hi) / 2
        half = (hi - lo) / 2
        if not half.max() > 0:
            half = np.full(3, 0.5)
        corners = center + half * np.array([[x, y, z] for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)])
        right, up, back = gimbal_basis(rotate)
        q = corners - center
        x, y, z = np.abs(q @ right), np.abs(q @ up), q @ back
        tan_y = math.tan(math.radians(fov) / 2) * (1 - margin)
        tan_x = tan_y * width / height
        if projection == "ortho":
            distance = max((y / tan_y).max(), (x / tan_x).max())
        else:
            # A corner at depth (distance - z) fits when |y| <= (distance - z) * tan_y, likewise x.
            distance = max((z + y / tan_y).max(), (z + x / tan_x).max())
        return cls(center + distance * back, center, up, fov, projection)

    # -- measures -----------------------------------------------------------------

    @property
    def distance(self) -> float:
        return float(np.linalg.norm(self.center - self.eye))

    @property
    def is_perspective(self) -> bool:
        return self.projection == "perspective"

    def half_height(self, depth: float = 1.0) -> float:
        """Half the height of the picture in world units, at `depth` in front of the eye.

        For an orthographic camera it is the same at every depth:
        distance * tan(fov / 2).
        """
        t = math.tan(math.radians(self.fov) / 2)
        return t * depth if self.is_perspective else t * self.distance

    def basis(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Orthonormal (right, up, back) in world space; `back` points from the centre to the eye."""
        back = self.eye - self.center
        back = back / np.linalg.norm(back)
        right = np.cross(self.up, back)
        right /= np.linalg.norm(right)
        return right, np.cross(back, right), back

    # -- matrices -----------------------------------------------------------------

    def view_matrix(self) -> np.ndarray:
        """4x4 world-to-eye matrix (OpenGL's: the eye at the origin looking down -Z, +Y up)."""
        right, up, back = self.basis()
        m = np.eye(4)
        m[0, :3], m[1, :3], m[2, :3] = right, up, back
        m[:3, 3] = -m[:3, :3] @ self.eye
        return m

    def projection_matrix(self, aspect: float, *, near: float | None = None,
                          far: float | None = None) -> np.ndarray:
        """4x4 eye-to-clip matrix (OpenGL's) for a picture `aspect` = width / height wide.

        Near and far default to OpenSCAD's: 0.1 and 100 times the distance for
        perspective, +-100 times it for ortho.
        """
        d = self.distance
        h = self.half_height()
        m = np.zeros((4, 4))
        m[0, 0] = 1 / (h * aspect)
        m[1, 1] = 1 / h
        if self.is_perspective:
            n = 0.1 * d if near is None else near
            f = 100 * d if far is None else far
            m[2, 2] = (f + n) / (n - f)
            m[2, 3] = 2 * f * n / (n - f)
            m[3, 2] = -1
        else:
            n = -100 * d if near is None else near
            f = 100 * d if far is None else far
            m[2, 2] = -2 / (f - n)
            m[2, 3] = -(f + n) / (f - n)
            m[3, 3] = 1
        return m

    def __repr__(self) -> str:
        e, c = np.round(self.eye, 4).tolist(), np.round(self.center, 4).tolist()
        return f"Camera(eye={e}, center={c}, fov={self.fov:g}, projection={self.projection!r})"
