"""Polyanya's search as a plain scalar A* with a binary heap, compiled with numba when it is
installed (the ``fast`` extra): the same nodes, successors and tests, tolerance for tolerance,
as the numpy kernel (:class:`~.polyanya._Search`), one node at a time in A*'s order.

A node is a root (an index into the roots: the start, or a corner turned round) and an
interval ``[a, b]`` on the edge ``j`` of triangle ``t`` it looks through (``a`` on the left as
seen from the root), or a *full* node (the root on that edge: it sees all of ``t``). The open
list is a binary heap on ``f = g + h``, its entries slots of a node table (freed slots are
reused). The search pops the lowest node; it ends once that node's estimate is no lower than the
best path to the goal found, which is then the shortest (the heuristic never overestimates).

Without numba the module still imports (:data:`AVAILABLE` is False) and
:mod:`.polyanya` uses its numpy kernel. The arithmetic follows numpy's rules (``error_model=
"numpy"``: a division by zero gives inf or nan, as in the numpy kernel, never an exception).
The search runs in slices of a fixed number of expansions (:func:`run`), so that the caller can
keep to a time limit; the state lives in arrays handed back and forth.

The first call in a fresh environment compiles the kernel (about 3-4 s here); the compiled code
is cached on disk (``cache=True``) and later processes load it in a few tenths of a second.
"""

from __future__ import annotations

import math

import numpy as np

try:  # the optional "fast" extra
    import numba
except ImportError:  # pragma: no cover - exercised when numba is absent
    numba = None  # type: ignore[assignment]

#: Whether the kernel is compiled (numba is installed).
AVAILABLE = numba is not None


def _jit(function):
    if numba is None:  # pragma: no cover
        return function
    return numba.njit(cache=True, error_model="numpy", nogil=True)(function)


# Columns of the node table.
_G, _RI, _AX, _AY, _BX, _BY, _AV, _BV, _T, _J, _FULL = range(11)
_NODE_COLS = 11
# Columns of the roots: coordinates, vertex (-1: the start), parent root, cost from the start.
_RX, _RY, _RV, _RP, _RG = range(5)
# Entries of the integer state: heap size, free slots, next new slot, roots, nodes generated,
# nodes expanded, the root the best path to the goal comes from, done (1), vertex count.
_HEAP, _NFREE, _NEXT, _NROOTS, _GENERATED, _EXPANDED, _GOAL_ROOT, _DONE = range(8)
# Entries of the float state: best cost to the goal, where that path bends (nan: nowhere),
# the goal, the geometric tolerance, the root slack.
_BEST, _BENDX, _BENDY, _TX, _TY, _EPS, _SLACK = range(7)


@_jit
def _through(rx, ry, ax, ay, bx, by, tx, ty):
    """The heuristic (see :func:`~.polyanya._through`) for one node: the length from ``r``
    through ``[a, b]`` to ``t`` and where it bends (0: nowhere, 1: at ``a``, 2: at ``b``)."""
    ex, ey = bx - ax, by - ay
    rxa, rya = rx - ax, ry - ay
    txa, tya = tx - ax, ty - ay
    e2 = ex * ex + ey * ey
    cr = ex * rya - ey * rxa
    ct = ex * tya - ey * txa
    gx, gy = tx, ty
    if cr * ct > 0:
        k = 2.0 * ct / e2
        gx += k * ey
        gy -= k * ex
        ct = -ct
    u = cr / (cr - ct)
    dgx, dgy = gx - rx, gy - ry
    w = ((rxa + u * dgx) * ex + (rya + u * dgy) * ey) / e2
    if not (w >= 0):  # also a point interval (w is nan)
        return math.sqrt(rxa * rxa + rya * rya) + math.sqrt(txa * txa + tya * tya), 1
    if w > 1:
        rbx, rby, tbx, tby = rx - bx, ry - by, tx - bx, ty - by
        return math.sqrt(rbx * rbx + rby * rby) + math.sqrt(tbx * tbx + tby * tby), 2
    return math.sqrt(dgx * dgx + dgy * dgy), 0


@_jit
def _push(nodes, heap_f, heap_slot, free, state, f, g, ri, ax, ay, bx, by, av, bv, t, j, full):
    """Put a node on the open list (the caller has made room)."""
    if state[_NFREE] > 0:
        state[_NFREE] -= 1
        slot = free[state[_NFREE]]
    else:
        slot = state[_NEXT]
        state[_NEXT] += 1
    row = nodes[slot]
    row[_G], row[_RI] = g, ri
    row[_AX], row[_AY], row[_BX], row[_BY] = ax, ay, bx, by
    row[_AV], row[_BV], row[_T], row[_J], row[_FULL] = av, bv, t, j, full
    i = state[_HEAP]
    while i > 0:
        parent = (i - 1) >> 1
        if heap_f[parent] <= f:
            break
        heap_f[i], heap_slot[i] = heap_f[parent], heap_slot[parent]
        i = parent
    heap_f[i], heap_slot[i] = f, slot
    state[_HEAP] += 1
    state[_GENERATED] += 1


@_jit
def _pop(heap_f, heap_slot, state):
    """Take the lowest node off the open list: its slot."""
    top = heap_slot[0]
    n = state[_HEAP] - 1
    state[_HEAP] = n
    if n > 0:
        f, s = heap_f[n], heap_slot[n]
        i = 0
        while True:
            c = 2 * i + 1
            if c >= n:
                break
            if c + 1 < n and heap_f[c + 1] < heap_f[c]:
                c += 1
            if heap_f[c] >= f:
                break
            heap_f[i], heap_slot[i] = heap_f[c], heap_slot[c]
            i = c
        heap_f[i], heap_slot[i] = f, s
    return top


@_jit
def _reach(fstate, state, cost, ri, vx, vy):
    """A path to the goal of this cost, from root ``ri`` (bending at ``v`` unless nan)."""
    if cost < fstate[_BEST]:
        fstate[_BEST] = cost
        state[_GOAL_ROOT] = ri
        fstate[_BENDX], fstate[_BENDY] = vx, vy


@_jit
def _turn(v, parent, cost, vx, vy, best_root, roots, state, fstate):
    """A new root at corner ``v`` reached at ``cost``: its index, or -1 where the corner was
    reached more cheaply before (the caller has made room)."""
    if cost < best_root[v]:
        best_root[v] = cost
    if not (cost <= best_root[v] * (1.0 + fstate[_SLACK]) + fstate[_EPS]):
        return -1
    k = state[_NROOTS]
    state[_NROOTS] = k + 1
    roots[k, _RX], roots[k, _RY] = vx[v], vy[v]
    roots[k, _RV], roots[k, _RP], roots[k, _RG] = v, parent, cost
    return k


@_jit
def _emit(g, ri, rx, ry, t, k, lo, hi, vx, vy, tv, nb, ne, px, keep,
          nodes, heap_f, heap_slot, free, state, fstate):
    """The node looking from root ``r`` through ``[lo, hi]`` of edge ``k`` of triangle ``t``
    (parameters from the edge's left end as seen from ``t``) into the triangle beyond: a full
    node where the root lies on that edge, none where it lies on the edge's line outside it,
    in a wall, or in a pocket without the goal (see :meth:`~.polyanya._Search._emit`)."""
    e = 3 * t + k
    n = nb[e]
    if n < 0:
        return
    m = ne[e]
    if px[n] == m and not keep[n]:
        return
    eps = fstate[_EPS]
    u = tv[e]
    w = tv[3 * t + (k + 1) % 3]
    wx, wy, ux, uy = vx[w], vy[w], vx[u], vy[u]
    ex, ey = ux - wx, uy - wy
    ile = 1.0 / math.sqrt(ex * ex + ey * ey)
    d = (ex * (ry - wy) - ey * (rx - wx)) * ile
    tx, ty = fstate[_TX], fstate[_TY]
    if d <= -eps:
        if lo <= 0:
            a_x, a_y = wx, wy
        elif lo >= 1:
            a_x, a_y = ux, uy
        else:
            a_x, a_y = wx + lo * ex, wy + lo * ey
        if hi >= 1:
            b_x, b_y = ux, uy
        elif hi <= 0:
            b_x, b_y = wx, wy
        else:
            b_x, b_y = wx + hi * ex, wy + hi * ey
        h, _ = _through(rx, ry, a_x, a_y, b_x, b_y, tx, ty)
        f = g + h
        if f < fstate[_BEST]:
            _push(nodes, heap_f, heap_slot, free, state, f, g, ri, a_x, a_y, b_x, b_y,
                  1.0 if lo <= 0 else 0.0, 1.0 if hi >= 1 else 0.0, n, m, 0.0)
        return
    along = ((rx - wx) * ex + (ry - wy) * ey) * ile
    if d < eps and along >= -eps and along * ile <= 1.0 + eps * ile:
        f = g + math.sqrt((tx - rx) ** 2 + (ty - ry) ** 2)
        if f < fstate[_BEST]:
            _push(nodes, heap_f, heap_slot, free, state, f, g, ri, 0.0, 0.0, 0.0, 0.0,
                  0.0, 0.0, n, m, 1.0)


@_jit
def _snap(c, length, eps):
    if c * length <= eps:
        c = 0.0
    if (1.0 - c) * length <= eps:
        c = 1.0
    return c


@_jit
def _expand_cone(g, ri, ax, ay, bx, by, av, bv, t, j, tab, vx, vy, tv, nb, ne, px, keep,
                 goal_mask, best_root, roots, nodes, heap_f, heap_slot, free, state, fstate):
    """A node looking from its root through an interval: project it through the triangle
    (observable successors) and turn round its ends where they are corners (see
    :meth:`~.polyanya._Search._expand_cone`)."""
    eps = fstate[_EPS]
    tx, ty = fstate[_TX], fstate[_TY]
    row = tab[3 * t + j]
    xx, xy, yx, yy, ppx, ppy = row[0], row[1], row[2], row[3], row[4], row[5]
    rx, ry = roots[ri, _RX], roots[ri, _RY]
    if goal_mask[t]:
        h, bend = _through(rx, ry, ax, ay, bx, by, tx, ty)
        if bend == 0:
            _reach(fstate, state, g + h, ri, np.nan, np.nan)
        elif bend == 1:
            _reach(fstate, state, g + h, ri, ax, ay)
        else:
            _reach(fstate, state, g + h, ri, bx, by)
    # Signed distances (> 0: to the left) of x, p, y from the rays r -> a, r -> b.
    dax, day, dbx, dby = ax - rx, ay - ry, bx - rx, by - ry
    ia = 1.0 / math.sqrt(dax * dax + day * day)
    ib = 1.0 / math.sqrt(dbx * dbx + dby * dby)
    qxx, qxy, qpx, qpy, qyx, qyy = xx - rx, xy - ry, ppx - rx, ppy - ry, yx - rx, yy - ry
    sax = (dax * qxy - day * qxx) * ia
    sap = (dax * qpy - day * qpx) * ia
    say = (dax * qyy - day * qyx) * ia
    sbx = (dbx * qxy - dby * qxx) * ib
    sbp = (dbx * qpy - dby * qpx) * ib
    sby = (dbx * qyy - dby * qyx) * ib
    if av:
        sax = 0.0
    if bv:
        sby = 0.0
    # Where each ray crosses the far edges x -> p and p -> y (parameters from x, from p).
    e0x, e0y, e1x, e1y = ppx - xx, ppy - xy, yx - ppx, yy - ppy
    len0 = math.sqrt(e0x * e0x + e0y * e0y)
    len1 = math.sqrt(e1x * e1x + e1y * e1y)
    a_left = _snap(sax / (sax - sap), len0, eps)
    b_left = _snap(sbx / (sbx - sbp), len0, eps)
    a_right = _snap(sap / (sap - say), len1, eps)
    b_right = _snap(sbp / (sbp - sby), len1, eps)
    if not (sap < -eps):
        a_left = 1.0
    if not (sbp < -eps):
        b_left = 1.0
    if not (sap > eps):
        a_right = 0.0
    if not (sbp > eps):
        b_right = 0.0
    point = ax == bx and ay == by
    left = sap <= eps and (a_left < b_left or (point and a_left == b_left))
    right = sbp >= -eps and (a_right < b_right or (point and a_right == b_right))
    jn = (j + 1) % 3
    jp = (j + 2) % 3
    # The observable successors, through the far edges' parts inside the cone.
    for side in range(2):
        if side == 0:
            if not left:
                continue
            n, m, pocket = int(row[8]), int(row[10]), row[14] > 0
            wx, wy, ux, uy, lo, hi, length, edge = xx, xy, ppx, ppy, a_left, b_left, len0, jp
        else:
            if not right:
                continue
            n, m, pocket = int(row[9]), int(row[11]), row[15] > 0
            wx, wy, ux, uy, lo, hi, length, edge = ppx, ppy, yx, yy, a_right, b_right, len1, jn
        if n < 0 or (pocket and not keep[n]):
            continue
        ex, ey = ux - wx, uy - wy
        if ex * (ry - wy) - ey * (rx - wx) > -eps * length:  # the root on the edge's line
            _emit(g, ri, rx, ry, t, edge, lo, hi, vx, vy, tv, nb, ne, px, keep,
                  nodes, heap_f, heap_slot, free, state, fstate)
            continue
        if lo >= 1:
            nax, nay = ux, uy
        else:
            nax, nay = wx + lo * ex, wy + lo * ey
        if hi >= 1:
            nbx, nby = ux, uy
        else:
            nbx, nby = wx + hi * ex, wy + hi * ey
        h, _ = _through(rx, ry, nax, nay, nbx, nby, tx, ty)
        f = g + h
        if f < fstate[_BEST]:
            _push(nodes, heap_f, heap_slot, free, state, f, g, ri, nax, nay, nbx, nby,
                  1.0 if lo <= 0 else 0.0, 1.0 if hi >= 1 else 0.0, n, m, 0.0)
    # p seen along a single ray: passed on as a point, on both sides.
    if (not point and sap <= eps and sbp >= -eps
            and not ((left and b_left == 1.0) or (right and a_right == 0.0))):
        _emit(g, ri, rx, ry, t, jp, 1.0, 1.0, vx, vy, tv, nb, ne, px, keep,
              nodes, heap_f, heap_slot, free, state, fstate)
        _emit(g, ri, rx, ry, t, jn, 0.0, 0.0, vx, vy, tv, nb, ne, px, keep,
              nodes, heap_f, heap_slot, free, state, fstate)
    # Behind an end that is a corner, where the ray to it passes into the triangle: the fan
    # round the corner, and the part of the far edge the ray leaves out.
    if av and sap >= -eps and row[12] > 0:
        cost = g + math.sqrt(qxx * qxx + qxy * qxy)
        k = _turn(int(row[6]), ri, cost, vx, vy, best_root, roots, state, fstate)
        if k >= 0:
            _emit(cost, k, xx, xy, t, jp, 0.0, 1.0, vx, vy, tv, nb, ne, px, keep,
                  nodes, heap_f, heap_slot, free, state, fstate)
            if 0.0 < a_right:
                _emit(cost, k, xx, xy, t, jn, 0.0, a_right, vx, vy, tv, nb, ne, px, keep,
                      nodes, heap_f, heap_slot, free, state, fstate)
    if bv and sbp <= eps and row[13] > 0:
        cost = g + math.sqrt(qyx * qyx + qyy * qyy)
        k = _turn(int(row[7]), ri, cost, vx, vy, best_root, roots, state, fstate)
        if k >= 0:
            _emit(cost, k, yx, yy, t, jn, 0.0, 1.0, vx, vy, tv, nb, ne, px, keep,
                  nodes, heap_f, heap_slot, free, state, fstate)
            if b_left < 1.0:
                _emit(cost, k, yx, yy, t, jp, b_left, 1.0, vx, vy, tv, nb, ne, px, keep,
                      nodes, heap_f, heap_slot, free, state, fstate)


@_jit
def _expand_full(g, ri, t, j, vx, vy, tv, nb, ne, px, keep, goal_mask, seen_start, roots,
                 nodes, heap_f, heap_slot, free, state, fstate):
    """A node whose root sees all of the triangle: every other edge, whole (the start's
    triangles once each)."""
    if ri == 0:
        if seen_start[t]:
            return
        seen_start[t] = True
    rx, ry = roots[ri, _RX], roots[ri, _RY]
    if goal_mask[t]:
        _reach(fstate, state, g + math.sqrt((fstate[_TX] - rx) ** 2 + (fstate[_TY] - ry) ** 2),
               ri, np.nan, np.nan)
    for k in range(3):
        if k != j:
            _emit(g, ri, rx, ry, t, k, 0.0, 1.0, vx, vy, tv, nb, ne, px, keep,
                  nodes, heap_f, heap_slot, free, state, fstate)


@_jit
def _grow(a, size):
    out = np.empty((size,) + a.shape[1:], dtype=a.dtype)
    out[:a.shape[0]] = a
    return out


@_jit
def run(budget, tab, vx, vy, tv, nb, ne, px, keep, goal_mask, seen_start, best_root,
        nodes, heap_f, heap_slot, free, roots, state, fstate):
    """Expand up to ``budget`` nodes in A*'s order; ``state[_DONE]`` is set once the search
    is over (no open node can lead to a shorter path than the best found). Returns the node
    table, heap, free list and roots, grown as needed."""
    slack, eps = fstate[_SLACK], fstate[_EPS]
    for _ in range(budget):
        if state[_HEAP] == 0 or heap_f[0] >= fstate[_BEST]:
            state[_DONE] = 1
            break
        # Room for the successors of one node (at most 9) and its two new roots.
        if state[_NEXT] + 16 > nodes.shape[0]:
            size = 2 * nodes.shape[0]
            nodes, heap_f = _grow(nodes, size), _grow(heap_f, size)
            heap_slot, free = _grow(heap_slot, size), _grow(free, size)
        if state[_NROOTS] + 2 > roots.shape[0]:
            roots = _grow(roots, 2 * roots.shape[0])
        slot = _pop(heap_f, heap_slot, state)
        row = nodes[slot]
        g, ri = row[_G], int(row[_RI])
        rv = int(roots[ri, _RV])
        if rv < 0 or g <= best_root[rv] * (1.0 + slack) + eps:  # else reached more cheaply
            state[_EXPANDED] += 1
            t, j = int(row[_T]), int(row[_J])
            if row[_FULL] > 0:
                _expand_full(g, ri, t, j, vx, vy, tv, nb, ne, px, keep, goal_mask, seen_start,
                             roots, nodes, heap_f, heap_slot, free, state, fstate)
            else:
                _expand_cone(g, ri, row[_AX], row[_AY], row[_BX], row[_BY], row[_AV] > 0,
                             row[_BV] > 0, t, j, tab, vx, vy, tv, nb, ne, px, keep,
                             goal_mask, best_root, roots, nodes, heap_f, heap_slot, free,
                             state, fstate)
        free[state[_NFREE]] = slot  # after: the successors must not overwrite the node
        state[_NFREE] += 1
    return nodes, heap_f, heap_slot, free, roots


def search(tab, vx, vy, tv, nb, ne, px, keep, goal_mask, best_root, start, goal, s_tris, *,
           eps, slack, deadline=None, clock=None, budget=20_000, capacity=1 << 14):
    """Polyanya's search from ``start`` to ``goal``: ``(waypoints, expanded, generated)``,
    ``None`` when the goal cannot be reached, or ``"time"`` past ``deadline`` (read from
    ``clock`` between slices of ``budget`` expansions). ``best_root`` (per vertex, the start's
    corners at 0) is changed in place. ``capacity``: the first size of the node table and
    of the roots (doubled as needed)."""
    cap = max(int(capacity), 16 + len(s_tris))
    nodes = np.zeros((cap, _NODE_COLS))
    heap_f, heap_slot = np.zeros(cap), np.zeros(cap, dtype=np.int64)
    free = np.zeros(cap, dtype=np.int64)
    roots = np.zeros((cap, 5))
    roots[0] = (start[0], start[1], -1.0, -1.0, 0.0)
    state = np.zeros(8, dtype=np.int64)
    state[_NROOTS], state[_GOAL_ROOT] = 1, -1
    fstate = np.array([math.inf, np.nan, np.nan, goal[0], goal[1], eps, slack])
    direct = math.hypot(goal[0] - start[0], goal[1] - start[1])
    for t in s_tris:
        _push(nodes, heap_f, heap_slot, free, state, direct, 0.0, 0, 0.0, 0.0, 0.0, 0.0,
              0.0, 0.0, t, -1, 1.0)
    seen_start = np.zeros(len(goal_mask), dtype=np.bool_)
    while not state[_DONE]:
        if deadline is not None and clock() > deadline:
            return "time"
        nodes, heap_f, heap_slot, free, roots = run(
            budget, tab, vx, vy, tv, nb, ne, px, keep, goal_mask, seen_start, best_root,
            nodes, heap_f, heap_slot, free, roots, state, fstate)
    if state[_GOAL_ROOT] < 0:
        return None
    pts = [(float(goal[0]), float(goal[1]))]
    if not math.isnan(fstate[_BENDX]):
        pts.append((float(fstate[_BENDX]), float(fstate[_BENDY])))
    ri = int(state[_GOAL_ROOT])
    while ri >= 0:
        pts.append((float(roots[ri, _RX]), float(roots[ri, _RY])))
        ri = int(roots[ri, _RP])
    wp = np.array(pts[::-1], dtype=float)
    wp[0], wp[-1] = start, goal
    return wp, int(state[_EXPANDED]), int(state[_GENERATED])
