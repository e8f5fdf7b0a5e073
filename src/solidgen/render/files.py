"""Pictures to files: PNG of a model, GIF of frames, each written atomically."""

from __future__ import annotations

import io
import os
import struct
import zlib
from collections.abc import Sequence
from typing import Any

import numpy as np

from solidgen.errors import InvalidArgument
from solidgen.io.atomic import atomic_write
from solidgen.render.camera import Camera
from solidgen.render.colors import ColorLike
from solidgen.render.picture import render


PNG_LEVEL = 1  # zlib level of png_bytes: fast, for pictures that are looked at rather than archived


def png_bytes(image: np.ndarray) -> bytes:
    """PNG encoding of an (H, W, 3) uint8 picture.

    Written here with zlib rather than through Pillow: the format is three chunks, and a picture
    from `solidgen render --preview` should not wait for Pillow's import. Rows are not filtered
    and zlib runs at level 1: on rendered pictures that is about 3x faster than level 6 for files
    about 1.4x larger (filtering rows "up" made them 20% smaller to 15% larger, for more time).
    """
    rgb = _checked(image, "image")
    height, width = rgb.shape[:2]
    rows = np.zeros((height, 1 + 3 * width), np.uint8)  # each row starts with filter type 0 (none)
    rows[:, 1:] = rgb.reshape(height, 3 * width)

    def chunk(kind: bytes, data: bytes) -> bytes:
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data))

    header = struct.pack(">IIBBBBB", width, height, 8, 2, 0, 0, 0)  # 8-bit RGB, no interlace
    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", header) + chunk(b"IDAT", zlib.compress(rows, PNG_LEVEL))
            + chunk(b"IEND", b""))


def save_png(obj: Any, path: str | os.PathLike[str], *, width: int = 1024, height: int = 768,
             camera: Camera | None = None, edges: bool = False, axes: bool = False,
             background: ColorLike | None = None, color: ColorLike | None = None,
             antialias: int = 2) -> None:
    """Render a model (options as `render`) and write it as a PNG, atomically."""
    image = render(obj, width=width, height=height, camera=camera, edges=edges, axes=axes,
                   background=background, color=color, antialias=antialias)
    atomic_write(path, png_bytes(image))


def save_gif(frames: Sequence[np.ndarray], path: str | os.PathLike[str], fps: float = 10.0, *,
             loop: bool = True) -> None:
    """Write pictures of one size as an animated GIF at `fps` frames per second, atomically.

    Raises:
        InvalidArgument: if there are no frames, they differ in size or are not
            (H, W, 3) uint8, or `fps` is not positive.
    """
    if not fps > 0:
        raise InvalidArgument(f"fps must be positive, got {fps}")
    images = [_checked(f, f"frame {i}") for i, f in enumerate(frames)]
    if not images:
        raise InvalidArgument("an animation needs at least one frame")
    for i, f in enumerate(images):
        if f.shape != images[0].shape:
            raise InvalidArgument(f"frame {i} is {f.shape[1]}x{f.shape[0]}, but frame 0 is "
                                  f"{images[0].shape[1]}x{images[0].shape[0]}; all frames must be one size")
    from PIL import Image

    pictures = [Image.fromarray(f) for f in images]
    buffer = io.BytesIO()
    options = {"loop": 0} if loop else {}
    pictures[0].save(buffer, format="GIF", save_all=True, append_images=pictures[1:],
                     duration=max(1, round(1000 / fps)), **options)
    atomic_write(path, buffer.getvalue())


def _checked(image: np.ndarray, what: str) -> np.ndarray:
    a = np.asarray(image)
    if a.ndim != 3 or a.shape[2] != 3 or a.dtype != np.uint8:
        raise InvalidArgument(f"{what} must be an (H, W, 3) uint8 RGB array, got {a.dtype} {a.shape}")
    return np.ascontiguousarray(a)
