"""Config models of ``doc-aero plan``: the mission from start to goal, the city and the planner."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Any, ClassVar, Literal

from pydantic import Field, PrivateAttr, ValidationInfo, model_validator

from ..model import UniformWind
from .files import FileProblem, read_limited
from .quantities import Length, UnitError, to_si
from .solve import MissionBase, WindConfig, _MissionConfig, _Model

Point = Annotated[list[Length], Field(min_length=2, max_length=2)]


#: Largest obstacles file read [bytes] (about 10 million cylinders).
MAX_TABLE_BYTES = 400_000_000


class PlanMission(MissionBase):
    """A flight from ``start`` to ``goal`` through a city, at constant altitude."""

    start: Point = Field(description="Start [x, y] in the city frame [m].")
    goal: Point = Field(description="Goal [x, y] in the city frame [m].")
    wind: WindConfig | None = Field(None, description="A uniform wind over the city: {speed, "
                                    "direction} (where it blows from, degrees from north).")

    @model_validator(mode="after")
    def _wind_by_direction(self):
        if self.wind is not None and self.wind.speed is None:
            raise ValueError("wind: a plan needs the wind as speed and direction (headwind and "
                             "crosswind depend on each segment's heading)")
        return self

    def core_wind(self) -> UniformWind | None:
        """The wind as the core's :class:`~docopt_cli.model.UniformWind`, or None."""
        if self.wind is None or self.wind.speed is None or self.wind.direction is None:
            return None
        return UniformWind.from_speed_direction(self.wind.speed, self.wind.direction)


class ObstacleConfig(_Model):
    """One cylinder of restricted airspace."""

    x: Length = Field(description="Centre x [m].")
    y: Length = Field(description="Centre y [m].")
    radius: Length = Field(gt=0, description="Radius [m].")
    height: Length = Field(ge=0, description="Height above the ground [m].")


class RandomCityConfig(_Model):
    """The paper's random city: uniform placement, radius and height."""

    buildings: int = Field(ge=0, le=200_000, description="Number of cylinders.")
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
    extent: Point | None = Field(None, description="[width, depth] of the planning area from "
                                                   "the origin [m].")
    clearance: Length = Field(0.0, ge=0, description="Added to every blocking radius [m].")

    _obstacles_from_file: Any = PrivateAttr(None)

    @model_validator(mode="after")
    def _one_source(self, info: ValidationInfo):
        given = [n for n in ("obstacles", "obstacles_file", "random")
                 if getattr(self, n) is not None]
        if len(given) != 1:
            raise ValueError("give exactly one of obstacles, obstacles_file and random")
        if self.extent is not None and min(self.extent) <= 0:
            raise ValueError("extent: width and depth must be > 0 (the planning area runs from "
                             "the origin to [width, depth])")
        if self.obstacles_file is not None:
            # Read and check the file now, so that ``validate`` and ``plan`` agree on it. The
            # file is relative to the file that names it (the section file, if there is one).
            base = (info.context or {}).get("base_dirs", {}).get("city", Path("."))
            self._obstacles_from_file = read_obstacles_csv(Path(base) / self.obstacles_file)
        return self

    def to_core(self):
        """The city as the core's :class:`~docopt_cli.planning.city.City`."""
        import numpy as np

        from ..planning.city import City, random_city

        extent = (self.extent[0], self.extent[1]) if self.extent is not None else None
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
        else:
            raise ValueError("the obstacles file was not read: validate the config with "
                             "load_config")
        return City(arr[:, 0], arr[:, 1], arr[:, 2], arr[:, 3], extent)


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

    import numpy as np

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
    reader = csv.reader(io.StringIO(text, newline=""))
    try:
        header = [h.strip().lower() for h in next(reader, [])]
        missing = [c for c in OBSTACLE_COLUMNS if c not in header]
        if missing:
            raise problem(f"lacks the column(s) {', '.join(missing)} (the header must name "
                          f"{', '.join(OBSTACLE_COLUMNS)})")
        extra = [h for h in header if h not in OBSTACLE_COLUMNS]
        if extra:
            raise problem(f"has column(s) doc-aero does not use: {', '.join(extra[:5])} "
                          f"(expected {', '.join(OBSTACLE_COLUMNS)})")
        where = [header.index(c) for c in OBSTACLE_COLUMNS]
        rows = []
        for line, row in enumerate(reader, start=2):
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
            rows.append(values)
    except csv.Error as exc:
        raise problem(f"is not a valid CSV file ({exc})") from None
    return np.array(rows, dtype=float).reshape(-1, 4)


class PlannerConfig(_Model):
    """Path planner and budget."""

    algorithm: Literal["rrt_star", "informed_rrt_star", "visibility"] = Field(
        "rrt_star", description="rrt_star (the paper's), informed_rrt_star, or visibility "
                                "(the exact shortest path).")
    samples: int = Field(1000, ge=1, le=10_000_000, description="Sample budget.")
    time_limit: float | None = Field(None, gt=0, description="Wall-time budget of the "
                                                             "sampling [s].")
    sampling: Literal["gaussian", "uniform"] = Field("gaussian", description="Sampling "
                                                     "distribution (the paper: gaussian).")
    seed: int | None = Field(0, ge=0, description="Seed of the planner's random generator "
                                                  "(a whole number >= 0).")
    shortcut: bool = Field(False, description="Shorten the path found.")
    reference: bool = Field(False, description="Also compute the exact optimum and report the "
                                               "suboptimality.")
    steer: Length | None = Field(None, gt=0, description="Longest tree edge [m].")
    sigma: Length | None = Field(None, gt=0, description="Gaussian sampling spread [m].")

    def to_core(self):
        """The core's planner settings."""
        from ..planning.plan import PlannerSettings

        return PlannerSettings(algorithm=self.algorithm, samples=self.samples,
                               time_limit=self.time_limit, sampling=self.sampling,
                               seed=self.seed, shortcut=self.shortcut,
                               reference=self.reference, steer=self.steer, sigma=self.sigma)


class PlanConfig(_MissionConfig):
    """``doc-aero plan``: an aircraft, its costs, a start and a goal in a city."""

    EXTRA_SECTIONS: ClassVar[tuple] = ("city", "planner")

    mission: PlanMission
    city: CityConfig
    planner: PlannerConfig = PlannerConfig()

    @model_validator(mode="after")
    def _consistent(self):
        self._check_mission(self.mission)
        return self
