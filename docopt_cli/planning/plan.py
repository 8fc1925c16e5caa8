"""A minimum-DOC route through a city: plan the path, then the optimal airspeed along it.

Without wind the DOC of the optimal cruise grows with the distance flown, so the minimum-DOC
path is the shortest one; the planners still minimize an edge cost (DOC in USD, at the rate of
the optimal cruise over the straight-line distance, through :func:`solve_cruise`), so that a
direction-dependent cost can replace it later. The reported DOC is the cruise solver's for the
flown path length.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np

from ..cruise import CruiseSolution, solve_cruise
from ..model import Aircraft, Costs, CruiseMission, CruiseProblem, UniformWind, WindField
from .cities import City, PolygonCity
from .costs import LengthCost
from .exact import exact_path, exact_planner, walled_in
from .obstacles.base import Obstacles
from .result import WALLED_IN, PlanResult, PlanStatus
from .sampling.rrt import rrt_star
from .wind import FieldCost, HeadingCost

ALGORITHMS = ("rrt_star", "informed_rrt_star", "visibility")


@dataclass(frozen=True)
class PlannerSettings:
    """How to plan (see :func:`docopt_cli.planning.sampling.rrt.rrt_star` for the sampling
    options)."""

    algorithm: str = "rrt_star"
    samples: int = 1000
    time_limit: float | None = None
    sampling: str = "gaussian"
    seed: int | None = 0
    shortcut: bool = False
    reference: bool = False
    steer: float | None = None
    sigma: float | None = None
    rewire_factor: float = 1.1
    memory_limit: float | None = None  # [bytes]; None: default_memory_limit()

    def __post_init__(self):
        from ..checks import boolean, choice, integer, optional_number

        choice(self.algorithm, "settings.algorithm", ALGORITHMS)
        integer(self.samples, "settings.samples", ge=1)
        optional_number(self.time_limit, "settings.time_limit", gt=0)
        choice(self.sampling, "settings.sampling", ("gaussian", "uniform"))
        if self.seed is not None:
            integer(self.seed, "settings.seed", ge=0)
        boolean(self.shortcut, "settings.shortcut")
        boolean(self.reference, "settings.reference")
        optional_number(self.steer, "settings.steer", gt=0)
        optional_number(self.sigma, "settings.sigma", gt=0)
        optional_number(self.rewire_factor, "settings.rewire_factor", gt=0)
        optional_number(self.memory_limit, "settings.memory_limit", gt=0)


#: Share of the machine's available memory that the planners may use by default.
MEMORY_SHARE = 0.5


def default_memory_limit() -> float:
    """The planners' default memory limit [bytes]: :data:`MEMORY_SHARE` of the memory
    available now (``MemAvailable`` of ``/proc/meminfo``), or of the physical memory where
    that cannot be read (``os.sysconf``), or 4 GB."""
    import os

    try:
        with open("/proc/meminfo") as f:
            for line in f:
                if line.startswith("MemAvailable:"):
                    return MEMORY_SHARE * float(line.split()[1]) * 1024.0
    except OSError:
        pass
    try:
        return MEMORY_SHARE * float(os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES"))
    except (ValueError, OSError, AttributeError):
        return 4e9


class PlanningError(Exception):
    """A route that cannot be planned: start or goal in restricted airspace, walled in, no path
    within the budget, or no cruise optimum on the leg (an empty flight envelope, free energy).

    Attributes
    ----------
    status : str
        ``"no_path"`` for the planner's failures, else the cruise solver's status.
    """

    def __init__(self, message: str, status: str = "no_path"):
        super().__init__(message)
        self.status = status


@dataclass(frozen=True)
class RoutePlan:
    """The planned path, the optimal cruise along it, and the exact reference if asked for."""

    path: PlanResult
    cruise: CruiseSolution
    problem: CruiseProblem
    straight_line: float
    disks: Obstacles
    reference: PlanResult | None
    doc_per_metre: float
    city: City | PolygonCity | None = None
    clearance: float = 0.0
    wind: UniformWind | WindField | None = None
    notes: tuple[str, ...] = ()
    still_air_route_doc: float | None = None

    @property
    def xy(self) -> np.ndarray:
        """Position of each profile sample along the path [m], shape (n, 2)."""
        return along_path(self.path.waypoints, self.cruise.distance)


def along_path(waypoints, distance) -> np.ndarray:
    """Points at the given distances along a polyline [m]."""
    w = np.asarray(waypoints, dtype=float)
    cum = np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(w, axis=0).T))])
    d = np.clip(np.asarray(distance, dtype=float), 0.0, cum[-1])
    return np.column_stack([np.interp(d, cum, w[:, 0]), np.interp(d, cum, w[:, 1])])


def run_planner(start, goal, disks: Obstacles, area, settings: PlannerSettings, edge_cost=None,
                progress=None, *, check_separation: bool = True,
                initial_path=None) -> PlanResult:
    """Run the chosen planner (no cruise solve). A planner that runs out of memory reports it
    (``success`` False) rather than raising. ``initial_path`` seeds the sampling planners'
    incumbent (see :func:`~.sampling.rrt.rrt_star`)."""
    limit = settings.memory_limit
    try:
        if settings.algorithm == "visibility":
            return exact_path(start, goal, disks, edge_cost, limit, check_separation,
                              time_limit=settings.time_limit)
        if settings.algorithm not in ALGORITHMS:
            raise ValueError(f"unknown planner algorithm {settings.algorithm!r}")
        return rrt_star(start, goal, disks, area, samples=settings.samples,
                        rng=np.random.default_rng(settings.seed), sampling=settings.sampling,
                        informed=settings.algorithm == "informed_rrt_star",
                        steer=settings.steer, rewire_factor=settings.rewire_factor,
                        sigma=settings.sigma, time_limit=settings.time_limit,
                        do_shortcut=settings.shortcut, edge_cost=edge_cost, progress=progress,
                        memory_limit=limit, initial_path=initial_path)
    except MemoryError:
        return PlanResult(False, f"{settings.algorithm} ran out of memory among {len(disks):,} "
                          "obstacles (lower planner.memory_limit, or plan a smaller area)",
                          settings.algorithm, np.empty((0, 2)), status=PlanStatus.MEMORY_LIMIT)


def plan_route(aircraft: Aircraft, costs: Costs, mission: CruiseMission, start, goal,
               city: City | PolygonCity,
               settings: PlannerSettings, *, clearance: float = 0.0, solver_options=None,
               progress=None, wind: UniformWind | WindField | None = None) -> RoutePlan:
    """Plan the minimum-DOC route from ``start`` to ``goal`` and solve the cruise along it.

    Parameters
    ----------
    aircraft, costs : Aircraft, Costs
        The aircraft and its costs.
    mission : CruiseMission
        The cruise conditions; its ``distance`` is replaced by the path's length.
    start, goal : array_like, shape (2,)
        End points in the city frame [m].
    city : City or PolygonCity
        The cylinders, or footprints and zones (possibly with cylinders).
    settings : PlannerSettings
        Planner and budget.
    clearance : float
        Added to the radius of every blocking cylinder [m].
    solver_options : dict, optional
        Keyword arguments of :func:`solve_cruise`.
    wind : UniformWind or WindField, optional
        A uniform wind over the city: edges then cost the DOC of flying them at their own
        heading (directed), and the cruise along the path flies each segment in its wind. Or a
        wind field: edges cost the integral of that along them, the exact planner is refused,
        and informed RRT* starts from the exact still-air route.

    Raises
    ------
    PlanningError
        Start or goal inside restricted airspace, goal walled in, or no path found.
    TypeError, ValueError
        For an argument of the wrong type or out of bounds, naming it
        (:mod:`docopt_cli.checks`).
    """
    from ..checks import (
        check_aircraft,
        check_city,
        check_costs,
        check_mission,
        instance,
        number,
    )
    from ..checks import point as checked_point  # "point" is a loop variable below

    check_aircraft(aircraft)
    check_costs(costs)
    check_mission(mission, distance=False)
    s, g = checked_point(start, "start"), checked_point(goal, "goal")
    check_city(city)
    instance(settings, "settings", PlannerSettings)
    number(clearance, "clearance", ge=0)
    if wind is not None:
        instance(wind, "wind", (UniformWind, WindField))
    instance(solver_options or {}, "solver_options", dict)
    solver_options = solver_options or {}
    altitude = mission.altitude if mission.altitude is not None else 0.0
    if settings.memory_limit is None:
        settings = dataclasses.replace(settings, memory_limit=default_memory_limit())
    for name, point in (("start", s), ("goal", g)):
        inside = city.containing(point, altitude, clearance)
        if inside is not None:
            raise PlanningError(f"mission.{name} {city.where(point)} lies in the restricted "
                                f"airspace of {inside}")
    if float(math.hypot(*(g - s))) == 0:
        raise PlanningError("mission.start and mission.goal are the same point")
    obstacles = city.blocking(altitude, clearance)
    try:
        walled = walled_in(s, g, obstacles, memory_limit=settings.memory_limit)
    except MemoryError:
        raise PlanningError(f"the walled-in test ran out of memory among {len(obstacles):,} "
                            "obstacles (lower planner.memory_limit)") from None
    if walled:
        raise PlanningError(WALLED_IN)
    return _plan_on(aircraft, costs, mission, s, g, city, obstacles,
                    city.area(s, g, obstacles), settings, clearance, solver_options, progress,
                    wind, list(city.notes), walled_in_checked=walled is not None)


def _plan_on(aircraft, costs, mission, s, g, city, disks, area, settings, clearance,
             solver_options, progress, wind, notes: list[str], *,
             walled_in_checked: bool) -> RoutePlan:
    """Plan among the blocking obstacles and solve the cruise along the path (the planners
    skip the walled-in test when ``plan_route`` ran it): the edge cost of the wind (a field,
    a uniform wind, or still air), the path, the exact reference, and the cruise along it."""
    check = not walled_in_checked
    straight = float(math.hypot(*(g - s)))
    leg, leg_solution = _straight_leg(aircraft, costs, mission, straight, solver_options)
    per_metre = leg_solution.doc_usd / straight
    edge_cost: LengthCost | HeadingCost | FieldCost = LengthCost(per_metre)
    initial_path = None
    calm_exact = None
    if isinstance(wind, WindField):
        edge_cost, calm_exact, initial_path, settings = _in_a_wind_field(
            leg, leg_solution, per_metre, wind, s, g, disks, area, settings, notes, check)
    elif wind is not None and wind.speed > 0:
        edge_cost = _in_a_uniform_wind(leg, leg_solution, wind, disks, settings, notes)
    path = run_planner(s, g, disks, area, settings, edge_cost, progress,
                       check_separation=check, initial_path=initial_path)
    if calm_exact is not None:
        path = dataclasses.replace(path, planning_time=path.planning_time
                                   + calm_exact.planning_time)
    reference = _reference(path, s, g, disks, area, settings, wind, notes, check)
    still_air_route_doc = None
    if isinstance(edge_cost, (HeadingCost, FieldCost)):
        flown = dataclasses.replace(mission, distance=path.length,
                                    wind=edge_cost.path_wind(path.waypoints))
        still_air_route_doc = _still_air_route_doc(
            aircraft, costs, mission, edge_cost, calm_exact, per_metre, s, g, disks, area,
            settings, solver_options, check)
    else:
        flown = dataclasses.replace(mission, distance=path.length)
    problem = CruiseProblem(aircraft, costs, flown)
    cruise = solve_cruise(problem, **solver_options)
    return RoutePlan(path, cruise, problem, straight, disks, reference, per_metre, city,
                     clearance, wind, tuple(notes), still_air_route_doc)


def _straight_leg(aircraft, costs, mission, straight, solver_options):
    """The optimal cruise over the straight line (its DOC rate is the edge cost per metre),
    as ``(problem, solution)``.

    Raises
    ------
    PlanningError
        When that cruise has no profile.
    """
    leg = CruiseProblem(aircraft, costs, dataclasses.replace(mission, distance=straight))
    leg_solution = solve_cruise(leg, **solver_options)
    if not leg_solution.has_profile:
        raise PlanningError(leg_solution.message, leg_solution.status.value)
    return leg, leg_solution


def _in_a_wind_field(leg, leg_solution, per_metre, wind, s, g, disks, area, settings,
                     notes: list[str], check: bool):
    """The edge cost in a wind field, and the exact still-air route planned first (informed
    RRT*'s first incumbent, and the comparison; its time counts in the planner's budget), as
    ``(edge_cost, calm_exact, initial_path, settings)`` with what is left of the budget."""
    if settings.algorithm == "visibility":
        raise PlanningError("the exact planner does not take a wind field: plan with "
                            "informed_rrt_star or rrt_star")
    edge_cost = FieldCost(leg, wind, float(leg_solution.weight[0]),
                          float(leg_solution.costate[0]))
    outside = [name for name, p in (("start", s), ("goal", g)) if not wind.covers(p)]
    if outside:
        notes.append(f"the wind field's grid does not cover the {' and the '.join(outside)}"
                     ": its edge values hold there")
    # The exact still-air route: informed RRT*'s first incumbent, and the comparison. Its
    # time counts in the planner's budget and its planning time.
    calm_exact = run_planner(s, g, disks, area, dataclasses.replace(
        settings, algorithm="visibility"), LengthCost(per_metre),
        check_separation=check)
    if settings.time_limit is not None:
        left = settings.time_limit - calm_exact.planning_time
        if left < 0.1 * settings.time_limit:
            notes.append(f"the exact still-air route took {calm_exact.planning_time:.2f} s "
                         f"of the {settings.time_limit:g} s budget: little or none was "
                         "left for sampling")
        settings = dataclasses.replace(settings, time_limit=max(left, 1e-3))
    flyable = calm_exact.success and bool(np.isfinite(np.sum(edge_cost(
        calm_exact.waypoints[:-1], calm_exact.waypoints[1:]))))
    initial_path = None
    if calm_exact.success and not flyable:
        notes.append("the exact still-air route cannot be flown in this wind field (no "
                     "airspeed makes headway on part of it)")
    if not calm_exact.success:
        notes.append(f"no exact still-air route ({calm_exact.message}): "
                     f"{settings.algorithm} samples from scratch, and there is no "
                     "still-air route to compare with")
    elif settings.algorithm == "informed_rrt_star" and flyable:
        initial_path = calm_exact.waypoints
        notes.append("in a wind field informed RRT* starts from the exact still-air route "
                     "(costed in the field) and keeps it unless it finds a cheaper one; no "
                     "planner's path is proven optimal")
    else:
        notes.append("in a wind field no planner's path is proven optimal (rrt_star "
                     "samples from scratch; informed_rrt_star would start from the exact "
                     "still-air route)")
    return edge_cost, calm_exact, initial_path, settings


def _in_a_uniform_wind(leg, leg_solution, wind, disks, settings, notes: list[str]):
    """The edge cost in a uniform wind, by heading, with notes on what it does to the
    planners' optimality."""
    edge_cost = HeadingCost(leg, wind, float(leg_solution.weight[0]),
                            float(leg_solution.costate[0]))
    if not edge_cost.convex:
        notes.append("in this wind the cost per metre is not a convex function of the "
                     "displacement (the wind is strong against the airspeed): straight "
                     "segments may not be optimal between obstacles, and no planner's "
                     "path is proven optimal")
    if settings.algorithm == "visibility" \
            and not exact_planner(disks, edge_cost).minimizes_cost:
        notes.append("the exact planner among polygons takes the wind only where its cost "
                     "is convex: its path is the still-air shortest path, costed and "
                     "flown in this wind")
    return edge_cost


def _reference(path, s, g, disks, area, settings, wind, notes: list[str], check: bool):
    """The exact reference of ``settings.reference`` (the path itself for the exact planner),
    or None.

    Raises
    ------
    PlanningError
        When the path was not found (with the reference's message when it failed too).
    """
    reference = None
    if settings.reference and isinstance(wind, WindField):
        notes.append("no exact reference in a wind field (the exact planner does not take it)")
    elif settings.reference and settings.algorithm != "visibility":
        # The optional reference is outside the planner's time budget.
        reference = run_planner(s, g, disks, area, dataclasses.replace(
            settings, algorithm="visibility", time_limit=None),
            check_separation=check)
    elif settings.algorithm == "visibility":
        reference = path
    if not path.success:
        if reference is not None and not reference.success:
            raise PlanningError(reference.message)
        raise PlanningError(path.message)
    if reference is not None and not reference.success:
        notes.append(f"no exact reference: {reference.message}")
    return reference


def _still_air_route_doc(aircraft, costs, mission, edge_cost, calm_exact, per_metre, s, g,
                         disks, area, settings, solver_options, check: bool):
    """What planning with the wind saves: the DOC of the still-air route flown in this wind
    at its own optimal airspeeds (in a wind field the exact one, else the same planner's), or
    None when there is no such route or its cruise fails."""
    if calm_exact is not None:  # a wind field: the exact still-air route, if found
        calm_path = calm_exact
    else:
        calm_path = run_planner(s, g, disks, area, settings, LengthCost(per_metre),
                                check_separation=check)
    if not calm_path.success:
        return None
    calm_problem = CruiseProblem(aircraft, costs, dataclasses.replace(
        mission, distance=calm_path.length,
        wind=edge_cost.path_wind(calm_path.waypoints)))
    calm_cruise = solve_cruise(calm_problem, **solver_options)
    return calm_cruise.doc_usd if calm_cruise.success else None
