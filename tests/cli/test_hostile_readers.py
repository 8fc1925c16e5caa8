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
    from docopt_cli.config import readers

    monkeypatch.setattr(readers, "MAX_WIND_ROWS", 10)
    monkeypatch.setattr(readers, "MAX_FIELD_POINTS", 10)
    monkeypatch.setattr(readers, "MAX_OBSTACLE_ROWS", 10)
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
    from docopt_cli.config import readers

    monkeypatch.setattr(readers, "MAX_FIELD_POINTS", 4)
    field = _wind_csv(tmp_path, ["0,0,1,0", "1000,1000,1,0", "2000,2000,1,0"])
    with pytest.raises(ValueError, match=r"3 x values times 3 y values need 9 rows, it has 3"):
        readers.read_wind_field(field)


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


# ------------------------------------------------------------------- geographic input

D = 0.0005  # degrees: a square about 55 m north-south, 28 m east-west at 60 N


def _square(lon, lat, d=D):
    return [[lon, lat], [lon + d, lat], [lon + d, lat + d], [lon, lat + d], [lon, lat]]


def _buildings(tmp_path, features, name="b.geojson", **extra):
    doc = {"type": "FeatureCollection", **extra, "features": [
        {"type": "Feature", "id": fid, "properties": props,
         "geometry": {"type": "Polygon", "coordinates": [ring]}}
        for fid, ring, props in features]}
    path = tmp_path / name
    path.write_text(json.dumps(doc))
    return path


def _geo_plan(tmp_path, city, planner=None):
    data = {
        "aircraft": str(CONFIGS / "aircraft" / "drone.yaml"),
        "costs": {"time": "5 USD/h", "electricity": "0.2 USD/kWh", "fuel": 0},
        "mission": {"start": {"lon": 24.9380, "lat": 60.1700},
                    "goal": {"lon": 24.9460, "lat": 60.1703}, "altitude": "25 m",
                    "initial_mass": "25 kg", "initial_soc": 1.0},
        "city": city,
        "planner": planner or {"algorithm": "visibility"},
    }
    path = tmp_path / "geo.yaml"
    path.write_text(yaml.safe_dump(data))
    return path


# A tower of 70 m across the straight line, at 25 m flight altitude.
TOWER = ("way/1", _square(24.9415, 60.1698), {"height": "70 m", "name": "Tower"})


@pytest.mark.parametrize("crs, where, says", [
    # Another celestial body: PROJ's ProjError (exit 1).
    ("IAU_2015:30100", "input_crs", "cannot be transformed to longitude/latitude on the Earth"),
    # An engineering CRS in the GeoJSON's crs member: ProjError (exit 1).
    ('ENGCRS["site",EDATUM["P1"],CS[Cartesian,2],AXIS["x",east,ORDER[1],LENGTHUNIT["metre",1]],'
     'AXIS["y",north,ORDER[2],LENGTHUNIT["metre",1]]]', "member", "is an engineering CRS"),
    ("EPSG:5703", "input_crs", "is a vertical CRS"),
])
def test_a_crs_pyproj_cannot_transform_is_refused(tmp_path, crs, where, says):
    pytest.importorskip("pyproj")
    pytest.importorskip("shapely")
    if where == "member":
        path = _buildings(tmp_path, [TOWER], crs={"type": "name", "properties": {"name": crs}})
        city = {"buildings": str(path)}
        field = "city.buildings:"
    else:
        city = {"buildings": str(_buildings(tmp_path, [TOWER])), "input_crs": crs}
        field = "city.input_crs:"
    _refused(_run("plan", _geo_plan(tmp_path, city), tmp_path), field, says)


@pytest.mark.parametrize("position, says", [
    (["24.94", 60.17], "'24.94' is a string; coordinates must be JSON numbers"),
    ([True, 60.17], "expected a number, not a boolean"),
    ([int("1" + "0" * 400), 60.17], "is too large"),  # OverflowError (exit 1)
    ([24.94], "must be [x, y]"),
    ([24.94, 60.17, 0, 0], "must be [x, y]"),
])
def test_geojson_coordinates_are_numbers(tmp_path, position, says):
    pytest.importorskip("shapely")
    ring = _square(24.9415, 60.1698)
    ring[1] = position
    path = _buildings(tmp_path, [("way/1", ring, {"height": 70})])
    _refused(_run("plan", _geo_plan(tmp_path, {"buildings": str(path)}), tmp_path),
             "city.buildings:", str(path), "way/1: position 1")


def test_geojson_positions_are_counted_before_parsing(tmp_path, monkeypatch):
    from docopt_cli.geo import features

    monkeypatch.setattr(features, "MAX_GEOJSON_POSITIONS", 10)
    monkeypatch.setattr(json, "loads", lambda *a, **k: pytest.fail("parsed"))
    path = _buildings(tmp_path, [TOWER, ("way/2", _square(24.95, 60.17), {"height": 9})])
    _refused(_run("plan", _geo_plan(tmp_path, {"buildings": str(path)}), tmp_path),
             "city.buildings:", "holds more than 10 positions")


@pytest.mark.parametrize("height", ["70,5 m", "70 5", "1_000", "seventy", "-70", "inf", "70 kg"])
def test_an_unreadable_height_is_named_never_silently_defaulted(tmp_path, height):
    # "30,5 m" fell back to the default height (18 m) and the route flew through the tower.
    pytest.importorskip("shapely")
    tower = (TOWER[0], TOWER[1], {"height": height, "name": "Tower"})
    path = _buildings(tmp_path, [tower, ("way/2", _square(24.95, 60.175), {"height": 9})])
    _refused(_run("plan", _geo_plan(tmp_path, {"buildings": str(path)}), tmp_path),
             "city.buildings:", "1 of 2 footprints have a height that cannot be read",
             "way/1: height", "set default_height")
    # With a default (documented) it is used, and a warning names how many and which.
    cfg = _geo_plan(tmp_path, {"buildings": {"file": str(path), "default_height": "18 m"}})
    result = runner.invoke(app, ["plan", str(cfg), "--out", str(tmp_path / "o"), "--json"])
    assert result.exit_code == 0, result.stderr
    warnings = json.loads(result.stdout)["warnings"]
    said = [w for w in warnings if "cannot be read" in w]
    assert len(said) == 1 and "1 of 2 buildings" in said[0] and "way/1" in said[0], warnings


@pytest.mark.parametrize("key, value", [("floor", "10,5 m"), ("ceiling", "1_000 ft"),
                                        ("ceiling", True), ("floor", "nan")])
def test_an_unreadable_floor_or_ceiling_names_the_zone(tmp_path, key, value):
    pytest.importorskip("shapely")
    path = _buildings(tmp_path, [("zone-7", _square(24.9415, 60.1698), {key: value})],
                      name="z.geojson")
    _refused(_run("plan", _geo_plan(tmp_path, {"no_fly_zones": str(path)}), tmp_path),
             "city.no_fly_zones:", f"zone-7: {key}", "is not a height")


def _osm_file(tmp_path):
    """Way 100 a whole building; way 101 misses node 14 (an extract cut at its edge); way 102
    does not close; relation 300 misses its outer way."""
    nodes = {1: (24.9415, 60.1698), 2: (24.9420, 60.1698), 3: (24.9420, 60.1703),
             4: (24.9415, 60.1703), 11: (24.9500, 60.1750), 12: (24.9505, 60.1750),
             13: (24.9505, 60.1755)}
    text = ['<?xml version="1.0" encoding="UTF-8"?>', '<osm version="0.6" generator="t">']
    text += [f'  <node id="{i}" version="1" lat="{lat}" lon="{lon}"/>'
             for i, (lon, lat) in nodes.items()]

    def way(wid, refs):
        nd = "".join(f'<nd ref="{r}"/>' for r in refs)
        return f'  <way id="{wid}" version="1">{nd}<tag k="building" v="yes"/>' \
               '<tag k="height" v="70"/></way>'

    text += [way(100, [1, 2, 3, 4, 1]), way(101, [11, 12, 13, 14, 11]), way(102, [11, 12, 13])]
    text += ['  <relation id="300" version="1"><member type="way" ref="999" role="outer"/>'
             '<tag k="type" v="multipolygon"/><tag k="building" v="yes"/></relation>', "</osm>"]
    path = tmp_path / "cut.osm"
    path.write_text("\n".join(text) + "\n")
    return path


def test_osm_buildings_that_cannot_be_assembled_are_counted_and_named(tmp_path):
    pytest.importorskip("osmium")
    pytest.importorskip("shapely")
    cfg = _geo_plan(tmp_path, {"osm": str(_osm_file(tmp_path))})
    result = runner.invoke(app, ["plan", str(cfg), "--out", str(tmp_path / "o"), "--json"])
    assert result.exit_code == 0, result.stderr
    summary = json.loads(result.stdout)
    said = [w for w in summary["warnings"] if "could not be assembled" in w]
    assert len(said) == 1, summary["warnings"]
    assert said[0].startswith("city.osm: 3 building(s)")
    for fid in ("way/101", "way/102", "relation/300"):
        assert fid in said[0]
    assert "way/100" not in said[0]
    assert summary["blocking_obstacles"] == 1  # the whole building is still planned round


@pytest.mark.parametrize("content", [b"\x00" * 100, b"<osm><node id='x'/></osm>",
                                     b"\xff\xfe garbage"])
def test_an_unreadable_osm_file_is_translated(tmp_path, content):
    pytest.importorskip("osmium")
    pytest.importorskip("shapely")
    path = tmp_path / ("x.osm.pbf" if content[:1] == b"\x00" else "x.osm")
    path.write_bytes(content)
    _refused(_run("plan", _geo_plan(tmp_path, {"osm": str(path)}), tmp_path), "city.osm:",
             str(path))


# ------------------------------------------------------------------ the planner's memory


def test_memory_limit_bounds_the_navigation_mesh_before_it_is_built(tmp_path, monkeypatch):
    # planner.memory_limit: 1 GB let the polygon planner's mesh take 3.5 GB: the mesh is now
    # estimated (from the polygon vertices in its box) and not started when it would not fit.
    pytest.importorskip("shapely")
    from docopt_cli.planning.exact import polyanya

    built = []
    real = polyanya.NavMesh
    monkeypatch.setattr(polyanya, "NavMesh", lambda *a, **k: built.append(1) or real(*a, **k))
    path = _buildings(tmp_path, [TOWER], name="limited.geojson")
    result = _run("plan", _geo_plan(tmp_path, {"buildings": str(path)},
                                    {"algorithm": "visibility", "memory_limit": "15 MB"}),
                  tmp_path)
    assert result.exit_code == 3, result.stderr
    assert "the exact planner would need about" in result.stderr
    assert "for its navigation mesh" in result.stderr
    assert "more than planner.memory_limit (15 MB)" in result.stderr
    assert not built
    # The same city with room for the mesh (a city read anew: meshes are kept with a city).
    path = _buildings(tmp_path, [TOWER], name="roomy.geojson")
    ok = _run("plan", _geo_plan(tmp_path, {"buildings": str(path)},
                                {"algorithm": "visibility", "memory_limit": "100 MB"}), tmp_path)
    assert ok.exit_code == 0 and built, ok.stderr


def test_the_mesh_estimate_grows_with_the_vertices_in_its_box():
    from docopt_cli.planning.exact.polyanya import MESH_BYTES_PER_VERTEX, mesh_bytes
    from docopt_cli.planning.obstacles.polygons import Polygons

    rings = [np.array([[x, 0.0], [x + 10, 0.0], [x + 10, 10.0], [x, 10.0]])
             for x in range(0, 1000, 20)]
    polygons = Polygons.from_rings(rings)
    whole, n = mesh_bytes(polygons, [-10, -10, 1010, 20])
    half, m = mesh_bytes(polygons, [-10, -10, 495, 20])
    assert n == 4 * 50 + 4 and m == 4 * 25 + 4  # the box's corners and each square's
    assert whole - half == MESH_BYTES_PER_VERTEX * 100
