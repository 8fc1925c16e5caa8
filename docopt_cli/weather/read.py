"""Reading gridded weather (GRIB through cfgrib, NetCDF through the netCDF engines) into
:class:`~docopt_cli.weather.grid.WeatherGrid` objects: the edge between weather files and the
core.

Variables are recognized by their ECMWF short names (``u``, ``v``, ``t``, ``z``, and ``gh``,
geopotential height), the GRIB ``shortName`` attribute, or their CF standard names
(``eastward_wind``, ``northward_wind``, ``air_temperature``, ``geopotential``,
``geopotential_height``). Coordinates: ``latitude``/``lat``, ``longitude``/``lon``,
``isobaricInhPa``/``pressure_level``/``level``/``plev``/``pressure`` (with a pressure unit),
``valid_time``/``time``/``step``, and the ensemble member ``number``/``member``/
``realization``/``ensemble_member``.

Sizes are checked before any data are expanded: the file's size, then the variables' item
counts (the NetCDF header, or cfgrib's index of the GRIB messages) times eight bytes. Every
problem is a :class:`WeatherFileError` whose message is one line, ``weather: <file>:
<problem>``.
"""

from __future__ import annotations

import math
import os
import stat
import warnings
from collections import OrderedDict
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..atmosphere import STANDARD_GRAVITY
from .grid import Levels, WeatherGrid

#: Largest weather file read [bytes].
MAX_FILE_BYTES = 500_000_000
#: Largest amount of data expanded from it, as float64 [bytes] (all members of the variables
#: used).
MAX_DATA_BYTES = 400_000_000
#: Bytes of a GRIB file searched for the first message's ``GRIB`` signature.
SNIFF_BYTES = 65_536

#: Names by role: short names (also the GRIB ``shortName``) and CF standard names.
SHORT_NAMES = {"u": "u", "v": "v", "t": "t", "z": "z", "gh": "gh"}
STANDARD_NAMES = {"eastward_wind": "u", "northward_wind": "v", "air_temperature": "t",
                  "geopotential": "z", "geopotential_height": "gh"}
LON_NAMES = ("longitude", "lon")
LAT_NAMES = ("latitude", "lat")
LEVEL_NAMES = ("isobaricInhPa", "pressure_level", "level", "plev", "pressure", "isobaric")
TIME_NAMES = ("valid_time", "time", "step")
MEMBER_NAMES = ("number", "member", "realization", "ensemble_member")

#: Pressure units of a level coordinate -> Pa.
PRESSURE_UNITS = {"pa": 1.0, "pascal": 1.0, "pascals": 1.0, "hpa": 100.0, "hectopascal": 100.0,
                  "hectopascals": 100.0, "mbar": 100.0, "millibar": 100.0, "millibars": 100.0,
                  "mb": 100.0, "kpa": 1000.0}
#: Units of the variables -> (factor, offset) to SI; no unit: SI.
SPEED_UNITS = {"m s**-1": 1.0, "m s-1": 1.0, "m/s": 1.0, "m.s-1": 1.0, "meter second-1": 1.0,
               "meters/second": 1.0, "knots": 1852.0 / 3600.0, "knot": 1852.0 / 3600.0,
               "kt": 1852.0 / 3600.0, "kn": 1852.0 / 3600.0}
TEMPERATURE_UNITS = {"k": 0.0, "kelvin": 0.0, "degk": 0.0, "degc": 273.15, "celsius": 273.15,
                     "degree_celsius": 273.15, "c": 273.15}
GEOPOTENTIAL_UNITS = {"m**2 s**-2": 1.0, "m2 s-2": 1.0, "m^2/s^2": 1.0, "m2/s2": 1.0,
                      "m^2 s^-2": 1.0}
HEIGHT_UNITS = {"gpm": STANDARD_GRAVITY, "m": STANDARD_GRAVITY}
#: Plausible ranges of the values, in SI (a wrong unit, or a fill value left in).
RANGES = {"u": (-250.0, 250.0), "v": (-250.0, 250.0), "t": (120.0, 350.0),
          "z": (-5e4, 1e6)}


class WeatherFileError(ValueError):
    """A weather file that cannot be used: the message is ``weather: <file>: <problem>``."""


@dataclass(frozen=True)
class WeatherSource:
    """What a weather file holds, read and checked: every member of the variables used.

    Attributes
    ----------
    path : Path
        The file.
    format : str
        ``"grib"`` or ``"netcdf"``.
    members : tuple of int
        The ensemble members (the file's member numbers; ``(0,)`` without an ensemble).
    names : dict of str to str
        Role (``u``, ``v``, ``t``, ``z``) -> the variable's name in the file.
    grids : dict of int to WeatherGrid
        Member -> its grid.
    """

    path: Path
    format: str
    members: tuple[int, ...]
    names: dict[str, str]
    grids: dict[int, WeatherGrid]

    def grid(self, member: int) -> WeatherGrid:
        """The grid of ``member``.

        Raises
        ------
        WeatherFileError
            When the file has no such member (naming those it has).
        """
        if member not in self.grids:
            raise WeatherFileError(f"weather: {self.path}: member {member} is not in the file "
                                   f"(it has {_members_text(self.members)})")
        return self.grids[member]


def _members_text(members) -> str:
    if len(members) == 1:
        return f"only member {members[0]}"
    if list(members) == list(range(members[0], members[-1] + 1)):
        return f"members {members[0]} to {members[-1]}"
    return "members " + ", ".join(map(str, members))


#: The files read last in this process, by resolved path, size and modification time: the
#: cases of a sweep (and the members of an ensemble) read their file once per worker.
_SOURCES: OrderedDict = OrderedDict()
#: How many files :data:`_SOURCES` keeps.
SOURCE_CACHE_SIZE = 2


def clear_weather_cache() -> None:
    """Forget the files :func:`read_weather` keeps, so that the next read reads the file."""
    _SOURCES.clear()


def read_weather(path) -> WeatherSource:
    """Read a GRIB or NetCDF weather file (or take it from the cache of the last
    :data:`SOURCE_CACHE_SIZE` files read, when it has not changed since).

    Parameters
    ----------
    path : str or Path
        The file (GRIB 1 or 2, NetCDF 3 or 4).

    Returns
    -------
    WeatherSource

    Raises
    ------
    WeatherFileError
        One line, ``weather: <file>: <problem>``.
    """
    path = Path(path)
    try:
        info = path.stat()
        key: tuple | None = (str(path.resolve()), info.st_size, info.st_mtime_ns, str(path))
    except (OSError, RuntimeError):
        key = None  # reported by the reading
    if key is not None and key in _SOURCES:
        _SOURCES.move_to_end(key)
        return _SOURCES[key]
    source = _read(path)
    if key is not None:
        _SOURCES[key] = source
        while len(_SOURCES) > SOURCE_CACHE_SIZE:
            _SOURCES.popitem(last=False)
    return source


def _read(path: Path) -> WeatherSource:
    def problem(text):
        return WeatherFileError(f"weather: {path}: {text}")

    head, size = _sniff(path, problem)
    suffix = path.suffix.lower()
    if head[:3] == b"CDF" or head[:8] == b"\x89HDF\r\n\x1a\n":
        kind = "netcdf"
    elif b"GRIB" in head:
        kind = "grib"
    elif suffix in (".grib", ".grb", ".grib1", ".grib2", ".grb2"):
        raise problem(f"is not a GRIB file (no GRIB message in its first {SNIFF_BYTES:,} "
                      "bytes)")
    elif suffix in (".nc", ".nc4", ".netcdf", ".cdf"):
        raise problem("cannot be read as NetCDF: it starts with neither CDF nor the HDF5 "
                      "signature")
    else:
        raise problem("is neither GRIB nor NetCDF")
    try:
        import xarray  # noqa: F401
    except ImportError:
        raise problem("reading weather files needs xarray: pip install "
                      "'doc-aero[weather]'") from None
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        if kind == "grib":
            arrays, datasets = _open_grib(path, problem)
            declared = None
        else:
            arrays, datasets, declared = _open_netcdf(path, size, problem)
        try:
            return _build(path, kind, arrays, declared, problem)
        finally:
            for ds in datasets:
                ds.close()


def _sniff(path: Path, problem) -> tuple[bytes, int]:
    """The first bytes of a regular file and its size, refusing what is not one or too big."""
    flags = os.O_RDONLY | getattr(os, "O_NONBLOCK", 0) | getattr(os, "O_NOCTTY", 0)
    try:
        fd = os.open(path, flags)
    except FileNotFoundError:
        raise problem("not found") from None
    except IsADirectoryError:
        raise problem("is a folder, not a file") from None
    except OSError as exc:
        raise problem(f"cannot read ({exc.strerror})") from None
    try:
        info = os.fstat(fd)
        if not stat.S_ISREG(info.st_mode):
            raise problem("is not a regular file (a folder, device, FIFO or socket)")
        if info.st_size > MAX_FILE_BYTES:
            raise problem(f"is {info.st_size / 1e6:,.0f} MB, more than the "
                          f"{MAX_FILE_BYTES / 1e6:g} MB a weather file may hold (cut it to "
                          "the route's area, levels and times)")
        head = os.read(fd, SNIFF_BYTES)
    except OSError as exc:
        raise problem(f"cannot read ({exc.strerror})") from None
    finally:
        os.close(fd)
    if not head:
        raise problem("is empty")
    return head, info.st_size


def _reason(exc: BaseException) -> str:
    text = str(exc).strip()
    return text.splitlines()[0][:120] if text else type(exc).__name__


def _open_grib(path: Path, problem):
    try:
        import cfgrib
    except ImportError:
        raise problem("is GRIB, which needs cfgrib and eccodes: pip install "
                      "'doc-aero[weather]'") from None
    import logging

    log = logging.getLogger("cfgrib")
    level, log.level = log.level, logging.CRITICAL + 1  # its tracebacks of skipped messages
    try:
        # indexpath "": no index file written next to the data (read-only folders, CI)
        datasets = cfgrib.open_datasets(str(path), backend_kwargs={"indexpath": ""},
                                        cache=False)
    except Exception as exc:  # ecCodes and cfgrib raise many kinds for damaged files
        raise problem(f"cannot be read as GRIB ({_reason(exc)})") from None
    finally:
        log.level = level
    arrays: dict = {}
    for ds in datasets:
        for name, var in ds.data_vars.items():
            role = _role(str(name), var.attrs)
            if role is None:
                continue
            # The same variable on several kinds of level: the one on pressure levels, with
            # the most of them.
            if role in arrays and _level_count(arrays[role]) >= _level_count(var):
                continue
            arrays[role] = var
    return arrays, datasets


def _level_count(var) -> int:
    name = _level_coordinate(var)
    if name is None:
        return -1
    return int(var[name].size)


def _open_netcdf(path: Path, size: int, problem):
    from ..config.files import FileProblem, read_limited
    from ..config.netcdf import HeaderError, read_header

    try:
        raw = read_limited(path, MAX_FILE_BYTES, "weather files")
    except FileProblem as exc:
        raise problem(str(exc)) from None
    try:
        header = read_header(path, raw)
    except HeaderError as exc:
        raise problem(str(exc)) from None
    del raw
    import xarray

    try:
        ds = xarray.open_dataset(path, engine="scipy" if header.format == "classic" else
                                 "netcdf4", decode_times=True, decode_timedelta=True,
                                 mask_and_scale=True)
    except Exception as exc:  # xarray and its backends raise many kinds for damaged files
        raise problem(f"cannot be read as NetCDF ({_reason(exc)})") from None
    arrays = {}
    for name, var in ds.data_vars.items():
        role = _role(str(name), var.attrs)
        if role is not None and role not in arrays:
            arrays[role] = var
    declared = {role: header.items(str(var.name)) * 8 for role, var in arrays.items()
                if str(var.name) in header.variables}
    return arrays, [ds], declared


def _role(name: str, attrs) -> str | None:
    standard = str(attrs.get("standard_name", "")).strip()
    if standard in STANDARD_NAMES:
        return STANDARD_NAMES[standard]
    short = str(attrs.get("GRIB_shortName", name)).strip()
    return SHORT_NAMES.get(short, SHORT_NAMES.get(name))


def _find(var, names) -> str | None:
    """The first of ``names`` that is a coordinate (or dimension) of ``var``."""
    for n in names:
        if n in var.coords or n in var.dims:
            return n
    return None


def _level_coordinate(var) -> str | None:
    """The pressure-level coordinate of ``var``: one of :data:`LEVEL_NAMES`, such a name with
    a suffix (``plev_2``, ``level1``, as files with several level sets name them), or a
    coordinate whose standard name is ``air_pressure``."""
    found = _find(var, LEVEL_NAMES)
    if found is not None:
        return found
    for name in [*var.dims, *var.coords]:
        name = str(name)
        base = name.rstrip("0123456789").rstrip("_")
        if base in LEVEL_NAMES or (name in var.coords and
                                   var[name].attrs.get("standard_name") == "air_pressure"):
            return name
    return None


def _build(path: Path, kind: str, arrays: dict, declared, problem) -> WeatherSource:
    if "z" in arrays:  # geopotential itself, rather than its height, where both are given
        arrays.pop("gh", None)
    has_wind = "u" in arrays and "v" in arrays
    if not has_wind and "t" not in arrays:
        found = sorted({str(v.name) for v in arrays.values()})
        raise problem("has no wind (u and v, or eastward_wind and northward_wind) and no "
                      "temperature (t, air_temperature)" +
                      (f"; it has only {', '.join(found)}" if found else ""))
    if ("u" in arrays) != ("v" in arrays):
        one = "u" if "u" in arrays else "v"
        raise problem(f"has {one} but not the other wind component")
    # Limits before anything is expanded.
    total = 0
    for role, var in arrays.items():
        total += declared.get(role, var.size * 8) if declared is not None else var.size * 8
    if total > MAX_DATA_BYTES:
        dims = ", ".join(f"{d} {n}" for d, n in arrays[next(iter(arrays))].sizes.items())
        raise problem(f"declares {total / 1e6:,.0f} MB of data ({dims}): more than the "
                      f"{MAX_DATA_BYTES / 1e6:g} MB doc-aero reads (cut it to the route's "
                      "area, levels and times)")
    # a geopotential height read as such (its units, metres times g0), then used as z
    parts = {role: _variable(role, var, problem) for role, var in arrays.items()}
    if "gh" in parts:
        parts["z"], arrays["z"] = parts.pop("gh"), arrays.pop("gh")
    ref_role = "u" if has_wind else "t"
    ref = parts[ref_role]
    for role, part in parts.items():
        for axis in ("lon", "lat", "time", "members"):
            a, b = getattr(part, axis), getattr(ref, axis)
            if len(a) != len(b) or not np.allclose(a, b, rtol=0, atol=1e-9):
                raise problem(f"{arrays[role].name} and {arrays[ref_role].name} are on "
                              f"different {_AXIS_TEXT[axis]}: doc-aero needs one grid")
    lon, order, periodic = _longitudes(ref.lon, problem)
    lat = ref.lat
    lat_order = np.arange(len(lat))
    if len(lat) > 1 and lat[1] < lat[0]:
        lat_order = lat_order[::-1]
    lat = lat[lat_order]
    if np.any(np.diff(lat) <= 0) or lat[0] < -90 or lat[-1] > 90:
        raise problem("latitudes must be within -90 to 90 deg and increase or decrease "
                      "strictly")
    times = ref.time
    if np.any(np.diff(times) <= 0):
        raise problem("valid times must increase strictly")
    grids = {}
    members = tuple(int(m) for m in ref.members)
    for mi, member in enumerate(members):
        variables = {}
        for role, part in parts.items():
            values = part.values[mi][:, :, lat_order][:, :, :, order]
            variables[role] = Levels(part.pressure, values)
        grids[member] = WeatherGrid(lon, lat, times, variables, periodic)
    names = {role: str(var.name) for role, var in arrays.items()}
    return WeatherSource(path, kind, members, names, grids)


_AXIS_TEXT = {"lon": "longitudes", "lat": "latitudes", "time": "valid times",
              "members": "ensemble members"}


@dataclass(frozen=True)
class _Part:
    lon: np.ndarray
    lat: np.ndarray
    time: np.ndarray
    members: np.ndarray
    pressure: np.ndarray  # increasing [Pa]
    values: np.ndarray  # (member, time, level, lat, lon), SI


def _numbers(coord, what, problem) -> np.ndarray:
    values = np.asarray(coord.values)
    if values.dtype.kind not in "iuf":
        raise problem(f"{what} holds {values.dtype} values, not numbers")
    values = values.astype(float).ravel()
    if not np.all(np.isfinite(values)):
        raise problem(f"{what} has values that are not finite numbers")
    return values


def _seconds(values, what, problem) -> np.ndarray:
    values = np.asarray(values)
    if values.dtype.kind == "M":
        return values.astype("datetime64[ns]").astype(np.int64).astype(float) / 1e9
    raise problem(f"{what} is not a date and time (give CF units such as 'hours since "
                  "2017-01-01 00:00')")


def _variable(role: str, var, problem) -> _Part:
    name = str(var.name)
    lon_name, lat_name = _find(var, LON_NAMES), _find(var, LAT_NAMES)
    if lon_name is None or lat_name is None:
        raise problem(f"{name} has no longitude and latitude coordinates (looked for "
                      f"{'/'.join(LON_NAMES)} and {'/'.join(LAT_NAMES)}; only regular "
                      "longitude/latitude grids are read)")
    for c in (lon_name, lat_name):
        if c not in var.dims or var[c].ndim != 1:
            raise problem(f"{name}: {c} must be a one-dimensional coordinate of its own "
                          "dimension (only regular longitude/latitude grids are read, not "
                          "projected grids with 2-D latitudes and longitudes)")
    level_name = _level_coordinate(var)
    if level_name is None:
        raise problem(f"{name} has no pressure-level coordinate (looked for "
                      f"{'/'.join(LEVEL_NAMES)})")
    level = var[level_name]
    unit = str(level.attrs.get("units", "")).strip()
    if not unit:
        raise problem(f"the level coordinate {level_name} of {name} has no units (give hPa "
                      "or Pa)")
    if unit.lower() not in PRESSURE_UNITS:
        raise problem(f"the level coordinate {level_name} of {name} has the unit "
                      f"{unit[:30]!r}, not a pressure (hPa, Pa, mbar)")
    pressure = _numbers(level, f"level coordinate {level_name}", problem) * \
        PRESSURE_UNITS[unit.lower()]
    if np.any(pressure <= 0):
        raise problem(f"level coordinate {level_name} has pressures that are not positive")
    # time: valid times along the dimension that varies
    time_dims = [d for d in ("time", "step", "valid_time") if d in var.dims]
    time_dims = [d for d in time_dims if var.sizes[d] > 1] or time_dims[:1]
    if len(time_dims) > 1:
        raise problem(f"{name} varies along both {time_dims[0]} and {time_dims[1]} (several "
                      "forecast runs): select one run")
    if time_dims:
        tdim = time_dims[0]
        if "valid_time" in var.coords and var["valid_time"].dims == (tdim,):
            times = _seconds(var["valid_time"].values, "valid_time", problem)
        elif tdim == "step":
            if "time" not in var.coords or var["time"].ndim != 0:
                raise problem(f"{name}: steps without a forecast reference time")
            ref = _seconds(var["time"].values, "time", problem)
            steps = np.asarray(var["step"].values)
            if steps.dtype.kind != "m":
                raise problem("step is not a time interval")
            times = ref + steps.astype("timedelta64[ns]").astype(np.int64) / 1e9
        else:
            times = _seconds(var[tdim].values, tdim, problem)
    else:
        tcoord = next((c for c in ("valid_time", "time") if c in var.coords), None)
        if tcoord is None:
            raise problem(f"{name} has no time coordinate (looked for "
                          f"{'/'.join(TIME_NAMES)})")
        times = _seconds(var[tcoord].values, tcoord, problem).reshape(1)
        if "step" in var.coords and var["step"].ndim == 0 and tcoord == "time":
            step = np.asarray(var["step"].values)
            if step.dtype.kind == "m":
                times = times + step.astype("timedelta64[ns]").astype(np.int64) / 1e9
        tdim = None
    member_name = _find(var, MEMBER_NAMES)
    if member_name is not None:
        members = _numbers(var[member_name], f"member coordinate {member_name}", problem)
        mdim = member_name if member_name in var.dims else None
    else:
        members, mdim = np.zeros(1), None
    if np.any(members != np.round(members)) or len(set(members)) != len(members):
        raise problem(f"member coordinate {member_name} must hold distinct whole numbers")
    used = {lon_name, lat_name, level_name, tdim, mdim}
    other = [d for d in var.dims if d not in used]
    for d in other:
        if var.sizes[d] != 1:
            raise problem(f"{name} varies along {d} ({var.sizes[d]} values), which doc-aero "
                          "does not read: select one")
    data = var.squeeze(other, drop=True) if other else var
    if level_name not in data.dims:  # one level, as a scalar coordinate
        data = data.expand_dims(level_name)
    if tdim is None:
        data = data.expand_dims("_time")
    if mdim is None:
        data = data.expand_dims("_member")
    data = data.transpose(mdim or "_member", tdim or "_time", level_name, lat_name, lon_name)
    try:
        values = np.asarray(data.values, dtype=float)
    except Exception as exc:  # decoding or reading the data failed
        raise problem(f"{name}: cannot be read ({_reason(exc)})") from None
    values = values * 1.0  # a writable copy
    units = str(var.attrs.get("units", "")).strip()
    values = _to_si(role, name, units, values, problem)
    if not np.all(np.isfinite(values)):
        count = int((~np.isfinite(values)).sum())
        raise problem(f"{name} has {count:,} values that are not finite numbers (missing "
                      "values): doc-aero needs a complete grid")
    lo, hi = RANGES["z" if role == "gh" else role]
    if values.min() < lo or values.max() > hi:
        raise problem(f"{name} has values from {values.min():.6g} to {values.max():.6g} in SI "
                      f"units, outside the plausible {lo:g} to {hi:g} (a wrong unit?)")
    # levels increasing in pressure
    order = np.argsort(pressure)
    pressure = pressure[order]
    if np.any(np.diff(pressure) <= 0):
        raise problem(f"level coordinate {level_name} of {name} has a pressure twice")
    values = values[:, :, order]
    lon = _numbers(var[lon_name], lon_name, problem)
    lat = _numbers(var[lat_name], lat_name, problem)
    return _Part(lon, lat, np.asarray(times, dtype=float), members, pressure, values)


def _to_si(role, name, units, values, problem):
    key = units.lower()
    if role in ("u", "v"):
        table, what = SPEED_UNITS, "speed"
    elif role == "t":
        if not units:
            return values
        if key not in TEMPERATURE_UNITS:
            raise problem(f"{name}: unknown temperature unit {units[:30]!r}")
        return values + TEMPERATURE_UNITS[key]
    elif role == "gh":
        table, what = HEIGHT_UNITS, "geopotential height"
    else:
        table, what = GEOPOTENTIAL_UNITS, "geopotential"
    if not units:
        return values * (STANDARD_GRAVITY if role == "gh" else 1.0)
    if units not in table and key not in table:
        raise problem(f"{name}: unknown {what} unit {units[:30]!r}")
    return values * table.get(units, table.get(key, 1.0))


def _longitudes(lon: np.ndarray, problem) -> tuple[np.ndarray, np.ndarray, bool]:
    """Increasing longitudes from the file's (0..360 or -180..180, either way round), the
    order of the file's columns that gives them, and whether they go round the globe."""
    n = len(lon)
    order = np.arange(n)
    if n > 1 and ((lon[1] - lon[0]) % 360.0) > 180.0:  # decreasing
        order = order[::-1]
    raw = lon[order]
    offsets = np.mod(raw - raw[0], 360.0)
    if n > 1 and (np.any(np.diff(offsets) <= 0) or offsets[-1] >= 360):
        raise problem("longitudes must increase or decrease strictly and span less than "
                      "360 deg")
    start = ((raw[0] + 180.0) % 360.0) - 180.0  # in [-180, 180)
    out = start + offsets
    periodic = False
    if n > 2:
        step = np.diff(offsets)
        periodic = bool(np.allclose(step, step[0], rtol=1e-6) and
                        math.isclose(offsets[-1] + step[0], 360.0, rel_tol=1e-6))
    return out, order, periodic
