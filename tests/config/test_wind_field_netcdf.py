"""Wind fields from NetCDF (through xarray): the same field as the CSV form, in either
dimension order, with units, decreasing coordinates and a time of length one; and one clear
line for what cannot be read."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import yaml

xarray = pytest.importorskip("xarray")

from docopt_cli.config import ConfigError, load_config  # noqa: E402
from docopt_cli.config.readers import read_wind_field, read_wind_field_netcdf  # noqa: E402

ROOT = Path(__file__).resolve().parents[2]
X = np.array([0.0, 500.0, 1500.0, 3000.0])
Y = np.array([-1000.0, 0.0, 2000.0])
U = np.arange(12.0).reshape(3, 4) - 5.0  # (y, x)
V = 0.5 * np.arange(12.0).reshape(3, 4)


def _write(path, u=U, v=V, x=X, y=Y, dims=("y", "x"), x_units=None, speed_units=None,
           names=("u", "v")):
    if dims == ("x", "y"):
        u, v = u.T, v.T
    coords = {"x": ("x", x, {"units": x_units} if x_units else {}),
              "y": ("y", y, {"units": x_units} if x_units else {})}
    attrs = {"units": speed_units} if speed_units else {}
    ds = xarray.Dataset({names[0]: (dims, u, attrs), names[1]: (dims, v, attrs)},
                        coords=coords)
    ds.to_netcdf(path, engine="scipy")
    return path


def _csv(path):
    rows = ["x,y,u,v"] + [f"{X[i]},{Y[j]},{U[j, i]},{V[j, i]}" for j in range(3)
                          for i in range(4)]
    path.write_text("\n".join(rows) + "\n")
    return path


def test_netcdf_field_equals_the_csv_field(tmp_path):
    csv = read_wind_field(_csv(tmp_path / "w.csv"))
    for kwargs in ({}, {"dims": ("x", "y")}, {"names": ("eastward_wind", "northward_wind")}):
        nc = read_wind_field_netcdf(_write(tmp_path / "w.nc", **kwargs))
        for a, b in ((nc.x, csv.x), (nc.y, csv.y), (nc.east, csv.east), (nc.north, csv.north)):
            np.testing.assert_array_equal(a, b)


def test_units_and_decreasing_coordinates(tmp_path):
    nc = read_wind_field_netcdf(_write(tmp_path / "w.nc", x=X / 1000.0, y=Y[::-1] / 1000.0,
                                       u=U[::-1] * 3.6, v=V[::-1] * 3.6, x_units="km",
                                       speed_units="km/h"))
    np.testing.assert_allclose(nc.x, X)
    np.testing.assert_allclose(nc.y, Y)
    np.testing.assert_allclose(nc.east, U)
    np.testing.assert_allclose(nc.north, V)


def test_a_time_of_length_one_is_dropped_and_a_longer_one_refused(tmp_path):
    ds = xarray.Dataset({"u": (("time", "y", "x"), U[None]), "v": (("time", "y", "x"), V[None])},
                        coords={"x": X, "y": Y, "time": [0.0]})
    ds.to_netcdf(tmp_path / "t1.nc", engine="scipy")
    np.testing.assert_array_equal(read_wind_field_netcdf(tmp_path / "t1.nc").east, U)
    ds2 = xarray.Dataset({"u": (("time", "y", "x"), np.stack([U, U])),
                          "v": (("time", "y", "x"), np.stack([V, V]))},
                         coords={"x": X, "y": Y, "time": [0.0, 1.0]})
    ds2.to_netcdf(tmp_path / "t2.nc", engine="scipy")
    with pytest.raises(ValueError, match=r"u has dimensions \('time', 'y', 'x'\)"):
        read_wind_field_netcdf(tmp_path / "t2.nc")


@pytest.mark.parametrize("make, message", [
    (lambda p: p.write_bytes(b"not netcdf at all"), "cannot be read as NetCDF"),
    (lambda p: _write(p, names=("wind_u", "wind_v")), "needs the variables u and v"),
    (lambda p: _write(p, speed_units="furlongs per fortnight"), "unknown speed unit"),
    (lambda p: _write(p, x=X / 1e4), "grid lines must be at least 1 m apart"),
    (lambda p: _write(p, u=np.where(U > 5, np.nan, U)), "not finite"),
])
def test_bad_netcdf_fields_are_one_line(tmp_path, make, message):
    path = tmp_path / "bad.nc"
    make(path)
    with pytest.raises(ValueError, match=message) as err:
        read_wind_field_netcdf(path)
    assert str(err.value).startswith("wind_field: ") and "\n" not in str(err.value)


def test_a_plan_config_takes_a_netcdf_field_and_without_xarray_says_what_to_install(
        tmp_path, monkeypatch):
    _write(tmp_path / "w.nc")
    data = yaml.safe_load((ROOT / "configs/city.yaml").read_text())
    data["aircraft"] = str(ROOT / "configs/aircraft/e430.yaml")
    data["mission"]["wind_field"] = "w.nc"
    data["planner"] = {"algorithm": "informed_rrt_star", "samples": 50}
    cfg_path = tmp_path / "plan.yaml"
    cfg_path.write_text(yaml.safe_dump(data))
    cfg = load_config(cfg_path)
    np.testing.assert_array_equal(cfg.mission.core_wind().east, U)
    import builtins

    real_import = builtins.__import__

    def no_xarray(name, *args, **kwargs):
        if name == "xarray":
            raise ImportError("no xarray")
        return real_import(name, *args, **kwargs)

    monkeypatch.setattr(builtins, "__import__", no_xarray)
    with pytest.raises(ConfigError, match=r"needs xarray: pip install 'doc-aero\[netcdf\]'"):
        load_config(cfg_path)


def test_coordinates_that_are_not_monotonic_a_folder_and_a_huge_file(tmp_path, monkeypatch):
    from docopt_cli.config import readers

    with pytest.raises(ValueError, match="finite and strictly monotonic"):
        read_wind_field_netcdf(_write(tmp_path / "z.nc", x=X[[0, 2, 1, 3]]))
    (tmp_path / "dir.nc").mkdir()
    with pytest.raises(ValueError, match="is not a regular file"):
        read_wind_field_netcdf(tmp_path / "dir.nc")
    with pytest.raises(ValueError, match="not found"):
        read_wind_field_netcdf(tmp_path / "missing.nc")
    monkeypatch.setattr(readers, "MAX_NETCDF_BYTES", 100)
    with pytest.raises(ValueError, match="MB, more than"):
        read_wind_field_netcdf(_write(tmp_path / "w.nc"))
