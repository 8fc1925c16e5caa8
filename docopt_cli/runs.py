"""From a validated config to a result: the one function per command that the CLI, a notebook
and a sweep worker all call. Nothing here reads or writes files, prints, or formats."""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from .config import PlanConfig, SolveConfig
    from .cruise import CruiseSolution
    from .model import CruiseProblem
    from .planning.plan import RoutePlan


@dataclass(frozen=True)
class SolveRun:
    """The result of a solve config.

    Attributes
    ----------
    problem : CruiseProblem
        The problem solved, in SI.
    solution : CruiseSolution
        The minimum-DOC cruise (within the limits and reserves the config sets).
    unconstrained : CruiseSolution or None
        With limits or reserves in the config, the paper's unconstrained optimum of the same
        mission, so that a report can say what they cost.
    still_air : CruiseSolution or None
        In wind, the same mission's optimum in still air.
    wind_unaware_doc : float or None
        In wind, the DOC [USD] of flying the still-air optimum's airspeed profile (against
        distance) in this wind: what ignoring the wind costs. None in still air, or where that
        profile cannot be flown in this wind.
    wind_unaware_note : str or None
        Why ``wind_unaware_doc`` is None in wind.
    wear_unaware_doc : float or None
        With battery wear priced, the DOC [USD] of flying the optimum that ignores wear, costed
        with it: what ignoring wear costs. None without wear.
    weather : dict or None
        With a weather file, what was used (the ``weather`` block of ``summary.json``).
    """

    problem: CruiseProblem
    solution: CruiseSolution
    unconstrained: CruiseSolution | None = None
    still_air: CruiseSolution | None = None
    wind_unaware_doc: float | None = None
    wind_unaware_note: str | None = None
    wear_unaware_doc: float | None = None
    weather: dict | None = None

    @property
    def success(self) -> bool:
        """Whether the mission can be flown."""
        return self.solution.success


#: Fraction of the battery's charge capacity within which a reserve counts as kept.
RESERVE_TOLERANCE = 1e-9


def solver_options(cfg: SolveConfig | PlanConfig) -> dict:
    """The keyword arguments of :func:`~docopt_cli.cruise.solve_cruise` from the config."""
    s = cfg.solver
    return dict(steps=s.steps, points=s.points, rtol=s.rtol, maxiter=s.maxiter)


def unconstrained_problem(problem: CruiseProblem) -> CruiseProblem:
    """The same mission without battery reserve, fuel reserve or zero-fuel mass (the paper's
    problem; the flight envelope is dropped by ``solve_cruise(..., limits=False)``)."""
    mission = dataclasses.replace(problem.mission, reserve_charge=0.0, fuel_reserve=0.0)
    aircraft = dataclasses.replace(problem.aircraft, zero_fuel_mass=None)
    return dataclasses.replace(problem, aircraft=aircraft, mission=mission)


def run_solve(cfg: SolveConfig) -> SolveRun:
    """Solve a validated solve config.

    Parameters
    ----------
    cfg : SolveConfig
        From :func:`~docopt_cli.config.load_config`.

    Returns
    -------
    SolveRun
        Infeasible missions are results too (``success`` False), not exceptions.
    """
    from .checks import instance
    from .config import SolveConfig
    from .cruise import solve_cruise

    instance(cfg, "cfg", SolveConfig)
    problem = cfg.problem()
    options = solver_options(cfg)
    if cfg.whole:
        return _run_whole(cfg, problem, options)
    weather = None
    if cfg.weather is not None:  # the wind and air met along the route, by a fixed point
        from .weather.run import solve_weather

        through, weather = solve_weather(cfg, problem, options)
        problem, solution = through.problem, through.solution
    else:
        solution = solve_cruise(problem, **options)
    unconstrained = None
    if cfg.constrained:  # what the limits and reserves cost against the paper's optimum
        unconstrained = solve_cruise(unconstrained_problem(problem), limits=False, **options)
    still_air, unaware, note = None, None, None
    wind = problem.mission.wind
    if wind is not None and not wind.is_calm:
        from .cruise.integrate import fly_profile

        calm = dataclasses.replace(problem, mission=dataclasses.replace(problem.mission,
                                                                         wind=None))
        still_air = solve_cruise(calm, **options)
        if still_air.has_profile:
            flown = fly_profile(problem, still_air.distance, still_air.airspeed)
            if flown is None:
                note = "it gives no ground speed somewhere"
            elif flown["final_charge"] < problem.mission.reserve_charge - RESERVE_TOLERANCE * \
                    problem.aircraft.battery_charge_capacity:
                note = "the battery would not last (or not keep its reserve)"
            elif flown["final_weight"] <= 0:
                note = "it would burn more than the aircraft weighs"
            else:
                unaware = flown["doc_usd"]
    wear_unaware = None
    if not problem.costs.is_paper_model and solution.has_profile:
        # The optimum that ignores battery wear, flown and costed with it.
        from .cruise.integrate import fly_profile

        blind = dataclasses.replace(problem, costs=dataclasses.replace(
            problem.costs, battery_wear=0.0, woehler=None))
        ignored = solve_cruise(blind, **options)
        if ignored.has_profile:
            flown = fly_profile(problem, ignored.distance, ignored.airspeed)
            wear_unaware = None if flown is None else flown["doc_usd"]
    return SolveRun(problem, solution, unconstrained, still_air, unaware, note, wear_unaware,
                    weather)


def _run_whole(cfg: SolveConfig, problem: CruiseProblem, options: dict) -> SolveRun:
    """A whole flight (``mission.profile: whole``): at the cruise altitude or the cheapest of
    the candidates, to the arrival time and with the reserve asked for."""
    from .flight import fly
    from .flight.whole import isa_mission

    m = cfg.mission
    flight = dict(arrival=cfg.core_arrival(), reserve=cfg.core_reserve(), **options)

    def still_air():  # the same whole flight in the ISA in still air: what the wind costs
        calm = dataclasses.replace(problem, mission=dataclasses.replace(problem.mission,
                                                                         wind=None))
        return fly(calm, cfg.flight_plan(), m.altitude_candidates, **flight)

    if cfg.weather is not None:  # the air met at each altitude, by a fixed point on the times
        from .weather.run import fly_weather

        through, weather = fly_weather(cfg, problem, options)
        solution = through.solution
        if math.isfinite(solution.cruise_altitude):
            problem = through.air.cruise(problem, solution.cruise_altitude)
        return SolveRun(problem, solution, still_air=still_air(), weather=weather,
                        wind_unaware_note=WHOLE_UNAWARE)
    solution = fly(problem, cfg.flight_plan(), m.altitude_candidates, **flight)
    calm = problem.mission.wind is None or problem.mission.wind.is_calm
    if math.isfinite(solution.cruise_altitude):
        problem = isa_mission(problem, solution.cruise_altitude)
    if calm:
        return SolveRun(problem, solution)
    return SolveRun(problem, solution, still_air=still_air(), wind_unaware_note=WHOLE_UNAWARE)


#: Why a whole flight has no ``wind_unaware_doc_usd``.
WHOLE_UNAWARE = ("a whole flight's still-air profile is not flown through the wind (its climb "
                 "and descent are not a profile against distance alone)")


def run_plan(cfg: PlanConfig, *, progress=None) -> RoutePlan:
    """Plan the route of a validated plan config and solve the cruise along it.

    Parameters
    ----------
    cfg : PlanConfig
        From :func:`~docopt_cli.config.load_config`.
    progress : callable, optional
        ``progress(samples_done, samples)`` for the sampling planners.

    Returns
    -------
    RoutePlan
        The path, the cruise along it (``cruise.success`` False for an infeasible mission),
        the city and the exact reference when asked for.

    Raises
    ------
    PlanningError
        When no route exists or none was found within the budget.
    """
    from .checks import instance
    from .config import PlanConfig

    instance(cfg, "cfg", PlanConfig)
    from .planning.plan import plan_route

    m = cfg.mission
    start, goal = cfg.endpoints()
    route = plan_route(cfg.core_aircraft(), cfg.costs.to_core(), cfg.cruise_mission(1.0),
                       start, goal, cfg.core_city(), cfg.planner.to_core(),
                       clearance=cfg.city.clearance, solver_options=solver_options(cfg),
                       progress=progress, wind=m.core_wind())
    if not cfg.whole:
        return route
    # The whole flight along the planned route: its length is the ground distance; the
    # planner's route is the level cruise's (the climb and descent are not planned around
    # buildings: docs/whole-flight.md)
    from .flight import fly
    from .flight.whole import isa_mission

    problem = isa_mission(route.problem, m.cruise_altitude)
    flight = fly(problem, cfg.flight_plan(), m.altitude_candidates,
                 arrival=cfg.core_arrival(), reserve=cfg.core_reserve(),
                 **solver_options(cfg))
    note = ("the whole flight's climb and descent follow the planned route; buildings below "
            "them are not checked (the route is planned for the cruise altitude)")
    return dataclasses.replace(route, cruise=flight, problem=problem,
                               notes=(*route.notes, note))
