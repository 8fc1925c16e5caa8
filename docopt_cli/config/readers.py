"""The bounded readers of the data files a config names: the wind along a route
(:func:`read_wind_file`), a wind field over a city (:func:`read_wind_field`, CSV;
:func:`read_wind_field_netcdf`, NetCDF), the obstacles of a city (:func:`read_obstacles_csv`),
and the CSV of cells with units they share (:func:`read_unit_csv`).

Each reads its file whole up to a size limit (:func:`~docopt_cli.config.files.read_limited`),
counts rows before parsing them, reads every number with the one parser of quantities
(:mod:`~docopt_cli.config.quantities`) and raises ``ValueError`` with a message that starts
with the config field's name. The config models call them in validation, so that
``validate`` and ``solve``/``plan`` agree on a file.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from ..model import WindField
from .files import FileProblem, read_limited
from .quantities import UnitError, to_si

#: Units of the columns of a wind file, by header suffix (``speed_kn``, ``distance_km``).
WIND_FILE_SUFFIXES = {
    "m": ("length", 1.0), "km": ("length", 1000.0), "nmi": ("length", 1852.0),
    "mps": ("velocity", 1.0), "ms": ("velocity", 1.0), "kmh": ("velocity", 1.0 / 3.6),
    "kn": ("velocity", 1852.0 / 3600.0), "kt": ("velocity", 1852.0 / 3600.0),
    "mph": ("velocity", 0.44704), "deg": ("angle", math.pi / 180.0), "rad": ("angle", 1.0),
}
_WIND_COLUMNS = {"distance": "length", "headwind": "velocity", "crosswind": "velocity",
                 "speed": "velocity", "direction": "angle"}


def count_rows(text: str) -> int:
    """An upper bound on the number of CSV rows in ``text`` (lines ended by a line feed, a
    carriage return and line feed, or a lone carriage return, which the csv module also takes
    for a line end), counted without parsing."""
    return max(text.count("\n"), text.count("\r")) + 1


#: Most rows of a wind file along the route, or of a wind field's grid (counted before parsing).
MAX_WIND_ROWS = 4_000_000


def read_unit_csv(path: Path, label: str, kinds: dict[str, str], expected: str,
                  limit: int = 100_000_000, max_rows: int | None = MAX_WIND_ROWS
                  ) -> dict[str, np.ndarray]:
    """A CSV file of numbers whose header names columns of ``kinds`` (name -> ``"length"``,
    ``"velocity"`` or ``"angle"``), each with an optional unit suffix of
    :data:`WIND_FILE_SUFFIXES` (``distance_km``, ``u_kn``; without one: m, m/s, and degrees for
    angles). Every row must give every column a finite number, written as quantity strings
    write it (:func:`~docopt_cli.config.quantities.parse_number`), that stays finite in SI.
    At most ``max_rows`` rows, counted (with any line ending) before a row is parsed; the rows
    are parsed one at a time into compact arrays. Returns SI arrays by column.

    Raises
    ------
    ValueError
        With a message that starts with ``label:`` and names the file (and the line).
    """
    import csv
    import io
    from array import array

    from .quantities import parse_number

    def problem(text):
        return ValueError(f"{label}: {path}{'' if text.startswith(':') else ' '}{text}")

    try:
        text = read_limited(path, limit, f"{label.replace('_', ' ')}s").decode("utf-8-sig")
    except FileProblem as exc:
        raise problem("not found" if str(exc) == "no such file" else f": {exc}") from None
    except UnicodeDecodeError:
        raise problem("is not UTF-8 text") from None
    if max_rows is not None and count_rows(text) > max_rows + 2:  # before parsing them all
        raise problem(f"has more than {max_rows:,} rows")
    if "\x00" in text:
        raise problem("is not a text file (it holds NUL characters)")
    reader = csv.reader(io.StringIO(text, newline=""))
    try:
        header = next((r for r in reader if r and any(c.strip() for c in r)), None)
        if header is None:
            raise problem("needs a header and at least one row")
        columns: dict[str, tuple[int, float]] = {}
        for i, raw in enumerate(header):
            name = raw.strip().lower()
            base, _, suffix = name.partition("_") if name not in kinds else (name, "", "")
            if base not in kinds:
                raise problem(f"has a column doc-aero does not use: {raw.strip()[:40]!r} "
                              f"(expected {expected})")
            if base in columns:
                raise problem(f"has the column {base} twice")
            kind = kinds[base]
            if suffix:
                if suffix not in WIND_FILE_SUFFIXES or WIND_FILE_SUFFIXES[suffix][0] != kind:
                    raise problem(f"column {raw.strip()[:40]!r}: unknown unit suffix "
                                  f"{suffix[:20]!r} for a {kind}")
                factor = WIND_FILE_SUFFIXES[suffix][1]
            else:
                factor = math.pi / 180.0 if kind == "angle" else 1.0
            columns[base] = (i, factor)
        values = {name: array("d") for name in columns}
        for row in reader:
            if not row or not any(c.strip() for c in row):
                continue
            line = reader.line_num
            if len(row) != len(header):
                raise problem(f"line {line} has {len(row)} values, expected {len(header)}")
            for name, (i, factor) in columns.items():
                try:
                    value = parse_number(row[i]) * factor
                except UnitError as exc:
                    raise problem(f"line {line}: {name}: {exc}") from None
                if not math.isfinite(value):
                    raise problem(f"line {line}: {name}: {row[i].strip()[:30]!r} is too large "
                                  "(not a finite number in SI units)")
                values[name].append(value)
    except csv.Error as exc:
        raise problem(f"is not a valid CSV file ({exc})") from None
    if not values or not len(next(iter(values.values()))):
        raise problem("needs a header and at least one row")
    return {name: np.frombuffer(arr, dtype=float).copy() for name, arr in values.items()}


def read_wind_file(path: Path, limit: int = 100_000_000) -> dict[str, np.ndarray]:
    """A wind profile along the route from a CSV file: a column ``distance`` and either
    ``headwind`` (and optionally ``crosswind``) or ``speed`` and ``direction``, each name with an
    optional unit suffix (``distance_km``, ``headwind_kn``, ``direction_deg``; without one: m,
    m/s, and degrees for directions). Distances must increase. Returns SI arrays by column.

    Raises
    ------
    ValueError
        With a message that starts with ``wind_file:``.
    """
    def problem(text):
        return ValueError(f"wind_file: {path} {text}")

    data = read_unit_csv(path, "wind_file", _WIND_COLUMNS, "distance and headwind[, "
                         "crosswind] or speed and direction", limit, max_rows=MAX_WIND_ROWS)
    names = set(data)
    if "distance" not in names or not ({"headwind"} <= names or {"speed", "direction"} <= names):
        raise problem("needs the columns distance and headwind (crosswind optional), or "
                      "distance, speed and direction")
    if "headwind" in names and ({"speed", "direction"} & names):
        raise problem("gives both headwind and speed/direction columns: choose one form")
    d = data["distance"]
    if np.any(np.diff(d) <= 0) or d[0] < 0:
        raise problem("distances must start at 0 or more and increase from row to row")
    if "speed" in data and np.any(data["speed"] < 0):
        raise problem("wind speeds must be >= 0")
    for name in ("headwind", "crosswind", "speed"):
        if name in data and np.any(np.abs(data[name]) > 200):
            raise problem(f"{name} values must be within 200 m/s")
    return data


#: Largest obstacles file read [bytes] (about 10 million cylinders).
MAX_TABLE_BYTES = 400_000_000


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
