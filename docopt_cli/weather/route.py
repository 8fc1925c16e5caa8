"""The weather along a great circle at the times the aircraft is there, and the level cruise
solved through it: plain functions on SI floats (pyproj's geodesic for the route).

The flight time depends on the airspeed profile, which depends on the wind met, so the wind is
found by a fixed point: solve in the wind sampled at estimated times (first those of the
still-air optimum), recompute the time at each sample from the solution, and solve again until
the times settle (:func:`solve_through_weather`).
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from ..model import CruiseProblem, Wind
from .grid import Conditions, WeatherGrid

if TYPE_CHECKING:
    from ..cruise import CruiseSolution

#: Tolerance on the times of the samples between two rounds [s].
TIME_TOLERANCE = 1.0
#: Most rounds of the fixed point.
MAX_ROUNDS = 20


@dataclass(frozen=True)
class GreatCircle:
    """The geodesic between two points on the WGS 84 ellipsoid.

    Attributes
    ----------
    start, end : tuple of float
        ``(longitude, latitude)`` [deg].
    """

    start: tuple[float, float]
    end: tuple[float, float]

    @property
    def _geod(self):
        from pyproj import Geod

        return Geod(ellps="WGS84")

    @property
    def distance(self) -> float:
        """Ground distance along the geodesic [m]."""
        _, _, d = self._geod.inv(*self.start, *self.end)
        return float(d)

    def points(self, distance) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``(longitude, latitude, course)`` at ``distance`` along the route [deg, deg, rad]:
        the course is the local true track, clockwise from north."""
        g = self._geod
        d = np.atleast_1d(np.asarray(distance, dtype=float))
        az, _, _ = g.inv(*self.start, *self.end)
        n = len(d)
        lon, lat, back = g.fwd(np.full(n, self.start[0]), np.full(n, self.start[1]),
                               np.full(n, az), d)
        course = np.radians(np.mod(np.asarray(back) + 180.0, 360.0))
        return np.asarray(lon), np.asarray(lat), course


@dataclass(frozen=True)
class Along:
    """The weather sampled along a route at given times.

    Attributes
    ----------
    distance : ndarray
        Sample distances [m].
    course : ndarray
        Local true course [rad].
    conditions : Conditions
        The weather at the samples.
    wind : Wind or None
        Head- and crosswind along the route; None when the grid has no wind.
    """

    distance: np.ndarray
    course: np.ndarray
    conditions: Conditions
    wind: Wind | None


def weather_along(grid: WeatherGrid, route: GreatCircle, altitude: float, distance,
                  time, *, hold_edges: bool = False) -> Along:
    """The weather at ``distance`` along ``route`` [m] at ``time`` [s since 1970] and a
    geometric ``altitude`` [m]; winds as head- and crosswind on the local course."""
    d = np.asarray(distance, dtype=float)
    lon, lat, course = route.points(d)
    c = grid.conditions(lon, lat, altitude, np.asarray(time, dtype=float),
                        hold_edges=hold_edges)
    wind = None
    if c.east is not None and c.north is not None:
        wind = Wind.from_components(d, c.east, c.north, course)
    return Along(d, course, c, wind)


def sample_distances(grid: WeatherGrid, length: float, *, per_cell: int = 4,
                     least: int = 33, most: int = 2001) -> np.ndarray:
    """Sample distances along a route of ``length`` [m]: ``per_cell`` samples per grid cell
    (by the smaller spacing, a degree of latitude taken as 111.2 km), at least ``least``."""
    dlon, dlat = grid.spacing
    step = min(s for s in (dlon, dlat, 180.0) if s > 0) * 111_195.0 / per_cell
    n = int(min(most, max(least, math.ceil(length / step) + 1)))
    return np.linspace(0.0, length, n)


@dataclass(frozen=True)
class WeatherSolve:
    """A level cruise solved through the weather.

    Attributes
    ----------
    problem : CruiseProblem
        The problem of the last round: its mission's wind (and density, speed of sound from
        the file's temperature) as met at the times of the converged solution.
    solution : CruiseSolution
        Its minimum-DOC cruise.
    along : Along
        The weather at the samples, at the times of the solution.
    rounds : int
        Solves of the fixed point (the still-air first guess not counted).
    time_change : float
        Largest change of a sample's time in the last round [s].
    success : bool
        Whether the times settled within ``max_rounds``.
    message : str
        Why not, when they did not.
    """

    problem: CruiseProblem
    solution: CruiseSolution
    along: Along
    rounds: int
    time_change: float
    success: bool
    message: str = ""


def _with_weather(problem: CruiseProblem, along: Along) -> CruiseProblem:
    """The problem with the wind and, from the file's temperature, the mean density and speed
    of sound along the route."""
    m = problem.mission
    changes: dict = {"wind": along.wind}
    rho = along.conditions.density
    if rho is not None:
        changes["air_density"] = float(np.mean(rho))
        sound = along.conditions.speed_of_sound
        assert sound is not None  # with the temperature
        changes["speed_of_sound"] = float(np.mean(sound))
    return dataclasses.replace(problem, mission=dataclasses.replace(m, **changes))


def solve_through_weather(problem: CruiseProblem, grid: WeatherGrid, route: GreatCircle,
                          departure: float, *, hold_edges: bool = False,
                          tolerance: float = TIME_TOLERANCE, max_rounds: int = MAX_ROUNDS,
                          solver_options: dict | None = None) -> WeatherSolve:
    """Solve the level cruise of ``problem`` along ``route`` through ``grid``, the aircraft
    leaving at ``departure`` [s since 1970].

    The first times are those of the still-air optimum (of the file's air); each round samples
    the weather at the times of the previous round's solution, solves, and stops when no
    sample's time moved by more than ``tolerance`` [s].

    Raises
    ------
    OutsideError
        When the flight leaves the grid's levels, times or area (unless ``hold_edges``).
    """
    from ..cruise import solve_cruise

    options = dict(solver_options or {})
    length = problem.mission.distance
    d = sample_distances(grid, length)
    times = np.full(d.shape, float(departure))
    # Round 0: the air at departure, no wind: the first estimate of the times.
    along = weather_along(grid, route, problem.mission.altitude or 0.0, d, times,
                          hold_edges=hold_edges)
    first = _with_weather(problem, along)
    calm = dataclasses.replace(first, mission=dataclasses.replace(first.mission, wind=None))
    solution = solve_cruise(calm, **options)
    if not solution.has_profile:
        return WeatherSolve(calm, solution, along, 0, math.nan, False,
                            "the cruise cannot be flown even in still air")
    times = departure + np.interp(d, solution.distance, solution.time)
    change = math.inf
    current = calm
    for rounds in range(1, max_rounds + 1):
        along = weather_along(grid, route, problem.mission.altitude or 0.0, d, times,
                              hold_edges=hold_edges)
        current = _with_weather(problem, along)
        solution = solve_cruise(current, **options)
        if not solution.has_profile:
            return WeatherSolve(current, solution, along, rounds, math.nan, False,
                                solution.message)
        new = departure + np.interp(d, solution.distance, solution.time)
        change = float(np.max(np.abs(new - times)))
        times = new
        if change <= tolerance:
            along = weather_along(grid, route, problem.mission.altitude or 0.0, d, times,
                                  hold_edges=hold_edges)
            return WeatherSolve(current, solution, along, rounds, change, True)
    return WeatherSolve(current, solution, along, max_rounds, change, False,
                        f"the arrival times did not settle in {max_rounds} rounds (they still "
                        f"moved by {change:.3g} s in the last one)")
