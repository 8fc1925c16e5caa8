"""The exact planners, and which one plans.

Among disks, the tangent graph: solved on a growing relaxation of the city (:mod:`.disks`,
any cost per metre that depends on the heading only), or, for lengths in large cities, by the
compiled A* over lazily generated tangents (:mod:`.tangent`, kernels in
:mod:`._tangent_numba`). Among polygons, Polyanya on a navigation mesh of the route
(:mod:`.mesh`, :mod:`.polyanya`) for a cost per metre, or the visibility graph over convex
vertices for a uniform wind's convex directed cost (:mod:`.polygons_wind`). The choice among
disks is :func:`visibility_path`'s, under :data:`EXACT_KERNEL`.
"""

from __future__ import annotations

import dataclasses
import math
import time

import numpy as np

from ..obstacles.disks import Disks
from ..result import PlanResult
from .disks import NEAR_SLACK, relaxation_path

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
        (:class:`~..sampling.rrt.LengthCost`); or a heading-dependent cost with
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
