"""Reading an OpenStreetMap extract through pyosmium: a small .osm file written here (one
building way with a height, one multipolygon relation with a courtyard and levels, one way
that is not a building), planned around through the CLI."""

from __future__ import annotations

import json

import pytest

pytest.importorskip("osmium")
shapely = pytest.importorskip("shapely")

from typer.testing import CliRunner  # noqa: E402

from docopt_cli.cli import app  # noqa: E402
from docopt_cli.geo.osm import OSM_ATTRIBUTION, osm_to_geojson, read_osm_buildings  # noqa: E402
from tests.problems import ROOT  # noqa: E402

D = 0.001  # degrees: about 111 m north-south, 55 m east-west at 60 N


def _square(first_id, lon, lat, d):
    pts = [(lon, lat), (lon + d, lat), (lon + d, lat + d), (lon, lat + d)]
    return [(first_id + k, x, y) for k, (x, y) in enumerate(pts)]


def _osm(tmp_path):
    a = _square(1, 24.940, 60.170, D)             # way 100: building, height 40
    outer = _square(11, 24.945, 60.170, 2 * D)    # relation 300: outer way 101
    inner = _square(21, 24.9455, 60.1705, D)      # inner way 102 (a courtyard)
    road = _square(31, 24.950, 60.170, D)         # way 103: not a building
    nodes = "\n".join(f'  <node id="{i}" version="1" lat="{y:.7f}" lon="{x:.7f}"/>'
                      for i, x, y in a + outer + inner + road)

    def way(wid, pts, tags):
        refs = "".join(f'<nd ref="{i}"/>' for i, _, _ in pts) + f'<nd ref="{pts[0][0]}"/>'
        t = "".join(f'<tag k="{k}" v="{v}"/>' for k, v in tags.items())
        return f'  <way id="{wid}" version="1">{refs}{t}</way>'

    text = f"""<?xml version="1.0" encoding="UTF-8"?>
<osm version="0.6" generator="doc-aero tests">
{nodes}
{way(100, a, {"building": "yes", "height": "40 m", "name": "Tower"})}
{way(101, outer, {})}
{way(102, inner, {})}
{way(103, road, {"highway": "service", "area": "yes"})}
  <relation id="300" version="1">
    <member type="way" ref="101" role="outer"/><member type="way" ref="102" role="inner"/>
    <tag k="type" v="multipolygon"/><tag k="building" v="yes"/>
    <tag k="building:levels" v="10"/>
  </relation>
</osm>
"""
    path = tmp_path / "district.osm"
    path.write_text(text)
    return path


def test_buildings_of_an_extract(tmp_path):
    f = read_osm_buildings(_osm(tmp_path))
    assert sorted(f.ids) == ["relation/300", "way/100"]
    assert f.attribution == OSM_ATTRIBUTION
    props = dict(zip(f.ids, f.properties))
    assert props["way/100"]["height"] == "40 m" and props["way/100"]["name"] == "Tower"
    assert props["relation/300"]["building:levels"] == "10"
    doc = osm_to_geojson(_osm(tmp_path))
    assert doc["attribution"] == OSM_ATTRIBUTION and len(doc["features"]) == 2


def test_plan_around_an_extract(tmp_path):
    osm = _osm(tmp_path)
    cfg = tmp_path / "osm.yaml"
    cfg.write_text(f"""aircraft: {ROOT / 'configs' / 'aircraft' / 'drone.yaml'}
costs: {{time: 5 USD/h, electricity: 0.2 USD/kWh, fuel: 0}}
mission: {{start: {{lon: 24.938, lat: 60.1715}}, goal: {{lon: 24.949, lat: 60.1712}},
  altitude: 25 m, initial_mass: 25 kg, initial_soc: 1}}
city: {{osm: {{file: {osm.name}, level_height: 3 m}}}}
planner: {{algorithm: visibility}}
""")
    out = tmp_path / "o"
    result = CliRunner().invoke(app, ["plan", str(cfg), "--out", str(out), "--json"])
    assert result.exit_code == 0, result.output
    summary = json.loads(result.stdout)
    # Both block at 25 m (40 m; 10 levels x 3 m = 30 m): the route goes round both.
    assert summary["blocking_obstacles"] == 2
    assert summary["path_length_m"] > summary["straight_line_m"]
    gj = json.loads((out / "path.geojson").read_text())
    line = shapely.LineString(gj["features"][0]["geometry"]["coordinates"])
    tower = shapely.box(24.940, 60.170, 24.940 + D, 60.170 + D)
    block = shapely.box(24.945, 60.170, 24.945 + 2 * D, 60.170 + 2 * D)
    assert not line.intersects(tower.buffer(-1e-7)) and not line.intersects(block.buffer(-1e-7))
    # A start in the relation's courtyard is inside the building: courtyards are not flyable.
    cfg.write_text(cfg.read_text().replace("{lon: 24.938, lat: 60.1715}",
                                           "{lon: 24.946, lat: 60.171}"))
    result = CliRunner().invoke(app, ["plan", str(cfg), "--out", str(out)])
    assert result.exit_code == 3 and "relation/300" in result.stderr
