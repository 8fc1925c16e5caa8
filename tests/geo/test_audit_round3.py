"""Round three mutation audit (docs/mutation-audit.md): the hardened geographic readers where
the first pass left planted bugs alive. Expectations from the docstrings and by hand."""

from __future__ import annotations

import json

import pytest

from docopt_cli.geo.features import read_geojson
from docopt_cli.geo.heights import parse_levels
from docopt_cli.geo.load import footprints
from docopt_cli.geo.projection import LocalFrame

LON, LAT = 24.94, 60.17  # Helsinki


def _square(k):
    x0, y0 = LON + 0.001 * k, LAT
    d = 0.0002
    return [[[x0, y0], [x0 + d, y0], [x0 + d, y0 + d], [x0, y0 + d], [x0, y0]]]


def _geojson(tmp_path, properties):
    doc = {"type": "FeatureCollection", "features": [
        {"type": "Feature", "id": f"b{k}", "properties": props,
         "geometry": {"type": "Polygon", "coordinates": _square(k)}}
        for k, props in enumerate(properties)]}
    path = tmp_path / "buildings.geojson"
    path.write_text(json.dumps(doc))
    return read_geojson(path)


@pytest.mark.parametrize("value", [0, 0.0, "0"])
def test_zero_levels_is_a_number_of_levels(value):
    # mutant 49 (zero refused): the docstring's range is 0 to MAX_LEVELS
    assert parse_levels(value) == 0.0


def test_a_building_of_zero_levels_is_zero_high(tmp_path):
    feats = _geojson(tmp_path, [{"building:levels": 0}, {"building:levels": 4}])
    _, heights, _, notes = footprints(feats, LocalFrame(LON, LAT), what="buildings",
                                      level_height=3.0)
    assert list(heights) == [0.0, 12.0]
    assert notes == []


def test_each_note_counts_its_own_buildings(tmp_path):
    # mutant 50 (the default-height note also counted the unreadable heights that fell back
    # on the default): one building has a height that cannot be read, one has none, one has
    # a height; each of the two notes counts one
    feats = _geojson(tmp_path, [{"height": "30,5 m"}, {}, {"height": 20}])
    _, heights, _, notes = footprints(feats, LocalFrame(LON, LAT), what="buildings",
                                      default_height=9.0)
    assert list(heights) == [9.0, 9.0, 20.0]
    unreadable = [n for n in notes if "cannot be read" in n]
    default = [n for n in notes if "have neither" in n]
    assert len(unreadable) == 1 and len(default) == 1, notes
    assert unreadable[0].startswith("buildings: 1 of 3 buildings"), unreadable
    assert default[0].startswith("buildings: 1 of 3 buildings"), default


def _osm_with_split_outer(tmp_path):
    """A multipolygon building whose outer ring is two ways, each tagged building=yes (old-style
    tagging: the ways alone do not close), and a building way missing one of its nodes."""
    d = 0.001
    pts = [(11, LON, LAT), (12, LON + 2 * d, LAT), (13, LON + 2 * d, LAT + d),
           (14, LON, LAT + d)]
    broken = [(21, LON + 0.01, LAT), (22, LON + 0.01 + d, LAT), (23, LON + 0.01 + d, LAT + d)]
    nodes = "\n".join(f'  <node id="{i}" version="1" lat="{y:.7f}" lon="{x:.7f}"/>'
                      for i, x, y in pts + broken)

    def way(wid, refs, tags):
        nd = "".join(f'<nd ref="{i}"/>' for i in refs)
        t = "".join(f'<tag k="{k}" v="{v}"/>' for k, v in tags.items())
        return f'  <way id="{wid}" version="1">{nd}{t}</way>'

    text = f"""<?xml version="1.0" encoding="UTF-8"?>
<osm version="0.6" generator="doc-aero audit tests">
{nodes}
{way(101, [11, 12, 13], {"building": "yes"})}
{way(102, [13, 14, 11], {"building": "yes"})}
{way(103, [21, 22, 23, 24, 21], {"building": "yes", "height": "9"})}
  <relation id="300" version="1">
    <member type="way" ref="101" role="outer"/><member type="way" ref="102" role="outer"/>
    <tag k="type" v="multipolygon"/><tag k="building" v="yes"/>
    <tag k="height" v="12"/>
  </relation>
</osm>
"""
    path = tmp_path / "split.osm"
    path.write_text(text)
    return path


def test_the_ways_of_an_assembled_multipolygon_are_not_lost(tmp_path):
    # mutant 51 (the member ways of a multipolygon counted as lost buildings): the relation
    # is assembled, so its ways' geometry is in it; only way 103, whose node 24 is missing
    # from the extract, is left out and named
    pytest.importorskip("osmium")
    from docopt_cli.geo.osm import read_osm_buildings

    feats = read_osm_buildings(_osm_with_split_outer(tmp_path))
    assert feats.ids == ["relation/300"]
    assert len(feats.notes) == 1, feats.notes
    assert feats.notes[0].startswith("1 building(s) of the extract could not be assembled")
    assert "way/103" in feats.notes[0]
    assert "way/101" not in feats.notes[0] and "way/102" not in feats.notes[0]


def _osm_squares(tmp_path, count):
    d = 0.0005
    nodes, ways = [], []
    for b in range(count):
        x0 = LON + 0.002 * b
        ids = [100 * (b + 1) + k for k in range(4)]
        for i, (x, y) in zip(ids, [(x0, LAT), (x0 + d, LAT), (x0 + d, LAT + d), (x0, LAT + d)]):
            nodes.append(f'  <node id="{i}" version="1" lat="{y:.7f}" lon="{x:.7f}"/>')
        nd = "".join(f'<nd ref="{i}"/>' for i in ids + ids[:1])
        ways.append(f'  <way id="{b + 1}" version="1">{nd}<tag k="building" v="yes"/>'
                    '<tag k="height" v="10"/></way>')
    path = tmp_path / f"squares{count}.osm"
    path.write_text('<?xml version="1.0" encoding="UTF-8"?>\n<osm version="0.6">\n' +
                    "\n".join(nodes + ways) + "\n</osm>\n")
    return path


def test_the_positions_limit_counts_every_ring_of_the_extract(tmp_path, monkeypatch):
    # mutant 52 (the limit applied to each ring alone): with the limit lowered to 12, two
    # closed squares (5 positions each, 10 in all) are read and three (15) are refused
    pytest.importorskip("osmium")
    from docopt_cli.geo import features
    from docopt_cli.geo.osm import read_osm_buildings
    from docopt_cli.geo.projection import GeoError

    monkeypatch.setattr(features, "MAX_GEOJSON_POSITIONS", 12)
    assert len(read_osm_buildings(_osm_squares(tmp_path, 2)).ids) == 2
    with pytest.raises(GeoError, match="holds more than 12 positions"):
        read_osm_buildings(_osm_squares(tmp_path, 3))
