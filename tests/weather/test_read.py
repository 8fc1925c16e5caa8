"""The reader: coordinate spellings, orders and units on small synthetic NetCDF files written
here with xarray; the same data as GRIB and as NetCDF; bad files, each one line."""

from __future__ import annotations

import numpy as np
import pytest
import xarray as xr

from docopt_cli.weather import WeatherFileError, read_weather

from .conftest import ERA5, UV
from .raw import reordered_netcdf

T0 = np.datetime64("2017-01-01T00:00", "ns")


def _dataset(lon_name="longitude", lat_name="latitude", level_name="isobaricInhPa",
             level_units="hPa", time_name="time", names=("u", "v"), standard=False,
             lon=None, lat=None, levels=(850.0, 500.0), reverse_lat=False):
    """A grid whose values are a known function of the coordinates, so that any spelling or
    order gives the same field: u = lon180/10 + lat/20 + hPa/100 + hours, v = -u/2."""
    lon = np.arange(0.0, 360.0, 30.0) if lon is None else np.asarray(lon, dtype=float)
    lat = np.arange(-60.0, 61.0, 30.0) if lat is None else np.asarray(lat, dtype=float)
    if reverse_lat:
        lat = lat[::-1]
    hpa = np.asarray(levels, dtype=float)
    times = T0 + np.array([0, 6], dtype="timedelta64[h]")
    hours = np.array([0.0, 6.0])
    lon180 = (lon + 180.0) % 360.0 - 180.0
    u = (lon180[None, None, None, :] / 10 + lat[None, None, :, None] / 20 +
         hpa[None, :, None, None] / 100 + hours[:, None, None, None])
    level_values = hpa * (100.0 if level_units == "Pa" else 1.0)
    coords = {time_name: times, level_name: (level_name, level_values),
              lat_name: lat, lon_name: lon}
    attrs = {} if level_units is None else {"units": level_units}
    dims = (time_name, level_name, lat_name, lon_name)
    data = {}
    for short, std, values in ((names[0], "eastward_wind", u),
                               (names[1], "northward_wind", -u / 2)):
        data[short] = (dims, values.astype("float32"),
                       {"units": "m s-1", **({"standard_name": std} if standard else {})})
    ds = xr.Dataset(data, coords=coords)
    ds[level_name].attrs.update(attrs)
    return ds


def _reference(lon, lat, hpa, hours):
    lon180 = (np.asarray(lon) + 180.0) % 360.0 - 180.0
    return lon180 / 10 + lat / 20 + hpa / 100 + hours


@pytest.mark.parametrize("spelling", [
    dict(),
    dict(lon_name="lon", lat_name="lat", level_name="level"),
    dict(level_name="pressure_level"),
    dict(level_name="plev", level_units="Pa"),
    dict(time_name="valid_time"),
    dict(names=("ua", "va"), standard=True),
    dict(reverse_lat=True),
    dict(lon=np.arange(-180.0, 180.0, 30.0)),
    dict(lon=np.arange(330.0, -30.0, -30.0)),
])
def test_spellings_and_orders_give_the_same_field(tmp_path, spelling):
    path = tmp_path / "w.nc"
    _dataset(**spelling).to_netcdf(path, engine="netcdf4")
    grid = read_weather(path).grid(0)
    t0 = T0.astype("datetime64[s]").astype(np.int64)
    # points within one cell of the field's linear pieces: away from the seam at 180 deg
    # (where lon180 jumps) the field is linear in lon and lat, so the bilinear interpolation
    # is exact there; in time too; in log p it is not, so the test uses the levels themselves.
    lon = np.array([10.0, 95.0, -100.0, 200.0, 359.0 - 360.0])
    lat = np.array([-55.0, 0.0, 12.5, 44.0, 59.0])
    for hpa in (850.0, 500.0):
        for hours in (0.0, 2.5, 6.0):
            got = grid.interpolate("u", lon, lat, hpa * 100, t0 + hours * 3600)
            np.testing.assert_allclose(got, _reference(lon, lat, hpa, hours), rtol=1e-6)
            np.testing.assert_allclose(grid.interpolate("v", lon, lat, hpa * 100,
                                                        t0 + hours * 3600), -got / 2,
                                       rtol=1e-6)


def test_classic_netcdf_and_members(tmp_path):
    ds = _dataset()
    ds = xr.concat([ds, ds + 1.0], dim="member").assign_coords(member=[3, 7])
    for v in ("u", "v"):
        ds[v].attrs["units"] = "m s-1"
    path = tmp_path / "w.nc"
    ds.to_netcdf(path, engine="scipy")
    source = read_weather(path)
    assert source.members == (3, 7)
    a = source.grid(3).interpolate("u", 10.0, 20.0, 85000.0, source.grid(3).time[0])
    b = source.grid(7).interpolate("u", 10.0, 20.0, 85000.0, source.grid(3).time[0])
    assert b - a == pytest.approx(1.0, rel=1e-6)
    with pytest.raises(WeatherFileError, match=r"member 0 is not in the file \(it has "
                       r"members 3, 7\)"):
        source.grid(0)


def test_grib_and_its_netcdf_copy_agree(tmp_path):
    # The forecast sample's u and v written to NetCDF by xarray (latitudes reversed to south
    # first, longitudes -180..180): the same values everywhere.
    grib = read_weather(UV).grid(0)
    path = tmp_path / "uv.nc"
    reordered_netcdf(path)
    nc = read_weather(path).grid(0)
    rng = np.random.default_rng(5)
    n = 300
    lon, lat = rng.uniform(-180, 180, n), rng.uniform(-90, 90, n)
    p = np.exp(rng.uniform(np.log(50000.0), np.log(100000.0), n))
    t = rng.uniform(grib.time[0], grib.time[-1], n)
    for name in ("u", "v"):
        np.testing.assert_allclose(nc.interpolate(name, lon, lat, p, t),
                                   grib.interpolate(name, lon, lat, p, t), rtol=1e-12,
                                   atol=1e-12)


def test_temperature_only_file():
    source = read_weather(ERA5)
    assert source.names == {"z": "z", "t": "t"}
    grid = source.grid(0)
    c = grid.conditions(2.0, 48.0, 3000.0, grid.time[0])
    assert c.east is None and c.north is None and 220 < float(c.temperature) < 300


@pytest.mark.parametrize(("name", "units", "scale"), [
    ("z", "m2 s-2", 9.80665), ("z", "m**2 s**-2", 9.80665), ("gh", "gpm", 1.0),
    ("gh", "m", 1.0), ("gh", None, 1.0)])
def test_geopotential_height_is_read_as_metres_times_g0(tmp_path, name, units, scale):
    # the same heights, as geopotential (m^2/s^2) or as geopotential height (gpm, m, or no
    # units: metres), give the same geopotential: 1,500 and 5,500 gpm at 850 and 500 hPa
    ds = _dataset()
    heights = np.array([1500.0, 5500.0])[None, :, None, None] * np.ones(ds["u"].shape)
    ds[name] = (ds["u"].dims, heights * scale, {} if units is None else {"units": units})
    ds[name] = ds[name].astype("float64")
    path = tmp_path / f"{name}.nc"
    ds.to_netcdf(path, engine="netcdf4")
    source = read_weather(path)
    assert source.names["z"] == name
    z = source.grid(0).variables["z"].values
    # (time, level, lat, lon), levels increasing in pressure: 500 hPa, then 850 hPa
    np.testing.assert_allclose(z[:, 0], 5500.0 * 9.80665, rtol=1e-6)  # float32 in the file
    np.testing.assert_allclose(z[:, 1], 1500.0 * 9.80665, rtol=1e-6)
    # and 3,000 m lies between the two levels: inside the file
    grid = source.grid(0)
    p = float(grid.pressure_at(10.0, 10.0, 3000.0, grid.time[0]))
    assert 50000.0 < p < 85000.0


def _one_line(exc_info, path):
    text = str(exc_info.value)
    assert "\n" not in text
    assert text.startswith(f"weather: {path}: ")
    return text


def test_bad_files(tmp_path):
    fake = tmp_path / "fake.grib"
    fake.write_text("not a grib file\n")
    with pytest.raises(WeatherFileError) as e:
        read_weather(fake)
    assert "is not a GRIB file" in _one_line(e, fake)

    missing = tmp_path / "none.grib"
    with pytest.raises(WeatherFileError, match="not found"):
        read_weather(missing)

    with pytest.raises(WeatherFileError, match=r"is a folder|not a regular file"):
        read_weather(tmp_path)

    no_wind = tmp_path / "nowind.nc"
    ds = _dataset().rename({"u": "q", "v": "r"})
    ds.to_netcdf(no_wind, engine="netcdf4")
    with pytest.raises(WeatherFileError) as e:
        read_weather(no_wind)
    assert "has no wind (u and v" in _one_line(e, no_wind)

    no_units = tmp_path / "nounits.nc"
    _dataset(level_units=None).to_netcdf(no_units, engine="netcdf4")
    with pytest.raises(WeatherFileError) as e:
        read_weather(no_units)
    assert "level coordinate isobaricInhPa of u has no units" in _one_line(e, no_units)

    holes = tmp_path / "holes.nc"
    ds = _dataset()
    ds["u"][0, 0, 0, 0] = np.nan
    ds.to_netcdf(holes, engine="netcdf4")
    with pytest.raises(WeatherFileError) as e:
        read_weather(holes)
    assert "u has 1 values that are not finite" in _one_line(e, holes)

    knots_as_si = tmp_path / "big.nc"
    ds = _dataset()
    ds["u"] = ds["u"] * 1000
    ds["u"].attrs["units"] = "m s-1"
    ds.to_netcdf(knots_as_si, engine="netcdf4")
    with pytest.raises(WeatherFileError, match="outside the plausible"):
        read_weather(knots_as_si)

    damaged = tmp_path / "damaged.nc"
    damaged.write_bytes(b"CDF\x01" + b"\x00" * 3)
    with pytest.raises(WeatherFileError) as e:
        read_weather(damaged)
    _one_line(e, damaged)


def test_size_limit_checked_before_reading(tmp_path, monkeypatch):
    import docopt_cli.weather.read as read

    path = tmp_path / "w.nc"
    _dataset().to_netcdf(path, engine="netcdf4")
    # two variables of 2 x 2 x 5 x 12 float64 = 1,920 bytes together
    monkeypatch.setattr(read, "MAX_DATA_BYTES", 1000)
    with pytest.raises(WeatherFileError, match=r"declares 0 MB of data .*more than"):
        read_weather(path)
    monkeypatch.setattr(read, "MAX_DATA_BYTES", 10_000)
    read_weather(path)


def test_grib2_copy_reads_the_same(tmp_path):
    # The forecast sample re-encoded as GRIB 2 by ecCodes itself: the same grid and values.
    import eccodes

    out_path = tmp_path / "uv.grib2"
    with open(UV, "rb") as f, open(out_path, "wb") as out:
        while (h := eccodes.codes_grib_new_from_file(f)) is not None:
            eccodes.codes_set(h, "edition", 2)
            eccodes.codes_write(h, out)
            eccodes.codes_release(h)
    a, b = read_weather(UV).grid(0), read_weather(out_path).grid(0)
    for name in ("u", "v"):
        np.testing.assert_array_equal(a.variables[name].pressure, b.variables[name].pressure)
        np.testing.assert_allclose(a.variables[name].values, b.variables[name].values,
                                   rtol=0, atol=1e-6)
    np.testing.assert_array_equal(a.time, b.time)


def test_the_cache_keeps_a_file_read_until_it_is_cleared():
    from docopt_cli.weather.read import clear_weather_cache, read_weather

    first = read_weather(UV)
    assert read_weather(UV) is first
    clear_weather_cache()
    again = read_weather(UV)
    assert again is not first and again.members == first.members
