"""Config models of real weather: the ``weather:`` section of a solve or plan config and a
solve's ``mission.route`` (a great circle between two points)."""

from __future__ import annotations

import datetime as dt
from pathlib import Path
from typing import Any, Literal

from pydantic import (
    ConfigDict,
    Field,
    PrivateAttr,
    ValidationInfo,
    field_validator,
    model_validator,
)

from ..config.base import Model as _Model


class RoutePoint(_Model):
    """A point given by longitude and latitude (WGS 84) [deg]."""

    lon: float = Field(ge=-180, le=180, description="Longitude [deg], east positive.")
    lat: float = Field(ge=-90, le=90, description="Latitude [deg], north positive.")


class RouteConfig(_Model):
    """A route along the great circle (the WGS 84 geodesic) between two points: it sets the
    ground distance and the local course."""

    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False,
                              populate_by_name=True)

    from_: RoutePoint = Field(alias="from", description="Departure {lon, lat} [deg].")
    to: RoutePoint = Field(description="Destination {lon, lat} [deg].")

    @model_validator(mode="after")
    def _apart(self):
        try:
            import pyproj  # noqa: F401
        except ImportError:
            raise ValueError("the great circle needs pyproj: pip install "
                             "'doc-aero[weather]'") from None
        if self.distance < 1.0:
            raise ValueError("from and to are the same point: the route has no length")
        return self

    def core(self):
        """The core's :class:`~docopt_cli.weather.route.GreatCircle`."""
        from .route import GreatCircle

        return GreatCircle((self.from_.lon, self.from_.lat), (self.to.lon, self.to.lat))

    @property
    def distance(self) -> float:
        """Ground distance along the geodesic [m]."""
        return self.core().distance


class WeatherConfig(_Model):
    """Winds and temperatures from a forecast or reanalysis file (GRIB or NetCDF) on pressure
    levels, read once when the config is validated."""

    file: str = Field(max_length=4096, description="GRIB (1 or 2) or NetCDF file, relative "
                      "to the config: u and v (or eastward_wind, northward_wind) and/or t "
                      "(air_temperature) on pressure levels, optionally z (geopotential).")
    departure: dt.datetime = Field(description="Departure time with its time zone, e.g. "
                                   "2017-01-01T06:00Z (UTC).")
    member: int = Field(0, ge=0, le=100_000, description="Ensemble member (the file's member "
                        "number; 0 without an ensemble).")
    members: Literal["all"] | None = Field(None, description="all: one solve per ensemble "
                                           "member (instead of member).")
    hold_edges: bool = Field(False, description="Hold the edge values beyond the file's "
                             "levels, times and area instead of refusing the flight.")
    _source: Any = PrivateAttr(None)

    @field_validator("departure")
    @classmethod
    def _zone(cls, value: dt.datetime):
        if value.tzinfo is None or value.utcoffset() is None:
            raise ValueError("give the time zone, e.g. 2017-01-01T06:00Z for UTC")
        return value.astimezone(dt.timezone.utc)

    @model_validator(mode="after")
    def _read(self, info: ValidationInfo):
        from .read import WeatherFileError, read_weather

        if self.members is not None and self.member != 0:  # (0, the default: a dumped config)
            raise ValueError("give member or members: all, not both")
        base = (info.context or {}).get("base_dirs", {}).get("weather", Path("."))
        try:
            source = read_weather(Path(base) / self.file)
            # every member of a file has the same valid times
            grid = source.grid(self.member if self.members is None else source.members[0])
            t = self.departure_seconds
            if not grid.time[0] <= t <= grid.time[-1] and not self.hold_edges:
                raise WeatherFileError(
                    f"weather: {source.path}: departure {self.departure:%Y-%m-%dT%H:%MZ} "
                    f"is outside the file's times ({grid.covers()})")
        except WeatherFileError as exc:
            # reported under the section's name: "weather: <file>: <problem>"
            raise ValueError(str(exc).removeprefix("weather: ")) from None
        self._source = source
        return self

    @property
    def departure_seconds(self) -> float:
        """The departure [s since 1970-01-01T00:00Z]."""
        return self.departure.timestamp()

    @property
    def source(self):
        """The file as read (:class:`~docopt_cli.weather.read.WeatherSource`)."""
        return self._source

    def member_list(self) -> tuple[int, ...]:
        """The members to solve: the one asked for, or all of the file's."""
        return self._source.members if self.members == "all" else (self.member,)


def check_weather(cfg) -> None:
    """A config's ``weather`` against its mission (a solve's or a plan's).

    Raises
    ------
    ValueError
        One line per problem: a whole flight (not supported yet), winds given twice, a
        solve without ``mission.route``, a route that leaves the file's area or levels at
        departure.
    """
    from .grid import OutsideError

    w, m = cfg.weather, cfg.mission
    assert w is not None
    if getattr(m, "profile", "cruise") == "whole" and not hasattr(m, "distance"):
        raise ValueError("weather with profile: whole is not supported in plan yet (solve "
                         "flies it)")
    if m.wind is not None or getattr(m, "wind_file", None) is not None or \
            getattr(m, "wind_field", None) is not None:
        raise ValueError("weather: the file's winds replace mission.wind, mission.wind_file "
                         "and mission.wind_field: give one of them")
    source = w.source
    if m.air_density is not None and "t" in source.names:
        raise ValueError("weather: the file's temperature sets the air density: leave "
                         "mission.air_density out")
    route = getattr(m, "route", None)
    if route is None and hasattr(m, "distance"):
        raise ValueError("weather: needs mission.route: {from: {lon, lat}, to: {lon, lat}} "
                         "(where the flight goes through the file)")
    if route is None:
        return
    core = route.core()
    lon, lat, _ = core.points([0.0, route.distance])
    for member in w.member_list():
        try:
            source.grid(member).conditions(lon, lat, m.cruise_altitude,
                                           w.departure_seconds, hold_edges=w.hold_edges)
        except OutsideError as exc:
            raise ValueError(f"weather: {source.path}: {exc}") from None
