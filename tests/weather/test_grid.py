"""The interpolator against independent computations on the real ECMWF samples: scipy's
RegularGridInterpolator on values read with xarray/cfgrib directly (not the package's reader),
and a hand computation at a cell's midpoint."""

from __future__ import annotations

import math

import numpy as np
import pytest
import xarray as xr
from scipy.interpolate import RegularGridInterpolator

from docopt_cli.atmosphere import STANDARD_GRAVITY, geopotential_altitude
from docopt_cli.atmosphere import pressure as isa_pressure
from docopt_cli.weather import OutsideError, read_weather

from .conftest import ERA5, UV


def _direct(path, short_name):
    """One variable read straight with cfgrib's xarray engine, as (times [s], hPa, lat, lon,
    values[time, level, lat, lon]) with the file's own orders."""
    ds = xr.open_dataset(path, engine="cfgrib", backend_kwargs={
        "filter_by_keys": {"shortName": short_name}, "indexpath": ""})
    var = ds[short_name]
    if "step" in var.dims:
        times = (ds["valid_time"].values.astype("datetime64[s]").astype(np.int64)
                 .astype(float))
        var = var.transpose("step", "isobaricInhPa", "latitude", "longitude")
    else:
        times = ds["time"].values.astype("datetime64[s]").astype(np.int64).astype(float)
        var = var.transpose("number", "time", "isobaricInhPa", "latitude", "longitude")
    return (times, ds["isobaricInhPa"].values.astype(float), ds["latitude"].values.astype(float),
            ds["longitude"].values.astype(float), np.asarray(var.values, dtype=float))


def _scipy(times, hpa, lat, lon, values):
    """scipy's interpolator on (time, log p, lat, lon), the longitudes closed round the globe
    (the first column again at +360), every axis made increasing."""
    lon_c = np.append(lon, lon[0] + 360.0)
    vals = np.concatenate([values, values[..., :1]], axis=-1)
    o_lat, o_p = np.argsort(lat), np.argsort(hpa)
    vals = vals[:, o_p][:, :, o_lat]
    return RegularGridInterpolator((times, np.log(hpa[o_p] * 100.0), lat[o_lat], lon_c), vals)


@pytest.mark.parametrize("name", ["u", "v"])
def test_winds_against_scipy_at_random_points(name):
    rng = np.random.default_rng(24)
    times, hpa, lat, lon, values = _direct(UV, name)
    reference = _scipy(times, hpa, lat, lon, values)
    grid = read_weather(UV).grid(0)
    n = 400
    t = rng.uniform(times[0], times[-1], n)
    p = np.exp(rng.uniform(np.log(hpa.min() * 100), np.log(hpa.max() * 100), n))
    la = rng.uniform(-90, 90, n)
    lo = rng.uniform(0, 360, n)
    # the package takes any longitude: the same points written -180..180 and shifted by 720
    lo_shifted = np.where(lo > 180, lo - 360, lo) + 720 * rng.integers(-1, 2, n)
    ours = grid.interpolate(name, lo_shifted, la, p, t)
    expected = reference(np.column_stack([t, np.log(p), la, lo]))
    np.testing.assert_allclose(ours, expected, rtol=1e-9, atol=1e-9 * np.abs(values).max())


def test_temperature_and_geopotential_against_scipy_every_member():
    rng = np.random.default_rng(7)
    source = read_weather(ERA5)
    assert source.members == tuple(range(10))
    for short in ("t", "z"):
        times, hpa, lat, lon, values = _direct(ERA5, short)
        for member in (0, 4, 9):
            reference = _scipy(times, hpa, lat, lon, values[member])
            grid = source.grid(member)
            n = 200
            t = rng.uniform(times[0], times[-1], n)
            p = np.exp(rng.uniform(np.log(50000.0), np.log(85000.0), n))
            la, lo = rng.uniform(-90, 90, n), rng.uniform(0, 360, n)
            ours = grid.interpolate(short, lo, la, p, t)
            expected = reference(np.column_stack([t, np.log(p), la, lo]))
            np.testing.assert_allclose(ours, expected, rtol=1e-9)


def test_hand_computation_at_a_cell_midpoint():
    # u of the forecast sample at the middle of the cell 0..5 E, 45..50 N, halfway in log p
    # between 700 and 850 hPa and halfway between the two steps: the mean of the 16 corners
    # (every weight is 1/16), read with cfgrib directly.
    times, hpa, lat, lon, values = _direct(UV, "u")
    k = [list(hpa).index(700.0), list(hpa).index(850.0)]
    j = [list(lat).index(45.0), list(lat).index(50.0)]
    i = [list(lon).index(0.0), list(lon).index(5.0)]
    corners = values[np.ix_([0, 1], k, j, i)]
    expected = corners.sum() / 16.0
    grid = read_weather(UV).grid(0)
    p_mid = math.sqrt(700.0 * 850.0) * 100.0
    got = grid.interpolate("u", 2.5, 47.5, p_mid, times.mean())
    assert got == pytest.approx(expected, rel=1e-12)


def test_across_the_seam():
    # Between 355 E and 0 E (the grid's last and first columns): halfway is their mean.
    times, hpa, lat, _lon, values = _direct(UV, "u")
    grid = read_weather(UV).grid(0)
    k, j = list(hpa).index(500.0), list(lat).index(50.0)
    expected = 0.5 * (values[0, k, j, -1] + values[0, k, j, 0])
    for lon_query in (357.5, -2.5):
        assert grid.interpolate("u", lon_query, 50.0, 50000.0, times[0]) == \
            pytest.approx(expected, rel=1e-12)


def test_pressure_from_geopotential_brute_force():
    # Where the ERA5 sample has geopotential, the pressure at an altitude is where the
    # geopotential, interpolated at each level, equals g0 times the geopotential altitude
    # (linear in log p between the two levels), solved here in closed form from the direct
    # interpolation of the geopotential at 850 and 500 hPa.
    times, hpa, lat, lon, values = _direct(ERA5, "z")
    reference = _scipy(times, hpa, lat, lon, values[2])
    grid = read_weather(ERA5).grid(2)
    lo_, la, t = 10.0, 52.0, times[0] + 5 * 3600.0
    z850, z500 = (float(reference([t, math.log(h * 100), la, lo_])[0]) for h in (850, 500))
    for altitude in (2500.0, 4000.0, 5200.0):
        target = STANDARD_GRAVITY * geopotential_altitude(altitude)
        assert z850 < target < z500
        # Linear in log p: log p = log p850 + (target - z850)/(z500 - z850) (log p500 - log p850)
        f = (target - z850) / (z500 - z850)
        expected = math.exp(math.log(85000.0) + f * (math.log(50000.0) - math.log(85000.0)))
        got = float(grid.pressure_at(lo_, la, altitude, t))
        assert got == pytest.approx(expected, rel=1e-10)
        # a real atmosphere: within a few percent of ISA
        assert got == pytest.approx(isa_pressure(altitude), rel=0.05)


def test_isa_pressure_without_geopotential():
    grid = read_weather(UV).grid(0)
    assert float(grid.pressure_at(2.0, 48.0, 3000.0, grid.time[0])) == \
        pytest.approx(isa_pressure(3000.0), rel=1e-14)


def test_density_and_speed_of_sound_from_temperature():
    grid = read_weather(ERA5).grid(0)
    c = grid.conditions(2.0, 48.0, 3000.0, grid.time[1])
    t = float(c.temperature)
    # the ideal gas and a = sqrt(gamma R T), with R = 287.05287 J/(kg K), gamma = 1.4
    assert float(c.density) == pytest.approx(float(c.pressure) / (287.05287 * t), rel=1e-14)
    assert float(c.speed_of_sound) == pytest.approx(math.sqrt(1.4 * 287.05287 * t), rel=1e-14)


def test_outside_levels_times_area_name_what_is_covered():
    grid = read_weather(UV).grid(0)
    t0 = grid.time[0]
    with pytest.raises(OutsideError, match=r"pressure 300.0 hPa is outside the file's levels "
                       r"\(.*v on 1000 to 500 hPa"):
        grid.interpolate("v", 2.0, 48.0, 30000.0, t0)
    with pytest.raises(OutsideError, match=r"time 2017-10-19T06:00Z is outside the file's "
                       r"times \(.*2017-10-18T18:00Z to 2017-10-19T00:00Z"):
        grid.interpolate("u", 2.0, 48.0, 70000.0, t0 + 12 * 3600)
    # hold_edges: the edge values
    held = grid.interpolate("v", 2.0, 48.0, 30000.0, t0 + 12 * 3600, hold_edges=True)
    assert held == pytest.approx(grid.interpolate("v", 2.0, 48.0, 50000.0, grid.time[-1]))
