"""Edge costs in a uniform wind: the DOC of flying each edge at its own heading with the
airspeed that is optimal for that heading.

In a uniform wind the cost per ground metre depends on the heading only, so it is tabulated
once per plan (at the weight and weight costate of the straight leg, as the still-air edge
cost uses the straight leg's DOC rate) and interpolated. Edges are directed: flying into the
wind costs more than flying with it. The smallest cost per metre over all headings bounds
every edge from below, which keeps informed sampling and the exact planner's bounds
admissible. Where the cost is a convex function of the displacement (an asymmetric norm: its
unit ball, the polar plot of 1 / cost per metre, is convex), free-space optima are straight
lines; :attr:`HeadingCost.convex` says whether that holds for the wind given.
"""

from __future__ import annotations

import math

import numpy as np

from ..cruise.costate import _rates
from ..cruise.envelope import FlightEnvelope, clip
from ..cruise.optimality import _constants, min_airspeed_for_headway, optimal_airspeed
from ..model import CruiseProblem, UniformWind, Wind, WindField
from .constants import TWO_PI
from .costs import EdgeCost

#: Headings in the table (one degree apart).
HEADINGS = 360


def heading(a, b):
    """Heading of the segments ``a -> b`` [rad, clockwise from north, in [0, 2 pi)]."""
    d = np.asarray(b, dtype=float) - np.asarray(a, dtype=float)
    return np.mod(np.arctan2(d[..., 0], d[..., 1]), TWO_PI)


class HeadingCost(EdgeCost):
    """Edge cost ``|b - a| * c(heading(a -> b))`` [USD] in a uniform wind.

    Attributes
    ----------
    headings : ndarray
        Table headings [rad].
    per_metre_table : ndarray
        Cost per ground metre at each heading [USD/m] (inf where no airspeed makes headway).
    per_metre : float
        The smallest cost per metre over all headings (a lower bound of every edge) [USD/m].
    convex : bool
        Whether the cost is convex in the displacement (straight lines optimal in free space).
    """

    by_heading = True

    def __init__(self, problem: CruiseProblem, wind: UniformWind, weight: float,
                 costate: float, use_limits: bool = True):
        k, envelope = _model(problem, use_limits)
        self.wind = wind
        self.headings = np.arange(HEADINGS) * (TWO_PI / HEADINGS)
        head, cross = wind.along(self.headings)
        table = _per_metre(k, envelope, weight, costate, head, cross)
        if not np.isfinite(table).any():
            raise ValueError("no heading makes headway in this wind")
        self.per_metre_table = table
        self.per_metre = float(table.min())
        self.convex = _convex(self.headings, table)

    @property
    def per_metre_max(self) -> float:
        """The largest cost per ground metre over headings [USD/m] (inf where one makes no
        headway)."""
        return float(np.max(self.per_metre_table))

    def per_metre_at(self, theta):
        """Cost per ground metre at headings ``theta`` [rad] (periodic linear interpolation)."""
        x = np.mod(theta, TWO_PI) * (HEADINGS / TWO_PI)
        i = np.floor(x).astype(int) % HEADINGS
        frac = x - np.floor(x)
        j = (i + 1) % HEADINGS
        lo, hi = self.per_metre_table[i], self.per_metre_table[j]
        blocked = np.isinf(lo) | np.isinf(hi)  # no headway on one side: none in between
        with np.errstate(invalid="ignore"):
            value = (1.0 - frac) * lo + frac * hi
        return np.where(blocked, np.inf, value)

    def __call__(self, a, b):
        """Cost of the edges ``a -> b`` [USD] (arrays of points, broadcast)."""
        d = np.asarray(b, dtype=float) - np.asarray(a, dtype=float)
        length = np.sqrt((d * d).sum(axis=-1))
        cost = length * self.per_metre_at(heading(a, b))
        return np.where(length > 0, cost, 0.0)

    def path_wind(self, waypoints) -> Wind:
        """The wind along a polyline as a profile of headwind and crosswind against distance,
        constant on each segment (its heading's components), for the cruise solve."""
        w = np.asarray(waypoints, dtype=float)
        seg = np.diff(w, axis=0)
        lengths = np.hypot(seg[:, 0], seg[:, 1])
        keep = lengths > 0
        seg, lengths = seg[keep], lengths[keep]
        head, cross = self.wind.along(np.mod(np.arctan2(seg[:, 0], seg[:, 1]), TWO_PI))
        return _piecewise(np.cumsum(lengths), head, cross)


def _model(problem: CruiseProblem, use_limits: bool):
    """The solver's constants and the flight envelope (None where no limit is set)."""
    k = _constants(problem)
    envelope = FlightEnvelope(problem, k) if use_limits else None
    if envelope is not None and not envelope.active:
        envelope = None
    return k, envelope


def _per_metre(k, envelope, weight: float, costate: float, headwind, crosswind) -> np.ndarray:
    """The optimal cost per ground metre [USD/m] in each wind ``(headwind[i], crosswind[i])``
    [m/s]: the rate of the pointwise optimum (in the envelope) over its ground speed; inf
    where no airspeed makes headway. Consecutive winds should be close (each solve starts
    from the previous airspeed)."""
    head = np.asarray(headwind, dtype=float).ravel()
    cross = np.asarray(crosswind, dtype=float).ravel()
    table = np.empty(head.size)
    guess = 100.0
    for i in range(head.size):
        hw, cw = float(head[i]), float(cross[i])
        v = optimal_airspeed(k, weight, costate, guess, hw, cw)
        if envelope is not None:
            v, _, _ = clip(envelope, weight, v)
        if v is None or v <= min_airspeed_for_headway(hw, cw):
            table[i] = math.inf
            continue
        guess = v
        vg = math.sqrt(v * v - cw * cw) - hw
        _, _, _, _, rt, re, rf = _rates(k, v, weight, costate)
        table[i] = (rt + re + rf) / vg
    return table


#: Headwinds and crosswind magnitudes in the table of :class:`FieldCost` (each from the
#: strongest tailwind to the strongest headwind of the field, and from 0 to its strongest
#: crosswind).
FIELD_HEADWINDS = 129
FIELD_CROSSWINDS = 65
#: Three-point Gauss-Legendre on [0, 1]: nodes and weights.
_GAUSS_NODES = 0.5 + 0.5 * np.array([-math.sqrt(0.6), 0.0, math.sqrt(0.6)])
_GAUSS_WEIGHTS = np.array([5.0, 8.0, 5.0]) / 18.0
#: Most quadrature steps along one edge, and constant-wind pieces along one path segment for
#: the cruise (a fine grid then samples less finely than its spacing asks, but never hangs).
FIELD_MAX_STEPS = 256
FIELD_MAX_PIECES = 1024


class FieldCost(EdgeCost):
    """Edge cost in a wind field: the integral along the edge of the optimal cost per ground
    metre in the local wind, at the edge's heading [USD].

    The cost per metre depends on the wind only through its headwind and crosswind components
    (the sign of the crosswind does not matter), so it is tabulated once per plan over the
    field's range of both (at the weight and weight costate of the straight leg, as the uniform
    wind's :class:`HeadingCost`), and interpolated bilinearly. Edges are integrated piece by
    piece between the grid lines they cross, where the wind is smooth, by three-point
    Gauss-Legendre (or, with an explicit ``step``, by the midpoint rule in steps of at most
    ``step``).

    Attributes
    ----------
    field : WindField
        The wind.
    per_metre : float
        The smallest cost per metre over the table (a lower bound of every edge: no ground
        speed exceeds the airspeed plus the strongest wind) [USD/m].
    step : float or None
        Longest midpoint step [m], or None for the piecewise Gauss-Legendre rule.
    """

    convex = False

    def __init__(self, problem: CruiseProblem, field: WindField, weight: float,
                 costate: float, use_limits: bool = True, step: float | None = None):
        k, envelope = _model(problem, use_limits)
        self.field = field
        top = max(field.speed_max, 1e-3) * (1.0 + 1e-9)
        self.headwinds = np.linspace(-top, top, FIELD_HEADWINDS)
        self.crosswinds = np.linspace(0.0, top, FIELD_CROSSWINDS)
        # Row by row along the headwind, so that each pointwise solve starts close.
        hw, cw = np.meshgrid(self.headwinds, self.crosswinds, indexing="ij")
        table = _per_metre(k, envelope, weight, costate, hw, cw).reshape(hw.shape)
        if not np.isfinite(table).any():
            raise ValueError("no heading makes headway anywhere in this wind field")
        self.table = table
        self.inf = np.isinf(table)
        self.blocked = bool(self.inf.any())
        self.per_metre = float(table.min())
        self.step = float(step) if step is not None else None

    def per_metre_in(self, headwind, crosswind):
        """Cost per ground metre in these wind components [USD/m] (bilinear in the table;
        inf where a corner makes no headway)."""
        h = np.asarray(headwind, dtype=float)
        c = np.abs(np.asarray(crosswind, dtype=float))
        fh = (h - self.headwinds[0]) * (1.0 / (self.headwinds[1] - self.headwinds[0]))
        fc = c * (1.0 / (self.crosswinds[1] - self.crosswinds[0]))
        fh = np.minimum(np.maximum(fh, 0.0), FIELD_HEADWINDS - 1)
        fc = np.minimum(fc, FIELD_CROSSWINDS - 1)
        i = np.minimum(fh.astype(np.intp), FIELD_HEADWINDS - 2)
        j = np.minimum(fc.astype(np.intp), FIELD_CROSSWINDS - 2)
        th, tc = fh - i, fc - j
        t = self.table
        with np.errstate(invalid="ignore"):  # inf - inf where a corner makes no headway
            low = t[i, j] + tc * (t[i, j + 1] - t[i, j])
            high = t[i + 1, j] + tc * (t[i + 1, j + 1] - t[i + 1, j])
            value = low + th * (high - low)
        if self.blocked:
            blocked = (self.inf[i, j] | self.inf[i + 1, j] | self.inf[i, j + 1]
                       | self.inf[i + 1, j + 1])
            value = np.where(blocked, np.inf, value)
        return value

    def components(self, points, direction):
        """``(headwind, crosswind)`` at ``points`` on tracks along the unit vectors
        ``direction`` (east, north) [m/s]."""
        east, north = self.field.at(points)
        ux, uy = direction[..., 0], direction[..., 1]
        return -(east * ux + north * uy), east * uy - north * ux

    def __call__(self, a, b):
        """Cost of the edges ``a -> b`` [USD] (arrays of points, broadcast)."""
        a, b = np.broadcast_arrays(np.asarray(a, dtype=float), np.asarray(b, dtype=float))
        shape = a.shape[:-1]
        a, b = a.reshape(-1, 2), b.reshape(-1, 2)
        d = b - a
        length = np.hypot(d[:, 0], d[:, 1])
        if self.step is None:
            edge, t, weight = self._cells(a, d)
        else:  # the midpoint rule in equal steps of at most ``step``
            steps = np.maximum(1, np.ceil(length / self.step)).astype(np.int64)
            edge = np.repeat(np.arange(len(a)), steps)
            first = np.cumsum(steps) - steps
            t = (np.arange(int(steps.sum())) - first[edge] + 0.5) / steps[edge]
            weight = 1.0 / steps[edge]
        points = a[edge] + t[:, None] * d[edge]
        safe = np.where(length > 0, length, 1.0)  # a point edge costs 0 whatever its heading
        head, cross = self.components(points, d[edge] / safe[edge, None])
        per = self.per_metre_in(head, cross) * (weight * length[edge])
        with np.errstate(invalid="ignore"):  # inf * 0 for a point edge
            cost = np.bincount(edge, weights=per, minlength=len(a))
        return np.where(length > 0, cost, 0.0).reshape(shape)

    def _cells(self, a, d):
        """Gauss-Legendre nodes along the edges ``a -> a + d``, three on each piece between
        the grid lines an edge crosses (where the bilinear wind is smooth; equal pieces for an
        edge that crosses more than :data:`FIELD_MAX_STEPS` lines): ``(edge, t, weight)``, the
        edge of each node, its parameter in [0, 1] and its weight (summing to 1 an edge)."""
        m = len(a)
        ids, ts = [np.arange(m), np.arange(m)], [np.zeros(m), np.ones(m)]
        counts = []
        for axis, grid in ((0, self.field.x), (1, self.field.y)):
            lo = np.minimum(a[:, axis], a[:, axis] + d[:, axis])
            hi = np.maximum(a[:, axis], a[:, axis] + d[:, axis])
            i0 = np.searchsorted(grid, lo, side="right")  # the lines strictly inside
            i1 = np.searchsorted(grid, hi, side="left")
            counts.append((i0, np.maximum(i1 - i0, 0)))
        many = counts[0][1] + counts[1][1] > FIELD_MAX_STEPS
        for axis, (grid, (i0, n)) in enumerate(zip((self.field.x, self.field.y), counts)):
            n = np.where(many, 0, n)
            edge = np.repeat(np.arange(m), n)
            first = np.cumsum(n) - n
            line = i0[edge] + np.arange(int(n.sum())) - first[edge]
            ids.append(edge)
            ts.append((grid[line] - a[edge, axis]) / d[edge, axis])
        if many.any():
            edge = np.repeat(np.nonzero(many)[0], FIELD_MAX_STEPS - 1)
            ids.append(edge)
            ts.append(np.tile(np.arange(1, FIELD_MAX_STEPS) / FIELD_MAX_STEPS,
                              int(many.sum())))
        edge = np.concatenate(ids)
        t = np.clip(np.concatenate(ts), 0.0, 1.0)
        order = np.lexsort((t, edge))
        edge, t = edge[order], t[order]
        same = edge[:-1] == edge[1:]
        e, t0, t1 = edge[:-1][same], t[:-1][same], t[1:][same]
        span = t1 - t0
        nodes = t0[:, None] + span[:, None] * _GAUSS_NODES[None, :]
        weights = span[:, None] * _GAUSS_WEIGHTS[None, :]
        return np.repeat(e, len(_GAUSS_NODES)), nodes.ravel(), weights.ravel()

    def path_wind(self, waypoints) -> Wind:
        """The wind along a polyline as a profile of headwind and crosswind against distance,
        for the cruise solve: constant on pieces of at most a quarter of the grid spacing, each
        with the field at its middle (the cruise then integrates the field by the midpoint rule,
        exactly on each piece, as the edge costs do)."""
        w = np.asarray(waypoints, dtype=float)
        seg = np.diff(w, axis=0)
        lengths = np.hypot(seg[:, 0], seg[:, 1])
        keep = lengths > 0
        w0, seg, lengths = w[:-1][keep], seg[keep], lengths[keep]
        counts = np.clip(np.ceil(lengths / (0.25 * self.field.spacing)), 1,
                         FIELD_MAX_PIECES).astype(np.int64)
        piece = np.repeat(np.arange(len(seg)), counts)
        first = np.cumsum(counts) - counts
        k = np.arange(int(counts.sum())) - first[piece]  # position of each piece in its segment
        mid = w0[piece] + ((k + 0.5) / counts[piece])[:, None] * seg[piece]
        head, cross = self.components(mid, seg[piece] / lengths[piece, None])
        ends = (np.cumsum(lengths) - lengths)[piece] + (k + 1) / counts[piece] * lengths[piece]
        return _piecewise(ends, head, cross)


def _piecewise(ends, head, cross) -> Wind:
    """A wind constant on consecutive pieces of a route ending at ``ends`` [m] (headwind and
    crosswind per piece [m/s]), jumping between them (the integration never steps across)."""
    starts = np.concatenate([[0.0], ends[:-1]])
    # Each piece's value from just after its start to its end (a step in between), the offset
    # a small part of the piece so that the distances keep increasing.
    eps = np.minimum(1e-6 * max(1.0, float(ends[-1])), 0.25 * (ends - starts))
    distance = np.column_stack([starts + eps * (np.arange(len(starts)) > 0), ends])
    return Wind(distance.ravel(), np.repeat(head, 2), np.repeat(cross, 2),
                breaks=tuple(float(e) for e in ends[:-1]))


def _convex(headings, per_metre) -> bool:
    """Whether the unit ball ``{r u(theta): r <= 1 / c(theta)}`` is convex: the polygon
    through its tabulated boundary points turns the same way at every vertex."""
    if not np.isfinite(per_metre).all():
        return False
    r = 1.0 / per_metre
    pts = np.column_stack([r * np.sin(headings), r * np.cos(headings)])
    e1 = np.roll(pts, -1, axis=0) - pts
    e2 = np.roll(e1, -1, axis=0)
    cross = e1[:, 0] * e2[:, 1] - e1[:, 1] * e2[:, 0]
    scale = np.abs(cross).max()
    return bool(np.all(cross <= 1e-9 * scale) or np.all(cross >= -1e-9 * scale))
