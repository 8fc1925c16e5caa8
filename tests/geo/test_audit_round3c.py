"""The third audit of round three (docs/mutation-audit.md, "Round three, third audit"): what the
geographic readers' tests missed, each against a reference of its own (RFC 7946, the ranges of
longitude and latitude, the memory estimate's own reasoning, an extract written here)."""

from __future__ import annotations

import json

import pytest

from docopt_cli.geo import memory
from docopt_cli.geo.features import read_geojson
from docopt_cli.geo.load import zones
from docopt_cli.geo.projection import GeoError, LocalFrame

LON, LAT = 24.94, 60.17  # Helsinki


def _collection(tmp_path, rings, properties=None, name="f.geojson"):
    doc = {"type": "FeatureCollection", "features": [
        {"type": "Feature", "id": f"f{k}", "properties": (properties or {}),
         "geometry": {"type": "Polygon", "coordinates": [ring]}}
        for k, ring in enumerate(rings)]}
    path = tmp_path / name
    path.write_text(json.dumps(doc))
    return path


def _square(x0, y0, d=0.0002):
    return [[x0, y0], [x0 + d, y0], [x0 + d, y0 + d], [x0, y0 + d], [x0, y0]]


# --- mutant 38: an extract's weight by its format ------------------------------------------------

def test_a_pbf_extract_weighs_more_a_byte_than_an_xml_one(tmp_path):
    # geo/memory.py: "PBF is compressed (about twenty times denser than XML), so it weighs
    # more a byte": two files of the same size, one of each kind
    xml, pbf = tmp_path / "city.osm", tmp_path / "city.osm.pbf"
    for path in (xml, pbf):
        path.write_bytes(b"\0" * 100_000)
    per_xml, per_pbf = memory.osm_bytes(xml) / 1e5, memory.osm_bytes(pbf) / 1e5
    assert per_pbf > 10 * per_xml
    # docs/performance.md: "an OpenStreetMap extract, 35 MB + 4.8 bytes a byte of XML or 100 a
    # byte of PBF" (the fixed part is the city's, not the file's)
    assert per_xml == pytest.approx(4.8, rel=1e-12) and per_pbf == pytest.approx(100, rel=1e-12)


# --- mutant 40: a linear ring has at least four positions ----------------------------------------

def test_a_ring_of_three_positions_is_refused(tmp_path):
    # RFC 7946 3.1.6: "A linear ring is a closed LineString with four or more positions"
    x, y = LON, LAT
    path = _collection(tmp_path, [[[x, y], [x + 0.001, y], [x, y]]])
    with pytest.raises(GeoError, match="at least 4 positions"):
        read_geojson(path)
    read_geojson(_collection(tmp_path, [[[x, y], [x + 0.001, y], [x, y + 0.001], [x, y]]],
                             name="g.geojson"))  # a closed triangle is one


# --- mutant 41: longitudes to 180 degrees, latitudes to 90 ---------------------------------------

def test_a_footprint_east_of_90_degrees_is_read_and_one_beyond_the_pole_is_not(tmp_path):
    feats = read_geojson(_collection(tmp_path, [_square(139.69, 35.69)]))  # Tokyo
    assert len(feats.ids) == 1
    with pytest.raises(GeoError, match="coordinates out of range"):
        read_geojson(_collection(tmp_path, [_square(10.0, 90.5)], name="pole.geojson"))


# --- mutant 42: a zone whose floor is its ceiling ------------------------------------------------

def test_a_zone_whose_floor_is_its_ceiling_is_a_zone_and_one_upside_down_is_refused(tmp_path):
    # the refusal is for a floor above the ceiling (docs: "floor ... is above the ceiling")
    frame = LocalFrame(LON, LAT)
    feats = read_geojson(_collection(tmp_path, [_square(LON, LAT)],
                                     {"floor": 100, "ceiling": 100}))
    polys, floor, ceiling, _, _ = zones(feats, frame, what="city.no_fly_zones")
    assert len(polys) == 1 and floor[0] == ceiling[0] == 100.0
    feats = read_geojson(_collection(tmp_path, [_square(LON, LAT)],
                                     {"floor": 101, "ceiling": 100}, name="bad.geojson"))
    with pytest.raises(GeoError, match="is above the ceiling"):
        zones(feats, frame, what="city.no_fly_zones")


# --- mutant 43: a triangular building of an extract ----------------------------------------------

def test_a_triangular_building_of_an_extract_is_read(tmp_path):
    pytest.importorskip("osmium")
    from docopt_cli.geo.osm import read_osm_buildings

    # a closed way of three corners: four positions, the first repeated (RFC 7946's least ring)
    d = 0.0005
    corners = [(LON, LAT), (LON + d, LAT), (LON, LAT + d)]
    nodes = "\n".join(f'  <node id="{i + 1}" version="1" lat="{y:.7f}" lon="{x:.7f}"/>'
                      for i, (x, y) in enumerate(corners))
    way = ('  <way id="7" version="1"><nd ref="1"/><nd ref="2"/><nd ref="3"/><nd ref="1"/>'
           '<tag k="building" v="yes"/><tag k="height" v="10"/></way>')
    path = tmp_path / "triangle.osm"
    path.write_text(f'<?xml version="1.0" encoding="UTF-8"?>\n<osm version="0.6">\n{nodes}\n'
                    f"{way}\n</osm>\n")
    feats = read_osm_buildings(path)
    assert feats.ids == ["way/7"] and len(feats.rings) == 1 and len(feats.rings[0]) == 4
    assert feats.notes == []
