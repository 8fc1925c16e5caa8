"""The exact planners, and which one plans: one table of obstacles x cost -> planner
(:data:`PLANNERS`, asked by :func:`exact_path` and :func:`walled_in`).

Among disks, the tangent graph: solved on a growing relaxation of the city (:mod:`.disks`,
any cost per metre that depends on the heading only), or, for lengths in large cities, by the
compiled A* over lazily generated tangents (:mod:`.tangent`, kernels in
:mod:`._tangent_numba`); the choice is :func:`visibility_path`'s, under :data:`EXACT_KERNEL`.
Among polygons, Polyanya on a navigation mesh of the route (:mod:`.mesh`, :mod:`.polyanya`) for
the shortest path, or the visibility graph over convex vertices for a uniform wind's convex
directed cost (:mod:`.polygons_wind`). An obstacle type without an entry has no exact planner
(the sampling planners take any :class:`~..obstacles.base.Obstacles`).
"""

from __future__ import annotations

import dataclasses
import math
import time
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from ..costs import EdgeCost
from ..obstacles.base import Obstacles
from ..obstacles.disks import Disks
from ..obstacles.polygons import Polygons
from ..result import PlanResult, PlanStatus
from .disks import NEAR_SLACK, relaxation_path, separated

#: The exact planner among disks for lengths: ``"auto"`` (the compiled lazy tangent-graph A*
#: of :mod:`.tangent` when numba is installed and the city has at least
#: :data:`KERNEL_MIN_DISKS` blocking disks, else the relaxation of :mod:`.disks`),
#: ``"compiled"`` or ``"relaxation"``. A cost that depends on the heading (wind) always takes
#: the relaxation.
EXACT_KERNEL = "auto"
#: Blocking disks from which ``"auto"`` takes the compiled planner: below, the relaxation
#: plans in well under a second, less than a new process needs to load the compiled code.
KERNEL_MIN_DISKS = 30_000


def visibility_path(start, goal, disks: Disks, *, edge_cost=None, arc_step=math.radians(1.0),
                    initial_slack=3e-3, memory_limit: float | None = None,
                    check_separation: bool = True, complete: bool = False,
                    margin: float | None = None, time_limit: float | None = None,
                    near_slack: float = NEAR_SLACK) -> PlanResult:
    """Exact minimum-cost path from ``start`` to ``goal`` among ``disks``: the relaxation of
    :mod:`.disks`, or for lengths in a large city the compiled tangent graph of
    :mod:`.tangent` (see :data:`EXACT_KERNEL`).

    Parameters
    ----------
    start, goal : array_like, shape (2,)
        End points [m]; they must lie outside every disk (on a circle is outside).
    disks : Disks
        Blocking disks.
    edge_cost : EdgeCost, optional
        None for lengths; a cost proportional to length with the attribute ``per_metre``
        (:class:`~..costs.LengthCost`); or a heading-dependent cost with
        ``per_metre_at(heading)`` and ``per_metre`` (the smallest over headings), such as
        :class:`~..wind.HeadingCost`: then the graph is directed and the path is the exact
        minimum-cost one where that cost is convex in the displacement.
    arc_step : float
        Largest angle subtended by one segment of a sampled arc [rad].
    initial_slack : float
        The first pruning bound is the straight line's cost times ``1 + initial_slack``.
    memory_limit : float, optional
        Bytes the planner may use; it stops with a message (``success`` False) before it
        would need more.
    check_separation : bool
        Run :func:`.disks.separated` first (a caller that already did may skip it).
    complete : bool
        No ellipse pruning (every disk of the relaxation in the graph), as the walled-in test
        needs.
    margin : float, optional
        Disks within this distance [m] of a path are added to the relaxation with the ones it
        enters (fewer rounds, more disks); by default a twentieth of the largest radius.
    time_limit : float, optional
        Give up (``success`` False) when a relaxation round starts past this many seconds [s].
    near_slack : float
        Each round also tests the graph's segments on paths at most this fraction dearer than
        its optimum against the city (:data:`.disks.NEAR_SLACK`); 0 tests the round's path
        only.

    Returns
    -------
    PlanResult
        ``optimal_length`` is the exact length, ``cost`` the exact cost (arcs as arcs);
        ``length`` is that of the sampled waypoints; ``obstacles_considered`` the number of
        disks the relaxation took into account.
    """
    def compiled(s, g, costs, t0):
        if not _use_kernel(disks, costs, complete):
            return None
        return _kernel_path(s, g, disks, costs, arc_step, initial_slack, time_limit, t0)

    return relaxation_path(start, goal, disks, edge_cost=edge_cost, arc_step=arc_step,
                           initial_slack=initial_slack, memory_limit=memory_limit,
                           check_separation=check_separation, complete=complete,
                           margin=margin, time_limit=time_limit, near_slack=near_slack,
                           compiled=compiled)


def _use_kernel(disks: Disks, costs, complete: bool) -> bool:
    """Whether the compiled lazy tangent-graph A* (:mod:`.tangent`) plans instead of the
    relaxation: under :data:`EXACT_KERNEL`, for lengths (no directed cost), with numba
    installed, and under ``"auto"`` for cities of :data:`KERNEL_MIN_DISKS` blocking disks or
    more (below, the relaxation takes less than loading the compiled code in a new process)."""
    if EXACT_KERNEL not in ("auto", "compiled", "relaxation"):
        raise ValueError(f"EXACT_KERNEL: expected 'auto', 'compiled' or 'relaxation', not "
                         f"{EXACT_KERNEL!r}")
    if EXACT_KERNEL == "relaxation" or costs.directed or complete:
        return False
    if EXACT_KERNEL == "auto" and len(disks) < KERNEL_MIN_DISKS:
        return False
    from . import _tangent_numba

    return _tangent_numba.AVAILABLE


def _kernel_path(s, g, disks: Disks, costs, arc_step, initial_slack, time_limit,
                 t0) -> PlanResult:
    """:func:`.tangent.tangent_path` as :func:`visibility_path` reports it. With a time
    limit, the compiled code is loaded first (a one-disk query: about 0.4 s in a new process,
    its first compile 25-35 s), which is start-up, not the search's time."""
    from . import tangent

    if time_limit is not None:
        time_limit -= time.perf_counter() - t0  # the walled-in test counts, the load not
        tangent.tangent_search(np.array([-2.0, 0.0]), np.array([2.0, 0.0]),
                               Disks(np.zeros((1, 2)), np.ones(1), np.arange(1)))
    found = tangent.tangent_path(s, g, disks, arc_step=arc_step, initial_slack=initial_slack,
                                 time_limit=time_limit)
    elapsed = time.perf_counter() - t0
    if not found.success:
        return dataclasses.replace(found, planner="visibility", planning_time=elapsed)
    length = float(found.optimal_length if found.optimal_length is not None else found.length)
    return dataclasses.replace(found, planner="visibility", planning_time=elapsed,
                               cost=costs.total(length, length))


# --------------------------------------------------------------------------- the table


def _disk_planner(start, goal, disks, edge_cost, memory_limit, check_separation, time_limit):
    return visibility_path(start, goal, disks, edge_cost=edge_cost, memory_limit=memory_limit,
                           check_separation=check_separation, time_limit=time_limit)


def _mesh_planner(start, goal, polygons, edge_cost, memory_limit, check_separation,
                  time_limit):
    """The shortest path (Polyanya on a mesh of the route's ellipse), costed afterwards."""
    from .mesh import route_mesh_path

    return route_mesh_path(start, goal, polygons, time_limit=time_limit,
                           memory_limit=memory_limit)


def _directed_polygon_planner(start, goal, polygons, edge_cost, memory_limit,
                              check_separation, time_limit):
    """A directed cost: the visibility graph over convex vertices, relaxed round by round."""
    from .polygons_wind import polygon_visibility_path

    return polygon_visibility_path(start, goal, polygons, time_limit=time_limit,
                                   edge_cost=edge_cost)


def _separated(start, goal, disks, memory_limit) -> bool:
    return separated(start, goal, disks, memory_limit=memory_limit)


@dataclass(frozen=True)
class ExactPlanner:
    """An entry of :data:`PLANNERS`.

    Attributes
    ----------
    plan : callable
        ``plan(start, goal, obstacles, edge_cost, memory_limit, check_separation,
        time_limit)`` -> :class:`~..result.PlanResult`.
    minimizes_cost : bool
        It minimizes the edge cost it is given; else it plans the shortest path, which is then
        costed.
    names_time_limit : bool
        Its time-limit message names ``planner.time_limit`` (else :func:`exact_path` adds it).
    walled_in : callable or None
        ``walled_in(start, goal, obstacles, memory_limit)`` -> bool, a test whether
        restricted airspace walls the goal in (or the start) that is cheap enough to run
        before any planner; None where the planner finds out itself.
    """

    plan: Callable[..., PlanResult]
    minimizes_cost: bool
    names_time_limit: bool
    walled_in: Callable[..., bool] | None = None


def directed(edge_cost: EdgeCost | None) -> bool:
    """Whether a cost is directed for the exact planners: it depends on the heading alone and
    is convex in the displacement (a uniform wind that the aircraft beats everywhere), so that
    a graph of straight segments holds its optimum."""
    return edge_cost is not None and edge_cost.by_heading and edge_cost.convex


#: The exact planner for each kind of obstacles, for a cost that is :func:`directed` (True) or
#: not (False).
PLANNERS: dict[tuple[type, bool], ExactPlanner] = {
    (Disks, False): ExactPlanner(_disk_planner, True, True, _separated),
    (Disks, True): ExactPlanner(_disk_planner, True, True, _separated),
    (Polygons, False): ExactPlanner(_mesh_planner, False, False),
    (Polygons, True): ExactPlanner(_directed_polygon_planner, True, False),
}


def _entry(obstacles: Obstacles, edge_cost: EdgeCost | None) -> ExactPlanner | None:
    for kind in type(obstacles).__mro__:
        entry = PLANNERS.get((kind, directed(edge_cost)))
        if entry is not None:
            return entry
    return None


def exact_planner(obstacles: Obstacles, edge_cost: EdgeCost | None = None) -> ExactPlanner:
    """The entry of :data:`PLANNERS` for these obstacles and this cost.

    Raises
    ------
    TypeError
        For obstacles no exact planner takes.
    """
    entry = _entry(obstacles, edge_cost)
    if entry is None:
        raise TypeError(f"no exact planner for {type(obstacles).__name__}")
    return entry


def exact_path(start, goal, obstacles: Obstacles, edge_cost: EdgeCost | None = None,
               memory_limit: float | None = None, check_separation: bool = True,
               time_limit: float | None = None) -> PlanResult:
    """The exact path for these obstacles and this cost (the planner of :data:`PLANNERS`):
    the tangent graph among disks, which takes any cost by heading (directed, exact where
    it is convex); among polygons Polyanya on a navigation mesh for the shortest path, the
    visibility graph over convex vertices for a directed cost. ``time_limit`` [s] bounds the
    search (not the mesh build). A shortest path is costed with ``edge_cost`` when given."""
    entry = exact_planner(obstacles, edge_cost)
    result = entry.plan(start, goal, obstacles, edge_cost, memory_limit, check_separation,
                        time_limit)
    if result.status is PlanStatus.TIME_LIMIT and not entry.names_time_limit:
        result = dataclasses.replace(result, message=result.message + " (planner.time_limit)")
    if edge_cost is not None and not entry.minimizes_cost and result.success:
        wp = result.waypoints
        result = dataclasses.replace(result, cost=float(np.sum(edge_cost(wp[:-1], wp[1:]))))
    return result


def walled_in(start, goal, obstacles: Obstacles, memory_limit: float | None = None
              ) -> bool | None:
    """Whether restricted airspace walls the goal in (or the start), by the test of the
    obstacles' entry in :data:`PLANNERS`; None where there is none to run up front (their
    exact planner finds out itself, and the sampling planners run out of budget). May raise
    MemoryError."""
    entry = _entry(obstacles, None)
    if entry is None or entry.walled_in is None:
        return None
    return entry.walled_in(start, goal, obstacles, memory_limit)
