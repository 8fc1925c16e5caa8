"""The :class:`Obstacles` interface: what the planners ask of restricted airspace at the
flight altitude (point and segment tests, bounding boxes, subsets), with generic defaults
built on the abstract methods, and :class:`BoxIndex`, the sampling planners' index of any
obstacles."""

from __future__ import annotations

from abc import ABC, abstractmethod

import numpy as np


class Obstacles(ABC):
    """Restricted airspace at the flight altitude: closed regions of the plane.

    The planners use obstacles only through these methods. A region's boundary is free (a
    point on it, or a segment that grazes it, is outside, within :data:`GRAZE_TOLERANCE`), so
    that shortest paths, which touch the boundaries, are collision-free.

    A new kind of obstacle implements the abstract methods; the others have generic defaults
    built on them, which an implementation may override with faster ones. The exact planner
    (:mod:`.visibility`) also walks the boundaries between tangent points: for disks those are
    arcs (disk-specific code there); polygons will bring their own walk along their edges.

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
    def tangent_points(self, point):
        """Points where lines from ``point`` touch the obstacles (the exact planner's nodes).

        Parameters
        ----------
        point : array_like, shape (2,)
            A point outside every obstacle [m].

        Returns
        -------
        points : ndarray, shape (m, 2)
            Tangent points [m].
        owner : ndarray of int, shape (m,)
            The obstacle each lies on (position in this set, not the city's ``index``).
        position : ndarray, shape (m,)
            Where on its owner's boundary each lies (for disks, the angle in [0, 2 pi) [rad]).
        """

    @abstractmethod
    def bitangents(self):
        """Segments that touch two obstacles and are tangent to both (the visibility graph's
        edges between obstacles), whether or not a third obstacle blocks them.

        Returns
        -------
        p, q : ndarray, shape (m, 2)
            Ends [m].
        owner_p, owner_q : ndarray of int, shape (m,)
            The obstacles they touch (positions in this set).
        position_p, position_q : ndarray, shape (m,)
            Where on those boundaries the ends lie (as for :meth:`tangent_points`).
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
        near = np.nonzero(_boxes_meet(self.bounds(), np.concatenate([a, b])))[0]
        hit = [int(k) for k in near if self.subset(np.array([k])).segments_blocked(a, b).any()]
        return np.array(hit, dtype=np.int64)

    def spatial_index(self) -> BoxIndex:
        """An index for the sampling planners' many small queries near a point (see
        :class:`BoxIndex` for its methods). The default is a :class:`BoxIndex`."""
        return BoxIndex(self)


def _boxes_meet(boxes, points):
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
