"""The exact planner on a real city: the whole Monaco extract (../shared/data/monaco-2016.osm.pbf,
about 23,000 OpenStreetMap footprints without heights, all given the default height), from one
corner of the footprints' bounding box to the other (and, for scale, across the centre).

Loading (reading the extract, projecting, heights), merging (clearance buffer, union, holes
filled: the blocking polygons) and planning are timed apart (wall time); memory is the
process's maximum resident set (ru_maxrss) after each phase, and with --trace Python's traced
peak of the phase (tracemalloc, which slows the phases down). Besides the corner-to-corner
routes (diagonals of the footprints' bounding box, 12.9 km), diagonals of growing boxes about the
frame's centre show how planning time grows with the route. Run by hand (it reads
../shared/data, which a clone does not have):

    python bench/bench_geo.py [--time-limit 600] [--clearance 0] [--trace]
"""

import argparse
import os
import platform
import resource
import sys
import time
import tracemalloc
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from docopt_cli.geo.load import footprints  # noqa: E402
from docopt_cli.geo.osm import read_osm_buildings  # noqa: E402
from docopt_cli.geo.projection import LocalFrame  # noqa: E402
from docopt_cli.planning.city import City  # noqa: E402
from docopt_cli.planning.polygon_city import PolygonCity  # noqa: E402
from docopt_cli.planning.polygon_visibility import polygon_visibility_path  # noqa: E402

SOURCE = ROOT.parent / "shared" / "data" / "monaco-2016.osm.pbf"


def rss_mb():
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0


TRACE = False


def phase(name, fn):
    if TRACE:
        tracemalloc.start()
    t0 = time.perf_counter()
    out = fn()
    dt = time.perf_counter() - t0
    traced = ""
    if TRACE:
        _, peak = tracemalloc.get_traced_memory()
        tracemalloc.stop()
        traced = f"   traced peak {peak / 2**20:7.1f} MiB"
    print(f"{name:<40} {dt:8.2f} s{traced}   max RSS {rss_mb():7.1f} MiB", flush=True)
    return out, dt


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--time-limit", type=float, default=600.0)
    ap.add_argument("--clearance", type=float, default=0.0)
    ap.add_argument("--altitude", type=float, default=30.0)
    ap.add_argument("--default-height", type=float, default=40.0)
    ap.add_argument("--trace", action="store_true")
    args = ap.parse_args()
    global TRACE
    TRACE = args.trace

    def load():
        feats = read_osm_buildings(SOURCE)
        allc = np.concatenate(feats.rings)
        lo, hi = allc.min(axis=0), allc.max(axis=0)
        frame = LocalFrame(*(0.5 * (lo + hi)))
        polys, heights, names, notes = footprints(feats, frame, what="osm",
                                                  default_height=args.default_height)
        city = PolygonCity(np.array(polys + [None], dtype=object)[:-1], np.zeros(len(polys)),
                           heights, tuple(names), ("building",) * len(polys),
                           City(*(np.empty(0),) * 4), frame)
        return city, len(feats.ids), notes

    print(f"{time.strftime('%Y-%m-%d %H:%M')}, {os.cpu_count()} cores, Python "
          f"{sys.version.split()[0]}, {platform.processor() or platform.machine()}")
    (city, n_feats, notes), _t_load = phase("load (read, project, heights)", load)
    obstacles, _t_merge = phase("merge (buffer, union, fill)",
                               lambda: city.blocking(args.altitude, args.clearance))
    b = obstacles.bounds()
    lo, hi = b[:, :2].min(axis=0), b[:, 2:].max(axis=0)
    print(f"{n_feats} footprints -> {len(obstacles)} blocking polygons, "
          f"{len(obstacles.vertices)} vertices ({int(obstacles.convex.sum())} convex); "
          f"area {hi[0] - lo[0]:.0f} m x {hi[1] - lo[1]:.0f} m; {notes[-1] if notes else ''}")
    routes = {}
    for half in (500.0, 1000.0, 2000.0, 3000.0):
        routes[f"centre diagonal {2.236 * half / 1000:.1f} km"] = (
            np.array([-half, -0.5 * half]), np.array([half, 0.5 * half]))
    routes["corner to corner (SW -> NE)"] = (lo - 1.0, hi + 1.0)
    routes["corner to corner (NW -> SE)"] = (np.array([lo[0] - 1, hi[1] + 1]),
                                             np.array([hi[0] + 1, lo[1] - 1]))
    for label, (s, g) in routes.items():
        # Ends inside a footprint move along the diagonal until they are out (by 1 m steps).
        u = (g - s) / np.hypot(*(g - s))
        while obstacles.contains(s)[0]:
            s = s - u
        while obstacles.contains(g)[0]:
            g = g + u
        result, _t_plan = phase(f"plan {label}",
                               lambda: polygon_visibility_path(s, g, obstacles,
                                                               time_limit=args.time_limit))
        straight = float(np.hypot(*(g - s)))
        print(f"  {result.message}; straight {straight:.1f} m, path "
              f"{result.length:.1f} m ({(result.length / straight - 1) * 100:.3f} % longer)"
              if result.success else f"  {result.message}")


if __name__ == "__main__":
    main()
