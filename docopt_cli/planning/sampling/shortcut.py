"""Path shortcutting: shorten a collision-free polyline without leaving its homotopy class
(by length, or in wind by an edge cost), for any :class:`~..obstacles.base.Obstacles`."""

from __future__ import annotations

import time

import numpy as np

from ..obstacles.base import Obstacles
from ..paths import path_length


def shortcut(waypoints, obstacles: Obstacles, *, rounds: int = 30, subdivide_rounds: int = 4,
             max_vertices: int = 400, rtol: float | None = None, deadline: float | None = None,
             edge_cost=None) -> np.ndarray:
    """Shorten a collision-free polyline without making it collide with ``obstacles``.

    Repeats: a greedy line-of-sight pass (from each kept vertex, jump to the farthest visible
    one in a window ahead that doubles while its last vertex is visible; in wind, the
    farthest that costs no more than the path it skips), then (in the first
    ``subdivide_rounds`` rounds) a subdivision, and a "pull tight" pass (every other interior
    vertex at once, then the others, each moved as far as it stays free toward the segment
    joining its neighbours), until the length improves by less than ``rtol``. It converges to
    a locally shortest path in the same homotopy class; vertices settle where segments graze
    obstacles. ``deadline`` (a ``time.perf_counter()`` value) is checked after every greedy
    jump and before each half of a pull pass (one segment test of up to 16 candidate points
    a vertex): the path returned when it passes is the last collision-free one.

    With an ``edge_cost`` (``edge_cost(a, b)`` for arrays of points; in wind) it lowers that
    cost instead of the length: a jump is taken only where the straight segment costs no more
    than the part of the path it replaces (a detour around a headwind is kept), and a vertex
    moves to the cheapest free point toward the chord. ``rtol`` (the relative improvement of a
    round below which it stops) is 1e-9 for lengths and :data:`WIND_SHORTCUT_RTOL` for costs by
    default.
    """
    wp = np.asarray(waypoints, dtype=float)
    if len(wp) < 3:
        return wp
    local = obstacles.near_hull(wp)  # shortening never leaves the convex hull
    # Many obstacles: test the segments that share an end through a spatial index (only the
    # obstacles within reach, as one matrix product for disks).
    index = local.spatial_index() if len(local) > 64 else None
    fractions = np.linspace(1.0, 0.0, 17)

    def fan(origin, ends):
        """Whether each segment ``origin -> ends[k]`` enters an obstacle."""
        if index is None:
            return local.segments_blocked(np.broadcast_to(origin, ends.shape), ends)
        reach = float(np.sqrt(((ends - origin) ** 2).sum(axis=1)).max())
        return index.segments_from_collide(origin, ends, reach)

    def late():
        return deadline is not None and time.perf_counter() > deadline

    if edge_cost is None:
        def measure(w):
            return path_length(w)
    else:
        def measure(w):
            return float(np.sum(edge_cost(w[:-1], w[1:])))

    def greedy(w):
        out = [0]
        i = 0
        last = len(w) - 1
        if edge_cost is not None:
            along = np.concatenate([[0.0], np.cumsum(edge_cost(w[:-1], w[1:]))])
        while i < last:
            if late():
                return w
            if edge_cost is None:
                # The farthest visible vertex of a window ahead, the window doubled while its
                # last vertex is visible (a far jump around a blocked stretch can be missed).
                size = GREEDY_WINDOW
                while True:
                    ends = w[i + 1:i + 1 + size]
                    free = np.nonzero(~fan(w[i], ends))[0]
                    if not free.size or free[-1] < len(ends) - 1 or i + size >= last:
                        break
                    size *= 2
                j = i + 1 + (int(free.max()) if free.size else 0)
                out.append(j)
                i = j
                continue
            ends = w[i + 1:]
            hit = fan(w[i], ends)
            free = np.nonzero(~hit)[0]
            if edge_cost is None:
                j = i + 1 + (int(free.max()) if free.size else 0)
            else:  # the farthest free jump that costs no more than the path it skips,
                j = i + 1  # costed farthest first in batches that double, a window ahead
                far = free[::-1]
                far = far[far < GREEDY_WINDOW]
                c0, size = 0, GREEDY_BATCH
                while c0 < len(far):
                    part = far[c0:c0 + size]
                    direct = edge_cost(np.broadcast_to(w[i], (len(part), 2)), ends[part])
                    ok = direct <= (along[i + 1 + part] - along[i]) * (1.0 + 1e-12)
                    if ok.any():
                        j = i + 1 + int(part[int(np.argmax(ok))])
                        break
                    c0, size = c0 + size, 2 * size
            out.append(j)
            i = j
        return w[out]

    def pull(w):
        """Every other interior vertex at once (its neighbours stay put), then the others:
        each moves as far toward the segment joining its neighbours as both its segments
        stay free (the first free of ``fractions``; the vertex itself is free)."""
        w = w.copy()
        for first in (1, 2):
            if late():
                break
            k = np.arange(first, len(w) - 1, 2)
            if not k.size:
                continue
            a, p, b = w[k - 1], w[k], w[k + 1]
            ab = b - a
            den = (ab * ab).sum(axis=1)
            with np.errstate(invalid="ignore", divide="ignore"):
                t = np.where(den > 0, ((p - a) * ab).sum(axis=1) / den, 0.0)
            q = a + np.clip(t, 0.0, 1.0)[:, None] * ab
            cand = p[:, None, :] + fractions[None, :-1, None] * (q - p)[:, None, :]
            flat = cand.reshape(-1, 2)
            ends_a = np.repeat(a, len(fractions) - 1, axis=0)
            ends_b = np.repeat(b, len(fractions) - 1, axis=0)
            hit = local.segments_blocked(np.concatenate([ends_a, flat]),
                                         np.concatenate([flat, ends_b]))
            free = ~(hit[:len(flat)] | hit[len(flat):]).reshape(len(k), -1)
            move = free.any(axis=1)
            w[k[move]] = cand[move, np.argmax(free[move], axis=1)]
        return w

    def pull_in_wind(w):
        """:func:`pull` lowering the cost: every other vertex at once (its neighbours stay
        put), each moved to its cheapest free point toward the chord."""
        w = w.copy()
        for first in (1, 2):
            if late():
                break
            k = np.arange(first, len(w) - 1, 2)
            if not k.size:
                continue
            a, p, b = w[k - 1], w[k], w[k + 1]
            ab = b - a
            den = (ab * ab).sum(axis=1)
            with np.errstate(invalid="ignore", divide="ignore"):
                t = np.where(den > 0, ((p - a) * ab).sum(axis=1) / den, 0.0)
            q = a + np.clip(t, 0.0, 1.0)[:, None] * ab
            cand = p[:, None, :] + fractions[None, :, None] * (q - p)[:, None, :]
            hit = np.empty(cand.shape[:2], dtype=bool)
            for r in range(len(k)):
                hit[r] = fan(a[r], cand[r]) | fan(b[r], cand[r])
            hit[:, -1] = False  # the vertex itself (its own segments are free)
            flat = cand.reshape(-1, 2)
            ends_a = np.repeat(a, len(fractions), axis=0)
            ends_b = np.repeat(b, len(fractions), axis=0)
            n = len(flat)
            legs = edge_cost(np.concatenate([ends_a, flat]), np.concatenate([flat, ends_b]))
            via = np.where(hit, np.inf, (legs[:n] + legs[n:]).reshape(hit.shape))
            w[k] = cand[np.arange(len(k)), np.argmin(via, axis=1)]
        return w

    if edge_cost is not None:
        pull = pull_in_wind  # the cost-lowering pull replaces the length one

    if rtol is None:
        rtol = 1e-9 if edge_cost is None else WIND_SHORTCUT_RTOL
    length = measure(wp)
    for i in range(rounds):
        wp = greedy(wp)
        if i < subdivide_rounds and 2 * len(wp) - 1 <= max_vertices and not late():
            mid = 0.5 * (wp[1:] + wp[:-1])
            sub = np.empty((2 * len(wp) - 1, 2))
            sub[0::2], sub[1::2] = wp, mid
            wp = sub
        wp = greedy(pull(pull(wp)))
        new = measure(wp)
        if late() or (length - new <= rtol * new and i >= subdivide_rounds):
            break
        length = new
    return wp


#: Relative improvement per round below which shortening in wind stops (the tabulated cost per
#: metre is good to about 1e-5 of itself: finer rounds would polish its interpolation error).
WIND_SHORTCUT_RTOL = 1e-5
#: Vertices ahead a greedy jump first looks at (for lengths the window doubles while its last
#: vertex is visible; in wind it is the farthest jump tried, each costing a quadrature along
#: it, and later rounds go farther).
GREEDY_WINDOW = 24
#: Jumps costed at once, farthest first, when shortening in wind.
GREEDY_BATCH = 8
