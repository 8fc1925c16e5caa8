"""Gaps in the weather's tests found before the fifth audit, each against a reference of its
own: the file's valid times as written, a hand computation of the ensemble's spread, the ISA
pressure at the cruise altitude, the read
module's own rules (geopotential before its height, the members named)."""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest
import xarray as xr

from docopt_cli.config import ConfigError, SolveConfig, load_config
from docopt_cli.weather import WeatherFileError, read_weather
from docopt_cli.weather.ensemble import ensemble_block, spread
from docopt_cli.weather.grid import Levels, WeatherGrid
from docopt_cli.weather.read import WeatherSource
from tests.weather.test_solve import MERIDIAN, _config, _solve, _uniform_file

T0 = 1483228800.0  # 2017-01-01T00:00Z, the first valid time of _uniform_file


def _load(path):
    return load_config(path, SolveConfig)


# --- the departure within the file's times --------------------------------------------------

@pytest.mark.parametrize("departure", ["2017-01-01T00:00Z", "2017-01-01T12:00Z",
                                       "2017-01-01T02:00+02:00"])
def test_a_departure_at_the_first_or_last_valid_time_is_inside(tmp_path, departure):
    # the file's valid times are 00Z and 12Z; both ends are times of the file
    _uniform_file(tmp_path / "w.nc", 0.0, 0.0)
    cfg = _load(_config(tmp_path, {"file": "w.nc", "departure": departure}, route=MERIDIAN))
    assert cfg.weather.departure_seconds in (T0, T0 + 12 * 3600.0)


@pytest.mark.parametrize("departure", ["2016-12-31T23:59Z", "2017-01-01T12:01Z"])
def test_a_departure_a_minute_outside_the_files_times_is_refused(tmp_path, departure):
    _uniform_file(tmp_path / "w.nc", 0.0, 0.0)
    with pytest.raises(ConfigError, match="is outside the file's times"):
        _load(_config(tmp_path, {"file": "w.nc", "departure": departure}, route=MERIDIAN))


def test_members_all_goes_with_the_default_member_only(tmp_path):
    # weather.config: "give member or members: all, not both"; member 0 is the default (a
    # config dumped by validate writes it)
    _uniform_file(tmp_path / "w.nc", 0.0, 0.0)
    w = {"file": "w.nc", "departure": "2017-01-01T06:00Z", "members": "all"}
    cfg = _load(_config(tmp_path, {**w, "member": 0}, route=MERIDIAN))
    assert cfg.weather.member_list() == (0,)
    with pytest.raises(ConfigError, match="give member or members: all, not both"):
        _load(_config(tmp_path, {**w, "member": 2}, route=MERIDIAN))


# --- what the file holds ----------------------------------------------------------------------

def _grid_of(member_value=0.0):
    lon, lat, p = np.array([0.0, 10.0]), np.array([40.0, 50.0]), np.array([500e2, 900e2])
    values = np.full((1, 2, 2, 2), member_value)
    return WeatherGrid(lon, lat, np.array([T0]), {"u": Levels(p, values),
                                                  "v": Levels(p, values)})


@pytest.mark.parametrize(("members", "said"), [
    ((0,), "only member 0"), ((0, 1, 2, 3), "members 0 to 3"), ((1, 2), "members 1 to 2"),
    ((0, 2, 5), "members 0, 2, 5"), ((1, 3), "members 1, 3")])
def test_a_member_not_in_the_file_names_those_it_has(members, said):
    source = WeatherSource(Path("f.nc"), "netcdf", members, {"u": "u", "v": "v"},
                           {m: _grid_of(float(m)) for m in members})
    assert source.grid(members[-1]).variables["u"].values.max() == float(members[-1])
    with pytest.raises(WeatherFileError, match=rf"member 9 is not in the file \(it has "
                                               rf"{said}\)$"):
        source.grid(9)


def test_geopotential_is_used_rather_than_its_height_when_a_file_has_both(tmp_path):
    # weather/read.py: "geopotential itself, rather than its height, where both are given".
    # The file's gh is 300 m off its z / g0: the pressure at 3,000 m must follow z.
    lons, lats = np.array([0.0, 10.0]), np.array([40.0, 50.0])
    hpa = np.array([1000.0, 700.0, 500.0])
    heights = np.array([100.0, 3000.0, 5600.0])  # geopotential heights of the levels [m]
    times = np.datetime64("2017-01-01T00:00", "ns") + np.array([0, 12], "timedelta64[h]")
    dims = ("time", "level", "lat", "lon")
    shape = (2, 3, 2, 2)
    column = np.broadcast_to(heights[None, :, None, None], shape)
    ds = xr.Dataset({"u": (dims, np.zeros(shape), {"units": "m s-1"}),
                     "v": (dims, np.zeros(shape), {"units": "m s-1"}),
                     "z": (dims, column * 9.80665, {"units": "m**2 s**-2"}),
                     "gh": (dims, column + 300.0, {"units": "gpm"})},
                    coords={"time": times, "level": ("level", hpa, {"units": "hPa"}),
                            "lat": lats, "lon": lons})
    path = tmp_path / "zgh.nc"
    ds.to_netcdf(path, engine="netcdf4")
    source = read_weather(path)
    assert source.names == {"u": "u", "v": "v", "z": "z"}
    grid = source.grid(0)
    np.testing.assert_allclose(grid.variables["z"].values[0, :, 0, 0],
                               np.sort(heights)[::-1] * 9.80665)
    # 3,000 m of geometric altitude is 2,998.6 m of geopotential altitude (r0 = 6,356,766 m):
    # between the 1000 hPa (100 m) and 700 hPa (3,000 m) levels, linear in log pressure (by gh,
    # 300 m higher, it would lie between 1000 hPa at 400 m and 700 hPa at 3,300 m)
    r0 = 6_356_766.0
    hg = r0 * 3000.0 / (r0 + 3000.0)
    f = (hg - 100.0) / (3000.0 - 100.0)
    expect = math.exp(math.log(1000e2) + f * (math.log(700e2) - math.log(1000e2)))
    assert grid.pressure_at(5.0, 45.0, 3000.0, T0) == pytest.approx(expect, rel=1e-9)


# --- the ensemble's spread, by hand ------------------------------------------------------------

def test_the_spread_is_the_members_statistics_by_hand():
    got = spread([4.0, 1.0, None, 3.0, math.nan, 2.0])
    # of 1, 2, 3, 4: mean 2.5; population variance (2.25 + 0.25 + 0.25 + 2.25) / 4 = 1.25;
    # percentiles linear between order statistics: rank 0.1 * 3 = 0.3 -> 1.3, 0.9 * 3 = 2.7
    # -> 3.7
    assert got["mean"] == pytest.approx(2.5)
    assert got["std"] == pytest.approx(math.sqrt(1.25))
    assert (got["min"], got["max"]) == (1.0, 4.0)
    assert got["p10"] == pytest.approx(1.3) and got["p90"] == pytest.approx(3.7)
    assert spread([None, math.nan]) == dict.fromkeys(("mean", "std", "min", "max", "p10",
                                                      "p90"))


def test_the_ensemble_block_counts_the_feasible_members_and_spreads_only_them():
    def run(ok, doc, time):
        s = SimpleNamespace(success=ok, doc_usd=doc if ok else math.nan,
                            flight_time=time if ok else math.nan,
                            message="optimal" if ok else "the battery runs flat")
        return SimpleNamespace(solution=s, problem=SimpleNamespace(
            mission=SimpleNamespace(air_density=0.5)), weather={"rounds": 2})

    rows = [(0, run(True, 100.0, 600.0)), (1, run(False, 0.0, 0.0)),
            (2, run(True, 110.0, 620.0)), (3, run(False, 0.0, 0.0))]
    block = ensemble_block(rows)
    assert block["feasible"] == 2
    assert [m["success"] for m in block["members"]] == [True, False, True, False]
    assert block["members"][1]["doc_usd"] is None
    assert block["members"][1]["message"] == "the battery runs flat"
    assert block["members"][0]["message"] is None
    assert block["doc_usd"]["mean"] == pytest.approx(105.0)
    assert block["flight_time_s"]["min"] == 600.0 and block["flight_time_s"]["max"] == 620.0


# --- the summary's weather block --------------------------------------------------------------

def _isa_pressure(h):
    # ISA troposphere, written here: p0 (1 - L h / T0)^(g0 / (R L)), geopotential altitude
    r0 = 6_356_766.0
    hg = r0 * h / (r0 + h)
    return 101_325.0 * (1.0 - 0.0065 * hg / 288.15) ** (9.80665 / (287.05287 * 0.0065))


@pytest.mark.parametrize(("departure", "used"), [
    ("2017-01-01T06:00Z", ["2017-01-01T00:00Z", "2017-01-01T12:00Z"]),
    ("2017-01-01T00:00Z", ["2017-01-01T00:00Z", "2017-01-01T12:00Z"])])
def test_the_weather_block_lists_the_valid_times_that_bracket_the_flight(tmp_path, departure,
                                                                         used):
    # a file with temperature but no geopotential: the pressure is the ISA's at 5,000 m
    _uniform_file(tmp_path / "w.nc", 3.0, -4.0, temperature=250.0)
    run = _solve(_config(tmp_path, {"file": "w.nc", "departure": departure}, route=MERIDIAN))
    assert run.solution.success
    block = run.weather
    assert block["departure"] == departure
    assert block["valid_times_used"] == used
    assert block["pressure_from"] == "ISA pressure altitude"
    lo, hi = block["pressure_hpa_range"]
    assert lo == pytest.approx(_isa_pressure(5000.0) / 100, rel=1e-4)
    assert hi == pytest.approx(lo, rel=1e-9)
    assert block["temperature_k_range"] == [pytest.approx(250.0), pytest.approx(250.0)]


@pytest.mark.parametrize("levels", [(850.0, 0.0), (0.0, 500.0), (850.0, -10.0)])
def test_a_level_of_zero_or_negative_pressure_is_refused_by_the_reader(tmp_path, levels):
    # a pressure level must be a pressure (> 0): the file's own error, naming the coordinate
    from tests.weather.test_read import _dataset

    path = tmp_path / "p.nc"
    _dataset(levels=levels).to_netcdf(path, engine="netcdf4")
    with pytest.raises(WeatherFileError, match=r"level coordinate isobaricInhPa has pressures "
                                               r"that are not positive"):
        read_weather(path)


# --- the level cruise's one density and speed of sound: the route's mean ---------------------

def _warming_north(tmp_path):
    """A still file whose temperature rises 2 K a degree of latitude from 220 K at 30 N
    (constant in time), without geopotential (the ISA pressure applies)."""
    lons, lats = np.arange(0.0, 30.1, 5.0), np.arange(30.0, 60.1, 5.0)
    hpa = np.array([1000.0, 700.0, 400.0])
    times = np.datetime64("2017-01-01T00:00", "ns") + np.array([0, 12], "timedelta64[h]")
    shape = (2, 3, len(lats), len(lons))
    dims = ("time", "level", "lat", "lon")
    temp = np.broadcast_to(220.0 + 2.0 * (lats - 30.0)[None, None, :, None], shape)
    ds = xr.Dataset({"u": (dims, np.zeros(shape), {"units": "m s-1"}),
                     "v": (dims, np.zeros(shape), {"units": "m s-1"}),
                     "t": (dims, temp.copy(), {"units": "K"})},
                    coords={"time": times, "level": ("level", hpa, {"units": "hPa"}),
                            "lat": lats, "lon": lons})
    ds.to_netcdf(tmp_path / "t.nc", engine="netcdf4")
    return read_weather(tmp_path / "t.nc").grid(0)


def test_the_level_cruise_takes_the_routes_mean_density_and_speed_of_sound(tmp_path):
    # weather/route.py: "the route's mean at the times of the flight". A file whose temperature
    # rises 2 K a degree of latitude (constant in time), along the meridian 10 E from 40 to 43
    # N: each sample's density p / (R T), with the ISA pressure at 5,000 m (no geopotential),
    # and its speed of sound sqrt(gamma R T), averaged over the samples
    from pyproj import Geod

    from docopt_cli.weather.route import GreatCircle, sample_distances, solve_through_weather
    from tests.problems import efanx_problem

    grid = _warming_north(tmp_path)
    route = GreatCircle((10.0, 40.0), (10.0, 43.0))
    problem = efanx_problem()
    problem = dataclasses.replace(problem, mission=dataclasses.replace(
        problem.mission, distance=route.distance, altitude=5000.0))
    got = solve_through_weather(problem, grid, route, T0 + 3600.0)
    assert got.success
    d = sample_distances(grid, route.distance)
    _, lat, _ = Geod(ellps="WGS84").fwd(np.full(len(d), 10.0), np.full(len(d), 40.0),
                                        np.zeros(len(d)), d)
    t = 220.0 + 2.0 * (np.asarray(lat) - 30.0)
    r_air, gamma = 287.05287, 1.4
    rho = _isa_pressure(5000.0) / (r_air * t)
    m = got.problem.mission
    assert m.air_density == pytest.approx(float(np.mean(rho)), rel=1e-5)
    assert m.speed_of_sound == pytest.approx(float(np.mean(np.sqrt(gamma * r_air * t))),
                                             rel=1e-6)
    # and not the departure's alone (the two differ by 0.6 %)
    assert abs(m.air_density - rho[0]) > 1e-3 * rho[0]


# --- where the wind is tabulated: docs/weather.md's "Where" ------------------------------------

def _grid_step(step, span=20.0):
    lon = np.arange(0.0, span + step / 2, step)
    lat = np.arange(30.0, 30.0 + 1.5 * span + step / 2, step)
    p = np.array([400e2, 1000e2])
    shape = (1, 2, len(lat), len(lon))
    return WeatherGrid(lon, lat, np.array([T0]), {"u": Levels(p, np.zeros(shape)),
                                                  "v": Levels(p, np.ones(shape))})


def test_the_samples_are_at_least_33_and_at_most_2001():
    # "four per grid cell by the smaller spacing, a degree taken as 111.2 km; at least 33, at
    # most 2,001": 10 km on a 5 deg grid would need 2; 3,000 km on a 0.01 deg grid 10,793
    from docopt_cli.weather.route import sample_distances

    short = sample_distances(_grid_step(5.0), 10e3)
    assert len(short) == 33 and short[0] == 0.0 and short[-1] == 10e3
    long = sample_distances(_grid_step(0.01, span=0.1), 3e6)
    assert len(long) == 2001 and long[-1] == 3e6
    mid = sample_distances(_grid_step(0.25), 500e3)  # 4 * 500 / 27.8 = 72 cells' worth
    assert len(mid) == math.ceil(500e3 / (0.25 * 111_195.0 / 4)) + 1


def test_the_table_holds_the_grid_crossings_with_nine_samples_between_two():
    # along the meridian 10 E from 40.5 to 43.5 N on a 1 deg grid: the lines 41, 42 and 43 N,
    # each at its geodesic distance from the start, and at least 9 samples on every piece
    from pyproj import Geod

    from docopt_cli.weather.route import GreatCircle, sample_distances, timed_wind

    grid = _grid_step(1.0)
    route = GreatCircle((10.0, 40.5), (10.0, 43.5))
    wind = timed_wind(grid, route, 3000.0, sample_distances(grid, route.distance), T0, T0)
    geod = Geod(ellps="WGS84")
    want = [geod.inv(10.0, 40.5, 10.0, lat)[2] for lat in (41.0, 42.0, 43.0)]
    np.testing.assert_allclose(wind.kinks, want, atol=1e-3)
    edges = [0.0, *want, route.distance]
    d = np.asarray(wind.distance)
    for a, b in zip(edges[:-1], edges[1:]):
        assert np.sum((d >= a - 1e-6) & (d <= b + 1e-6)) >= 9
    assert all(np.isclose(d, k, atol=1e-6).any() for k in want)


def test_a_crossing_within_a_metre_of_an_end_is_not_a_kink():
    # "those within a metre of another or of an end are dropped": a route starting 0.5 m
    # south of the 40 N line crosses it 0.5 m in; the 41 N line is kept
    from pyproj import Geod

    from docopt_cli.weather.route import GreatCircle, grid_crossings

    geod = Geod(ellps="WGS84")
    lon0, lat0, _ = geod.fwd(10.0, 40.0, 180.0, 0.5)
    route = GreatCircle((float(lon0), float(lat0)), (10.0, 41.5))
    got = grid_crossings(_grid_step(1.0), route, route.distance)
    np.testing.assert_allclose(got, [geod.inv(float(lon0), float(lat0), 10.0, 41.0)[2]],
                               atol=1e-3)


def _route_means(distance, altitude):
    """The mean density and speed of sound over samples at ``distance`` [m] north along 10 E
    from 40 N, by hand: the temperature of _warming_north, the ISA pressure."""
    from pyproj import Geod

    n = len(distance)
    _, lat, _ = Geod(ellps="WGS84").fwd(np.full(n, 10.0), np.full(n, 40.0), np.zeros(n),
                                        distance)
    t = 220.0 + 2.0 * (np.asarray(lat) - 30.0)
    r_air, gamma = 287.05287, 1.4
    return (float(np.mean(_isa_pressure(altitude) / (r_air * t))),
            float(np.mean(np.sqrt(gamma * r_air * t))))


def test_a_whole_flights_cruise_takes_the_routes_mean_air_at_its_altitude(tmp_path):
    # weather/flight.py: the cruise's "one density and speed of sound" at each candidate
    # altitude, the route's mean, as the level cruise's
    from docopt_cli.weather.flight import Track, flight_air
    from docopt_cli.weather.route import GreatCircle, sample_distances
    from tests.problems import efanx_problem

    grid = _warming_north(tmp_path)
    route = GreatCircle((10.0, 40.0), (10.0, 43.0))
    samples = sample_distances(grid, route.distance)
    track = Track(np.array([0.0, route.distance]), np.array([0.0, 0.0]),
                  np.array([0.0, 1800.0]))
    air = flight_air(grid, route, T0 + 3600.0, track, samples)
    problem = efanx_problem()
    for altitude in (3000.0, 6000.0):
        m = air.cruise(problem, altitude).mission
        rho, sound = _route_means(samples, altitude)
        assert m.altitude == altitude
        assert m.air_density == pytest.approx(rho, rel=1e-5)
        assert m.speed_of_sound == pytest.approx(sound, rel=1e-6)
