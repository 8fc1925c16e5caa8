"""Gaps in the geographic readers' tests found before the fifth audit: each behaviour checked
against a reference of its own (RFC 7946, docs/real-cities.md and docs/configs.md, docs/errors.md's
example message, the WGS 84 geodesic), not against the code's own numbers."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from pyproj import Geod

from docopt_cli.geo import memory
from docopt_cli.geo.features import read_geojson
from docopt_cli.geo.heights import MAX_LEVELS, Unreadable, parse_height, parse_levels
from docopt_cli.geo.load import footprints, zones
from docopt_cli.geo.projection import (
    GeoError,
    LocalFrame,
    check_lonlat,
    metres_per_degree,
    parse_crs,
)

LON, LAT = 24.94, 60.17  # Helsinki
WGS84 = Geod(ellps="WGS84")


def _write(tmp_path, features, name="f.geojson", **members):
    doc = {"type": "FeatureCollection", **members, "features": features}
    path = tmp_path / name
    path.write_text(json.dumps(doc))
    return path


def _feature(ring, fid="f0", properties=None, with_id=True):
    f = {"type": "Feature", "properties": properties or {},
         "geometry": {"type": "Polygon", "coordinates": [ring]}}
    if with_id:
        f["id"] = fid
    return f


def _square(x0, y0, d=0.0004):
    return [[x0, y0], [x0 + d, y0], [x0 + d, y0 + d], [x0, y0 + d], [x0, y0]]


# --- coordinates: the ranges and the point named ----------------------------------------------

def test_the_edges_of_the_coordinate_ranges_are_inside():
    # docs/guarantees.md and the message itself: "longitude must be in [-180, 180] and latitude
    # in [-90, 90] degrees": closed intervals
    check_lonlat([-180.0, 180.0, 0.0, 0.0], [0.0, 0.0, -90.0, 90.0])
    for lon, lat in ((180.000001, 0.0), (0.0, 90.000001), (-180.5, 0.0), (0.0, -90.5)):
        with pytest.raises(GeoError, match="out of range"):
            check_lonlat(lon, lat)


def test_the_message_names_the_position_that_is_out_of_range():
    # the one bad position among good ones, wherever it is, is the one in the message
    lon = np.array([24.9, 24.91, 24.92, 200.0, 24.93])
    lat = np.array([60.1, 60.11, 60.12, 60.13, 60.14])
    with pytest.raises(GeoError, match=r"\(lon, lat\) = \(200, 60\.13\)"):
        check_lonlat(lon, lat, "building b7")
    with pytest.raises(GeoError, match=r"\(24\.92, 95\)"):
        check_lonlat(lon[:3], np.array([60.1, 60.11, 95.0]))


def test_a_file_with_one_bad_position_names_its_feature_and_the_position(tmp_path):
    ring = _square(LON, LAT)
    bad = _square(LON + 0.01, LAT)
    bad[2] = [LON, 91.5]
    path = _write(tmp_path, [_feature(ring, "way/1"), _feature(bad, "way/2")])
    with pytest.raises(GeoError, match=r"way/2: coordinates out of range: \(lon, lat\) = "
                                       r"\(24\.94, 91\.5\)"):
        read_geojson(path)


def test_positions_with_an_altitude_are_read_as_longitude_and_latitude(tmp_path):
    # RFC 7946 3.1.1: "Altitude or elevation MAY be included as an optional third element"
    ring = [[x, y, 12.5] for x, y in _square(LON, LAT)]
    feats = read_geojson(_write(tmp_path, [_feature(ring)]))
    np.testing.assert_array_equal(feats.rings[0], np.array(_square(LON, LAT)))
    four = [[x, y, 1.0, 2.0] for x, y in _square(LON, LAT)]
    with pytest.raises(GeoError, match="position 0 must be"):
        read_geojson(_write(tmp_path, [_feature(four)], name="g.geojson"))


def test_a_feature_without_an_id_member_is_named_by_its_id_or_osm_id_property(tmp_path):
    # what OpenStreetMap exports write (@id), then the position: "feature N"
    bad = _square(LON, LAT)
    bad[1] = [LON, 95.0]
    for props, name in (({"@id": "way/42"}, "way/42"), ({"id": "b-7"}, "b-7"),
                        ({}, "feature 1")):
        path = _write(tmp_path, [_feature(_square(LON, LAT), with_id=False),
                                 _feature(bad, properties=props, with_id=False)],
                      name=f"{len(props)}{name[:2]}.geojson")
        with pytest.raises(GeoError, match=rf"\.geojson: {name}: coordinates out of range"):
            read_geojson(path)


# --- the frame --------------------------------------------------------------------------------

def test_a_geographic_crs_is_read_longitude_first_whatever_its_axis_order():
    # EPSG:4326's authority order is latitude first; GeoJSON positions (and a legacy crs
    # member naming EPSG:4326) are longitude first (RFC 7946 3.1.1), as the frame's own
    # to_local reads them
    frame = LocalFrame(LON, LAT)
    lon, lat = np.array([LON + 0.02, LON - 0.01]), np.array([LAT + 0.01, LAT - 0.03])
    x, y = frame.from_crs(parse_crs("EPSG:4326"))(lon, lat)
    x0, y0 = frame.to_local(lon, lat)
    np.testing.assert_allclose(x, x0, atol=1e-6)
    np.testing.assert_allclose(y, y0, atol=1e-6)
    # and east is +x, north +y, by the geodesic's lengths
    _, _, east = WGS84.inv(LON, LAT, LON + 0.02, LAT)
    xe, ye = frame.from_crs(parse_crs("EPSG:4326"))(np.array([LON + 0.02]), np.array([LAT]))
    assert xe[0] == pytest.approx(east, rel=1e-4) and abs(ye[0]) < 0.01 * east


def test_coordinates_that_cannot_be_projected_are_refused_not_returned_as_infinities():
    frame = LocalFrame(LON, LAT)
    transform = frame.from_crs(parse_crs("EPSG:3067"))
    with pytest.raises(GeoError, match="cannot be projected"):
        transform(np.array([3.5e5, 1e30]), np.array([6.67e6, 1e30]))


def test_a_local_frame_is_refused_only_near_the_poles():
    # the frame's message: too close to a pole, beyond 85 degrees of latitude
    for lat in (85.5, -86.0, 89.0):
        with pytest.raises(GeoError, match="too close to a pole"):
            LocalFrame(10.0, lat)
    LocalFrame(10.0, 84.9)
    LocalFrame(10.0, -84.9)


def test_a_degree_of_latitude_is_as_long_as_the_geodesic_says():
    for lat in (0.0, 30.0, 45.0, 60.17, 80.0):
        _, _, d = WGS84.inv(0.0, lat - 0.5, 0.0, lat + 0.5)
        assert metres_per_degree(lat) == pytest.approx(d, abs=5.0)


def test_a_file_far_from_the_origin_is_refused(tmp_path):
    # load.project's own promise, on the ground: footprints 2,500 km from the origin are a wrong
    # CRS or a wrong origin, not a city; 1,500 km away they are read
    frame = LocalFrame(LON, LAT)
    near = _square(LON, LAT)
    lon_far, lat_far, _ = WGS84.fwd(LON, LAT, 180.0, 2.5e6)
    far = read_geojson(_write(tmp_path, [_feature(near, "a"),
                                         _feature(_square(lon_far, lat_far), "b")]))
    with pytest.raises(GeoError, match="more than 2,000 km from the origin"):
        footprints(far, frame, what="city.buildings", default_height=10.0)
    lon_1500, lat_1500, _ = WGS84.fwd(LON, LAT, 180.0, 1.5e6)
    ok = read_geojson(_write(tmp_path, [_feature(_square(lon_1500, lat_1500), "c")],
                             name="ok.geojson"))
    polys, *_ = footprints(ok, frame, what="city.buildings", default_height=10.0)
    assert len(polys) == 1


# --- heights: levels, blanks, zones -----------------------------------------------------------

@pytest.mark.parametrize(("levels", "level_height", "metres"),
                         [(5, 4.0, 20.0), ("7", 2.5, 17.5), (3, 3.0, 9.0)])
def test_a_height_from_levels_is_levels_times_the_level_height(tmp_path, levels, level_height,
                                                                 metres):
    # docs/configs.md: "else building:levels times level_height"
    feats = read_geojson(_write(tmp_path, [_feature(_square(LON, LAT), "b1",
                                                    {"building:levels": levels})]),
                         keep=("building:levels", "height"))
    _, heights, names, _ = footprints(feats, LocalFrame(LON, LAT), what="city.buildings",
                                      level_height=level_height)
    assert heights.tolist() == [pytest.approx(metres)]
    assert f"{metres:.1f} m" in names[0]


def test_the_most_levels_a_building_may_have_is_accepted():
    assert parse_levels(MAX_LEVELS) == MAX_LEVELS
    assert parse_levels(str(MAX_LEVELS)) == MAX_LEVELS
    with pytest.raises(Unreadable, match="not between 0 and"):
        parse_levels(MAX_LEVELS + 1)


@pytest.mark.parametrize("blank", ["", " ", "\t", "   \n"])
def test_a_blank_height_is_a_missing_one(tmp_path, blank):
    # docs/guarantees.md: a value that is given but cannot be read is not a missing one; an
    # empty or blank string is missing: levels apply, no warning
    assert parse_height(blank) is None and parse_levels(blank) is None
    feats = read_geojson(_write(tmp_path, [_feature(_square(LON, LAT), "b1",
                                                    {"height": blank, "building:levels": 4})]),
                         keep=("building:levels", "height"))
    _, heights, _, notes = footprints(feats, LocalFrame(LON, LAT), what="city.buildings")
    assert heights.tolist() == [12.0] and notes == []


def test_a_zone_without_floor_or_ceiling_spans_from_the_ground_without_limit(tmp_path):
    # docs/real-cities.md: "missing: from the ground, unlimited"
    feats = read_geojson(_write(tmp_path, [
        _feature(_square(LON, LAT), "z1", {"name": "Palace"}),
        _feature(_square(LON + 0.01, LAT), "z2", {"floor": "150 m"}),
        _feature(_square(LON + 0.02, LAT), "z3", {"ceiling": "1000 ft"})]),
        keep=("floor", "ceiling", "name"))
    _, floor, ceiling, names, _ = zones(feats, LocalFrame(LON, LAT), what="city.no_fly_zones")
    assert floor.tolist() == [0.0, 150.0, 0.0]
    assert ceiling[0] == math.inf and ceiling[1] == math.inf
    assert ceiling[2] == pytest.approx(304.8)
    assert names[0] == "no-fly zone 'Palace' (0 m to unlimited)"


# --- the reading's memory estimate ------------------------------------------------------------

def test_an_estimate_at_the_limit_is_read_and_the_refusal_says_it_as_the_docs_do():
    # docs/guarantees.md: "a city whose estimate exceeds the limit is refused": equal is not
    # more
    assert memory.check_reading([], 3e8, (3e8, []))[0] == 3e8
    # docs/errors.md's example: "... would need about 0.47 GB (city.buildings: ...), more than
    # planner.memory_limit (0.30 GB): ..."
    with pytest.raises(memory.MemoryLimitError) as info:
        memory.check_reading([], 3e8, (4.7e8, [(4.7e8, "city.buildings: 39.4 MB of GeoJSON")]))
    text = str(info.value)
    assert "would need about 0.47 GB (city.buildings: 39.4 MB of GeoJSON)" in text
    assert "more than planner.memory_limit (0.30 GB)" in text
