"""The first surface of a root difference of convex leaves (or a root union of such differences and
convex leaves), found by walking each ray through a grid.

A picture only needs each ray's first surface, so a root `A - (B1 | ... | Bk)`
of convex leaves (a plate minus its holes, a Menger sponge) needs no
interval lists: from A's entry, a ray is cut only by the Bs whose boxes hold
the point reached, so it jumps to the farthest exit of those that contain
it until none does (or it leaves A). The Bs are found through a uniform
grid of cells over A's box, so a ray meets a handful of candidates per step
instead of every B its pixel sees; with dozens of Bs along a ray (the
sponge) that is most of the work saved, and no sort at all. A root union of
such differences (a grid of spheres minus cubes) walks every difference's
rays at once through one grid of all the Bs, each ray meeting only its own
difference's, and its first surface is the nearest of its terms'.

The rules at equal t are the sweep's (entries before exits, pieces no longer
than eps dropped, the last term listed winning a tie), and the t values come
from the same arithmetic as the interval kernels, so the pixels are the ones
the full combination gives.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from solidgen.csg.raycast.intervals import Intervals, front
from solidgen.csg.raycast.rays import Footprints, Rays
from solidgen.csg.raycast.scene import Scene
from solidgen.csg.raycast.vector import CHUNK, CONVEX_KINDS, LeafFrames, convex_rows, leaf_frames

FACE_BITS = 32
CELLS = (64, 48, 32, 24, 16)  # choices of cells along the box's longest side, finest first
# (cell, leaf) registrations past which a coarser grid is taken: building the map then costs more than
# the candidates a finer one saves (a Menger sponge's long bars: 376,000 at 64 cells, 71,000 at 32).
GRID_ENTRIES = 120_000
MAX_ENTRIES = 4_000_000  # registrations before the grid is not worth building at all


@dataclass(frozen=True, eq=False)
class Terms:
    """The root's terms as scene leaf ids: differences (in the order of their ops) and lone leaves.

    Attributes:
        minuend: (T,) the first operand of each difference.
        cutter: (K,) every subtracted leaf, difference by difference.
        cutter_term: (K,) the difference each cuts.
        alone: leaves that are terms of a root union themselves, in leaf order.
        most: the most leaves one difference subtracts.
    """

    minuend: np.ndarray
    cutter: np.ndarray
    cutter_term: np.ndarray
    alone: np.ndarray
    most: int


def terms(scene: Scene) -> Terms | None:
    """The terms of a root difference of convex leaves, or of a root union of such differences (at
    least one) and convex leaves; None for any other root."""
    if scene.root is None:
        return None
    ops = scene.ops
    kind, arg = ops[scene.root]
    if kind == "difference":
        differences, alone = [scene.root], []
    elif kind == "union":
        differences = sorted(c for c in arg if ops[c][0] == "difference")
        alone = sorted(ops[c][1] for c in arg if ops[c][0] == "leaf")
        if not differences or len(differences) + len(alone) != len(arg):
            return None
    else:
        return None
    operands = [[ops[c] for c in ops[d][1]] for d in differences]
    if any(op != "leaf" for each in operands for op, _ in each):
        return None
    ids = [[i for _, i in each] for each in operands]
    if any(scene.leaves[i].kind not in CONVEX_KINDS for i in [*alone, *(i for each in ids for i in each)]):
        return None
    cuts = [len(each) - 1 for each in ids]
    return Terms(minuend=np.array([each[0] for each in ids], np.int64),
                 cutter=np.array([i for each in ids for i in each[1:]], np.int64),
                 cutter_term=np.repeat(np.arange(len(ids)), cuts), alone=np.array(alone, np.int64), most=max(cuts))


def applies(scene: Scene, feet: Footprints) -> bool:
    """Whether the scene's root has `terms` and every difference's first operand lies wholly in front
    of the eye (so no surface of theirs is seen from inside)."""
    found = terms(scene)
    return found is not None and bool(feet.exact[found.minuend].all())


def _layout(corners: np.ndarray, lo: np.ndarray, extent: np.ndarray, margin: float, cells: int):
    """Cell size, cells per axis, and each box's first cell and cells per axis (zero where it misses
    the grid), for `cells` along the longest side."""
    size = float(extent.max()) / cells
    shape = np.maximum(np.ceil(extent / size).astype(np.int64), 1)
    box_lo = np.floor((corners.min(axis=1) - margin - lo) / size).astype(np.int64)
    box_hi = np.floor((corners.max(axis=1) + margin - lo) / size).astype(np.int64)
    box_lo, box_hi = np.clip(box_lo, 0, shape - 1), np.clip(box_hi, 0, shape - 1)
    hi = lo + extent
    inside = np.all(corners.max(axis=1) + margin >= lo, axis=1) & np.all(corners.min(axis=1) - margin <= hi, axis=1)
    return size, shape, box_lo, np.where(inside[:, None], box_hi - box_lo + 1, 0)


def _grid(corners: np.ndarray, lo: np.ndarray, hi: np.ndarray, margin: float):
    """Cell size, cells per axis and (starts, leaf ids) of a CSR map cell -> leaves whose boxes
    (world corners (L, 8, 3), grown by margin) reach into it; None when the map would be too large."""
    extent = np.maximum(hi - lo, 1e-12 * max(1.0, float(np.abs(hi).max())))
    for cells in CELLS:
        size, shape, box_lo, span = _layout(corners, lo, extent, margin, cells)
        counts = span.prod(axis=1)
        total = int(counts.sum())
        if total <= GRID_ENTRIES:
            break
    if total > MAX_ENTRIES:
        return None
    leaf = np.repeat(np.arange(len(corners)), counts)
    local = np.arange(total) - np.repeat(np.cumsum(counts) - counts, counts)
    sy, sz = span[leaf, 1], span[leaf, 2]
    ix = box_lo[leaf, 0] + local // (sy * sz)
    iy = box_lo[leaf, 1] + (local // sz) % sy
    iz = box_lo[leaf, 2] + local % sz
    cell = (ix * shape[1] + iy) * shape[2] + iz
    order = np.argsort(cell, kind="stable")
    starts = np.searchsorted(cell[order], np.arange(int(shape.prod()) + 1))
    return size, shape, starts, leaf[order]


def _rows(scene: Scene, ids: np.ndarray, rays: Rays, feet: Footprints, rects: np.ndarray):
    """(pixel, which, t0, t1, f0, f1) of the convex leaves `ids` over their footprints, `which` indexing `ids`."""
    frames, own = leaf_frames([scene.leaves[i] for i in ids], rays), feet.take(ids)
    return convex_rows(frames.kind, frames.params, frames.planes, frames.plane_count, *frames.frames, own.px,
                       own.py, own.exact, own.outline, own.round, np.ascontiguousarray(rects[ids]), rays.sx,
                       rays.sy, rays.camera.is_perspective, rays.camera.distance, rays.width)


def first_surface(scene: Scene, rays: Rays, feet: Footprints, rects: np.ndarray, eps: float
                  ) -> tuple[np.ndarray, np.ndarray, np.ndarray] | None:
    """(depth, surface id, back) per ray as `intervals.front` gives them for the combined tree, or None
    when the grid would be too large (then the caller combines intervals instead).

    `rects` are the leaves' pixel rectangles clipped by their ancestors'; call only where `applies`.
    """
    found = terms(scene)
    if found is None:
        return None
    corners = np.stack([lf.corners for lf in scene.leaves])
    minuends = corners[found.minuend]
    lo, hi = minuends.min(axis=(0, 1)), minuends.max(axis=(0, 1))
    scale = max(1.0, float(np.abs(corners[np.concatenate([found.minuend, found.cutter])]).max()))
    margin = 1e-6 * scale  # the margin of the box test in _GridCandidates too
    grid = None
    if found.most > FEW_CUTS:
        grid = _grid(corners[found.cutter], lo, hi, margin)
        if grid is None:
            return None
    parts = []
    if len(found.alone):
        pixel, which, t0, t1, f0, f1 = _rows(scene, found.alone, rays, feet, rects)
        base = found.alone[which] << FACE_BITS
        parts.append(Intervals(pixel, t0, t1, base | f0, base | f1, which))
    pixel, which, a0, a1, f0, _ = _rows(scene, found.minuend, rays, feet, rects)
    if len(pixel):
        frames = leaf_frames([scene.leaves[i] for i in found.cutter], rays)
        if grid is None:
            candidates: _PairCandidates | _GridCandidates = _PairCandidates(
                frames, found, rects[found.cutter], rays, pixel, which)
        else:
            cut = corners[found.cutter]
            candidates = _GridCandidates(frames, found.cutter_term, grid, rays, lo, pixel, which,
                                         cut.min(axis=1) - margin, cut.max(axis=1) + margin)
        depth, surface = _openings(candidates, a0, a1, (found.minuend[which] << FACE_BITS) | f0, found.cutter,
                                   found.most, eps)
        seen = np.flatnonzero(surface >= 0)
        parts.append(Intervals(pixel[seen], depth[seen], depth[seen], surface[seen], surface[seen], which[seen]))
    return front(Intervals.concatenate(parts), rays.count, rays.t_min)


def _openings(candidates: _PairCandidates | _GridCandidates, a0: np.ndarray, a1: np.ndarray, entry: np.ndarray,
              cutter: np.ndarray, most: int, eps: float) -> tuple[np.ndarray, np.ndarray]:
    """(depth, surface id) where each minuend ray's first piece opens (surface -1 where none does): from
    the entry a0, past every B holding the point, until a piece longer than eps opens or the ray leaves
    the minuend at a1. `entry` is the minuend's surface id at a0, `cutter` the Bs' leaf ids."""
    n = len(a0)
    t = a0.copy()
    depth = np.full(n, np.inf)
    surface = np.full(n, -1, np.int64)
    active = np.arange(n)
    # Each step leaves a B for good or passes a dropped sliver, so 2k + 1 steps end every walk.
    for _ in range(2 * most + 1):
        if len(active) == 0:
            break
        ray, leaf, hit, b0, b1, g1 = candidates.of(active, t[active])
        tr = t[active][ray]
        cover = hit & (b0 <= tr) & (b1 > tr)
        # Jump past the farthest exit of the boxes holding the point.
        reach = np.full(len(active), -np.inf)
        np.maximum.at(reach, ray[cover], b1[cover])
        covered = np.isfinite(reach)
        # Uncovered: a piece opens here and runs to the minuend's exit or the next entry; one no longer
        # than eps is dropped as the sweep drops it, and the walk goes on from its end.
        ahead = np.full(len(active), np.inf)
        later = hit & (b0 > tr)
        np.minimum.at(ahead, ray[later], b0[later])
        end = np.minimum(a1[active], ahead)
        start = t[active]
        opened = ~covered & (end - start > eps) & (start < a1[active])
        done = active[opened]
        # The opening surface: the last event at t in sweep order, an exit at t if any (a B's far face,
        # seen as the cut), else the minuend's entry.
        exit_here = hit & ~cover & (b1 == tr) & opened[ray]
        chosen = np.full(len(active), -1, np.int64)
        chosen[ray[exit_here]] = (cutter[leaf[exit_here]] << FACE_BITS) | g1[exit_here]
        depth[done] = start[opened]
        surface[done] = np.where(chosen[opened] >= 0, chosen[opened], entry[done])
        t[active[covered]] = reach[covered]
        dropped = ~covered & ~opened
        t[active[dropped]] = end[dropped]
        going = (covered | dropped) & (t[active] < a1[active])
        active = active[going]
    return depth, surface


# Differences that cut at most this many leaves each: every (ray, B) pair is intersected once, up front,
# rather than the Bs near each point reached being looked up in a grid at every step.
FEW_CUTS = 4


class _PairCandidates:
    """Every B of a ray's difference whose rectangle holds its pixel, intersected once."""

    def __init__(self, frames: LeafFrames, found: Terms, cut_rects: np.ndarray, rays: Rays, pixel: np.ndarray,
                 term: np.ndarray) -> None:
        counts = np.bincount(found.cutter_term, minlength=len(found.minuend))
        first = np.cumsum(counts) - counts
        per_ray = counts[term]
        ray = np.repeat(np.arange(len(pixel)), per_ray)
        leaf = np.repeat(first[term] - (np.cumsum(per_ray) - per_ray), per_ray) + np.arange(len(ray))
        x, y = pixel[ray] % rays.width, pixel[ray] // rays.width
        box = cut_rects[leaf]
        keep = np.flatnonzero((x >= box[:, 0]) & (x < box[:, 1]) & (y >= box[:, 2]) & (y < box[:, 3]))
        self.ray, self.leaf = ray[keep], leaf[keep]
        vx, vy = rays.screen(pixel[self.ray])
        parts = [frames.intervals(self.leaf[at], vx[at], vy[at])
                 for at in (slice(start, start + CHUNK) for start in range(0, len(keep), CHUNK))]
        self.hit, self.b0, self.b1, _, self.g1 = (
            np.concatenate([part[i] for part in parts]) if parts else np.zeros(0, dtype)
            for i, dtype in enumerate((bool, float, float, np.int64, np.int64)))
        self.where = np.full(len(pixel), -1, np.int64)

    def of(self, active: np.ndarray, t: np.ndarray):
        """(ray, leaf, hit, t0, t1, exit face) of the pairs of the `active` rays, `ray` indexing `active`."""
        if len(active) == len(self.where):  # the first step: every ray (active is arange)
            return self.ray, self.leaf, self.hit, self.b0, self.b1, self.g1
        self.where[:] = -1
        self.where[active] = np.arange(len(active))
        at = self.where[self.ray]
        pick = np.flatnonzero(at >= 0)
        return at[pick], self.leaf[pick], self.hit[pick], self.b0[pick], self.b1[pick], self.g1[pick]


class _GridCandidates:
    """Candidate Bs of the points reached along the minuends' rays, each ray meeting its own difference's."""

    def __init__(self, frames: LeafFrames, cutter_term: np.ndarray, grid, rays: Rays, lo: np.ndarray,
                 pixel: np.ndarray, term: np.ndarray, box_lo: np.ndarray, box_hi: np.ndarray) -> None:
        self.frames, self.lo, self.pixel = frames, lo, pixel
        # One difference: every B is the ray's own, no test needed.
        self.terms = None if cutter_term.max() == 0 else (cutter_term, term)
        self.box_lo = [np.ascontiguousarray(box_lo[:, axis]) for axis in range(3)]
        self.box_hi = [np.ascontiguousarray(box_hi[:, axis]) for axis in range(3)]
        self.size, self.shape, self.starts, self.members = grid
        self.vx, self.vy = rays.screen(pixel)
        origin = rays.origins_at(pixel)
        direction = rays.directions_at(pixel)
        # Columns (a perspective camera's rays all leave the eye: a number per axis).
        self.origin = [float(origin[0, a]) if rays.camera.is_perspective else np.ascontiguousarray(origin[:, a])
                       for a in range(3)]
        self.direction = [np.ascontiguousarray(direction[:, a]) for a in range(3)]

    def of(self, active: np.ndarray, t: np.ndarray):
        """(ray, leaf, hit, t0, t1, exit face) of every (active ray, B of its difference in the point's
        cell) pair; `ray` indexes `active`, `leaf` the Bs."""
        point = [_pick(self.origin[a], active) + t * self.direction[a][active] for a in range(3)]
        flat = np.zeros(len(active), np.int64)
        for a in range(3):
            cell = np.floor((point[a] - self.lo[a]) / self.size).astype(np.int64)
            flat = flat * self.shape[a] + np.clip(cell, 0, self.shape[a] - 1, out=cell)
        first, last = self.starts[flat], self.starts[flat + 1]
        counts = last - first
        ray = np.repeat(np.arange(len(active)), counts)
        slot = np.repeat(first - (np.cumsum(counts) - counts), counts) + np.arange(len(ray))
        leaf = self.members[slot]
        # Only a B of the ray's difference whose (grown) box holds the point can hold it, or begin
        # within eps of it.
        near = np.ones(len(ray), bool)
        if self.terms is not None:
            cutter_term, term = self.terms
            near = cutter_term[leaf] == term[active[ray]]
        for axis in range(3):
            at = point[axis][ray]
            near &= (at >= self.box_lo[axis][leaf]) & (at <= self.box_hi[axis][leaf])
        ray, leaf = ray[near], leaf[near]
        pix = active[ray]
        hit, b0, b1, _, g1 = self.frames.intervals(leaf, self.vx[pix], self.vy[pix])
        return ray, leaf, hit, b0, b1, g1


def _pick(values: float | np.ndarray, active: np.ndarray) -> float | np.ndarray:
    """A column's values at `active`, or the number that stands for all of them."""
    return values if isinstance(values, float) else values[active]
