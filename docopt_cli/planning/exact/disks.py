"""The exact minimum-cost path among disks: a tangent graph, solved on a growing relaxation.

A shortest path among disjoint or overlapping disks consists of straight segments tangent to
the disks (or ending at the start or goal) and arcs along disk boundaries. The tangent graph's
nodes are the start, the goal and the tangent points; its edges are the collision-free tangent
segments (point-to-disk and the four bitangents of each pair of disks) and the arcs between
angularly consecutive tangent points on a circle that no other disk covers. In a uniform wind
the cost per metre depends on the heading; where it is a convex function of the displacement
(an asymmetric norm) the same graph holds every optimal route, made directed: each segment
costs its length times the cost per metre of its heading, each arc the integral of the cost
per metre along it, in each direction.

Two bounds keep the work near the route (docs/plan.md proves them):

- **Relaxation.** Among a subset ``S`` of the disks the optimum is no dearer than among all of
  them (fewer obstacles), so a path that is optimal among ``S`` and enters none of the other
  disks is optimal among all. The planner starts with the disks that the straight line
  enters, solves among them, tests the path against the whole city through its grid, adds
  the disks the path enters, and repeats until the path is free. Each round also tests the
  segments of its graph that lie on paths within :data:`NEAR_SLACK` of its optimum (their
  costs from the start and to the goal come from two Dijkstra runs), and adds the disks they
  enter too, so that the next rounds do not try those paths one by one; adding disks never
  changes the answer, only how soon it comes. Between rounds the graph is updated, not
  rebuilt: old segments are tested against the new disks only, and only pairs
  with a new disk are added.
- **Ellipse.** Every point of a path of cost at most ``C`` lies in the ellipse with foci at the
  start and goal and major axis ``C / c`` (``c`` the smallest cost per metre over headings).
  Disks and segments outside it are left out; the bound starts just above the straight line
  and is widened (and the graph rebuilt) only when the relaxation's optimum exceeds it.

Each round's graph is solved by scipy's Dijkstra on reduced costs ``w(u, v) - h(u) + h(v)``
with the consistent heuristic ``h(x) = c |x - goal|``, which is A* (it settles only nodes
whose ``g + h`` is within the bound).

The graph's segments come through the disks' exact tests
(:class:`~..obstacles.disks.Disks`); the arcs, the ellipse bound of a disk and the overlap graph
of :func:`separated` are disk geometry; polygons bring their own planners (:mod:`.mesh`,
:mod:`.polygons_wind`). :func:`docopt_cli.planning.exact.visibility_path` plans through
:func:`relaxation_path`, or through the compiled tangent graph of :mod:`.tangent` for lengths in
a large city.
"""

from __future__ import annotations

import math
import time

import numpy as np

from ..constants import GAP_TOLERANCE, GRAZE_TOLERANCE, TWO_PI
from ..costs import GraphCosts
from ..obstacles.disks import (
    Disks,
    collision_limit,
    disk_grid,
    disk_point_tangents,
    pair_bitangents,
    pair_distance_sq,
    walk_blocked,
)
from ..paths import path_length
from ..result import MESSAGES, PlanResult, PlanStatus
from .arcs import waypoints

#: Pairs of disks whose bitangents are generated and tested at once (fewer under a tight
#: memory limit).
PAIR_CHUNK = 200_000
#: Each relaxation round also tests against the city every segment of its graph on a path
#: at most this fraction dearer than the round's optimum, and adds the disks they enter: the
#: paths the next rounds would try, caught at once (fewer rounds). 0 tests the path only. A
#: larger slack adds more disks than it saves rounds (bench_scale's cities, 2026-12-17:
#: 100,000 buildings, seed 0, 1e-4 took 3.5 s against 2.5 s for 0; seed 1, interleaved on a
#: quiet machine, 1e-5 1.77-1.80 s in 7 rounds against 1.91-2.11 s in 11; 400,000, seed 0,
#: 111 s in 34 rounds against 123 s in 49; 16,000, unchanged).
NEAR_SLACK = 1e-5
#: Nearest disks of each circle whose shadows reject long tangents (see _SubsetIndex).
NEIGHBOURS = 64
#: Nearest disks of a segment's end circles tested densely before the grid walk.
DENSE = 8
#: Bytes of one stored segment of the graph with what the solve derives from it (estimate).
SEGMENT_BYTES = 420
#: Bytes per disk of the city's grid, k-d tree and masks (estimate).
DISK_BYTES = 160
#: Temporary memory per candidate segment while a chunk is tested (estimate) [bytes].
CANDIDATE_BYTES = 400
#: Working memory besides the graph and the candidates (estimate) [bytes].
WORK_BYTES = 2_000_000

class MemoryLimitExceeded(Exception):
    """The planner would need more memory than its limit (the message says how much)."""


# --------------------------------------------------------------------------- disk geometry


def _covered(ck, rk, cj, rj):
    """Angular intervals ``(lo, width)`` of the circles ``(ck, rk)`` covered by the disks
    ``(cj, rj)`` (row by row), and whether each pair meets at all. Disks apart by less than
    :data:`GAP_TOLERANCE` touch (a zero-width interval that still closes the circle there); a
    circle inside the other disk is covered whole."""
    dv = cj - ck
    d = np.hypot(dv[:, 0], dv[:, 1])
    meet = d < rk + rj + GAP_TOLERANCE
    inside = d + rk <= rj  # circle k within disk j
    around = d + rj <= rk  # disk j within circle k: it does not reach the circle
    meet &= ~around
    with np.errstate(invalid="ignore", divide="ignore"):
        cos_half = (rk * rk + d * d - rj * rj) / (2.0 * rk * np.where(d > 0, d, 1.0))
    half = np.arccos(np.clip(cos_half, -1.0, 1.0))
    lo = np.mod(np.arctan2(dv[:, 1], dv[:, 0]) - half, TWO_PI)
    width = np.where(inside, TWO_PI, 2.0 * half)
    lo = np.where(inside, 0.0, lo)
    return lo, width, meet


def _arc_blocked(start, width, lo, w):
    """Whether a covered interval ``[lo, lo + w]`` meets the open arc from ``start`` by
    ``width`` (counter-clockwise; all row by row)."""
    rel = np.mod(lo - start, TWO_PI)
    return (rel < width) | (rel + w > TWO_PI) | (w >= TWO_PI)


def _point_on_circles(point, centers, radii):
    """Positions of the circles ``point`` lies on (within the graze tolerance), and its angle
    on each."""
    d = np.hypot(*(point[None, :] - centers).T)
    tol = radii * GRAZE_TOLERANCE + 1e-9
    on = np.nonzero(np.abs(d - radii) <= tol)[0]
    ang = np.mod(np.arctan2(point[1] - centers[on, 1], point[0] - centers[on, 0]), TWO_PI)
    return on, ang


# --------------------------------------------------------------------------- the relaxation


class _SubsetIndex:
    """Exact segment tests against a subset of the city's disks, fast for tangents.

    A tangent segment leaves its circle along a tangent ray, given by the contact angle and
    the sense (counter-clockwise or clockwise) of the ray. For each circle, the rays that
    enter one of its ``neighbours`` nearest disks (centre ahead, within the reach ``R``: the
    distance to the farthest of them) fill a set of angular intervals, found in closed form.
    A tangent longer than ``R`` whose ray lies in that set is blocked; this rejects most long
    tangents of a relaxation at the cost of a binary search. The rest are tested against the
    same nearest disks densely, then walked through a grid.
    """

    def __init__(self, city: Disks, ids, neighbours: int = NEIGHBOURS, dense: int = DENSE):
        from scipy.spatial import cKDTree

        self.ids = ids
        self.centers = c = city.centers[ids]
        self.radii = radii = city.radii[ids]
        self.lim = lim = collision_limit(radii)
        self.grid = disk_grid(c, radii)
        self.row = np.full(len(city), -1, dtype=np.int64)
        self.row[ids] = np.arange(len(ids))
        n = len(ids)
        k = min(neighbours + 1, n)
        dist, nbr = cKDTree(c).query(c, k=k)
        dist = np.asarray(dist, dtype=float).reshape(n, k)[:, 1:]
        nbr = np.asarray(nbr, dtype=np.int64).reshape(n, k)[:, 1:]
        self.nbr = nbr[:, :dense]
        self.reach = dist[:, -1] if k > 1 else np.zeros(n)
        # Rays from circle i (true radius) into neighbour k (its collision radius), centre
        # ahead and the whole disk within the reach.
        use = (dist + np.maximum(lim[nbr], 0.0) <= self.reach[:, None]) & (dist > 0)
        i = np.repeat(np.arange(n), nbr.shape[1])[use.ravel()]
        j = nbr.ravel()[use.ravel()]
        d = dist.ravel()[use.ravel()]
        rho = np.maximum(lim[j], 0.0)
        w = c[j] - c[i]
        phi = np.arctan2(w[:, 1], w[:, 0])
        a1 = np.arccos(np.clip((radii[i] + rho) / d, -1.0, 1.0)) + 1e-12
        a2 = np.arccos(np.clip((radii[i] - rho) / d, -1.0, 1.0)) - 1e-12
        ok = a2 > a1
        i, phi, a1, a2 = i[ok], phi[ok], a1[ok], a2[ok]
        starts = np.concatenate([phi - a2, phi + a1])  # sense +1 (ccw), then -1 (cw)
        width = np.concatenate([a2 - a1, a2 - a1])
        key = np.concatenate([2 * i, 2 * i + 1])
        starts = np.mod(starts, TWO_PI)
        wrap = starts + width > TWO_PI
        # Split intervals that wrap past 2 pi; groups are 4 pi apart so that a running
        # maximum of the ends never leaks from one group into the next.
        lo = np.concatenate([starts, np.zeros(int(wrap.sum()))])
        hi = np.concatenate([np.minimum(starts + width, TWO_PI), starts[wrap] + width[wrap]
                             - TWO_PI])
        key = np.concatenate([key, key[wrap]])
        enc_lo = key * (2.0 * TWO_PI) + lo
        enc_hi = key * (2.0 * TWO_PI) + hi
        order = np.argsort(enc_lo)
        enc_lo, enc_hi = enc_lo[order], enc_hi[order]
        # Merge overlapping intervals into runs (a run never crosses into the next group).
        reach_hi = np.maximum.accumulate(enc_hi) if len(enc_hi) else enc_hi
        new_run = np.ones(len(enc_lo), dtype=bool)
        new_run[1:] = enc_lo[1:] > reach_hi[:-1]
        first = np.nonzero(new_run)[0] if len(enc_lo) else np.empty(0, np.int64)
        last = np.append(first[1:], len(enc_lo)) - 1 if len(first) else first
        self.run_lo = enc_lo[first]
        self.run_hi = reach_hi[last] if len(last) else np.empty(0)

    def _covered(self, row, sense_cw, start, width):
        """Whether the contact angles ``[start, start + width]`` (sense 0 counter-clockwise,
        1 clockwise) of the circles ``row`` are all in the blocked runs."""
        if len(self.run_lo) == 0:
            return np.zeros(len(row), dtype=bool)
        start = np.mod(start, TWO_PI)
        base = (2 * row + sense_cw) * (2.0 * TWO_PI)
        end = start + width
        first = np.minimum(end, TWO_PI)
        enc = base + start
        at = np.maximum(np.searchsorted(self.run_lo, enc, side="right") - 1, 0)
        ok = (self.run_lo[at] <= enc) & (self.run_hi[at] >= base + first)
        wrap = end > TWO_PI
        if wrap.any():  # the part past 2 pi, from 0
            enc0 = base[wrap]
            at0 = np.maximum(np.searchsorted(self.run_lo, enc0, side="right") - 1, 0)
            ok[wrap] &= (self.run_lo[at0] <= enc0) & (self.run_hi[at0] >= enc0 + end[wrap]
                                                      - TWO_PI)
        return ok

    def _ray_blocked(self, row, sense_cw, angle):
        return self._covered(row, sense_cw, angle, np.zeros(len(row)))

    def pairs_blocked(self, i, j):
        """Whether every bitangent of the circle pairs ``(i[k], j[k])`` (city positions) is
        certainly blocked: longer than one end's reach, with all its rays from that end in the
        blocked runs."""
        ri_row, rj_row = self.row[i], self.row[j]
        ci, cj = self.centers[ri_row], self.centers[rj_row]
        ri, rj = self.radii[ri_row], self.radii[rj_row]
        dv = cj - ci
        d = np.hypot(dv[:, 0], dv[:, 1])
        beta = np.arctan2(dv[:, 1], dv[:, 0])
        inner = d > ri + rj + GAP_TOLERANCE
        # Concentric circles (d = 0) have no bitangent: their angles come out inf or nan, and
        # their shortest tangent 0 is never "far", so they are never marked blocked here.
        with np.errstate(invalid="ignore", divide="ignore"):
            shortest = np.sqrt(np.maximum(d * d - (ri + rj) ** 2, 0.0))
            phi_o = np.arccos(np.clip((ri - rj) / d, -1.0, 1.0))
            phi_in = np.where(inner, np.arccos(np.clip((ri + rj) / d, -1.0, 1.0)), phi_o)
        out = np.zeros(len(i), dtype=bool)
        for row, b, po in ((ri_row, beta, phi_o), (rj_row, beta + math.pi, math.pi - phi_o)):
            far = (shortest > self.reach[row]) & ~out
            if not far.any():
                continue
            k = np.nonzero(far)[0]
            w = po[k] - phi_in[k]
            cov = self._covered(row[k], np.ones(len(k), np.int64), b[k] + phi_in[k], w) & \
                self._covered(row[k], np.zeros(len(k), np.int64), b[k] - po[k], w)
            out[k[cov]] = True
        return out

    def blocked(self, P, Q, cp, cq, ap, aq):
        """Whether each segment ``P[k] -> Q[k]`` (ends on the circles ``cp[k]``, ``cq[k]`` at
        the angles ``ap[k]``, ``aq[k]``; city positions, or negative for the start and goal)
        enters a disk of the subset."""
        out = np.zeros(len(P), dtype=bool)
        lim_sq = np.maximum(self.lim, 0.0) ** 2
        d = Q - P
        length = np.hypot(d[:, 0], d[:, 1])
        for ends, ang, sign in ((cp, ap, 1.0), (cq, aq, -1.0)):
            sel = np.nonzero(ends >= 0)[0]
            row = self.row[ends[sel]]
            sel, row = sel[row >= 0], row[row >= 0]
            far = length[sel] > self.reach[row]
            sel, row = sel[far], row[far]
            if sel.size == 0:
                continue
            a = ang[sel]
            along = sign * (-d[sel, 0] * np.sin(a) + d[sel, 1] * np.cos(a))
            out[sel[self._ray_blocked(row, (along < 0).astype(np.int64), a)]] = True
        for ends in (cp, cq):
            sel = np.nonzero((ends >= 0) & ~out)[0]
            sel = sel[self.row[ends[sel]] >= 0]
            if sel.size == 0 or self.nbr.shape[1] == 0:
                continue
            nb = self.nbr[self.row[ends[sel]]]
            k = nb.shape[1]
            d2 = pair_distance_sq(np.repeat(P[sel], k, axis=0), np.repeat(Q[sel], k, axis=0),
                                   self.centers[nb.ravel()]).reshape(-1, k)
            out[sel[(d2 < lim_sq[nb]).any(axis=1)]] = True
        rest = np.nonzero(~out)[0]
        if rest.size:
            out[rest] = walk_blocked(self.grid, P[rest], Q[rest], self.centers, self.lim)
        return out


class _Relaxation:
    """The tangent graph among a growing subset ``S`` of the city's disks, pruned by an
    ellipse of length ``bound`` about the start and goal.

    Segments are stored with the positions of their end circles in the city (``-1`` the start,
    ``-2`` the goal), free with respect to the disks of ``S`` (but not necessarily the city).
    """

    def __init__(self, start, goal, city: Disks, costs: GraphCosts, memory_limit: float | None,
                 base_bytes: int):
        self.s, self.g = start, goal
        self.city = city
        self.costs = costs
        self.memory_limit = memory_limit
        self.base_bytes = base_bytes
        self.in_s = np.zeros(len(city), dtype=bool)
        self.members = np.empty(0, np.int64)
        self._cov_circle = np.empty(0, np.int64)
        self._cov_lo = np.empty(0)
        self._cov_width = np.empty(0)
        self.lower = (np.hypot(*(city.centers - start).T) + np.hypot(*(city.centers - goal).T)
                      - 2.0 * city.radii)
        self.bound = math.inf
        self._clear()

    FIELDS = ("P", "Q", "cp", "cq", "ap", "aq", "length", "fwd", "bwd", "verified")

    def _clear(self):
        self._pending: list = []
        self._pending_count = 0
        self.P = np.empty((0, 2))
        self.Q = np.empty((0, 2))
        self.cp = np.empty(0, np.int64)
        self.cq = np.empty(0, np.int64)
        self.ap = np.empty(0)
        self.aq = np.empty(0)
        self.length = np.empty(0)
        self.fwd = np.empty(0)
        self.bwd = np.empty(0)
        self.verified = np.empty(0, dtype=bool)  # found free of the whole city
        self._solved = None
        self.peak_segments = 0

    # -- memory -------------------------------------------------------------------------------

    def _check_memory(self, candidates: int):
        if self.memory_limit is None:
            return
        segments = len(self.length) + self._pending_count
        need = self.base_bytes + WORK_BYTES + SEGMENT_BYTES * segments + \
            CANDIDATE_BYTES * candidates
        if need > self.memory_limit:
            raise MemoryLimitExceeded(
                f"the exact planner would need about {_gb(need)} (a tangent graph of "
                f"{segments:,} segments among {len(self.members):,} "
                f"of the city's {len(self.city):,} disks), more than planner.memory_limit "
                f"({_gb(self.memory_limit)})")

    # -- building -----------------------------------------------------------------------------

    def active(self):
        """Positions (in the city) of the disks of ``S`` inside the ellipse."""
        m = self.members
        return m[self.lower[m] <= self.bound * (1 + 1e-12)]

    def _keep(self, P, Q, cp, cq, ap, aq, index):
        """Prune candidate segments by the ellipse, test them against the disks of ``index``
        (a :class:`_SubsetIndex`) and store the free ones."""
        if len(P) == 0:
            return
        self._check_memory(len(P))
        length = np.hypot(*(Q - P).T)
        s, g = self.s, self.g
        via_p = np.hypot(*(P - s).T) + length + np.hypot(*(g - Q).T)
        via_q = np.hypot(*(Q - s).T) + length + np.hypot(*(g - P).T)
        keep = np.nonzero(np.minimum(via_p, via_q) <= self.bound * (1 + 1e-12))[0]
        if keep.size == 0:
            return
        if index is not None:
            keep = keep[~index.blocked(P[keep], Q[keep], cp[keep], cq[keep], ap[keep],
                                       aq[keep])]
        P, Q, cp, cq, ap, aq, length = (x[keep] for x in (P, Q, cp, cq, ap, aq, length))
        self._pending_count += len(P)
        self._check_memory(0)
        fwd, bwd = self.costs.segments(P, Q, length)
        self._pending.append((P, Q, cp, cq, ap, aq, length, fwd, bwd,
                              np.zeros(len(P), dtype=bool)))

    def _flush(self):
        """Append the segments kept since the last flush to the store."""
        if self._pending:
            parts = list(zip(*self._pending))
            for name, old, new in zip(self.FIELDS, (getattr(self, f) for f in self.FIELDS),
                                      parts):
                setattr(self, name, np.concatenate([old, *new]))
        self._pending, self._pending_count = [], 0
        self.peak_segments = max(self.peak_segments, len(self.length))

    def _endpoint_segments(self, ids, index):
        """Tangents from the start and the goal to the circles ``ids`` (city positions), and
        the start or goal itself as a node of a circle it lies on."""
        c, r = self.city.centers[ids], self.city.radii[ids]
        for point, pid in ((self.s, -1), (self.g, -2)):
            pts, k, ang = disk_point_tangents(point, c, r)
            base = np.broadcast_to(point, pts.shape)
            zeros = np.zeros(len(k))
            ends = np.full(len(k), pid)
            if pid == -1:
                self._keep(base, pts, ends, ids[k], zeros, ang, index)
            else:
                self._keep(pts, base, ids[k], ends, ang, zeros, index)
            on, on_ang = _point_on_circles(point, c, r)
            if on.size:  # a zero-length segment from the point to itself, as a circle node
                at = np.broadcast_to(point, (len(on), 2))
                zeros = np.zeros(len(on))
                ends = np.full(len(on), pid)
                if pid == -1:
                    self._keep(at, at, ends, ids[on], zeros, on_ang, index)
                else:
                    self._keep(at, at, ids[on], ends, on_ang, zeros, index)

    def _pairs(self, rows, cols, index, triangle: bool):
        """Bitangents of the pairs (rows x cols), or of the pairs ``i < j`` of ``rows`` when
        ``triangle``, in blocks: each pair first pruned by its own ellipse bound (any path
        touching both disks is at least as long) and by the certain blocking of all its
        tangents (:meth:`_SubsetIndex.pairs_blocked`)."""
        city, bound = self.city, self.bound * (1 + 1e-12)
        if triangle:
            cols = rows
        if len(rows) == 0 or len(cols) == 0:
            return
        cc, cr = city.centers[cols], city.radii[cols]
        c_s = np.hypot(*(cc - self.s).T)
        c_g = np.hypot(*(cc - self.g).T)
        rc, rr = city.centers[rows], city.radii[rows]
        r_s = np.hypot(*(rc - self.s).T)
        r_g = np.hypot(*(rc - self.g).T)
        pairs = PAIR_CHUNK
        if self.memory_limit is not None:  # four candidates a pair, with room to spare
            room = self.memory_limit - self.base_bytes - WORK_BYTES - SEGMENT_BYTES * (
                len(self.length) + self._pending_count)
            pairs = int(min(pairs, max(1000.0, room / (16 * CANDIDATE_BYTES))))
        step = max(1, pairs // len(cols))
        for k0 in range(0, len(rows), step):
            k1 = min(k0 + step, len(rows))
            dx = cc[None, :, 0] - rc[k0:k1, None, 0]
            dy = cc[None, :, 1] - rc[k0:k1, None, 1]
            d = np.sqrt(dx * dx + dy * dy)
            lb = np.minimum(r_s[k0:k1, None] + d + c_g[None, :], c_s[None, :] + d
                            + r_g[k0:k1, None]) - 2.0 * (rr[k0:k1, None] + cr[None, :])
            ok = lb <= bound
            if triangle:
                ok &= np.arange(len(cols))[None, :] > np.arange(k0, k1)[:, None]
            ii, jj = np.nonzero(ok)
            if ii.size == 0:
                continue
            i, j = rows[k0 + ii], cols[jj]
            if index is not None:
                free = ~index.pairs_blocked(i, j)
                i, j = i[free], j[free]
            if i.size == 0:
                continue
            p, q, ci, cj, ai, aj = pair_bitangents(city.centers, city.radii, i, j)
            self._keep(p, q, ci, cj, ai, aj, index)

    def _index(self, ids):
        return _SubsetIndex(self.city, ids) if len(ids) else None

    def rebuild(self, bound: float):
        """The whole graph among ``S`` for a new bound."""
        self.bound = bound
        self._clear()
        act = self.active()
        index = self._index(act)
        self._keep(self.s[None, :], self.g[None, :], np.array([-1]), np.array([-2]),
                   np.zeros(1), np.zeros(1), index)
        self._endpoint_segments(act, index)
        self._pairs(act, act, index, triangle=True)
        self._flush()

    def add(self, new):
        """Add disks (city positions) to ``S`` and update the graph."""
        new = np.setdiff1d(np.asarray(new, dtype=np.int64), self.members)
        if new.size == 0:
            return
        self._solved = None
        old = self.active()
        self.members = np.concatenate([self.members, new])
        self.in_s[new] = True
        self._cover(new)
        new = new[self.lower[new] <= self.bound * (1 + 1e-12)]
        if new.size == 0:
            return
        # Old segments against the new disks only (bounding boxes first).
        if len(self.length):
            blocked = np.zeros(len(self.length), dtype=bool)
            lo = np.minimum(self.P, self.Q)
            hi = np.maximum(self.P, self.Q)
            lim = np.maximum(collision_limit(self.city.radii[new]), 0.0)
            for c, r, lim_k in zip(self.city.centers[new], self.city.radii[new], lim):
                near = np.nonzero((lo[:, 0] - r < c[0]) & (hi[:, 0] + r > c[0])
                                  & (lo[:, 1] - r < c[1]) & (hi[:, 1] + r > c[1]))[0]
                if near.size:
                    d2 = pair_distance_sq(self.P[near], self.Q[near],
                                           np.broadcast_to(c, (near.size, 2)))
                    blocked[near[d2 < lim_k * lim_k]] = True
            keep = ~blocked
            for name in self.FIELDS:
                setattr(self, name, getattr(self, name)[keep])
        index = self._index(np.concatenate([old, new]))
        self._endpoint_segments(new, index)
        self._pairs(new, old, index, triangle=False)
        self._pairs(new, new, index, triangle=True)
        self._flush()

    # -- solving ------------------------------------------------------------------------------

    def solve(self):
        """The cheapest path in the graph within the bound (A* through scipy's Dijkstra), or
        None. Returns ``(cost, length, steps, nodes)``."""
        from scipy.sparse import csr_matrix
        from scipy.sparse.csgraph import dijkstra

        m = len(self.length)
        if m == 0:
            return None
        costs = self.costs
        ends = np.concatenate([self.cp, self.cq])
        on_circle = ends >= 0
        node = np.where(ends == -1, 0, 1)
        node[on_circle] = 2 + np.arange(int(on_circle.sum()))
        n_nodes = 2 + int(on_circle.sum())
        u, v = node[:m], node[m:]
        xy = np.empty((n_nodes, 2))
        xy[0], xy[1] = self.s, self.g
        xy[u], xy[v] = self.P, self.Q
        circle = np.full(n_nodes, -1, dtype=np.int64)
        angle = np.zeros(n_nodes)
        circle[u], circle[v] = self.cp, self.cq
        angle[u], angle[v] = self.ap, self.aq
        circle[:2] = -1

        seg_fwd, seg_bwd = self.fwd, self.bwd
        arc_u, arc_v, arc_w, double = self._arcs(circle, angle)
        radius = self.city.radii[np.maximum(circle[arc_u], 0)]
        arc_ccw, arc_cw = costs.arcs(radius, angle[arc_u], arc_w)
        n_arc = len(arc_u)
        eu = np.concatenate([u, v, arc_u, arc_v])
        ev = np.concatenate([v, u, arc_v, arc_u])
        ew = np.concatenate([seg_fwd, seg_bwd, arc_ccw, arc_cw])
        # Edge k: segment k forward (k < m), backward (m + k), arc k counter-clockwise
        # (2m + k) or clockwise (2m + n_arc + k). Only the two arcs of a circle with two nodes
        # join the same nodes; of those, the cheaper in each direction is kept.
        drop = ~np.isfinite(ew) | (eu == ev)
        dbl = np.nonzero(np.concatenate([np.zeros(2 * m, bool), double, double]))[0]
        if dbl.size:
            key = eu[dbl] * n_nodes + ev[dbl]
            order = np.lexsort((ew[dbl], key))
            first = np.ones(len(order), dtype=bool)
            first[1:] = key[order[1:]] != key[order[:-1]]
            drop[dbl[order[~first]]] = True
        keep = np.nonzero(~drop)[0]
        # A*: reduced costs with h(x) = c |x - goal| (consistent: every edge costs at least
        # c times its chord).
        h = costs.unit * np.hypot(*(xy - self.g).T)
        reduced = np.maximum(ew[keep] - h[eu[keep]] + h[ev[keep]], 1e-300)
        by_row = np.argsort(eu[keep], kind="stable")
        keep, reduced = keep[by_row], reduced[by_row]
        indptr = np.concatenate([[0], np.cumsum(np.bincount(eu[keep], minlength=n_nodes))])
        graph = csr_matrix((reduced, ev[keep], indptr), shape=(n_nodes, n_nodes))
        cost_bound = self.bound * costs.unit
        dist, pred = dijkstra(graph, directed=True, indices=0, return_predecessors=True,
                              limit=cost_bound - h[0] + 1e-9 * cost_bound)
        if not np.isfinite(dist[1]):
            return None
        self._solved = (graph, dist, h, u, v)
        path = [1]
        while path[-1] != 0:
            path.append(int(pred[path[-1]]))
        path.reverse()
        steps: list[tuple] = []
        total_cost = total_length = 0.0
        for a, b in zip(path[:-1], path[1:]):
            row = keep[indptr[a]:indptr[a + 1]]
            e = int(row[np.nonzero(ev[row] == b)[0][0]])
            total_cost += float(ew[e])
            if e < 2 * m:
                total_length += float(self.length[e % m])
                steps.append(("segment",))
            else:
                k = (e - 2 * m) % n_arc
                total_length += float(radius[k] * arc_w[k])
                steps.append(("arc", int(circle[a]), float(angle[arc_u[k]]), float(arc_w[k]),
                              e - 2 * m < n_arc))
        return total_cost, total_length, steps, (path, xy, n_nodes)

    def _arcs(self, circle, angle):
        """Arcs between angularly consecutive nodes of each circle that no disk of ``S``
        covers: node ids ``u, v`` (counter-clockwise from ``u`` to ``v``) and widths [rad]."""
        on = np.nonzero(circle >= 0)[0]
        if on.size < 2:
            return np.empty(0, np.int64), np.empty(0, np.int64), np.empty(0), np.empty(0, bool)
        order = on[np.lexsort((angle[on], circle[on]))]
        c = circle[order]
        group_start = np.ones(len(order), dtype=bool)
        group_start[1:] = c[1:] != c[:-1]
        starts = np.nonzero(group_start)[0]
        sizes = np.diff(np.append(starts, len(order)))
        nxt = np.arange(1, len(order) + 1)
        last = np.append(starts[1:], len(order)) - 1
        nxt[last] = starts
        multi = np.repeat(sizes >= 2, sizes)
        u, v = order[multi], order[nxt[multi]]
        width = np.mod(angle[v] - angle[u], TWO_PI)
        double = np.repeat(sizes == 2, sizes)[multi]
        if self._cov_circle.size:
            blocked = _blocked_by(circle[u], angle[u], width, self._cov_circle, self._cov_lo,
                                  self._cov_width)
            u, v, width, double = u[~blocked], v[~blocked], width[~blocked], double[~blocked]
        return u, v, width, double

    def _cover(self, new):
        """Record the intervals of the circles of ``S`` covered by the new disks, and of the new
        circles covered by the disks of ``S`` (``new`` already in ``S``)."""
        city = self.city
        pt, near = city.near_points(city.centers[new], city.radii[new] + GAP_TOLERANCE)
        a, b = new[pt], near
        keep = self.in_s[b] & (a != b)
        a, b = a[keep], b[keep]
        # Each pair both ways; a pair of two new disks is found from both, once each way.
        old = ~np.isin(b, new)
        a, b = np.concatenate([a, b[old]]), np.concatenate([b, a[old]])
        lo, w, meet = _covered(city.centers[a], city.radii[a], city.centers[b], city.radii[b])
        self._cov_circle = np.concatenate([self._cov_circle, a[meet]])
        self._cov_lo = np.concatenate([self._cov_lo, lo[meet]])
        self._cov_width = np.concatenate([self._cov_width, w[meet]])

    # -- checking against the city ------------------------------------------------------------

    def near_optimal_entered(self, cost, slack):
        """Positions (in the city) of the disks outside ``S`` entered by the segments of the
        last solved graph that lie on some path costing at most ``cost * (1 + slack)``, the
        paths the next rounds would try; the segments found free are marked so, and not
        tested again."""
        from scipy.sparse.csgraph import dijkstra

        if self._solved is None or len(self.length) == 0:
            return np.empty(0, np.int64)
        graph, dist, h, u, v = self._solved
        limit = cost * (1 + slack + 1e-12)  # the path itself, whatever the rounding
        # The graph's weights are A*'s reduced ones, w - h(a) + h(b) >= 0 with h(goal) = 0:
        # a path from x costs dist(x) + h(x) - h(start) from the start, and to the goal
        # (Dijkstra on the reversed graph) its reduced cost plus h(x).
        from_s = dist + h[0] - h
        to_g = dijkstra(graph.T.tocsr(), directed=True, indices=1, limit=limit) + h
        near = ((from_s[u] + self.fwd + to_g[v] <= limit)
                | (from_s[v] + self.bwd + to_g[u] <= limit)) & ~self.verified
        k = np.nonzero(near)[0]
        if k.size == 0:
            return np.empty(0, np.int64)
        city = self.city
        seg, disk = city.grid.candidates(self.P[k], self.Q[k])
        if seg.size == 0:
            self.verified[k] = True
            return np.empty(0, np.int64)
        out = ~self.in_s[disk]
        seg, disk = seg[out], disk[out]
        lim = np.maximum(collision_limit(city.radii[disk]), 0.0)
        d2 = pair_distance_sq(self.P[k[seg]], self.Q[k[seg]], city.centers[disk])
        inside = d2 < lim * lim
        free = np.ones(k.size, dtype=bool)
        free[seg[inside]] = False
        self.verified[k[free]] = True
        return np.unique(disk[inside])

    def entered(self, steps, nodes):
        """Positions (in the city) of the disks outside ``S`` that the path enters."""
        path, xy, _ = nodes
        seg_a, seg_b = [], []
        hits = []
        for (a, b), how in zip(zip(path[:-1], path[1:]), steps):
            if how[0] == "segment":
                seg_a.append(xy[a])
                seg_b.append(xy[b])
            else:
                _, k, start, width, _ccw = how
                hits.append(self._arc_entered(k, start, width))
        if seg_a:
            hits.append(self.city.entered(np.array(seg_a), np.array(seg_b)))
        hit = np.unique(np.concatenate(hits)) if hits else np.empty(0, np.int64)
        return hit[~self.in_s[hit]]

    def _arc_entered(self, k, start, width):
        city = self.city
        c, r = city.centers[k], city.radii[k]
        _, near = city.near_points(c, r + GAP_TOLERANCE)
        near = near[near != k]
        if near.size == 0:
            return near
        lo, w, meet = _covered(np.broadcast_to(c, (near.size, 2)), np.full(near.size, r),
                               city.centers[near], city.radii[near])
        return near[meet & _arc_blocked(start, width, lo, w)]


def _blocked_by(arc_circle, arc_start, arc_width, cov_circle, cov_lo, cov_width):
    """Whether each arc meets a covered interval of its own circle."""
    order = np.argsort(cov_circle, kind="stable")
    cc, lo, w = cov_circle[order], cov_lo[order], cov_width[order]
    first = np.searchsorted(cc, arc_circle, side="left")
    count = np.searchsorted(cc, arc_circle, side="right") - first
    blocked = np.zeros(len(arc_circle), dtype=bool)
    if count.sum() == 0:
        return blocked
    arc = np.repeat(np.arange(len(arc_circle)), count)
    idx = np.repeat(first - (np.cumsum(count) - count), count) + np.arange(count.sum())
    hit = _arc_blocked(arc_start[arc], arc_width[arc], lo[idx], w[idx])
    blocked[arc[hit]] = True
    return blocked


def _gb(nbytes: float) -> str:
    return f"{nbytes / 1e9:.2f} GB" if nbytes >= 1e8 else f"{nbytes / 1e6:.0f} MB"


# --------------------------------------------------------------------------- walled in


def separated(start, goal, disks: Disks, *, memory_limit: float | None = None) -> bool:
    """Whether the union of the disks separates ``start`` from ``goal`` (walls one in).

    The union separates them only if one connected component of overlapping disks does
    (Janiszewski's theorem: two disjoint closed sets, neither separating two points, do not
    separate them together); disks apart by less than :data:`GAP_TOLERANCE` count as
    overlapping. The components come from union-find over the pairs of a k-d tree (O(n log n)).
    A component of fewer than three disks has no hole, and one can only enclose a point
    inside its bounding box; such a component separates the points when the exact planner
    among its disks alone finds no path.
    """
    if len(disks) < 3:
        return False
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import connected_components

    c, r = disks.centers, disks.radii
    pairs = disks.tree.query_pairs(2.0 * disks.max_radius + GAP_TOLERANCE,
                                   output_type="ndarray")
    if len(pairs) == 0:
        return False
    i, j = pairs[:, 0], pairs[:, 1]
    touch = np.hypot(*(c[i] - c[j]).T) < r[i] + r[j] + GAP_TOLERANCE
    i, j = i[touch], j[touch]
    n = len(r)
    graph = coo_matrix((np.ones(len(i)), (i, j)), shape=(n, n))
    count, label = connected_components(graph, directed=False)
    sizes = np.bincount(label, minlength=count)
    box = disks.bounds()
    lo = np.full((count, 2), np.inf)
    hi = np.full((count, 2), -np.inf)
    np.minimum.at(lo, label, box[:, :2])
    np.maximum.at(hi, label, box[:, 2:])
    s = np.asarray(start, dtype=float)
    g = np.asarray(goal, dtype=float)
    inside = np.zeros(count, dtype=bool)
    for p in (s, g):
        inside |= np.all((lo <= p) & (p <= hi), axis=1)
    candidates = np.nonzero(inside & (sizes >= 3))[0]
    if candidates.size == 0:
        return False
    order = np.argsort(label, kind="stable")
    starts = np.concatenate([[0], np.cumsum(sizes)])
    for comp in candidates:
        members = order[starts[comp]:starts[comp + 1]]
        result = relaxation_path(s, g, disks.subset(members), check_separation=False,
                                 memory_limit=memory_limit, complete=True)
        if not result.success:
            return True
    return False


# --------------------------------------------------------------------------- the planner


def relaxation_path(start, goal, disks: Disks, *, edge_cost=None, arc_step=math.radians(1.0),
                    initial_slack=3e-3, memory_limit: float | None = None,
                    check_separation: bool = True, complete: bool = False,
                    margin: float | None = None, time_limit: float | None = None,
                    near_slack: float = NEAR_SLACK, compiled=None) -> PlanResult:
    """Exact minimum-cost path from ``start`` to ``goal`` among ``disks`` by the relaxation of
    this module; the parameters and the result are those of
    :func:`docopt_cli.planning.exact.visibility_path`, which plans through it.

    ``compiled``, optional, is ``compiled(start, goal, costs, t0)``: asked once the checks
    common to both planners have passed (the memory for the city's index, the straight line,
    the walled-in test), it returns the path of another planner (the compiled tangent graph),
    or None to let the relaxation plan.
    """
    t0 = time.perf_counter()
    s = np.asarray(start, dtype=float)
    g = np.asarray(goal, dtype=float)
    costs = GraphCosts(edge_cost)
    direct = math.hypot(*(g - s))
    straight_cost = float(costs.segments(s[None], g[None], np.array([direct]))[0][0])

    def fail(status, message=None, considered=0):
        return PlanResult(False, MESSAGES[status] if message is None else message, "visibility",
                          np.empty((0, 2)), planning_time=time.perf_counter() - t0,
                          obstacles_considered=considered, status=status)

    base_bytes = DISK_BYTES * len(disks)
    if memory_limit is not None and base_bytes + WORK_BYTES > memory_limit:
        return fail(PlanStatus.MEMORY_LIMIT,
                    f"the exact planner would need about {_gb(base_bytes + WORK_BYTES)} for "
                    f"the index of the city's {len(disks):,} disks and its working memory, "
                    f"more than planner.memory_limit ({_gb(memory_limit)})")
    first = disks.entered(s[None], g[None]) if len(disks) else np.empty(0, np.int64)
    if first.size == 0:
        wp = np.array([s, g])
        return PlanResult(True, "the straight line is free", "visibility", wp, direct,
                          costs.total(direct, straight_cost), direct, tree_size=2,
                          planning_time=time.perf_counter() - t0)
    if check_separation and separated(s, g, disks, memory_limit=memory_limit):
        return fail(PlanStatus.WALLED_IN)
    if compiled is not None:
        found = compiled(s, g, costs, t0)
        if found is not None:
            return found
    if margin is None:
        margin = 0.05 * disks.max_radius
    base = direct * costs.unit  # no path costs less (graph units)
    cost_bound = max(straight_cost, base) * (1 + initial_slack) if math.isfinite(
        straight_cost) else 2.0 * base
    if complete:
        cost_bound = math.inf
    relax = _Relaxation(s, g, disks, costs, memory_limit, base_bytes)
    rounds = rebuilds = 0
    try:
        relax.add(_near_path(disks, np.array([s, g]), margin, first))
        relax.rebuild(cost_bound / costs.unit)
        while True:
            if time_limit is not None and time.perf_counter() - t0 > time_limit:
                return fail(PlanStatus.TIME_LIMIT,
                            f"the exact planner gave up after {time_limit:g} s ({rounds} "
                            f"relaxation rounds, {len(relax.members):,} of {len(disks):,} "
                            "disks; planner.time_limit)", len(relax.members))
            rounds += 1
            found = relax.solve()
            if found is None:
                if not math.isfinite(relax.bound):
                    return fail(PlanStatus.NO_HEADWAY if costs.no_headway
                                else PlanStatus.WALLED_IN, considered=len(relax.members))
                # The excess four times larger; from at least 1e-9 of the straight line, so
                # that a first bound with no slack (initial_slack 0) widens too.
                cost_bound = base + 4.0 * max(cost_bound - base, 1e-9 * base)
                if cost_bound / costs.unit > _complete_bound(relax):
                    cost_bound = math.inf
                relax.rebuild(cost_bound / costs.unit)
                rebuilds += 1
                continue
            cost, length, steps, nodes = found
            hit = relax.entered(steps, nodes)
            if hit.size == 0:
                break
            wp = waypoints(steps, nodes, disks, arc_step, refine=False)
            if near_slack > 0:
                hit = np.union1d(hit, relax.near_optimal_entered(cost, near_slack))
            relax.add(_near_path(disks, wp, margin, hit))
    except MemoryLimitExceeded as exc:
        return fail(PlanStatus.MEMORY_LIMIT, str(exc), len(relax.members))
    wp = waypoints(steps, nodes, disks, arc_step)
    return PlanResult(True, f"exact {'minimum-cost' if costs.directed else 'shortest'} path "
                      f"({rounds} relaxation rounds, {len(relax.members)} of {len(disks)} disks"
                      f", {relax.peak_segments} segments)", "visibility", wp,
                      path_length(wp), costs.total(length, cost), length,
                      tree_size=nodes[2], planning_time=time.perf_counter() - t0,
                      obstacles_considered=len(relax.members))


def _near_path(disks: Disks, waypoints, margin, hit):
    """The disks a path enters (``hit``) and those within ``margin`` [m] of it."""
    if margin <= 0 or len(waypoints) < 2:
        return hit
    a, b = waypoints[:-1], waypoints[1:]
    seg, disk = disks.grid.candidates(a, b)
    if seg.size == 0:
        return hit
    d2 = pair_distance_sq(a[seg], b[seg], disks.centers[disk])
    near = disk[d2 < (disks.radii[disk] + margin) ** 2]
    return np.union1d(hit, near)


def _complete_bound(relax: _Relaxation) -> float:
    """A bound [m] at which the ellipse leaves out nothing of the relaxation: every disk and
    every segment among its disks lies within it."""
    m = relax.members
    c, r = relax.city.centers[m], relax.city.radii[m]
    reach = float(np.max(np.hypot(*(c - relax.s).T) + r))
    reach_g = float(np.max(np.hypot(*(c - relax.g).T) + r))
    return 3.0 * reach + reach_g + math.hypot(*(relax.g - relax.s))
