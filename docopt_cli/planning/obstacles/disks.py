"""Disks, the cross-sections of vertical cylinders at the flight altitude: the first
implementation of the :class:`~.base.Obstacles` interface, with exact segment tests vectorized
with numpy.

A point or segment collides with a disk when it comes strictly closer to the centre than the
radius (less a relative tolerance of 1e-9, so that a path grazing a disk, as the exact planner's
tangents do, is free). Two disks whose gap is narrower than :data:`GAP_TOLERANCE` close the
passage between them, as overlapping disks do (the walled-in test and the exact planner treat
them as touching).

Large sets of disks are indexed once (:attr:`Disks.grid`, a uniform grid on which long segments
are walked a window at a time; :attr:`Disks.tree`, a k-d tree on the centres), so that a test
costs in proportion to the segment's length and the disks near it, not to the size of the city.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property

import numpy as np

from ..constants import GAP_TOLERANCE, GRAZE_TOLERANCE, TWO_PI
from .base import BoxIndex, Obstacles, UniformGrid

#: Above this many (segment, disk) pairs, the segment tests go through the grid.
_DENSE_PAIRS = 200_000


@dataclass(frozen=True, eq=False)
class Disks(Obstacles):
    """Blocking disks at the flight altitude.

    Attributes
    ----------
    centers : ndarray, shape (n, 2)
        Centres [m].
    radii : ndarray, shape (n,)
        Radii, including any clearance [m].
    index : ndarray, shape (n,)
        Index of each disk's cylinder in the city, for messages.
    """

    centers: np.ndarray
    radii: np.ndarray
    index: np.ndarray

    def __len__(self):
        return len(self.radii)

    @cached_property
    def max_radius(self) -> float:
        """The largest radius [m] (0 without disks)."""
        return float(self.radii.max()) if len(self.radii) else 0.0

    @cached_property
    def tree(self):
        """A k-d tree (scipy's ``cKDTree``) on the centres, built on first use."""
        from scipy.spatial import cKDTree

        return cKDTree(self.centers)

    @cached_property
    def grid(self) -> UniformGrid:
        """The uniform grid of the disks (see :func:`disk_grid`), built on first use."""
        return disk_grid(self.centers, self.radii)

    def contains(self, points) -> np.ndarray:
        """Whether each point lies strictly inside a disk (see :func:`points_in_disks`)."""
        p = np.atleast_2d(np.asarray(points, dtype=float))
        if len(p) * len(self) <= _DENSE_PAIRS:
            return points_in_disks(p, self.centers, self.radii).any(axis=1)
        pt, disk = self.near_points(p, 0.0)
        d2 = ((p[pt] - self.centers[disk]) ** 2).sum(axis=1)
        lim = np.maximum(collision_limit(self.radii[disk]), 0.0)
        out = np.zeros(len(p), dtype=bool)
        out[pt[d2 < lim * lim]] = True
        return out

    def near_points(self, points, reach):
        """(point, disk) pairs with the disk's circle within ``reach`` [m] of the point (a
        superset: centres within ``reach`` plus the largest radius)."""
        p = np.atleast_2d(np.asarray(points, dtype=float))
        if len(self) == 0:
            return np.empty(0, np.int64), np.empty(0, np.int64)
        lists = self.tree.query_ball_point(p, reach + self.max_radius)
        counts = np.fromiter((len(x) for x in lists), dtype=np.int64, count=len(lists))
        if counts.sum() == 0:
            return np.empty(0, np.int64), np.empty(0, np.int64)
        disk = np.concatenate([np.asarray(x, dtype=np.int64) for x in lists if len(x)])
        return np.repeat(np.arange(len(p)), counts), disk

    def segments_blocked(self, a, b) -> np.ndarray:
        """Whether each segment enters a disk (see :func:`segments_collide`); large problems
        go through the disks' own grid."""
        a = np.atleast_2d(np.asarray(a, dtype=float))
        b = np.atleast_2d(np.asarray(b, dtype=float))
        a, b = np.broadcast_arrays(a, b)
        if (len(a) * len(self) > _DENSE_PAIRS and len(self) > 16) or len(self) > 2048:
            kernel = segment_kernel(len(a))
            if kernel is not None:
                return kernel.segments_blocked(self.grid, a, b, self.centers,
                                               collision_limit(self.radii))
            return walk_blocked(self.grid, a, b, self.centers, collision_limit(self.radii))
        return segments_collide(a, b, self.centers, self.radii)

    def entered(self, a, b) -> np.ndarray:
        """Positions of the disks that some segment ``a[k] -> b[k]`` enters (sorted), through
        the grid: for a planned path, the disks it would cross."""
        a = np.atleast_2d(np.asarray(a, dtype=float))
        b = np.atleast_2d(np.asarray(b, dtype=float))
        if len(self) == 0 or len(a) == 0:
            return np.empty(0, np.int64)
        seg, disk = self.grid.candidates(a, b)
        if seg.size == 0:
            return np.empty(0, np.int64)
        pair = np.unique(seg * len(self) + disk)
        seg, disk = pair // len(self), pair % len(self)
        lim = np.maximum(collision_limit(self.radii[disk]), 0.0)
        d2 = pair_distance_sq(a[seg], b[seg], self.centers[disk])
        return np.unique(disk[d2 < lim * lim])

    def tangent_points(self, point):
        """Two tangent points on each disk that does not contain ``point`` (see
        :func:`disk_point_tangents`)."""
        return disk_point_tangents(np.asarray(point, dtype=float), self.centers, self.radii)

    def bitangents(self):
        """The four bitangents of every pair of disks, where they exist (see
        :func:`disk_bitangents`)."""
        return disk_bitangents(self.centers, self.radii)

    def subset(self, mask) -> Disks:
        """The disks selected by a boolean mask or an array of positions."""
        return Disks(self.centers[mask], self.radii[mask], self.index[mask])

    def bounds(self) -> np.ndarray:
        """Bounding squares ``(x - r, y - r, x + r, y + r)`` [m]."""
        r = self.radii[:, None]
        return np.concatenate([self.centers - r, self.centers + r], axis=1)

    def widths(self) -> np.ndarray:
        """Diameters [m]."""
        return 2.0 * self.radii

    def near_hull(self, points) -> Disks:
        """Exactly the disks that meet the convex hull of ``points`` (through the grid)."""
        return _disks_near_hull(points, self)

    def spatial_index(self) -> DiskIndex:
        """A :class:`DiskIndex` (k-d tree on the centres)."""
        return DiskIndex(self)

    def preload(self) -> None:
        """Load the compiled segment test where long segments among many disks will go
        through it (more than 16 disks, numba installed): see :func:`load_segment_kernel`."""
        if len(self) > 16:
            load_segment_kernel()


#: Segment tests through the disks' grid: "auto" (compiled where numba is installed, for calls
#: of :data:`KERNEL_MIN_SEGMENTS` segments or more, or any call once it is loaded), "compiled"
#: (wherever numba is installed) or "numpy" (:func:`walk_blocked`). The results are the same.
SEGMENT_KERNEL = "auto"
#: Segments of a call for which "auto" loads the compiled test (importing numba and loading
#: the cached kernel take about half a second in a fresh process).
KERNEL_MIN_SEGMENTS = 2048


def segment_kernel(segments: int):
    """The compiled segment test's module, or None where the numpy walk runs."""
    if SEGMENT_KERNEL == "numpy":
        return None
    if SEGMENT_KERNEL not in ("auto", "compiled"):
        raise ValueError(f"unknown SEGMENT_KERNEL {SEGMENT_KERNEL!r}")
    import sys

    loaded = sys.modules.get("docopt_cli.planning.obstacles._segments_numba")
    if loaded is not None:
        return loaded if loaded.AVAILABLE else None
    if SEGMENT_KERNEL == "auto" and segments < KERNEL_MIN_SEGMENTS:
        return None
    import importlib.util

    if importlib.util.find_spec("numba") is None:
        return None
    from . import _segments_numba

    return _segments_numba if _segments_numba.AVAILABLE else None


def load_segment_kernel() -> None:
    """Import numba and load the compiled segment test (or compile it) for the argument types
    of every call, one segment against one disk, where the test runs (numba installed, and
    :data:`SEGMENT_KERNEL` not "numpy")."""
    kernel = segment_kernel(KERNEL_MIN_SEGMENTS)
    if kernel is None:
        return
    centers = np.zeros((1, 2))
    radii = np.ones(1)
    kernel.segments_blocked(disk_grid(centers, radii), np.array([[-2.0, 0.0]]),
                            np.array([[2.0, 0.0]]), centers, radii)


def bridge_gaps(disks: Disks) -> Disks:
    """The disks, plus a small bridging disk wherever two of them touch, overlap by less than
    :data:`GAP_TOLERANCE` or are apart by less than it.

    Grazing a boundary is free (within the graze tolerance), so without the bridge a segment
    could slip through the point where two disks touch. The bridge sits on the line of
    centres, midway across the gap, with a radius of half the gap plus the tolerance: it
    overlaps both disks, so the passage is closed for every planner, as it is between disks
    that overlap. It carries the city index of the first disk of the pair (for messages).
    """
    if len(disks) < 2:
        return disks
    c, r = disks.centers, disks.radii
    pairs = disks.tree.query_pairs(2.0 * disks.max_radius + GAP_TOLERANCE, output_type="ndarray")
    if len(pairs) == 0:
        return disks
    i, j = pairs[:, 0], pairs[:, 1]
    d = np.hypot(*(c[j] - c[i]).T)
    gap = d - r[i] - r[j]
    near = np.abs(gap) < GAP_TOLERANCE
    if not near.any():
        return disks
    i, j, d, gap = i[near], j[near], d[near], gap[near]
    u = (c[j] - c[i]) / d[:, None]
    mid = c[i] + (r[i] + 0.5 * gap)[:, None] * u
    rho = 0.5 * np.abs(gap) + GAP_TOLERANCE
    return Disks(np.concatenate([c, mid]), np.concatenate([r, rho]),
                 np.concatenate([disks.index, disks.index[i]]))


def collision_limit(radii):
    """The squared-distance limit of the collision tests: a point closer to a centre than this
    enters the disk (the radius less the graze tolerance, relative and absolute) [m]."""
    return radii * (1.0 - GRAZE_TOLERANCE) - 1e-9


def points_in_disks(points, centers, radii):
    """Boolean matrix: point ``k`` lies inside disk ``j`` (shape (k, j))."""
    p = np.atleast_2d(points)
    d2 = ((p[:, None, :] - centers[None, :, :]) ** 2).sum(axis=-1)
    lim = np.maximum(collision_limit(radii), 0.0)
    return d2 < (lim * lim)[None, :]


def segment_distances(a, b, centers):
    """Distance from each disk centre to each segment ``a[k] -> b[k]`` (shape (k, j))."""
    a = np.atleast_2d(a)
    b = np.atleast_2d(b)
    ab = b - a
    len2 = (ab * ab).sum(axis=1)
    ac = centers[None, :, :] - a[:, None, :]
    with np.errstate(invalid="ignore", divide="ignore"):
        t = np.where(len2[:, None] > 0, (ac * ab[:, None, :]).sum(-1) / len2[:, None], 0.0)
    t = np.clip(t, 0.0, 1.0)
    closest = a[:, None, :] + t[..., None] * ab[:, None, :]
    return np.sqrt(((centers[None, :, :] - closest) ** 2).sum(-1))


def pair_distance_sq(a, b, c):
    """Squared distance from ``c[k]`` to the segment ``a[k] -> b[k]`` (row by row)."""
    ab = b - a
    len2 = (ab * ab).sum(axis=1)
    with np.errstate(invalid="ignore", divide="ignore"):
        t = np.where(len2 > 0, ((c - a) * ab).sum(axis=1) / len2, 0.0)
    closest = a + np.clip(t, 0.0, 1.0)[:, None] * ab
    return ((c - closest) ** 2).sum(axis=1)


def segments_collide(a, b, centers, radii, chunk=1_000_000):
    """For each segment ``a[k] -> b[k]``, whether it enters any disk (shape (k,)).

    Small problems test every segment against every disk (in chunks of at most ``chunk``
    pairs); large ones first find candidate pairs on a uniform grid (:func:`disk_grid`), then
    test only those exactly.
    """
    a = np.atleast_2d(np.asarray(a, dtype=float))
    b = np.atleast_2d(np.asarray(b, dtype=float))
    out = np.zeros(len(a), dtype=bool)
    if len(radii) == 0 or len(a) == 0:
        return out
    lim = collision_limit(radii)
    if len(a) * len(radii) > _DENSE_PAIRS and len(radii) > 16:
        return _collide_windowed(a, b, centers, radii, lim, chunk)
    step = max(1, chunk // len(radii))
    for i in range(0, len(a), step):
        d = segment_distances(a[i:i + step], b[i:i + step], centers)
        out[i:i + step] = (d < lim[None, :]).any(axis=1)
    return out


def disk_grid(centers, radii, h=None) -> UniformGrid:
    """The :class:`~.base.UniformGrid` of the disks' bounding boxes, a cell to spare on every
    side (queries outside it find nothing), the cell size by default the largest diameter (at
    least 1/4096 of the span)."""
    centers = np.asarray(centers, dtype=float).reshape(-1, 2)
    radii = np.asarray(radii, dtype=float).reshape(-1)
    boxes = np.concatenate([centers - radii[:, None], centers + radii[:, None]], axis=1)
    if h is None:
        if len(radii):
            span = float(np.max(boxes[:, 2:].max(axis=0) - boxes[:, :2].min(axis=0))) + 1.0
            rmax = float(radii.max())
        else:
            span, rmax = 1.0, 0.0
        h = max(2.0 * rmax, span / 4096.0, 1e-9)
    return UniformGrid(boxes, h, pad=1)


def _collide_windowed(a, b, centers, radii, lim, chunk):
    """Grid broad phase on a grid built for this call (see :func:`walk_blocked`)."""
    return walk_blocked(disk_grid(centers, radii), a, b, centers, lim, chunk)


#: Segments walked through a grid at once (bounds the memory of the samples).
WALK_BATCH = 50_000


def walk_blocked(grid: UniformGrid, a, b, centers, lim, chunk=1_000_000):
    """Whether each segment enters a disk of ``grid``: all segments walked forward one window
    (eight cells) at a time, each dropped as soon as it is found to collide (most long blocked
    segments stop early) or once it has left the grid's box; at most :data:`WALK_BATCH`
    segments at a time."""
    a = np.atleast_2d(np.asarray(a, dtype=float))
    b = np.atleast_2d(np.asarray(b, dtype=float))
    if len(a) > WALK_BATCH:
        return np.concatenate([walk_blocked(grid, a[k:k + WALK_BATCH], b[k:k + WALK_BATCH], centers,
                                     lim, chunk) for k in range(0, len(a), WALK_BATCH)])
    out = np.zeros(len(a), dtype=bool)
    if grid.n == 0 or len(a) == 0:
        return out
    window = 8.0 * grid.h
    t_in, t_out = grid.clip(a, b)
    length = np.sqrt(((b - a) ** 2).sum(axis=1))
    start = np.where(t_in <= t_out, np.maximum(t_in, 0.0) * length, np.inf)
    stop = np.where(t_in <= t_out, np.minimum(t_out, 1.0) * length, -np.inf)
    alive = np.nonzero(start <= stop)[0]
    offset = start[alive]
    lim_sq = np.maximum(lim, 0.0) ** 2
    while alive.size:
        la = length[alive]
        safe = np.where(la > 0, la, 1.0)
        t0 = np.where(la > 0, offset / safe, 0.0)
        t1 = np.where(la > 0, np.minimum(stop[alive], offset + window) / safe, 1.0)
        d = b[alive] - a[alive]
        pa = a[alive] + t0[:, None] * d
        pb = a[alive] + t1[:, None] * d
        seg, disk = grid.candidates(pa, pb)
        hit_any = np.zeros(len(alive), dtype=bool)
        for i in range(0, len(seg), chunk):
            s_, d_ = seg[i:i + chunk], disk[i:i + chunk]
            s_, d_ = s_[~hit_any[s_]], d_[~hit_any[s_]]
            if s_.size == 0:
                continue
            # Exact test on the whole segment (the window only selects the candidates).
            hit = pair_distance_sq(a[alive[s_]], b[alive[s_]], centers[d_]) < lim_sq[d_]
            hit_any[s_[hit]] = True
        out[alive[hit_any]] = True
        offset = offset + window
        keep = ~hit_any & (offset < stop[alive])
        alive, offset = alive[keep], offset[keep]
    return out


def disk_point_tangents(point, centers, radii):
    """Tangent points from ``point`` to each circle that does not contain it.

    Returns arrays (2m, 2) of points, (2m,) of circle positions and (2m,) of angles in
    [0, 2 pi) [rad]: first the counter-clockwise tangent point of every such circle, then the
    clockwise one. A point on a circle (within the graze tolerance) has no tangent to it (the
    exact planner makes the point itself a node of that circle).
    """
    d_vec = point[None, :] - centers
    d = np.hypot(d_vec[:, 0], d_vec[:, 1])
    ok = d > radii * (1.0 + GRAZE_TOLERANCE) + 1e-9
    base = np.arctan2(d_vec[:, 1], d_vec[:, 0])
    half = np.arccos(np.clip(radii / np.where(ok, d, 1.0), -1.0, 1.0))
    ids = np.nonzero(ok)[0]
    ang = np.concatenate([base[ids] + half[ids], base[ids] - half[ids]])
    cid = np.concatenate([ids, ids])
    pts = centers[cid] + radii[cid, None] * np.column_stack([np.cos(ang), np.sin(ang)])
    return pts, cid, np.mod(ang, TWO_PI)


def pair_bitangents(centers, radii, i, j):
    """The bitangents of the circle pairs ``(i[k], j[k])`` (where they exist): the two outer
    ones where neither circle contains the other, the two inner ones where the disks are
    apart by more than :data:`GAP_TOLERANCE`.

    Returns endpoints ``P, Q`` (m, 2), circle positions ``i, j`` and angles ``a_i, a_j`` of the
    tangent points on their circles, in [0, 2 pi) [rad].
    """
    i = np.asarray(i, dtype=np.int64)
    j = np.asarray(j, dtype=np.int64)
    dv = centers[j] - centers[i]
    d = np.hypot(dv[:, 0], dv[:, 1])
    beta = np.arctan2(dv[:, 1], dv[:, 0])
    out_i, out_j, out_ai, out_aj = [], [], [], []
    ri, rj = radii[i], radii[j]
    # Outer tangents: both tangent points at the same angle beta +- phi, cos phi = (ri-rj)/d.
    ok = d > np.abs(ri - rj)
    phi = np.arccos(np.clip((ri - rj) / np.where(ok, d, 1.0), -1.0, 1.0))
    for sign in (1.0, -1.0):
        a = beta[ok] + sign * phi[ok]
        out_i.append(i[ok])
        out_j.append(j[ok])
        out_ai.append(a)
        out_aj.append(a)
    # Inner tangents: angle beta +- phi on i and beta +- phi + pi on j, cos phi = (ri+rj)/d.
    ok = d > ri + rj + GAP_TOLERANCE
    phi = np.arccos(np.clip((ri + rj) / np.where(ok, d, 1.0), -1.0, 1.0))
    for sign in (1.0, -1.0):
        a = beta[ok] + sign * phi[ok]
        out_i.append(i[ok])
        out_j.append(j[ok])
        out_ai.append(a)
        out_aj.append(a + math.pi)
    ci, cj = np.concatenate(out_i), np.concatenate(out_j)
    ai, aj = np.concatenate(out_ai), np.concatenate(out_aj)
    p = centers[ci] + radii[ci, None] * np.column_stack([np.cos(ai), np.sin(ai)])
    q = centers[cj] + radii[cj, None] * np.column_stack([np.cos(aj), np.sin(aj)])
    return p, q, ci, cj, np.mod(ai, TWO_PI), np.mod(aj, TWO_PI)


def disk_bitangents(centers, radii):
    """The four bitangents of every pair of circles (where they exist; see
    :func:`pair_bitangents`)."""
    i, j = np.triu_indices(len(radii), 1)
    return pair_bitangents(centers, radii, i, j)


def _disks_near_hull(points, disks: Disks) -> Disks:
    """The disks that meet the convex hull of ``points`` (shortcutting never leaves the hull:
    every new vertex or segment is a convex combination of old vertices)."""
    if len(disks) == 0:
        return disks
    pts = np.asarray(points, dtype=float)
    try:
        from scipy.spatial import ConvexHull

        hull = pts[ConvexHull(pts).vertices]
    except Exception:  # collinear or too few points: the hull is a segment
        hull = pts[[np.argmin(pts[:, 0] + pts[:, 1]), np.argmax(pts[:, 0] + pts[:, 1])]]
    if len(disks) > 256:
        cand = disks.grid.in_convex(hull)
    else:
        cand = np.arange(len(disks))
    if cand.size == 0:
        return disks.subset(cand)
    c, r = disks.centers[cand], disks.radii[cand]
    a, b = hull, np.roll(hull, -1, axis=0)
    near = np.zeros(len(cand), dtype=bool)
    for k in range(len(a)):  # one edge at a time: memory in the candidates only
        d2 = pair_distance_sq(np.broadcast_to(a[k], c.shape), np.broadcast_to(b[k], c.shape),
                               c)
        near |= d2 < (r + 1e-6) ** 2
    if len(hull) >= 3:  # centres inside the hull polygon (ray casting)
        x, y = c[:, 0], c[:, 1]
        inside = np.zeros(len(c), dtype=bool)
        for (x1, y1), (x2, y2) in zip(a, b):
            cross = ((y1 > y) != (y2 > y)) & (x < (x2 - x1) * (y - y1) / (y2 - y1 + 1e-300) + x1)
            inside ^= cross
        near |= inside
    return disks.subset(cand[near])


class DiskIndex(BoxIndex):
    """Disks with a k-d tree on their centres, for tests of short segments near a point."""

    def __init__(self, disks: Disks):
        self.obstacles = self.disks = disks
        self.pad = self.max_radius = disks.max_radius
        self.tree = disks.tree if len(disks) else None

    def point_free(self, point) -> bool:
        """Whether ``point`` lies outside every disk."""
        idx = self.near(point, 0.0)
        if idx.size == 0:
            return True
        return not points_in_disks(point, self.disks.centers[idx], self.disks.radii[idx]).any()

    def segments_from_collide(self, origin, ends, reach):
        """Whether each segment ``origin -> ends[k]`` (all within ``reach``) enters a disk.

        The segments share their start, so the point-to-segment distances reduce to a
        matrix product: with ``d = end - origin`` and ``u = centre - origin``,
        ``t = clip(u.d / d.d, 0, 1)`` and ``dist^2 = u.u - 2 t u.d + t^2 d.d``.
        """
        idx = self.near(origin, reach)
        ends = np.atleast_2d(ends)
        if idx.size == 0:
            return np.zeros(len(ends), dtype=bool)
        d = ends - origin
        u = self.disks.centers[idx] - origin
        ud = u @ d.T  # (m, k)
        dd = (d * d).sum(axis=1)
        with np.errstate(invalid="ignore", divide="ignore"):
            t = np.clip(np.where(dd > 0, ud / dd, 0.0), 0.0, 1.0)
        dist2 = (u * u).sum(axis=1)[:, None] - 2.0 * t * ud + t * t * dd
        lim = np.maximum(collision_limit(self.disks.radii[idx]), 0.0)
        return (dist2 < (lim * lim)[:, None]).any(axis=0)

    def segments_collide(self, a, b):
        """Exact test of arbitrary segments against all disks (through the disks' grid)."""
        a = np.atleast_2d(a)
        b = np.atleast_2d(b)
        if self.tree is None:
            return np.zeros(len(a), dtype=bool)
        return self.disks.segments_blocked(a, b)
