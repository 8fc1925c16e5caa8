"""Edge costs: what a planner pays for a straight edge, and what it may assume of that cost.

:class:`EdgeCost` is the interface every planner takes (``edge_cost(a, b)`` for arrays of
points, and a few declared traits that the planners read instead of asking which class they
have); :class:`LengthCost`, a cost proportional to length, is the still-air cost and the
default; the wind's costs are in :mod:`.wind`. :class:`GraphCosts` turns an edge cost into the
weights of an exact planner's graph: segments, and arcs integrated over headings.
"""

from __future__ import annotations

import math
from abc import ABC, abstractmethod

import numpy as np

from .constants import TWO_PI


class EdgeCost(ABC):
    """The cost of flying straight edges, as the planners use it.

    Attributes
    ----------
    per_metre : float or None
        The smallest cost of a ground metre on any edge, which bounds every edge's cost from
        below (the exact planners' ellipse, informed sampling); None where none is known.
    proportional : bool
        The cost is ``per_metre`` times the length: paths compare by length (the sampling
        planners shorten them for length, the informed roadmap applies).
    by_heading : bool
        The cost per ground metre depends on the heading alone (a uniform wind): it is
        :meth:`per_metre_at`, up to :attr:`per_metre_max`, and the exact planners' graphs are
        directed.
    convex : bool
        The cost is a convex function of the displacement: straight lines are optimal in
        free space, so the exact planners' graphs hold the optimum.
    """

    per_metre: float | None = None
    proportional = False
    by_heading = False
    convex = False

    @abstractmethod
    def __call__(self, a, b):
        """Cost of the edges ``a -> b`` (arrays of points [m], broadcast)."""

    def per_metre_at(self, theta):
        """Cost per ground metre at the headings ``theta`` [rad, clockwise from north] (costs
        :attr:`by_heading` only)."""
        raise NotImplementedError(f"{type(self).__name__} does not depend on the heading alone")

    @property
    def per_metre_max(self) -> float:
        """The largest cost per ground metre over headings (costs :attr:`by_heading` only)."""
        raise NotImplementedError(f"{type(self).__name__} does not depend on the heading alone")


class LengthCost(EdgeCost):
    """Edge cost proportional to length: ``per_metre * |b - a|`` (per_metre 1: metres)."""

    proportional = True
    convex = True

    def __init__(self, per_metre: float = 1.0):
        if not per_metre > 0:
            raise ValueError("per_metre must be positive")
        self.per_metre = float(per_metre)

    def __call__(self, a, b):
        """Cost of the edges ``a -> b`` (arrays of points [m])."""
        d = np.asarray(b, dtype=float) - np.asarray(a, dtype=float)
        return self.per_metre * np.sqrt((d * d).sum(axis=-1))


class GraphCosts:
    """Edge costs of the graph: lengths (times a constant), or the directed costs of a
    heading-dependent cost per metre (``per_metre_at(heading)``, heading clockwise from north),
    with arcs integrated exactly for a cost per metre that is linear between table headings.
    """

    #: Headings of the cumulative table of the cost per metre (a multiple of 360).
    TABLE = 5760

    def __init__(self, edge_cost):
        self.edge_cost = edge_cost
        self.directed = edge_cost is not None and edge_cost.by_heading
        self.no_headway = False
        if edge_cost is None:
            self.per_metre = 1.0
        else:  # per_metre: the smallest cost per metre, in the edge cost's units
            given = edge_cost.per_metre
            self.per_metre = math.nan if given is None else float(given)
            if not (self.per_metre > 0 and math.isfinite(self.per_metre)):
                raise ValueError("edge_cost must have a positive per_metre (the smallest cost "
                                 "per metre over headings)")
        if self.directed:
            theta = np.arange(self.TABLE + 1) * (TWO_PI / self.TABLE)
            c = np.asarray(edge_cost.per_metre_at(theta), dtype=float)
            finite = np.isfinite(c)
            #: Whether some headings cost infinity (no headway in the wind).
            self.no_headway = not bool(finite.all())
            # Headings without headway: a cost no route takes while another way exists.
            c = np.where(finite, c, 1e6 * float(c[finite].max()))
            self.table = c
            bad = ~(finite[1:] & finite[:-1])  # cells with a heading without headway
            self.bad_cumulative = np.concatenate([[0], np.cumsum(bad)])
            self.step = TWO_PI / self.TABLE
            self.cumulative = np.concatenate([[0.0], np.cumsum(0.5 * (c[1:] + c[:-1])
                                                               * self.step)])
            self.period = float(self.cumulative[-1])
        #: The smallest graph weight per metre: graph weights are lengths unless directed.
        self.unit = self.per_metre if self.directed else 1.0

    def segments(self, p, q, length):
        """Costs of the segments ``p -> q`` and ``q -> p``."""
        if not self.directed:
            return length, length
        fwd = np.asarray(self.edge_cost(p, q), dtype=float)
        bwd = np.asarray(self.edge_cost(q, p), dtype=float)
        return np.where(length > 0, fwd, 0.0), np.where(length > 0, bwd, 0.0)

    def _integral(self, theta):
        """Antiderivative of the cost per metre over headings [USD/m rad]."""
        turns = np.floor(theta / TWO_PI)
        phi = theta - turns * TWO_PI
        x = phi / self.step
        k = np.minimum(np.floor(x).astype(np.int64), self.TABLE - 1)
        t = x - k
        c0, c1 = self.table[k], self.table[k + 1]
        return turns * self.period + self.cumulative[k] + self.step * (c0 * t + 0.5 * (c1 - c0)
                                                                       * t * t)

    def arcs(self, radius, start, width):
        """Costs of the arcs that run counter-clockwise from angle ``start`` by ``width``
        [rad] on circles of ``radius``, and of the same arcs run clockwise (back).

        Counter-clockwise at the polar angle ``a`` the aircraft heads ``-a`` (clockwise from
        north); clockwise it heads ``pi - a``.
        """
        if not self.directed:
            length = radius * width
            return length, length
        ccw = radius * (self._integral(-start) - self._integral(-start - width))
        cw = radius * (self._integral(math.pi - start) - self._integral(math.pi - start
                                                                        - width))
        if self.no_headway:  # an arc through a heading without headway cannot be flown
            ccw = np.where(self._crosses_bad(-start - width, width), np.inf, ccw)
            cw = np.where(self._crosses_bad(math.pi - start - width, width), np.inf, cw)
        return ccw, cw

    def _crosses_bad(self, lo, width):
        """Whether headings ``[lo, lo + width]`` meet a table cell without headway."""
        def count(theta, side):
            turns = np.floor(theta / TWO_PI)
            k = np.floor((theta - turns * TWO_PI) / self.step).astype(np.int64) + side
            k = np.clip(k, 0, self.TABLE)
            return turns * self.bad_cumulative[-1] + self.bad_cumulative[k]
        return count(lo + width, 1) - count(lo, 0) > 0

    def total(self, length: float, cost: float) -> float:
        """The cost of a path of this length and graph cost, in the edge cost's units."""
        return cost if self.directed else length * self.per_metre
