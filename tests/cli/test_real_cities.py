"""Real cities through the CLI: footprints, zones, longitude/latitude, reports and the map,
checked against independent code (pyproj and shapely directly, the brute-force visibility
graph of tests/brute_polygons.py)."""

from __future__ import annotations

import csv
import json
import os
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest

shapely = pytest.importorskip("shapely")
pyproj = pytest.importorskip("pyproj")

from typer.testing import CliRunner  # noqa: E402

from docopt_cli.cli import app  # noqa: E402
from tests.brute_polygons import brute_force_polygon_length, path_penetration  # noqa: E402

ROOT = Path(__file__).resolve().parents[2]
CONFIGS = ROOT / "configs"
HELSINKI = CONFIGS / "helsinki.yaml"
runner = CliRunner()

# configs/helsinki.yaml, restated: 25 m, 5 m clearance, default height 18 m.
START, GOAL = (24.9360, 60.1655), (24.9525, 60.1775)
ALTITUDE, CLEARANCE, DEFAULT = 25.0, 5.0, 18.0


def _run(*args):
    return runner.invoke(app, [str(a) for a in args])


@pytest.fixture(scope="module")
def helsinki(tmp_path_factory):
    out = tmp_path_factory.mktemp("helsinki")
    result = _run("plan", HELSINKI, "--out", out, "--json", "--map")
    assert result.exit_code == 0, result.output
    return out, json.loads(result.stdout)


def _independent_obstacles():
    """The blocking footprints and the zone of the Helsinki example in the start's transverse
    Mercator frame, built here with pyproj and shapely (not the package's code)."""
    to_xy = pyproj.Transformer.from_crs(
        "EPSG:4326", f"+proj=tmerc +lat_0={START[1]} +lon_0={START[0]} +k=1 +ellps=WGS84 "
                     "+units=m", always_xy=True)
    shapes, heights = [], []
    for name in ("helsinki-buildings.geojson", "helsinki-zones.geojson"):
        doc = json.loads((CONFIGS / name).read_text())
        for f in doc["features"]:
            g, p = f["geometry"], f["properties"]
            polys = [g["coordinates"]] if g["type"] == "Polygon" else g["coordinates"]
            if "floor" in p or "ceiling" in p:
                h = float(str(p["ceiling"]).split()[0])
            elif "height" in p:
                h = float(str(p["height"]).split()[0])
            elif "building:levels" in p:
                h = 3.0 * float(p["building:levels"])
            else:
                h = DEFAULT
            for poly in polys:
                x, y = to_xy.transform(*np.array(poly[0]).T)
                shapes.append(shapely.make_valid(shapely.Polygon(np.column_stack([x, y]))))
                heights.append(h)
    blocking = [s for s, h in zip(shapes, heights) if h >= ALTITUDE]
    return to_xy, blocking


def test_helsinki_route_is_the_exact_optimum(helsinki):
    out, summary = helsinki
    to_xy, blocking = _independent_obstacles()
    path = np.array([[float(r["x_m"]), float(r["y_m"])]
                     for r in csv.DictReader((out / "path.csv").open())])
    # Clearance measured on the route itself: at least 5 m from every blocking footprint.
    line = shapely.LineString(path)
    assert min(line.distance(s) for s in blocking) >= CLEARANCE * (1 - 1e-9)
    # The brute-force visibility graph (every vertex, GEOS predicates) among the same shapes
    # widened with a mitred 5 m buffer, merged and filled.
    widened = shapely.unary_union([s.buffer(CLEARANCE, join_style="mitre", mitre_limit=1.0)
                                   for s in blocking])
    parts = [shapely.Polygon(p.exterior) for p in getattr(widened, "geoms", [widened])]
    s, g = to_xy.transform(*START), to_xy.transform(*GOAL)
    ref = brute_force_polygon_length(s, g, parts)
    assert summary["path_length_m"] == pytest.approx(ref, rel=1e-7)
    assert summary["path_length_m"] > summary["straight_line_m"] * 1.001  # the zone is in the way
    assert path_penetration(path, parts) < 1e-6
    assert any("default_height 18 m" in w for w in summary["warnings"])


def test_helsinki_reports_carry_longitude_and_latitude(helsinki):
    out, summary = helsinki
    rows = list(csv.DictReader((out / "path.csv").open()))
    assert list(rows[0])[:4] == ["x_m", "y_m", "lon", "lat"]
    lon = np.array([float(r["lon"]) for r in rows])
    lat = np.array([float(r["lat"]) for r in rows])
    assert (lon[0], lat[0]) == pytest.approx(START, abs=1e-9)
    assert (lon[-1], lat[-1]) == pytest.approx(GOAL, abs=1e-9)
    to_xy, _ = _independent_obstacles()
    x, y = to_xy.transform(lon, lat)
    assert np.max(np.hypot(x - [float(r["x_m"]) for r in rows],
                           y - [float(r["y_m"]) for r in rows])) < 1e-3
    gj = json.loads((out / "path.geojson").read_text())
    feature = gj["features"][0]
    assert feature["geometry"]["type"] == "LineString"
    assert np.allclose(feature["geometry"]["coordinates"], np.column_stack([lon, lat]),
                       atol=1e-8)
    props = feature["properties"]
    assert props["planner"] == "visibility"
    assert props["length_m"] == pytest.approx(summary["path_length_m"])
    assert props["doc_usd"] == pytest.approx(summary["doc_usd"])
    assert "OpenStreetMap contributors" in props["data_attribution"]
    profile = (out / "profile.csv").read_text().splitlines()[0].split(",")
    assert "lon" in profile and "lat" in profile
    assert summary["start_lonlat"] == pytest.approx(list(START), abs=1e-9)


def test_map_is_self_contained(helsinki):
    out, _ = helsinki
    page = (out / "map.html").read_text()
    assert "Leaflet 1.9.4" in page and "BSD 2-Clause License" in page
    assert "<script src" not in page and "<link" not in page  # nothing fetched
    assert "tileLayer(TILES" in page and "var TILES = null" in page  # no tiles by default
    assert "OpenStreetMap contributors" in page


def _chromium():
    for name in ("chromium", "chromium-browser", "google-chrome"):
        path = shutil.which(name)
        if path:
            return path
    if os.environ.get("CI"):
        pytest.fail("chromium is missing: .ci/run installs it (apt-get install -y chromium)")
    pytest.skip("chromium is not installed (apt-get install -y chromium)")


def test_map_shows_the_route_in_headless_chromium(helsinki, tmp_path):
    out, _ = helsinki
    browser = _chromium()
    result = subprocess.run(
        [browser, "--headless", "--no-sandbox", "--disable-gpu", "--no-first-run",
         f"--user-data-dir={tmp_path / 'profile'}", "--virtual-time-budget=5000",
         "--dump-dom", (out / "map.html").as_uri()],
        capture_output=True, text=True, timeout=120)
    dom = result.stdout
    assert 'data-route-points="' in dom, result.stderr[-2000:]
    # Leaflet drew the route as an SVG path with its class and a geometry.
    import re

    route = re.search(r'<path class="doc-aero-route[^"]*"[^>]* d="M([^"]+)"', dom) or \
        re.search(r'<path[^>]* d="M([^"]+)"[^>]*class="doc-aero-route', dom)
    assert route is not None, dom[:2000]
    assert len(re.findall(r"[0-9.-]+", route.group(1))) >= 4
    assert "doc-aero-start" in dom and "doc-aero-goal" in dom
    # A scale bar, and a legend of the layers the map has, start and goal included.
    assert "leaflet-control-scale" in dom
    legend = re.search(r'<div class="[^"]*doc-aero-legend[^"]*"[^>]*>(.*?)</div>', dom, re.S)
    assert legend is not None
    for label in ("blocking building", "no-fly zone", "route", "start", "goal"):
        assert label in legend.group(1), label


def test_start_in_a_building_is_exit_3(tmp_path):
    cfg = tmp_path / "in.yaml"
    # Hotelli Torni (way/123525580, 70 m): a point inside its footprint.
    doc = json.loads((CONFIGS / "helsinki-buildings.geojson").read_text())
    torni = next(f for f in doc["features"] if f["id"] == "way/123525580")
    c = shapely.Polygon(torni["geometry"]["coordinates"][0]).representative_point()
    text = HELSINKI.read_text().replace("start: {lon: 24.9360, lat: 60.1655}",
                                        f"start: {{lon: {c.x}, lat: {c.y}}}")
    cfg.write_text(text.replace("aircraft/drone.yaml", str(CONFIGS / "aircraft" / "drone.yaml"))
                   .replace("helsinki-", str(CONFIGS / "helsinki-")))
    result = _run("plan", cfg, "--out", tmp_path / "o")
    assert result.exit_code == 3
    assert "mission.start" in result.stderr and "way/123525580" in result.stderr
    assert "Hotelli Torni" in result.stderr
    assert not (tmp_path / "o").exists()


def test_exact_planner_past_its_time_limit_is_exit_3(tmp_path):
    # The navigation-mesh search stops at planner.time_limit (the mesh build is not counted):
    # exit 3 naming the limit, and no report folder.
    cfg = tmp_path / "tight.yaml"
    text = HELSINKI.read_text().replace("aircraft/drone.yaml",
                                        str(CONFIGS / "aircraft" / "drone.yaml"))
    text = text.replace("helsinki-", str(CONFIGS / "helsinki-"))
    assert "algorithm: visibility" in text
    cfg.write_text(text.replace("algorithm: visibility",
                                "algorithm: visibility\n  time_limit: 1e-7"))
    result = _run("plan", cfg, "--out", tmp_path / "o")
    assert result.exit_code == 3, result.output
    assert "gave up after 1e-07 s" in result.stderr and "planner.time_limit" in result.stderr
    assert "Traceback" not in result.output
    assert not (tmp_path / "o").exists()


def test_cylinders_mixed_with_footprints(tmp_path):
    # A 40 m cylinder (200 m tall) on the straight line, in the start's frame: the route must
    # keep out of it as well as out of the buildings.
    cfg = tmp_path / "mixed.yaml"
    text = HELSINKI.read_text().replace("aircraft/drone.yaml",
                                        str(CONFIGS / "aircraft" / "drone.yaml"))
    text = text.replace("helsinki-", str(CONFIGS / "helsinki-"))
    text = text.replace("  clearance: 5 m", "  clearance: 5 m\n  obstacles: [{x: 700, y: 1050, "
                                            "radius: 40, height: 200}]")
    cfg.write_text(text)
    result = _run("plan", cfg, "--out", tmp_path / "o", "--json")
    assert result.exit_code == 0, result.output
    path = np.array([[float(r["x_m"]), float(r["y_m"])]
                     for r in csv.DictReader((tmp_path / "o" / "path.csv").open())])
    d = shapely.LineString(path).distance(shapely.Point(700, 1050))
    assert d >= 45.0 * (1 - 1e-9)  # radius plus clearance


@pytest.mark.parametrize("algorithm", ["rrt_star", "informed_rrt_star"])
def test_sampling_planners_in_helsinki(tmp_path, algorithm):
    cfg = tmp_path / "rrt.yaml"
    text = HELSINKI.read_text().replace("aircraft/drone.yaml",
                                        str(CONFIGS / "aircraft" / "drone.yaml"))
    text = text.replace("helsinki-", str(CONFIGS / "helsinki-"))
    text = text.replace("algorithm: visibility", f"algorithm: {algorithm}\n  samples: 1500\n"
                                                 "  shortcut: true\n  reference: true")
    cfg.write_text(text)
    result = _run("plan", cfg, "--out", tmp_path / "o", "--json")
    assert result.exit_code == 0, result.output
    summary = json.loads(result.stdout)
    _, blocking = _independent_obstacles()
    path = np.array([[float(r["x_m"]), float(r["y_m"])]
                     for r in csv.DictReader((tmp_path / "o" / "path.csv").open())])
    line = shapely.LineString(path)
    assert min(line.distance(s) for s in blocking) >= CLEARANCE * (1 - 1e-9)
    assert 0 <= summary["suboptimality"] < 0.05


def test_cylinder_cities_plan_as_before():
    # The paper's city (configs/city.yaml) through run_plan with the exact planner: the path
    # of the disk planner called directly on the blocking disks, and docs/plan.md's 10.6893 km.
    from docopt_cli.config import load_config
    from docopt_cli.planning.cities import blocking_disks
    from docopt_cli.planning.exact import visibility_path
    from docopt_cli.runs import run_plan

    cfg = load_config(CONFIGS / "city.yaml")
    cfg = cfg.model_copy(update={"planner": cfg.planner.model_copy(
        update={"algorithm": "visibility"})})
    route = run_plan(cfg)
    city = cfg.city.to_core()
    direct = visibility_path(cfg.mission.start, cfg.mission.goal,
                             blocking_disks(city, cfg.mission.altitude, 0.0))
    assert np.array_equal(route.path.waypoints, direct.waypoints)
    assert route.path.optimal_length / 1000 == pytest.approx(10.6893, abs=5e-5)


def test_a_city_where_nothing_blocks_gives_the_straight_line(tmp_path):
    # At 130 m nothing in the Helsinki example blocks: the tallest building is 70 m and the
    # zone's ceiling 120 m.
    for algorithm in ("visibility", "rrt_star"):
        cfg = tmp_path / f"{algorithm}.yaml"
        text = HELSINKI.read_text().replace("aircraft/drone.yaml",
                                            str(CONFIGS / "aircraft" / "drone.yaml"))
        text = text.replace("helsinki-", str(CONFIGS / "helsinki-"))
        text = text.replace("altitude: 25 m", "altitude: 130 m")
        cfg.write_text(text.replace("algorithm: visibility", f"algorithm: {algorithm}"))
        result = _run("plan", cfg, "--out", tmp_path / algorithm, "--json")
        assert result.exit_code == 0, result.output
        summary = json.loads(result.stdout)
        assert summary["blocking_obstacles"] == 0
        if algorithm == "visibility":  # RRT* joins the goal only within its steering distance
            assert summary["path_length_m"] == pytest.approx(summary["straight_line_m"],
                                                             rel=1e-12)
