"""The third audit of round three (docs/mutation-audit.md, "Round three, third audit"): what the
weather's tests missed, each against a reference of its own (the docs' rules for sampling,
units, plausible ranges, sizes and the ensemble's spread; a track written by hand)."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from docopt_cli.weather import WeatherFileError, read_weather
from docopt_cli.weather.grid import Levels, WeatherGrid
from docopt_cli.weather.route import GreatCircle, sample_distances, solve_through_weather
from tests.problems import e430_problem
from tests.weather.test_read import _dataset

from .conftest import ERA5, UV

T0 = 1483228800.0  # 2017-01-01T00:00Z


def _grid(step=5.0):
    lon, lat = np.arange(0.0, 30.0 + step / 2, step), np.arange(30.0, 60.0 + step / 2, step)
    p = np.array([400e2, 700e2, 1000e2])
    shape = (2, len(p), len(lat), len(lon))
    return WeatherGrid(lon, lat, np.array([T0, T0 + 12 * 3600.0]),
                       {"u": Levels(p, np.zeros(shape)), "v": Levels(p, np.zeros(shape))})


# --- mutant 25: four samples a grid cell ---------------------------------------------------------

def test_a_fine_grid_is_sampled_four_times_a_cell():
    # docs/weather.md: "four samples per grid cell (by the smaller spacing, a degree taken as
    # 111.2 km), at least 33 and at most 2,001". A 0.25 deg grid over 347 km: 27.8 km a cell,
    # so at least 4 * 347 / 27.8 = 50 intervals (more than the 33 samples' floor).
    d = sample_distances(_grid(0.25), 347e3)
    cell = 0.25 * 111.195e3
    assert np.all(np.diff(d) <= cell / 4 * (1 + 1e-9))
    assert len(d) - 1 >= 4 * 347e3 / cell - 1


# --- mutant 26: a still-air failure is not a settled solve ---------------------------------------

def test_a_cruise_that_cannot_be_flown_in_still_air_is_not_a_settled_solve():
    # 1 kW of power cannot hold the E430 up at any airspeed: no still-air optimum, so no round
    problem = e430_problem()
    ac = dataclasses.replace(problem.aircraft, max_power=1e3)
    route = GreatCircle((10.0, 40.0), (10.0, 40.1))
    problem = dataclasses.replace(problem, aircraft=ac, mission=dataclasses.replace(
        problem.mission, distance=route.distance, altitude=1000.0))
    got = solve_through_weather(problem, _grid(), route, T0 + 3600.0)
    assert not got.solution.has_profile
    assert not got.success and got.message


# --- mutant 27: the descent's track, altitude increasing -----------------------------------------

def test_the_descents_track_pairs_each_altitude_with_its_own_distance_and_time():
    # A flight written by hand: up 0 -> 1,000 m over 10 km and 100 s, down from 20 km (200 s) to
    # 30 km (300 s). descent() lists its rows altitude first, increasing: each (altitude,
    # distance, time) must be a row of the flight.
    from docopt_cli.weather.flight import Track

    track = Track(np.array([0.0, 5e3, 10e3, 20e3, 25e3, 30e3]),
                  np.array([0.0, 500.0, 1000.0, 1000.0, 500.0, 0.0]),
                  np.array([0.0, 50.0, 100.0, 200.0, 250.0, 300.0]),
                  np.array(["climb"] * 3 + ["descent"] * 3, dtype=object))
    a, d, t = track.descent()
    assert list(a) == [0.0, 500.0, 1000.0]
    assert list(d) == [30e3, 25e3, 20e3]
    assert list(t) == [300.0, 250.0, 200.0]


# --- mutant 28: kilopascals ----------------------------------------------------------------------

def test_levels_in_kilopascals_are_a_thousand_pascals(tmp_path):
    path = tmp_path / "kpa.nc"
    _dataset(level_units="kPa", levels=(85.0, 50.0)).to_netcdf(path, engine="netcdf4")
    grid = read_weather(path).grid(0)
    assert list(grid.variables["u"].pressure) == [50.0 * 1000.0, 85.0 * 1000.0]


# --- mutant 29: one implausible end is enough ----------------------------------------------------

def test_a_wind_implausible_at_one_end_only_is_refused(tmp_path):
    # u from -160 to 345 m/s: within the plausible 250 m/s below, past it above
    path = tmp_path / "fast.nc"
    ds = _dataset()
    ds["u"] = ds["u"] * 10
    ds["u"].attrs["units"] = "m s-1"
    ds.to_netcdf(path, engine="netcdf4")
    assert float(ds["u"].min()) > -250.0 and float(ds["u"].max()) > 250.0
    with pytest.raises(WeatherFileError, match="outside the plausible"):
        read_weather(path)


# --- mutant 30: a GRIB file's data counted as float64 bytes --------------------------------------

def test_a_grib_files_data_are_counted_at_eight_bytes_a_value(monkeypatch):
    # docs/weather.md: "the data of the variables used (all members), as float64, at most
    # 400 MB". The values of the sample's variables, counted by cfgrib here, times 8 bytes.
    import cfgrib

    import docopt_cli.weather.read as read

    names = set(read_weather(UV).names.values())
    values = 0
    seen = set()
    for ds in cfgrib.open_datasets(str(UV), backend_kwargs={"indexpath": ""}, cache=False):
        for name, var in ds.data_vars.items():
            if name in names and name not in seen:
                seen.add(name)
                values += var.size
        ds.close()
    assert seen == names
    read.clear_weather_cache()
    monkeypatch.setattr(read, "MAX_DATA_BYTES", 8 * values - 1)
    with pytest.raises(WeatherFileError, match="declares"):
        read_weather(UV)
    monkeypatch.setattr(read, "MAX_DATA_BYTES", 8 * values)
    read_weather(UV)
    read.clear_weather_cache()


# --- mutant 31: the ensemble's standard deviation over the members -------------------------------

def test_the_ensembles_spread_is_the_members_population_deviation():
    # docs/weather.md: "standard deviation (ddof 0)"
    from docopt_cli.weather.ensemble import spread

    s = spread([1.0, 2.0, 3.0, 4.0, None])
    assert s["mean"] == 2.5
    assert math.isclose(s["std"], math.sqrt((1.5 ** 2 + 0.5 ** 2) * 2 / 4), rel_tol=1e-15)


# --- mutant 32: the air density is the file's temperature's to set -------------------------------

def _config(tmp_path, weather_file, **mission):
    import yaml

    from docopt_cli.config import load_config
    from tests.problems import CONFIGS

    data = yaml.safe_load((CONFIGS / "efanx-weather-ensemble.yaml").read_text())
    data["aircraft"] = str(CONFIGS / "aircraft" / "efanx.yaml")
    data["weather"] = {"file": str(weather_file), "departure": "2017-01-01T06:00Z"
                       if weather_file == ERA5 else "2017-10-18T18:00Z"}
    data["mission"].update(mission)
    path = tmp_path / "c.yaml"
    path.write_text(yaml.safe_dump(data))
    return load_config(path)


def test_an_air_density_is_refused_with_a_files_temperature_and_kept_with_its_wind(tmp_path):
    from docopt_cli.config import ConfigError

    with pytest.raises(ConfigError, match="the file's temperature sets the air density"):
        _config(tmp_path, ERA5, air_density=0.74)  # temperature, no wind
    cfg = _config(tmp_path, UV, air_density=0.74)  # wind, no temperature: ISA's air otherwise
    assert cfg.mission.air_density == 0.74
