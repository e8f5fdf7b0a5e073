"""NURBS curves of DXF SPLINE entities, flattened to points (OpenSCAD 2021.01 skips SPLINE)."""

from __future__ import annotations

import itertools

import numpy as np

__all__ = ["SEGMENTS_PER_SPAN", "spline_points"]

SEGMENTS_PER_SPAN = 20
"""Segments per non-empty knot span, as many as libsvg gives a Bézier curve."""


def _basis(t: np.ndarray, knots: np.ndarray, degree: int, count: int) -> np.ndarray:
    """(len(t), count) B-spline basis values by the Cox-de Boor recursion, vectorized over t."""
    last = knots[count]
    # Degree 0: the span holding t; t at the curve's end belongs to the last non-empty span.
    n = ((knots[None, :-1] <= t[:, None]) & (t[:, None] < knots[None, 1:])).astype(np.float64)
    at_end = t >= last
    if at_end.any():
        span = np.nonzero(knots[:-1] < last)[0].max()
        n[at_end] = 0.0
        n[at_end, span] = 1.0
    for p in range(1, degree + 1):
        left_den = knots[p:-1] - knots[:-p - 1]
        right_den = knots[p + 1:] - knots[1:-p]
        with np.errstate(divide="ignore", invalid="ignore"):
            left = np.where(left_den > 0, (t[:, None] - knots[None, :-p - 1]) / left_den, 0.0)
            right = np.where(right_den > 0, (knots[None, p + 1:] - t[:, None]) / right_den, 0.0)
        n = left * n[:, :-1] + right * n[:, 1:]
    return n[:, :count]


def spline_points(control: np.ndarray, knots: np.ndarray, degree: int,
                  weights: np.ndarray | None = None, *,
                  segments_per_span: int = SEGMENTS_PER_SPAN) -> np.ndarray:
    """Points along a (rational) B-spline, from its first knot in range to its last.

    Args:
        control: (n, 2) control points.
        knots: n + degree + 1 non-decreasing knot values.
        degree: the curve's degree (1 to n - 1).
        weights: n positive weights for a rational curve; None for all ones.
        segments_per_span: segments in each non-empty knot span.
    """
    count = len(control)
    t0, t1 = knots[degree], knots[count]
    spans = np.unique(knots[degree:count + 1])
    t = np.concatenate([np.linspace(a, b, segments_per_span, endpoint=False)
                        for a, b in itertools.pairwise(spans)] + [[t1]]) if t1 > t0 else np.array([t0])
    basis = _basis(t, knots, degree, count)
    w = np.ones(count) if weights is None else weights
    weighted = basis * w[None, :]
    return (weighted @ control) / weighted.sum(axis=1)[:, None]
