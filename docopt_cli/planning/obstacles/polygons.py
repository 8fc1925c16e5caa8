"""Polygonal obstacles at the flight altitude (building footprints, no-fly zones), with exact
segment tests through a uniform-grid index, in numpy.

:class:`Polygons` implements the :class:`~.base.Obstacles` interface for simple polygons
without holes (courtyards are filled before, see :mod:`..cities`), stored as one array of
vertices, counter-clockwise, ring after ring. Like the disks, a polygon's boundary is free: a
point on it, or a segment that runs along an edge or grazes a vertex, is outside, within
:data:`POLYGON_TOLERANCE` (absolute, in metres).

The segment test is exact up to that tolerance (no sampling along the segment): a segment enters
a polygon's interior exactly when one of these holds for one of its edges or vertices,

- it crosses an edge properly (each strictly on both sides of the other's line);
- it passes through (or starts or ends at) a vertex, leaving it in a direction strictly inside
  the polygon's interior angle there;
- it starts or ends on an edge and leaves it toward the interior;
- it starts strictly inside the polygon.

Otherwise every piece of the segment between the points where it touches a boundary lies
wholly outside (or along an edge), so the segment is free. A uniform grid on the edges' boxes
finds the candidate edges of each segment (the broad phase); long segments are walked forward a
window at a time and dropped as soon as they are blocked, since most long candidate segments
of a visibility graph are blocked near their start.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from .base import BoxIndex, Obstacles, UniformGrid

#: Absolute tolerance of the polygon tests [m]: a segment that enters a polygon by less is free.
POLYGON_TOLERANCE = 1e-6


def _cross(ax, ay, bx, by):
    return ax * by - ay * bx


def box_grid(boxes, h=None, max_cells=1024) -> UniformGrid:
    """The :class:`~.base.UniformGrid` of axis-aligned boxes (polygons' edges or bounding boxes,
    triangles of a navigation mesh), two empty cells below them; boxes larger than
    ``max_cells`` cells are candidates of every query.

    Parameters
    ----------
    boxes : ndarray, shape (n, 4)
        ``(xmin, ymin, xmax, ymax)`` [m].
    h : float, optional
        Cell size [m]; by default twice the median box side, at least 1/2048 of the span.
    """
    boxes = np.asarray(boxes, dtype=float).reshape(-1, 4)
    if h is None:
        if len(boxes) == 0:
            h = 1.0
        else:
            lo, hi = boxes[:, :2].min(axis=0), boxes[:, 2:].max(axis=0)
            span = float(np.max(hi - lo)) + 1.0
            side = np.maximum(boxes[:, 2] - boxes[:, 0], boxes[:, 3] - boxes[:, 1])
            h = max(2.0 * float(np.median(side)), span / 2048.0, 1e-6)
    return UniformGrid(boxes, h, pad=2, max_cells=max_cells)


class Polygons(Obstacles):
    """Blocking simple polygons at the flight altitude.

    Parameters
    ----------
    vertices : ndarray, shape (V, 2)
        The vertices of every polygon, counter-clockwise, ring after ring, without repeating
        the first [m].
    offsets : ndarray of int, shape (n + 1,)
        Polygon ``i`` is ``vertices[offsets[i]:offsets[i + 1]]`` (at least three vertices).
    index : ndarray of int, shape (n,), optional
        Index of each polygon in the city, for messages (default ``0..n-1``).
    names : sequence of str, optional
        A name for each polygon, for messages.

    Use :meth:`from_rings` to build one from rings of any orientation.
    """

    def __init__(self, vertices, offsets, index=None, names=None):
        # Copies, read-only: the meshes and frames kept for these polygons (see
        # navigation_mesh) stay theirs.
        self.vertices = np.array(vertices, dtype=float).reshape(-1, 2)
        self.offsets = np.array(offsets, dtype=np.int64)
        self.vertices.setflags(write=False)
        self.offsets.setflags(write=False)
        n = len(self.offsets) - 1
        self.index = np.arange(n) if index is None else np.asarray(index, dtype=np.int64)
        self.names = tuple(names) if names is not None else tuple(f"polygon {i}"
                                                                  for i in self.index)
        counts = np.diff(self.offsets)
        if n and counts.min() < 3:
            raise ValueError("every polygon needs at least three vertices")
        self.poly_of = np.repeat(np.arange(n), counts)
        v = np.arange(len(self.vertices))
        first = self.offsets[:-1][self.poly_of]
        last = self.offsets[1:][self.poly_of] - 1
        self.next = np.where(v == last, first, v + 1)
        self.prev = np.where(v == first, last, v - 1)
        e1 = self.vertices[self.prev] - self.vertices
        e2 = self.vertices[self.next] - self.vertices
        turn = _cross(e2[:, 0], e2[:, 1], e1[:, 0], e1[:, 1])
        scale = np.hypot(*e1.T) * np.hypot(*e2.T)
        #: Whether each vertex is strictly convex (the exact planner's nodes).
        self.convex = turn > 1e-12 * scale
        self._edge_grid: UniformGrid | None = None
        self._poly_grid: UniformGrid | None = None
        self._bounds: np.ndarray | None = None
        #: The last navigation mesh built for these polygons (see
        #: :func:`~.polyanya.polyanya_path`), reused by later queries.
        self.navigation_mesh: Any = None

    @classmethod
    def from_rings(cls, rings, index=None, names=None) -> Polygons:
        """From a list of rings (arrays of shape (k, 2), any orientation, closed or not):
        repeated vertices are dropped and every ring is made counter-clockwise."""
        arrays = [np.asarray(ring, dtype=float).reshape(-1, 2) for ring in rings]
        if not arrays:
            return cls(np.empty((0, 2)), np.zeros(1, dtype=np.int64), index, names)
        counts = np.array([len(r) for r in arrays], dtype=np.int64)
        if counts.min() < 1:
            raise ValueError("a polygon needs at least three distinct vertices")
        v = np.concatenate(arrays)
        start = np.concatenate([[0], np.cumsum(counts)[:-1]])
        ring = np.repeat(np.arange(len(arrays)), counts)
        # A closing vertex that repeats the first is dropped.
        last = start + counts - 1
        closed = (counts > 1) & np.all(v[start] == v[last], axis=1)
        keep = np.ones(len(v), dtype=bool)
        keep[last[closed]] = False
        v, ring = v[keep], ring[keep]
        counts = np.bincount(ring, minlength=len(arrays))
        start = np.concatenate([[0], np.cumsum(counts)[:-1]])
        # A vertex equal to the one before it (cyclically) is dropped.
        pos = np.arange(len(v)) - start[ring]
        prev = np.where(pos == 0, start[ring] + counts[ring] - 1, np.arange(len(v)) - 1)
        keep = np.any(v != v[prev], axis=1)
        none = np.bincount(ring, keep, minlength=len(arrays)) == 0
        keep[start[none]] = True  # a ring of one repeated point keeps one (and fails below)
        v, ring = v[keep], ring[keep]
        counts = np.bincount(ring, minlength=len(arrays))
        if counts.min() < 3:
            raise ValueError("a polygon needs at least three distinct vertices")
        start = np.concatenate([[0], np.cumsum(counts)[:-1]])
        # Counter-clockwise: a ring of negative (or zero) signed area is reversed.
        pos = np.arange(len(v)) - start[ring]
        nxt = np.where(pos == counts[ring] - 1, start[ring], np.arange(len(v)) + 1)
        cross = v[:, 0] * v[nxt, 1] - v[nxt, 0] * v[:, 1]
        area2 = np.bincount(ring, cross, minlength=len(arrays))
        flip = area2[ring] <= 0
        order = np.where(flip, start[ring] + counts[ring] - 1 - pos, np.arange(len(v)))
        verts = v[order]
        offsets = np.concatenate([[0], np.cumsum(counts)]).astype(np.int64)
        return cls(verts, offsets, index, names)

    def __len__(self):
        return len(self.offsets) - 1

    def ring(self, i) -> np.ndarray:
        """Vertices of polygon ``i`` (counter-clockwise) [m]."""
        return self.vertices[self.offsets[i]:self.offsets[i + 1]]

    def rings(self) -> list[np.ndarray]:
        """Every polygon's vertices."""
        return [self.ring(i) for i in range(len(self))]

    # -- the Obstacles interface ---------------------------------------------------------

    def bounds(self) -> np.ndarray:
        """Bounding boxes ``(xmin, ymin, xmax, ymax)`` [m], shape (n, 4)."""
        if self._bounds is None:
            n = len(self)
            if n == 0:
                self._bounds = np.empty((0, 4))
            else:
                starts = self.offsets[:-1]
                x, y = self.vertices[:, 0], self.vertices[:, 1]
                self._bounds = np.column_stack([np.minimum.reduceat(x, starts),
                                                np.minimum.reduceat(y, starts),
                                                np.maximum.reduceat(x, starts),
                                                np.maximum.reduceat(y, starts)])
        return self._bounds

    def widths(self) -> np.ndarray:
        """Perimeter over pi: the mean width of a convex polygon, more for others [m]."""
        if len(self) == 0:
            return np.empty(0)
        e = self.vertices[self.next] - self.vertices
        return np.bincount(self.poly_of, np.hypot(*e.T), minlength=len(self)) / math.pi

    def subset(self, mask) -> Polygons:
        """The polygons selected by a boolean mask or an array of positions."""
        ids = np.arange(len(self))[mask]
        counts = np.diff(self.offsets)[ids]
        take = np.concatenate([np.arange(self.offsets[i], self.offsets[i + 1]) for i in ids]) \
            if len(ids) else np.empty(0, np.int64)
        offsets = np.concatenate([[0], np.cumsum(counts)]).astype(np.int64)
        return Polygons(self.vertices[take], offsets, self.index[ids],
                        [self.names[i] for i in ids])

    def contains(self, points) -> np.ndarray:
        """Whether each point lies strictly inside a polygon (farther than the tolerance from
        its boundary), shape (k,)."""
        p = np.atleast_2d(np.asarray(points, dtype=float))
        out = np.zeros(len(p), dtype=bool)
        if len(self) == 0 or len(p) == 0:
            return out
        pt, poly = self._polygon_grid().points(p)
        if pt.size == 0:
            return out
        b = self.bounds()[poly]
        q = p[pt]
        inbox = (q[:, 0] > b[:, 0]) & (q[:, 0] < b[:, 2]) & (q[:, 1] > b[:, 1]) & \
            (q[:, 1] < b[:, 3])
        pt, poly = pt[inbox], poly[inbox]
        if pt.size:
            inside = self._inside(p[pt], poly)
            out[pt[inside]] = True
        return out

    def containing(self, point) -> np.ndarray:
        """Positions of the polygons that hold ``point`` strictly inside."""
        p = np.asarray(point, dtype=float).reshape(1, 2)
        if len(self) == 0:
            return np.empty(0, np.int64)
        _, poly = self._polygon_grid().points(p)
        poly = np.unique(poly)
        if poly.size == 0:
            return poly
        return poly[self._inside(np.repeat(p, poly.size, axis=0), poly)]

    def _inside(self, pts, poly, chunk=2_000_000):
        """For pairs (point, polygon), whether the point is strictly inside (crossing number,
        and farther than the tolerance from every edge)."""
        counts = np.diff(self.offsets)[poly]
        csum = np.cumsum(counts)
        res = np.zeros(len(pts), dtype=bool)
        lo = 0
        while lo < len(pts):
            done = int(csum[lo - 1]) if lo else 0
            hi = max(lo + 1, int(np.searchsorted(csum, done + chunk, side="right")))
            c = counts[lo:hi]
            pair = np.repeat(np.arange(lo, hi), c)
            k = np.arange(int(c.sum())) - np.repeat(np.cumsum(c) - c, c)
            e = self.offsets[poly[pair]] + k
            a, b = self.vertices[e], self.vertices[self.next[e]]
            px, py = pts[pair, 0], pts[pair, 1]
            up = (a[:, 1] > py) != (b[:, 1] > py)
            with np.errstate(divide="ignore", invalid="ignore"):
                xc = a[:, 0] + (py - a[:, 1]) * (b[:, 0] - a[:, 0]) / (b[:, 1] - a[:, 1])
            odd = np.bincount(pair - lo, up & (px < xc), minlength=hi - lo) % 2 == 1
            ab = b - a
            len2 = (ab * ab).sum(axis=1)
            t = np.clip(((px - a[:, 0]) * ab[:, 0] + (py - a[:, 1]) * ab[:, 1])
                        / np.where(len2 > 0, len2, 1.0), 0.0, 1.0)
            d2 = (px - a[:, 0] - t * ab[:, 0]) ** 2 + (py - a[:, 1] - t * ab[:, 1]) ** 2
            near = np.bincount(pair - lo, d2 <= POLYGON_TOLERANCE ** 2, minlength=hi - lo) > 0
            res[lo:hi] = odd & ~near
            lo = hi
        return res

    def segments_blocked(self, a, b, *, ends_free=False, window=None) -> np.ndarray:
        """Whether each segment ``a[k] -> b[k]`` enters a polygon (shape (k,)), exactly (see
        the module's docstring).

        Parameters
        ----------
        a, b : array_like, shape (k, 2) or (2,)
            Segment ends [m].
        ends_free : bool
            The caller knows that no ``a[k]`` lies strictly inside a polygon (graph nodes), so
            that test is skipped.
        window : float, optional
            Length of the first piece a segment is walked in [m] (16 grid cells by default);
            each next piece is twice as long.
        """
        a = np.atleast_2d(np.asarray(a, dtype=float))
        b = np.atleast_2d(np.asarray(b, dtype=float))
        a, b = np.broadcast_arrays(a, b)
        out = np.zeros(len(a), dtype=bool)
        if len(self) == 0 or len(a) == 0:
            return out
        if not ends_free:
            out |= self.contains(a)
        grid = self._edges()
        step = 16.0 * grid.h if window is None else float(window)
        d = b - a
        length = np.sqrt((d * d).sum(axis=1))
        alive = np.nonzero(~out & (length > 0))[0]
        offset = 0.0
        while alive.size:
            la = length[alive]
            t0 = offset / la
            t1 = np.minimum(1.0, (offset + step) / la)
            da = d[alive]
            pa = a[alive] + t0[:, None] * da
            pb = a[alive] + t1[:, None] * da
            hit = self._pieces_blocked(pa, pb, la, grid)
            out[alive[hit]] = True
            offset += step
            alive = alive[~hit & (la > offset)]
            step *= 2.0  # most blocked segments stop in their first pieces
        return out

    def _pieces_blocked(self, pa, pb, full_length, grid, chunk=4_000_000):
        seg, edge = grid.segments(pa, pb)
        hit = np.zeros(len(pa), dtype=bool)
        for i in range(0, len(seg), chunk):
            s, e = seg[i:i + chunk], edge[i:i + chunk]
            s, e = s[~hit[s]], e[~hit[s]]
            if s.size == 0:
                continue
            h = _pair_blocks(pa[s], pb[s], full_length[s], self.vertices[e],
                             self.vertices[self.next[e]], self.vertices[self.prev[e]])
            hit[s[h]] = True
        return hit

    def entered(self, a, b, chunk=4_000_000) -> np.ndarray:
        """Positions of the polygons that some segment ``a[k] -> b[k]`` enters, for segments
        whose ends lie outside every polygon (or on a boundary), such as a planned path."""
        a = np.atleast_2d(np.asarray(a, dtype=float))
        b = np.atleast_2d(np.asarray(b, dtype=float))
        if len(self) == 0 or len(a) == 0:
            return np.empty(0, np.int64)
        length = np.hypot(*(b - a).T)
        seg, edge = self._edges().segments(a, b)
        hits = []
        for i in range(0, len(seg), chunk):
            s, e = seg[i:i + chunk], edge[i:i + chunk]
            h = _pair_blocks(a[s], b[s], length[s], self.vertices[e],
                             self.vertices[self.next[e]], self.vertices[self.prev[e]])
            hits.append(self.poly_of[e[h]])
        return np.unique(np.concatenate(hits)) if hits else np.empty(0, np.int64)

    def tangent_points(self, point):
        """The convex vertices where a line from ``point`` touches a polygon without entering
        it (both neighbours on one side), whether or not another polygon blocks the way.

        Returns points (m, 2) [m], owners (polygon positions) and positions (the vertex's
        index in its ring, as floats).
        """
        p = np.asarray(point, dtype=float)
        v = np.nonzero(self.convex)[0]
        ok = tangent_at(self.vertices[v], self.vertices[self.prev[v]],
                        self.vertices[self.next[v]], self.vertices[v] - p)
        v = v[ok & np.any(self.vertices[v] != p, axis=1)]
        return (self.vertices[v], self.poly_of[v],
                (v - self.offsets[self.poly_of[v]]).astype(float))

    def bitangents(self):
        """Segments between convex vertices (of one polygon or two) tangent at both ends,
        whether or not they are blocked: O(V^2) pairs, meant for small sets."""
        v = np.nonzero(self.convex)[0]
        i, j = np.triu_indices(len(v), 1)
        i, j = v[i], v[j]
        d = self.vertices[j] - self.vertices[i]
        ok = tangent_at(self.vertices[i], self.vertices[self.prev[i]],
                        self.vertices[self.next[i]], d) & \
            tangent_at(self.vertices[j], self.vertices[self.prev[j]],
                       self.vertices[self.next[j]], -d)
        i, j = i[ok], j[ok]
        pos = (np.arange(len(self.vertices)) - self.offsets[self.poly_of]).astype(float)
        return (self.vertices[i], self.vertices[j], self.poly_of[i], self.poly_of[j], pos[i],
                pos[j])

    def spatial_index(self) -> PolygonIndex:
        """A :class:`PolygonIndex` (the polygons' own grids)."""
        return PolygonIndex(self)

    # -- grids ---------------------------------------------------------------------------

    def _edges(self) -> UniformGrid:
        if self._edge_grid is None:
            a, b = self.vertices, self.vertices[self.next]
            self._edge_grid = box_grid(np.column_stack([np.minimum(a, b), np.maximum(a, b)]))
        return self._edge_grid

    def _polygon_grid(self) -> UniformGrid:
        if self._poly_grid is None:
            self._poly_grid = box_grid(self.bounds())
        return self._poly_grid

    def edges_near(self, a, b):
        """``(segment, edge)`` candidate pairs of the broad phase (edges by their start
        vertex), for callers that want the polygons each segment may meet."""
        return self._edges().segments(np.atleast_2d(a), np.atleast_2d(b))


def tangent_at(v, prev, nxt, direction):
    """Whether a line through vertex ``v`` along ``direction`` leaves both neighbours of ``v``
    on one side (or on the line): the line touches the polygon there without crossing it."""
    c1 = _cross(direction[:, 0], direction[:, 1], prev[:, 0] - v[:, 0], prev[:, 1] - v[:, 1])
    c2 = _cross(direction[:, 0], direction[:, 1], nxt[:, 0] - v[:, 0], nxt[:, 1] - v[:, 1])
    scale = np.hypot(*direction.T) * (np.hypot(*(prev - v).T) + np.hypot(*(nxt - v).T))
    tiny = 1e-12 * scale
    return ~(((c1 > tiny) & (c2 < -tiny)) | ((c1 < -tiny) & (c2 > tiny)))


def _pair_blocks(pa, pb, full_length, ea, eb, ep, tol=POLYGON_TOLERANCE):
    """For pairs (segment ``pa -> pb``, edge ``ea -> eb`` of a counter-clockwise polygon,
    ``ep`` the vertex before ``ea``), whether the pair shows that the segment enters the
    polygon's interior: a proper crossing, a departure into the interior from the vertex
    ``ea`` (on the segment, or one of its ends), or from the edge's interior (at an end)."""
    dx, dy = pb[:, 0] - pa[:, 0], pb[:, 1] - pa[:, 1]
    L = np.hypot(dx, dy)
    L = np.where(L > 0, L, 1.0)
    ux, uy = eb[:, 0] - ea[:, 0], eb[:, 1] - ea[:, 1]
    le = np.hypot(ux, uy)
    le = np.where(le > 0, le, 1.0)
    # Signed distances of the edge's ends from the segment's line, and of the segment's ends
    # from the edge's line.
    da = _cross(dx, dy, ea[:, 0] - pa[:, 0], ea[:, 1] - pa[:, 1]) / L
    db = _cross(dx, dy, eb[:, 0] - pa[:, 0], eb[:, 1] - pa[:, 1]) / L
    sp = _cross(ux, uy, pa[:, 0] - ea[:, 0], pa[:, 1] - ea[:, 1]) / le
    sq = _cross(ux, uy, pb[:, 0] - ea[:, 0], pb[:, 1] - ea[:, 1]) / le
    proper = (((da > tol) & (db < -tol)) | ((da < -tol) & (db > tol))) & \
        (((sp > tol) & (sq < -tol)) | ((sp < -tol) & (sq > tol)))
    # Directions: the segment's unit vector; the angular tolerance spreads the tolerance over
    # the whole segment.
    nx, ny = dx / L, dy / L
    eta = tol / np.maximum(full_length, tol)
    # The vertex ea on the closed segment: does the segment leave it into the interior?
    ta = ((ea[:, 0] - pa[:, 0]) * dx + (ea[:, 1] - pa[:, 1]) * dy) / (L * L)
    eps = tol / L
    on = (np.abs(da) <= tol) & (ta >= -eps) & (ta <= 1 + eps)
    e2x, e2y = ux / le, uy / le
    w1x, w1y = ep[:, 0] - ea[:, 0], ep[:, 1] - ea[:, 1]
    l1 = np.hypot(w1x, w1y)
    l1 = np.where(l1 > 0, l1, 1.0)
    e1x, e1y = w1x / l1, w1y / l1
    convex = _cross(e2x, e2y, e1x, e1y) >= 0

    def into(sx, sy):
        c2 = _cross(e2x, e2y, sx, sy)
        c1 = _cross(sx, sy, e1x, e1y)
        return np.where(convex, (c2 > eta) & (c1 > eta), (c2 > eta) | (c1 > eta))

    vertex = on & (((ta < 1 - eps) & into(nx, ny)) | ((ta > eps) & into(-nx, -ny)))
    # An end of the segment on the edge's interior: does the segment leave it inward?
    inward = _cross(e2x, e2y, nx, ny)  # > 0: the direction points to the edge's left (inside)
    s_p = ((pa[:, 0] - ea[:, 0]) * ux + (pa[:, 1] - ea[:, 1]) * uy) / (le * le)
    s_q = ((pb[:, 0] - ea[:, 0]) * ux + (pb[:, 1] - ea[:, 1]) * uy) / (le * le)
    eps_e = tol / le
    p_in = (np.abs(sp) <= tol) & (s_p > eps_e) & (s_p < 1 - eps_e) & (inward > eta)
    q_in = (np.abs(sq) <= tol) & (s_q > eps_e) & (s_q < 1 - eps_e) & (-inward > eta)
    return proper | vertex | p_in | q_in


class PolygonIndex(BoxIndex):
    """The sampling planners' queries on :class:`Polygons`, through the polygons' own grids
    (edges for segments, boxes for points)."""

    def __init__(self, polygons: Polygons):
        self.obstacles = self.polygons = polygons
        self.pad = 0.0
        self.tree = None

    def near(self, point, reach):
        """Positions of the polygons whose boxes come within ``reach`` [m] of ``point``."""
        b = self.polygons.bounds()
        p = np.asarray(point, dtype=float)
        dx = np.maximum(np.maximum(b[:, 0] - p[0], p[0] - b[:, 2]), 0.0)
        dy = np.maximum(np.maximum(b[:, 1] - p[1], p[1] - b[:, 3]), 0.0)
        return np.nonzero(dx * dx + dy * dy <= reach * reach)[0]

    def point_free(self, point) -> bool:
        """Whether ``point`` lies outside every polygon."""
        return not bool(self.polygons.contains(point)[0])

    def segments_from_collide(self, origin, ends, reach):
        """Whether each segment ``origin -> ends[k]`` enters a polygon."""
        ends = np.atleast_2d(ends)
        return self.polygons.segments_blocked(np.broadcast_to(origin, ends.shape), ends)

    def segments_collide(self, a, b):
        """Exact test of arbitrary segments."""
        return self.polygons.segments_blocked(a, b)


def circumscribed_polygon(center, radius, sides: int = 32) -> np.ndarray:
    """The regular polygon with ``sides`` sides whose edges touch the circle from outside
    (it contains the disk; its vertices lie ``radius / cos(pi / sides)`` from the centre)."""
    k = np.arange(sides)
    ang = 2.0 * math.pi * k / sides
    rad = radius / math.cos(math.pi / sides)
    return np.asarray(center, dtype=float)[None, :] + rad * np.column_stack([np.cos(ang),
                                                                           np.sin(ang)])
