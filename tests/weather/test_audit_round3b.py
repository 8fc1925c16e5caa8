"""Tests written for the second audit of round three (docs/mutation-audit.md, "Round three,
second audit"): each against a reference of its own, for a mutant of
bench/mutation_audit_round3b.py the suite missed."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from docopt_cli.cruise import solve_cruise
from docopt_cli.weather.grid import Levels, WeatherGrid
from docopt_cli.weather.route import GreatCircle, solve_through_weather
from tests.problems import e430_problem

T0 = 1483228800.0  # 2017-01-01T00:00Z


def _uniform(east: float, north: float) -> WeatherGrid:
    """Uniform wind over 0-30 E, 30-60 N, 1000-400 hPa, two valid times 12 h apart."""
    lon, lat = np.arange(0.0, 31.0, 5.0), np.arange(30.0, 61.0, 5.0)
    p = np.array([400e2, 700e2, 1000e2])
    shape = (2, len(p), len(lat), len(lon))
    return WeatherGrid(lon, lat, np.array([T0, T0 + 12 * 3600.0]),
                       {"u": Levels(p, np.full(shape, east)),
                        "v": Levels(p, np.full(shape, north))})


# --- mutant 22: a round whose cruise cannot be flown is not a settled one ---------------------

def test_a_headwind_the_cruise_cannot_fly_through_is_not_a_settled_solve():
    problem = e430_problem()
    # capped at 45 m/s of airspeed: a 50 m/s headwind leaves no ground speed at any airspeed
    # (by hand: 45 - 50 < 0), though still air is flown
    ac = dataclasses.replace(problem.aircraft, max_airspeed=45.0)
    route = GreatCircle((10.0, 40.0), (10.0, 40.1))  # northbound along the meridian
    problem = dataclasses.replace(problem, aircraft=ac, mission=dataclasses.replace(
        problem.mission, distance=route.distance, altitude=1000.0))
    assert solve_cruise(problem).success
    got = solve_through_weather(problem, _uniform(0.0, -50.0), route, T0 + 3600.0)
    assert not got.solution.has_profile
    assert not got.success
    assert got.message == got.solution.message and "headwind of 50.0 m/s" in got.message


# --- mutant 26: a cruise that cannot be flown through the file is a result, not a config error -

def test_a_cruise_the_files_headwind_stops_is_an_infeasible_result_not_a_config_error(tmp_path):
    import yaml

    from docopt_cli.config import SolveConfig, load_config
    from docopt_cli.runs import run_solve
    from tests.weather.test_solve import BASE, MERIDIAN, ROOT, _uniform_file

    # the E-Fan X capped at 200 m/s of airspeed, northbound along the meridian into 240 m/s
    # of headwind: no ground speed at any airspeed it may fly (by hand: 200 - 240 < 0)
    aircraft = yaml.safe_load((ROOT / "configs" / "aircraft" / "efanx.yaml").read_text())
    aircraft["max_airspeed"] = "200 m/s"
    _uniform_file(tmp_path / "w.nc", east=0.0, north=-240.0)
    data = {**BASE, "aircraft": aircraft, "mission": {**BASE["mission"], "route": MERIDIAN},
            "weather": {"file": "w.nc", "departure": "2017-01-01T03:00Z"}}
    (tmp_path / "c.yaml").write_text(yaml.safe_dump(data))
    got = run_solve(load_config(tmp_path / "c.yaml", SolveConfig))
    assert not got.solution.has_profile and not got.solution.success
    assert "headwind" in got.solution.message


# --- mutant 18: beyond a regional grid's longitudes, the nearer edge holds --------------------

@pytest.mark.parametrize("lon, edge", [(40.0, 30.0), (100.0, 30.0), (190.0, 30.0),
                                       (200.0, 0.0), (-5.0, 0.0), (-150.0, 0.0), (345.0, 0.0)])
def test_a_held_longitude_takes_the_nearer_edge_going_round_the_globe(lon, edge):
    lons = np.arange(0.0, 31.0, 5.0)
    lat = np.array([40.0, 50.0])
    p = np.array([500e2, 1000e2])
    # u is the longitude itself: the interpolated value says which column was taken
    values = np.broadcast_to(lons, (1, 2, 2, len(lons))).copy()
    grid = WeatherGrid(lons, lat, np.array([T0]), {"u": Levels(p, values),
                                                   "v": Levels(p, np.zeros_like(values))})
    # by hand: the distance east of 30 E and west of 0 E, round the globe
    east = (lon - 30.0) % 360.0
    west = (0.0 - lon) % 360.0
    assert edge == (30.0 if east <= west else 0.0)
    got = grid.interpolate("u", lon, 45.0, 700e2, T0, hold_edges=True)
    assert float(got) == pytest.approx(edge, abs=1e-12)


# --- mutants 24 and 25: wind in knots, temperature in degrees Celsius -------------------------

def _netcdf(path, u_units, t_units, u, t):
    import xarray as xr

    lons, lats = np.arange(0.0, 31.0, 10.0), np.arange(30.0, 61.0, 10.0)
    hpa = np.array([1000.0, 500.0])
    times = np.datetime64("2017-01-01T00:00", "ns") + np.array([0, 6], "timedelta64[h]")
    shape = (2, 2, len(lats), len(lons))
    dims = ("time", "level", "lat", "lon")
    ds = xr.Dataset({"u": (dims, np.full(shape, u), {"units": u_units}),
                     "v": (dims, np.full(shape, -u), {"units": u_units}),
                     "t": (dims, np.full(shape, t), {"units": t_units})},
                    coords={"time": times, "level": ("level", hpa, {"units": "hPa"}),
                            "lat": lats, "lon": lons})
    ds.to_netcdf(path)


@pytest.mark.parametrize("units", ["knots", "knot", "kt", "kn"])
def test_a_wind_in_knots_is_nautical_miles_an_hour(tmp_path, units):
    from docopt_cli.weather import read_weather

    _netcdf(tmp_path / f"w-{units}.nc", units, "K", 40.0, 250.0)
    grid = read_weather(tmp_path / f"w-{units}.nc").grid(0)
    # the international knot: 1 nautical mile (1,852 m, by definition) an hour
    np.testing.assert_allclose(grid.variables["u"].values, 40.0 * 1852.0 / 3600.0, rtol=1e-15)
    np.testing.assert_allclose(grid.variables["v"].values, -40.0 * 1852.0 / 3600.0, rtol=1e-15)


@pytest.mark.parametrize("units", ["degC", "celsius", "degree_Celsius", "C"])
def test_a_temperature_in_celsius_is_kelvin_less_273_15(tmp_path, units):
    from docopt_cli.weather import read_weather

    _netcdf(tmp_path / "w.nc", "m s-1", units, 5.0, -56.5)
    grid = read_weather(tmp_path / "w.nc").grid(0)
    # 0 degC is 273.15 K by definition: -56.5 degC, the ISA's tropopause, is 216.65 K
    np.testing.assert_allclose(grid.variables["t"].values, 216.65, rtol=1e-15)
