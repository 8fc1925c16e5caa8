"""Property tests of the readers (issue 25): random bytes, and random mutations of a valid
file, given to each reader of data files. Whatever the bytes, a reader returns data that hold
its invariants (finite numbers; a grid that increases; cylinders of positive radius; polygons
with heights) or raises a ``ValueError`` (the CLI's exit 2) of one line that names the field
and the file. Any other exception (the CLI's "internal error", exit 1) fails the test.

CI runs a fixed seed (``derandomize``) and a few examples per reader
(``DOC_AERO_READER_EXAMPLES``, 25 by default); a longer run by hand:
``DOC_AERO_READER_EXAMPLES=500 python -m pytest tests/cli/test_reader_properties.py``.
"""

from __future__ import annotations

import json
import os
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

EXAMPLES = int(os.environ.get("DOC_AERO_READER_EXAMPLES", "25"))
SETTINGS = settings(max_examples=EXAMPLES, deadline=None, derandomize=True,
                    suppress_health_check=[HealthCheck.function_scoped_fixture,
                                           HealthCheck.too_slow])

#: Bytes a mutation may write: numbers in other syntaxes, non-finite values, line ends,
#: separators, quotes and brackets, and plain noise.
TOKENS = [b"1_000", b"1,5", b"1 000", b"nan", b"inf", b"-1e306", b"1e400", b"\r", b"\n",
          b"\r\n", b",", b";", b'"', b"[", b"]", b"{", b"}", b"\x00", b"\xff", b"-", b".",
          b"e", b"0", b"9" * 30, b"true", b"null", b"x_km", b"u_kn", b"\t", b" "]


@st.composite
def mutated(draw, valid: bytes):
    """``valid`` with a few random edits: a token or random bytes inserted, a range deleted
    or overwritten, a byte flipped."""
    data = bytearray(valid)
    for _ in range(draw(st.integers(1, 4))):
        at = draw(st.integers(0, len(data)))
        kind = draw(st.sampled_from(["insert", "delete", "overwrite", "flip"]))
        piece = draw(st.one_of(st.sampled_from(TOKENS), st.binary(min_size=1, max_size=6)))
        if kind == "insert":
            data[at:at] = piece
        elif kind == "delete":
            del data[at:at + draw(st.integers(1, 16))]
        elif kind == "overwrite":
            data[at:at + len(piece)] = piece
        elif data:
            k = min(at, len(data) - 1)
            data[k] ^= 1 << draw(st.integers(0, 7))
    return bytes(data)


def _contents(valid: bytes):
    return st.one_of(st.binary(max_size=300), mutated(valid))


def _refused_well(exc: BaseException, label: str, path: Path) -> None:
    assert isinstance(exc, ValueError), f"{type(exc).__name__}: {exc}"
    text = str(exc)
    assert "\n" not in text, text
    assert text.startswith(label), text
    assert str(path) in text, text


def _check(read, path: Path, data: bytes, label: str):
    path.write_bytes(data)
    try:
        return read(path)
    except Exception as exc:  # the property: only ValueError, well formed
        _refused_well(exc, label, path)
        return None


# ---------------------------------------------------------------------------- CSV tables

FIELD_CSV = "x_km,y,u_mps,v\n" + "".join(f"{x},{y},{x - 1.5},{0.5 * y / 1000}\n"
                                          for x in (0, 1.5, 3) for y in (-1000, 0, 2000))
WIND_FILE = "distance_km,headwind_kn,crosswind\n0,10,1\n100,12,-2\n250.5,0,0\n"
OBSTACLES = "x,y,radius,height\n1500,0,100,400\n2 km,300 m,50 m,200 ft\n-10,5,1,0\n"


@SETTINGS
@given(data=_contents(FIELD_CSV.encode()))
def test_the_wind_field_csv_reader(tmp_path, data):
    from docopt_cli.config.readers import read_wind_field

    field = _check(read_wind_field, tmp_path / "w.csv", data, "wind_field: ")
    if field is not None:
        for c in (field.x, field.y):
            assert len(c) >= 2 and np.all(np.diff(c) >= 1.0) and np.isfinite(c).all()
        assert np.isfinite(field.east).all() and np.isfinite(field.north).all()
        assert field.east.shape == field.north.shape == (len(field.y), len(field.x))


@SETTINGS
@given(data=_contents(WIND_FILE.encode()))
def test_the_wind_file_reader(tmp_path, data):
    from docopt_cli.config.readers import read_wind_file

    table = _check(read_wind_file, tmp_path / "w.csv", data, "wind_file: ")
    if table is not None:
        assert all(np.isfinite(v).all() for v in table.values())
        assert np.all(np.diff(table["distance"]) > 0)


@SETTINGS
@given(data=_contents(OBSTACLES.encode()))
def test_the_obstacles_reader(tmp_path, data):
    from docopt_cli.config.readers import read_obstacles_csv

    rows = _check(read_obstacles_csv, tmp_path / "o.csv", data, "obstacles_file: ")
    if rows is not None:
        assert rows.shape[1] == 4 and np.isfinite(rows).all()
        assert np.all(rows[:, 2] > 0) and np.all(rows[:, 3] >= 0)


# -------------------------------------------------------------------------------- NetCDF


def _classic_bytes() -> bytes:
    xarray = pytest.importorskip("xarray")
    x = np.array([0.0, 1.5, 3.0])
    y = np.array([2000.0, 0.0, -1000.0])
    ds = xarray.Dataset({"u": (("y", "x"), np.arange(9.0).reshape(3, 3), {"units": "knots"}),
                         "v": (("y", "x"), np.ones((3, 3)))},
                        coords={"x": ("x", x, {"units": "km"}), "y": y})
    return ds.to_netcdf(engine="scipy")


@SETTINGS
@given(data=st.data())
def test_the_netcdf_reader_on_classic_files(tmp_path, data):
    from docopt_cli.config.readers import read_wind_field_netcdf

    content = data.draw(_contents(bytes(_classic_bytes())))
    field = _check(read_wind_field_netcdf, tmp_path / "w.nc", content, "wind_field: ")
    if field is not None:
        for c in (field.x, field.y):
            assert len(c) >= 2 and np.all(np.diff(c) >= 1.0) and np.isfinite(c).all()
        assert np.isfinite(field.east).all() and np.isfinite(field.north).all()


@SETTINGS
@given(data=st.data())
def test_the_netcdf_reader_on_netcdf4_headers(tmp_path, data):
    # Mutations of a NetCDF4 (HDF5) file confined to its first bytes (the superblock and the
    # header), where the reader's checks run; random bytes after the HDF5 signature.
    netCDF4 = pytest.importorskip("netCDF4")
    from docopt_cli.config.readers import read_wind_field_netcdf

    valid = tmp_path / "valid.nc"
    if not valid.exists():
        with netCDF4.Dataset(str(valid), "w", format="NETCDF4") as d:
            d.createDimension("x", 3)
            d.createDimension("y", 2)
            d.createVariable("x", "f8", ("x",))[:] = [0.0, 1000.0, 2000.0]
            d.createVariable("y", "f8", ("y",))[:] = [0.0, 1000.0]
            for name in ("u", "v"):
                d.createVariable(name, "f4", ("y", "x"))[:] = np.ones((2, 3))
    raw = valid.read_bytes()
    content = data.draw(st.one_of(
        st.binary(max_size=200).map(lambda b: b"\x89HDF\r\n\x1a\n" + b),
        st.tuples(st.integers(8, 96), st.binary(min_size=1, max_size=4)).map(
            lambda t: raw[:t[0]] + t[1] + raw[t[0] + len(t[1]):])))
    _check(read_wind_field_netcdf, tmp_path / "w.nc", content, "wind_field: ")


# ------------------------------------------------------------------ GeoJSON and OSM


def _feature(fid, lon, lat, props):
    d = 0.0005
    ring = [[lon, lat], [lon + d, lat], [lon + d, lat + d], [lon, lat + d], [lon, lat]]
    return {"type": "Feature", "id": fid, "properties": props,
            "geometry": {"type": "Polygon", "coordinates": [ring]}}


GEOJSON = json.dumps({"type": "FeatureCollection", "features": [
    _feature("way/1", 24.94, 60.17, {"height": "30 m", "name": "A"}),
    _feature("way/2", 24.941, 60.17, {"building:levels": "5", "floor": 0,
                                      "ceiling": "120 m"}),
    _feature("way/3", 24.942, 60.17, {"height": 12.5})]}).encode()


@SETTINGS
@given(data=_contents(GEOJSON), default=st.sampled_from([None, 18.0]))
def test_the_geojson_readers(tmp_path, data, default):
    pytest.importorskip("shapely")
    pytest.importorskip("pyproj")
    from docopt_cli.geo.features import read_geojson
    from docopt_cli.geo.load import footprints, zones
    from docopt_cli.geo.projection import LocalFrame

    frame = LocalFrame(24.94, 60.17)

    def read(path):
        feats = read_geojson(path)
        polys, heights, *_ = footprints(feats, frame, what=f"city.buildings: {path}",
                                        default_height=default)
        assert len(polys) == len(heights) and np.isfinite(heights).all()
        assert np.all(heights >= 0)
        _zones, floor, ceiling, *_ = zones(feats, frame, what=f"city.no_fly_zones: {path}")
        assert np.all(floor <= ceiling) and np.isfinite(floor).all()
        return polys

    path = tmp_path / "b.geojson"
    path.write_bytes(data)
    try:
        read(path)
    except Exception as exc:
        assert isinstance(exc, ValueError), f"{type(exc).__name__}: {exc}"
        assert "\n" not in str(exc) and str(path) in str(exc), str(exc)


OSM = b"""<?xml version="1.0" encoding="UTF-8"?>
<osm version="0.6" generator="t">
  <node id="1" version="1" lat="60.1700" lon="24.9400"/>
  <node id="2" version="1" lat="60.1700" lon="24.9405"/>
  <node id="3" version="1" lat="60.1705" lon="24.9405"/>
  <node id="4" version="1" lat="60.1705" lon="24.9400"/>
  <way id="100" version="1"><nd ref="1"/><nd ref="2"/><nd ref="3"/><nd ref="4"/><nd ref="1"/>
    <tag k="building" v="yes"/><tag k="height" v="40 m"/></way>
</osm>
"""


@SETTINGS
@given(data=_contents(OSM), suffix=st.sampled_from([".osm", ".osm.pbf"]))
def test_the_osm_reader(tmp_path, data, suffix):
    pytest.importorskip("osmium")
    from docopt_cli.geo.osm import read_osm_buildings

    path = tmp_path / f"x{suffix}"
    path.write_bytes(data)
    try:
        feats = read_osm_buildings(path)
    except Exception as exc:
        _refused_well(exc, str(path), path)
        return
    assert feats.ids and all(np.isfinite(r).all() and len(r) >= 4 for r in feats.rings)


def test_the_valid_seeds_are_read(tmp_path):
    # The mutations start from valid files (else they would test one error path only).
    from docopt_cli.config.readers import (
        read_obstacles_csv,
        read_wind_field,
        read_wind_field_netcdf,
        read_wind_file,
    )

    for name, text, read in (("f.csv", FIELD_CSV, read_wind_field),
                             ("w.csv", WIND_FILE, read_wind_file),
                             ("o.csv", OBSTACLES, read_obstacles_csv)):
        (tmp_path / name).write_text(text)
        assert read(tmp_path / name) is not None
    field = read_wind_field(tmp_path / "f.csv")
    assert field.x.tolist() == [0.0, 1500.0, 3000.0]
    (tmp_path / "c.nc").write_bytes(bytes(_classic_bytes()))
    nc = read_wind_field_netcdf(tmp_path / "c.nc")
    np.testing.assert_array_equal(nc.x, field.x)
    assert nc.y.tolist() == [-1000.0, 0.0, 2000.0]
    from docopt_cli.geo.features import parse_feature_collection

    assert len(parse_feature_collection(json.loads(GEOJSON)).ids) == 3
    if pytest.importorskip("osmium"):
        from docopt_cli.geo.osm import read_osm_buildings

        (tmp_path / "x.osm").write_bytes(OSM)
        assert read_osm_buildings(tmp_path / "x.osm").ids == ["way/100"]
