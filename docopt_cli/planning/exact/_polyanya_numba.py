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

The first call in a fresh environment compiles the kernel: 8-15 s on the 2-core machine of
the benchmarks, depending on its load (numba's type inference and LLVM, once per
installation and whenever this file changes); the compiled code is cached on disk next to
the module (``cache=True``) and a later process loads it in about 0.6 s on its first query.
A node's successors are written into a small table and pushed from one place
(:func:`_emit`), which keeps the compiled code small.
"""

from __future__ import annotations

import math

import numpy as np

from .._jit import AVAILABLE as AVAILABLE  # whether the kernel is compiled
from .._jit import jit as _jit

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


# Columns of a successor's specification (see _spec).
_SG, _SRI, _SRX, _SRY, _SN, _SM, _SWX, _SWY, _SUX, _SUY, _SLO, _SHI, _SDIRECT = range(13)
_SPEC_COLS = 13
#: Successors of one node, at most (a cone: two observable, two for its far vertex, two
#: round each end).
_SPEC_ROWS = 10


@_jit
def _spec(spec, k, g, ri, rx, ry, n, m, pocket, wx, wy, ux, uy, lo, hi, direct, keep):
    """Write the ``k``-th successor of a node: from root ``r`` (cost ``g``) through ``[lo,
    hi]`` of the edge ``w -> u`` into triangle ``n`` (entered by its edge ``m``; ``pocket``:
    crossing enters a pocket); ``direct``: the root is known to lie off the edge's line.
    None into a wall or a pocket without the goal. Returns the new count."""
    if n < 0 or (pocket and not keep[n]):
        return k
    row = spec[k]
    row[_SG], row[_SRI], row[_SRX], row[_SRY], row[_SN], row[_SM] = g, ri, rx, ry, n, m
    row[_SWX], row[_SWY], row[_SUX], row[_SUY] = wx, wy, ux, uy
    row[_SLO], row[_SHI], row[_SDIRECT] = lo, hi, direct
    return k + 1


@_jit
def _emit(row, nodes, heap_f, heap_slot, free, state, fstate):
    """Push the successor specified by ``row`` (see :func:`_spec`) unless its estimate
    reaches the best path found: an observable node; a full node where the root lies on the
    edge; none where it lies on the edge's line outside it (see
    :meth:`~.polyanya._Search._emit` and :meth:`~.polyanya._Search._cone`)."""
    g, ri, rx, ry = row[_SG], row[_SRI], row[_SRX], row[_SRY]
    n, m = row[_SN], row[_SM]
    wx, wy, ux, uy, lo, hi = row[_SWX], row[_SWY], row[_SUX], row[_SUY], row[_SLO], row[_SHI]
    eps = fstate[_EPS]
    tx, ty = fstate[_TX], fstate[_TY]
    ex, ey = ux - wx, uy - wy
    if row[_SDIRECT] > 0:
        if lo >= 1:
            a_x, a_y = ux, uy
        else:
            a_x, a_y = wx + lo * ex, wy + lo * ey
        if hi >= 1:
            b_x, b_y = ux, uy
        else:
            b_x, b_y = wx + hi * ex, wy + hi * ey
        cone = True
    else:
        ile = 1.0 / math.sqrt(ex * ex + ey * ey)
        d = (ex * (ry - wy) - ey * (rx - wx)) * ile
        cone = d <= -eps
        if cone:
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
        else:
            along = ((rx - wx) * ex + (ry - wy) * ey) * ile
            if d < eps and along >= -eps and along * ile <= 1.0 + eps * ile:
                f = g + math.sqrt((tx - rx) ** 2 + (ty - ry) ** 2)
                if f < fstate[_BEST]:
                    _push(nodes, heap_f, heap_slot, free, state, f, g, ri, 0.0, 0.0, 0.0,
                          0.0, 0.0, 0.0, n, m, 1.0)
            return
    h, _ = _through(rx, ry, a_x, a_y, b_x, b_y, tx, ty)
    f = g + h
    if f < fstate[_BEST]:
        _push(nodes, heap_f, heap_slot, free, state, f, g, ri, a_x, a_y, b_x, b_y,
              1.0 if lo <= 0 else 0.0, 1.0 if hi >= 1 else 0.0, n, m, 0.0)


@_jit
def _snap(c, length, eps):
    if c * length <= eps:
        c = 0.0
    if (1.0 - c) * length <= eps:
        c = 1.0
    return c


@_jit
def _expand_cone(g, ri, ax, ay, bx, by, av, bv, t, j, tab, vx, vy, keep, goal_mask, best_root,
                 roots, spec, state, fstate):
    """A node looking from its root through an interval: project it through the triangle
    (observable successors) and turn round its ends where they are corners (see
    :meth:`~.polyanya._Search._expand_cone`). Writes its successors into ``spec``; returns
    their count."""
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
    # The far edges x -> p (left) and p -> y (right): the triangles across, those edges'
    # indices there, whether crossing enters a pocket.
    nl, ml, pl = int(row[8]), int(row[10]), row[14] > 0
    nr, mr, pr = int(row[9]), int(row[11]), row[15] > 0
    k = 0
    # The observable successors, through the far edges' parts inside the cone (the general
    # way where the root lies on the edge's line).
    if left:
        on_line = e0x * (ry - xy) - e0y * (rx - xx) > -eps * len0
        k = _spec(spec, k, g, ri, rx, ry, nl, ml, pl, xx, xy, ppx, ppy, a_left, b_left,
                  0.0 if on_line else 1.0, keep)
    if right:
        on_line = e1x * (ry - ppy) - e1y * (rx - ppx) > -eps * len1
        k = _spec(spec, k, g, ri, rx, ry, nr, mr, pr, ppx, ppy, yx, yy, a_right, b_right,
                  0.0 if on_line else 1.0, keep)
    # p seen along a single ray: passed on as a point, on both sides.
    if (not point and sap <= eps and sbp >= -eps
            and not ((left and b_left == 1.0) or (right and a_right == 0.0))):
        k = _spec(spec, k, g, ri, rx, ry, nl, ml, pl, xx, xy, ppx, ppy, 1.0, 1.0, 0.0, keep)
        k = _spec(spec, k, g, ri, rx, ry, nr, mr, pr, ppx, ppy, yx, yy, 0.0, 0.0, 0.0, keep)
    # Behind an end that is a corner, where the ray to it passes into the triangle: the fan
    # round the corner, and the part of the far edge the ray leaves out.
    if av and sap >= -eps and row[12] > 0:
        cost = g + math.sqrt(qxx * qxx + qxy * qxy)
        q = _turn(int(row[6]), ri, cost, vx, vy, best_root, roots, state, fstate)
        if q >= 0:
            k = _spec(spec, k, cost, q, xx, xy, nl, ml, pl, xx, xy, ppx, ppy, 0.0, 1.0, 0.0,
                      keep)
            if 0.0 < a_right:
                k = _spec(spec, k, cost, q, xx, xy, nr, mr, pr, ppx, ppy, yx, yy, 0.0, a_right,
                          0.0, keep)
    if bv and sbp <= eps and row[13] > 0:
        cost = g + math.sqrt(qyx * qyx + qyy * qyy)
        q = _turn(int(row[7]), ri, cost, vx, vy, best_root, roots, state, fstate)
        if q >= 0:
            k = _spec(spec, k, cost, q, yx, yy, nr, mr, pr, ppx, ppy, yx, yy, 0.0, 1.0, 0.0,
                      keep)
            if b_left < 1.0:
                k = _spec(spec, k, cost, q, yx, yy, nl, ml, pl, xx, xy, ppx, ppy, b_left, 1.0,
                          0.0, keep)
    return k


@_jit
def _expand_full(g, ri, t, j, tab, vx, vy, tv, nb, ne, px, keep, goal_mask, seen_start, roots,
                 spec, state, fstate):
    """A node whose root sees all of the triangle: every other edge, whole (the start's
    triangles once each). Writes its successors into ``spec``; returns their count."""
    if ri == 0:
        if seen_start[t]:
            return 0
        seen_start[t] = True
    rx, ry = roots[ri, _RX], roots[ri, _RY]
    if goal_mask[t]:
        _reach(fstate, state, g + math.sqrt((fstate[_TX] - rx) ** 2 + (fstate[_TY] - ry) ** 2),
               ri, np.nan, np.nan)
    k = 0
    if j < 0:  # the start, inside the triangle (or on its boundary): all three edges
        for i in range(3):
            e = 3 * t + i
            n = nb[e]
            if n >= 0:
                u, w = tv[e], tv[3 * t + (i + 1) % 3]
                k = _spec(spec, k, g, ri, rx, ry, n, ne[e], px[n] == ne[e], vx[w], vy[w],
                          vx[u], vy[u], 0.0, 1.0, 0.0, keep)
        return k
    row = tab[3 * t + j]  # the far edges x -> p and p -> y, as in _expand_cone
    k = _spec(spec, k, g, ri, rx, ry, int(row[8]), int(row[10]), row[14] > 0, row[0], row[1],
              row[4], row[5], 0.0, 1.0, 0.0, keep)
    return _spec(spec, k, g, ri, rx, ry, int(row[9]), int(row[11]), row[15] > 0, row[4],
                 row[5], row[2], row[3], 0.0, 1.0, 0.0, keep)


@_jit
def run(budget, tab, vx, vy, tv, nb, ne, px, keep, goal_mask, seen_start, best_root,
        nodes, heap_f, heap_slot, free, roots, state, fstate):
    """Expand up to ``budget`` nodes in A*'s order, returning early when the node table or
    the roots are full (the caller grows them); ``state[_DONE]`` is set once the search is
    over (no open node can lead to a shorter path than the best found)."""
    slack, eps = fstate[_SLACK], fstate[_EPS]
    spec = np.empty((_SPEC_ROWS, _SPEC_COLS))
    for _ in range(budget):
        if state[_HEAP] == 0 or heap_f[0] >= fstate[_BEST]:
            state[_DONE] = 1
            break
        # Room for the successors of one node and its two new roots.
        if (state[_NEXT] + _SPEC_ROWS > nodes.shape[0]
                or state[_NROOTS] + 2 > roots.shape[0]):
            break
        slot = _pop(heap_f, heap_slot, state)
        row = nodes[slot]
        g, ri = row[_G], int(row[_RI])
        rv = int(roots[ri, _RV])
        if rv < 0 or g <= best_root[rv] * (1.0 + slack) + eps:  # else reached more cheaply
            state[_EXPANDED] += 1
            t, j = int(row[_T]), int(row[_J])
            if row[_FULL] > 0:
                k = _expand_full(g, ri, t, j, tab, vx, vy, tv, nb, ne, px, keep, goal_mask,
                                 seen_start, roots, spec, state, fstate)
            else:
                k = _expand_cone(g, ri, row[_AX], row[_AY], row[_BX], row[_BY], row[_AV] > 0,
                                 row[_BV] > 0, t, j, tab, vx, vy, keep, goal_mask, best_root,
                                 roots, spec, state, fstate)
            for i in range(k):
                _emit(spec[i], nodes, heap_f, heap_slot, free, state, fstate)
        free[state[_NFREE]] = slot  # after: the successors must not overwrite the node
        state[_NFREE] += 1


def _grown(a, size):
    out = np.zeros((size,) + a.shape[1:], dtype=a.dtype)
    out[:len(a)] = a
    return out


def search(tab, vx, vy, tv, nb, ne, px, keep, goal_mask, best_root, start, goal, s_tris, *,
           eps, slack, deadline=None, clock=None, budget=20_000, capacity=1 << 14):
    """Polyanya's search from ``start`` to ``goal``: ``(waypoints, expanded, generated)``,
    ``None`` when the goal cannot be reached, or ``"time"`` past ``deadline`` (read from
    ``clock`` between slices of ``budget`` expansions). ``best_root`` (per vertex, the start's
    corners at 0) is changed in place. ``capacity``: the first size of the node table and
    of the roots (doubled as needed)."""
    cap = max(int(capacity), _SPEC_ROWS + len(s_tris))
    nodes = np.zeros((cap, _NODE_COLS))
    heap_f, heap_slot = np.zeros(cap), np.zeros(cap, dtype=np.int64)
    free = np.zeros(cap, dtype=np.int64)
    roots = np.zeros((cap, 5))
    roots[0] = (start[0], start[1], -1.0, -1.0, 0.0)
    state = np.zeros(8, dtype=np.int64)
    state[_NROOTS], state[_GOAL_ROOT] = 1, -1
    fstate = np.array([math.inf, np.nan, np.nan, goal[0], goal[1], eps, slack])
    direct = math.hypot(goal[0] - start[0], goal[1] - start[1])
    loading = None if deadline is None else clock()
    for t in s_tris:
        _push(nodes, heap_f, heap_slot, free, state, direct, 0.0, 0, 0.0, 0.0, 0.0, 0.0,
              0.0, 0.0, t, -1, 1.0)
    seen_start = np.zeros(len(goal_mask), dtype=np.bool_)
    # No expansion: the first call in a process loads the compiled kernel (in a fresh
    # environment compiles it), which is not the search's time.
    run(0, tab, vx, vy, tv, nb, ne, px, keep, goal_mask, seen_start, best_root, nodes, heap_f,
        heap_slot, free, roots, state, fstate)
    if deadline is not None:
        deadline += clock() - loading
    while not state[_DONE]:
        if deadline is not None and clock() > deadline:
            return "time"
        run(budget, tab, vx, vy, tv, nb, ne, px, keep, goal_mask, seen_start, best_root,
            nodes, heap_f, heap_slot, free, roots, state, fstate)
        if state[_NEXT] + _SPEC_ROWS > len(nodes):
            size = 2 * len(nodes)
            nodes, heap_f = _grown(nodes, size), _grown(heap_f, size)
            heap_slot, free = _grown(heap_slot, size), _grown(free, size)
        if state[_NROOTS] + 2 > len(roots):
            roots = _grown(roots, 2 * len(roots))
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
