"""The :class:`Obstacles` interface: what the planners ask of restricted airspace at the
flight altitude (point and segment tests, bounding boxes, subsets), with generic defaults built
on its five abstract methods; :class:`BoxIndex`, the sampling planners' index of any obstacles;
and :class:`UniformGrid`, the one uniform grid of boxes that the implementations index their
disks, edges and polygons with (the broad phase of their exact tests)."""

from __future__ import annotations

from abc import ABC, abstractmethod

import numpy as np


class Obstacles(ABC):
    """Restricted airspace at the flight altitude: closed regions of the plane.

    The sampling planners use obstacles only through these methods. A region's boundary is
    free (a point on it, or a segment that grazes it, is outside, within the implementation's
    tolerance), so that shortest paths, which touch the boundaries, are collision-free.

    A new kind of obstacle implements the five abstract methods (``__len__``,
    :meth:`contains`, :meth:`segments_blocked`, :meth:`subset`, :meth:`bounds`); the others
    have generic defaults built on them, which an implementation may override with faster
    ones. The exact planners are specific to a kind of obstacle (the table of
    :mod:`docopt_cli.planning.exact`): they use the geometry of their own kind as well.

    Attributes
    ----------
    index : ndarray of int, shape (n,)
        Index of each obstacle in the city, for messages.
    """

    index: np.ndarray

    @abstractmethod
    def __len__(self) -> int: ...

    @abstractmethod
    def contains(self, points) -> np.ndarray:
        """Whether each point lies strictly inside some obstacle (shape (k,)).

        Parameters
        ----------
        points : array_like, shape (k, 2) or (2,)
            Points [m].
        """

    @abstractmethod
    def segments_blocked(self, a, b) -> np.ndarray:
        """Whether each segment ``a[k] -> b[k]`` enters some obstacle (shape (k,)), exactly.

        Parameters
        ----------
        a, b : array_like, shape (k, 2) or (2,)
            Segment ends [m].
        """

    @abstractmethod
    def subset(self, mask) -> Obstacles:
        """The obstacles selected by a boolean mask or an array of positions."""

    @abstractmethod
    def bounds(self) -> np.ndarray:
        """Bounding boxes, rows ``(xmin, ymin, xmax, ymax)`` [m] (shape (n, 4))."""

    def widths(self) -> np.ndarray:
        """Mean width of each obstacle, the average over directions of the length of its
        projection (``2 r`` for a disk, ``perimeter / pi`` for a convex polygon) [m].

        The default is the mean side of the bounding box: exact for a disk, within about 30 %
        for a convex polygon (enough for the sampling planners' default steering distance).
        """
        b = self.bounds()
        return 0.5 * ((b[:, 2] - b[:, 0]) + (b[:, 3] - b[:, 1]))

    def near_hull(self, points) -> Obstacles:
        """A subset holding every obstacle that meets the convex hull of ``points`` [m] (it
        may hold more). The default keeps the boxes that meet the points' bounding box."""
        p = np.atleast_2d(np.asarray(points, dtype=float))
        b = self.bounds()
        lo, hi = p.min(axis=0), p.max(axis=0)
        meet = (b[:, 0] <= hi[0]) & (b[:, 2] >= lo[0]) & (b[:, 1] <= hi[1]) & (b[:, 3] >= lo[1])
        return self.subset(meet)

    def entered(self, a, b) -> np.ndarray:
        """Positions of the obstacles that some segment ``a[k] -> b[k]`` enters (sorted).

        The default tests the obstacles near the segments one at a time; implementations
        answer from their own index.
        """
        a = np.atleast_2d(np.asarray(a, dtype=float))
        b = np.atleast_2d(np.asarray(b, dtype=float))
        near = np.nonzero(boxes_meet(self.bounds(), np.concatenate([a, b])))[0]
        hit = [int(k) for k in near if self.subset(np.array([k])).segments_blocked(a, b).any()]
        return np.array(hit, dtype=np.int64)

    def spatial_index(self) -> BoxIndex:
        """An index for the sampling planners' many small queries near a point (see
        :class:`BoxIndex` for its methods). The default is a :class:`BoxIndex`."""
        return BoxIndex(self)

    def preload(self) -> None:  # noqa: B027 - a hook with a default, not abstract
        """Load what the tests will need before a planner's clock starts (start-up, such as a
        compiled kernel). The default loads nothing."""


def boxes_meet(boxes, points):
    """Whether each box ``(xmin, ymin, xmax, ymax)`` meets the bounding box of ``points``."""
    lo, hi = points.min(axis=0), points.max(axis=0)
    return (boxes[:, 0] <= hi[0]) & (boxes[:, 2] >= lo[0]) & (boxes[:, 1] <= hi[1]) & \
        (boxes[:, 3] >= lo[1])


class BoxIndex:
    """Any :class:`Obstacles` with a k-d tree on the centres of their bounding boxes: the
    local queries of the sampling planners, for short segments near a point.

    Only the obstacles whose box may come within reach of the point are tested exactly
    (through :meth:`Obstacles.subset`, :meth:`~Obstacles.contains` and
    :meth:`~Obstacles.segments_blocked`).
    """

    def __init__(self, obstacles: Obstacles):
        from scipy.spatial import cKDTree

        self.obstacles = obstacles
        if len(obstacles):
            b = obstacles.bounds()
            self.pad = 0.5 * float(np.hypot(b[:, 2] - b[:, 0], b[:, 3] - b[:, 1]).max())
            self.tree = cKDTree(0.5 * (b[:, :2] + b[:, 2:]))
        else:
            self.pad, self.tree = 0.0, None

    def near(self, point, reach):
        """Positions of the obstacles that may meet the ball of radius ``reach`` [m] about
        ``point``."""
        if self.tree is None:
            return np.empty(0, dtype=int)
        return np.asarray(self.tree.query_ball_point(point, reach + self.pad), dtype=int)

    def point_free(self, point) -> bool:
        """Whether ``point`` lies outside every obstacle."""
        idx = self.near(point, 0.0)
        return idx.size == 0 or not self.obstacles.subset(idx).contains(point).any()

    def segments_from_collide(self, origin, ends, reach):
        """Whether each segment ``origin -> ends[k]`` (all within ``reach`` [m]) enters an
        obstacle."""
        ends = np.atleast_2d(ends)
        idx = self.near(origin, reach)
        if idx.size == 0:
            return np.zeros(len(ends), dtype=bool)
        return self.obstacles.subset(idx).segments_blocked(np.broadcast_to(origin, ends.shape),
                                                           ends)

    def segments_collide(self, a, b):
        """Exact test of arbitrary segments against all obstacles."""
        return self.obstacles.segments_blocked(a, b)


class UniformGrid:
    """Axis-aligned boxes registered in the cells of a uniform grid (cell size ``h``) that
    meet them widened by ``margin = h/4``: the broad phase of the exact tests.

    The grid covers the boxes with ``pad`` cells to spare below and ``pad + 1`` above; no box is
    registered outside it. Cells are keyed ``row * ncol + col`` and the registrations sorted by
    key, so that a row's run of cells is one slice. Boxes that would take more than
    ``max_cells`` cells are kept apart (:attr:`big`) and are candidates of every query.

    Parameters
    ----------
    boxes : array_like, shape (n, 4)
        ``(xmin, ymin, xmax, ymax)`` [m].
    h : float
        Cell size [m].
    pad : int
        Empty cells below the boxes (one more above).
    max_cells : int, optional
        Most cells a box is registered in (no limit by default).
    """

    def __init__(self, boxes, h: float, *, pad: int = 2, max_cells: int | None = None):
        boxes = np.asarray(boxes, dtype=float).reshape(-1, 4)
        self.n = len(boxes)
        self.h = h = float(h)
        self.margin = margin = h / 4.0
        if self.n:
            lo, hi = boxes[:, :2].min(axis=0), boxes[:, 2:].max(axis=0)
        else:
            lo = hi = np.zeros(2)
        self.origin = lo - pad * h
        self.ncol = int(np.ceil((hi - self.origin)[0] / h)) + pad + 1
        self.nrow = int(np.ceil((hi - self.origin)[1] / h)) + pad + 1
        self.top = self.origin + h * np.array([self.ncol, self.nrow])
        self.big = np.empty(0, np.int64)
        if self.n == 0:
            self.keys = self.ids = np.empty(0, np.int64)
            return
        c_lo = np.floor((boxes[:, :2] - margin - self.origin) / h).astype(np.int64)
        c_hi = np.floor((boxes[:, 2:] + margin - self.origin) / h).astype(np.int64)
        nx = c_hi[:, 0] - c_lo[:, 0] + 1
        count = nx * (c_hi[:, 1] - c_lo[:, 1] + 1)
        if max_cells is not None:
            big = count > max_cells
            self.big = np.nonzero(big)[0]
            count = np.where(big, 0, count)
        box_of = np.repeat(np.arange(self.n), count)
        offs = np.arange(int(count.sum())) - np.repeat(np.cumsum(count) - count, count)
        keys = (c_lo[box_of, 1] + offs // nx[box_of]) * self.ncol + c_lo[box_of, 0] \
            + offs % nx[box_of]
        order = np.argsort(keys, kind="stable")
        #: The registrations: cell keys, sorted, and the box registered there.
        self.keys, self.ids = keys[order], box_of[order]

    @property
    def nbytes(self) -> int:
        """Memory held by the registrations [bytes]."""
        return int(self.keys.nbytes + self.ids.nbytes)

    def _lookup(self, owner, keys):
        """``(owner, box)`` pairs: the boxes registered in each cell ``keys[k]``, and the big
        boxes for every owner."""
        start = np.searchsorted(self.keys, keys, side="left")
        cnt = np.searchsorted(self.keys, keys, side="right") - start
        rep = np.repeat(owner, cnt)
        idx = np.repeat(start - (np.cumsum(cnt) - cnt), cnt) + np.arange(int(cnt.sum()))
        first, boxes = rep, self.ids[idx]
        if self.big.size:
            owners = np.unique(owner)
            first = np.concatenate([first, np.repeat(owners, self.big.size)])
            boxes = np.concatenate([boxes, np.tile(self.big, owners.size)])
        return first, boxes

    def _samples(self, a, b):
        """Points along each segment ``a[k] -> b[k]`` at most ``h/2`` apart, ends included (so
        that every point of a segment is within ``h/4`` of one): ``(segment, cell)`` of each,
        in order along each segment."""
        h = self.h
        length = np.sqrt(((b - a) ** 2).sum(axis=1))
        n = np.ceil(length / (h / 2.0)).astype(np.int64) + 1
        seg_of = np.repeat(np.arange(len(a)), n)
        k = np.arange(int(n.sum())) - np.repeat(np.cumsum(n) - n, n)
        t = k / np.maximum(n[seg_of] - 1, 1)
        pts = a[seg_of] + t[:, None] * (b - a)[seg_of]
        return seg_of, np.floor((pts - self.origin) / h).astype(np.int64)

    @staticmethod
    def _first_in_cell(seg_of, keys):
        """Whether each sample is the first of its segment in its cell (samples of one segment
        come in order, so repeated cells are adjacent)."""
        new = np.ones(len(keys), dtype=bool)
        new[1:] = (keys[1:] != keys[:-1]) | (seg_of[1:] != seg_of[:-1])
        return new

    def points(self, p):
        """``(point, box)`` pairs: every box whose widened cells hold the point."""
        p = np.atleast_2d(p)
        if self.n == 0:
            return np.empty(0, np.int64), np.empty(0, np.int64)
        cells = np.floor((p - self.origin) / self.h).astype(np.int64)
        cells[:, 0] = np.clip(cells[:, 0], 0, self.ncol - 1)  # the end columns are empty
        keys = cells[:, 1] * self.ncol + cells[:, 0]
        return self._lookup(np.arange(len(p)), keys)

    def segments(self, a, b):
        """``(segment, box)`` pairs, a superset of the boxes each segment meets (a pair may
        repeat): every point of a segment lies within ``h/4`` of one of its samples, and a box
        is registered in every cell within ``h/4`` of it. Samples outside the grid look in its
        empty end columns (or in rows where nothing is registered)."""
        if self.n == 0 or len(a) == 0:
            return np.empty(0, np.int64), np.empty(0, np.int64)
        seg_of, cells = self._samples(a, b)
        cells[:, 0] = np.clip(cells[:, 0], 0, self.ncol - 1)
        keys = cells[:, 1] * self.ncol + cells[:, 0]
        new = self._first_in_cell(seg_of, keys)
        return self._lookup(seg_of[new], keys[new])

    def clip(self, a, b):
        """The parameter range ``[t0, t1]`` of each segment inside the grid's box (Liang and
        Barsky); ``t0 > t1`` where a segment misses it."""
        d = b - a
        t0 = np.zeros(len(a))
        t1 = np.ones(len(a))
        for k in range(2):
            lo, hi = self.origin[k], self.top[k]
            with np.errstate(divide="ignore", invalid="ignore"):
                ta = (lo - a[:, k]) / d[:, k]
                tb = (hi - a[:, k]) / d[:, k]
            flat = d[:, k] == 0
            inside = (a[:, k] >= lo) & (a[:, k] <= hi)
            t0 = np.where(flat, np.where(inside, t0, 2.0), np.maximum(t0, np.minimum(ta, tb)))
            t1 = np.where(flat, t1, np.minimum(t1, np.maximum(ta, tb)))
        return t0, t1

    def candidates(self, a, b):
        """``(segment, box)`` pairs as :meth:`segments`, each segment first clipped to the
        grid's box (the walk of long segments; the disks' compiled test mirrors it)."""
        a = np.asarray(a, dtype=float)
        b = np.asarray(b, dtype=float)
        empty = np.empty(0, np.int64)
        if self.n == 0 or len(a) == 0:
            return empty, empty
        t0, t1 = self.clip(a, b)
        ok = t0 <= t1
        if not ok.all():
            idx = np.nonzero(ok)[0]
            seg, box = self.candidates(a[idx] + t0[idx, None] * (b - a)[idx],
                                       a[idx] + t1[idx, None] * (b - a)[idx])
            return idx[seg], box
        if (t0 > 0).any() or (t1 < 1).any():
            d = b - a
            a, b = a + t0[:, None] * d, a + t1[:, None] * d
        seg_of, cells = self._samples(a, b)
        inside = (cells[:, 0] >= 0) & (cells[:, 0] < self.ncol) & (cells[:, 1] >= 0) & \
            (cells[:, 1] < self.nrow)
        keys = np.where(inside, cells[:, 1] * self.ncol + cells[:, 0], -1)
        new = self._first_in_cell(seg_of, keys) & (keys >= 0)
        return self._lookup(seg_of[new], keys[new])

    def in_convex(self, polygon):
        """Positions of the boxes registered in the cells that meet a convex polygon (its
        vertices in order), with a cell to spare: a superset of the boxes that meet it."""
        poly = np.atleast_2d(np.asarray(polygon, dtype=float))
        if self.n == 0:
            return np.empty(0, np.int64)
        h = self.h
        q = (poly - self.origin) / h
        r0 = max(int(np.floor(q[:, 1].min())) - 1, 0)
        r1 = min(int(np.floor(q[:, 1].max())) + 1, self.nrow - 1)
        if r1 < r0:
            return np.empty(0, np.int64)
        rows = np.arange(r0, r1 + 1)
        # x-range of the polygon within each row's band [row, row + 1] (cell units): the
        # edges clipped to the band, and the vertices inside it.
        a, b = q, np.roll(q, -1, axis=0)
        y0 = rows[:, None].astype(float)
        y1 = y0 + 1.0
        lo_y = np.minimum(a[:, 1], b[:, 1])[None, :]
        hi_y = np.maximum(a[:, 1], b[:, 1])[None, :]
        ya = np.clip(y0, lo_y, hi_y)
        yb = np.clip(y1, lo_y, hi_y)
        dy = (b[:, 1] - a[:, 1])[None, :]
        with np.errstate(divide="ignore", invalid="ignore"):
            xa = np.where(dy != 0, a[:, 0] + (ya - a[:, 1]) / dy * (b[:, 0] - a[:, 0]),
                          a[:, 0])
            xb = np.where(dy != 0, a[:, 0] + (yb - a[:, 1]) / dy * (b[:, 0] - a[:, 0]),
                          b[:, 0])
        meets = (hi_y >= y0) & (lo_y <= y1)
        flat = (dy == 0) & meets
        xa = np.where(flat, np.minimum(a[:, 0], b[:, 0])[None, :], xa)
        xb = np.where(flat, np.maximum(a[:, 0], b[:, 0])[None, :], xb)
        xmin = np.where(meets, np.minimum(xa, xb), np.inf).min(axis=1)
        xmax = np.where(meets, np.maximum(xa, xb), -np.inf).max(axis=1)
        # A band strictly between two vertices of one edge set still meets the polygon; rows
        # just outside get the neighbours' ranges (the spare cell).
        xmin = np.minimum.reduce([xmin, np.roll(xmin, 1), np.roll(xmin, -1)])
        xmax = np.maximum.reduce([xmax, np.roll(xmax, 1), np.roll(xmax, -1)])
        ok = np.isfinite(xmin) & np.isfinite(xmax)
        rows, xmin, xmax = rows[ok], xmin[ok], xmax[ok]
        c0 = np.clip(np.floor(xmin).astype(np.int64) - 1, 0, self.ncol - 1)
        c1 = np.clip(np.floor(xmax).astype(np.int64) + 1, 0, self.ncol - 1)
        start = np.searchsorted(self.keys, rows * self.ncol + c0, side="left")
        stop = np.searchsorted(self.keys, rows * self.ncol + c1, side="right")
        cnt = stop - start
        idx = np.repeat(start - (np.cumsum(cnt) - cnt), cnt) + np.arange(cnt.sum())
        return np.unique(self.ids[idx])
