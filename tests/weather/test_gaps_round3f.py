"""Gaps before the sixth audit in the weather reader's units and plausibility checks (mutants
planted by hand, each survived the suite): the factors are the units' definitions (the knot is
1,852 m an hour, 0 degC is 273.15 K, a kilopascal 1,000 Pa and a millibar 100 Pa), the ranges
docs/weather.md's ("winds within 250 m/s, temperatures 120 to 350 K")."""

from __future__ import annotations

import numpy as np
import pytest

from docopt_cli.weather import WeatherFileError, read_weather

from .test_read import _dataset

KNOT = 1852.0 / 3600.0


def _write(tmp_path, ds, name="w.nc"):
    path = tmp_path / name
    ds.to_netcdf(path, engine="netcdf4")
    return path


@pytest.mark.parametrize("unit", ["knots", "knot", "kt", "kn"])
def test_a_wind_in_knots_is_read_as_1852_m_an_hour(tmp_path, unit):
    ds = _dataset()
    raw = ds["u"].values.astype(float)
    for v in ("u", "v"):
        ds[v].attrs["units"] = unit
    grid = read_weather(_write(tmp_path, ds, f"{unit}.nc")).grid(0)
    # (time, level, lat, lon) with levels increasing in pressure: 500 hPa first, as written
    # 850 then 500: the level axis reversed
    np.testing.assert_allclose(grid.variables["u"].values, raw[:, ::-1] * KNOT, rtol=1e-6)


@pytest.mark.parametrize(("unit", "offset"), [("degC", 273.15), ("celsius", 273.15),
                                              ("K", 0.0), ("kelvin", 0.0)])
def test_a_temperature_in_celsius_is_read_plus_273_15(tmp_path, unit, offset):
    ds = _dataset()
    celsius = np.array([-10.0, -40.0])[None, :, None, None] * np.ones(ds["u"].shape)
    ds["t"] = (ds["u"].dims, celsius + (273.15 - offset), {"units": unit})
    grid = read_weather(_write(tmp_path, ds)).grid(0)
    t = grid.variables["t"].values
    # 500 hPa (-40 degC) first, then 850 hPa (-10 degC)
    np.testing.assert_allclose(t[:, 0], 233.15, rtol=1e-12)
    np.testing.assert_allclose(t[:, 1], 263.15, rtol=1e-12)


@pytest.mark.parametrize(("unit", "per_hpa"), [("kPa", 0.1), ("mbar", 1.0), ("mb", 1.0),
                                               ("millibars", 1.0), ("hPa", 1.0),
                                               ("Pa", 100.0)])
def test_level_pressures_in_each_unit(tmp_path, unit, per_hpa):
    # the same levels, 850 and 500 hPa, written in each unit (85 and 50 kPa, 85,000 Pa, ...)
    ds = _dataset()
    ds = ds.assign_coords(isobaricInhPa=ds["isobaricInhPa"].values * per_hpa)
    ds["isobaricInhPa"].attrs["units"] = unit
    grid = read_weather(_write(tmp_path, ds)).grid(0)
    np.testing.assert_allclose(grid.variables["u"].pressure, [50000.0, 85000.0], rtol=1e-12)


@pytest.mark.parametrize(("kelvin", "ok"), [(120.0, True), (350.0, True), (119.5, False),
                                            (350.5, False)])
def test_temperatures_from_120_to_350_k_are_plausible(tmp_path, kelvin, ok):
    ds = _dataset()
    ds["t"] = (ds["u"].dims, np.full(ds["u"].shape, 250.0), {"units": "K"})
    ds["t"][0, 0, 0, 0] = kelvin
    path = _write(tmp_path, ds)
    if ok:
        assert read_weather(path).grid(0).variables["t"].values.min() == min(kelvin, 250.0)
    else:
        with pytest.raises(WeatherFileError, match="outside the plausible 120 to 350"):
            read_weather(path)


@pytest.mark.parametrize(("speed", "ok"), [(-250.0, True), (250.0, True), (-250.5, False),
                                           (250.5, False)])
def test_winds_within_250_m_per_s_are_plausible(tmp_path, speed, ok):
    ds = _dataset()
    u = ds["u"].values.astype("float64")
    u[0, 0, 0, 0] = speed
    ds["u"] = (ds["u"].dims, u, {"units": "m s-1"})
    path = _write(tmp_path, ds)
    if ok:
        assert speed in read_weather(path).grid(0).variables["u"].values
    else:
        with pytest.raises(WeatherFileError, match="outside the plausible -250 to 250"):
            read_weather(path)


def test_a_level_at_zero_pressure_is_refused(tmp_path):
    ds = _dataset(levels=(850.0, 0.0))
    with pytest.raises(WeatherFileError, match="has pressures that are not positive"):
        read_weather(_write(tmp_path, ds))


def test_a_valid_time_given_twice_is_refused(tmp_path):
    # "valid times must increase strictly"
    ds = _dataset()
    t0 = ds["time"].values[0]
    ds = ds.assign_coords(time=np.array([t0, t0]))
    with pytest.raises(WeatherFileError, match="valid times must increase strictly"):
        read_weather(_write(tmp_path, ds))


@pytest.mark.parametrize("lat", [(-60.0, 0.0, 91.0), (-91.0, 0.0, 60.0)])
def test_latitudes_beyond_the_poles_are_refused(tmp_path, lat):
    ds = _dataset(lat=lat)
    with pytest.raises(WeatherFileError, match="latitudes must be within -90 to 90 deg"):
        read_weather(_write(tmp_path, ds))
    # and the poles themselves are latitudes
    ok = _dataset(lat=(-90.0, 0.0, 90.0))
    assert read_weather(_write(tmp_path, ok, "poles.nc")).grid(0).latitude.tolist() == \
        [-90.0, 0.0, 90.0]


def test_an_ensemble_member_numbered_twice_is_refused(tmp_path):
    ds = _dataset().expand_dims(number=[3, 3])
    with pytest.raises(WeatherFileError, match="must hold distinct whole numbers"):
        read_weather(_write(tmp_path, ds))
    ok = _dataset().expand_dims(number=[3, 5])
    assert read_weather(_write(tmp_path, ok, "ok.nc")).members == (3, 5)


def test_forecast_steps_are_valid_times_after_the_reference_time(tmp_path):
    # a forecast written as steps from a reference time (cfgrib's layout, no valid_time): the
    # valid times are the reference plus each step, 2017-01-01T00Z + 0 h and + 6 h
    ds = _dataset().rename({"time": "step"})
    ds = ds.assign_coords(step=np.array([0, 6], dtype="timedelta64[h]").astype(
        "timedelta64[ns]"), time=np.datetime64("2017-01-01T00:00", "ns"))
    grid = read_weather(_write(tmp_path, ds)).grid(0)
    assert grid.time.tolist() == [1483228800.0, 1483228800.0 + 6 * 3600.0]


def test_one_forecast_step_is_a_valid_time_after_the_reference_time(tmp_path):
    # one field, its time and step scalar coordinates (a single GRIB message's layout): the
    # valid time is 2017-01-01T00Z + 6 h
    ds = _dataset().isel(time=0).assign_coords(
        step=np.timedelta64(6, "h").astype("timedelta64[ns]"))
    grid = read_weather(_write(tmp_path, ds)).grid(0)
    assert grid.time.tolist() == [1483228800.0 + 6 * 3600.0]


def test_a_grid_across_greenwich_in_0_to_360_longitudes_is_read_in_order(tmp_path):
    # 355, 0, 5, 10 deg E increase across the meridian (the first step, 0 - 355, is +5 deg
    # round the globe): read as -5 to 10 deg, the values following their columns (u is
    # lon180 / 10 + ..., tests/weather/test_read.py's field)
    ds = _dataset(lon=(355.0, 0.0, 5.0, 10.0))
    grid = read_weather(_write(tmp_path, ds)).grid(0)
    assert grid.longitude.tolist() == [-5.0, 0.0, 5.0, 10.0]
    u = grid.variables["u"].values[0, 0, 0]  # 500 hPa, the first latitude, at 00Z
    np.testing.assert_allclose(np.diff(u), 0.5, rtol=1e-6)  # 5 deg / 10 a column
