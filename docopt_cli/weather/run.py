"""A solve config's weather: the level cruise solved through the file along its route, and
what the reports say about the weather used. Called by :func:`docopt_cli.runs.run_solve`."""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from ..cruise import CruiseSolution
from ..cruise.solution import status_message
from .grid import OutsideError, format_time


def solve_weather(cfg, problem, options: dict, member: int | None = None):
    """The cruise of a validated solve config with ``weather``, solved through the file.

    Returns
    -------
    (WeatherSolve, dict)
        The fixed point's result and the ``weather`` block of ``summary.json``.

    Times that do not settle are no verdict: a solution without a profile, of status
    ``shooting_failed`` (exit 3), saying how far they still moved.

    Raises
    ------
    ConfigError
        ``weather: <file>: <problem>`` when the flight leaves the file's levels, times or area
        (unless ``hold_edges``).
    """
    from .route import solve_through_weather

    w = cfg.weather
    member = w.member if member is None else member
    result = _inside(cfg, lambda grid, route: solve_through_weather(
        problem, grid, route, w.departure_seconds, hold_edges=w.hold_edges,
        solver_options=options), member)
    if not result.success and result.solution.has_profile:  # the times did not settle
        result = dataclasses.replace(result, solution=_no_verdict(
            CruiseSolution, "times of the level cruise", result))
    return result, summary_block(cfg, result, member)


def _inside(cfg, fly, member: int):
    """``fly(grid, route)`` on the config's weather member and great circle, a flight that
    leaves the file said as the config's error (``weather: <file>: ...``, exit 2)."""
    from ..config.errors import ConfigError

    source = cfg.weather.source
    try:
        return fly(source.grid(member), cfg.mission.route.core())
    except OutsideError as exc:
        raise ConfigError(f"weather: {source.path}: the flight leaves the file: {exc}") \
            from None


def _no_verdict(kind, what: str, result):
    """A solution of ``kind`` without a profile, saying that the fixed point on the times of
    ``result`` did not settle (exit 3, as a shooting that does not converge: no answer)."""
    status, message = status_message("weather_unsettled", what=what, rounds=result.rounds,
                                     moved=result.time_change)
    e = np.empty(0)
    return kind(status, message, e, e, e, e, e, e, e, e, e)


def fly_weather(cfg, problem, options: dict, member: int | None = None):
    """The whole flight of a validated solve config with ``weather`` (``profile: whole``),
    flown through the file: :func:`~docopt_cli.weather.flight.fly_through_weather`.

    Returns
    -------
    (WeatherFlight, dict)
        The fixed point's result and the ``weather`` block of ``summary.json``.

    Raises
    ------
    ConfigError
        As :func:`solve_weather`.
    """
    from .flight import fly_through_weather

    w = cfg.weather
    member = w.member if member is None else member
    result = _inside(cfg, lambda grid, route: fly_through_weather(
        problem, cfg.flight_plan(), cfg.mission.altitude_candidates, grid, route,
        w.departure_seconds, hold_edges=w.hold_edges, arrival=cfg.core_arrival(),
        reserve=cfg.core_reserve(), **options), member)
    if not result.success and len(result.solution.distance) and result.solution.success:
        from ..flight import FlightSolution  # the times did not settle

        result = dataclasses.replace(result, solution=_no_verdict(
            FlightSolution, "flight's times", result))
    return result, flight_block(cfg, result, member)


def _file_block(cfg, member: int, t0: float, t1: float, rounds: int, change: float) -> dict:
    """What every ``weather`` block says of the file and of the fixed point: the flight from
    ``t0`` to ``t1`` [s since 1970] and the file's valid times that bracket it."""
    w = cfg.weather
    source = w.source
    grid = source.grid(member)
    first = max(int(np.searchsorted(grid.time, t0, side="right")) - 1, 0)
    last = min(int(np.searchsorted(grid.time, t1, side="left")), len(grid.time) - 1)
    dlon, dlat = grid.spacing
    return {
        "file": str(source.path),
        "format": source.format,
        "variables": dict(source.names),
        "member": member,
        "members_in_file": len(source.members),
        "departure": format_time(w.departure_seconds),
        "arrival": format_time(t1),
        "valid_times_used": [format_time(t) for t in grid.time[first:last + 1]],
        "grid_spacing_deg": [dlon, dlat],
        "hold_edges": w.hold_edges,
        "pressure_from": "geopotential" if "z" in grid.variables else "ISA pressure altitude",
        "rounds": rounds,
        "time_change_s": change if math.isfinite(change) else None,
    }


def flight_block(cfg, result, member: int) -> dict:
    """The ``weather`` block of a whole flight's ``summary.json``."""
    w = cfg.weather
    variables = w.source.grid(member).variables
    sol = result.solution
    t0 = w.departure_seconds
    t1 = t0 + (float(sol.time[-1]) if len(sol.time) else 0.0)
    block = _file_block(cfg, member, t0, t1, result.rounds, result.time_change)
    block["air"] = ("the file's temperature at each altitude of the climb and descent, the "
                    "cruise altitude's mean along the route for the cruise") \
        if "t" in variables else "ISA (the file has no temperature)"
    block["wind"] = "the file's, at each altitude of each phase" if "u" in variables \
        else "still air (the file has no wind)"
    return block


def summary_block(cfg, result, member: int) -> dict:
    """The ``weather`` block of ``summary.json``."""
    c = result.along.conditions
    block = _file_block(cfg, member, float(c.time.min()), float(c.time.max()), result.rounds,
                        result.time_change)
    block["pressure_hpa_range"] = [float(c.pressure.min()) / 100, float(c.pressure.max()) / 100]
    wind = result.problem.mission.wind
    timed = wind is not None and wind.timed
    # the wind's table (with the grid lines the route crosses among its samples), else the
    # air's samples
    block["samples"] = len(wind.distance) if timed else len(result.along.distance)
    if timed:
        block["grid_lines_crossed_km"] = [k / 1000.0 for k in wind.kinks]
    if c.temperature is not None:
        m = result.problem.mission
        block["temperature_k_range"] = [float(c.temperature.min()), float(c.temperature.max())]
        block["air_density_kg_m3"] = m.air_density
        block["speed_of_sound_mps"] = m.speed_of_sound
        block["air"] = ("the file's temperature: the route's mean density and speed of sound "
                        "(the level cruise takes one of each)")
    else:
        block["air"] = "ISA (the file has no temperature)"
    if c.east is None:
        block["wind"] = "still air (the file has no wind)"
    return block


def profile_columns(cfg, solution, member: int | None = None) -> dict:
    """The weather's columns of ``profile.csv`` at the solution's samples, at the times the
    aircraft is there: ``lon, lat, wind_east_mps, wind_north_mps, temperature_k,
    density_kg_m3, pressure_hpa`` (temperature and density ISA's where the file has no
    temperature; winds 0 where it has no wind)."""
    from ..atmosphere import air_density, temperature

    w = cfg.weather
    grid = w.source.grid(w.member if member is None else member)
    route = cfg.mission.route.core()
    altitude = cfg.mission.cruise_altitude
    rows = getattr(solution, "altitude", None)
    if rows is not None and len(rows) == len(solution.distance):
        altitude = np.asarray(rows)  # a whole flight: each row's altitude
    lon, lat, _ = route.points(solution.distance)
    c = grid.conditions(lon, lat, altitude, w.departure_seconds + solution.time,
                        hold_edges=True)  # inside by the fixed point; held at the very ends
    n = solution.distance.size
    zero = np.zeros(n)
    temp = c.temperature if c.temperature is not None else np.full(n, temperature(altitude))
    rho = c.density if c.density is not None else np.full(n, air_density(altitude))
    return {"lon": ((lon + 180.0) % 360.0) - 180.0, "lat": lat,
            "wind_east_mps": c.east if c.east is not None else zero,
            "wind_north_mps": c.north if c.north is not None else zero,
            "temperature_k": temp, "density_kg_m3": rho, "pressure_hpa": c.pressure / 100.0}


def plan_block(cfg) -> dict:
    """The ``weather`` block of a plan's ``summary.json``."""
    w = cfg.weather
    source = w.source
    grid = source.grid(w.member)
    air = cfg._weather_air
    dlon, dlat = grid.spacing
    block = {"file": str(source.path), "format": source.format,
             "variables": dict(source.names), "member": w.member,
             "members_in_file": len(source.members),
             "departure": format_time(w.departure_seconds),
             "grid_spacing_deg": [dlon, dlat], "hold_edges": w.hold_edges,
             "pressure_from": "geopotential" if "z" in grid.variables else
             "ISA pressure altitude",
             "wind_field": None if air.field is None else
             {"lines": [len(air.field.x), len(air.field.y)],
              "strongest_mps": air.field.speed_max},
             "air_density_kg_m3": air.air_density, "speed_of_sound_mps": air.speed_of_sound}
    return block
