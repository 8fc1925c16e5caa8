"""The whole flight (climb, cruise at the best altitude, descent, hover) through the weather of
a file: the air at each altitude of each phase where and when the aircraft is there.

Where and when depend on the flight, which depends on the air met, so, as for the level cruise
(:func:`~docopt_cli.weather.route.solve_through_weather`), a fixed point: fly the whole flight
in the ISA and still air, then in the weather sampled along that flight's track (each climb
layer at the ground distance and time the last flight reached its altitude, the descent's from
the destination, the cruise at the times the last flight passed each sample), and again until
no sample's time moves by more than a second.

Each candidate's cruise reads the wind at its own times (a table over the file's valid times,
:func:`~docopt_cli.weather.route.timed_wind`, from its own climb's end); its climb and descent
meet the air where and when the last round's chosen flight was at each altitude (they differ
from its own by the difference in flight time between the altitudes: seconds to minutes), and
its one density at the last round's times.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from ..atmosphere import air_density, speed_of_sound
from ..model import CruiseProblem, head_cross
from .grid import WeatherGrid
from .route import TIME_TOLERANCE, GreatCircle, sample_distances, timed_wind, weather_along

if TYPE_CHECKING:
    from ..flight import FlightAir, FlightSolution

#: Most rounds of the fixed point on the times.
MAX_ROUNDS = 12


@dataclass(frozen=True)
class Track:
    """Where and when a whole flight was at each altitude of its climb and descent, and at each
    ground distance: ``(distance, altitude, time)`` of its profile [m, m, s after departure]."""

    distance: np.ndarray
    altitude: np.ndarray
    time: np.ndarray
    phase: np.ndarray | None = None

    def climb(self):
        """``(altitudes, distances, times)`` of the rows up to the top of the climb, altitude
        increasing (empty for the first round: at the departure, at departure time)."""
        if self.phase is None:
            return None
        rows = np.isin(self.phase, ("hover_takeoff", "climb"))
        return _monotone(self.altitude[rows], self.distance[rows], self.time[rows])

    def descent(self):
        """The same for the descent and the landing hover, altitude increasing."""
        if self.phase is None:
            return None
        rows = np.isin(self.phase, ("descent", "hover_landing"))
        a, d, t = self.altitude[rows][::-1], self.distance[rows][::-1], self.time[rows][::-1]
        return _monotone(a, d, t)


def _monotone(a, d, t):
    keep = np.concatenate([[True], np.diff(a) > 0]) if len(a) else np.zeros(0, bool)
    return a[keep], d[keep], t[keep]


def _phase_air(grid: WeatherGrid, route: GreatCircle, departure: float, at, end: float,
               end_time: float, hold_edges: bool):
    """``f(altitudes) -> (density, speed_of_sound, headwind, crosswind)`` over a phase whose
    ground distance and time at each altitude come from ``at`` (``(altitudes, distances,
    times)`` or None: all at the ground distance ``end`` and time ``end_time``)."""

    def air(h):
        h = np.asarray(h, dtype=float)
        if at is None or len(at[0]) == 0:
            x, t = np.full(h.shape, end), np.full(h.shape, end_time)
        else:
            x = np.interp(h, at[0], at[1])
            t = np.interp(h, at[0], at[2])
        lon, lat, course = route.points(x)
        c = grid.conditions(lon, lat, h, departure + t, hold_edges=hold_edges)
        rho = c.density if c.density is not None else air_density(h)
        sound = c.speed_of_sound if c.speed_of_sound is not None else speed_of_sound(h)
        if c.east is None or c.north is None:
            zero = np.zeros(h.shape)
            return rho, sound, zero, zero
        return (rho, sound, *head_cross(c.east, c.north, course))

    return air


def flight_air(grid: WeatherGrid, route: GreatCircle, departure: float, track: Track,
               samples: np.ndarray, *, hold_edges: bool = False):
    """The :class:`~docopt_cli.flight.FlightAir` of a whole flight along ``route`` leaving at
    ``departure`` [s since 1970], placed by ``track`` (the last round's flight)."""
    from ..flight import FlightAir

    length = route.distance
    arrival = float(track.time[-1]) if len(track.time) else 0.0
    times = np.interp(samples, track.distance, track.time) if len(track.time) > 1 else \
        np.zeros(samples.shape)

    def cruise(problem: CruiseProblem, altitude: float) -> CruiseProblem:
        # the air's one density and speed of sound at the last round's times (and the check
        # that the flight stays inside the file); the wind as a table over the file's valid
        # times, read by the cruise at its own times (each candidate altitude's)
        along = weather_along(grid, route, altitude, samples, departure + times,
                              hold_edges=hold_edges)
        c = along.conditions
        m = problem.mission
        rho = float(np.mean(c.density)) if c.density is not None else \
            float(air_density(altitude))
        sound = float(np.mean(c.speed_of_sound)) if c.speed_of_sound is not None else \
            float(speed_of_sound(altitude))
        wind = timed_wind(grid, route, altitude, samples, departure, float(grid.time[-1]))
        mission = dataclasses.replace(m, altitude=altitude, air_density=rho,
                                      speed_of_sound=sound, wind=wind)
        return dataclasses.replace(problem, mission=mission)

    return FlightAir(
        _phase_air(grid, route, departure, track.climb(), 0.0, 0.0, hold_edges),
        _phase_air(grid, route, departure, track.descent(), length, arrival, hold_edges),
        cruise)


@dataclass(frozen=True)
class WeatherFlight:
    """A whole flight flown through the weather: the last round's flight, its air, and how
    the fixed point on the times ended (as :class:`~docopt_cli.weather.route.WeatherSolve`)."""

    solution: FlightSolution
    air: FlightAir
    track: Track
    rounds: int
    time_change: float
    success: bool
    message: str = ""


def fly_through_weather(problem: CruiseProblem, plan, candidates, grid: WeatherGrid,
                        route: GreatCircle, departure: float, *, hold_edges: bool = False,
                        arrival=None, reserve=None, tolerance: float = TIME_TOLERANCE,
                        max_rounds: int | None = None, **options) -> WeatherFlight:
    """The minimum-DOC whole flight of ``problem`` (see :func:`~docopt_cli.flight.fly`) along
    ``route`` through ``grid``, leaving at ``departure`` [s since 1970].

    Raises
    ------
    OutsideError
        When the flight leaves the grid's levels, times or area (unless ``hold_edges``).
    """
    from ..flight import fly

    max_rounds = MAX_ROUNDS if max_rounds is None else max_rounds
    samples = sample_distances(grid, problem.mission.distance)
    track = Track(np.zeros(1), np.zeros(1), np.zeros(1))
    air = flight_air(grid, route, departure, track, samples, hold_edges=hold_edges)
    sol = fly(problem, plan, candidates, arrival=arrival, reserve=reserve, air=air, **options)
    change = math.inf
    old = np.zeros(samples.shape)
    for rounds in range(1, max_rounds + 1):
        if not sol.success or not len(sol.distance):
            return WeatherFlight(sol, air, track, rounds, math.nan, False, sol.message)
        track = Track(np.asarray(sol.distance), np.asarray(sol.altitude),
                      np.asarray(sol.time), np.asarray(sol.phase))
        new = np.interp(samples, track.distance, track.time)
        change = float(np.max(np.abs(new - old)))
        if change <= tolerance:
            return WeatherFlight(sol, air, track, rounds, change, True)
        old = new
        air = flight_air(grid, route, departure, track, samples, hold_edges=hold_edges)
        sol = fly(problem, plan, candidates, arrival=arrival, reserve=reserve, air=air,
                  **options)
    return WeatherFlight(sol, air, track, max_rounds, change, False,
                         f"the flight's times did not settle in {max_rounds} rounds (they "
                         f"still moved by {change:.3g} s in the last one)")
