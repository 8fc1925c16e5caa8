"""The result of a planner, in the manner of scipy's OptimizeResult: a path, a status that
callers branch on, and a message for the user (which no caller parses)."""

from __future__ import annotations

from dataclasses import dataclass, field
from enum import Enum

import numpy as np


class PlanStatus(Enum):
    """How a planner ended (:attr:`PlanResult.status`)."""

    #: A collision-free path from start to goal.
    FOUND = "found"
    #: No path within the planner's budget of samples or rounds (or its bound).
    NO_PATH = "no_path"
    #: Restricted airspace walls the goal in (or the start): no path exists.
    WALLED_IN = "walled_in"
    #: In this wind no heading that makes headway leads round the restricted airspace.
    NO_HEADWAY = "no_headway"
    #: The planner gave up at its time limit.
    TIME_LIMIT = "time_limit"
    #: The planner would need more memory than its limit.
    MEMORY_LIMIT = "memory_limit"
    #: The start or the goal lies inside restricted airspace.
    END_INSIDE = "end_inside"


#: The one sentence of each status that has one; the other statuses' messages give the
#: planner's own figures (samples, seconds, bytes, the obstacle's name).
MESSAGES = {
    PlanStatus.WALLED_IN: "the goal cannot be reached: restricted airspace walls it in (or walls "
                          "in the start)",
    PlanStatus.NO_HEADWAY: "the goal cannot be reached: in this wind no heading that makes "
                           "headway leads to it round the restricted airspace",
}
WALLED_IN = MESSAGES[PlanStatus.WALLED_IN]
NO_HEADWAY = MESSAGES[PlanStatus.NO_HEADWAY]


@dataclass(frozen=True)
class PlanResult:
    """A planned path and how it was found.

    Attributes
    ----------
    success : bool
        True when a collision-free path from start to goal was found.
    message : str
        A sentence for the user (callers branch on :attr:`status`, never on this).
    planner : str
        ``"rrt_star"``, ``"informed_rrt_star"`` or ``"visibility"``.
    waypoints : ndarray, shape (k, 2)
        The path, start first and goal last [m]; arcs of the exact planner are sampled into
        short segments that stay outside the disks.
    length : float
        Length of the polyline through ``waypoints`` [m].
    cost : float
        Sum of the edge costs along the path (USD for the DOC edge cost, metres for length).
    optimal_length : float or None
        For the exact planner, the length of the true shortest path (arcs as arcs) [m].
    samples : int
        Samples drawn (sampling planners).
    tree_size : int
        Nodes in the tree (sampling planners) or the visibility graph (exact planner).
    planning_time : float
        Wall time spent planning [s].
    history : ndarray, shape (m, 3)
        ``(samples, best cost, elapsed seconds)`` after each batch of samples; the best cost
        is ``inf`` before a path exists.
    tree : ndarray, shape (n, 2, 2)
        The tree's edges, for plots (empty for the exact planner).
    tree_nodes : ndarray, shape (n, 2)
        The tree's nodes [m], the start first (sampling planners; empty otherwise).
    tree_parent : ndarray of int, shape (n,)
        Each node's parent in ``tree_nodes`` (-1 for the start).
    tree_cost : ndarray, shape (n,)
        Each node's cost from the start along the tree (units of ``cost``).
    obstacles_considered : int
        Obstacles the exact planner took into account (its relaxation's set: the work
        follows the route, not the city), 0 for the sampling planners.
    status : PlanStatus
        How the planner ended; by default :attr:`PlanStatus.FOUND` with a path and
        :attr:`PlanStatus.NO_PATH` without.
    """

    success: bool
    message: str
    planner: str
    waypoints: np.ndarray = field(repr=False)
    length: float = float("inf")
    cost: float = float("inf")
    optimal_length: float | None = None
    samples: int = 0
    tree_size: int = 0
    planning_time: float = 0.0
    history: np.ndarray = field(default_factory=lambda: np.empty((0, 3)), repr=False)
    tree: np.ndarray = field(default_factory=lambda: np.empty((0, 2, 2)), repr=False)
    tree_nodes: np.ndarray = field(default_factory=lambda: np.empty((0, 2)), repr=False)
    tree_parent: np.ndarray = field(default_factory=lambda: np.empty(0, dtype=np.int64),
                                    repr=False)
    tree_cost: np.ndarray = field(default_factory=lambda: np.empty(0), repr=False)
    obstacles_considered: int = 0
    status: PlanStatus | None = None

    def __post_init__(self):
        if self.status is None:
            object.__setattr__(self, "status",
                               PlanStatus.FOUND if self.success else PlanStatus.NO_PATH)
