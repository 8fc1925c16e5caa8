"""The exact shortest path among disks for a cost proportional to length, as an A* over the
tangent graph of *all* the city's disks with its edges generated lazily: the search driver of
the compiled kernels of :mod:`._tangent_numba` (which describes the graph, the search, the
departures and the bound). The work follows the route, not the city.

:func:`tangent_search` starts with the bound ``U`` the straight line times ``1 +
initial_slack``; if that finds nothing it may ask :func:`.disks.separated` whether the goal is
walled in, then widens ``U`` (the excess four times larger) and searches again, and past a bound
where nothing is left out searches unbounded, where an exhausted open list means that the goal
cannot be reached. The search runs in slices of :data:`SLICE` expansions, so that it keeps a
time limit. Without numba this module imports and the planner raises. Lengths only: the
heading-dependent costs of the relaxation (:mod:`.disks`) are not implemented here.
"""

from __future__ import annotations

import math
import time
import weakref
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..constants import TWO_PI
from ..obstacles.disks import Disks
from ..paths import path_length
from ..result import WALLED_IN, PlanResult, PlanStatus
from ._tangent_numba import AVAILABLE, FOUND, SLICED, Index, State
from .arcs import waypoints

#: Expansions per kernel call (between time checks).
SLICE = 4096

_INDEXES: weakref.WeakKeyDictionary = weakref.WeakKeyDictionary()


def _index(disks: Disks) -> Index:
    """The kernels' :class:`~._tangent_numba.Index` of these disks, built once per set."""
    idx = _INDEXES.get(disks)
    if idx is None:
        idx = _INDEXES[disks] = Index(disks.centers, disks.radii)
    return idx


@dataclass
class TangentPath:
    """The exact path as the kernel found it.

    Attributes
    ----------
    success : bool
        Whether a path was found.
    length : float
        Its exact length (arcs as arcs) [m]; inf without a path.
    circles, senses : ndarray of int
        The circles it goes round, in order (positions in the disks), and the sense on each
        (0 counter-clockwise, 1 clockwise).
    arrive, leave : ndarray
        Angles [rad] where it arrives on and leaves each circle (the arc runs from ``arrive``
        to ``leave`` in the circle's sense).
    expanded, pushed, lists, scanned, tests, certified, rounds : int
        Nodes expanded, nodes pushed, circles whose departures were generated (lists made),
        disks met by their scans, exact segment tests, candidate segments certified blocked
        by the windows, bound rounds (the counts are those of the last round).
    bound : float
        The last bound on the length [m] (inf: unbounded).
    timed_out : bool
        Whether the time limit stopped the search.
    message : str
        Why there is no path (empty with one).
    status : PlanStatus
        How the search ended (every failure gives its own).
    """

    success: bool
    length: float
    circles: np.ndarray
    senses: np.ndarray
    arrive: np.ndarray
    leave: np.ndarray
    expanded: int = 0
    pushed: int = 0
    lists: int = 0
    scanned: int = 0
    tests: int = 0
    certified: int = 0
    rounds: int = 0
    bound: float = math.inf
    timed_out: bool = False
    message: str = ""
    status: PlanStatus = PlanStatus.FOUND

    def points(self, start, goal, disks: Disks):
        """The path's nodes and steps in the form of :func:`.arcs.waypoints`."""
        xy = [np.asarray(start, dtype=float)]
        steps: list[tuple] = []
        for c, s, a, b in zip(self.circles, self.senses, self.arrive, self.leave):
            center, rad = disks.centers[c], float(disks.radii[c])
            p = center + rad * np.array([math.cos(a), math.sin(a)])
            q = center + rad * np.array([math.cos(b), math.sin(b)])
            xy.append(p)
            steps.append(("segment",))
            width = (b - a) % TWO_PI if s == 0 else (a - b) % TWO_PI
            if width > 0:
                xy.append(q)
                start_angle = a if s == 0 else b
                steps.append(("arc", int(c), float(start_angle), float(width), s == 0))
        xy.append(np.asarray(goal, dtype=float))
        steps.append(("segment",))
        points = np.array(xy)
        return steps, (list(range(len(points))), points, len(points))


def departures(start, goal, disks: Disks, circle, *, bound: float = math.inf,
               cost: float = 0.0):
    """The free departures the kernel generates for ``circle`` (a position in ``disks``; -1:
    the start's tangents) with the given bound, for a circle reached at ``cost`` or more
    (what the search prunes with), for inspection and tests.

    Returns a dict of arrays: ``target`` (positions in ``disks``; -2 the goal), ``sense``
    (on the circle; 0 counter-clockwise, 1 clockwise), ``angle`` (contact angle on the
    circle, 0 for the start), ``target_sense``, ``target_angle`` and ``length``.
    """
    s = np.asarray(start, dtype=float).reshape(2)
    g = np.asarray(goal, dtype=float).reshape(2)
    idx = _index(disks)
    rank = np.empty(idx.n, np.int64)
    rank[idx.order] = np.arange(idx.n)
    src = idx.n if circle < 0 else int(rank[circle])
    gbase = 0.0 if circle < 0 else float(cost)
    return State(idx.n).departures(idx, src, gbase, idx.params(s, g, float(bound)),
                                   idx.stamps())


def tangent_search(start, goal, disks: Disks, *, initial_slack: float = 3e-3,
                   time_limit: float | None = None, bound: float | None = None,
                   check_separation: bool = True) -> TangentPath:
    """The exact shortest path from ``start`` to ``goal`` among ``disks`` (see the module's
    docstring), as a :class:`TangentPath`.

    Parameters
    ----------
    start, goal : array_like, shape (2,)
        End points [m], outside every disk (on a circle is outside).
    disks : Disks
        Blocking disks.
    initial_slack : float
        The first bound is the straight line times ``1 + initial_slack``; a search that finds
        nothing within it is repeated with the excess over the straight line four times
        larger, and unbounded once the bound would leave nothing out.
    time_limit : float, optional
        Give up after this many seconds [s] (``timed_out``), checked every :data:`SLICE`
        expansions.
    bound : float, optional
        Search with this bound only [m] (inf: unbounded), instead of the widening rounds.
    check_separation : bool
        When a bounded round finds nothing, ask :func:`.disks.separated` whether the disks
        wall the goal in (the start) before widening: cheap, where the unbounded search would
        explore everything the start can reach. False leaves it to the search.
    """
    if not AVAILABLE:  # pragma: no cover
        raise RuntimeError("the compiled tangent planner needs numba")
    t0 = time.perf_counter()
    s = np.asarray(start, dtype=float).reshape(2)
    g = np.asarray(goal, dtype=float).reshape(2)
    direct = math.hypot(*(g - s))
    empty_i = np.empty(0, np.int64)
    empty_f = np.empty(0)
    if len(disks) == 0:
        return TangentPath(True, direct, empty_i, empty_i, empty_f, empty_f)
    idx = _index(disks)
    stamp = idx.stamps()
    P = idx.params(s, g, math.inf)
    for name, p in (("start", s), ("goal", g)):
        if idx.blocked(p, p, P, stamp):
            return TangentPath(False, math.inf, empty_i, empty_i, empty_f, empty_f,
                               message=f"the {name} lies inside restricted airspace",
                               status=PlanStatus.END_INSIDE)
    if not idx.blocked(s, g, P, stamp):
        return TangentPath(True, direct, empty_i, empty_i, empty_f, empty_f)
    on_s, ang_s = idx.on_circles(s)
    lo = np.minimum((np.c_[idx.cx, idx.cy] - idx.r[:, None]).min(axis=0), np.minimum(s, g))
    hi = np.maximum((np.c_[idx.cx, idx.cy] + idx.r[:, None]).max(axis=0), np.maximum(s, g))
    complete = direct + 3.0 * math.hypot(*(hi - lo)) + 10.0 * idx.rmax
    if bound is not None:
        ub = float(bound)
    else:
        ub = direct * (1.0 + initial_slack) + 1e-9 * (1.0 + direct)
    rounds = 0
    while True:
        rounds += 1
        if ub > complete:
            ub = math.inf
        P = idx.params(s, g, ub)
        state = State(idx.n)
        state.push(idx.n, 0, 0.0, 0.0, direct, -1)
        for c, a in zip(on_s, ang_s):
            for sense in (0, 1):
                state.push(int(c), sense, float(a), 0.0, direct, 0)
        timed_out = False
        while True:
            status = state.run(idx, P, stamp, SLICE)
            if status != SLICED:
                break
            if time_limit is not None and time.perf_counter() - t0 > time_limit:
                timed_out = True
                break
        stats: dict[str, Any] = dict(state.stats(), rounds=rounds, bound=ub)
        if status == FOUND:
            length, circles, senses, arrive, leave = state.path(idx)
            return TangentPath(True, length, circles, senses, arrive, leave, **stats)
        if timed_out:
            return TangentPath(False, math.inf, empty_i, empty_i, empty_f, empty_f,
                               timed_out=True, message=f"the exact planner gave up after "
                               f"{time_limit:g} s (planner.time_limit)",
                               status=PlanStatus.TIME_LIMIT, **stats)
        if ub == math.inf or bound is not None:
            walled = ub == math.inf
            return TangentPath(False, math.inf, empty_i, empty_i, empty_f, empty_f,
                               message=WALLED_IN if walled else "no path within the bound",
                               status=PlanStatus.WALLED_IN if walled else PlanStatus.NO_PATH,
                               **stats)
        if check_separation:
            from .disks import separated

            check_separation = False
            if separated(s, g, disks):
                stats["bound"] = math.inf
                return TangentPath(False, math.inf, empty_i, empty_i, empty_f, empty_f,
                                   message=WALLED_IN, status=PlanStatus.WALLED_IN, **stats)
        ub = direct + 4.0 * (ub - direct)


def tangent_path(start, goal, disks: Disks, *, arc_step: float = math.radians(1.0),
                 initial_slack: float = 3e-3, time_limit: float | None = None,
                 check_separation: bool = True) -> PlanResult:
    """The exact shortest path among disks (:func:`tangent_search`, whose parameters these
    are) as a :class:`~..result.PlanResult`, as the relaxation (:func:`.disks.relaxation_path`)
    returns it: ``optimal_length`` exact (arcs as arcs), ``waypoints`` with the arcs sampled by
    circumscribed polylines (:func:`.arcs.waypoints`, ``arc_step`` the largest angle of one of
    their segments [rad]), ``tree_size`` the nodes pushed, ``obstacles_considered`` the circles
    whose departures were generated."""
    t0 = time.perf_counter()
    s = np.asarray(start, dtype=float).reshape(2)
    g = np.asarray(goal, dtype=float).reshape(2)
    res = tangent_search(s, g, disks, initial_slack=initial_slack, time_limit=time_limit,
                         check_separation=check_separation)
    if not res.success:
        return PlanResult(False, res.message, "tangent", np.empty((0, 2)),
                          planning_time=time.perf_counter() - t0, obstacles_considered=res.lists,
                          status=res.status)
    if len(res.circles) == 0:
        wp = np.array([s, g])
        return PlanResult(True, "the straight line is free", "tangent", wp, res.length,
                          res.length, res.length, tree_size=2,
                          planning_time=time.perf_counter() - t0)
    steps, nodes = res.points(s, g, disks)
    wp = waypoints(steps, nodes, disks, arc_step)
    return PlanResult(True, f"exact shortest path ({res.expanded} nodes expanded, "
                      f"{res.lists} circles' tangents generated, {res.rounds} bound rounds)",
                      "tangent", wp, path_length(wp), res.length, res.length,
                      tree_size=res.pushed, planning_time=time.perf_counter() - t0,
                      obstacles_considered=res.lists)
