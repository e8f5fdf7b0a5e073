"""surface(): a height map from a .dat matrix or a PNG as a closed Solid, as OpenSCAD 2021.01 builds it."""

from __future__ import annotations

import os
from pathlib import Path

import manifold3d as m3d
import numpy as np

from solidgen.errors import FileFormatError, InvalidArgument
from solidgen.geom.solid import Solid
from solidgen.io.source import read_input

__all__ = ["read_heights", "surface"]

_PNG_MAGIC = b"\x89PNG\r\n\x1a\n"


def _read_dat(data: bytes, path: object) -> np.ndarray:
    """Rows of whitespace-separated numbers; '#' lines are comments; short rows are padded with 0."""
    rows: list[list[float]] = []
    for number, line in enumerate(data.decode("utf-8", errors="replace").splitlines(), start=1):
        text = line.strip()
        if not text or text.startswith("#"):
            continue
        try:
            rows.append([float(t) for t in text.split()])
        except ValueError:
            bad = next(t for t in text.split() if not _is_float(t))
            raise FileFormatError(path, f"illegal value {bad!r}; a .dat row holds numbers only",
                                  line=number) from None
    width = max((len(r) for r in rows), default=0)
    out = np.zeros((len(rows), width))
    for i, r in enumerate(rows):
        out[i, :len(r)] = r
    return out


def _is_float(token: str) -> bool:
    try:
        float(token)
    except ValueError:
        return False
    return True


def _read_png(data: bytes, path: object, invert: bool) -> np.ndarray:
    import io

    from PIL import Image, UnidentifiedImageError

    try:
        image = Image.open(io.BytesIO(data))
        image.load()
    except (UnidentifiedImageError, OSError) as e:
        raise FileFormatError(path, f"cannot read the PNG image: {e}") from None
    if image.mode.startswith("I"):
        # 16-bit grey: lodepng keeps the high byte when OpenSCAD asks it for 8-bit RGBA.
        grey = np.asarray(image, dtype=np.int64) >> 8
        img = np.repeat(grey[..., None], 3, axis=2).astype(np.float64)
    else:
        img = np.asarray(image.convert("RGB"), dtype=np.float64)
    pixel = 0.2126 * img[..., 0] + 0.7152 * img[..., 1] + 0.0722 * img[..., 2]
    # OpenSCAD 2021.01 inverts as 1 - pixel on the 0..255 scale (not 255 - pixel); kept for equal output.
    z = 100.0 / 255 * (1 - pixel if invert else pixel)
    # The image's top row is the far edge (largest y).
    return z[::-1]


def read_heights(file: str | os.PathLike, *, invert: bool = False) -> np.ndarray:
    """The height matrix surface() reads: rows are y, columns x; a PNG's luminance mapped to 0..100.

    Raises:
        FileFormatError: for a missing or empty file, a bad number (naming the line) or a broken PNG.
    """
    data = read_input(file)
    if data.startswith(_PNG_MAGIC):
        return _read_png(data, file, invert)
    return _read_dat(data, file)


def surface(file: str | os.PathLike, center: bool = False, invert: bool = False,
            convexity: int = 1) -> Solid:
    """The solid under a height map, down to a base at min(heights) - 1 (or 0 if lower), as OpenSCAD.

    Each cell is four triangles meeting at a centre vertex whose height is the mean
    of the cell's corners; `center` centres it in x and y; `invert` applies to PNG
    images only (as in OpenSCAD); `convexity` is accepted for OpenSCAD's signature.

    Raises:
        FileFormatError: see `read_heights`.
        InvalidArgument: if `convexity` is not a positive integer.
    """
    if int(convexity) < 1:
        raise InvalidArgument(f"convexity must be a positive integer, got {convexity!r}")
    z = read_heights(file, invert=invert)
    if z.ndim != 2 or z.shape[0] < 2 or z.shape[1] < 2:
        return Solid.empty()
    return _height_solid(z, center, Path(file).name)


def _height_solid(z: np.ndarray, center: bool, name: str) -> Solid:
    rows, cols = z.shape
    base = min(float(z.min()) - 1.0, 0.0)
    ox = -(cols - 1) / 2.0 if center else 0.0
    oy = -(rows - 1) / 2.0 if center else 0.0
    ii, jj = np.meshgrid(np.arange(rows), np.arange(cols), indexing="ij")
    grid = np.column_stack([jj.ravel() + ox, ii.ravel() + oy, z.ravel()])
    ci, cj = np.meshgrid(np.arange(rows - 1), np.arange(cols - 1), indexing="ij")
    mid = (z[:-1, :-1] + z[:-1, 1:] + z[1:, :-1] + z[1:, 1:]) / 4.0
    centres = np.column_stack([cj.ravel() + 0.5 + ox, ci.ravel() + 0.5 + oy, mid.ravel()])
    # The perimeter, counter-clockwise from (0, 0), as grid indices; the base copies it at `base`.
    ring = np.concatenate([
        np.arange(cols - 1),                                   # bottom edge, left to right
        np.arange(rows - 1) * cols + cols - 1,                 # right edge, upwards
        (rows - 1) * cols + np.arange(cols - 1, 0, -1),        # top edge, right to left
        np.arange(rows - 1, 0, -1) * cols])                    # left edge, downwards
    floor = grid[ring].copy()
    floor[:, 2] = base
    verts = np.concatenate([grid, centres, floor])
    n_grid, n_cent = len(grid), len(centres)
    v1 = (ci * cols + cj).ravel()
    v2, v3, v4 = v1 + 1, v1 + cols, v1 + cols + 1
    vx = n_grid + np.arange(n_cent)
    top = np.concatenate([np.column_stack(t) for t in
                          ((v1, v2, vx), (v2, v4, vx), (v4, v3, vx), (v3, v1, vx))])
    k = len(ring)
    b = n_grid + n_cent + np.arange(k)
    bn = np.roll(b, -1)
    rn = np.roll(ring, -1)
    # Walls: outward faces between each perimeter edge and its copy on the base.
    walls = np.concatenate([np.column_stack([b, bn, rn]), np.column_stack([b, rn, ring])])
    tris = np.asarray(m3d.triangulate([floor[:, :2]]), dtype=np.int64).reshape(-1, 3)
    bottom = (n_grid + n_cent + tris)[:, ::-1]
    return Solid.from_arrays(verts, np.concatenate([top, walls, bottom]), what=f"surface({name})")
