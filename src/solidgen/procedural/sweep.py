"""Sweeps of a 2D cross-section: along a straight line (extrude), about an axis (lathe) and along a 3D path.

Every sweep returns a CSG node (a finished-geometry leaf), so it composes with
the rest of the API: ``path_extrude(circle(2), helix) - cube(10)``. The
cross-section is a Shape, a 2D node or a list of [x, y] points; its x axis
goes along the frame's normal and its y axis along the binormal. Path sweeps
use rotation-minimizing frames (`solidgen.procedural.frames`); where the tube
runs into itself the solid is made valid as `solidgen.procedural.rings` says.
Angles are in degrees, counter-clockwise about the direction of travel.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence

import numpy as np

from solidgen.csg import nodes as N
from solidgen.errors import GeometryError, InvalidArgument
from solidgen.geom.shape import Shape
from solidgen.geom.solid import Solid
from solidgen.geom.tessellation import get_fragments_from_r
from solidgen.procedural.frames import (
    Frames,
    as_path,
    rotation_minimizing_frames,
    twist_frames,
)
from solidgen.procedural.rings import RingStack, rings_to_solid

Profile = Shape | N.Node | np.ndarray | Sequence[Sequence[float]]
ScaleSpec = float | Sequence[float] | np.ndarray | Callable[[float], object]
TwistSpec = float | Callable[[float], float]


def as_shape(profile: Profile, *, what: str = "profile") -> Shape:
    """The cross-section as a Shape (a 2D node is evaluated; points become a polygon)."""
    if isinstance(profile, Shape):
        shape = profile
    elif isinstance(profile, N.Node):
        if profile.dim != 2:
            raise InvalidArgument(f"{what} must be 2D (circle, square, polygon, ...), got a {profile.dim}D node")
        shape = profile.shape()
    else:
        try:
            points = np.asarray(profile, dtype=np.float64)
        except (TypeError, ValueError):
            raise InvalidArgument(f"{what} must be a Shape, a 2D node or a list of [x, y] points, "
                                  f"got {type(profile).__name__}") from None
        if points.ndim != 2 or points.shape[1] != 2 or len(points) < 3:
            raise InvalidArgument(f"{what} must have at least 3 [x, y] points, got shape {points.shape}")
        shape = Shape.from_polygons([points])
    if shape.is_empty():
        raise InvalidArgument(f"{what} is empty: it has no area to sweep")
    return shape


def _section(shape: Shape) -> tuple[np.ndarray, tuple[int, ...], np.ndarray]:
    """The cross-section's points (m, 2), outline sizes and a CCW cap triangulation over those points."""
    outlines = shape.polygons()
    points, cap = shape.triangulate()
    return points, tuple(len(o) for o in outlines), cap


def _node(solid: Solid, what: str) -> N.Node:
    return N.Geometry(value=solid, source=what, dimension=3)


# -- per-point scale and twist --------------------------------------------------------------


def _fractions(points: np.ndarray, closed: bool) -> np.ndarray:
    """Arc-length fraction of each path point, 0 at the start and 1 at the end (the start again if closed)."""
    steps = np.linalg.norm(np.diff(points, axis=0), axis=1)
    arc = np.concatenate([[0.0], np.cumsum(steps)])
    total = arc[-1] + (np.linalg.norm(points[0] - points[-1]) if closed else 0.0)
    return arc / total


def _scales(scale: ScaleSpec, t: np.ndarray) -> np.ndarray:
    """(n, 2) x and y scale at each fraction t: a number or pair is the end value (1 at the start)."""
    if callable(scale):
        values = [np.broadcast_to(np.asarray(scale(float(x)), np.float64), (2,)) for x in t]
        out = np.array(values)
    else:
        s = np.asarray(scale, dtype=np.float64)
        if s.ndim == 0 or s.shape == (2,):
            end = np.broadcast_to(s, (2,))
            out = 1.0 + np.outer(t, end - 1.0)
        elif s.shape in ((len(t),), (len(t), 2)):
            out = np.broadcast_to(s.reshape(len(t), -1), (len(t), 2)).copy()
        else:
            raise InvalidArgument(f"scale must be a number, [sx, sy], one value per path point ({len(t)}) "
                                  f"or a function of the path fraction, got shape {s.shape}")
    if not np.isfinite(out).all() or (out <= 0).any():
        raise InvalidArgument("scale must be positive and finite everywhere along the path")
    return out


def _twists(twist: TwistSpec, t: np.ndarray) -> np.ndarray:
    """Twist angle in radians at each fraction t (a number is the total, reached at the end)."""
    if callable(twist):
        degrees = np.array([float(twist(float(x))) for x in t])
    else:
        degrees = float(twist) * t
    if not np.isfinite(degrees).all():
        raise InvalidArgument("twist must be a finite number of degrees")
    return np.radians(degrees)


# -- placing a section along frames -----------------------------------------------------------


def _miter_stretch(points: np.ndarray, frames: Frames, closed: bool) -> tuple[np.ndarray, np.ndarray]:
    """At each path corner, the bend direction in the section plane and the miter stretch 1/cos(half angle).

    A section placed in the bisector plane of a corner must be stretched along
    the bend by that factor for the tube to keep its thickness on both sides.
    """
    n = len(points)
    if closed:
        d_in = points - np.roll(points, 1, axis=0)
        d_out = np.roll(points, -1, axis=0) - points
    else:
        d_in = np.vstack([points[1] - points[0], np.diff(points, axis=0)])
        d_out = np.vstack([np.diff(points, axis=0), points[-1] - points[-2]])
    d_in /= np.linalg.norm(d_in, axis=1, keepdims=True)
    d_out /= np.linalg.norm(d_out, axis=1, keepdims=True)
    bend = d_out - d_in
    length = np.linalg.norm(bend, axis=1, keepdims=True)
    bend = np.divide(bend, length, out=np.zeros((n, 3)), where=length > 1e-12)
    cos_half = np.clip(np.einsum("ij,ij->i", frames.tangents, d_in), 0.05, 1.0)
    return bend, 1.0 / cos_half


def place_section(local: np.ndarray, frames: Frames, *,
                  miter: tuple[np.ndarray, np.ndarray] | None = None) -> np.ndarray:
    """(k, m, 3) rings: each ring's 2D points (k, m, 2) set in its frame's normal-binormal plane."""
    x, y = local[..., 0], local[..., 1]
    offsets = x[..., None] * frames.normals[:, None, :] + y[..., None] * frames.binormals[:, None, :]
    if miter is not None:
        bend, stretch = miter
        along = np.einsum("kmj,kj->km", offsets, bend)
        offsets = offsets + ((stretch - 1.0)[:, None] * along)[..., None] * bend[:, None, :]
    return frames.points[:, None, :] + offsets


def is_profile_list(profile: object) -> bool:
    """Whether `profile` is several cross-sections (a list of profiles) rather than one list of points."""
    if not isinstance(profile, (list, tuple)) or not profile:
        return False
    first = profile[0]
    return isinstance(first, (Shape, N.Node)) or np.ndim(first) == 2


def _morphed(profiles: Sequence[Profile], stations: Sequence[float] | None,
             t: np.ndarray) -> tuple[np.ndarray, tuple[int, ...]]:
    """(k, m, 2) sections blended linearly between profiles placed at arc fractions `stations`."""
    from solidgen.procedural.loft import align_outlines

    outlines = []
    for i, p in enumerate(profiles):
        polys = as_shape(p, what=f"cross-section {i}").polygons()
        if len(polys) != 1:
            raise InvalidArgument(f"cross-section {i} has {len(polys)} outlines; blended cross-sections "
                                  "must be one outline each (a single profile may have holes)")
        outlines.append(polys[0])
    at = np.linspace(0.0, 1.0, len(outlines)) if stations is None else np.asarray(stations, np.float64)
    if at.shape != (len(outlines),) or not (np.diff(at) > 0).all() or at[0] < 0 or at[-1] > 1:
        raise InvalidArgument(f"stations must be {len(outlines)} increasing fractions of the path in [0, 1], "
                              f"got {np.asarray(stations).tolist()}")
    sections = align_outlines(outlines)
    j = np.clip(np.searchsorted(at, t, side="right") - 1, 0, len(at) - 2)
    w = np.clip((t - at[j]) / (at[j + 1] - at[j]), 0.0, 1.0)[:, None, None]
    return (1 - w) * sections[j] + w * sections[j + 1], (sections.shape[1],)


def sweep_solid(profile: Profile | Sequence[Profile], frames: Frames, *, closed: bool = False,
                scale: ScaleSpec = 1.0, twist: TwistSpec = 0.0, miter: bool = True, resolve: str = "auto",
                stations: Sequence[float] | None = None) -> Solid:
    """The solid a cross-section (or cross-sections blended along the way) sweeps along given frames."""
    t = _fractions(frames.points, closed)
    if is_profile_list(profile):
        if closed:
            raise InvalidArgument("blending several cross-sections needs an open path (closed=False)")
        local, sizes = _morphed(profile, stations, t)
        cap = None
    else:
        section, sizes, cap = _section(as_shape(profile))
        local = np.broadcast_to(section, (len(t),) + section.shape)
    twists = _twists(twist, t)
    if closed:
        total = math.degrees(_twists(twist, np.array([1.0]))[0])
        if abs(total / 360.0 - round(total / 360.0)) > 1e-9:
            raise InvalidArgument(f"a closed sweep's twist must be a whole number of turns (a multiple of 360), "
                                  f"got {total:g}")
    scales = _scales(scale, t)
    if closed and not np.allclose(_scales(scale, np.array([1.0]))[0], scales[0]):
        raise InvalidArgument("a closed sweep must end at the scale it starts with")
    local = local * scales[:, None, :]
    if np.any(twists):
        frames = twist_frames(frames, twists)
    stretch = _miter_stretch(frames.points, frames, closed) if miter else None
    rings = place_section(local, frames, miter=stretch)
    stack = RingStack.build(rings, sizes, cap, closed=closed, centers=frames.points,
                            local=local if cap is None else None)
    return rings_to_solid(stack, resolve=resolve, what="the sweep")


# -- public sweeps -------------------------------------------------------------------------------


def path_extrude(profile: Profile | Sequence[Profile], path: Sequence[Sequence[float]] | np.ndarray, *,
                 closed: bool = False, twist: TwistSpec = 0.0, scale: ScaleSpec = 1.0,
                 up: Sequence[float] | None = None, miter: bool = True, resolve: str = "auto",
                 stations: Sequence[float] | None = None) -> N.Node:
    """Sweep a cross-section (or several, blended) along a 3D polyline with rotation-minimizing frames.

    Args:
        profile: the cross-section (Shape, 2D node or [x, y] points), placed
            with its origin on the path; or a list of them (one outline each,
            any vertex counts), blended linearly between their `stations`.
        path: (n, 3) points (or (n, 2), at z = 0).
        closed: join the end to the start (a ring); no caps then.
        twist: degrees turned about the path by the end (or a function of the
            arc-length fraction in [0, 1] giving degrees).
        scale: the section's scale at the end, a number or [sx, sy], reached
            linearly along the arc; or one per path point; or a function of the
            fraction.
        up: the first frame's binormal (the section's y axis) leans toward it; +Z by default.
        miter: stretch sections at corners so sharp bends keep the tube's thickness.
        resolve: 'auto', 'union' or 'none': how a tube that meets itself is made
            valid (see `solidgen.procedural.rings`).
        stations: with several cross-sections, the arc-length fraction of the
            path (0 to 1, increasing) where each one sits; evenly spread by default.

    Raises:
        InvalidArgument: for a bad profile or path, or a closed sweep whose
            twist is not whole turns or whose scale does not return to its start.
    """
    points = as_path(path)
    frames = rotation_minimizing_frames(points, closed=closed, up=None if up is None else np.asarray(up, float))
    solid = sweep_solid(profile, frames, closed=closed, scale=scale, twist=twist, miter=miter, resolve=resolve,
                        stations=stations)
    return _node(solid, "path_extrude")


sweep = path_extrude


def extrude(profile: Profile, vector: float | Sequence[float] = 1.0, *, twist: float = 0.0,
            scale: ScaleSpec = 1.0, slices: int | None = None) -> N.Node:
    """Sweep a cross-section along a straight line from the origin to `vector` (a height: along +Z).

    Along +Z the section's x and y stay the world's x and y, as linear_extrude.
    Twist is counter-clockwise seen from the end (OpenSCAD's linear_extrude
    turns clockwise); `slices` defaults to one per 5 degrees of twist, else 1.
    """
    v = np.array([0.0, 0.0, float(vector)]) if np.ndim(vector) == 0 else np.asarray(vector, np.float64)
    if v.shape != (3,) or not np.isfinite(v).all() or np.linalg.norm(v) == 0:
        raise InvalidArgument(f"extrude needs a non-zero height or [x, y, z] vector, got {vector!r}")
    if slices is None:
        slices = max(1, math.ceil(abs(twist) / 5.0))
        if callable(scale) or np.ndim(scale) and np.asarray(scale).shape != (2,):
            slices = max(slices, 16)
    if not isinstance(slices, (int, np.integer)) or slices < 1:
        raise InvalidArgument(f"slices must be a whole number >= 1, got {slices!r}")
    points = np.outer(np.linspace(0.0, 1.0, int(slices) + 1), v)
    frames = rotation_minimizing_frames(points, up=np.array([0.0, 1.0, 0.0]) if v[0] == v[1] == 0 else None)
    solid = sweep_solid(profile, frames, scale=scale, twist=twist, miter=False, resolve="none")
    return _node(solid, "extrude")


_ON_AXIS = 1e-9  # a lathe profile's points nearer the axis than this (times the profile's reach) are on it


def lathe(profile: Profile, *, angle: float = 360.0, start: float = 0.0, segments: int | None = None,
          fn: float = 0, fa: float = 12, fs: float = 2) -> N.Node:
    """A surface of revolution: the XY profile (x = distance from the axis, y = height) turned about Z.

    Args:
        angle: degrees to turn (counter-clockwise seen from +Z), at most 360; a
            partial turn gets flat caps.
        start: the angle of the first cross-section, from +X.
        segments: steps over the whole turn; by default OpenSCAD's fragment
            rule ($fn, $fa, $fs) for the profile's largest x, in proportion to `angle`.

    Raises:
        InvalidArgument: if the profile reaches x < 0, or angle is not in (0, 360].
    """
    shape = as_shape(profile)
    (xmin, _), (xmax, _) = shape.bounds()
    if xmin < -1e-12:
        raise InvalidArgument(f"a lathe profile must lie at x >= 0 (x is the distance from the axis); "
                              f"it reaches x = {xmin:g}")
    angle = float(angle)
    if not 0 < angle <= 360:
        raise InvalidArgument(f"lathe angle must be in (0, 360] degrees, got {angle:g}")
    full = angle == 360.0
    if segments is None:
        fragments = get_fragments_from_r(xmax, fn, fs, fa)
        segments = max(1, math.ceil(fragments * angle / 360.0))
    if not isinstance(segments, (int, np.integer)) or segments < (3 if full else 1):
        raise InvalidArgument(f"segments must be a whole number >= {3 if full else 1}, got {segments!r}")
    section, sizes, cap = _section(shape)
    count = segments if full else segments + 1
    phi = np.radians(start + angle * np.arange(count) / segments)
    x, y = section[:, 0].clip(min=0.0), section[:, 1]
    # points a hair off the axis would make rings of near-coincident vertices, which the kernel
    # merges into a torn surface: they are on the axis (and welded, below)
    x[x < _ON_AXIS * max(1.0, xmax)] = 0.0
    rings = np.stack([np.outer(np.cos(phi), x), np.outer(np.sin(phi), x), np.broadcast_to(y, (count, len(y)))],
                     axis=-1)
    centers = np.zeros((count, 3))
    centers[:, 2] = y.mean()
    stack = RingStack.build(rings, sizes, cap, closed=full, centers=centers)
    try:
        # Points on the axis coincide in every ring: weld them (only then; welding costs a sort).
        solid = rings_to_solid(stack, resolve="none", weld=bool((x == 0).any()), what="the lathe")
    except GeometryError:
        # A profile touching the axis at a single point pinches the surface there;
        # manifold3d's own revolve splits the pinch into separate sheets.
        revolved = shape.section.revolve(round(segments * 360.0 / angle), angle)
        rotation = np.eye(4)
        rotation[:2, :2] = [[math.cos(math.radians(start)), -math.sin(math.radians(start))],
                            [math.sin(math.radians(start)), math.cos(math.radians(start))]]
        solid = Solid(revolved).transform(rotation)
    return _node(solid, "lathe")
