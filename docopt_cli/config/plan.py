"""Config models of ``doc-aero plan``: the mission from start to goal, the city and the planner."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Any, ClassVar, Literal, Union

from pydantic import (
    Field,
    PrivateAttr,
    TypeAdapter,
    ValidationInfo,
    field_validator,
    model_validator,
)

from ..model import UniformWind, WindField
from ..weather.config import WeatherConfig, check_weather
from .files import FileProblem, read_limited
from .flight import check_profile
from .quantities import Length, UnitError, to_si
from .solve import MAX_WIND_ROWS, FlightMission, WindConfig, _MissionConfig, _Model

Point = Annotated[list[Length], Field(min_length=2, max_length=2)]
Box = Annotated[list[Point], Field(min_length=2, max_length=2)]


class GeoPoint(_Model):
    """A point given by longitude and latitude (WGS 84) [deg]."""

    lon: float = Field(ge=-180, le=180, description="Longitude [deg], east positive.")
    lat: float = Field(ge=-90, le=90, description="Latitude [deg], north positive.")


#: A point in the city frame [x, y] [m] or a {lon, lat} mapping [deg] (see PlanMission).
Place = Union[Point, GeoPoint]
_POINT = TypeAdapter(Point)


class FootprintsConfig(_Model):
    """A file of building footprints and how to read their heights."""

    file: str = Field(description="GeoJSON (buildings) or OpenStreetMap extract (osm), "
                                  "relative to the config.")
    height_property: str = Field("height", max_length=100,
                                 description="Property holding the height [m, or a string "
                                             "with m or ft].")
    level_height: Length = Field(3.0, gt=0, description="Height of one level, times "
                                 "building:levels when there is no height [m].")
    default_height: Length | None = Field(None, ge=0, description="Height of buildings with "
                                          "neither [m]; required when some have neither.")


#: Largest obstacles file read [bytes] (about 10 million cylinders).
MAX_TABLE_BYTES = 400_000_000


class PlanMission(FlightMission):
    """A flight from ``start`` to ``goal`` through a city, at constant altitude (or the whole
    flight along the planned route, ``profile: whole``)."""

    start: Place = Field(description="Start [x, y] in the city frame [m], or {lon, lat} "
                                     "[deg].")
    goal: Place = Field(description="Goal [x, y] in the city frame [m], or {lon, lat} [deg].")

    @field_validator("start", "goal", mode="wrap")
    @classmethod
    def _place(cls, value, handler):
        # A mapping is a {lon, lat}; anything else an [x, y]: one kind of error each, with
        # its own path (mission.start.lat, mission.start.0), not both members of the union.
        if isinstance(value, (dict, GeoPoint)):
            return GeoPoint.model_validate(value)
        return _POINT.validate_python(value)
    wind: WindConfig | None = Field(None, description="A uniform wind over the city: {speed, "
                                    "direction} (where it blows from, degrees from north).")
    wind_field: str | None = Field(None, description="CSV of a wind field over the city: a "
                                   "regular grid of x, y [m, city frame] and u, v (east and "
                                   "north components, where the air goes) [m/s].")
    _field: Any = PrivateAttr(None)

    @model_validator(mode="after")
    def _wind_by_direction(self, info: ValidationInfo):
        if self.wind is not None and self.wind.speed is None:
            raise ValueError("wind: a plan needs the wind as speed and direction (headwind and "
                             "crosswind depend on each segment's heading)")
        if self.wind is not None and self.wind_field is not None:
            raise ValueError("give at most one of wind and wind_field")
        check_profile(self)
        if self.profile == "whole" and (self.wind is not None or self.wind_field is not None):
            raise ValueError("profile: a whole flight along a planned route is flown in still "
                             "air for now (the route's legs have winds of their own)")
        if self.wind_field is not None:
            base = (info.context or {}).get("base_dirs", {}).get("mission", Path("."))
            path = Path(base) / self.wind_field
            if path.suffix.lower() in (".nc", ".nc4", ".netcdf", ".cdf"):
                self._field = read_wind_field_netcdf(path)
            else:
                self._field = read_wind_field(path)
        return self

    @property
    def altitude_candidates(self) -> tuple[float, ...]:
        """The cruise altitude, as the one candidate [m]."""
        return (self.altitude,)

    def core_wind(self) -> UniformWind | WindField | None:
        """The wind as the core's :class:`~docopt_cli.model.UniformWind` or
        :class:`~docopt_cli.model.WindField`, or None for still air."""
        if self._field is not None:
            return self._field
        if self.wind is None or self.wind.speed is None or self.wind.direction is None:
            return None
        return UniformWind.from_speed_direction(self.wind.speed, self.wind.direction)


#: Most points of a wind field's grid (rows of its CSV form).
MAX_FIELD_POINTS = MAX_WIND_ROWS
#: Closest grid lines of a wind field [m].
MIN_FIELD_SPACING = 1.0


def read_wind_field(path: Path, limit: int = 200_000_000) -> WindField:
    """A wind field from a CSV file: one row per point of a rectilinear grid (every x with every
    y, spacings free, lines at least :data:`MIN_FIELD_SPACING` apart; rows in any order), columns
    ``x``, ``y`` (city frame [m]) and ``u``, ``v`` (east and north components of the wind's
    velocity, where the air goes [m/s]), each with an optional unit suffix (``x_km``,
    ``u_kn``).

    Raises
    ------
    ValueError
        With a message that starts with ``wind_field:``.
    """
    import numpy as np

    from .solve import read_unit_csv

    def problem(text):
        return ValueError(f"wind_field: {path} {text}")

    kinds = {"x": "length", "y": "length", "u": "velocity", "v": "velocity"}
    data = read_unit_csv(path, "wind_field", kinds, "x, y, u and v", limit,
                         max_rows=MAX_FIELD_POINTS)
    missing = [name for name in kinds if name not in data]
    if missing:
        raise problem(f"needs the columns x, y, u and v (missing: {', '.join(missing)})")
    xs, ix = np.unique(data["x"], return_inverse=True)
    ys, iy = np.unique(data["y"], return_inverse=True)
    if len(xs) < 2 or len(ys) < 2:
        raise problem("needs at least two distinct x and two distinct y values (a grid)")
    if len(xs) * len(ys) > max(len(data["x"]), MAX_FIELD_POINTS):  # before it is allocated
        raise problem(f"is not a regular grid: {len(xs):,} x values times {len(ys):,} y values "
                      f"need {len(xs) * len(ys):,} rows, it has {len(data['x']):,}")
    seen = np.zeros((len(ys), len(xs)), dtype=np.int64)
    np.add.at(seen, (iy, ix), 1)
    if seen.max() > 1:
        j, i = np.argwhere(seen > 1)[0]
        raise problem(f"gives the point x={xs[i]:g} m, y={ys[j]:g} m more than once")
    if seen.min() == 0:
        j, i = np.argwhere(seen == 0)[0]
        raise problem(f"is not a regular grid: no row for x={xs[i]:g} m, y={ys[j]:g} m "
                      f"({len(xs)} x values times {len(ys)} y values need {seen.size:,} "
                      f"rows, it has {len(data['x']):,})")
    east = np.empty(seen.shape)
    north = np.empty(seen.shape)
    east[iy, ix] = data["u"]
    north[iy, ix] = data["v"]
    return _checked_field(xs, ys, east, north, problem)


def _checked_field(xs, ys, east, north, problem) -> WindField:
    """The field, once its grid lines are far enough apart and its winds plausible."""
    import numpy as np

    for name, c in (("x", xs), ("y", ys)):
        if len(c) < 2:
            raise problem("needs at least two distinct x and two distinct y values (a grid)")
        gap = float(np.diff(c).min())
        if gap < MIN_FIELD_SPACING:
            k = int(np.argmin(np.diff(c)))
            raise problem(f"has {name} values only {gap:.3g} m apart ({c[k]:g} and "
                          f"{c[k + 1]:g} m): grid lines must be at least "
                          f"{MIN_FIELD_SPACING:g} m apart (a unit suffix missing, such as "
                          f"{name}_km?)")
    bad = ~(np.isfinite(east) & np.isfinite(north))
    if bad.any():
        j, i = np.argwhere(bad)[0]
        raise problem(f"has winds that are not finite numbers ({int(bad.sum()):,} points, "
                      f"e.g. x={xs[i]:g} m, y={ys[j]:g} m: a missing value?)")
    speed = np.hypot(east, north)
    if speed.max() > 200:
        j, i = np.unravel_index(int(np.argmax(speed)), speed.shape)
        raise problem(f"wind speeds must be within 200 m/s ({speed[j, i]:.4g} m/s at "
                      f"x={xs[i]:g} m, y={ys[j]:g} m)")
    return WindField(np.asarray(xs, dtype=float), np.asarray(ys, dtype=float),
                     np.asarray(east, dtype=float), np.asarray(north, dtype=float))


#: Units of a NetCDF wind field's coordinates and components (``units`` attributes; none: SI).
NETCDF_LENGTHS = {"m": 1.0, "meter": 1.0, "meters": 1.0, "metre": 1.0, "metres": 1.0,
                  "km": 1000.0, "kilometer": 1000.0, "kilometers": 1000.0}
NETCDF_SPEEDS = {"m s-1": 1.0, "m/s": 1.0, "m s**-1": 1.0, "meter second-1": 1.0,
                 "km/h": 1.0 / 3.6, "km h-1": 1.0 / 3.6, "knots": 1852.0 / 3600.0,
                 "knot": 1852.0 / 3600.0, "kt": 1852.0 / 3600.0, "kn": 1852.0 / 3600.0}
#: Largest NetCDF wind field read [bytes] (the file, and the data its header declares for the
#: variables read).
MAX_NETCDF_BYTES = 200_000_000


def read_wind_field_netcdf(path: Path) -> WindField:
    """A wind field from a NetCDF file (through xarray, the ``netcdf`` extra): variables ``u``
    and ``v`` (or ``eastward_wind`` and ``northward_wind``) on the coordinate variables ``x``
    and ``y`` of the city frame (numeric, at least two values each, strictly increasing or
    decreasing), in either order; other dimensions of length 1 (a time, a level) are dropped.
    ``units`` attributes are honoured (m or km; m s-1, km/h or knots).

    The header is read first (:mod:`~docopt_cli.config.netcdf`): the variables' types and
    dimensions are checked and the grid's size (the product of the dimensions' lengths times
    the item size) is limited before xarray reads any data.

    Raises
    ------
    ValueError
        With a message that starts with ``wind_field:``.
    """
    import numpy as np

    from .netcdf import HeaderError, read_header

    def problem(text):
        return ValueError(f"wind_field: {path} {text}")

    try:
        raw = read_limited(path, MAX_NETCDF_BYTES, "NetCDF wind fields")
    except FileProblem as exc:
        text = str(exc)
        if text == "no such file":
            raise problem("not found") from None
        if text.startswith("file is too large"):
            raise problem(f"is over {MAX_NETCDF_BYTES / 1e6:g} MB, more than a NetCDF wind "
                          "field may hold") from None
        if "folder" in text or "regular" in text:
            raise problem("is not a regular file (a folder, device, FIFO or socket)") from None
        raise problem(text) from None
    try:
        header = read_header(path, raw)
    except HeaderError as exc:
        raise problem(str(exc)) from None
    del raw
    names = [n for n in (("u", "v"), ("eastward_wind", "northward_wind"))
             if n[0] in header.variables and n[1] in header.variables]
    if not names:
        found = ", ".join(list(header.variables)[:10]) or "none"
        raise problem(f"needs the variables u and v (or eastward_wind and northward_wind); it "
                      f"has {found}")
    u_name, v_name = names[0]
    for name in ("x", "y"):
        var = header.variables.get(name)
        if var is None:
            raise problem(f"has no coordinate variable {name}: the grid's {name} values (metres "
                          "in the city frame) must be given, not taken as 0, 1, 2, ...")
        if not var.numeric:
            raise problem(f"coordinate {name} holds {var.kind} values (text), not numbers")
        if var.dims != (name,):
            raise problem(f"coordinate {name} has dimensions {var.dims}: expected ({name!r},)")
        if header.dims[name] < 2:
            raise problem(f"needs at least two {name} values (a grid); it has "
                          f"{header.dims[name]}")
    for name in (u_name, v_name):
        var = header.variables[name]
        if not var.numeric:
            raise problem(f"{name} holds {var.kind} values (text), not numbers")
        if not {"x", "y"} <= set(var.dims) or len(set(var.dims)) != len(var.dims) or any(
                header.dims[d] != 1 for d in var.dims if d not in ("x", "y")):
            raise problem(f"{name} has dimensions {var.dims}: expected x and y (select one "
                          "time and level first)")
    points = header.dims["x"] * header.dims["y"]
    declared = sum(header.items(n) * header.variables[n].itemsize
                   for n in (u_name, v_name, "x", "y"))
    if points > MAX_FIELD_POINTS or declared > MAX_NETCDF_BYTES:
        raise problem(f"declares a grid of {header.dims['x']:,} x {header.dims['y']:,} = "
                      f"{points:,} points ({declared / 1e6:,.0f} MB of data): at most "
                      f"{MAX_FIELD_POINTS:,} points and {MAX_NETCDF_BYTES / 1e6:.0f} MB")
    try:
        import xarray
    except ImportError:
        raise problem("is NetCDF, which needs xarray: pip install 'doc-aero[netcdf]'") from None
    keep = {u_name, v_name, "x", "y"}
    try:
        ds = xarray.open_dataset(path, engine="scipy" if header.format == "classic" else
                                 "netcdf4", decode_times=False, decode_timedelta=False,
                                 drop_variables=[n for n in header.variables if n not in keep])
    except Exception as exc:  # xarray and its backends raise many kinds for damaged files
        raise problem(f"cannot be read as NetCDF ({_reason(exc)})") from None

    def scaled(attrs, table, name, what):
        unit = str(attrs.get("units", "")).strip()
        if unit and unit not in table:
            raise problem(f"{name}: unknown {what} unit {unit[:40]!r}")
        return table.get(unit, 1.0) if unit else 1.0

    def numbers(var, name):
        try:
            values = np.asarray(var.values)
        except Exception as exc:  # decoding or reading the data failed
            raise problem(f"{name}: cannot be read ({_reason(exc)})") from None
        if values.dtype.kind not in "iuf":
            raise problem(f"{name} holds {values.dtype.kind!r}-type values, not numbers")
        return values.astype(float)

    with ds:
        fields = []
        for name in (u_name, v_name):
            wind = ds[name]
            wind = wind.squeeze([str(d) for d in wind.dims if d not in ("x", "y")], drop=True)
            values = numbers(wind.transpose("y", "x"), name)
            fields.append(values * scaled(wind.attrs, NETCDF_SPEEDS, name, "speed"))
        coords = []
        for name in ("x", "y"):
            c = ds[name]
            coords.append(numbers(c, name) * scaled(c.attrs, NETCDF_LENGTHS, name, "length"))
    xs, ys = coords
    east, north = fields
    for name, c in (("x", xs), ("y", ys)):
        if not np.isfinite(c).all():
            raise problem(f"coordinate {name} has values that are not finite numbers")
    # Decreasing coordinates are reversed (with the winds), so that the grid increases.
    if xs[1] < xs[0]:
        xs, east, north = xs[::-1], east[:, ::-1], north[:, ::-1]
    if ys[1] < ys[0]:
        ys, east, north = ys[::-1], east[::-1], north[::-1]
    if np.any(np.diff(xs) <= 0) or np.any(np.diff(ys) <= 0):
        raise problem("needs x and y coordinates that are finite and strictly monotonic")
    return _checked_field(xs, ys, east, north, problem)


def _reason(exc: Exception) -> str:
    """The first line of an exception's message (at most 100 characters), or its type."""
    text = str(exc).strip()
    return text.splitlines()[0][:100] if text else type(exc).__name__


class ObstacleConfig(_Model):
    """One cylinder of restricted airspace."""

    x: Length = Field(description="Centre x [m].")
    y: Length = Field(description="Centre y [m].")
    radius: Length = Field(gt=0, description="Radius [m].")
    height: Length = Field(ge=0, description="Height above the ground [m].")


#: Most cylinders of a random city (a million fit in about 40 MB).
MAX_RANDOM_BUILDINGS = 2_000_000


class RandomCityConfig(_Model):
    """The paper's random city: uniform placement, radius and height."""

    buildings: int = Field(ge=0, le=MAX_RANDOM_BUILDINGS, description="Number of cylinders "
                           "(at most 2,000,000).")
    extent: Point = Field(description="[width, depth] of the city from the origin [m].")
    radius: Point = Field(description="[min, max] radius [m].")
    height: Point = Field(description="[min, max] height [m].")
    seed: int | None = Field(None, ge=0, description="Seed of the city's random generator "
                                                     "(a whole number >= 0).")

    @model_validator(mode="after")
    def _ranges(self):
        if min(self.extent) <= 0:
            raise ValueError("extent: width and depth must be > 0")
        for name in ("radius", "height"):
            lo, hi = getattr(self, name)
            if lo > hi or lo < 0 or (name == "radius" and lo <= 0):
                raise ValueError(f"{name}: must be [min, max] with 0 < min <= max")
        return self


class CityConfig(_Model):
    """Restricted airspace: explicit cylinders, a CSV file of them, or a random city."""

    obstacles: list[ObstacleConfig] | None = Field(None, description="Explicit cylinders.")
    obstacles_file: str | None = Field(None, description="CSV file with columns x, y, radius, "
                                                         "height [m], relative to the config.")
    random: RandomCityConfig | None = Field(None, description="A seeded random city.")
    extent: Point | Box | None = Field(None, description="[width, depth] of the planning area "
                                       "from the origin, or [[xmin, ymin], [xmax, ymax]] [m].")
    clearance: Length = Field(0.0, ge=0, description="Added to every blocking radius, and a "
                                                     "buffer around every footprint and zone "
                                                     "[m].")
    buildings: str | FootprintsConfig | None = Field(None, description="GeoJSON file of "
                                                     "building footprints.")
    osm: str | FootprintsConfig | None = Field(None, description="OpenStreetMap extract "
                                               "(.osm.pbf) whose buildings are read.")
    no_fly_zones: str | None = Field(None, description="GeoJSON file of no-fly zones "
                                                       "(properties floor, ceiling, name).")
    origin: GeoPoint | None = Field(None, description="Origin of the local frame {lon, lat} "
                                                      "[deg]; default the start.")
    input_crs: str | None = Field(None, max_length=200, description="CRS of files that name "
                                  "none (default longitude/latitude, EPSG:4326).")

    _obstacles_from_file: Any = PrivateAttr(None)

    @model_validator(mode="after")
    def _one_source(self, info: ValidationInfo):
        given = [n for n in ("obstacles", "obstacles_file", "random")
                 if getattr(self, n) is not None]
        if len(given) > 1 or not (given or self.geographic):
            raise ValueError("give exactly one of obstacles, obstacles_file and random, or none "
                             "of them with buildings, osm or no_fly_zones")
        if self.extent is not None and isinstance(self.extent[0], list):
            (x0, y0), (x1, y1) = self.extent
            if not (x0 < x1 and y0 < y1):
                raise ValueError("extent: [[xmin, ymin], [xmax, ymax]] needs xmin < xmax and "
                                 "ymin < ymax")
        elif self.extent is not None and min(self.extent) <= 0:
            raise ValueError("extent: width and depth must be > 0 (the planning area runs from "
                             "the origin to [width, depth])")
        if self.obstacles_file is not None:
            # Read and check the file now, so that ``validate`` and ``plan`` agree on it. The
            # file is relative to the file that names it (the section file, if there is one).
            base = (info.context or {}).get("base_dirs", {}).get("city", Path("."))
            self._obstacles_from_file = read_obstacles_csv(Path(base) / self.obstacles_file)
        return self

    @property
    def geographic(self) -> bool:
        """Whether the city has footprints or zones (files in geographic or projected CRSs)."""
        return any(getattr(self, n) is not None for n in ("buildings", "osm", "no_fly_zones"))

    def to_core(self):
        """The cylinders as the core's :class:`~docopt_cli.planning.cities.City` (an empty one
        when the city has only footprints and zones)."""
        import numpy as np

        from ..planning.cities import City, random_city

        extent: tuple[float, float] | None = None
        if self.extent is not None and not isinstance(self.extent[0], list):
            extent = (float(self.extent[0]), float(self.extent[1]))
        if self.random is not None:
            r = self.random
            city = random_city(r.buildings, r.extent, r.radius, r.height,
                               np.random.default_rng(r.seed))
            return City(city.x, city.y, city.radius, city.height,
                        extent if extent is not None else (r.extent[0], r.extent[1]))
        if self.obstacles is not None:
            arr = np.array([[o.x, o.y, o.radius, o.height] for o in self.obstacles],
                           dtype=float).reshape(-1, 4)
        elif self._obstacles_from_file is not None:
            arr = self._obstacles_from_file
        elif self.geographic:
            arr = np.empty((0, 4))
        else:
            raise ValueError("the obstacles file was not read: validate the config with "
                             "load_config")
        return City(arr[:, 0], arr[:, 1], arr[:, 2], arr[:, 3], extent)


#: Most rows of an obstacles file (counted before parsing; 400 MB holds about this many).
MAX_OBSTACLE_ROWS = 10_000_000
#: Columns of an obstacles file, in metres.
OBSTACLE_COLUMNS = ("x", "y", "radius", "height")


def read_obstacles_csv(path: Path, limit: int = MAX_TABLE_BYTES):
    """Cylinders from a CSV file with a header ``x,y,radius,height`` (metres, or strings with
    units), as an array of shape (n, 4).

    The file is read whole up to ``limit`` bytes; a UTF-8 byte-order mark (as Excel writes)
    and spaces around the column names are accepted; every row must have the four values,
    finite, with ``radius > 0`` and ``height >= 0``; other columns are refused.

    Raises
    ------
    ValueError
        With a message that starts with ``obstacles_file:`` (the field), for a missing or
        unreadable file, wrong columns or a bad row.
    """
    import csv
    import io
    from array import array

    import numpy as np

    from .solve import count_rows

    def problem(text):
        return ValueError(f"obstacles_file: {path} {text}")

    try:
        data = read_limited(path, limit, "obstacle files")
    except FileProblem as exc:
        if str(exc) == "no such file":
            raise problem("not found") from None
        raise problem(f": {exc}") from None
    try:
        text = data.decode("utf-8-sig")
    except UnicodeDecodeError:
        raise problem("is not UTF-8 text") from None
    if count_rows(text) > MAX_OBSTACLE_ROWS + 2:  # counted before a row is parsed
        raise problem(f"has more than {MAX_OBSTACLE_ROWS:,} rows")
    if "\x00" in text:
        raise problem("is not a text file (it holds NUL characters)")
    reader = csv.reader(io.StringIO(text, newline=""))
    rows = array("d")
    try:
        header = [h.strip().lower() for h in next(reader, [])]
        missing = [c for c in OBSTACLE_COLUMNS if c not in header]
        if missing:
            raise problem(f"lacks the column(s) {', '.join(missing)} (the header must name "
                          f"{', '.join(OBSTACLE_COLUMNS)})")
        extra = [h[:40] for h in header if h not in OBSTACLE_COLUMNS]
        if extra:
            raise problem(f"has column(s) doc-aero does not use: {', '.join(extra[:5])} "
                          f"(expected {', '.join(OBSTACLE_COLUMNS)})")
        where = [header.index(c) for c in OBSTACLE_COLUMNS]
        for row in reader:
            line = reader.line_num
            if not row or all(not cell.strip() for cell in row):
                continue
            if len(row) != len(header):
                raise problem(f"line {line} has {len(row)} values, expected {len(header)}")
            values = []
            for name, k in zip(OBSTACLE_COLUMNS, where):
                try:
                    values.append(to_si(row[k], "length"))
                except UnitError as exc:
                    raise problem(f"line {line}: {name}: {exc}") from None
            if values[2] <= 0:
                raise problem(f"line {line}: radius: must be > 0, not {values[2]:g}")
            if values[3] < 0:
                raise problem(f"line {line}: height: must be >= 0, not {values[3]:g}")
            rows.extend(values)
    except csv.Error as exc:
        raise problem(f"is not a valid CSV file ({exc})") from None
    return np.frombuffer(rows, dtype=float).copy().reshape(-1, 4)


#: Units of a memory size [bytes].
BYTE_UNITS = {"b": 1.0, "kb": 1e3, "mb": 1e6, "gb": 1e9, "tb": 1e12, "kib": 2.0 ** 10,
              "mib": 2.0 ** 20, "gib": 2.0 ** 30, "tib": 2.0 ** 40}


def _bytes(value):
    """A memory size in bytes from a number (bytes) or a string ``"<number> <unit>"``."""
    import math
    import re

    if value is None:
        return value
    if isinstance(value, bool):
        raise ValueError("expected a number of bytes or a string such as \"8 GB\", not a "
                         "boolean")
    if isinstance(value, (int, float)):
        if not math.isfinite(float(value)):
            raise ValueError("must be a finite number of bytes")
        return float(value)
    if isinstance(value, str):
        m = re.fullmatch(r"\s*(\d+(?:\.\d*)?|\.\d+)(?:[eE]([+-]?\d{1,2}))?\s*([A-Za-z]*)\s*",
                         value)
        unit = m.group(3).lower() if m else ""
        if m is None or (unit not in BYTE_UNITS and unit != ""):
            raise ValueError(f"cannot read {value[:40]!r} as a memory size (write e.g. "
                             "\"8 GB\" or \"512 MiB\")")
        number = float(m.group(1)) * (10.0 ** int(m.group(2)) if m.group(2) else 1.0)
        return number * BYTE_UNITS.get(unit, 1.0)
    raise ValueError(f"expected a number of bytes or a string such as \"8 GB\", got "
                     f"{type(value).__name__}")


class PlannerConfig(_Model):
    """Path planner and budget."""

    algorithm: Literal["rrt_star", "informed_rrt_star", "visibility"] = Field(
        "rrt_star", description="rrt_star (the paper's), informed_rrt_star, or visibility "
                                "(the exact shortest path).")
    samples: int = Field(1000, ge=1, le=10_000_000, description="Sample budget.")
    time_limit: float | None = Field(None, gt=0, description="Wall-time budget of the "
                                     "planner's search and shortcutting [s].")
    sampling: Literal["gaussian", "uniform"] = Field("gaussian", description="Sampling "
                                                     "distribution (the paper: gaussian).")
    seed: int | None = Field(0, ge=0, description="Seed of the planner's random generator "
                                                  "(a whole number >= 0).")
    shortcut: bool = Field(False, description="Shorten the path found.")
    reference: bool = Field(False, description="Also compute the exact optimum and report the "
                                               "suboptimality.")
    steer: Length | None = Field(None, gt=0, description="Longest tree edge [m].")
    sigma: Length | None = Field(None, gt=0, description="Gaussian sampling spread [m].")
    memory_limit: float | str | None = Field(
        None, description="Memory the planners may use [bytes] (a number, or a string such as "
        "\"8 GB\" or \"512 MiB\"), 1 MB to 1 PB; by default half the memory available.")

    @field_validator("memory_limit", mode="before")
    @classmethod
    def _memory(cls, value):
        size = _bytes(value)
        if size is not None and not 1e6 <= size <= 1e15:
            raise ValueError(f"must be between 1 MB and 1 PB, not {size:.3g} bytes")
        return size

    def to_core(self):
        """The core's planner settings."""
        from ..planning.plan import PlannerSettings

        return PlannerSettings(algorithm=self.algorithm, samples=self.samples,
                               time_limit=self.time_limit, sampling=self.sampling,
                               seed=self.seed, shortcut=self.shortcut,
                               reference=self.reference, steer=self.steer, sigma=self.sigma,
                               memory_limit=None if self.memory_limit is None
                               else float(self.memory_limit))


#: How far beyond the city's data a start or goal may lie before a warning asks whether
#: longitude and latitude were swapped [m] (or a few times the data's own size, if larger).
FAR_FROM_DATA = 50_000.0


def _far_from_the_data(geo) -> list[str]:
    """A warning for each of start and goal that lies far beyond the footprints and zones (a
    sign of swapped longitude and latitude)."""
    import numpy as np

    shapes = getattr(geo.city, "shapes", None)
    if shapes is None or not len(shapes):
        return []
    import shapely

    x0, y0, x1, y1 = shapely.total_bounds(shapes)
    limit = max(FAR_FROM_DATA, 3.0 * float(np.hypot(x1 - x0, y1 - y0)))
    frame = getattr(geo.city, "frame", None)
    out = []
    for name, p in (("start", geo.start), ("goal", geo.goal)):
        near = (min(max(p[0], x0), x1), min(max(p[1], y0), y1))  # the data's nearest point
        far = float(np.hypot(p[0] - near[0], p[1] - near[1]))
        if far > limit and frame is not None:
            # Said as the geodesic: far from the origin the frame's plane stretches distances
            # (5,019 km in the plane for Helsinki's swapped goal, 4,754 km on the ellipsoid).
            from pyproj import Geod

            (lon0, lon1), (lat0, lat1) = frame.to_lonlat(np.array([near[0], p[0]]),
                                                         np.array([near[1], p[1]]))
            far = Geod(ellps="WGS84").inv(lon0, lat0, lon1, lat1)[2]
        if far > limit:
            out.append(f"mission.{name} lies {far / 1000:,.0f} km from the city's footprints "
                       f"and zones (which span {np.hypot(x1 - x0, y1 - y0) / 1000:,.1f} km): "
                       "are its longitude and latitude swapped? ({lon, lat} is longitude "
                       "first)")
    return out


class PlanConfig(_MissionConfig):
    """``doc-aero plan``: an aircraft, its costs, a start and a goal in a city."""

    EXTRA_SECTIONS: ClassVar[tuple] = ("city", "planner")

    mission: PlanMission
    city: CityConfig
    planner: PlannerConfig = PlannerConfig()
    weather: WeatherConfig | None = Field(None, description=(
        "Winds and temperatures from a GRIB or NetCDF file: the wind field over the city at "
        "the cruise altitude and departure time {file, departure, member, hold_edges}."))

    _geo: Any = PrivateAttr(None)
    _weather_air: Any = PrivateAttr(None)

    @model_validator(mode="after")
    def _consistent(self, info: ValidationInfo):
        self._check_mission(self.mission)
        self._check_whole()
        m, c = self.mission, self.city
        if m.wind_field is not None and self.planner.algorithm == "visibility":
            raise ValueError("planner.algorithm: visibility is exact only in still air or a "
                             "uniform wind; with mission.wind_field use informed_rrt_star "
                             "(which starts from the exact still-air route) or rrt_star")
        if c.geographic or isinstance(m.start, GeoPoint) or isinstance(m.goal, GeoPoint):
            # Footprints, zones and the projection are read and checked here, where the
            # mission's start (the default origin) is known.
            from ..geo.build import build_city

            base = (info.context or {}).get("base_dirs", {}).get("city", Path("."))
            self._geo = build_city(self, Path(base))
            warnings = (info.context or {}).get("warnings")
            if warnings is not None:
                warnings.extend(_far_from_the_data(self._geo))
        elif c.extent is not None and isinstance(c.extent[0], list):
            raise ValueError("city.extent: [[xmin, ymin], [xmax, ymax]] needs geographic input "
                             "(footprints, zones or a start in lon/lat); give [width, depth]")
        if self.weather is not None:  # the field over the city, as a wind_field file's
            from ..weather.plan import plan_weather

            check_weather(self)
            if self.weather.members is not None:
                raise ValueError("weather.members: a plan takes one member")
            self._weather_air = plan_weather(self)
            self.mission._field = self._weather_air.field
            if self.mission._field is not None and self.planner.algorithm == "visibility":
                raise ValueError("planner.algorithm: visibility is exact only in still air or "
                                 "a uniform wind; with weather use informed_rrt_star or "
                                 "rrt_star")
        return self

    def cruise_mission(self, distance: float):
        """The core's cruise mission, with the weather file's air where it has temperature."""
        mission = super().cruise_mission(distance)
        air = self._weather_air
        if air is None or air.air_density is None:
            return mission
        import dataclasses

        return dataclasses.replace(mission, air_density=air.air_density,
                                   speed_of_sound=air.speed_of_sound)

    def endpoints(self):
        """Start and goal in the city frame [m], as arrays."""
        import numpy as np

        if self._geo is not None:
            return self._geo.start, self._geo.goal
        return (np.asarray(self.mission.start, dtype=float),
                np.asarray(self.mission.goal, dtype=float))

    def core_city(self):
        """The core's city: a :class:`~docopt_cli.planning.cities.City` of cylinders, or a
        :class:`~docopt_cli.planning.cities.PolygonCity` with geographic input."""
        return self._geo.city if self._geo is not None else self.city.to_core()
