"""Flat Phong-ish shading: each face's colour lit by a key light, a fill light and ambient.

Lights are fixed to the camera (as OpenSCAD's are), so every view reads the
same way: faces turned up and toward the viewer are brightest. Faces seen
from behind take the back-face colour.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from solidgen.geom.mesh import Mesh
from solidgen.render import colors
from solidgen.render.camera import Camera
from solidgen.render.raster import Raster


def _unit(v: tuple[float, float, float]) -> np.ndarray:
    a = np.asarray(v, dtype=np.float64)
    return a / np.linalg.norm(a)


# Eye space: +X right, +Y up, +Z toward the viewer. Directions point toward the lights.
# Tuned so that a box in OpenSCAD's default view reads as there: top 1.0, right 0.7, front 0.6.
KEY_LIGHT = _unit((0.4, 0.5, 0.77))
KEY = 0.72
FILL_LIGHT = _unit((-0.25, -0.3, 0.92))
FILL = 0.2
AMBIENT = 0.32
SPECULAR = 0.10
SHININESS = 32.0


class EyeFaces(NamedTuple):
    """Per-face geometry in eye space (the eye at the origin looking down -Z)."""

    normals: np.ndarray  # (m, 3) unit normals (zero for degenerate faces)
    offsets: np.ndarray  # (m,) plane offsets d, the plane being n . p = d
    to_eye: np.ndarray   # (m, 3) unit direction from the face toward the eye


def eye_space_faces(mesh: Mesh, camera: Camera) -> EyeFaces:
    """Normals, planes and view directions of every face, as the camera sees them."""
    view = camera.view_matrix()
    tri = (mesh.vertices @ view[:3, :3].T + view[:3, 3])[mesh.faces]
    normals = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
    length = np.linalg.norm(normals, axis=1, keepdims=True)
    normals = np.divide(normals, length, out=np.zeros_like(normals), where=length > 0)
    offsets = np.einsum("ij,ij->i", normals, tri[:, 0])
    if camera.is_perspective:
        # The eye is at the origin, so minus the centroid (at any positive scale) points at it.
        to_eye = -(tri[:, 0] + tri[:, 1] + tri[:, 2])
        length = np.linalg.norm(to_eye, axis=1, keepdims=True)
        to_eye = np.divide(to_eye, length, out=np.zeros_like(to_eye), where=length > 0)
    else:
        to_eye = np.broadcast_to(np.array([0.0, 0.0, 1.0]), normals.shape)
    return EyeFaces(normals, offsets, to_eye)


def base_colors(mesh: Mesh, color: np.ndarray | None) -> np.ndarray:
    """(m, 3) RGB of each face: `color` if given, else the mesh's face colours, else OpenSCAD's yellow."""
    if color is not None:
        return np.tile(np.asarray(color, dtype=np.float64)[:3], (mesh.n_faces, 1))
    if mesh.face_colors is not None:
        return np.asarray(mesh.face_colors[:, :3], dtype=np.float64)
    return np.tile(colors.FACE, (mesh.n_faces, 1))


def face_shades(mesh: Mesh, faces: EyeFaces, *, color: np.ndarray | None = None) -> np.ndarray:
    """(m, 3) lit RGB in [0, 1] of every face (flat shading), from its eye-space geometry."""
    normals, _, to_eye = faces
    facing = np.einsum("ij,ij->i", normals, to_eye) >= 0
    # A face seen from behind is lit as if its normal pointed at the viewer.
    normals = np.where(facing[:, None], normals, -normals)
    base = np.where(facing[:, None], base_colors(mesh, color), colors.BACK_FACE)
    # Capped at 1, so that a face turned to the light shows its own colour, not a washed-out one.
    diffuse = np.minimum(AMBIENT + KEY * np.clip(normals @ KEY_LIGHT, 0, None)
                         + FILL * np.clip(normals @ FILL_LIGHT, 0, None), 1.0)
    halfway = KEY_LIGHT + to_eye
    halfway /= np.linalg.norm(halfway, axis=1, keepdims=True)
    specular = SPECULAR * np.clip(np.einsum("ij,ij->i", normals, halfway), 0, None) ** SHININESS
    return np.clip(base * diffuse[:, None] + specular[:, None], 0, 1)


def shade(mesh: Mesh, raster: Raster, faces: EyeFaces, *, background: np.ndarray,
          color: np.ndarray | None = None) -> np.ndarray:
    """(H, W, 3) uint8 picture: each pixel its face's shade, or the background."""
    table = np.zeros((mesh.n_faces + 1, 4))
    if mesh.n_faces:
        table[:-1, :3] = face_shades(mesh, faces, color=color)
    # The background sits in the last row, which face index -1 selects.
    table[-1, :3] = background
    # Gathering one uint32 per pixel (RGB plus a pad byte) is several times faster than three bytes.
    packed = np.round(table * 255).astype(np.uint8).view(np.uint32).reshape(-1)
    image = packed[raster.face].view(np.uint8).reshape(*raster.shape, 4)
    return image[:, :, :3]
