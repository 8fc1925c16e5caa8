"""A plan config's weather: the wind field over the city at the cruise altitude and the
departure time, as the :class:`~docopt_cli.model.WindField` a ``wind_field`` file makes, and
the air (density and speed of sound) at the city's centre where the file has temperature."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..model import WindField

#: Grid lines of the wind field over the planning area, each way.
FIELD_LINES = 17


@dataclass(frozen=True)
class CityWeather:
    """The weather over a city.

    Attributes
    ----------
    field : WindField or None
        East and north wind on a regular grid of the city frame [m, m/s]; None without wind.
    air_density, speed_of_sound : float or None
        At the centre of the planning area, from the file's temperature [kg/m^3, m/s]; None
        without temperature (ISA's).
    """

    field: WindField | None
    air_density: float | None
    speed_of_sound: float | None


def city_weather(grid, frame, area, altitude: float, time: float, *,
                 hold_edges: bool = False, lines: int = FIELD_LINES) -> CityWeather:
    """The weather of ``grid`` over ``area = (xmin, ymin, xmax, ymax)`` [m] of the local
    ``frame`` (:class:`~docopt_cli.geo.projection.LocalFrame`) at a geometric ``altitude`` [m]
    and ``time`` [s since 1970].

    Raises
    ------
    OutsideError
        When the area leaves the grid (unless ``hold_edges``).
    """
    xmin, ymin, xmax, ymax = (float(v) for v in area)
    if not xmax > xmin:
        xmin, xmax = xmin - 500.0, xmax + 500.0
    if not ymax > ymin:
        ymin, ymax = ymin - 500.0, ymax + 500.0
    xs, ys = np.linspace(xmin, xmax, lines), np.linspace(ymin, ymax, lines)
    x, y = np.meshgrid(xs, ys)  # shape (len(ys), len(xs))
    lon, lat = frame.to_lonlat(x, y)
    lon, lat = np.asarray(lon, dtype=float), np.asarray(lat, dtype=float)
    c = grid.conditions(lon, lat, altitude, time, hold_edges=hold_edges)
    field = None
    if c.east is not None and c.north is not None:
        field = WindField(xs, ys, np.asarray(c.east, dtype=float),
                          np.asarray(c.north, dtype=float))
    rho = sound = None
    if c.temperature is not None:
        mid = (lines // 2, lines // 2)
        rho = float(np.asarray(c.density)[mid])
        sound = float(np.asarray(c.speed_of_sound)[mid])
    return CityWeather(field, rho, sound)


def plan_weather(cfg) -> CityWeather:
    """The weather of a validated plan config's ``weather`` section (its city must be
    geographic: a start or goal in {lon, lat}, or geographic files).

    Raises
    ------
    ValueError
        ``weather: <file>: ...`` when the city leaves the file, or without a geographic city.
    """
    from ..geo.projection import LocalFrame
    from .grid import OutsideError

    w, m, c = cfg.weather, cfg.mission, cfg.city
    if cfg._geo is None:
        raise ValueError("weather: needs a city on the globe: give mission.start and "
                         "mission.goal as {lon, lat} (or geographic files)")
    if c.origin is not None:
        origin = (c.origin.lon, c.origin.lat)
    else:
        origin = (m.start.lon, m.start.lat)
    frame = LocalFrame(*origin)
    start, goal = cfg.endpoints()
    area = cfg.core_city().area(start, goal)
    source = w.source
    try:
        return city_weather(source.grid(w.member), frame, area, m.altitude,
                            w.departure_seconds, hold_edges=w.hold_edges)
    except OutsideError as exc:
        raise ValueError(f"weather: {source.path}: {exc}") from None
