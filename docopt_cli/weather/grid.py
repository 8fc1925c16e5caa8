"""Gridded weather on pressure levels and its interpolation: plain numpy on SI floats.

A :class:`WeatherGrid` holds one member of a forecast or reanalysis on a regular
longitude/latitude grid: each variable (``u``, ``v`` wind components [m/s], ``t`` temperature
[K], ``z`` geopotential [m^2/s^2]) on its own set of pressure levels, at the file's valid
times. Values between the grid's points are

- bilinear in longitude and latitude (in degrees, the grid's own coordinates),
- linear in the logarithm of pressure,
- linear in time,

each wind component on its own (never through speed and direction). Outside the levels,
times or area a :class:`OutsideError` names what the grid covers, unless ``hold_edges``: then
the edge values hold. Nothing here reads files (see :mod:`docopt_cli.weather.read`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..atmosphere import (
    GAS_CONSTANT_AIR,
    HEAT_CAPACITY_RATIO,
    STANDARD_GRAVITY,
    geopotential_altitude,
)
from ..atmosphere import pressure as isa_pressure

#: The variables a grid may hold, with their meaning and unit.
VARIABLES = {"u": "eastward wind [m/s]", "v": "northward wind [m/s]",
             "t": "air temperature [K]", "z": "geopotential [m^2/s^2]"}


class OutsideError(ValueError):
    """A point outside the levels, times or area of a grid (the message says what it covers)."""


@dataclass(frozen=True)
class Levels:
    """One variable on its pressure levels.

    Attributes
    ----------
    pressure : ndarray
        Pressure levels, increasing [Pa].
    values : ndarray
        Values at ``(time, level, latitude, longitude)``, finite [the variable's SI unit].
    """

    pressure: np.ndarray
    values: np.ndarray

    def __post_init__(self):
        p = self.pressure
        if p.ndim != 1 or len(p) < 1 or np.any(p <= 0) or np.any(np.diff(p) <= 0):
            raise ValueError("levels: pressures must be positive and increase")
        if self.values.ndim != 4 or self.values.shape[1] != len(p):
            raise ValueError("levels: values must have shape (time, level, lat, lon)")


@dataclass(frozen=True)
class WeatherGrid:
    """One member of gridded weather on a regular longitude/latitude grid.

    Attributes
    ----------
    longitude : ndarray
        Longitudes, increasing, spanning less than 360 deg [deg east].
    latitude : ndarray
        Latitudes, increasing [deg north].
    time : ndarray
        Valid times, increasing [s since 1970-01-01T00:00Z].
    variables : dict of str to Levels
        ``u``, ``v``, ``t``, ``z`` (any of them) on their levels.
    periodic : bool
        Whether the longitudes go round the globe (the last column's neighbour to the east is
        the first one): a route across the grid's seam is inside.
    """

    longitude: np.ndarray
    latitude: np.ndarray
    time: np.ndarray
    variables: dict[str, Levels]
    periodic: bool = False
    _lon: np.ndarray = field(init=False, repr=False, compare=False)

    def __post_init__(self):
        lon, lat, t = self.longitude, self.latitude, self.time
        for name, c in (("longitude", lon), ("latitude", lat), ("time", t)):
            if c.ndim != 1 or len(c) < 1 or not np.all(np.isfinite(c)) or \
                    np.any(np.diff(c) <= 0):
                raise ValueError(f"weather grid: {name} must increase")
        if lon[-1] - lon[0] >= 360:
            raise ValueError("weather grid: longitudes must span less than 360 deg")
        for name, var in self.variables.items():
            if name not in VARIABLES:
                raise ValueError(f"weather grid: unknown variable {name!r}")
            if var.values.shape[0] != len(t) or var.values.shape[2:] != (len(lat), len(lon)):
                raise ValueError(f"weather grid: {name} does not match the grid's shape")
        # The longitudes the interpolation searches: the first column again at +360 deg when
        # the grid goes round the globe.
        object.__setattr__(self, "_lon", np.append(lon, lon[0] + 360.0) if self.periodic
                           else lon)

    @property
    def spacing(self) -> tuple[float, float]:
        """The smallest longitude and latitude steps [deg] (0 for a single line)."""
        def step(c):
            return float(np.diff(c).min()) if len(c) > 1 else 0.0
        return step(self.longitude), step(self.latitude)

    # -- what the grid covers, for messages ------------------------------------------------
    def covers(self, name: str | None = None) -> str:
        """What the grid covers (of the variable ``name``: its levels), in words."""
        lon = "all longitudes" if self.periodic else \
            f"longitudes {self.longitude[0]:g} to {self.longitude[-1]:g} deg"
        text = f"{lon}, latitudes {self.latitude[0]:g} to {self.latitude[-1]:g} deg, " \
               f"valid times {format_time(self.time[0])}"
        if len(self.time) > 1:
            text += f" to {format_time(self.time[-1])}"
        if name is not None:
            p = self.variables[name].pressure / 100
            text += f", {name} on {p[-1]:g} to {p[0]:g} hPa"
        return text

    # -- interpolation ------------------------------------------------------------------------
    def interpolate(self, name: str, longitude, latitude, pressure, time, *,
                    hold_edges: bool = False) -> np.ndarray:
        """The variable ``name`` at points: bilinear in longitude and latitude, linear in log
        pressure, linear in time.

        Parameters
        ----------
        name : str
            ``u``, ``v``, ``t`` or ``z``.
        longitude, latitude : array_like
            Where [deg]; any longitude (taken modulo 360).
        pressure : array_like
            Static pressure [Pa].
        time : array_like
            When [s since 1970-01-01T00:00Z].
        hold_edges : bool
            Hold the edge values beyond the grid's levels, times and area instead of raising.

        Returns
        -------
        ndarray
            The values, broadcast to the points' shape.

        Raises
        ------
        OutsideError
            For a point outside the grid, unless ``hold_edges``.
        """
        var = self.variables[name]
        lon, lat, p, t = np.broadcast_arrays(*(np.asarray(a, dtype=float) for a in
                                               (longitude, latitude, pressure, time)))
        i, fx = self._lon_cell(lon, hold_edges)
        j, fy = _cell(self.latitude, lat, "latitude", hold_edges, self, name)
        k, fz = _cell(np.log(var.pressure), np.log(p), "pressure", hold_edges, self, name)
        n, ft = _cell(self.time, t, "time", hold_edges, self, name)
        values = var.values
        nlon = len(self.longitude)
        i1 = (i + 1) % nlon if self.periodic else np.minimum(i + 1, nlon - 1)
        j1 = np.minimum(j + 1, len(self.latitude) - 1)
        k1 = np.minimum(k + 1, len(var.pressure) - 1)
        n1 = np.minimum(n + 1, len(self.time) - 1)
        out = np.zeros(lon.shape)
        for tn, wt in ((n, 1 - ft), (n1, ft)):
            for kk, wz in ((k, 1 - fz), (k1, fz)):
                for jj, wy in ((j, 1 - fy), (j1, fy)):
                    for ii, wx in ((i, 1 - fx), (i1, fx)):
                        out += wt * wz * wy * wx * values[tn, kk, jj, ii]
        return out

    def _lon_cell(self, lon, hold_edges):
        grid = self._lon
        lo = grid[0]
        x = lo + np.mod(lon - lo, 360.0)  # in [lo, lo + 360)
        if not self.periodic:
            beyond = x > grid[-1]
            if np.any(beyond):
                if not hold_edges:
                    where = float(np.asarray(lon)[beyond].flat[0])
                    raise OutsideError(f"longitude {_lon180(where):g} deg is outside the "
                                       f"file's area ({self.covers()})")
                # the nearer edge, going round the globe
                to_east_edge = x - grid[-1]
                to_west_edge = lo + 360.0 - x
                x = np.where(beyond, np.where(to_east_edge <= to_west_edge, grid[-1], lo), x)
        if len(grid) == 1:
            return np.zeros(x.shape, dtype=int), np.zeros(x.shape)
        c = np.minimum(np.searchsorted(grid, x, side="right") - 1, len(grid) - 2)
        c = np.maximum(c, 0)
        f = (x - grid[c]) / (grid[c + 1] - grid[c])
        return c, np.clip(f, 0.0, 1.0)

    # -- the atmosphere ---------------------------------------------------------------------
    def pressure_at(self, longitude, latitude, altitude, time, *,
                    hold_edges: bool = False) -> np.ndarray:
        """Static pressure [Pa] at a geometric altitude [m]: from the grid's geopotential where
        it has one (linear in log pressure between the levels whose interpolated geopotential
        brackets the altitude's), else the ISA pressure altitude."""
        if "z" not in self.variables:
            return np.asarray(isa_pressure(altitude), dtype=float) * np.ones(
                np.broadcast_shapes(*(np.shape(a) for a in (longitude, latitude, altitude,
                                                            time))))
        var = self.variables["z"]
        lon, lat, h, t = np.broadcast_arrays(*(np.asarray(a, dtype=float) for a in
                                               (longitude, latitude, altitude, time)))
        target = STANDARD_GRAVITY * np.asarray(geopotential_altitude(h))
        # geopotential at every level, at each point: decreasing with pressure
        phi = np.stack([self.interpolate("z", lon, lat, np.full(lon.shape, p), t,
                                         hold_edges=hold_edges) for p in var.pressure],
                       axis=-1)
        logp = np.log(var.pressure)
        out = np.empty(lon.shape)
        for idx in np.ndindex(lon.shape):
            col = phi[idx]
            # reversed: increasing geopotential, decreasing pressure
            x, y = col[::-1], logp[::-1]
            g = float(target[idx])
            if len(x) == 1 or np.any(np.diff(x) <= 0):
                if len(x) > 1:
                    raise OutsideError("the geopotential does not decrease with pressure at "
                                       f"longitude {float(lon[idx]):g}, latitude "
                                       f"{float(lat[idx]):g} deg")
            if not x[0] <= g <= x[-1]:
                if not hold_edges:
                    raise OutsideError(
                        f"altitude {float(h[idx]):.0f} m is outside the file's levels there "
                        f"(its geopotential spans {x[0] / STANDARD_GRAVITY:.0f} to "
                        f"{x[-1] / STANDARD_GRAVITY:.0f} m of geopotential altitude at "
                        f"longitude {float(lon[idx]):g}, latitude {float(lat[idx]):g} deg; "
                        f"{self.covers('z')})")
            out[idx] = math.exp(float(np.interp(g, x, y))) if len(x) > 1 else math.exp(y[0])
        return out

    def conditions(self, longitude, latitude, altitude, time, *,
                   hold_edges: bool = False) -> Conditions:
        """The weather at points of given geometric altitude [m] (see :class:`Conditions`)."""
        lon, lat, h, t = np.broadcast_arrays(*(np.asarray(a, dtype=float) for a in
                                               (longitude, latitude, altitude, time)))
        p = self.pressure_at(lon, lat, h, t, hold_edges=hold_edges)

        def get(name):
            if name not in self.variables:
                return None
            return self.interpolate(name, lon, lat, p, t, hold_edges=hold_edges)

        east, north, temp = get("u"), get("v"), get("t")
        if (east is None) != (north is None):
            raise ValueError("weather grid: u and v come together")
        return Conditions(lon, lat, t, p, east, north, temp)


@dataclass(frozen=True)
class Conditions:
    """The weather at points.

    Attributes
    ----------
    longitude, latitude : ndarray
        Where [deg].
    time : ndarray
        When [s since 1970-01-01T00:00Z].
    pressure : ndarray
        Static pressure [Pa].
    east, north : ndarray or None
        Wind components, where the air goes [m/s]; None without wind in the grid.
    temperature : ndarray or None
        Static temperature [K]; None without temperature in the grid (ISA applies).
    """

    longitude: np.ndarray
    latitude: np.ndarray
    time: np.ndarray
    pressure: np.ndarray
    east: np.ndarray | None
    north: np.ndarray | None
    temperature: np.ndarray | None

    @property
    def density(self) -> np.ndarray | None:
        """Air density ``p / (R T)`` [kg/m^3], or None without temperature."""
        return density(self.pressure, self.temperature) if self.temperature is not None \
            else None

    @property
    def speed_of_sound(self) -> np.ndarray | None:
        """``sqrt(gamma R T)`` [m/s], or None without temperature."""
        return speed_of_sound(self.temperature) if self.temperature is not None else None


def density(pressure, temperature):
    """Air density of the ideal gas, ``rho = p / (R T)``.

    Parameters
    ----------
    pressure : float or array_like
        Static pressure [Pa].
    temperature : float or array_like
        Static temperature [K].

    Returns
    -------
    float or ndarray
        Density [kg/m^3].
    """
    return np.asarray(pressure, dtype=float) / (GAS_CONSTANT_AIR *
                                               np.asarray(temperature, dtype=float))


def speed_of_sound(temperature):
    """Speed of sound ``a = sqrt(gamma R T)``.

    Parameters
    ----------
    temperature : float or array_like
        Static temperature [K].

    Returns
    -------
    float or ndarray
        Speed of sound [m/s].
    """
    return np.sqrt(HEAT_CAPACITY_RATIO * GAS_CONSTANT_AIR * np.asarray(temperature,
                                                                       dtype=float))


def _cell(grid, value, what, hold_edges, weather, name):
    """The cell of an increasing ``grid`` holding each value and the fraction across it (one
    grid point: index 0, fraction 0)."""
    lo, hi = grid[0], grid[-1]
    outside = (value < lo - 1e-9 * max(1.0, abs(lo))) | (value > hi + 1e-9 * max(1.0, abs(hi)))
    if np.any(outside) and not hold_edges:
        bad = float(value[outside].flat[0])
        if what == "pressure":
            shown = f"pressure {math.exp(bad) / 100:.1f} hPa"
            covers = weather.covers(name)
        elif what == "time":
            shown = f"time {format_time(bad)}"
            covers = weather.covers()
        else:
            shown = f"{what} {bad:g} deg"
            covers = weather.covers()
        raise OutsideError(f"{shown} is outside the file's {_AXIS_WORD[what]} ({covers})")
    if len(grid) == 1:
        return np.zeros(value.shape, dtype=int), np.zeros(value.shape)
    v = np.clip(value, lo, hi)
    c = np.clip(np.searchsorted(grid, v, side="right") - 1, 0, len(grid) - 2)
    return c, (v - grid[c]) / (grid[c + 1] - grid[c])


_AXIS_WORD = {"latitude": "area", "pressure": "levels", "time": "times"}


def _lon180(lon: float) -> float:
    return (lon + 180.0) % 360.0 - 180.0


def format_time(seconds: float) -> str:
    """A time in seconds since 1970 as ``2017-01-01T06:00Z`` (seconds shown when not zero)."""
    import datetime as dt

    t = dt.datetime(1970, 1, 1, tzinfo=dt.timezone.utc) + dt.timedelta(seconds=float(seconds))
    return t.strftime("%Y-%m-%dT%H:%M:%SZ" if t.second else "%Y-%m-%dT%H:%MZ")
