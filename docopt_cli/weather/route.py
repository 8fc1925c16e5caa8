"""The weather along a great circle at the times the aircraft is there, and the level cruise
solved through it: plain functions on SI floats (pyproj's geodesic for the route).

The flight time depends on the airspeed profile, which depends on the wind met. The wind along
the route is tabulated once, at sample distances for each of the file's valid times the flight
may meet (:func:`timed_wind`), and the integrators read it at the time the aircraft is at each
point, so one solve flies through the forecast as it changes (:func:`solve_through_weather`).
The level cruise's one density and speed of sound, from the file's temperature, are the
route's mean at the times of the flight: a fixed point on the times, of one solve when the
file has no temperature.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from ..model import CruiseProblem, TimedWind, Wind, head_cross
from .grid import Conditions, WeatherGrid

if TYPE_CHECKING:
    from ..cruise import CruiseSolution

#: Tolerance on the times of the samples between two rounds [s].
TIME_TOLERANCE = 1.0
#: Most rounds of the fixed point on the air's times.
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
        The weather at the samples (the wind the cruise flies is :func:`timed_wind`'s).
    """

    distance: np.ndarray
    course: np.ndarray
    conditions: Conditions


def weather_along(grid: WeatherGrid, route: GreatCircle, altitude: float, distance,
                  time, *, hold_edges: bool = False) -> Along:
    """The weather at ``distance`` along ``route`` [m] at ``time`` [s since 1970] and a
    geometric ``altitude`` [m]."""
    d = np.asarray(distance, dtype=float)
    lon, lat, course = route.points(d)
    c = grid.conditions(lon, lat, altitude, np.asarray(time, dtype=float),
                        hold_edges=hold_edges)
    return Along(d, course, c)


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
        The problem of the last round: its mission's wind (a
        :class:`~docopt_cli.model.TimedWind`) and density, speed of sound from the file's
        temperature at the times of the converged solution.
    solution : CruiseSolution
        Its minimum-DOC cruise.
    along : Along
        The weather at the samples, at the times of the solution.
    rounds : int
        Solves of the fixed point on the air's times (1 when the file has no temperature).
    time_change : float
        Largest change of a sample's time in the last round [s]; NaN after one round.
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


def timed_wind(grid: WeatherGrid, route: GreatCircle, altitude: float, distance,
               departure: float, until: float) -> TimedWind | None:
    """The wind along ``route`` at the sample ``distance`` [m] for each of the grid's valid
    times from the last at or before ``departure`` to the first at or after ``until`` [s since
    1970]: a :class:`~docopt_cli.model.TimedWind` (times counted from ``departure``), read by
    the integrators at the time the aircraft is at each point. None when the grid has no wind.

    Each valid time's components come from the grid's own interpolation at that time (with
    its edges held: whether the flight stays inside the file is checked on the flight flown,
    see :func:`solve_through_weather`); between valid times the wind is linear in time, as the
    grid's is at a fixed pressure."""
    if "u" not in grid.variables or "v" not in grid.variables:
        return None
    d, kinks = _with_kinks(grid, route, np.asarray(distance, dtype=float))
    times = np.asarray(grid.time, dtype=float)
    first = max(int(np.searchsorted(times, departure, side="right")) - 1, 0)
    last = min(max(int(np.searchsorted(times, until, side="left")), first), len(times) - 1)
    valid = times[first:last + 1]
    lon, lat, course = route.points(d)
    n, m = len(valid), len(d)
    c = grid.conditions(np.tile(lon, n), np.tile(lat, n), altitude, np.repeat(valid, m),
                        hold_edges=True)
    assert c.east is not None and c.north is not None  # u and v are in the grid
    head, cross = head_cross(c.east.reshape(n, m), c.north.reshape(n, m), course[None, :])
    return TimedWind(d, head, cross, time=valid - departure, kinks=kinks)


#: Fewest samples of the wind between two of the grid's lines the route crosses.
PIECE_SAMPLES = 9


def grid_crossings(grid: WeatherGrid, route: GreatCircle, length: float,
                   dense: int = 257) -> np.ndarray:
    """The distances along ``route`` [m] where it crosses one of the grid's longitude or
    latitude lines, where the bilinear field kinks: found between ``dense`` points and placed
    by the secant method (to 1e-9 deg), all at once; those within a metre of another or of an
    end are dropped."""
    x = np.linspace(0.0, length, dense)
    lon, lat, _ = route.points(x)
    a_, b_, fa_, fb_, line_, wrap_ = ([] for _ in range(6))
    for values, lines, wrap in ((lon, grid.longitude, True), (lat, grid.latitude, False)):
        lines = np.asarray(lines, dtype=float)
        if wrap:  # the lines within the route's span of longitude, going round from its start
            span = np.mod(values - values[0] + 180.0, 360.0) - 180.0
            rel = np.mod(lines - values[0] + 180.0, 360.0) - 180.0
            lines = lines[(rel >= span.min()) & (rel <= span.max())]
        else:
            lines = lines[(lines >= values.min()) & (lines <= values.max())]
        for line in lines:
            off = _offset(values, line, wrap)
            # a sign change between neighbours (not across the wrap's far side, +-180)
            change = np.nonzero((np.sign(off[:-1]) != np.sign(off[1:])) &
                                (np.abs(off[:-1] - off[1:]) < 90.0))[0]
            for i in change:
                a_.append(x[i])
                b_.append(x[i + 1])
                fa_.append(off[i])
                fb_.append(off[i + 1])
                line_.append(line)
                wrap_.append(wrap)
    if not a_:
        return np.empty(0)
    a, b, fa, fb, line = (np.array(v, dtype=float) for v in (a_, b_, fa_, fb_, line_))
    wraps = np.array(wrap_)
    for _ in range(30):  # the secant method on every crossing at once
        moving = (fb != fa) & (np.abs(fb) > 1e-9)
        if not moving.any():
            break
        m = np.where(moving, b - fb * (b - a) / np.where(moving, fb - fa, 1.0), b)
        lo_m, la_m, _ = route.points(m)
        fm = np.where(wraps, _offset(lo_m, line, True), la_m - line)
        a, fa = np.where(moving, b, a), np.where(moving, fb, fa)
        b, fb = m, np.where(moving, fm, fb)
    kept: list[float] = []
    for k in np.sort(b):
        if 1.0 < k < length - 1.0 and (not kept or k - kept[-1] > 1.0):
            kept.append(float(k))
    return np.array(kept)


def _offset(values, line, wrap: bool):
    """``values - line`` [deg], in longitude (``wrap``) the signed difference on the nearer
    side."""
    off = np.asarray(values) - line
    return np.mod(off + 180.0, 360.0) - 180.0 if wrap else off


def _with_kinks(grid: WeatherGrid, route: GreatCircle, distance: np.ndarray):
    """The sample distances with the grid's crossings among them, and at least
    :data:`PIECE_SAMPLES` in each piece between crossings: ``(distance, kinks)``."""
    length = float(distance[-1])
    kinks = grid_crossings(grid, route, length)
    if kinks.size == 0:
        return distance, ()
    edges = np.concatenate([[0.0], kinks, [length]])
    step = length / max(len(distance) - 1, 1)
    parts = [np.linspace(a, b, max(PIECE_SAMPLES, math.ceil((b - a) / step) + 1))[:-1]
             for a, b in zip(edges[:-1], edges[1:])]
    return np.concatenate([*parts, [length]]), tuple(float(k) for k in kinks)


#: The flight time the first table of winds covers, as the route's length over this ground
#: speed [m/s]; a flight still in the air at the table's last valid time extends it.
SLOW_GROUND_SPEED = 30.0


def solve_through_weather(problem: CruiseProblem, grid: WeatherGrid, route: GreatCircle,
                          departure: float, *, hold_edges: bool = False,
                          tolerance: float = TIME_TOLERANCE, max_rounds: int | None = None,
                          solver_options: dict | None = None) -> WeatherSolve:
    """Solve the level cruise of ``problem`` along ``route`` through ``grid``, the aircraft
    leaving at ``departure`` [s since 1970].

    The wind is a :class:`~docopt_cli.model.TimedWind` over the grid's valid times that the
    flight may meet, which the integrators read at the time the aircraft is at each point: the
    flight time moves through the forecast within one solve. The level cruise takes one
    density and speed of sound, the route's mean from the file's temperature at the times the
    aircraft is at the samples: the first solve takes them at the departure time, each further
    one at the times of the last, until no sample's time moved by more than ``tolerance`` [s]
    (or they do not depend on the times: one solve without temperature in the file).

    Raises
    ------
    OutsideError
        When the flight flown leaves the grid's levels, times or area (unless ``hold_edges``).
    """
    from ..cruise import solve_cruise

    max_rounds = MAX_ROUNDS if max_rounds is None else max_rounds  # read at call time
    options = dict(solver_options or {})
    length = problem.mission.distance
    altitude = problem.mission.altitude or 0.0
    d = sample_distances(grid, length)
    until = departure + length / SLOW_GROUND_SPEED
    wind = timed_wind(grid, route, altitude, d, departure, until)
    lon, lat, _ = route.points(d)
    times = np.full(d.shape, float(departure))
    air = _air(grid, lon, lat, altitude, times)
    change = math.nan
    rounds = 0
    while True:
        rounds += 1
        current = _with(problem, wind, air)
        solution = solve_cruise(current, **options)
        while wind is not None and solution.has_profile and until < float(grid.time[-1]) \
                and float(solution.time[-1]) > float(wind.time[-1]):
            # still in the air past the table's last valid time, and the file goes on: cover
            # the flight, and solve again (until the table covers it or the file ends)
            until = departure + 1.5 * float(solution.time[-1])
            wind = timed_wind(grid, route, altitude, d, departure, until)
            current = _with(problem, wind, air)
            solution = solve_cruise(current, **options)
        if not solution.has_profile:
            # a route, level or departure outside the file is said as such, not as the
            # cruise's failure in the held edges' weather
            along = weather_along(grid, route, altitude, d, times, hold_edges=hold_edges)
            return WeatherSolve(current, solution, along, rounds, math.nan, False,
                                solution.message)
        new = departure + np.interp(d, solution.distance, solution.time)
        change = math.nan if rounds == 1 else float(np.max(np.abs(new - times)))
        times = new
        new_air = _air(grid, lon, lat, altitude, times)
        if _same_air(new_air, air) or change <= tolerance:
            break  # the air does not depend on the times, or they settled
        if rounds >= max_rounds:
            along = weather_along(grid, route, altitude, d, times, hold_edges=hold_edges)
            return WeatherSolve(current, solution, along, rounds, change, False,
                                f"the arrival times did not settle in {max_rounds} rounds "
                                f"(they still moved by {change:.3g} s in the last one)")
        air = new_air
    # the flight flown must stay inside the file (its samples at the times it is there)
    along = weather_along(grid, route, altitude, d, times, hold_edges=hold_edges)
    return WeatherSolve(current, solution, along, rounds, change, True)


def _air(grid: WeatherGrid, lon, lat, altitude: float,
         times) -> tuple[float | None, float | None]:
    """The route's mean density and speed of sound at the samples ``(lon, lat)`` at ``times``
    from the file's temperature (its edges held: the flight flown is checked against the file
    in :func:`solve_through_weather`); ``(None, None)`` without temperature."""
    if "t" not in grid.variables:
        return None, None
    c = grid.conditions(lon, lat, altitude, times, hold_edges=True)
    rho = c.density
    if rho is None:
        return None, None
    sound = c.speed_of_sound
    assert sound is not None  # with the temperature
    return float(np.mean(rho)), float(np.mean(sound))


def _same_air(a, b) -> bool:
    """Whether two ``(density, speed of sound)`` pairs are the same to rounding (a mean over
    the samples of a constant temperature moves in its last bits with the times)."""
    if a[0] is None or b[0] is None:
        return a == b
    return all(abs(x - y) <= 1e-12 * abs(y) for x, y in zip(a, b))


def _with(problem: CruiseProblem, wind: Wind | None, air) -> CruiseProblem:
    """The problem in ``wind`` and, from the file's temperature, the route's mean density and
    speed of sound ``air``."""
    changes: dict = {"wind": wind}
    if air[0] is not None:
        changes["air_density"], changes["speed_of_sound"] = air
    return dataclasses.replace(problem, mission=dataclasses.replace(problem.mission, **changes))
