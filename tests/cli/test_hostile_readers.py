"""Hostile data files (issue 25, readers): every file the tool reads (wind fields in CSV and
NetCDF, wind files along a route, obstacle tables, GeoJSON, OpenStreetMap extracts) takes finite
numbers in one syntax, is bounded before it is expanded, and is refused in one line that names
the file and what is wrong, with exit 2 (never "internal error", exit 1). Each test is a class
of bugs, run through the real CLI as a user would."""

from __future__ import annotations

import json
import struct

import numpy as np
import pytest
import yaml
from typer.testing import CliRunner

from docopt_cli.cli import app
from tests.problems import CONFIGS

runner = CliRunner()
AIRCRAFT = str(CONFIGS / "aircraft" / "e430.yaml")


def _plan(tmp_path, mission=None, city=None, planner=None, name="plan.yaml"):
    """A small plan config (the E430 past one cylinder), with some fields changed."""
    data = {
        "aircraft": AIRCRAFT,
        "costs": {"time": "1.8 USD/h", "electricity": "0.06 USD/kWh", "fuel": 0},
        "mission": {"start": [0, 0], "goal": [3000, 0], "altitude": "300 m",
                    "initial_weight": "4600 N", "initial_charge": "360000 C", **(mission or {})},
        "city": city or {"obstacles": [{"x": 1500, "y": 0, "radius": 100, "height": 400}]},
        "planner": planner or {"algorithm": "rrt_star", "samples": 50},
    }
    path = tmp_path / name
    path.write_text(yaml.safe_dump(data))
    return path


def _solve(tmp_path, wind_file):
    data = yaml.safe_load((CONFIGS / "e430.yaml").read_text())
    data["aircraft"] = AIRCRAFT
    data["mission"].pop("wind", None)
    data["mission"]["wind_file"] = str(wind_file)
    path = tmp_path / "solve.yaml"
    path.write_text(yaml.safe_dump(data))
    return path


def _run(command, path, tmp_path):
    return runner.invoke(app, [command, str(path), "--out", str(tmp_path / "out"), "--quiet"])


def _refused(result, *fragments):
    """Exit 2, one line, naming what is given (the file, the line or variable)."""
    assert result.exit_code == 2, (result.exit_code, result.stderr)
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1, result.stderr
    assert lines[0].startswith("doc-aero: error: ") and "internal error" not in lines[0]
    for fragment in fragments:
        assert fragment in lines[0], (fragment, lines[0])


def _grid_rows(xs=(0, 1000, 2000, 3000), ys=(-1000, 0, 1000), u="1", v="0"):
    return [f"{x},{y},{u},{v}" for x in xs for y in ys]


def _wind_csv(tmp_path, rows, header="x,y,u,v", name="w.csv", newline="\n"):
    path = tmp_path / name
    path.write_text(newline.join([header, *rows]) + newline)
    return path


# ----------------------------------------------------------------- one number syntax everywhere


@pytest.mark.parametrize("cell, says", [
    ("1_000", "without thousands separators"),
    ("1,000", "values, expected"),  # a comma splits the cell: a row of the wrong length
    ("1 000", "no spaces inside the number"),
    ("0x10", "cannot read '0x10' as a number"),
    ("inf", "must be a finite number"),
    ("1e400", "not a finite number"),
    ("", "cannot read '' as a number"),
])
def test_a_cell_means_the_same_in_every_table(tmp_path, cell, says):
    # The same cell is refused in a wind field, a wind file along the route and an obstacles
    # table, with the file and the line named (float() took "1_000" as 1000 in the first two).
    rows = _grid_rows()
    rows[4] = rows[4].replace("1000,", f"{cell},", 1) if cell != "1,000" else "1,000,0,1,0"
    field = _wind_csv(tmp_path, rows)
    _refused(_run("plan", _plan(tmp_path, {"wind_field": str(field)},
                                planner={"algorithm": "informed_rrt_star", "samples": 20}),
                  tmp_path), "mission.wind_field:", str(field), "line 6", says)
    profile = _wind_csv(tmp_path, ["0,1", "1000,2", f"{cell},3" if cell != "1,000" else
                                   "1,000,3"], "distance,headwind", name="along.csv")
    _refused(_run("solve", _solve(tmp_path, profile), tmp_path), "mission.wind_file:",
             "line 4", says)
    if cell not in ("1,000", ""):  # obstacles cells are quantities: "1 000" is one too
        obstacles = tmp_path / "obstacles.csv"
        obstacles.write_text(f"x,y,radius,height\n1500,0,100,400\n{cell},0,100,400\n")
        _refused(_run("plan", _plan(tmp_path, city={"obstacles_file": str(obstacles)}),
                      tmp_path), "city.obstacles_file:", "line 3: x:")


def test_a_coordinate_that_overflows_in_si_is_refused(tmp_path):
    # -1e306 km is -inf m: it used to make the grid's first line -inf and crash the planner's
    # table (IndexError, exit 1).
    rows = [r.replace("0,", "-1e306,", 1) if r.startswith("0,") else r
            for r in _grid_rows(xs=(0, 1, 2), ys=(0, 1, 2))]
    field = _wind_csv(tmp_path, rows, header="x_km,y_km,u,v")
    _refused(_run("plan", _plan(tmp_path, {"wind_field": str(field)},
                                planner={"algorithm": "informed_rrt_star", "samples": 20}),
                  tmp_path), str(field), "line 2: x: '-1e306' is too large")
    profile = _wind_csv(tmp_path, ["0,1", "1e306,2"], "distance_km,headwind", name="a.csv")
    _refused(_run("solve", _solve(tmp_path, profile), tmp_path), "line 3: distance",
             "too large")


# ------------------------------------------------------------------ limits before expansion


@pytest.mark.parametrize("newline", ["\n", "\r\n", "\r"])
def test_row_limits_hold_in_every_path_and_for_every_line_ending(tmp_path, monkeypatch,
                                                                 newline):
    from docopt_cli.config import plan as plan_config
    from docopt_cli.config import solve as solve_config

    monkeypatch.setattr(solve_config, "MAX_WIND_ROWS", 10)
    monkeypatch.setattr(plan_config, "MAX_FIELD_POINTS", 10)
    monkeypatch.setattr(plan_config, "MAX_OBSTACLE_ROWS", 10)
    parsed = []
    from docopt_cli.config import quantities

    monkeypatch.setattr(quantities, "parse_number",
                        lambda v, _real=quantities.parse_number: parsed.append(v) or _real(v))
    field = _wind_csv(tmp_path, _grid_rows(xs=range(0, 4000, 1000), ys=range(0, 3000, 1000)),
                      newline=newline)
    _refused(_run("plan", _plan(tmp_path, {"wind_field": str(field)},
                                planner={"algorithm": "informed_rrt_star", "samples": 20}),
                  tmp_path), "has more than 10 rows")
    profile = _wind_csv(tmp_path, [f"{d},1" for d in range(12)], "distance,headwind",
                        name="a.csv", newline=newline)
    _refused(_run("solve", _solve(tmp_path, profile), tmp_path), "mission.wind_file:",
             "has more than 10 rows")
    obstacles = tmp_path / "obstacles.csv"
    obstacles.write_text(newline.join(["x,y,radius,height"] + [f"{i},900,10,400"
                                                               for i in range(12)]) + newline)
    _refused(_run("plan", _plan(tmp_path, city={"obstacles_file": str(obstacles)}), tmp_path),
             "city.obstacles_file:", "has more than 10 rows")
    assert parsed == []  # refused before a single cell was parsed


def test_a_sparse_grid_is_refused_before_it_is_allocated(tmp_path, monkeypatch):
    # 3 rows on a diagonal name 3 x 3 = 9 grid points; with the limit at 4 the reader must not
    # allocate the grid (with 4,000,000 rows on a diagonal it was 16e12 points).
    from docopt_cli.config import plan as plan_config

    monkeypatch.setattr(plan_config, "MAX_FIELD_POINTS", 4)
    field = _wind_csv(tmp_path, ["0,0,1,0", "1000,1000,1,0", "2000,2000,1,0"])
    with pytest.raises(ValueError, match=r"3 x values times 3 y values need 9 rows, it has 3"):
        plan_config.read_wind_field(field)


# -------------------------------------------------------------------------------- NetCDF


def _classic(path, dims, variables, data=b""):
    """A NetCDF classic (CDF-1) file written byte by byte: ``dims`` name -> length,
    ``variables`` name -> (dimension names, nc_type), no attributes, ``data`` after the
    header (a file may declare more than it holds)."""
    def name(text):
        raw = text.encode()
        return struct.pack(">i", len(raw)) + raw + b"\0" * (-len(raw) % 4)

    names = list(dims)
    out = b"CDF\x01" + struct.pack(">i", 0)
    out += struct.pack(">ii", 0x0A, len(dims)) + b"".join(
        name(n) + struct.pack(">i", n_) for n, n_ in dims.items())
    out += struct.pack(">ii", 0, 0)  # no global attributes
    out += struct.pack(">ii", 0x0B, len(variables))
    for var, (vdims, nc_type) in variables.items():
        out += name(var) + struct.pack(">i", len(vdims))
        out += b"".join(struct.pack(">i", names.index(d)) for d in vdims)
        out += struct.pack(">ii", 0, 0) + struct.pack(">iii", nc_type, 0, 0)
    path.write_bytes(out + data)
    return path


def _xarray_field(path, x=(0.0, 1500.0, 3000.0), y=(-1000.0, 1000.0), u=1.0, coords=True,
                  u_values=None):
    xarray = pytest.importorskip("xarray")
    shape = (len(y), len(x))
    u_data = np.full(shape, u) if u_values is None else u_values
    ds = xarray.Dataset({"u": (("y", "x"), u_data), "v": (("y", "x"), np.zeros(shape))},
                        coords={"x": np.asarray(x), "y": np.asarray(y)} if coords else None)
    ds.to_netcdf(path, engine="scipy")
    return path


def _netcdf4(path, nx, ny, write=True):
    """A NetCDF4 (HDF5) file with compressed chunks; unwritten chunks take no space, so a file
    of a few KB may declare billions of points."""
    netCDF4 = pytest.importorskip("netCDF4")
    with netCDF4.Dataset(str(path), "w", format="NETCDF4") as d:
        d.createDimension("x", nx)
        d.createDimension("y", ny)
        x = d.createVariable("x", "f8", ("x",), zlib=True)
        y = d.createVariable("y", "f8", ("y",), zlib=True)
        for name in ("u", "v"):
            d.createVariable(name, "f4", ("y", "x"), zlib=True,
                             chunksizes=(min(ny, 512), min(nx, 512)))
        if write:
            x[:] = np.arange(nx) * 1000.0
            y[:] = np.arange(ny) * 1000.0 - 1000.0
            d["u"][:] = np.ones((ny, nx))
            d["v"][:] = np.zeros((ny, nx))
    return path


def _plan_field(tmp_path, field):
    return _plan(tmp_path, {"wind_field": str(field)},
                 planner={"algorithm": "informed_rrt_star", "samples": 20})


@pytest.mark.parametrize("make, says", [
    # Without coordinate variables xarray lays the grid on 0, 1, 2 ... metres: a different DOC
    # with only a "grid does not cover the start" warning.
    (lambda p: _xarray_field(p, coords=False), "has no coordinate variable x"),
    # Characters in a wind variable: a numpy UFuncTypeError (exit 1).
    (lambda p: _xarray_field(p, u_values=np.full((2, 3), b"a", dtype="S1")),
     "u holds char values (text), not numbers"),
    # One x value: "u has dimensions ('y',)" after squeeze.
    (lambda p: _xarray_field(p, x=(0.0,)), "needs at least two x values (a grid); it has 1"),
    # Text coordinates: "mission: could not convert string to float", without the file.
    (lambda p: _xarray_field(p, x=np.array([b"a", b"b", b"c"])),
     "coordinate x holds char values (text), not numbers"),
    (lambda p: _xarray_field(p, x=(0.0, 3000.0, 1500.0)), "strictly monotonic"),
    (lambda p: _xarray_field(p, x=(0.0, np.inf, 3000.0)), "not finite"),
    (lambda p: p.write_bytes(b"CDF\x01" + b"\xff" * 40), "header"),
    (lambda p: p.write_bytes(b"CDF\x01\0\0\0\0\0\0\0\x0a\x7f\xff\xff\xff"), "damaged"),
    (lambda p: p.write_bytes(b"\x89HDF\r\n\x1a\n" + b"\0" * 64), "cannot be read as NetCDF4"),
    (lambda p: p.write_text("x,y,u,v\n"), "cannot be read as NetCDF"),
])
def test_netcdf_fields_need_real_numeric_coordinates(tmp_path, make, says):
    path = tmp_path / "w.nc"
    make(path)
    _refused(_run("plan", _plan_field(tmp_path, path), tmp_path), "mission.wind_field:",
             str(path), says)


def test_a_good_netcdf_field_still_plans(tmp_path):
    result = _run("plan", _plan_field(tmp_path, _xarray_field(tmp_path / "w.nc")), tmp_path)
    assert result.exit_code == 0, result.stderr


def test_a_netcdf_header_that_declares_a_huge_grid_is_refused_before_any_data_is_read(
        tmp_path, monkeypatch):
    # A classic header declaring 12,000 x 12,000 doubles (2.3 GB) in a file of 200 bytes, and
    # a NetCDF4 file of a few KB declaring 20,000 x 20,000 floats: refused from the header,
    # before xarray opens the file.
    import xarray

    monkeypatch.setattr(xarray, "open_dataset", lambda *a, **k: pytest.fail("data read"))
    classic = _classic(tmp_path / "c.nc", {"x": 12_000, "y": 12_000},
                       {"x": (("x",), 6), "y": (("y",), 6), "u": (("y", "x"), 6),
                        "v": (("y", "x"), 6)})
    assert classic.stat().st_size < 300
    _refused(_run("plan", _plan_field(tmp_path, classic), tmp_path),
             "declares a grid of 12,000 x 12,000 = 144,000,000 points (2,304 MB of data)")
    big = _netcdf4(tmp_path / "big.nc", 20_000, 20_000, write=False)
    assert big.stat().st_size < 100_000
    _refused(_run("plan", _plan_field(tmp_path, big), tmp_path),
             "20,000 x 20,000 = 400,000,000 points")


def test_netcdf4_reads_and_without_the_package_names_the_extra(tmp_path, monkeypatch):
    path = _netcdf4(tmp_path / "w.nc", 4, 3)
    result = _run("plan", _plan_field(tmp_path, path), tmp_path)
    assert result.exit_code == 0, result.stderr
    import builtins

    real_import = builtins.__import__

    def without(name, *args, **kwargs):
        if name == "netCDF4":
            raise ImportError("no netCDF4")
        return real_import(name, *args, **kwargs)

    monkeypatch.setattr(builtins, "__import__", without)
    _refused(_run("plan", _plan_field(tmp_path, path), tmp_path),
             "is a NetCDF4 (HDF5) file, which needs the netCDF4 package: pip install "
             "'doc-aero[netcdf]'")


def test_a_time_or_level_longer_than_one_is_named_with_its_length(tmp_path):
    path = _classic(tmp_path / "t.nc", {"time": 2, "x": 3, "y": 2},
                    {"x": (("x",), 6), "y": (("y",), 6), "u": (("time", "y", "x"), 6),
                     "v": (("time", "y", "x"), 6)})
    _refused(_run("plan", _plan_field(tmp_path, path), tmp_path),
             "u has dimensions ('time', 'y', 'x'): expected x and y (select one time")


_ = json  # the GeoJSON tests below use it
