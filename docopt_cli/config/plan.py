"""Config models of ``doc-aero plan``: the mission from start to goal, the city and the planner."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, ClassVar, Literal

from pydantic import Field, PrivateAttr, ValidationError, ValidationInfo, model_validator

from .quantities import Length
from .solve import MissionBase, _MissionConfig, _Model

Point = Annotated[list[Length], Field(min_length=2, max_length=2)]


class PlanMission(MissionBase):
    """A flight from ``start`` to ``goal`` through a city, at constant altitude."""

    start: Point = Field(description="Start [x, y] in the city frame [m].")
    goal: Point = Field(description="Goal [x, y] in the city frame [m].")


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
    seed: int | None = Field(None, description="Seed of the city's random generator.")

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

    _obstacles_from_file: list[ObstacleConfig] | None = PrivateAttr(None)

    @model_validator(mode="after")
    def _one_source(self, info: ValidationInfo):
        given = [n for n in ("obstacles", "obstacles_file", "random")
                 if getattr(self, n) is not None]
        if len(given) != 1:
            raise ValueError("give exactly one of obstacles, obstacles_file and random")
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
        rows = self.obstacles if self.obstacles is not None else self._obstacles_from_file
        if rows is None:
            raise ValueError("the obstacles file was not read: validate the config with "
                             "load_config")
        arr = np.array([[o.x, o.y, o.radius, o.height] for o in rows], dtype=float).reshape(-1, 4)
        return City(arr[:, 0], arr[:, 1], arr[:, 2], arr[:, 3], extent)


def read_obstacles_csv(path: Path) -> list[ObstacleConfig]:
    """Cylinders from a CSV file with a header ``x,y,radius,height`` (metres).

    Raises
    ------
    ValueError
        With a message that starts with ``obstacles_file:`` (the field), for a missing or
        unreadable file, missing columns or a bad row.
    """
    import csv

    if not path.is_file():
        raise ValueError(f"obstacles_file: {path} not found")
    rows = []
    try:
        with open(path, newline="", encoding="utf-8") as fh:
            reader = csv.DictReader(fh)
            missing = {"x", "y", "radius", "height"} - set(reader.fieldnames or [])
            if missing:
                raise ValueError(f"obstacles_file: {path} lacks the column(s) "
                                 f"{', '.join(sorted(missing))}")
            for i, row in enumerate(reader, start=2):
                try:
                    rows.append(ObstacleConfig.model_validate(
                        {k: row[k] for k in ("x", "y", "radius", "height")}))
                except ValidationError as exc:
                    err = exc.errors(include_url=False)[0]
                    raise ValueError(f"obstacles_file: {path} line {i}: "
                                     f"{err['loc'][0]}: {err['msg']}") from None
                if i > 1_000_001:
                    raise ValueError(f"obstacles_file: {path} has too many rows")
    except UnicodeDecodeError:
        raise ValueError(f"obstacles_file: {path} is not UTF-8 text") from None
    except OSError as exc:
        raise ValueError(f"obstacles_file: {path}: cannot read ({exc.strerror})") from None
    return rows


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
    seed: int | None = Field(0, description="Seed of the planner's random generator.")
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
