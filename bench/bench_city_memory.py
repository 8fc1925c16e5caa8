"""Peak memory of reading a city's files (issue 25): a generated GeoJSON city of N buildings
read as ``doc-aero plan`` reads it (``load_config``: the footprints parsed, checked, projected
and given heights), then merged into the blocking polygons, each size in a fresh process.

The city is a grid of irregular footprints near Helsinki (5 to 15 corners, 6 to 14 m across,
30 m apart, so that none touch), each with a ``height`` string, ``building:levels`` and a
``name``: about 470 bytes of GeoJSON a building, as OpenStreetMap footprints converted by
``bench/make_helsinki_geojson.py`` are. ``--osm`` writes the same city as an OpenStreetMap
XML extract instead (read through pyosmium).

For each size the child process reports: the file's size, the estimate of reading and
merging (``docopt_cli.geo.memory``) and the limit, the resident memory before reading
(Python, numpy, shapely, pyproj and scipy's sparse graphs imported: what any plan imports,
not the city), the peak resident set after reading and after merging (``VmHWM``), and with
``--trace`` the traced peak of the reading (tracemalloc: Python's and numpy's allocations,
not GEOS's). A city whose estimate exceeds the limit is refused before it is read (the child
says so). ``--corners lo,hi`` sets the footprints' corners, ``--altitude`` the flight's (the
heights are 6-60 m: at 25 m about 64 % of the footprints block), ``--osm [--pbf]`` writes
the city as an OpenStreetMap extract, ``--raw`` prints each child's measurements as JSON.

    python bench/bench_city_memory.py [--sizes 10000,30000,90000] [--limit "300 MB"] [--trace]
        [--corners 5,15] [--altitude "25 m"] [--osm [--pbf]] [--raw]
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
ORIGIN = (24.9380, 60.1700)
SPACING = 30.0  # [m] between footprint centres
M_PER_DEG_LAT = 111_320.0


def _footprints(n: int, seed: int = 0, corners=(5, 15)):
    """``(ids, rings, heights, levels)``: ``n`` footprints on a square grid about
    :data:`ORIGIN`, in longitude and latitude, seeded."""
    rng = np.random.default_rng(seed)
    side = int(np.ceil(np.sqrt(n)))
    m_per_deg_lon = M_PER_DEG_LAT * np.cos(np.radians(ORIGIN[1]))
    rings = []
    for k in range(n):
        i, j = divmod(k, side)
        cx = (j - side / 2) * SPACING
        cy = (i - side / 2) * SPACING
        k_corners = int(rng.integers(corners[0], corners[1] + 1))
        angle = np.sort(rng.uniform(0, 2 * np.pi, k_corners))
        radius = rng.uniform(3.0, 7.0, k_corners)
        x = cx + radius * np.cos(angle)
        y = cy + radius * np.sin(angle)
        lon = ORIGIN[0] + x / m_per_deg_lon
        lat = ORIGIN[1] + y / M_PER_DEG_LAT
        ring = np.round(np.column_stack([lon, lat]), 7)
        rings.append(np.vstack([ring, ring[:1]]))
    heights = np.round(rng.uniform(6.0, 60.0, n), 1)
    levels = rng.integers(1, 20, n)
    return [f"way/{1000 + k}" for k in range(n)], rings, heights, levels


def write_geojson(path: Path, n: int, seed: int = 0, corners=(5, 15)) -> Path:
    """A FeatureCollection of ``n`` generated buildings at ``path`` (each of ``corners``
    corners, uniformly)."""
    ids, rings, heights, levels = _footprints(n, seed, corners)
    feats = [{"type": "Feature", "id": fid,
              "properties": {"building": "yes", "height": f"{h:g} m",
                             "building:levels": str(lv), "name": f"Block {k}"},
              "geometry": {"type": "Polygon", "coordinates": [ring.tolist()]}}
             for k, (fid, ring, h, lv) in enumerate(zip(ids, rings, heights, levels))]
    doc = {"type": "FeatureCollection", "features": feats}
    path.write_text(json.dumps(doc, separators=(",", ":")))
    return path


def write_osm(path: Path, n: int, seed: int = 0, corners=(5, 15)) -> Path:
    """The same city as an OpenStreetMap XML extract (closed ways tagged building=yes)."""
    _, rings, heights, levels = _footprints(n, seed, corners)
    node = 1
    with open(path, "w") as f:
        f.write("<?xml version='1.0' encoding='UTF-8'?>\n<osm version='0.6'>\n")
        ways = []
        for ring in rings:
            refs = []
            for lon, lat in ring[:-1]:
                f.write(f"<node id='{node}' version='1' lat='{lat:.7f}' lon='{lon:.7f}'/>\n")
                refs.append(node)
                node += 1
            ways.append(refs + refs[:1])
        for k, refs in enumerate(ways):
            f.write(f"<way id='{1000 + k}' version='1'>")
            f.write("".join(f"<nd ref='{r}'/>" for r in refs))
            f.write(f"<tag k='building' v='yes'/><tag k='height' v='{heights[k]:g} m'/>"
                    f"<tag k='building:levels' v='{levels[k]}'/>"
                    f"<tag k='name' v='Block {k}'/></way>\n")
        f.write("</osm>\n")
    return path


def _to_pbf(source: Path, target: Path) -> None:
    import osmium

    writer = osmium.SimpleWriter(str(target))
    try:
        for obj in osmium.FileProcessor(str(source)):
            writer.add(obj)
    finally:
        writer.close()


def _lonlat(x: float, y: float) -> dict:
    """The point ``x`` east and ``y`` north of :data:`ORIGIN` [m], as a config gives it."""
    m_per_deg_lon = M_PER_DEG_LAT * np.cos(np.radians(ORIGIN[1]))
    return {"lon": round(float(ORIGIN[0] + x / m_per_deg_lon), 7),
            "lat": round(float(ORIGIN[1] + y / M_PER_DEG_LAT), 7)}


def write_config(folder: Path, city: dict, limit: str | None, altitude: str = "25 m",
                 buildings: int = 1) -> Path:
    """A plan config over the generated city of ``buildings`` footprints (the drone, across
    five by three grid steps, between footprints)."""
    import yaml

    side = int(np.ceil(np.sqrt(buildings)))
    mid = (side // 2 + 0.5 - side / 2) * SPACING  # between the centres (j - side / 2) SPACING
    planner: dict = {"algorithm": "visibility"}
    if limit is not None:
        planner["memory_limit"] = limit
    data = {
        "aircraft": str(ROOT / "configs" / "aircraft" / "drone.yaml"),
        "costs": {"time": "5 USD/h", "electricity": "0.2 USD/kWh", "fuel": 0},
        # Ends half a grid step off the footprints' centres: always between footprints.
        "mission": {"start": _lonlat(mid, mid), "goal": _lonlat(mid + 5 * SPACING,
                                                                mid + 3 * SPACING),
                    "altitude": altitude, "initial_mass": "25 kg", "initial_soc": 1.0},
        "city": {**city, "origin": {"lon": ORIGIN[0], "lat": ORIGIN[1]}},
        "planner": planner,
    }
    path = folder / "city.yaml"
    path.write_text(yaml.safe_dump(data))
    return path


def _rss_now() -> float:
    with open("/proc/self/status") as f:
        for line in f:
            if line.startswith("VmRSS:"):
                return float(line.split()[1]) * 1024.0
    return float("nan")


def _rss_max() -> float:
    """The process's peak resident set so far (``VmHWM``). Not ``ru_maxrss``: across fork and
    exec that keeps the parent's peak (the generator's, here)."""
    with open("/proc/self/status") as f:
        for line in f:
            if line.startswith("VmHWM:"):
                return float(line.split()[1]) * 1024.0
    return float("nan")


def child(config: Path, trace: bool) -> dict:
    """Read (and merge) the city of ``config`` in this process; what it cost."""
    import tracemalloc

    import pyproj  # noqa: F401
    import scipy.sparse.csgraph  # noqa: F401  (the merge's and the planners': not the city's)
    import shapely  # noqa: F401

    sys.path.insert(0, str(ROOT))
    from docopt_cli.config import ConfigError, load_config
    from docopt_cli.config.plan import PlanConfig  # noqa: F401  (imported before the baseline)
    from docopt_cli.geo import build
    from docopt_cli.geo.memory import MemoryLimitError, count_geojson, reading_bytes

    out: dict = {}
    import yaml

    raw = yaml.safe_load(config.read_text())
    files = [(k, config.parent / raw["city"][k], "osm" if k == "osm" else "geojson")
             for k in ("buildings", "osm", "no_fly_zones") if k in raw["city"]]
    out["estimate"] = reading_bytes(files)[0]
    out["file_bytes"] = sum(f.stat().st_size for _, f, _ in files)
    if files[0][2] == "geojson":
        c = count_geojson(files[0][1])
        out["counted"] = [c.size, c.brackets, c.features, c.width]
    out["baseline_rss"] = _rss_now()
    if trace:
        tracemalloc.start()
    t0 = time.perf_counter()
    try:
        cfg = load_config(config)
    except MemoryLimitError as exc:
        out["refused"] = str(exc)
        out["read_max_rss"] = _rss_max()
        return out
    except ConfigError as exc:
        out["error"] = str(exc)
        return out
    out["read_s"] = time.perf_counter() - t0
    if trace:
        out["read_traced_peak"] = tracemalloc.get_traced_memory()[1]
        tracemalloc.stop()
    out["read_max_rss"] = _rss_max()
    out["after_read_rss"] = _rss_now()
    out["positions"] = int(sum(len(np.asarray(p.exterior.coords)) for p in
                               cfg.core_city().shapes))
    city = cfg.core_city()
    out["buildings"] = len(city.shapes)
    t0 = time.perf_counter()
    blocking = city.blocking(float(cfg.mission.altitude or 0.0))
    out["merge_s"] = time.perf_counter() - t0
    out["merge_max_rss"] = _rss_max()
    out["blocking"] = len(blocking)
    del build
    return out


def _mb(x: float) -> str:
    return f"{x / 1e6:,.0f}"


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sizes", default="10000,30000,90000")
    ap.add_argument("--limit", default=None, help='planner.memory_limit, e.g. "300 MB"')
    ap.add_argument("--trace", action="store_true")
    ap.add_argument("--osm", action="store_true")
    ap.add_argument("--pbf", action="store_true", help="with --osm: convert it to .osm.pbf")
    ap.add_argument("--corners", default="5,15", help="corners of a footprint, lo,hi")
    ap.add_argument("--raw", action="store_true", help="also print each child's JSON")
    ap.add_argument("--altitude", default="25 m", help="flight altitude (heights are 6-60 m)")
    ap.add_argument("--child", nargs=1, help=argparse.SUPPRESS)
    args = ap.parse_args(argv)
    if args.child:
        print(json.dumps(child(Path(args.child[0]), args.trace)))
        return
    print(f"{platform.node()}: {platform.processor() or platform.machine()}, "
          f"{os.cpu_count()} cores, Python {platform.python_version()}, numpy "
          f"{np.__version__}; {time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())}; load "
          f"average {' '.join(open('/proc/loadavg').read().split()[:3])}; limit "
          f"{args.limit or 'default (half the memory available)'}")
    print()
    print("| buildings | corners | file [MB] | estimate [MB] | RSS before [MB] | reading adds "
          "[MB] | merging: peak over before [MB] | estimate / peak | traced peak of reading "
          "[MB] | reading [s] | outcome |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for n in (int(s) for s in args.sizes.split(",")):
        with tempfile.TemporaryDirectory() as tmp:
            folder = Path(tmp)
            corners = tuple(int(c) for c in args.corners.split(","))
            if args.osm:
                write_osm(folder / "city.osm", n, corners=corners)
                city = {"osm": "city.osm"}
                if args.pbf:
                    _to_pbf(folder / "city.osm", folder / "city.osm.pbf")
                    city = {"osm": "city.osm.pbf"}
            else:
                write_geojson(folder / "city.geojson", n, corners=corners)
                city = {"buildings": "city.geojson"}
            config = write_config(folder, city, args.limit, args.altitude, n)
            cmd = [sys.executable, __file__, "--child", str(config)] + \
                (["--trace"] if args.trace else [])
            r = subprocess.run(cmd, capture_output=True, text=True, check=False)
            if r.returncode:
                print(f"| {n:,} | child failed: {r.stderr.strip().splitlines()[-1]} |")
                continue
            o = json.loads(r.stdout)
            if args.raw:
                print(json.dumps({"n": n, "corners": corners, **o}))
            head = (f"| {n:,} | {corners[0]}-{corners[1]} | {o['file_bytes'] / 1e6:,.1f} | "
                    f"{_mb(o['estimate'])} | {_mb(o['baseline_rss'])} | ")
            if "read_s" not in o:
                outcome = ("refused before reading: " + o["refused"]) if "refused" in o \
                    else o.get("error", "?")
                print(head + f"{_mb(o['read_max_rss'] - o['baseline_rss'])} | | | | | "
                      f"{outcome} |", flush=True)
                continue
            merged = o["merge_max_rss"] - o["baseline_rss"]
            traced = _mb(o["read_traced_peak"]) if "read_traced_peak" in o else ""
            print(head + f"{_mb(o['read_max_rss'] - o['baseline_rss'])} | {_mb(merged)} | "
                  f"{o['estimate'] / merged:.2f} | {traced} | {o['read_s']:.1f} | read; "
                  f"{o['blocking']:,} blocking polygons |", flush=True)


if __name__ == "__main__":
    main()
