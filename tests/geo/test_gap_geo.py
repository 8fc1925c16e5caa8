"""Gaps of the geographic input found by a mutation audit: cities at longitudes beyond 90
degrees east and west (Tokyo, San Francisco), heights written in feet, and the city cache
returning stale data after its files change.

References: pyproj's ``Geod`` (geodesics on the WGS 84 ellipsoid, an algorithm independent of
the transverse Mercator frame) and a haversine written out here (a sphere of the mean radius,
good to about 0.5 %, which catches a swapped or mis-signed coordinate); 1 ft = 0.3048 m
exactly (the international foot).
"""

from __future__ import annotations

import json
import math
import os
from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("shapely")
pytest.importorskip("pyproj")

from pyproj import Geod

from docopt_cli.config import load_config
from docopt_cli.geo import build
from docopt_cli.geo.heights import Unreadable, parse_height
from docopt_cli.geo.projection import LocalFrame

CONFIGS = Path(__file__).resolve().parents[2] / "configs"
GEOD = Geod(ellps="WGS84")
CITIES = {"tokyo": (139.7671, 35.6812), "san_francisco": (-122.4194, 37.7749),
          "auckland": (174.7633, -36.8485), "honolulu": (-157.8583, 21.3069)}


def haversine(lon1, lat1, lon2, lat2, radius=6_371_008.8):
    p1, p2 = np.radians(lat1), np.radians(lat2)
    dp, dl = p2 - p1, np.radians(np.asarray(lon2) - np.asarray(lon1))
    a = np.sin(dp / 2) ** 2 + np.cos(p1) * np.cos(p2) * np.sin(dl / 2) ** 2
    return 2 * radius * np.arcsin(np.sqrt(a))


@pytest.mark.parametrize("name", sorted(CITIES))
def test_frames_beyond_90_degrees_match_the_geodesic(name):
    lon0, lat0 = CITIES[name]
    frame = LocalFrame(lon0, lat0)
    rng = np.random.default_rng(0)
    lon = lon0 + rng.uniform(-0.05, 0.05, 300)
    lat = lat0 + rng.uniform(-0.04, 0.04, 300)
    x, y = frame.to_local(lon, lat)
    azimuth, _, dist = GEOD.inv(np.full(300, lon0), np.full(300, lat0), lon, lat)
    assert np.allclose(np.hypot(x, y), dist, rtol=1e-6, atol=1e-3)
    assert np.allclose(np.hypot(x, y), haversine(lon0, lat0, lon, lat), rtol=5e-3)
    # x east, y north: east of the origin is x > 0 whatever the longitude's sign.
    assert np.all(np.sign(x[np.abs(lon - lon0) > 1e-3]) ==
                  np.sign(lon - lon0)[np.abs(lon - lon0) > 1e-3])
    bearing = np.degrees(np.arctan2(x, y))
    assert np.allclose(np.mod(bearing - azimuth + 180, 360) - 180, 0, atol=0.01)
    # Round trip, and a point 1 km east and 2 km north of the origin by the geodesic.
    lon2, lat2 = frame.to_lonlat(x, y)
    assert np.max(np.abs(lon2 - lon)) < 1e-9 and np.max(np.abs(lat2 - lat)) < 1e-9
    lon_e, lat_e, _ = GEOD.fwd(lon0, lat0, 90.0, 1000.0)
    xe, ye = frame.to_local(lon_e, lat_e)
    assert float(xe) == pytest.approx(1000.0, abs=0.05) and abs(float(ye)) < 0.1
    lon_n, lat_n, _ = GEOD.fwd(lon0, lat0, 0.0, 2000.0)
    xn, yn = frame.to_local(lon_n, lat_n)
    assert abs(float(xn)) < 1e-6 and float(yn) == pytest.approx(2000.0, abs=1e-3)


@pytest.mark.parametrize("text, metres", [
    ("60 ft", 60 * 0.3048), ("60 feet", 60 * 0.3048), ("60ft", 60 * 0.3048),
    ("60'", 60 * 0.3048), ("12.5 feet", 12.5 * 0.3048), ("60 yards", 60 * 0.9144),
    ("18 metres", 18.0), ("18 meter", 18.0), ("18 m", 18.0), ("18", 18.0), (18, 18.0),
    ("0 ft", 0.0), ("60 FT", None), ("-3 ft", None), ("six ft", None), ("60 ft 3", None),
])
def test_heights_in_feet_spelt_out(text, metres):
    """Lengths in any unit of length (the config's parser); a value that is given but not a
    length >= 0 is Unreadable (named by the reader in an error or a warning, never silently
    replaced by the default height)."""
    if metres is None:
        with pytest.raises(Unreadable):
            parse_height(text)
    else:
        assert parse_height(text) == pytest.approx(metres, rel=1e-15, abs=0)


def _square(lon, lat, half=0.0004):
    ring = [[lon - half, lat - half], [lon + half, lat - half], [lon + half, lat + half],
            [lon - half, lat + half], [lon - half, lat - half]]
    return ring


def _tokyo(folder: Path, heights=("60 ft", "30 m", "100 feet")):
    """A plan config across central Tokyo (its origin the start) with three square buildings
    north-east of the start, their heights as given."""
    lon0, lat0 = CITIES["tokyo"]
    centres = [(lon0 + 0.004, lat0 + 0.003), (lon0 + 0.008, lat0 + 0.0065),
               (lon0 + 0.002, lat0 + 0.007)]
    doc = {"type": "FeatureCollection", "features": [
        {"type": "Feature", "id": f"b{k}", "properties": {"height": h},
         "geometry": {"type": "Polygon", "coordinates": [_square(*c)]}}
        for k, (c, h) in enumerate(zip(centres, heights))]}
    (folder / "tokyo.geojson").write_text(json.dumps(doc))
    cfg = f"""aircraft: {CONFIGS / 'aircraft' / 'drone.yaml'}
costs:
  time: 5 USD/h
  electricity: 0.20 USD/kWh
  fuel: 0 USD/kWh
mission:
  start: {{lon: {lon0}, lat: {lat0}}}
  goal: {{lon: {lon0 + 0.012}, lat: {lat0 + 0.009}}}
  altitude: 25 m
  initial_mass: 25 kg
  initial_soc: 1.0
  reserve_soc: 0.2
city:
  buildings: {{file: tokyo.geojson, default_height: 18 m}}
  clearance: 0 m
planner:
  algorithm: visibility
"""
    (folder / "tokyo.yaml").write_text(cfg)
    return folder / "tokyo.yaml", centres


def test_a_city_in_tokyo_is_projected_as_the_geodesic_says(tmp_path):
    build._CITIES.clear()
    path, centres = _tokyo(tmp_path)
    cfg = load_config(path)
    lon0, lat0 = CITIES["tokyo"]
    start, goal = cfg.endpoints()
    assert np.allclose(start, 0.0, atol=1e-9)
    az, _, dist = GEOD.inv(lon0, lat0, lon0 + 0.012, lat0 + 0.009)
    assert float(np.hypot(*goal)) == pytest.approx(dist, rel=1e-6)
    assert math.degrees(math.atan2(goal[0], goal[1])) == pytest.approx(az, abs=0.01)
    city = cfg.core_city()
    # Heights: 60 ft = 18.288 m, 30 m, 100 ft = 30.48 m.
    assert city.ceiling.tolist() == pytest.approx([18.288, 30.0, 30.48], rel=1e-12)
    for shape, (clon, clat) in zip(city.shapes, centres):
        xy = np.asarray(shape.exterior.coords)[:-1]
        ring = np.array(_square(clon, clat))[:-1]
        # Every projected corner is where the geodesic from the origin puts it.
        az, _, dist = GEOD.inv(np.full(len(ring), lon0), np.full(len(ring), lat0),
                               ring[:, 0], ring[:, 1])
        expect = np.column_stack([dist * np.sin(np.radians(az)), dist * np.cos(np.radians(az))])
        for p in expect:
            assert np.min(np.hypot(*(xy - p).T)) < 0.05


def _heights(cfg):
    return sorted(float(h) for h in cfg.core_city().ceiling)


def test_an_edited_file_of_the_same_size_is_read_again(tmp_path):
    build._CITIES.clear()
    path, _ = _tokyo(tmp_path)
    first = load_config(path)
    assert _heights(first) == pytest.approx([18.288, 30.0, 30.48])
    geo = tmp_path / "tokyo.geojson"
    before = geo.stat()
    text = geo.read_text()
    edited = text.replace('"30 m"', '"45 m"')
    assert len(edited) == len(text) and edited != text
    geo.write_text(edited)
    # An ordinary write: the size is the same, the modification time moves on.
    os.utime(geo, ns=(before.st_atime_ns, before.st_mtime_ns + 1_000_000))
    second = load_config(path)
    assert _heights(second) == pytest.approx([18.288, 30.48, 45.0])  # not the stale 30 m
    # And the same config again, unchanged since: the cached city, with the new heights.
    third = load_config(path)
    assert third.core_city() is second.core_city()


def test_the_cache_keys_on_every_file_it_reads(tmp_path):
    # Each file's stat is part of the key: touching one file only (the zones) invalidates.
    build._CITIES.clear()
    path, _ = _tokyo(tmp_path)
    lon0, lat0 = CITIES["tokyo"]
    zone = {"type": "FeatureCollection", "features": [
        {"type": "Feature", "id": "z", "properties": {},
         "geometry": {"type": "Polygon", "coordinates": [_square(lon0 + 0.006, lat0 + 0.001)]}}]}
    zones = tmp_path / "zones.geojson"
    zones.write_text(json.dumps(zone))
    path.write_text(path.read_text().replace("  clearance: 0 m\n",
                                             "  no_fly_zones: zones.geojson\n  clearance: 0 m\n"))
    a = load_config(path)
    n_a = len(a.core_city().shapes)
    zone["features"].append({"type": "Feature", "id": "y", "properties": {}, "geometry": {
        "type": "Polygon", "coordinates": [_square(lon0 + 0.01, lat0 + 0.002)]}})
    st = zones.stat()
    zones.write_text(json.dumps(zone))
    os.utime(zones, ns=(st.st_atime_ns, st.st_mtime_ns + 1_000_000))
    b = load_config(path)
    assert len(b.core_city().shapes) == n_a + 1


def _edit_keeping_size_and_times(path: Path, old: str, new: str):
    """Rewrite ``path`` in place (the same inode) with ``old`` replaced by ``new`` (of the same
    length), then put its access and modification times back, as ``cp -p`` or ``touch -r``
    would. The edit lands at least 50 ms after the file's last status change, so that a
    filesystem's coarse clock (a few ms) gives it another ctime."""
    import time

    before = path.stat()
    text = path.read_text()
    assert len(old) == len(new) and text.count(old) == 1
    while time.time_ns() < before.st_ctime_ns + 50_000_000:
        time.sleep(0.01)
    with open(path, "r+") as f:  # in place: the inode stays
        f.write(text.replace(old, new))
    os.utime(path, ns=(before.st_atime_ns, before.st_mtime_ns))
    after = path.stat()
    assert (after.st_size, after.st_mtime_ns, after.st_ino) == \
        (before.st_size, before.st_mtime_ns, before.st_ino)


def test_an_edit_with_size_and_mtime_restored_is_read_again(tmp_path):
    # Once a known limit (a strict xfail): the cache keyed on path, size and mtime only.
    build._CITIES.clear()
    path, _ = _tokyo(tmp_path)
    first = load_config(path)
    assert load_config(path).core_city() is first.core_city()  # unchanged: a hit
    _edit_keeping_size_and_times(tmp_path / "tokyo.geojson", '"30 m"', '"45 m"')
    assert _heights(load_config(path)) == pytest.approx([18.288, 30.48, 45.0])


def test_an_edit_in_the_middle_of_a_large_file_is_read_again(tmp_path):
    # A file larger than the fingerprint's two ends, edited between them with its size and
    # times kept: only the status-change time (or the inode) tells.
    build._CITIES.clear()
    path, _ = _tokyo(tmp_path)
    geo = tmp_path / "tokyo.geojson"
    doc = json.loads(geo.read_text())
    pad = "x" * (2 * build.FINGERPRINT_BYTES)
    geo.write_text(json.dumps({"type": doc["type"], "description": pad,
                               "features": doc["features"], "source": pad}))
    assert geo.stat().st_size > 4 * build.FINGERPRINT_BYTES
    first = load_config(path)
    assert load_config(path).core_city() is first.core_city()
    _edit_keeping_size_and_times(geo, '"30 m"', '"45 m"')
    assert _heights(load_config(path)) == pytest.approx([18.288, 30.48, 45.0])


def test_the_fingerprint_sees_both_ends_of_a_large_file(tmp_path):
    # Where times cannot be trusted (Windows' st_ctime is the creation time): the same stat,
    # an edit near either end changes the key; one in the middle is the case left to ctime.
    path = tmp_path / "big.bin"
    size = 5 * build.FINGERPRINT_BYTES
    path.write_bytes(b"a" * size)
    st = path.stat()
    key = build._file_key(path, st)
    for where in (0, build.FINGERPRINT_BYTES - 1, size - build.FINGERPRINT_BYTES, size - 1):
        data = bytearray(b"a" * size)
        data[where] = ord("b")
        path.write_bytes(bytes(data))
        assert build._file_key(path, st) != key, where
    data = bytearray(b"a" * size)
    data[size // 2] = ord("b")
    path.write_bytes(bytes(data))
    assert build._file_key(path, st) == key
