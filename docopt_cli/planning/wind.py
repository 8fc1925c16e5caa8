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
from ..model import CruiseProblem, UniformWind, Wind

TWO_PI = 2.0 * math.pi
#: Headings in the table (one degree apart).
HEADINGS = 360


def heading(a, b):
    """Heading of the segments ``a -> b`` [rad, clockwise from north, in [0, 2 pi)]."""
    d = np.asarray(b, dtype=float) - np.asarray(a, dtype=float)
    return np.mod(np.arctan2(d[..., 0], d[..., 1]), TWO_PI)


class HeadingCost:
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

    def __init__(self, problem: CruiseProblem, wind: UniformWind, weight: float,
                 costate: float, use_limits: bool = True):
        k = _constants(problem)
        envelope = FlightEnvelope(problem, k) if use_limits else None
        if envelope is not None and not envelope.active:
            envelope = None
        self.wind = wind
        self.headings = np.arange(HEADINGS) * (TWO_PI / HEADINGS)
        head, cross = wind.along(self.headings)
        table = np.empty(HEADINGS)
        guess = 100.0
        for i in range(HEADINGS):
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
        if not np.isfinite(table).any():
            raise ValueError("no heading makes headway in this wind")
        self.per_metre_table = table
        self.per_metre = float(table.min())
        self.convex = _convex(self.headings, table)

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
        ends = np.cumsum(lengths)
        starts = ends - lengths
        # Each segment's value from just after its start to its end (a step in between).
        eps = 1e-6 * max(1.0, float(ends[-1]))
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
