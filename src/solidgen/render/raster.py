"""Z-buffer rasterization: a mesh seen by a camera as per-pixel face indices and depths.

Vertices are transformed once with numpy; the triangles are filled by a
numba kernel (solidgen.render._kernel, imported on the first picture).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from solidgen.geom.mesh import Mesh
from solidgen.render.camera import Camera

# Perspective faces are clipped this far in front of the eye, as a fraction of the camera distance.
NEAR = 1e-3


@dataclass(frozen=True, eq=False)
class Raster:
    """What a camera sees at each pixel (row 0 at the top).

    Attributes:
        face: (H, W) int32 index of the face seen, -1 where none is.
        depth: (H, W) float32 distance in front of the eye along the viewing
            axis, +inf where no face is.
    """

    face: np.ndarray
    depth: np.ndarray

    @property
    def shape(self) -> tuple[int, int]:
        return self.face.shape  # type: ignore[return-value]


def project(points: np.ndarray, camera: Camera, *, width: int, height: int) -> tuple[np.ndarray, np.ndarray]:
    """Clip-space (x, y, w) of world points, and their pixel coordinates (x right, y down).

    Pixel coordinates are only meaningful where w > 0.
    """
    points = np.asarray(points, dtype=np.float64).reshape(-1, 3)
    m = camera.projection_matrix(width / height) @ camera.view_matrix()
    clip = points @ m[[0, 1, 3], :3].T + m[[0, 1, 3], 3]
    with np.errstate(divide="ignore", invalid="ignore"):
        pixels = np.column_stack([(clip[:, 0] / clip[:, 2] + 1) * 0.5 * width,
                                  (1 - clip[:, 1] / clip[:, 2]) * 0.5 * height])
    return clip, pixels


def view_depth(points: np.ndarray, camera: Camera) -> np.ndarray:
    """Distance of world points in front of the eye, along the viewing axis."""
    v = camera.view_matrix()
    return -(np.asarray(points, dtype=np.float64).reshape(-1, 3) @ v[2, :3] + v[2, 3])


def rasterize(mesh: Mesh, camera: Camera, *, width: int, height: int) -> Raster:
    """The face seen at every pixel centre, nearest first, with its depth.

    Faces are drawn from both sides (no culling). In perspective, faces are
    clipped to a near plane just in front of the eye; what is behind the eye
    is not drawn.
    """
    face = np.full((height, width), -1, dtype=np.int32)
    if mesh.is_empty():
        return Raster(face, np.full((height, width), np.inf, dtype=np.float32))
    from solidgen.render._kernel import rasterize_triangles

    clip, pixels = project(mesh.vertices, camera, width=width, height=height)
    depth = view_depth(mesh.vertices, camera)
    # The depth key must be affine in screen space to interpolate linearly: 1/w in perspective.
    if camera.is_perspective:
        near = NEAR * camera.distance
        with np.errstate(divide="ignore"):
            key = 1.0 / depth
    else:
        near = -np.inf
        key = -depth
    buffer = np.full((height, width), -np.inf, dtype=np.float32)
    rasterize_triangles(pixels[:, 0].copy(), pixels[:, 1].copy(), key, clip, mesh.faces, near, buffer, face)
    seen = face >= 0
    closeness = buffer[seen]
    result = np.full((height, width), np.inf, dtype=np.float32)
    result[seen] = 1.0 / closeness if camera.is_perspective else -closeness
    return Raster(face, result)
