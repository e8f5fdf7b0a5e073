"""Polygons to triangles, with the face checks every mesh reader shares."""

from __future__ import annotations

import os

import numpy as np

from solidgen.errors import FileFormatError
from solidgen.io.text import Where


def polygons_to_triangles(flat: np.ndarray, counts: np.ndarray, n_vertices: int,
                          path: str | os.PathLike, where: Where, *,
                          base: int = 0) -> tuple[np.ndarray, np.ndarray]:
    """Fan-triangulate polygons given as concatenated 0-based corner indices.

    Args:
        flat: every polygon's corner indices, one polygon after another.
        counts: corners per polygon.
        n_vertices: how many vertices the indices may refer to.
        path: the file, for messages.
        where: place of polygon i for messages ({"line": n} or {"element": ...}).
        base: added to indices in messages, so they read as the file writes them.

    Returns:
        (triangles (t, 3) int64, polygon index of each triangle (t,)).

    Raises:
        FileFormatError: for a polygon with fewer than 3 corners or an index out of range.
    """
    flat = np.asarray(flat, dtype=np.int64)
    counts = np.asarray(counts, dtype=np.int64)
    if len(counts) and counts.min() < 3:
        p = int(np.argmin(counts))
        raise FileFormatError(path, f"face {p} has {counts[p]} corners; a face needs at least 3", **where(p))
    bad = (flat < 0) | (flat >= n_vertices)
    if bad.any():
        k = int(np.argmax(bad))
        p = int(np.searchsorted(np.cumsum(counts), k, side="right"))
        raise FileFormatError(
            path, f"face {p} refers to vertex {flat[k] + base}, but there are {n_vertices} vertices "
            f"(valid indices {base} to {n_vertices - 1 + base})", **where(p))
    if len(counts) and counts.max() == 3 and counts.min() == 3:
        return flat.reshape(-1, 3), np.arange(len(counts))
    # Triangle j of polygon p is (c0, c_{j+1}, c_{j+2}) where c are p's corners.
    starts = np.cumsum(counts) - counts
    per = counts - 2
    owner = np.repeat(np.arange(len(counts)), per)
    local = np.arange(int(per.sum())) - np.repeat(np.cumsum(per) - per, per) + 1
    first = starts[owner]
    triangles = np.column_stack([flat[first], flat[first + local], flat[first + local + 1]])
    return triangles, owner
