"""RRT* and informed RRT* in the plane among obstacles (disks), and path shortcutting.

RRT* (Karaman & Frazzoli 2011): each sample is steered from its nearest tree node by at most
``steer`` metres, joined to the cheapest collision-free neighbour within the shrinking radius
``r_n = min(steer, gamma sqrt(log n / n))``, and the neighbours are rewired through it when
that is cheaper. Informed RRT* (Gammell et al. 2014) samples, once a path of cost ``c`` exists,
only the ellipse of points that could lie on a shorter one. Sampling is uniform over the
planning area, or Gaussian about the start-goal line (the paper's choice; our reading of its
reference: uniform along the line, normal across it).

Edge costs are a function of the edge (``edge_cost(a, b)``), DOC in USD by default through
the cruise solver; the informed ellipse needs a cost per metre that bounds every edge's cost
from below (``edge_cost.per_metre``).

Budgets: a time budget covers the whole call (index, sampling, shortcutting), with every
phase checking the one deadline (shortcutting after each vertex), samples first; a memory
limit bounds the tree (refused up front without a time budget, a full tree stops sampling
with one).
"""

from __future__ import annotations

import math
import time

import numpy as np

from .geometry import Obstacles, path_length
from .result import PlanResult


class LengthCost:
    """Edge cost proportional to length: ``per_metre * |b - a|`` (per_metre 1: metres)."""

    def __init__(self, per_metre: float = 1.0):
        if not per_metre > 0:
            raise ValueError("per_metre must be positive")
        self.per_metre = float(per_metre)

    def __call__(self, a, b):
        """Cost of the edges ``a -> b`` (arrays of points [m])."""
        d = np.asarray(b, dtype=float) - np.asarray(a, dtype=float)
        return self.per_metre * np.sqrt((d * d).sum(axis=-1))


def _sampler(kind, start, goal, area, rng, sigma):
    xmin, ymin, xmax, ymax = area
    if kind == "uniform":
        def draw_uniform():
            return np.array([rng.uniform(xmin, xmax), rng.uniform(ymin, ymax)])
        return draw_uniform
    if kind != "gaussian":
        raise ValueError(f"sampling must be 'gaussian' or 'uniform', not {kind!r}")
    axis = goal - start
    length = math.hypot(*axis)
    u = axis / length
    n = np.array([-u[1], u[0]])
    sd = sigma if sigma is not None else 0.15 * length

    def draw():
        for _ in range(100):
            p = start + rng.uniform(-0.05, 1.05) * axis + rng.normal(0.0, sd) * n
            if xmin <= p[0] <= xmax and ymin <= p[1] <= ymax:
                return p
        return np.array([rng.uniform(xmin, xmax), rng.uniform(ymin, ymax)])
    return draw


def _ellipse_sample(start, goal, c_best, area, rng):
    """A uniform sample of the ellipse ``|x - s| + |x - g| <= c_best`` within the area."""
    c_min = math.hypot(*(goal - start))
    centre = 0.5 * (start + goal)
    u = (goal - start) / c_min
    rot = np.array([[u[0], -u[1]], [u[1], u[0]]])
    a = c_best / 2.0
    b = math.sqrt(max(c_best * c_best - c_min * c_min, 0.0)) / 2.0
    xmin, ymin, xmax, ymax = area
    for _ in range(100):
        r = math.sqrt(rng.uniform())
        th = rng.uniform(0.0, 2.0 * math.pi)
        p = centre + rot @ np.array([a * r * math.cos(th), b * r * math.sin(th)])
        if xmin <= p[0] <= xmax and ymin <= p[1] <= ymax:
            return p
    return None


def shortcut(waypoints, obstacles: Obstacles, *, rounds: int = 30, subdivide_rounds: int = 4,
             max_vertices: int = 400, rtol: float | None = None, deadline: float | None = None,
             edge_cost=None) -> np.ndarray:
    """Shorten a collision-free polyline without making it collide with ``obstacles``.

    Repeats: a greedy line-of-sight pass (from each kept vertex, jump to the farthest visible
    one), then (in the first ``subdivide_rounds`` rounds) a subdivision, and a "pull tight"
    pass (each interior vertex moves as far as it stays free toward the segment joining its
    neighbours), until the length improves by less than ``rtol``. It converges to a locally
    shortest path in the same homotopy class; vertices settle where segments graze obstacles.
    ``deadline`` (a ``time.perf_counter()`` value) is checked after every vertex: the path
    returned when it passes is the last collision-free one.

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
        w = w.copy()
        for k in range(1, len(w) - 1):
            if late():
                break
            a, p, b = w[k - 1], w[k], w[k + 1]
            ab = b - a
            den = float(ab @ ab)
            t = 0.0 if den == 0 else min(1.0, max(0.0, float((p - a) @ ab) / den))
            q = a + t * ab
            cand = p[None, :] + fractions[:, None] * (q - p)[None, :]
            hit = fan(a, cand) | fan(b, cand)
            free = np.nonzero(~hit)[0]
            if free.size:
                w[k] = cand[free[0]]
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
#: Farthest jump tried when shortening in wind [vertices ahead] (each costs a quadrature along
#: it; later rounds go farther).
GREEDY_WINDOW = 24
#: Jumps costed at once, farthest first, when shortening in wind.
GREEDY_BATCH = 8
#: Share of a time budget kept for the final shortcut (with ``do_shortcut``).
SHORTCUT_SHARE = 0.15
#: With a time budget, shortening new best paths during sampling may take at most this share
#: of the time spent so far (the samples come first).
INCUMBENT_SHARE = 0.2
#: Neighbours tested at once when looking for a new node's parent (cheapest first).
PARENT_BATCH = 4
#: Memory of one tree node (coordinates, parent, cost, its list of children) [bytes].
NODE_BYTES = 160


def rrt_star(start, goal, obstacles: Obstacles, area, *, samples: int = 1000,
             rng: np.random.Generator | None = None, sampling: str = "gaussian",
             informed: bool = False, steer: float | None = None, rewire_factor: float = 1.1,
             sigma: float | None = None, goal_bias: float = 0.05,
             time_limit: float | None = None, do_shortcut: bool = False, edge_cost=None,
             batch: int = 25, progress=None, shortcut_candidates: int = 4,
             memory_limit: float | None = None, initial_path=None) -> PlanResult:
    """RRT* (or informed RRT*) from ``start`` to ``goal`` among ``obstacles``.

    Parameters
    ----------
    start, goal : array_like, shape (2,)
        End points [m], outside every obstacle.
    obstacles : Obstacles
        Restricted airspace (blocking disks).
    area : (xmin, ymin, xmax, ymax)
        Planning area for the samples [m].
    samples : int
        Sample budget.
    rng : numpy.random.Generator
        Source of randomness (seeded by the caller, for reproducible plans).
    sampling : {"gaussian", "uniform"}
        Sampling before a path exists (informed) or throughout (plain RRT*).
    informed : bool
        Sample only the improving ellipse once a path exists.
    steer : float, optional
        Longest new edge [m]; by default a tenth of the area's diagonal or the mean free path
        among the obstacles (area over number times mean width) twice, whichever is shorter.
    rewire_factor : float
        Multiplier of the RRT* radius constant ``gamma`` (above 1 for asymptotic optimality).
    sigma : float, optional
        Standard deviation of Gaussian sampling across the line [m]; 0.15 of its length
        by default.
    goal_bias : float
        Probability of sampling the goal itself.
    time_limit : float, optional
        Wall-time budget [s] of the whole call (index, sampling and shortcutting); planning
        stops at the sample or time budget, whichever is first. With ``do_shortcut`` the last
        15 % is kept for shortening the best paths, and shortening new best paths while
        sampling (informed) may take at most a fifth of the time so far.
    do_shortcut : bool
        Shorten the final path (and, when informed, each new best path).
    edge_cost : callable, optional
        ``edge_cost(a, b)`` for arrays of points; lengths by default.
    batch : int
        Samples between entries of ``history`` and ``progress`` calls.
    progress : callable, optional
        ``progress(samples_done, samples)``.
    shortcut_candidates : int
        With shortcutting, how many of the cheapest tree paths to the goal are shortened.
    memory_limit : float, optional
        Bytes the tree may take: without a time budget a sample budget that would need more
        is refused (``success`` False, with the reason); with one the tree stops growing there.
    initial_path : array_like, shape (k, 2), optional
        A collision-free path to start from (the first incumbent: informed sampling starts in
        its ellipse, and the result is never worse than it).

    Returns
    -------
    PlanResult
    """
    t0 = time.perf_counter()
    if samples < 1:
        raise ValueError("samples must be at least 1")
    name = "informed_rrt_star" if informed else "rrt_star"
    max_nodes = samples + 1
    if memory_limit is not None:
        fits = int(memory_limit // NODE_BYTES)
        if samples + 1 > fits:
            if time_limit is None:
                return PlanResult(False, f"{name} with {samples:,} samples would need about "
                                  f"{(samples + 1) * NODE_BYTES / 1e9:.2f} GB for its tree, more "
                                  f"than planner.memory_limit ({memory_limit / 1e9:.2f} GB): "
                                  "lower planner.samples or set a time_limit", name,
                                  np.empty((0, 2)), planning_time=time.perf_counter() - t0)
            max_nodes = max(fits, 2)
    rng = rng if rng is not None else np.random.default_rng()
    cost_fn = edge_cost if edge_cost is not None else LengthCost()
    per_metre = getattr(cost_fn, "per_metre", None)
    # Paths are compared by length where the cost is proportional to it, else by cost (in
    # wind, where shortening must not undo a detour that pays).
    aware = None if isinstance(cost_fn, LengthCost) else cost_fn

    def measure(w):
        if aware is None:
            return path_length(w) * (per_metre or 1.0)
        return float(np.sum(aware(w[:-1], w[1:])))
    s = np.asarray(start, dtype=float)
    g = np.asarray(goal, dtype=float)
    xmin, ymin, xmax, ymax = area
    diag = math.hypot(xmax - xmin, ymax - ymin)
    if steer is None:
        # A tenth of the diagonal, or twice the mean free path among the obstacles if shorter:
        # edges much longer than the free path are mostly blocked.
        area_m2 = (xmax - xmin) * (ymax - ymin)
        width = float(obstacles.widths().mean()) if len(obstacles) else 0.0
        free_path = area_m2 / (len(obstacles) * width) if width > 0 else math.inf
        steer = min(diag / 10.0, 2.0 * free_path)
    steer = float(steer)
    gamma = rewire_factor * 2.0 * math.sqrt(1.5) * math.sqrt((xmax - xmin) * (ymax - ymin)
                                                            / math.pi)
    index = obstacles.spatial_index()
    draw = _sampler(sampling, s, g, area, rng, sigma)

    cap = min(samples, 4096) + 2  # grown by doubling
    nodes = np.empty((cap, 2))
    parent = np.full(cap, -1, dtype=np.int64)
    cost = np.full(cap, np.inf)
    children: list[list[int]] = [[]]
    nodes[0], cost[0], n = s, 0.0, 1
    goal_links: dict[int, float] = {}  # node -> cost of its edge to the goal
    history = []
    incumbent = None  # best shortcut path (informed + shortcut), or the initial path
    incumbent_len = math.inf
    if initial_path is not None:
        incumbent = np.asarray(initial_path, dtype=float)
        incumbent_len = measure(incumbent)
        if not math.isfinite(incumbent_len):  # it cannot be flown (against the wind)
            incumbent, incumbent_len = None, math.inf
    no_headway = 0  # edges that cannot be flown (no airspeed makes headway against the wind)
    best_seen = math.inf

    def best_goal():
        if not goal_links:
            return None, math.inf
        ids = np.fromiter(goal_links.keys(), dtype=np.int64)
        tot = cost[ids] + np.fromiter(goal_links.values(), dtype=float)
        k = int(np.argmin(tot))
        return int(ids[k]), float(tot[k])

    def path_to(node):
        out = [g]
        while node >= 0:
            out.append(nodes[node])
            node = int(parent[node])
        return np.array(out[::-1])

    # With shortcutting, the last part of a time budget is kept for the final shortening.
    deadline = sampling_end = math.inf
    if time_limit is not None:
        deadline = t0 + time_limit
        sampling_end = deadline - (SHORTCUT_SHARE * time_limit if do_shortcut else 0.0)
    incumbent_time = 0.0  # spent shortening new best paths while sampling
    full = False
    drawn = 0
    for drawn in range(1, samples + 1):
        if time.perf_counter() > sampling_end:
            # The time kept for shortening is of no use without a path: sample on then.
            if goal_links or time.perf_counter() > deadline:
                drawn -= 1
                break
        if n >= max_nodes:
            full = True
            drawn -= 1
            break
        c_best = min(best_seen, incumbent_len)
        if informed and c_best < math.inf and per_metre is not None:
            x_rand = _ellipse_sample(s, g, c_best / per_metre, area, rng)
            if x_rand is None:
                continue
        elif rng.uniform() < goal_bias:
            x_rand = g
        else:
            x_rand = draw()
        d2 = ((nodes[:n] - x_rand) ** 2).sum(axis=1)
        near_i = int(np.argmin(d2))
        d = math.sqrt(d2[near_i])
        x_new = x_rand if d <= steer else nodes[near_i] + (x_rand - nodes[near_i]) * (steer / d)
        if not index.point_free(x_new):
            continue
        radius = min(steer, gamma * math.sqrt(math.log(n + 1) / (n + 1)))
        d2n = ((nodes[:n] - x_new) ** 2).sum(axis=1)
        nbr = np.nonzero(d2n <= radius * radius)[0]
        if near_i not in nbr:
            nbr = np.append(nbr, near_i)
        # The parent: the cheapest collision-free neighbour. Testing the neighbours in order
        # of cost, a few at a time, finds it with fewer collision tests (the same parent, ties
        # to the earlier neighbour as argmin breaks them).
        to_new = cost_fn(nodes[nbr], x_new)
        total = cost[nbr] + to_new
        order = np.argsort(total, kind="stable")
        if not np.isfinite(total).all():  # no edge against a wind it cannot beat
            no_headway += int(np.isinf(to_new).sum())
            order = order[np.isfinite(total[order])]
        status = np.zeros(len(nbr), dtype=np.int8)  # 0 untested, 1 free, 2 blocked
        pick = -1
        for b0 in range(0, len(order), PARENT_BATCH):
            part = order[b0:b0 + PARENT_BATCH]
            hit = index.segments_from_collide(x_new, nodes[nbr[part]],
                                              math.sqrt(d2n[nbr[part]].max()))
            status[part] = np.where(hit, 2, 1)
            if not hit.all():
                pick = int(part[int(np.argmin(hit))])
                break
        if pick < 0:
            continue
        if n == cap:
            cap *= 2
            nodes = np.concatenate([nodes, np.empty_like(nodes)])
            parent = np.concatenate([parent, np.full(len(parent), -1, dtype=np.int64)])
            cost = np.concatenate([cost, np.full(len(cost), np.inf)])
        children.append([])
        new = n
        nodes[new], parent[new], cost[new] = x_new, nbr[pick], total[pick]
        children[int(nbr[pick])].append(new)
        n += 1
        # Rewire the neighbours through the new node (only those it would improve need a
        # collision test).
        from_new = cost_fn(np.broadcast_to(x_new, nodes[nbr].shape), nodes[nbr])
        better = (cost[new] + from_new < cost[nbr] - 1e-12) & (status != 2)
        untested = np.nonzero(better & (status == 0))[0]
        if untested.size:
            hit = index.segments_from_collide(x_new, nodes[nbr[untested]],
                                              math.sqrt(d2n[nbr[untested]].max()))
            status[untested] = np.where(hit, 2, 1)
            better &= status != 2
        for j, c_new in zip(nbr[better], (cost[new] + from_new)[better]):
            j = int(j)
            if j == parent[new]:
                continue
            delta = c_new - cost[j]
            children[int(parent[j])].remove(j)
            parent[j] = new
            children[new].append(j)
            stack = [j]
            while stack:
                q = stack.pop()
                cost[q] += delta
                stack.extend(children[q])
        # Link to the goal.
        dg = math.hypot(*(g - x_new))
        if dg <= steer and not index.segments_from_collide(x_new, g[None, :], dg)[0]:
            link = float(cost_fn(x_new, g))
            if math.isfinite(link):
                goal_links[new] = link
            else:
                no_headway += 1
        if goal_links:
            node, c = best_goal()
            if c < best_seen - 1e-9 * c:
                best_seen = c
                now = time.perf_counter()
                # With a time budget, shortening while sampling is capped (samples first).
                may = time_limit is None or incumbent_time <= INCUMBENT_SHARE * (now - t0)
                if informed and do_shortcut and per_metre is not None and may:
                    sc = shortcut(path_to(node), obstacles, rounds=2, subdivide_rounds=0,
                                  deadline=None if time_limit is None else sampling_end,
                                  edge_cost=aware)
                    sc_len = measure(sc)
                    if sc_len < incumbent_len:
                        incumbent, incumbent_len = sc, sc_len
                    incumbent_time += time.perf_counter() - now
        if drawn % batch == 0:
            history.append((drawn, min(best_seen, incumbent_len), time.perf_counter() - t0))
            if progress is not None:
                progress(drawn, samples)

    history.append((drawn, min(best_seen, incumbent_len), time.perf_counter() - t0))
    tree = np.stack([nodes[1:n], nodes[parent[1:n]]], axis=1) if n > 1 else np.empty((0, 2, 2))
    tree_arrays = dict(tree=tree, tree_nodes=nodes[:n].copy(), tree_parent=parent[:n].copy(),
                       tree_cost=cost[:n].copy())
    node, c = best_goal()
    if node is None and incumbent is None:
        closest = float(np.sqrt(((nodes[:n] - g) ** 2).sum(axis=1)).min())
        why = f"; the tree stopped at {max_nodes:,} nodes (planner.memory_limit)" if full \
            else ""
        if no_headway:
            why += (f"; {no_headway:,} edges could not be flown: no airspeed the aircraft may "
                    "fly makes headway against the wind there")
        return PlanResult(False, f"no path found within the budget ({drawn} samples, "
                          f"{time.perf_counter() - t0:.2f} s): the tree came within "
                          f"{closest / 1000:.2f} km of the goal ({math.hypot(*(g - s)) / 1000:.2f}"
                          f" km from the start){why}", name, np.empty((0, 2)),
                          samples=drawn, tree_size=n, planning_time=time.perf_counter() - t0,
                          history=np.array(history), **tree_arrays)
    if do_shortcut:
        # Shorten the few best tree paths to the goal (they may lie in different homotopy
        # classes) and the incumbent, and keep the shortest; with a time budget each gets an
        # equal share of what is left.
        candidates = [incumbent] if incumbent is not None else []
        if goal_links:
            ids = np.fromiter(goal_links.keys(), dtype=np.int64)
            tot = cost[ids] + np.fromiter(goal_links.values(), dtype=float)
            for k in ids[np.argsort(tot)[:shortcut_candidates]]:
                candidates.append(path_to(int(k)))
        short = []
        for k, w in enumerate(candidates):
            until = None
            if time_limit is not None:
                now = time.perf_counter()
                until = now + max(deadline - now, 0.0) / (len(candidates) - k)
            short.append(shortcut(w, obstacles, deadline=until, edge_cost=aware))
        wp = min(short, key=measure)
    elif node is None:
        assert incumbent is not None
        wp = incumbent
    else:
        wp = path_to(node)
        if incumbent is not None and measure(incumbent) < measure(wp):
            wp = incumbent
    total = float(np.sum(cost_fn(wp[:-1], wp[1:])))
    if progress is not None:
        progress(samples, samples)
    return PlanResult(True, f"path found ({drawn} samples, {n} tree nodes)", name, wp,
                      path_length(wp), total, samples=drawn, tree_size=n,
                      planning_time=time.perf_counter() - t0,
                      history=np.array(history), **tree_arrays)

