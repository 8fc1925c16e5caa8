"""The kernels of the exact shortest path among disks as an A* over the tangent graph of *all*
the city's disks, its edges generated lazily, compiled with numba: the work follows the route,
not the city. The search's driver (bounds, time limit, walled-in test, results) is
:mod:`.tangent`; this module holds the compiled code and the arrays it shares (:class:`Index`,
:class:`State`), and imports only the package's jit options and constants.

**Graph** (that of the relaxation, :mod:`.disks`, tolerance for tolerance). A shortest path
among disks is made of tangent segments joined by arcs: the start's two tangents to each
circle, the two outer bitangents of each pair of circles and the two inner ones where the disks
are apart by more than :data:`~..constants.GAP_TOLERANCE`, each circle's two tangents to the
goal, the straight line, and an end point lying on a circle (within the graze tolerance) as a
node of that circle. A segment is blocked by a disk whose centre comes closer than
``collision_limit(r) = r (1 - 1e-9) - 1e-9`` (grazing is free), tested with the formula of
``obstacles.disks.pair_distance_sq``; an arc by an interval of its circle covered by another
disk (``exact.disks._covered`` and ``_arc_blocked``, mirrored to the comparison: disks apart by
less than the gap tolerance touch and close the circle there).

**Search.** A node is a point where the path *arrives* on a circle along a tangent, travelling
round it in a sense (counter-clockwise or clockwise): ``(circle, sense, angle, g)``. Expanding
it runs the arc on in that sense to each *departure* of the circle in that sense (a free
tangent segment leaving it so), the arc checked against the circle's covered intervals, and
pushes the segment's far end at ``g + r * arc + |segment|`` (the goal at once). The open list
is ordered by ``f = g + |p - goal|``, a consistent estimate (an arc and a segment are never
shorter than their chord), so a node is popped at its least ``g`` and the goal's first pop is
the optimum. Going on in the arrival's sense loses nothing: a path that turns back at a tangent
point has a cusp there, which a shorter path cuts (the graph holds a shortest path without one).

*Dominance* (exact). Two arrivals on one circle in one sense differ only in the departures they
reach and at what cost. An arrival ``u`` popped after an expanded ``e`` is dropped when ``e``
reaches it along a free arc at no more cost (``g_e + r * arc(e -> u) <= g_u``: every departure
of ``u`` is reached from ``e`` through ``u`` at no more cost), and an expansion stops walking
at the first expanded arrival ``e`` that is no dearer there (departures beyond ``e`` were
pushed from ``e``, or, by induction on the order of expansion, from an arrival expanded before
it, at no more cost). Successors dominated so are not pushed.

**Departures, generated once per circle and exactly.** The first expansion of a circle lists
its free departures. The disks are held in a uniform grid (cell at least the largest diameter,
about one disk a cell; the disks sorted by cell so that neighbours are neighbours in memory):
each in the cell of its centre, for the scans, and in every cell its box widened by a quarter
cell meets, for the segment walks. A scan visits the cells in square rings about the circle's
cell. Each disk it meets is a *candidate* (its four bitangents, as events keyed by their length
``L``) and a *blocker* (keyed by its centre's distance ``d``): for each sense, the contact
angles ``a`` whose tangent ray enters the disk, shrunk by :data:`SHRINK`, with its centre ahead
form an interval in closed form (the tangent line at ``a`` passes at ``|d cos(a - phi) - r|``
from the centre), and that ray enters the disk before ``t = d sin(phi - a) <= d``: *every
segment of length at least d along such a ray is blocked*; so is every segment from a contact
point inside the shrunk disk, at any length (key 0). The contact angles not yet so blocked are
kept, per sense, as *windows* (sorted closed intervals). Events are processed in key order, but
only those keyed at most ``K``, below which every event has been generated: after ring ``m``
every centre within ``m h`` has been met, and a later disk's bitangents are longer than
``sqrt((m h)^2 - (r + r_max)^2)``. So when a candidate is processed, every blocker nearer than
its length is in the windows: outside them it is blocked (*certified*; the shrink keeps the
certificate clear of rounding, far above it and far below any width that matters), inside it
is tested exactly by walking the grid along it (stopping at the first disk that blocks it).
Because windows only close, a candidate or blocker already outside them when generated is not
even queued. The scan ends when every window has closed: every later bitangent is blocked.

**Bound** ``U`` on the length (exact whenever ``L* <= U``). A path that reaches circle ``i``
at cost ``g`` and leaves it for disk ``j`` is at least ``g + (d_ij - r_i - r_j) + (|c_j - goal|
- r_j)`` long, and through a given departure at least ``g + L + |q - goal|``; those beyond
``U`` are left out, and successors with ``f > U`` are not pushed. A useful segment lies in the
ellipse ``|x - c_i| + |x - goal| <= U - g + r_i``, so a useful candidate's centre, and the centre
of any blocker that can touch a useful segment, lie in that ellipse widened by ``2 r_max``: the
scan skips the cells (and the sides of a ring) that do not meet it, and stops once no open
window points into the part of the ellipse beyond ``K`` (from its polar equation about the
focus ``c_i``, the directions to its points at distance ``>= K`` are those within ``w`` of the
goal's, ``cos w = (A - (A^2 - F^2) / (2 K)) / F``; a ray from a contact point, offset ``r_i``
across it, gets there only within ``atan(r_i / K)`` more). A circle's list is made for the cost
``g - 2 r_i``: every arrival popped later on that circle has ``f`` no smaller, hence ``g`` no
smaller than that (``|h(p) - h(p')| <= 2 r_i``), so the list serves it (it is remade, exactly,
should one come cheaper). How ``U`` is chosen and widened is
:func:`.tangent.tangent_search`'s.

**Kernel.** The search runs in slices of a given number of expansions (:meth:`State.run`), its
state in arrays handed back and forth (they grow by doubling inside the kernel), so that the
caller keeps a time limit. The small helpers are leaves that use every array argument on every
path to their one exit, which lets numba prune the reference counting it would otherwise do on
each call. The first call in a fresh environment compiles the kernel (about 25-35 s on the
2-core machine of the benchmarks, once per installation and whenever this file changes); numba
caches it on disk (``cache=True``) and a later process loads it in about 0.4 s on its first
query. Without numba the module imports (:data:`AVAILABLE` is False) and the planner raises.
Lengths only: the heading-dependent costs of the relaxation (:mod:`.disks`) are not implemented
here.
"""

from __future__ import annotations

import math

import numpy as np

from .._jit import AVAILABLE as AVAILABLE  # whether the kernel is compiled
from .._jit import jit
from .._jit import jit as _jit
from ..constants import GAP_TOLERANCE, GRAZE_TOLERANCE, TWO_PI


def _jit_inline(function):
    """A small scalar helper, inlined into its callers by numba (a call would keep numba
    from pruning the reference counting of its caller's arrays)."""
    return jit(function, inline="always")


HALF_PI = 0.5 * math.pi
_GRAZE = GRAZE_TOLERANCE
_GAP = GAP_TOLERANCE
#: Blockers are shrunk by this much [m] for the certificate (far above the rounding of the
#: exact segment test, far below any gap that matters).
SHRINK = 1e-6
#: Largest number of windows per sense (a subtraction that would exceed it is skipped, which
#: only leaves more to test exactly).
WINDOWS = 1024
#: Cell side of the grid as a multiple of the mean spacing of the disks (at least the largest
#: diameter).
CELL_FACTOR = 1.0

# Float parameters.
_SX, _SY, _GX, _GY, _UB, _RMAX, _OX, _OY, _H = range(9)
# Integer parameters.
_NCOL, _NROW, _N = range(3)
# Node columns: float g, f, arrival angle, departure angle on the parent's circle; int circle
# (n: the start, -2: the goal), sense (0 counter-clockwise, 1 clockwise), parent, next
# expanded arrival of the same circle and sense.
_NG, _NF, _NA, _ND = range(4)
_NC, _NS, _NP, _NX = range(4)
# Departure columns: float contact angle, arrival angle on the target, length, target point;
# int sense on the source, target (-2: the goal), sense on the target.
_DA, _DB, _DL, _DQX, _DQY, _DH = range(6)
_DS, _DJ, _DS2 = range(3)
# Event columns: float key, window angle (or blocked start), blocked width, contact angle,
# arrival angle, length, segment ends; int kind (0 blocker, 1 candidate), sense (2: both),
# target, target sense.
_EK, _EW, _EWW, _EA, _EB, _EL, _EPX, _EPY, _EQX, _EQY, _EH = range(11)
_EKIND, _ES, _EJ, _ES2 = range(4)
# Counters.
(_ST_NN, _ST_NH, _ST_ND, _ST_NC, _ST_EXP, _ST_PUSH, _ST_LISTS, _ST_EVENTS, _ST_TESTS,
 _ST_GOAL, _ST_CERT, _ST_RINGS, _ST_CELLS, _ST_DISKS) = range(14)
_ST_LEN = 16
# Kernel status.
FOUND, EXHAUSTED, SLICED = 0, 1, 2


# --------------------------------------------------------------------------- small helpers


@_jit
def _grow_f(a, need):
    if need <= a.shape[0]:
        return a
    b = np.empty((max(need, 2 * a.shape[0]), a.shape[1]), np.float64)
    for i in range(a.shape[0]):  # loops, not a slice: numba compiles them much faster
        for j in range(a.shape[1]):
            b[i, j] = a[i, j]
    return b


@_jit
def _grow_i(a, need):
    if need <= a.shape[0]:
        return a
    b = np.empty((max(need, 2 * a.shape[0]), a.shape[1]), np.int64)
    for i in range(a.shape[0]):
        for j in range(a.shape[1]):
            b[i, j] = a[i, j]
    return b


@_jit
def _grow_1(a, need):
    if need <= a.shape[0]:
        return a
    b = np.empty(max(need, 2 * a.shape[0]), np.int64)
    for i in range(a.shape[0]):
        b[i] = a[i]
    return b


@_jit
def _build_grid(cx, cy, r, ox, oy, h, ncol, nrow, margin):
    """Two CSR cell lists: each disk in the cell of its centre, and in every cell its box
    widened by ``margin`` meets."""
    n = r.shape[0]
    ncell = ncol * nrow
    cen_start = np.zeros(ncell + 1, np.int64)
    cell = np.empty(n, np.int64)
    for k in range(n):
        a = int(math.floor((cx[k] - ox) / h))
        b = int(math.floor((cy[k] - oy) / h))
        a = min(max(a, 0), ncol - 1)
        b = min(max(b, 0), nrow - 1)
        cell[k] = b * ncol + a
        cen_start[cell[k] + 1] += 1
    for c in range(ncell):
        cen_start[c + 1] += cen_start[c]
    fill = np.empty(ncell, np.int64)
    for c in range(ncell):
        fill[c] = cen_start[c]
    cen_idx = np.empty(n, np.int64)
    for k in range(n):
        cen_idx[fill[cell[k]]] = k
        fill[cell[k]] += 1
    reg_start = np.zeros(ncell + 1, np.int64)
    for k in range(n):
        a0 = min(max(int(math.floor((cx[k] - r[k] - margin - ox) / h)), 0), ncol - 1)
        a1 = min(max(int(math.floor((cx[k] + r[k] + margin - ox) / h)), 0), ncol - 1)
        b0 = min(max(int(math.floor((cy[k] - r[k] - margin - oy) / h)), 0), nrow - 1)
        b1 = min(max(int(math.floor((cy[k] + r[k] + margin - oy) / h)), 0), nrow - 1)
        for b in range(b0, b1 + 1):
            for a in range(a0, a1 + 1):
                reg_start[b * ncol + a + 1] += 1
    for c in range(ncell):
        reg_start[c + 1] += reg_start[c]
    for c in range(ncell):
        fill[c] = reg_start[c]
    reg_idx = np.empty(reg_start[ncell], np.int64)
    for k in range(n):
        a0 = min(max(int(math.floor((cx[k] - r[k] - margin - ox) / h)), 0), ncol - 1)
        a1 = min(max(int(math.floor((cx[k] + r[k] + margin - ox) / h)), 0), ncol - 1)
        b0 = min(max(int(math.floor((cy[k] - r[k] - margin - oy) / h)), 0), nrow - 1)
        b1 = min(max(int(math.floor((cy[k] + r[k] + margin - oy) / h)), 0), nrow - 1)
        for b in range(b0, b1 + 1):
            for a in range(a0, a1 + 1):
                c = b * ncol + a
                reg_idx[fill[c]] = k
                fill[c] += 1
    return cen_start, cen_idx, reg_start, reg_idx


@_jit
def _seg_blocked(ax, ay, bx, by, cx, cy, lim2, P, Q, reg_start, reg_idx, stamp):
    """Whether the segment ``a -> b`` comes closer than ``collision_limit(r)`` to some disk's
    centre:
    the grid's cells walked along it (Amanatides and Woo), each disk tested once, exactly as
    ``obstacles.disks.pair_distance_sq`` does; stops at the first."""
    n = Q[_N]
    ox, oy, h = P[_OX], P[_OY], P[_H]
    ncol, nrow = Q[_NCOL], Q[_NROW]
    qid = stamp[n] + 1
    stamp[n] = qid
    dx = bx - ax
    dy = by - ay
    t0 = 0.0
    t1 = 1.0
    x0, x1 = ox, ox + ncol * h
    y0, y1 = oy, oy + nrow * h
    if dx == 0.0:
        if ax < x0 or ax > x1:
            return False
    else:
        ta = (x0 - ax) / dx
        tb = (x1 - ax) / dx
        if ta > tb:
            ta, tb = tb, ta
        t0 = max(t0, ta)
        t1 = min(t1, tb)
    if dy == 0.0:
        if ay < y0 or ay > y1:
            return False
    else:
        ta = (y0 - ay) / dy
        tb = (y1 - ay) / dy
        if ta > tb:
            ta, tb = tb, ta
        t0 = max(t0, ta)
        t1 = min(t1, tb)
    if t0 > t1:
        return False
    ia = min(max(int(math.floor((ax + t0 * dx - ox) / h)), 0), ncol - 1)
    ib = min(max(int(math.floor((ay + t0 * dy - oy) / h)), 0), nrow - 1)
    ea = min(max(int(math.floor((ax + t1 * dx - ox) / h)), 0), ncol - 1)
    eb = min(max(int(math.floor((ay + t1 * dy - oy) / h)), 0), nrow - 1)
    len2 = dx * dx + dy * dy
    if dx > 0:
        sa, tmx, tdx = 1, (ox + (ia + 1) * h - ax) / dx, h / dx
    elif dx < 0:
        sa, tmx, tdx = -1, (ox + ia * h - ax) / dx, -h / dx
    else:
        sa, tmx, tdx = 0, math.inf, math.inf
    if dy > 0:
        sb, tmy, tdy = 1, (oy + (ib + 1) * h - ay) / dy, h / dy
    elif dy < 0:
        sb, tmy, tdy = -1, (oy + ib * h - ay) / dy, -h / dy
    else:
        sb, tmy, tdy = 0, math.inf, math.inf
    steps = 0
    limit = ncol + nrow + 4
    while True:
        cell = ib * ncol + ia
        for p in range(reg_start[cell], reg_start[cell + 1]):
            k = reg_idx[p]
            if stamp[k] == qid:
                continue
            stamp[k] = qid
            if len2 > 0:
                t = ((cx[k] - ax) * dx + (cy[k] - ay) * dy) / len2
                t = min(max(t, 0.0), 1.0)
            else:
                t = 0.0
            ex = cx[k] - (ax + t * dx)
            ey = cy[k] - (ay + t * dy)
            if ex * ex + ey * ey < lim2[k]:
                return True
        if ia == ea and ib == eb:
            break
        if tmx < tmy:
            if tmx > t1:
                break
            ia += sa
            tmx += tdx
        else:
            if tmy > t1:
                break
            ib += sb
            tmy += tdy
        if ia < 0 or ia >= ncol or ib < 0 or ib >= nrow:
            break
        steps += 1
        if steps > limit:
            break
    return False


@_jit
def _cover(c, cx, cy, r, P, Q, cen_start, cen_idx, cvf, cvl, st):
    """The intervals ``(lo, width)`` of circle ``c`` covered by other disks (as
    ``exact.disks._covered``), stored once; the grid's cell is at least the largest diameter
    plus the gap tolerance, so the 3 x 3 cells about its centre hold every disk that meets
    it."""
    ox, oy, h = P[_OX], P[_OY], P[_H]
    ncol, nrow = Q[_NCOL], Q[_NROW]
    start = st[_ST_NC]
    m = start
    ca = min(max(int(math.floor((cx[c] - ox) / h)), 0), ncol - 1)
    cb = min(max(int(math.floor((cy[c] - oy) / h)), 0), nrow - 1)
    rk = r[c]
    for b in range(max(cb - 1, 0), min(cb + 1, nrow - 1) + 1):
        for a in range(max(ca - 1, 0), min(ca + 1, ncol - 1) + 1):
            cell = b * ncol + a
            for p in range(cen_start[cell], cen_start[cell + 1]):
                k = cen_idx[p]
                if k == c:
                    continue
                dvx = cx[k] - cx[c]
                dvy = cy[k] - cy[c]
                d = math.hypot(dvx, dvy)
                rj = r[k]
                if not (d < rk + rj + _GAP) or d + rj <= rk:
                    continue
                if d + rk <= rj:
                    lo, w = 0.0, TWO_PI
                else:
                    cos_half = (rk * rk + d * d - rj * rj) / (2.0 * rk * (d if d > 0 else 1.0))
                    half = math.acos(min(max(cos_half, -1.0), 1.0))
                    lo = _wrapc(math.atan2(dvy, dvx) - half)
                    w = 2.0 * half
                cvf = _grow_f(cvf, m + 1)
                cvf[m, 0] = lo
                cvf[m, 1] = w
                m += 1
    cvl[c, 0] = start
    cvl[c, 1] = m - start
    st[_ST_NC] = m
    return cvf


@_jit_inline
def _wrap(x):
    """``x % (2 pi)``, bit for bit as Python and numpy compute it (fmod, then the divisor
    added to a negative remainder), without the library call in the usual range."""
    if x >= 0.0:
        if x < TWO_PI:
            return x
        if x < 2.0 * TWO_PI:
            return x - TWO_PI  # exact (Sterbenz), as fmod
        return x % TWO_PI
    if x >= -TWO_PI:
        return x + TWO_PI
    return x % TWO_PI


@_jit
def _wrapc(x):
    """:func:`_wrap` as an ordinary call (inlining costs numba compile time; the large
    functions do not need it)."""
    if x >= 0.0:
        if x < TWO_PI:
            return x
        if x < 2.0 * TWO_PI:
            return x - TWO_PI  # exact (Sterbenz), as fmod
        return x % TWO_PI
    if x >= -TWO_PI:
        return x + TWO_PI
    return x % TWO_PI


@_jit
def _delta(a, b, sense):
    """Angle travelled from ``a`` to ``b`` in the sense (0 counter-clockwise, 1 clockwise),
    in [0, 2 pi)."""
    if sense == 0:
        return _wrapc(b - a)
    return _wrapc(a - b)


@_jit
def _arc_blocked(c, a, b, sense, cvf, cvl):
    """Whether the arc of circle ``c`` from angle ``a`` to ``b`` in the sense meets a covered
    interval (``exact.disks._arc_blocked`` on the same arc written counter-clockwise)."""
    if sense == 0:
        start = a
        width = _wrap(b - a)
    else:
        start = b
        width = _wrap(a - b)
    for k in range(cvl[c, 0], cvl[c, 0] + cvl[c, 1]):
        lo = cvf[k, 0]
        w = cvf[k, 1]
        rel = _wrap(lo - start)
        if rel < width or rel + w > TWO_PI or w >= TWO_PI:
            return True
    return False


# --------------------------------------------------------------------------- windows
#
# The windows of a scan are, per sense, sorted disjoint closed intervals of [0, 2 pi] (the
# contact angles, or for the start the directions, not yet certainly blocked). The helpers
# below are leaves (they call nothing that takes an array), which keeps numba from wrapping
# their calls in reference counting.


@_jit
def _block(wl, wh, wn, s, lo, w, tl, th):
    """Remove the closed arc ``[lo, lo + w]`` (any ``lo``) from the windows of sense ``s``;
    pieces of no width go. A cut that would exceed the room is skipped (more is left to
    test exactly)."""
    if w >= TWO_PI:
        wn[s] = 0
    else:
        lo = _wrap(lo)
        hi = lo + w
        cap = tl.shape[0]
        for c in range(2):
            if c == 0:
                clo = lo
                chi = min(hi, TWO_PI)
            else:
                if hi <= TWO_PI:
                    break
                clo = 0.0
                chi = hi - TWO_PI
            m = 0
            for k in range(wn[s]):
                a = wl[s, k]
                b = wh[s, k]
                if chi < a or clo > b:
                    if m < cap:
                        tl[m] = a
                        th[m] = b
                    m += 1
                else:
                    if clo > a:
                        if m < cap:
                            tl[m] = a
                            th[m] = clo
                        m += 1
                    if b > chi:
                        if m < cap:
                            tl[m] = chi
                            th[m] = b
                        m += 1
            if m <= cap:
                for k in range(m):
                    wl[s, k] = tl[k]
                    wh[s, k] = th[k]
                wn[s] = m
    # Every array used on every path to the one exit: numba then prunes the reference
    # counting of the arguments (it does not when an array's last use is in a branch).
    return wl.shape[0] + wh.shape[0] + wn.shape[0] + tl.shape[0] + th.shape[0]


@_jit
def _open(wl, wh, wn, s, a):
    """Whether angle ``a`` (in [0, 2 pi]) lies in an open window of sense ``s``."""
    lo = 0
    hi = wn[s]
    while lo < hi:
        mid = (lo + hi) >> 1
        if wl[s, mid] <= a:
            lo = mid + 1
        else:
            hi = mid
    ok = False
    if lo > 0:
        ok = a <= wh[s, lo - 1]
    live = wl.shape[0] + wh.shape[0]  # see _block
    return ok & (live > 0)


@_jit
def _any_open(wl, wh, wn, s, lo, w):
    """Whether the arc ``[lo, lo + w]`` (any ``lo``) meets an open window of sense ``s``."""
    n = wn[s]
    ok = False
    if n > 0 and w >= TWO_PI:
        ok = True
    elif n > 0:
        lo = _wrap(lo)
        hi = lo + w
        top = min(hi, TWO_PI)
        a = 0
        b = n
        while a < b:  # the last window starting at or before the arc's end
            mid = (a + b) >> 1
            if wl[s, mid] <= top:
                a = mid + 1
            else:
                b = mid
        if a > 0:
            ok = wh[s, a - 1] >= lo
        if not ok and hi > TWO_PI:  # the part past 2 pi, [0, hi - 2 pi]
            top = hi - TWO_PI
            a = 0
            b = n
            while a < b:
                mid = (a + b) >> 1
                if wl[s, mid] <= top:
                    a = mid + 1
                else:
                    b = mid
            ok = a > 0
    live = wl.shape[0] + wh.shape[0]  # see _block
    return ok & (live > 0)


@_jit_inline
def _meets(a1, w1, a2, w2):
    """Whether the arcs ``[a1, a1 + w1]`` and ``[a2, a2 + w2]`` meet."""
    return _wrap(a2 - a1) <= w1 or _wrap(a1 - a2) <= w2


@_jit
def _alive(wl, wh, wn, point, psi_g, F, A, K, ri):
    """Whether some open window holds a ray direction that can still reach the ellipse
    ``|x - c| + |x - goal| <= A`` beyond distance ``K`` from its focus ``c`` (the directions
    from a focus to the ellipse's points at distance >= K are those within ``w`` of the
    other focus's, ``cos w = (A - (A^2 - F^2) / (2 K)) / F``, from the polar equation
    ``rho = (A^2 - F^2) / (2 (A - F cos t))``; a ray from a contact point, offset ``ri``
    across it, reaches such points only within ``atan(ri / K)`` more)."""
    alive = True
    w = math.pi
    if not (A < math.inf) or K <= 0.0:
        alive = True
    elif F <= 1e-9:
        alive = K <= 0.5 * A + 1e-6
    elif A < F:
        alive = False
    else:
        kap = (A - (A * A - F * F) / (2.0 * K)) / F
        if kap > 1.0:
            alive = False
        elif kap > -1.0:
            w = math.acos(kap) + 1e-9
            if not point:
                w += math.atan(ri / K)
            if w < math.pi:
                alive = False
                for s in range(2):
                    off = 0.0 if point else (HALF_PI if s == 0 else -HALF_PI)
                    for k in range(wn[s]):
                        if _meets(wl[s, k] + off, wh[s, k] - wl[s, k], psi_g - w, 2.0 * w):
                            alive = True
                            break
                    if alive:
                        break
    live = wl.shape[0] + wh.shape[0] + wn.shape[0]  # see _block
    return alive & (live > 0)


@_jit
def _box_far(x0, y0, x1, y1, px, py, gx, gy, A):
    """Whether every point of the box is farther than ``A`` from ``p`` and ``goal`` together
    (a lower bound: the distance from each to the box)."""
    dx = max(x0 - px, 0.0, px - x1)
    dy = max(y0 - py, 0.0, py - y1)
    ex = max(x0 - gx, 0.0, gx - x1)
    ey = max(y0 - gy, 0.0, gy - y1)
    return math.sqrt(dx * dx + dy * dy) + math.sqrt(ex * ex + ey * ey) > A


# --------------------------------------------------------------------------- events


@_jit
def _ev_write(evf, evi, ne, key, w, ww, a, b, length, px, py, qx, qy, kind, s, j, s2):
    """Write event ``ne`` (the caller has made room and puts it on the heap)."""
    evf[ne, _EK] = key
    evf[ne, _EW] = w
    evf[ne, _EWW] = ww
    evf[ne, _EA] = a
    evf[ne, _EB] = b
    evf[ne, _EL] = length
    evf[ne, _EPX] = px
    evf[ne, _EPY] = py
    evf[ne, _EQX] = qx
    evf[ne, _EQY] = qy
    evi[ne, _EKIND] = kind
    evi[ne, _ES] = s
    evi[ne, _EJ] = j
    evi[ne, _ES2] = s2
    return ne + 1


@_jit
def _add_dep(df, di, nd, a, b, length, qx, qy, h, s, j, s2):
    """Append a departure (the caller has made room)."""
    df[nd, _DH] = h
    df[nd, _DA] = a
    df[nd, _DB] = b
    df[nd, _DL] = length
    df[nd, _DQX] = qx
    df[nd, _DQY] = qy
    di[nd, _DS] = s
    di[nd, _DJ] = j
    di[nd, _DS2] = s2
    return nd + 1


# --------------------------------------------------------------------------- departures


@_jit
def _disk_events(k, point, px, py, ri, gbase, gx, gy, ub, finite, cx, cy, r, lim, evf, evi,
                 ne, wl, wh, wn):
    """Write the events of disk ``k`` seen from the circle (or point) ``p``, at most seven
    (the caller has made room): as a blocker, the contact angles (or directions) whose rays it
    blocks, where they are still open; as a candidate, its bitangents (or tangents) that can
    stay within the bound and leave through an open window (windows only close, and every
    blocker in them is nearer than these tangents are long, so a tangent outside them now
    stays blocked). Returns the new count."""
    zero = np.int64(0)
    one = np.int64(1)
    both = np.int64(2)
    kx = cx[k]
    ky = cy[k]
    dvx = kx - px
    dvy = ky - py
    d = math.hypot(dvx, dvy)
    rk = r[k]
    phi = math.atan2(dvy, dvx)
    # -- the disk as a blocker (shrunk by SHRINK)
    rho = lim[k] - SHRINK
    if rho > 0.0:
        if point:
            if d > rho:
                half = math.asin(rho / d)
                if _any_open(wl, wh, wn, zero, phi - half, 2.0 * half):
                    ne = _ev_write(evf, evi, ne, d, phi - half, 2.0 * half,
                                   0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, zero,
                                   zero, zero, zero)
            else:
                ne = _ev_write(evf, evi, ne, 0.0, 0.0, TWO_PI, 0.0, 0.0,
                               0.0, 0.0, 0.0, 0.0, 0.0, zero, zero, zero,
                               zero)
        elif d > 0.0:
            a1_ = math.acos(min((ri + rho) / d, 1.0))
            a2_ = math.acos(max((ri - rho) / d, -1.0))
            if a2_ > a1_:
                # counter-clockwise rays with the centre ahead leave at
                # phi - [a1, a2], clockwise ones at phi + [a1, a2]
                for s in range(2):
                    lo = phi - a2_ if s == 0 else phi + a1_
                    if _any_open(wl, wh, wn, s, lo, a2_ - a1_):
                        ne = _ev_write(evf, evi, ne, d, lo, a2_ - a1_, 0.0,
                                       0.0, 0.0, 0.0, 0.0, 0.0, 0.0, zero,
                                       s, zero, zero)
            if d < ri + rho:  # contact points inside: blocked at any length
                kap = (ri * ri + d * d - rho * rho) / (2.0 * ri * d)
                if kap < 1.0:
                    lo = 0.0
                    w = TWO_PI
                    if kap > -1.0:
                        half = math.acos(kap)
                        lo = phi - half
                        w = 2.0 * half
                    ne = _ev_write(evf, evi, ne, 0.0, lo, w, 0.0, 0.0, 0.0,
                                   0.0, 0.0, 0.0, 0.0, zero, both, zero,
                                   zero)
        elif rho > ri:  # concentric, the circle inside
            ne = _ev_write(evf, evi, ne, 0.0, 0.0, TWO_PI, 0.0, 0.0, 0.0,
                           0.0, 0.0, 0.0, 0.0, zero, both, zero, zero)
    # -- the disk as a candidate
    ex = kx - gx
    ey = ky - gy
    dkg = math.sqrt(ex * ex + ey * ey)  # (bounds need no correct rounding)
    if point:
        # tangents from the start (as obstacles.disks.disk_point_tangents)
        dv = d  # hypot(px - kx, py - ky), as disk_point_tangents computes it
        if not (finite and d - rk + dkg - rk > ub) and \
                dv > rk * (1.0 + _GRAZE) + 1e-9:
            spread = math.asin(min(rk / dv, 1.0)) + 1e-9
            if _any_open(wl, wh, wn, zero, phi - spread, 2.0 * spread):
                base = math.atan2(py - ky, px - kx)
                half = math.acos(min(max(rk / dv, -1.0), 1.0))
                for t in range(2):
                    ang = base + half if t == 0 else base - half
                    qx = kx + rk * math.cos(ang)
                    qy = ky + rk * math.sin(ang)
                    length = math.hypot(qx - px, qy - py)
                    hq = math.sqrt((qx - gx) * (qx - gx) + (qy - gy) * (qy - gy))
                    if length + hq > ub:
                        continue
                    # base + half arrives counter-clockwise (sense t)
                    ne = _ev_write(evf, evi, ne, length,
                                   _wrapc(math.atan2(qy - py, qx - px)),
                                   0.0, 0.0, _wrapc(ang), length, px, py,
                                   qx, qy, one, zero, k, t)
                    evf[ne - 1, _EH] = hq
    elif not (finite and gbase + (d - ri - rk) + (dkg - rk) > ub):
        # bitangents (as obstacles.disks.pair_bitangents from this circle)
        for inner in range(2):
            if inner == 0:
                if not (d > abs(ri - rk)):
                    continue
                phi_t = math.acos(min(max((ri - rk) / d, -1.0), 1.0))
            else:
                if not (d > ri + rk + _GAP):
                    continue
                phi_t = math.acos(min(max((ri + rk) / d, -1.0), 1.0))
            for t in range(2):
                s_i = 1 - t  # beta + phi leaves clockwise
                ang = phi + phi_t if t == 0 else phi - phi_t
                a_ = _wrapc(ang)
                if not _open(wl, wh, wn, s_i, a_):
                    continue
                bx_ = px + ri * math.cos(ang)
                by_ = py + ri * math.sin(ang)
                angq = ang + math.pi if inner == 1 else ang
                qx = kx + rk * math.cos(angq)
                qy = ky + rk * math.sin(angq)
                length = math.hypot(qx - bx_, qy - by_)
                hq = math.sqrt((qx - gx) * (qx - gx) + (qy - gy) * (qy - gy))
                if gbase + length + hq > ub:
                    continue
                ne = _ev_write(evf, evi, ne, length, a_, 0.0, a_,
                               _wrapc(angq), length, bx_, by_, qx, qy, one,
                               s_i, k, s_i if inner == 0 else 1 - s_i)
                evf[ne - 1, _EH] = hq
    # every array used on the one path to the exit (see _block)
    live = cx.shape[0] + cy.shape[0] + r.shape[0] + lim.shape[0] + evf.shape[0] + \
        evi.shape[0] + wl.shape[0] + wh.shape[0] + wn.shape[0]
    return ne if live > 0 else -1


@_jit
def _build_list(src, gbase, P, Q, cx, cy, r, lim, lim2, cen_start, cen_idx, reg_start,
                reg_idx, stamp, df, di, lst, lst_g, st, evf, evi, hp, wl, wh, wn, tl, th):
    """All free departures of circle ``src`` (or, ``src == n``, the start's tangents) whose
    path can stay within the bound when the circle is reached at cost ``gbase`` or more,
    appended to the departure table (see the module's docstring for the scan and its
    certificate)."""
    n = Q[_N]
    ox, oy, h = P[_OX], P[_OY], P[_H]
    ncol, nrow = Q[_NCOL], Q[_NROW]
    sx, sy, gx, gy = P[_SX], P[_SY], P[_GX], P[_GY]
    ub, rmax = P[_UB], P[_RMAX]
    point = src == n
    finite = ub < math.inf
    nd = st[_ST_ND]
    first = nd
    st[_ST_LISTS] += 1
    lst_g[src] = gbase
    if point:
        px, py, ri = sx, sy, 0.0
    else:
        px, py, ri = cx[src], cy[src], r[src]
    F = math.hypot(gx - px, gy - py)
    # Useful segments lie in the ellipse |x - c| + |x - goal| <= a_seg (foci the circle's
    # centre and the goal): a point x of a segment p -> q within the bound has |p - x| +
    # |x - goal| <= |p - q| + |q - goal| <= ub - gbase, and |c - p| = ri. Useful candidates'
    # centres, and the centres of blockers that meet a useful segment, lie in that ellipse
    # widened by 2 r_max.
    a_seg = ub - gbase + ri + 1e-6
    a_cell = a_seg + 2.0 * rmax
    if finite and gbase + F - ri > ub:
        lst[src, 0] = first
        lst[src, 1] = 0
        return df, di, evf, evi, hp
    psi_g = math.atan2(gy - py, gx - px)
    wn[0] = 1
    wl[0, 0] = 0.0
    wh[0, 0] = TWO_PI
    if point:
        wn[1] = 0
    else:
        wn[1] = 1
        wl[1, 0] = 0.0
        wh[1, 0] = TWO_PI
    ne = np.int64(0)
    nh = np.int64(0)
    df = _grow_f(df, nd + 2)
    di = _grow_i(di, nd + 2)
    if not point:  # the goal: on the circle, or its two tangents
        if abs(F - ri) <= ri * _GRAZE + 1e-9:
            th_g = _wrapc(math.atan2(gy - py, gx - px))
            for s in range(2):
                nd = _add_dep(df, di, nd, th_g, 0.0, 0.0, gx, gy, 0.0, s, np.int64(-2),
                              np.int64(0))
        elif F > ri * (1.0 + _GRAZE) + 1e-9:
            half = math.acos(min(max(ri / F, -1.0), 1.0))
            for t in range(2):
                ang = psi_g + half if t == 0 else psi_g - half
                ax_ = px + ri * math.cos(ang)
                ay_ = py + ri * math.sin(ang)
                length = math.hypot(gx - ax_, gy - ay_)
                if gbase + length > ub:
                    continue
                a = _wrapc(ang)
                ne = _ev_write(evf, evi, ne, length, a, 0.0, a, 0.0, length, ax_, ay_, gx, gy,
                               np.int64(1), 1 - t, np.int64(-2), np.int64(0))
                evf[ne - 1, _EH] = 0.0
    for e in range(ne):  # the two goal tangents, onto the events' heap in order
        if e == 1 and evf[0, _EK] > evf[1, _EK]:
            hp[0] = 1
            hp[1] = 0
        else:
            hp[e] = e
    nh = ne
    ca = int(math.floor((px - ox) / h))
    cb = int(math.floor((py - oy) / h))
    m = 0
    while True:
        sides = 1 if m == 0 else 4
        for side in range(sides):
            if m == 0:
                a0, a1, b0, b1 = ca, ca, cb, cb
            elif side == 0:
                a0, a1, b0, b1 = ca - m, ca + m, cb + m, cb + m
            elif side == 1:
                a0, a1, b0, b1 = ca - m, ca + m, cb - m, cb - m
            elif side == 2:
                a0, a1, b0, b1 = ca - m, ca - m, cb - m + 1, cb + m - 1
            else:
                a0, a1, b0, b1 = ca + m, ca + m, cb - m + 1, cb + m - 1
            a0 = max(a0, 0)
            a1 = min(a1, ncol - 1)
            b0 = max(b0, 0)
            b1 = min(b1, nrow - 1)
            if a0 > a1 or b0 > b1:
                continue
            if finite and _box_far(ox + a0 * h, oy + b0 * h, ox + (a1 + 1) * h,
                                   oy + (b1 + 1) * h, px, py, gx, gy, a_cell):
                continue
            for b in range(b0, b1 + 1):
                for a in range(a0, a1 + 1):
                    cell = b * ncol + a
                    c0 = cen_start[cell]
                    c1 = cen_start[cell + 1]
                    if c0 == c1:
                        continue
                    if finite and (a0 != a1 or b0 != b1) and _box_far(
                            ox + a * h, oy + b * h, ox + (a + 1) * h, oy + (b + 1) * h, px,
                            py, gx, gy, a_cell):
                        continue
                    st[_ST_CELLS] += 1
                    st[_ST_DISKS] += c1 - c0
                    need = ne + 8 * (c1 - c0)
                    if need > evf.shape[0]:
                        evf = _grow_f(evf, need)
                        evi = _grow_i(evi, need)
                        hp = _grow_1(hp, need)
                    for pp in range(c0, c1):
                        k = cen_idx[pp]
                        if k == src:
                            continue
                        ne0 = ne
                        ne = _disk_events(k, point, px, py, ri, gbase, gx, gy, ub, finite, cx,
                                          cy, r, lim, evf, evi, ne, wl, wh, wn)
                        for e in range(ne0, ne):  # onto the events' heap
                            key = evf[e, _EK]
                            i = nh
                            while i > 0:
                                parent = (i - 1) >> 1
                                if evf[hp[parent], _EK] <= key:
                                    break
                                hp[i] = hp[parent]
                                i = parent
                            hp[i] = e
                            nh += 1
        # Every event keyed up to K has been generated.
        if ca - m <= 0 and ca + m >= ncol - 1 and cb - m <= 0 and cb + m >= nrow - 1:
            K = math.inf
        else:
            rm = m * h
            e = ri + rmax
            K = math.sqrt(rm * rm - e * e) if rm > e else 0.0
        if nd + nh > df.shape[0]:
            df = _grow_f(df, nd + nh)
            di = _grow_i(di, nd + nh)
        while nh > 0 and evf[hp[0], _EK] <= K:
            top = hp[0]  # off the events' heap
            nh -= 1
            if nh > 0:
                last = hp[nh]
                key = evf[last, _EK]
                i = 0
                while True:
                    c = 2 * i + 1
                    if c >= nh:
                        break
                    if c + 1 < nh and evf[hp[c + 1], _EK] < evf[hp[c], _EK]:
                        c += 1
                    if evf[hp[c], _EK] >= key:
                        break
                    hp[i] = hp[c]
                    i = c
                hp[i] = last
            s = evi[top, _ES]
            if evi[top, _EKIND] == 0:
                for s2 in range(2):
                    if s2 == s or s == 2:
                        _block(wl, wh, wn, s2, evf[top, _EW], evf[top, _EWW], tl, th)
                continue
            if not _open(wl, wh, wn, s, evf[top, _EW]):
                st[_ST_CERT] += 1
                continue
            st[_ST_TESTS] += 1
            if _seg_blocked(evf[top, _EPX], evf[top, _EPY], evf[top, _EQX], evf[top, _EQY], cx,
                            cy, lim2, P, Q, reg_start, reg_idx, stamp):
                continue
            nd = _add_dep(df, di, nd, evf[top, _EA], evf[top, _EB], evf[top, _EL],
                          evf[top, _EQX], evf[top, _EQY], evf[top, _EH], s, evi[top, _EJ],
                          evi[top, _ES2])
        if wn[0] + wn[1] == 0 or K == math.inf:
            break
        if finite and not _alive(wl, wh, wn, point, psi_g, F, a_seg, K, ri):
            break
        m += 1
    st[_ST_RINGS] += m + 1
    st[_ST_EVENTS] += ne
    lst[src, 0] = first
    lst[src, 1] = nd - first
    st[_ST_ND] = nd
    return df, di, evf, evi, hp


# --------------------------------------------------------------------------- the search


@_jit
def _push(nf, ni, heap, st, c, s, ang, g, f, parent, dep):
    """Put a node on the open list (the caller has made room)."""
    u = st[_ST_NN]
    st[_ST_NN] = u + 1
    nf[u, _NG] = g
    nf[u, _NF] = f
    nf[u, _NA] = ang
    nf[u, _ND] = dep
    ni[u, _NC] = c
    ni[u, _NS] = s
    ni[u, _NP] = parent
    ni[u, _NX] = -1
    i = st[_ST_NH]
    while i > 0:
        p = (i - 1) >> 1
        if nf[heap[p], _NF] <= f:
            break
        heap[i] = heap[p]
        i = p
    heap[i] = u
    st[_ST_NH] += 1
    st[_ST_PUSH] += 1
    return nf.shape[0] + ni.shape[0] + heap.shape[0]  # see _block


@_jit
def _pop(nf, heap, st):
    """Take the node of least f off the open list."""
    top = heap[0]
    nh = st[_ST_NH] - 1
    st[_ST_NH] = nh
    if nh > 0:
        u = heap[nh]
        f = nf[u, _NF]
        i = 0
        c = 1
        while c < nh:
            if c + 1 < nh and nf[heap[c + 1], _NF] < nf[heap[c], _NF]:
                c += 1
            if nf[heap[c], _NF] >= f:
                break
            heap[i] = heap[c]
            i = c
            c = 2 * i + 1
        heap[i] = u
    live = nf.shape[0] + heap.shape[0] + st.shape[0]  # see _block
    return top if live > 0 else -1


@_jit
def _run(budget, P, Q, cx, cy, r, lim, lim2, cen_start, cen_idx, reg_start, reg_idx, stamp,
         nf, ni, heap, df, di, lst, lst_g, cvf, cvl, exph, st, evf, evi, hp, wl, wh, wn, tl,
         th):
    """Up to ``budget`` expansions of the A* (state in the arrays). Returns the status
    (FOUND: the goal node is ``st[_ST_GOAL]``; EXHAUSTED: nothing within the bound; SLICED)
    and the arrays that may have grown."""
    n = Q[_N]
    ub = P[_UB]
    count = 0
    while st[_ST_NH] > 0:
        if count >= budget:
            return SLICED, nf, ni, heap, df, di, cvf, evf, evi, hp
        u = _pop(nf, heap, st)
        c = ni[u, _NC]
        if c == -2:
            st[_ST_GOAL] = u
            return FOUND, nf, ni, heap, df, di, cvf, evf, evi, hp
        g = nf[u, _NG]
        s = ni[u, _NS]
        th_u = nf[u, _NA]
        start = c == n
        stop = math.inf
        if start:
            rc = 0.0
            if lst[n, 0] < 0:
                df, di, evf, evi, hp = _build_list(n, 0.0, P, Q, cx, cy, r, lim, lim2,
                                                   cen_start, cen_idx, reg_start, reg_idx,
                                                   stamp, df, di, lst, lst_g, st, evf, evi,
                                                   hp, wl, wh, wn, tl, th)
        else:
            rc = r[c]
            if cvl[c, 0] < 0:
                cvf = _cover(c, cx, cy, r, P, Q, cen_start, cen_idx, cvf, cvl, st)
            # Dominance by the arrivals on this circle in this sense expanded before.
            dominated = False
            e = exph[2 * c + s]
            while e >= 0:
                th_e = nf[e, _NA]
                g_e = nf[e, _NG]
                if g_e + rc * _delta(th_e, th_u, s) <= g and not _arc_blocked(
                        c, th_e, th_u, s, cvf, cvl):
                    dominated = True
                    break
                de = _delta(th_u, th_e, s)
                if de < stop and g_e <= g + rc * de and not _arc_blocked(c, th_u, th_e, s,
                                                                         cvf, cvl):
                    stop = de
                e = ni[e, _NX]
            if dominated:
                continue
            if lst[c, 0] < 0 or g < lst_g[c]:
                # Nodes popped later have f >= this f, hence g >= g - |p - p'| >= g - 2 r: a
                # list made for that cost serves every later arrival on the circle.
                df, di, evf, evi, hp = _build_list(c, max(g - 2.0 * rc, 0.0), P, Q, cx, cy, r,
                                                   lim, lim2, cen_start, cen_idx, reg_start,
                                                   reg_idx, stamp, df, di, lst, lst_g, st,
                                                   evf, evi, hp, wl, wh, wn, tl, th)
            ni[u, _NX] = exph[2 * c + s]
            exph[2 * c + s] = u
        count += 1
        st[_ST_EXP] += 1
        need = st[_ST_NN] + lst[c, 1] + 1
        if need > nf.shape[0]:
            nf = _grow_f(nf, need)
            ni = _grow_i(ni, need)
            heap = _grow_1(heap, need)
        for d in range(lst[c, 0], lst[c, 0] + lst[c, 1]):
            a = df[d, _DA]
            if start:
                de = 0.0
            else:
                if di[d, _DS] != s:
                    continue
                de = _delta(th_u, a, s)
                if de >= stop or _arc_blocked(c, th_u, a, s, cvf, cvl):
                    continue
            g2 = g + rc * de + df[d, _DL]
            j = di[d, _DJ]
            s2 = di[d, _DS2]
            b = df[d, _DB]
            if j >= 0:
                f2 = g2 + df[d, _DH]
            else:
                f2 = g2
            if f2 > ub:
                continue
            if j >= 0:  # dominated at once by an arrival expanded on the target
                e = exph[2 * j + s2]
                skip = False
                while e >= 0:
                    if nf[e, _NG] + r[j] * _delta(nf[e, _NA], b, s2) <= g2 and \
                            not _arc_blocked(j, nf[e, _NA], b, s2, cvf, cvl):
                        skip = True
                        break
                    e = ni[e, _NX]
                if skip:
                    continue
            _push(nf, ni, heap, st, j, s2, b, g2, f2, u, a)
    return EXHAUSTED, nf, ni, heap, df, di, cvf, evf, evi, hp


# --------------------------------------------------------------------------- the kernels' state


class Index:
    """The disks' arrays and grid as the kernels read them, built once per set of disks
    (centres ``(n, 2)`` and radii ``(n,)`` [m]). The kernels see the disks sorted by the cell
    of their centre (neighbours are neighbours in memory, which spares the scans most cache
    misses); :attr:`order` maps their positions back."""

    def __init__(self, centers, radii):
        c = np.asarray(centers, dtype=float).reshape(-1, 2)
        r = np.asarray(radii, dtype=float).reshape(-1)
        n = len(r)
        self.n = n
        self.rmax = float(r.max())
        lo = (c - r[:, None]).min(axis=0)
        hi = (c + r[:, None]).max(axis=0)
        span = hi - lo
        spacing = math.sqrt(max(float(span[0] * span[1]), 1e-12) / n)
        h = max(2.0 * self.rmax + 1e-3, CELL_FACTOR * spacing, 1e-6)
        while True:
            ox, oy = lo - h
            ncol = int(math.ceil((hi[0] - ox) / h)) + 2
            nrow = int(math.ceil((hi[1] - oy) / h)) + 2
            if ncol * nrow <= 4 * n + 64:
                break
            h *= 1.5
        self.h, self.ox, self.oy, self.ncol, self.nrow = h, float(ox), float(oy), ncol, nrow
        cell = (np.clip(np.floor((c[:, 1] - oy) / h), 0, nrow - 1).astype(np.int64) * ncol
                + np.clip(np.floor((c[:, 0] - ox) / h), 0, ncol - 1).astype(np.int64))
        self.order = np.argsort(cell, kind="stable")
        self.cx = np.ascontiguousarray(c[self.order, 0])
        self.cy = np.ascontiguousarray(c[self.order, 1])
        self.r = np.ascontiguousarray(r[self.order])
        self.lim = self.r * (1.0 - _GRAZE) - 1e-9
        self.lim2 = np.maximum(self.lim, 0.0) ** 2
        self.cen_start, self.cen_idx, self.reg_start, self.reg_idx = _build_grid(
            self.cx, self.cy, self.r, self.ox, self.oy, h, ncol, nrow, h / 4.0)
        self.Q = np.array([ncol, nrow, n], np.int64)

    def stamps(self):
        """The segment walks' marks (one array per search, so that searches on the same
        disks may run in parallel threads: the kernel releases the GIL)."""
        return np.zeros(self.n + 1, np.int64)

    def params(self, s, g, ub):
        """The kernels' float parameters for a search from ``s`` to ``g`` with the bound
        ``ub`` on the length [m]."""
        return np.array([s[0], s[1], g[0], g[1], ub, self.rmax, self.ox, self.oy, self.h])

    def blocked(self, a, b, P, stamp):
        """Whether the segment ``a -> b`` enters a disk (a point: whether it lies inside)."""
        return bool(_seg_blocked(float(a[0]), float(a[1]), float(b[0]), float(b[1]), self.cx,
                                 self.cy, self.lim2, P, self.Q, self.reg_start, self.reg_idx,
                                 stamp))

    def on_circles(self, point):
        """The circles (kernel positions) ``point`` lies on, within the graze tolerance, and
        its angle on each (as ``exact.disks`` finds them for its graph)."""
        d = np.hypot(point[0] - self.cx, point[1] - self.cy)
        tol = self.r * _GRAZE + 1e-9
        on = np.nonzero(np.abs(d - self.r) <= tol)[0]
        ang = np.mod(np.arctan2(point[1] - self.cy[on], point[0] - self.cx[on]), TWO_PI)
        return on, ang


class State:
    """The kernels' arrays for one search (grown by doubling inside the kernels), and what
    the search reads back from them."""

    def __init__(self, n):
        self.nf = np.empty((1024, 4))
        self.ni = np.empty((1024, 4), np.int64)
        self.heap = np.empty(1024, np.int64)
        self.df = np.empty((4096, 6))
        self.di = np.empty((4096, 3), np.int64)
        self.lst = np.full((n + 1, 2), -1, np.int64)
        self.lst_g = np.full(n + 1, math.inf)
        self.cvf = np.empty((256, 2))
        self.cvl = np.full((n, 2), -1, np.int64)
        self.exph = np.full(2 * (n + 1), -1, np.int64)
        self.st = np.zeros(_ST_LEN, np.int64)
        self.st[_ST_GOAL] = -1
        self.evf = np.empty((1024, 11))
        self.evi = np.zeros((1024, 4), np.int64)
        self.hp = np.empty(1024, np.int64)
        self.wl = np.empty((2, WINDOWS))
        self.wh = np.empty((2, WINDOWS))
        self.wn = np.zeros(2, np.int64)
        self.tl = np.empty(WINDOWS)
        self.th = np.empty(WINDOWS)

    def push(self, c, s, ang, g, f, parent):
        """Push an arrival on circle ``c`` (kernel position; ``n`` the start) in sense ``s``
        at angle ``ang``, cost ``g`` and estimate ``f``, from node ``parent``."""
        u = int(self.st[_ST_NN])
        self.nf[u] = (g, f, ang, 0.0)
        self.ni[u] = (c, s, parent, -1)
        self.heap[self.st[_ST_NH]] = u  # equal f: any order is a heap
        self.st[_ST_NN] += 1
        self.st[_ST_NH] += 1
        return u

    def run(self, idx: Index, P, stamp, budget: int) -> int:
        """Up to ``budget`` expansions of the A* with the parameters ``P``
        (:meth:`Index.params`): :data:`FOUND`, :data:`EXHAUSTED` (nothing within the bound) or
        :data:`SLICED` (the budget spent)."""
        out = _run(budget, P, idx.Q, idx.cx, idx.cy, idx.r, idx.lim, idx.lim2, idx.cen_start,
                   idx.cen_idx, idx.reg_start, idx.reg_idx, stamp, self.nf, self.ni,
                   self.heap, self.df, self.di, self.lst, self.lst_g, self.cvf, self.cvl,
                   self.exph, self.st, self.evf, self.evi, self.hp, self.wl, self.wh, self.wn,
                   self.tl, self.th)
        (self.nf, self.ni, self.heap, self.df, self.di, self.cvf, self.evf, self.evi,
         self.hp) = out[1:]
        return int(out[0])

    def stats(self) -> dict:
        """The search's counts: nodes expanded and pushed, circles whose departures were
        generated (lists), disks their scans met, exact segment tests, candidates certified
        blocked by the windows."""
        st = self.st
        return dict(expanded=int(st[_ST_EXP]), pushed=int(st[_ST_PUSH]),
                    lists=int(st[_ST_LISTS]), scanned=int(st[_ST_DISKS]),
                    tests=int(st[_ST_TESTS]), certified=int(st[_ST_CERT]))

    def path(self, idx: Index):
        """After :data:`FOUND`: the path's exact length [m], the circles it goes round (positions
        in the disks as given), the sense on each (0 counter-clockwise, 1 clockwise) and the
        angles where it arrives on and leaves each [rad]."""
        nf, ni = self.nf, self.ni
        chain = []
        u = int(self.st[_ST_GOAL])
        while u >= 0:
            chain.append(u)
            u = int(ni[u, _NP])
        chain.reverse()  # start, circle nodes..., goal
        mid = chain[1:-1]
        circles = idx.order[np.array([ni[u, _NC] for u in mid], dtype=np.int64)]
        senses = np.array([ni[u, _NS] for u in mid], dtype=np.int64)
        arrive = np.array([nf[u, _NA] for u in mid], dtype=float)
        leave = np.array([nf[v, _ND] for v in chain[2:]], dtype=float)
        return float(nf[chain[-1], _NG]), circles, senses, arrive, leave

    def departures(self, idx: Index, src: int, gbase: float, P, stamp) -> dict:
        """The free departures the kernel generates for the circle ``src`` (a kernel position;
        ``n`` the start) reached at cost ``gbase``, as :func:`.tangent.departures` returns
        them."""
        out = _build_list(src, gbase, P, idx.Q, idx.cx, idx.cy, idx.r, idx.lim, idx.lim2,
                          idx.cen_start, idx.cen_idx, idx.reg_start, idx.reg_idx, stamp,
                          self.df, self.di, self.lst, self.lst_g, self.st, self.evf, self.evi,
                          self.hp, self.wl, self.wh, self.wn, self.tl, self.th)
        df, di = out[0], out[1]
        first, count = self.lst[src]
        rows = slice(first, first + count)
        j = di[rows, _DJ]
        target = np.where(j >= 0, idx.order[np.maximum(j, 0)], j)
        return dict(target=target, sense=di[rows, _DS].copy(), angle=df[rows, _DA].copy(),
                    target_sense=di[rows, _DS2].copy(), target_angle=df[rows, _DB].copy(),
                    length=df[rows, _DL].copy(), certified=int(self.st[_ST_CERT]),
                    tests=int(self.st[_ST_TESTS]))
