"""plan with weather: the wind field over the city is the file's wind at the cruise altitude
and departure (scipy on the raw GRIB at the grid lines' longitudes and latitudes), and a plan
through it equals the plan through a wind_field CSV of the same values."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
import xarray as xr
import yaml
from scipy.interpolate import RegularGridInterpolator

from docopt_cli.atmosphere import pressure
from docopt_cli.config import PlanConfig, load_config
from docopt_cli.runs import run_plan

from .conftest import UV

ROOT = Path(__file__).resolve().parents[2]


def _plan_data(tmp_path, **extra):
    data = {
        "aircraft": str(ROOT / "configs" / "aircraft" / "e430.yaml"),
        "costs": {"time": "1.8 USD/h", "electricity": "0.06 USD/kWh", "fuel": "0 USD/kWh"},
        "mission": {"start": {"lon": 24.90, "lat": 60.15}, "goal": {"lon": 25.00, "lat": 60.20},
                    "altitude": "300 m", "initial_weight": "4600 N",
                    "initial_charge": "360000 C", "gravity": 9.8},
        "city": {"obstacles": [{"x": 2500, "y": 2500, "radius": 300, "height": 400}]},
        "planner": {"algorithm": "informed_rrt_star", "samples": 300, "seed": 2},
    }
    for key, value in extra.items():
        if key == "mission":
            data["mission"].update(value)
        else:
            data[key] = value
    path = tmp_path / f"plan{len(list(tmp_path.glob('plan*.yaml')))}.yaml"
    path.write_text(yaml.safe_dump(data))
    return path


def test_field_is_the_files_wind_and_plans_like_a_wind_field_file(tmp_path):
    weather = {"file": str(UV), "departure": "2017-10-18T21:00Z"}
    cfg = load_config(_plan_data(tmp_path, weather=weather), PlanConfig)
    field = cfg.mission.core_wind()
    assert field.east.shape == (17, 17)
    # independent: the raw GRIB through scipy at the grid lines' lon/lat, ISA's pressure at
    # 300 m, halfway between the two valid times
    frame = cfg._geo.city.frame
    x, y = np.meshgrid(field.x, field.y)
    lon, lat = frame.to_lonlat(x, y)
    t = np.datetime64("2017-10-18T21:00").astype("datetime64[s]").astype(np.int64)
    p = pressure(300.0)
    for short, got in (("u", field.east), ("v", field.north)):
        ds = xr.open_dataset(UV, engine="cfgrib", backend_kwargs={
            "filter_by_keys": {"shortName": short}, "indexpath": ""})
        var = ds[short].transpose("step", "isobaricInhPa", "latitude", "longitude")
        vt = ds["valid_time"].values.astype("datetime64[s]").astype(np.int64).astype(float)
        hpa = ds["isobaricInhPa"].values
        vals = np.asarray(var.values, dtype=float)[:, ::-1][:, :, ::-1]
        f = RegularGridInterpolator((vt, np.log(hpa[::-1] * 100), ds["latitude"].values[::-1],
                                     ds["longitude"].values), vals)
        want = f(np.column_stack([np.full(lon.size, t), np.full(lon.size, math.log(p)),
                                  lat.ravel(), lon.ravel()])).reshape(lon.shape)
        np.testing.assert_allclose(got, want, rtol=1e-9, atol=1e-12)
    # the same field as a wind_field CSV: the same plan, to the last digit
    csv = tmp_path / "field.csv"
    rows = ["x,y,u,v"] + [f"{xx:.17g},{yy:.17g},{uu:.17g},{vv:.17g}" for xx, yy, uu, vv in zip(
        x.ravel(), y.ravel(), field.east.ravel(), field.north.ravel())]
    csv.write_text("\n".join(rows) + "\n")
    through_weather = run_plan(cfg)
    through_file = run_plan(load_config(_plan_data(tmp_path, mission={
        "wind_field": str(csv)}), PlanConfig))
    assert through_weather.cruise.doc_usd == pytest.approx(through_file.cruise.doc_usd,
                                                           rel=1e-12)


def test_plan_weather_needs_the_globe_and_refuses_visibility(tmp_path):
    from docopt_cli.config import ConfigError

    weather = {"file": str(UV), "departure": "2017-10-18T21:00Z"}
    with pytest.raises(ConfigError, match="weather: needs a city on the globe"):
        load_config(_plan_data(tmp_path, weather=weather,
                               mission={"start": [0, 0], "goal": [3000, 3000]}), PlanConfig)
    with pytest.raises(ConfigError, match=r"planner.algorithm: visibility"):
        load_config(_plan_data(tmp_path, weather=weather,
                               planner={"algorithm": "visibility"}), PlanConfig)
    # ISA at -10 m: 1014.45 hPa, below the lowest level (1000 hPa)
    with pytest.raises(ConfigError, match=r"pressure 1014.5 hPa is outside the file.s levels"):
        load_config(_plan_data(tmp_path, weather=weather, mission={"altitude": "-10 m"}),
                    PlanConfig)


def test_plan_takes_the_files_air(tmp_path):
    # A uniform 250 K file without wind: no field (still air), and the density p / (R T) at
    # ISA's pressure at 300 m (no geopotential in the file).
    from docopt_cli.atmosphere import pressure

    lons, lats = np.arange(20.0, 31.0, 5.0), np.arange(55.0, 66.0, 5.0)
    times = np.datetime64("2017-01-01T00:00", "ns") + np.array([0, 6], "timedelta64[h]")
    shape = (2, 2, 3, 3)
    ds = xr.Dataset({"t": (("time", "plev", "lat", "lon"), np.full(shape, 250.0),
                           {"units": "K"})},
                    coords={"time": times, "plev": ("plev", [100000.0, 85000.0],
                                                    {"units": "Pa"}),
                            "lat": lats, "lon": lons})
    ds.to_netcdf(tmp_path / "t.nc", engine="netcdf4")
    cfg = load_config(_plan_data(tmp_path, weather={"file": str(tmp_path / "t.nc"),
                                                    "departure": "2017-01-01T01:00Z"}),
                      PlanConfig)
    assert cfg.mission.core_wind() is None
    m = cfg.cruise_mission(1.0)
    assert m.air_density == pytest.approx(pressure(300.0) / (287.05287 * 250.0), rel=1e-12)
    assert m.speed_of_sound == pytest.approx(math.sqrt(1.4 * 287.05287 * 250.0), rel=1e-12)
