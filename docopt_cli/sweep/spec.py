"""The sweep file: a base config and the cases made from it.

A sweep file names a ``base`` config (solve or plan, relative to the sweep file) and how cases
differ from it: ``vary`` (a full factorial over dotted field paths, each a list or
``{start, stop, num}``), ``zip`` (fields varied together), ``cases`` (a CSV file, one row per
case, columns are field paths) and, for plan configs, ``routes`` (a vertiport network: a CSV
of ``name, x, y`` and the ordered pairs to fly, all or from a CSV). Every given part is one
axis of the product that makes the cases.

:func:`load_sweep` reads and checks the file and the files it names; the cases themselves are
validated against the config models by :mod:`docopt_cli.sweep.cases`.
"""

from __future__ import annotations

import csv
import hashlib
import io
import itertools
import json
import math
import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Literal

from pydantic import BaseModel, ConfigDict, Field, ValidationError, field_validator

from ..config.errors import ConfigError, format_errors
from ..config.files import FileProblem, load_document, read_limited, read_yaml
from ..config.plan import PlanConfig
from ..config.solve import SECTIONS

#: Sections a field path may start with.
PLAN_SECTIONS = SECTIONS + ("city", "planner", "weather")
#: Largest CSV file a sweep reads (cases, points, pairs) [bytes].
MAX_CSV_BYTES = 50_000_000
#: Largest number of cases in one sweep.
MAX_CASES = 10_000_000
#: Largest ``num`` of a range.
MAX_RANGE = 1_000_000

#: Fields of which a config gives exactly one (or at most one): setting one in a case drops
#: the others from the base.
EITHER_OR = (
    ("mission.initial_weight", "mission.initial_mass"),
    ("mission.initial_charge", "mission.initial_soc"),
    ("mission.reserve_soc", "mission.reserve_charge"),
    ("city.obstacles", "city.obstacles_file", "city.random"),
)
#: Fields that name a file a case reads: a path, or a mapping whose ``file`` is one
#: (footprints). Their contents are part of a sweep's inputs hash and of each case's id.
FILE_FIELDS = ("city.obstacles_file", "city.buildings", "city.osm", "city.no_fly_zones",
               "mission.wind_file", "mission.wind_field")
#: Largest file a sweep hashes [bytes] (the readers' own limits are lower).
MAX_HASHED_BYTES = 4_000_000_000

_PATH = re.compile(r"^[a-z_][a-z0-9_]*(\.[a-z_][a-z0-9_]*)+$")


class _Model(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)


class Range(_Model):
    """Evenly spaced values from ``start`` to ``stop`` (both included), as numpy's linspace.

    ``start`` and ``stop`` are numbers or strings with the same unit (``"100 km"``)."""

    start: float | str = Field(description="First value (a number, or a string with units).")
    stop: float | str = Field(description="Last value, in the unit of start.")
    num: int = Field(ge=1, le=MAX_RANGE, description="Number of values.")

    def values(self) -> list:
        """The values, as numbers or as strings in the unit of ``start``."""
        import numpy as np

        a, unit_a = _split(self.start)
        b, unit_b = _split(self.stop)
        if unit_a != unit_b:
            raise ValueError(f"start and stop must be written in the same unit "
                             f"({unit_a or 'none'} and {unit_b or 'none'})")
        xs = [float(x) for x in np.linspace(a, b, self.num)]
        return xs if not unit_a else [f"{x!r} {unit_a}" for x in xs]


def _split(value) -> tuple[float, str]:
    """A range end as a finite number and its unit, the number read as every quantity's is
    (:func:`~docopt_cli.config.quantities.number_and_unit`: ``1_000``, ``30,5``, ``1e400`` and
    ``inf`` are refused here, not passed on to each case)."""
    from ..config.quantities import number_and_unit

    if isinstance(value, (int, float)) and not isinstance(value, bool):
        if not math.isfinite(value):
            raise ValueError(f"{value!r} is not a finite number")
        return float(value), ""
    return number_and_unit(str(value))


class Routes(_Model):
    """A vertiport network: points and the ordered pairs flown between them."""

    points: str = Field(description="CSV file with columns name, x, y [m], relative to the "
                                    "sweep file.")
    pairs: str = Field("all", description="all (every ordered pair), or a CSV file with "
                                          "columns origin, destination.")


class SweepFile(_Model):
    """A sweep: a base config and the cases made from it."""

    name: str | None = Field(None, max_length=200, description="Name of the sweep (default: "
                                                               "the file's stem).")
    base: str = Field(description="Solve or plan config, relative to the sweep file.")
    vary: dict[str, list[Any] | Range] = Field(
        default_factory=dict, description="Full factorial: field path -> values.")
    zip_: dict[str, list[Any]] = Field(default_factory=dict, alias="zip",
                                       description="Fields varied together (equal lengths).")
    cases: str | None = Field(None, description="CSV file: one row per case, columns are "
                                                "field paths.")
    routes: Routes | None = Field(None, description="Plan only: a vertiport network.")
    cases_per_task: int | None = Field(None, ge=1, le=100_000, description="Cases per task "
                                       "(default: chosen from the number of cases).")

    @field_validator("name")
    @classmethod
    def _plain_name(cls, value: str | None):
        # The folder outputs/<name>/: one plain component, never a path out of outputs/.
        if value is not None and (value in ("", ".", "..") or any(
                c in value for c in "/\\\0") or not value.isprintable()):
            raise ValueError(f"{value[:60]!r} is not a plain folder name (no / or \\, not . "
                             "or ..; give --out to write elsewhere)")
        return value

    @field_validator("vary", "zip_")
    @classmethod
    def _paths(cls, value: dict):
        for path in value:
            _check_path(path)
        return value


def _check_path(path: str) -> None:
    if not isinstance(path, str) or not _PATH.match(path):
        raise ValueError(f"{path!r} is not a field path (section.field, e.g. "
                         "mission.distance)")
    section = path.split(".")[0]
    if section not in PLAN_SECTIONS:
        raise ValueError(f"{path!r}: unknown section {section!r} (one of "
                         f"{', '.join(PLAN_SECTIONS)})")


@dataclass(frozen=True)
class Case:
    """One case: its number, the fields it sets (raw values, as written) and, for routes,
    the names of its origin and destination."""

    index: int
    values: dict[str, Any]
    origin: str | None = None
    destination: str | None = None

    def label(self) -> str:
        """How messages name the case."""
        parts = []
        if self.origin is not None:
            parts.append(f"{self.origin} -> {self.destination}")
        parts += [f"{k}={_short(v)}" for k, v in self.values.items()
                  if not (self.origin is not None and k in ("mission.start", "mission.goal"))]
        return f"case {self.index}" + (f" ({', '.join(parts)})" if parts else "")


def _short(value) -> str:
    text = json.dumps(value) if not isinstance(value, str) else value
    return text if len(text) <= 40 else text[:37] + "..."


@dataclass
class Sweep:
    """A loaded sweep file: the base config's data, its kind and the cases."""

    path: Path
    name: str
    spec: SweepFile
    base_path: Path
    base_data: dict
    base_sources: dict
    kind: Literal["solve", "plan"]
    cases: list[Case]
    varied: list[str]
    digests: dict[str, Any] = field(default_factory=dict)

    @property
    def base_dirs(self) -> dict:
        """Folder of each section's file, for files the sections name (obstacles_file)."""
        return {name: str(Path(self.base_sources.get(name, self.base_path)).parent)
                for name in self.base_data}

    @property
    def base_hash(self) -> str:
        """SHA-256 of the base config as read (sections inlined) and of the files it names."""
        text = json.dumps({"base": self.base_data, "files": self.digests.get("base_files", {})},
                          sort_keys=True, default=str)
        return hashlib.sha256(text.encode()).hexdigest()

    @property
    def inputs_hash(self) -> str:
        """SHA-256 of everything the results depend on: the base, every case and the content
        of every file a case reads."""
        h = hashlib.sha256(self.base_hash.encode())
        h.update(json.dumps(self.digests.get("files", {}), sort_keys=True).encode())
        for case in self.cases:
            h.update(json.dumps([case.values, case.origin, case.destination],
                                sort_keys=True, default=str).encode())
            h.update(b"\n")
        return h.hexdigest()


def _read_csv(path: Path, what: str) -> tuple[list[str], list[list[str]]]:
    try:
        data = read_limited(path, MAX_CSV_BYTES, "sweep CSV files")
    except FileProblem as exc:
        raise ConfigError(f"{what}: {path}: {exc}") from None
    try:
        text = data.decode("utf-8-sig")
    except UnicodeDecodeError:
        raise ConfigError(f"{what}: {path}: not UTF-8 text") from None
    try:
        rows = list(csv.reader(io.StringIO(text, newline="")))
    except csv.Error as exc:
        raise ConfigError(f"{what}: {path}: not a valid CSV file ({exc})") from None
    rows = [r for r in rows if r and any(c.strip() for c in r)]
    if not rows:
        raise ConfigError(f"{what}: {path}: the file is empty (it needs a header row)")
    header = [h.strip() for h in rows[0]]
    body = []
    for line, row in enumerate(rows[1:], start=2):
        if len(row) != len(header):
            raise ConfigError(f"{what}: {path}: line {line} has {len(row)} values, expected "
                              f"{len(header)}")
        body.append([c.strip() for c in row])
    return header, body


def _cell(text: str):
    """A CSV cell as a config value: empty is None (the base's value), JSON lists are lists,
    anything else stays text (numbers with or without units, as in YAML strings)."""
    if text == "":
        return None
    if text.startswith("["):
        try:
            value = json.loads(text)
        except ValueError:
            return text
        if _depth(value) > MAX_CELL_DEPTH:
            raise RecursionError("nested too deeply")
        return value
    return text


#: Deepest nesting of lists in a cases cell (a config value nests two or three deep).
MAX_CELL_DEPTH = 16


def _depth(value) -> int:
    """How deeply lists (and mappings) nest in ``value``, without recursion."""
    deepest, stack = 0, [(value, 1)]
    while stack:
        item, depth = stack.pop()
        if isinstance(item, (list, dict)):
            deepest = max(deepest, depth)
            stack.extend((v, depth + 1) for v in (item.values() if isinstance(item, dict)
                                                  else item))
    return deepest


def _digest(path: Path) -> str:
    """SHA-256 of a file's content, read in blocks ("unreadable" for a file that is missing,
    not a regular file or too large: such a case is invalid and reports it)."""
    h = hashlib.sha256()
    try:
        if not path.is_file() or path.stat().st_size > MAX_HASHED_BYTES:
            return "unreadable"
        with open(path, "rb") as fh:
            for block in iter(lambda: fh.read(1 << 20), b""):
                h.update(block)
    except OSError:
        return "unreadable"
    return h.hexdigest()


def files_of(base: dict, base_dirs: dict, values: dict[str, Any]) -> list[tuple[str, str]]:
    """``(field, path)`` of each file a case reads (:data:`FILE_FIELDS`, in that order): the
    case's own value, else the base's unless the case sets a field that excludes it."""
    out = []
    for name in FILE_FIELDS:
        section, key = name.split(".")
        if f"{name}.file" in values:
            value: Any = values[f"{name}.file"]
        elif name in values:
            value = values[name]
        elif any(other in values for group in EITHER_OR if name in group for other in group):
            value = None
        else:
            node = base.get(section)
            value = node.get(key) if isinstance(node, dict) else None
        if isinstance(value, dict):
            value = value.get("file")
        if isinstance(value, str):
            out.append((name, str(Path(base_dirs.get(section, ".")) / value)))
    return out


def _varies_files(varied: list[str]) -> bool:
    """Whether a case may read other files than the base (it sets a file field or one that
    excludes it)."""
    touched = set(FILE_FIELDS) | {p for group in EITHER_OR for p in group
                                  if set(group) & set(FILE_FIELDS)}
    return any(p in touched or p.rsplit(".", 1)[0] in FILE_FIELDS for p in varied)


def load_sweep(path) -> Sweep:
    """Read a sweep file and expand its cases (not yet validated against the config models).

    Raises
    ------
    ConfigError
        For a bad sweep file, a base config that cannot be read, a bad CSV file, a field path
        that is not one, or an empty sweep.
    """
    path = Path(path)
    raw = read_yaml(path)
    if not isinstance(raw, dict):
        raise ConfigError(f"{path}: a sweep file must be a mapping with base and vary, zip, "
                          "cases or routes")
    try:
        spec = SweepFile.model_validate(raw)
    except ValidationError as exc:
        raise ConfigError([f"{path}: {line}" for line in
                           format_errors(exc, SweepFile, {})]) from None
    base_path = path.parent / spec.base
    if not base_path.exists():
        raise ConfigError(f"{path}: base: config {spec.base!r} not found (looked for "
                          f"{base_path})")
    if base_path.resolve() == path.resolve():
        raise ConfigError(f"{path}: base: the sweep file cannot be its own base")
    data, sources = load_document(base_path, PLAN_SECTIONS)
    kind: Literal["solve", "plan"] = "plan" if "city" in data else "solve"
    dirs = {name: str(Path(sources.get(name, base_path)).parent) for name in data}
    digests: dict[str, Any] = {"base_files": {}, "files": {}}
    for name, file in files_of(data, dirs, {}):
        digests["base_files"][name] = digests["files"][file] = _digest(Path(file))

    axes: list[list[dict]] = []
    varied: list[str] = []

    def claim(paths, where):
        for p in paths:
            if p in varied:
                raise ConfigError(f"{path}: {where}: {p} is set twice in the sweep")
            varied.append(p)

    route_axis = None
    if spec.routes is not None:
        if kind != "plan":
            raise ConfigError(f"{path}: routes: the base {spec.base} is a solve config; routes "
                              "need a plan config (with a city)")
        route_axis = _routes(path, spec.routes)
        claim(["mission.start", "mission.goal"], "routes")
    if spec.cases is not None:
        header, body = _read_csv(path.parent / spec.cases, "cases")
        for h in header:
            try:
                _check_path(h)
            except ValueError as exc:
                raise ConfigError(f"{path}: cases: column {exc}") from None
        claim(header, "cases")
        axis = []
        for line, row in enumerate(body, start=2):
            cells: dict[str, Any] = {}
            for h, c in zip(header, row):
                try:
                    value = _cell(c)
                except RecursionError:
                    raise ConfigError(f"cases: {spec.cases} line {line}, column {h}: lists "
                                      "nested too deeply") from None
                if value is not None:
                    cells[h] = value
            axis.append(cells)
        axes.append(axis)
    for key, given in spec.vary.items():
        try:
            values = given.values() if isinstance(given, Range) else given
        except ValueError as exc:
            raise ConfigError(f"{path}: vary.{key}: {exc}") from None
        if not values:
            raise ConfigError(f"{path}: vary.{key}: the list of values is empty")
        claim([key], "vary")
        axes.append([{key: v} for v in values])
    if spec.zip_:
        lengths = {len(v) for v in spec.zip_.values()}
        if len(lengths) != 1:
            raise ConfigError(f"{path}: zip: the lists must have equal lengths (they have "
                              f"{', '.join(str(len(v)) for v in spec.zip_.values())})")
        claim(list(spec.zip_), "zip")
        keys = list(spec.zip_)
        axes.append([dict(zip(keys, values)) for values in zip(*spec.zip_.values())])
    for p in varied:
        if p.split(".")[0] in ("city", "planner") and kind != "plan":
            raise ConfigError(f"{path}: {p}: the base {spec.base} is a solve config (no city)")
        _check_field(path, p, kind)

    count = len(route_axis) if route_axis is not None else 1
    for axis in axes:
        count *= len(axis)
    if count == 0:
        raise ConfigError(f"{path}: the sweep has no cases")
    if count > MAX_CASES:
        raise ConfigError(f"{path}: the sweep has {count} cases, more than the {MAX_CASES} "
                          "doc-aero runs in one sweep")
    cases = []
    routes = route_axis if route_axis is not None else [None]
    for index, (route, *parts) in enumerate(itertools.product(routes, *axes)):
        fields: dict[str, Any] = {}
        origin = destination = None
        if route is not None:
            origin, destination, start, goal = route
            fields["mission.start"], fields["mission.goal"] = start, goal
        for part in parts:
            fields.update(part)
        cases.append(Case(index, fields, origin, destination))
    if _varies_files(varied):
        for case in cases:
            for _, file in files_of(data, dirs, case.values):
                if file not in digests["files"]:
                    digests["files"][file] = _digest(Path(file))
    return Sweep(path=path, name=spec.name or path.stem, spec=spec, base_path=base_path,
                 base_data=data, base_sources=sources, kind=kind, cases=cases, varied=varied,
                 digests=digests)


def _check_field(path: Path, field: str, kind: str) -> None:
    """A varied field path names fields of the config's models (else every case would be
    invalid with the same message: said once, here)."""
    import difflib

    from ..config.errors import field_names

    parts = field.split(".")
    for depth in range(1, len(parts)):
        names = field_names(model_for(kind), parts[:depth])
        if not names:  # a value with no fields to check (a list, a mapping of its own)
            return
        if parts[depth] not in names:
            close = difflib.get_close_matches(parts[depth], names, n=1)
            raise ConfigError(f"{path}: {field}: {'.'.join(parts[:depth])} has no field "
                              f"{parts[depth]!r}" + (f"; did you mean {close[0]!r}?" if close
                                                     else f" (its fields: {', '.join(names)})"))


def _routes(path: Path, routes: Routes):
    """Ordered pairs ``(origin, destination, start, goal)`` of a vertiport network."""
    from ..config.quantities import UnitError, to_si

    header, body = _read_csv(path.parent / routes.points, "routes.points")
    cols = [h.lower() for h in header]
    if cols[:3] != ["name", "x", "y"] or len(cols) != 3:
        raise ConfigError(f"routes.points: {routes.points} must have the columns name, x, y "
                          f"(it has {', '.join(header)})")
    points: dict[str, list[float]] = {}
    for line, (name, x, y) in enumerate(body, start=2):
        if not name:
            raise ConfigError(f"routes.points: {routes.points} line {line}: empty name")
        if name in points:
            raise ConfigError(f"routes.points: {routes.points} line {line}: the name {name!r} "
                              "appears twice")
        try:
            points[name] = [to_si(x, "length"), to_si(y, "length")]
        except UnitError as exc:
            raise ConfigError(f"routes.points: {routes.points} line {line}: {exc}") from None
    if len(points) < 2:
        raise ConfigError(f"routes.points: {routes.points} needs at least two vertiports")
    if routes.pairs == "all":
        pairs = [(a, b) for a in points for b in points if a != b]
    else:
        header, body = _read_csv(path.parent / routes.pairs, "routes.pairs")
        if [h.lower() for h in header] != ["origin", "destination"]:
            raise ConfigError(f"routes.pairs: {routes.pairs} must have the columns origin, "
                              f"destination (it has {', '.join(header)})")
        pairs = []
        for line, (a, b) in enumerate(body, start=2):
            for name in (a, b):
                if name not in points:
                    raise ConfigError(f"routes.pairs: {routes.pairs} line {line}: unknown "
                                      f"vertiport {name!r} (not in {routes.points})")
            if a == b:
                raise ConfigError(f"routes.pairs: {routes.pairs} line {line}: origin and "
                                  "destination are the same")
            pairs.append((a, b))
    return [(a, b, points[a], points[b]) for a, b in pairs]


def model_for(kind: str):
    """The config model of a sweep's cases."""
    from ..config.solve import SolveConfig

    return PlanConfig if kind == "plan" else SolveConfig
