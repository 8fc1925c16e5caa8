"""The whole flight through weather: a uniform-wind file flies as the same constant wind, a
still file as still air, each climb and descent layer meets the wind recomputed independently
(scipy on the raw GRIB, at the place and time the profile says the aircraft is there), and the
fixed point on the times settles."""

from __future__ import annotations

import copy
import json
from pathlib import Path

import numpy as np
import pytest
import xarray as xr
import yaml

from docopt_cli.config import SolveConfig, load_config
from docopt_cli.runs import run_solve

from .raw import raw_wind
from .test_solve import MERIDIAN, _uniform_file

ROOT = Path(__file__).resolve().parents[2]
WHOLE = yaml.safe_load((ROOT / "configs" / "efanx-whole.yaml").read_text())


def _config(tmp_path, weather=None, **mission):
    data = copy.deepcopy(WHOLE)
    data["mission"].pop("distance")
    data["mission"]["altitude"] = {"choose": ["3000 m", "5000 m"], "step": "1000 m"}
    data["mission"].pop("reserve")  # the reserve flies in still ISA air: kept out here
    data["mission"].update(mission)
    if weather is not None:
        data["weather"] = weather
    path = tmp_path / "c.yaml"
    path.write_text(yaml.safe_dump(data))
    return path


def _run(path):
    return run_solve(load_config(path, SolveConfig))


@pytest.mark.parametrize("east, north", [(6.0, -15.0), (0.0, 0.0)])
def test_a_uniform_wind_file_flies_as_the_same_constant_wind(tmp_path, east, north):
    # Along a meridian the course is 0: the north component is a headwind of -north, the
    # east one a crosswind of +east, at every altitude of every phase.
    _uniform_file(tmp_path / "w.nc", east=east, north=north)
    weather = {"file": "w.nc", "departure": "2017-01-01T03:00Z", "hold_edges": True}
    got = _run(_config(tmp_path, weather, route=MERIDIAN))
    distance = got.problem.mission.distance
    wind = {"headwind": f"{-north} m/s", "crosswind": f"{east} m/s"} if east or north else None
    ref = _run(_config(tmp_path, None, distance=f"{distance} m",
                       **({"wind": wind} if wind else {})))
    assert got.solution.success and ref.solution.success
    assert got.solution.cruise_altitude == ref.solution.cruise_altitude
    assert got.solution.doc_usd == pytest.approx(ref.solution.doc_usd, rel=1e-9)
    assert got.solution.flight_time == pytest.approx(ref.solution.flight_time, rel=1e-9)
    for a, b in zip(got.solution.altitudes, ref.solution.altitudes):
        assert a["doc_usd"] == pytest.approx(b["doc_usd"], rel=1e-9)
    assert got.weather["rounds"] >= 1


def test_the_example_meets_the_forecasts_wind_where_and_when_each_layer_is_flown():
    from pyproj import Geod

    from docopt_cli.atmosphere import pressure

    cfg = load_config(ROOT / "configs" / "efanx-whole-weather.yaml", SolveConfig)
    run = run_solve(cfg)
    s = run.solution
    assert s.success and run.weather["rounds"] <= 6
    # the still-air comparison is the same whole flight in the ISA without wind
    assert run.still_air is not None and run.still_air.success
    assert run.still_air.distance[-1] == pytest.approx(s.distance[-1], rel=1e-12)
    assert not np.any(run.still_air.headwind) and not np.any(run.still_air.crosswind)
    geod = Geod(ellps="WGS84")
    r = cfg.mission.route
    az, _, total = geod.inv(r.from_.lon, r.from_.lat, r.to.lon, r.to.lat)
    assert s.distance[-1] == pytest.approx(total, rel=1e-9)
    departure = cfg.weather.departure_seconds
    for name in ("climb", "descent"):
        rows = np.flatnonzero(s.phase == name)[1:-1]  # the edges between layers
        x, h, t = s.distance[rows], s.altitude[rows], s.time[rows]
        n = len(rows)
        lon, lat, back = geod.fwd(np.full(n, r.from_.lon), np.full(n, r.from_.lat),
                                  np.full(n, az), x)
        course = np.radians(np.mod(np.asarray(back) + 180.0, 360.0))
        u, v = raw_wind(np.asarray(lon), np.asarray(lat), pressure(h), departure + t)
        head = -(u * np.sin(course) + v * np.cos(course))
        cross = u * np.cos(course) - v * np.sin(course)
        # each layer flies the wind at its middle altitude, at the place and time the last
        # round put it; the profile's edges interpolate between the layers: a few dm/s
        np.testing.assert_allclose(s.headwind[rows], head, atol=0.3)
        np.testing.assert_allclose(s.crosswind[rows], cross, atol=0.3)
        assert np.ptp(head) > 1.0, name  # the wind does change with height
    cruise = s.phase == "cruise"
    hc = s.cruise_altitude
    x, t = s.distance[cruise], s.time[cruise]
    n = int(cruise.sum())
    lon, lat, back = geod.fwd(np.full(n, r.from_.lon), np.full(n, r.from_.lat), np.full(n, az), x)
    course = np.radians(np.mod(np.asarray(back) + 180.0, 360.0))
    u, v = raw_wind(np.asarray(lon), np.asarray(lat), np.full(n, pressure(hc)), departure + t)
    # the cruise reads its table of the wind at its own times (from the climb's end): the
    # file's wind there to 1e-6 m/s
    np.testing.assert_allclose(s.headwind[cruise], -(u * np.sin(course) + v * np.cos(course)),
                               rtol=0, atol=1e-6)
    np.testing.assert_allclose(s.crosswind[cruise], u * np.cos(course) - v * np.sin(course),
                               rtol=0, atol=1e-6)


def test_each_candidate_altitude_is_priced_near_its_own_flight_through_the_weather():
    # a candidate other than the chosen one: its cruise reads the wind at its own times, its
    # climb and descent the air where and when the chosen flight was at each altitude. Its
    # price in the table is near the same candidate flown alone through the weather (its own
    # fixed point on its own times): 1.9e-5 measured at 3,500 m (3.1e-5 when the cruise, too,
    # was flown at the chosen flight's times)
    from docopt_cli.runs import solver_options
    from docopt_cli.weather.flight import fly_through_weather

    cfg = load_config(ROOT / "configs" / "efanx-whole-weather.yaml", SolveConfig)
    w = cfg.weather
    grid, route = w.source.grid(w.member), cfg.mission.route.core()
    args = (cfg.problem(), cfg.flight_plan())
    extra = dict(arrival=cfg.core_arrival(), reserve=cfg.core_reserve(), **solver_options(cfg))
    full = fly_through_weather(*args, cfg.mission.altitude_candidates, grid, route,
                               w.departure_seconds, **extra)
    table = {a["altitude_m"]: a["doc_usd"] for a in full.solution.altitudes}
    assert full.solution.cruise_altitude == 5500.0
    own = fly_through_weather(*args, (3500.0,), grid, route, w.departure_seconds, **extra)
    assert own.success and own.solution.flight_time > full.solution.flight_time + 60.0
    assert table[3500.0] == pytest.approx(own.solution.doc_usd, rel=2.5e-5)


def test_a_headwind_that_grows_with_height_costs_more_the_higher_the_cruise(tmp_path):
    # a north wind of 3 m/s at 1000 hPa to 33 m/s at 400 hPa, flown due north: the higher
    # the cruise, the stronger the headwind it meets, and the more it costs against still air
    lons, lats = np.arange(0.0, 30.1, 5.0), np.arange(30.0, 60.1, 5.0)
    hpa = np.array([1000.0, 700.0, 400.0])
    times = np.datetime64("2017-01-01T00:00", "ns") + np.array([0, 12], "timedelta64[h]")
    shape = (2, 3, len(lats), len(lons))
    north = np.broadcast_to(np.array([-3.0, -18.0, -33.0])[None, :, None, None], shape)
    dims = ("time", "level", "lat", "lon")
    xr.Dataset({"u": (dims, np.zeros(shape), {"units": "m s-1"}),
                "v": (dims, north.copy(), {"units": "m s-1"})},
               coords={"time": times, "level": ("level", hpa, {"units": "hPa"}),
                       "lat": lats, "lon": lons}).to_netcdf(tmp_path / "w.nc")
    weather = {"file": "w.nc", "departure": "2017-01-01T03:00Z", "hold_edges": True}
    windy = _run(_config(tmp_path, weather, route=MERIDIAN))
    _uniform_file(tmp_path / "still.nc", east=0.0, north=0.0)
    still = _run(_config(tmp_path, {**weather, "file": "still.nc"}, route=MERIDIAN))
    assert windy.solution.success and still.solution.success
    penalty = [a["doc_usd"] - b["doc_usd"] for a, b in zip(windy.solution.altitudes,
                                                           still.solution.altitudes)]
    assert all(p > 0 for p in penalty) and np.all(np.diff(penalty) > 0), penalty
    assert windy.solution.cruise_altitude <= still.solution.cruise_altitude


def test_times_that_do_not_settle_are_one_line_exit_3_with_how_far_they_moved(tmp_path,
                                                                              monkeypatch):
    # one round cannot settle the times (the first flight meets the air at departure time):
    # the run says so, with the rounds and the last change: no verdict (exit 3, as a shooting
    # that does not converge), not an answer, and not a fault of the config
    from typer.testing import CliRunner

    import docopt_cli.weather.flight as wf
    from docopt_cli.cli import app

    monkeypatch.setattr(wf, "MAX_ROUNDS", 1)
    result = CliRunner().invoke(app, ["solve", str(ROOT / "configs" / "efanx-whole-weather.yaml"),
                                      "--out", str(tmp_path / "out"), "-q"])
    assert result.exit_code == 3, result.output
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1, result.stderr
    assert lines[0].startswith("doc-aero: error: infeasible mission: the flight's times through "
                               "the weather file did not settle in 1 rounds (they still moved "
                               "by "), lines[0]
    assert lines[0].endswith(" s in the last one): no verdict"), lines[0]
    assert not (tmp_path / "out").exists()  # nothing half-written
    # --json: the summary says so too, without a profile
    result = CliRunner().invoke(app, ["solve", str(ROOT / "configs" / "efanx-whole-weather.yaml"),
                                      "--out", str(tmp_path / "out"), "--json"])
    assert result.exit_code == 3
    summary = json.loads(result.stdout)
    assert summary["success"] is False and summary["status"] == "shooting_failed"
    assert summary["weather"]["rounds"] == 1


def test_a_failed_flight_through_the_weather_keeps_its_own_verdict(tmp_path):
    # the fourth audit's mutants 22 and 23: a whole flight through the weather that fails
    # with a profile (here too heavy for its fuel: it would end below the empty mass) is that
    # verdict after its first round, exit 3 with its own words; neither another round nor a
    # "did not settle" (no verdict) in its place
    from typer.testing import CliRunner

    from docopt_cli.cli import app
    from docopt_cli.runs import solver_options
    from docopt_cli.weather.flight import fly_through_weather

    data = yaml.safe_load((ROOT / "configs" / "efanx-whole-weather.yaml").read_text())
    data["mission"]["altitude"] = "3000 m"
    data["mission"].pop("reserve", None)
    data["mission"].pop("initial_mass", None)
    data["mission"]["initial_weight"] = "251600 N"
    data["weather"]["file"] = str(ROOT / "tests" / "data" / "weather" /
                                  "uv_on_different_levels.grib")
    path = tmp_path / "heavy.yaml"
    path.write_text(yaml.safe_dump(data))
    cfg = load_config(path, SolveConfig)
    w = cfg.weather
    flown = fly_through_weather(cfg.problem(), cfg.flight_plan(),
                                cfg.mission.altitude_candidates, w.source.grid(w.member),
                                cfg.mission.route.core(), w.departure_seconds,
                                **solver_options(cfg))
    assert not flown.success and flown.rounds == 1
    assert len(flown.solution.distance) and not flown.solution.success
    assert str(flown.solution.status) == "below_empty_weight"
    result = CliRunner().invoke(app, ["solve", str(path), "--out", str(tmp_path / "out"), "-q"])
    assert result.exit_code == 3, result.output
    assert "empty mass" in result.stderr and "did not settle" not in result.stderr
