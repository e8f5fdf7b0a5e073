"""Feature lines from the face-index buffer: silhouettes, occlusion contours and creases.

Two neighbouring pixels that see different faces are on a line when one of
them sees nothing, when the faces' normals differ by more than the crease
angle, or when the surface jumps in depth between them (one face passes in
front of another). The nearer of the two pixels is marked. The pixel pass
is a numba kernel (solidgen.render._kernel).
"""

from __future__ import annotations

import math

import numpy as np

from solidgen.render.camera import Camera
from solidgen.render.raster import Raster
from solidgen.render.shading import EyeFaces

CREASE_ANGLE = 30.0  # degrees
# A depth jump is a contour when it exceeds this many pixel footprints (more for surfaces seen edge-on).
DEPTH_JUMP = 1.5


def edge_mask(raster: Raster, faces: EyeFaces, camera: Camera, *,
              crease_angle: float = CREASE_ANGLE) -> np.ndarray:
    """(H, W) bool: pixels on a silhouette, an occlusion contour or a crease sharper than `crease_angle`."""
    mask = np.zeros(raster.shape, dtype=bool)
    if not len(faces.normals):
        return mask
    from solidgen.render._kernel import feature_lines

    normals, offsets, _ = faces
    height, width = raster.shape
    half_h = camera.half_height(1.0)
    feature_lines(raster.face, raster.depth, normals, offsets, camera.is_perspective,
                  half_h * width / height, half_h, math.cos(math.radians(crease_angle)), DEPTH_JUMP, mask)
    return mask


def thicken(mask: np.ndarray, width: int) -> np.ndarray:
    """The mask grown right and down to lines `width` pixels wide."""
    grown = mask.copy()
    height, cols = mask.shape
    for dy in range(width):
        for dx in range(width):
            grown[dy:, dx:] |= mask[:height - dy, :cols - dx]
    return grown
