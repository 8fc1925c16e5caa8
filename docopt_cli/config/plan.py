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
from .base import Model as _Model
from .flight import check_profile
from .quantities import Length, to_memory_size
from .readers import read_obstacles_csv, read_wind_field, read_wind_field_netcdf
from .solve import FlightMission, MissionConfig, WindConfig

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
        size = to_memory_size(value)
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


class PlanConfig(MissionConfig):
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
