"""Solve through weather: a uniform-wind file reproduces mission.wind, a still file still air;
the wind of the converged solve equals the wind recomputed independently (scipy on the raw
file, pyproj's course, the times integrated from the profile's ground speed); bad inputs exit
2 with one line."""

from __future__ import annotations

import math
import shutil
from pathlib import Path

import numpy as np
import pytest
import xarray as xr
import yaml
from typer.testing import CliRunner

from docopt_cli.cli import app
from docopt_cli.config import SolveConfig, load_config
from docopt_cli.runs import run_solve

from .conftest import UV
from .raw import raw_wind, reordered_netcdf

ROOT = Path(__file__).resolve().parents[2]
runner = CliRunner()

BASE = {
    "aircraft": str(ROOT / "configs" / "aircraft" / "efanx.yaml"),
    "costs": {"time": "1800 USD/h", "electricity": "0.06 USD/kWh", "fuel": "0.115 USD/kWh"},
    "mission": {"altitude": "5000 m", "initial_weight": "430000 N",
                "initial_charge": "1516000 C", "gravity": 9.8},
}


def _uniform_file(path, east, north, temperature=None, lon=(0.0, 30.0), lat=(30.0, 60.0)):
    lons = np.arange(lon[0], lon[1] + 0.1, 5.0)
    lats = np.arange(lat[0], lat[1] + 0.1, 5.0)
    hpa = np.array([1000.0, 700.0, 400.0])
    times = np.datetime64("2017-01-01T00:00", "ns") + np.array([0, 12], "timedelta64[h]")
    shape = (2, 3, len(lats), len(lons))
    dims = ("time", "level", "lat", "lon")
    data = {"u": (dims, np.full(shape, east), {"units": "m s-1"}),
            "v": (dims, np.full(shape, north), {"units": "m s-1"})}
    if temperature is not None:
        data["t"] = (dims, np.full(shape, temperature), {"units": "K"})
    ds = xr.Dataset(data, coords={"time": times, "level": ("level", hpa, {"units": "hPa"}),
                                  "lat": lats, "lon": lons})
    ds.to_netcdf(path, engine="netcdf4")


def _config(tmp_path, weather=None, **mission):
    data = {**BASE, "mission": {**BASE["mission"], **mission}}
    if weather is not None:
        data["weather"] = weather
    path = tmp_path / "c.yaml"
    path.write_text(yaml.safe_dump(data))
    return path


def _solve(path):
    return run_solve(load_config(path, SolveConfig))


# Along a meridian the course is 0 everywhere: the wind's north component is a headwind of
# -north, its east component a crosswind (from the left) of +east.
MERIDIAN = {"from": {"lon": 10.0, "lat": 40.0}, "to": {"lon": 10.0, "lat": 43.0}}


def test_uniform_wind_file_reproduces_mission_wind(tmp_path):
    _uniform_file(tmp_path / "w.nc", east=6.0, north=-15.0)
    weather = {"file": "w.nc", "departure": "2017-01-01T03:00Z"}
    got = _solve(_config(tmp_path, weather, route=MERIDIAN))
    distance = got.problem.mission.distance
    # pyproj: the meridian arc from 40 to 43 deg N on WGS 84 (an independent closed form to
    # 1e-6: the meridian arc length by numerical quadrature of M(phi))
    a, f = 6378137.0, 1 / 298.257223563
    e2 = f * (2 - f)
    phi = np.linspace(math.radians(40), math.radians(43), 20001)
    m = a * (1 - e2) / (1 - e2 * np.sin(phi) ** 2) ** 1.5
    assert distance == pytest.approx(np.trapezoid(m, phi), rel=1e-8)
    ref = _solve(_config(tmp_path, None, distance=f"{distance} m",
                         wind={"headwind": "15 m/s", "crosswind": "6 m/s"}))
    assert got.solution.doc_usd == pytest.approx(ref.solution.doc_usd, rel=1e-9)
    assert got.solution.flight_time == pytest.approx(ref.solution.flight_time, rel=1e-9)
    assert got.still_air.doc_usd == pytest.approx(ref.still_air.doc_usd, rel=1e-9)
    assert got.weather["rounds"] >= 1


def test_still_file_reproduces_still_air(tmp_path):
    _uniform_file(tmp_path / "w.nc", east=0.0, north=0.0)
    weather = {"file": "w.nc", "departure": "2017-01-01T03:00Z"}
    got = _solve(_config(tmp_path, weather, route=MERIDIAN))
    ref = _solve(_config(tmp_path, None, distance=f"{got.problem.mission.distance} m"))
    assert got.solution.doc_usd == pytest.approx(ref.solution.doc_usd, rel=1e-12)


def test_temperature_sets_density_and_speed_of_sound(tmp_path):
    _uniform_file(tmp_path / "w.nc", east=0.0, north=0.0, temperature=250.0)
    weather = {"file": "w.nc", "departure": "2017-01-01T03:00Z"}
    got = _solve(_config(tmp_path, weather, route=MERIDIAN))
    from docopt_cli.atmosphere import pressure

    p = pressure(5000.0)  # no geopotential in the file: ISA pressure altitude
    rho = p / (287.05287 * 250.0)
    assert got.problem.mission.air_density == pytest.approx(rho, rel=1e-12)
    assert got.problem.mission.speed_of_sound == pytest.approx(
        math.sqrt(1.4 * 287.05287 * 250.0), rel=1e-12)
    ref = _solve(_config(tmp_path, None, distance=f"{got.problem.mission.distance} m",
                         air_density=f"{rho} kg/m^3"))
    assert got.solution.doc_usd == pytest.approx(ref.solution.doc_usd, rel=1e-12)


def test_shipped_example_wind_recomputed_independently(tmp_path):
    """The example's converged wind against an independent computation: the times at each
    sample integrated (trapezoid) from the profile's ground speed, the course from pyproj's
    inverse problem point by point, u and v from scipy's RegularGridInterpolator on the raw
    GRIB (cfgrib directly)."""
    from pyproj import Geod

    cfg = load_config(ROOT / "configs" / "efanx-weather.yaml", SolveConfig)
    run = run_solve(cfg)
    s = run.solution
    assert run.weather["rounds"] <= 5
    # times from ground speed (not the solver's own time array)
    t = np.concatenate([[0.0], np.cumsum(np.diff(s.distance) * 0.5 *
                                         (1 / s.ground_speed[1:] + 1 / s.ground_speed[:-1]))])
    assert t[-1] == pytest.approx(s.flight_time, rel=1e-4)
    departure = cfg.weather.departure_seconds
    geod = Geod(ellps="WGS84")
    r = cfg.mission.route
    lon1, lat1, lon2, lat2 = r.from_.lon, r.from_.lat, r.to.lon, r.to.lat
    az, _, total = geod.inv(lon1, lat1, lon2, lat2)
    d = np.linspace(0, total, 15)
    lon, lat, _ = geod.fwd(np.full(15, lon1), np.full(15, lat1), np.full(15, az), d)
    course = np.radians(np.array([geod.inv(lo, la, lon2, lat2)[0] if k < 14 else
                                  geod.inv(lon1, lat1, lo, la)[1] + 180
                                  for k, (lo, la) in enumerate(zip(lon, lat))]))
    times = departure + np.interp(d, s.distance, t)
    p = 54048.26223756017  # ISA at 5,000 m [Pa] (docs/weather.md's example; atmosphere.py)
    comp = dict(zip(("u", "v"), raw_wind(np.asarray(lon), np.asarray(lat), np.full(15, p),
                                         times)))
    head = -(comp["u"] * np.sin(course) + comp["v"] * np.cos(course))
    cross = comp["u"] * np.cos(course) - comp["v"] * np.sin(course)
    got_head, got_cross = run.problem.mission.wind.at(d, times - departure)
    # the table's splines between its samples (quintic, one a piece between the grid's lines,
    # where the bilinear field is smooth) against the field, at the times integrated here
    # (the wind moves by about 1e-4 m/s a second): agreement to 1e-6 m/s (1e-13 measured)
    np.testing.assert_allclose(got_head, head, rtol=0, atol=1e-6)
    np.testing.assert_allclose(got_cross, cross, rtol=0, atol=1e-6)
    assert np.ptp(head) > 1.0  # the wind does vary along the route


def _invoke(path):
    result = runner.invoke(app, ["solve", str(path), "--out", str(path.parent / "out"), "-q"])
    return result


@pytest.mark.parametrize(("weather", "mission", "fragment"), [
    ({"departure": "2017-10-19T03:00Z"}, {},
     "departure 2017-10-19T03:00Z is outside the file's times (all longitudes, latitudes -90 "
     "to 90 deg, valid times 2017-10-18T18:00Z to 2017-10-19T00:00Z)"),
    ({"member": 3}, {}, "member 3 is not in the file (it has only member 0)"),
    ({}, {"profile": "whole"}, "a whole flight's climb needs a bound on its rate"),
    ({}, {"distance": "300 km"}, "give mission.distance or mission.route, not both"),
    ({}, {"altitude": "9000 m"}, "pressure 308.0 hPa is outside the file's levels"),
    ({}, {"wind": {"headwind": "3 m/s"}}, "the file's winds replace mission.wind"),
    ({"departure": "2017-10-18T18:00"}, {}, "weather.departure: give the time zone"),
    ({"departure": "2017-10-18T23:50Z"}, {},
     "the flight leaves the file: time 2017-10-19T00:"),
])
def test_bad_weather_configs_exit_2_with_one_line(tmp_path, weather, mission, fragment):
    shutil.copy(UV, tmp_path / "uv.grib")
    w = {"file": "uv.grib", "departure": "2017-10-18T18:00Z", **weather}
    route = {"from": {"lon": -0.45, "lat": 51.47}, "to": {"lon": 2.55, "lat": 49.01}}
    extra = {"route": route, **mission}
    path = _config(tmp_path, w, **extra)
    result = _invoke(path)
    assert result.exit_code == 2, (result.stdout, result.stderr)
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("doc-aero: error: "), result.stderr
    assert fragment in lines[0], lines[0]
    assert "Traceback" not in result.output


def test_route_outside_the_area_and_bad_files_exit_2(tmp_path):
    _uniform_file(tmp_path / "w.nc", east=1.0, north=1.0)  # 0..30 E, 30..60 N
    far = {"from": {"lon": -20.0, "lat": 40.0}, "to": {"lon": -15.0, "lat": 41.0}}
    result = _invoke(_config(tmp_path, {"file": "w.nc", "departure": "2017-01-01T03:00Z"},
                             route=far))
    assert result.exit_code == 2
    line = result.stderr.strip()
    assert "\n" not in line
    assert f"weather: {tmp_path / 'w.nc'}: longitude -20 deg is outside the file's area " \
           "(longitudes 0 to 30 deg, latitudes 30 to 60 deg" in line
    (tmp_path / "fake.grib").write_text("hello")
    result = _invoke(_config(tmp_path, {"file": "fake.grib",
                                        "departure": "2017-01-01T03:00Z"}, route=far))
    assert result.exit_code == 2
    assert result.stderr.strip() == f"doc-aero: error: weather: {tmp_path / 'fake.grib'}: is " \
                                    "not a GRIB file (no GRIB message in its first 65,536 bytes)"


def test_a_cruise_without_optimum_outside_the_file_says_it_leaves_the_file(tmp_path):
    # the wind is tabulated with the file's edges held, so a cruise that has no profile (here
    # free fuel: no minimum-DOC airspeed) outside the area is still refused as outside the
    # file, exit 2
    _uniform_file(tmp_path / "w.nc", east=1.0, north=1.0)  # 0..30 E, 30..60 N
    far = {"from": {"lon": -20.0, "lat": 40.0}, "to": {"lon": -15.0, "lat": 41.0}}
    weather = {"file": "w.nc", "departure": "2017-01-01T03:00Z"}

    def free_fuel(route):
        path = _config(tmp_path, weather, route=route)
        data = yaml.safe_load(path.read_text())
        data["costs"]["fuel"] = "0 USD/kWh"
        path.write_text(yaml.safe_dump(data))
        return _invoke(path)

    result = free_fuel(far)
    assert result.exit_code == 2, result.stderr
    assert "longitude -20 deg is outside the file's area" in result.stderr
    # inside the area the same cruise has no optimum: exit 3
    result = free_fuel(MERIDIAN)
    assert result.exit_code == 3, result.stderr


def test_a_density_that_does_not_settle_is_no_verdict_exit_3(tmp_path, monkeypatch):
    # with a temperature that changes in time the level cruise's one density is a fixed point
    # on the times (the first solve takes the air at departure); cut to two rounds it cannot
    # settle here (the air warms by 60 K in two hours): exit 3, no verdict, nothing written
    from docopt_cli.weather import route as route_module

    lons, lats = np.arange(0.0, 30.1, 5.0), np.arange(30.0, 60.1, 5.0)
    times = np.datetime64("2017-01-01T00:00", "ns") + np.array([0, 2], "timedelta64[h]")
    shape = (2, 3, len(lats), len(lons))
    temp = np.array([230.0, 290.0])[:, None, None, None] * np.ones(shape)
    dims = ("time", "level", "lat", "lon")
    xr.Dataset({"t": (dims, temp, {"units": "K"})},
               coords={"time": times, "level": ("level", [1000.0, 700.0, 400.0],
                                                {"units": "hPa"}),
                       "lat": lats, "lon": lons}).to_netcdf(tmp_path / "t.nc", engine="netcdf4")
    weather = {"file": "t.nc", "departure": "2017-01-01T00:30Z"}
    path = _config(tmp_path, weather, route=MERIDIAN)
    monkeypatch.setattr(route_module, "MAX_ROUNDS", 2)
    result = runner.invoke(app, ["solve", str(path), "--out", str(tmp_path / "out"), "-q"])
    assert result.exit_code == 3, result.output
    assert result.stderr.strip().startswith(
        "doc-aero: error: infeasible mission: the times of the level cruise through the weather "
        "file did not settle in 2 rounds (they still moved by "), result.stderr
    assert not (tmp_path / "out").exists()
    monkeypatch.undo()
    result = runner.invoke(app, ["solve", str(path), "--out", str(tmp_path / "out"), "-q"])
    assert result.exit_code == 0, result.output


def test_hold_edges_holds_the_last_valid_time(tmp_path):
    # Leaving 3 h after the file's last valid time with hold_edges: every sample takes the
    # last time's values, as does a flight leaving at that last time (it flies past it too).
    shutil.copy(UV, tmp_path / "uv.grib")
    route = {"from": {"lon": -0.45, "lat": 51.47}, "to": {"lon": 2.55, "lat": 49.01}}
    late = _solve(_config(tmp_path, {"file": "uv.grib", "departure": "2017-10-19T03:00Z",
                                     "hold_edges": True}, route=route))
    last = _solve(_config(tmp_path, {"file": "uv.grib", "departure": "2017-10-19T00:00Z",
                                     "hold_edges": True}, route=route))
    assert late.solution.doc_usd == pytest.approx(last.solution.doc_usd, rel=1e-12)
    assert late.weather["valid_times_used"] == ["2017-10-19T00:00Z"]


def test_grib_and_reordered_netcdf_give_the_same_solve(tmp_path):
    # The forecast sample as NetCDF, latitudes south first and longitudes -180..180, u and v
    # on their own level coordinates: the same route gives the same profile.
    reordered_netcdf(tmp_path / "uv.nc")
    shutil.copy(UV, tmp_path / "uv.grib")
    route = {"from": {"lon": -0.45, "lat": 51.47}, "to": {"lon": 2.55, "lat": 49.01}}
    runs = [_solve(_config(tmp_path, {"file": name, "departure": "2017-10-18T19:00Z"},
                           route=route)) for name in ("uv.grib", "uv.nc")]
    a, b = (r.solution for r in runs)
    np.testing.assert_allclose(a.airspeed, b.airspeed, rtol=1e-12)
    assert a.doc_usd == pytest.approx(b.doc_usd, rel=1e-12)
    assert runs[1].weather["format"] == "netcdf"


def test_a_route_without_pyproj_names_the_extra_to_install(tmp_path, monkeypatch):
    import sys

    monkeypatch.setitem(sys.modules, "pyproj", None)  # as if it were not installed
    path = _config(tmp_path, None, route=MERIDIAN)
    result = _invoke(path)
    assert result.exit_code == 2, result.output
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1, result.stderr
    assert "mission.route: the great circle needs pyproj: pip install 'doc-aero[weather]'" \
        in lines[0], lines[0]


def _changing_file(path):
    """A wind that turns from a 20 m/s headwind to a 10 m/s tailwind over three hours along
    a meridian (north component), in ten-minute steps."""
    lons = np.arange(0.0, 30.1, 5.0)
    lats = np.arange(30.0, 60.1, 5.0)
    hpa = np.array([1000.0, 700.0, 400.0])
    steps = np.arange(0, 181, 10)
    times = np.datetime64("2017-01-01T03:00", "ns") + steps.astype("timedelta64[m]")
    shape = (len(times), 3, len(lats), len(lons))
    north = (-20.0 + 30.0 * steps / 180.0)[:, None, None, None] * np.ones(shape)
    dims = ("time", "level", "lat", "lon")
    ds = xr.Dataset({"u": (dims, np.zeros(shape), {"units": "m s-1"}),
                     "v": (dims, north, {"units": "m s-1"})},
                    coords={"time": times, "level": ("level", hpa, {"units": "hPa"}),
                            "lat": lats, "lon": lons})
    ds.to_netcdf(path, engine="netcdf4")


def test_a_flight_longer_than_the_first_table_extends_it(tmp_path, monkeypatch):
    """The wind is tabulated for the file's valid times up to the route flown at 30 m/s; a
    flight still in the air at the table's last time extends it and is solved again: the
    same answer as a table that covered it from the start."""
    from docopt_cli.weather import route as route_module

    _changing_file(tmp_path / "w.nc")
    weather = {"file": "w.nc", "departure": "2017-01-01T03:00Z"}
    whole = _solve(_config(tmp_path, weather, route=MERIDIAN))
    assert whole.solution.success, whole.solution.message
    table = whole.problem.mission.wind
    assert table.time[-1] >= whole.solution.flight_time
    # the wind met changes along the flight (a headwind easing with time)
    assert whole.solution.headwind[0] == pytest.approx(20.0, rel=1e-9)
    assert whole.solution.headwind[-1] < 20.0 - 30.0 * whole.solution.flight_time / 10800 + 1e-6
    monkeypatch.setattr(route_module, "SLOW_GROUND_SPEED", 3000.0)  # a first table of 2 min
    short = _solve(_config(tmp_path, weather, route=MERIDIAN))
    assert short.problem.mission.wind.time[-1] >= short.solution.flight_time
    assert len(short.problem.mission.wind.time) < len(table.time)
    assert short.solution.doc_usd == pytest.approx(whole.solution.doc_usd, rel=1e-12)
    assert short.solution.flight_time == pytest.approx(whole.solution.flight_time, rel=1e-12)
