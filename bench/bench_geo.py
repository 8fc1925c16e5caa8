"""The exact planner on a real city: the whole Monaco extract (../shared/data/monaco-2016.osm.pbf,
about 23,000 OpenStreetMap footprints without heights, all given the default height), from one
corner of the footprints' bounding box to the other (and, for scale, across the centre).

Phases, timed apart (wall time):

- load: read the extract, project, heights;
- merge: clearance buffer, union, holes filled (the blocking polygons);
- plan, as ``doc-aero plan`` does (``exact_path``): for each route, the navigation mesh of its
  ellipse in the route's frame (``route_mesh``; timed apart) and Polyanya's search on it (with
  any wider mesh the search needed); with ``--visibility``, the visibility-graph planner
  (``polygon_visibility_path``, which ``plan`` runs for a directed cost) side by side, to check
  that the lengths agree;
- with ``--whole``, one mesh of the whole city built once and every route searched on it.

A warm-up query first loads the compiled search kernel when numba is installed (the ``fast``
extra), so that its one-off compile is not charged to a route.
Memory is the process's maximum resident set (ru_maxrss) after each phase, and with --trace
Python's traced peak of the phase (tracemalloc, which slows the phases down). Besides the
corner-to-corner routes (diagonals of the footprints' bounding box, 12.9 km), diagonals of
growing boxes about the frame's centre show how planning time grows with the route. Ends inside
a footprint move out along the diagonal by 1 m steps. Wall times on a shared machine vary: the
load average is printed before and after. Run by hand (it reads ../shared/data, which a clone
does not have):

    python bench/bench_geo.py [--visibility short|all] [--repeat 3] [--trace]
"""

import argparse
import os
import platform
import re
import resource
import sys
import time
import tracemalloc
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from docopt_cli.planning.exact import exact_path  # noqa: E402
from docopt_cli.planning.exact import mesh as route_mesh  # noqa: E402
from docopt_cli.planning.exact.polyanya import NavMesh  # noqa: E402
from docopt_cli.planning.exact.polygons_wind import polygon_visibility_path  # noqa: E402

SOURCE = ROOT.parent / "shared" / "data" / "monaco-2016.osm.pbf"
SHORT = ("centre diagonal 1.1 km", "centre diagonal 2.2 km")


def rss_mb():
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0


def loadavg():
    try:
        return " ".join(open("/proc/loadavg").read().split()[:3])
    except OSError:
        return "?"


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


def load_city(default_height):
    """``(city, footprints, notes)``: the extract as a PolygonCity in a frame at its centre."""
    from docopt_cli.geo.load import footprints
    from docopt_cli.geo.osm import read_osm_buildings
    from docopt_cli.geo.projection import LocalFrame
    from docopt_cli.planning.cities import City, PolygonCity

    feats = read_osm_buildings(SOURCE)
    allc = np.concatenate(feats.rings)
    lo, hi = allc.min(axis=0), allc.max(axis=0)
    frame = LocalFrame(*(0.5 * (lo + hi)))
    polys, heights, names, notes = footprints(feats, frame, what="osm",
                                              default_height=default_height)
    city = PolygonCity(np.array(polys + [None], dtype=object)[:-1], np.zeros(len(polys)),
                       heights, tuple(names), ("building",) * len(polys),
                       City(*(np.empty(0),) * 4), frame)
    return city, len(feats.ids), notes


def routes_of(obstacles):
    """The benchmark's routes among these blocking polygons: ``{label: (start, goal)}``."""
    b = obstacles.bounds()
    lo, hi = b[:, :2].min(axis=0), b[:, 2:].max(axis=0)
    routes = {}
    for half in (500.0, 1000.0, 2000.0, 3000.0):
        routes[f"centre diagonal {2.236 * half / 1000:.1f} km"] = (
            np.array([-half, -0.5 * half]), np.array([half, 0.5 * half]))
    routes["corner to corner (SW -> NE)"] = (lo - 1.0, hi + 1.0)
    routes["corner to corner (NW -> SE)"] = (np.array([lo[0] - 1, hi[1] + 1]),
                                             np.array([hi[0] + 1, lo[1] - 1]))
    out = {}
    for label, (s, g) in routes.items():
        u = (g - s) / np.hypot(*(g - s))
        while obstacles.contains(s)[0]:
            s = s - u
        while obstacles.contains(g)[0]:
            g = g + u
        out[label] = (s, g)
    return out


def warm_up(obstacles, routes):
    """Load the compiled search kernel (if numba is installed) before timing: its one-off
    compile (or load from numba's cache) is not a planning cost of any route."""
    t0 = time.perf_counter()
    exact_path(*routes["centre diagonal 1.1 km"], obstacles)
    route_mesh.forget_frames()
    print(f"warm-up query (kernel compile or cache load): {time.perf_counter() - t0:.2f} s")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--time-limit", type=float, default=900.0,
                    help="of the visibility-graph planner [s]")
    ap.add_argument("--clearance", type=float, default=0.0)
    ap.add_argument("--altitude", type=float, default=30.0)
    ap.add_argument("--default-height", type=float, default=40.0)
    ap.add_argument("--visibility", choices=("none", "short", "all"), default="short",
                    help="routes also planned by the visibility-graph planner (the long ones "
                         "take minutes)")
    ap.add_argument("--repeat", type=int, default=1, help="plan each route this many times "
                                                          "(the fastest is shown)")
    ap.add_argument("--whole", action="store_true",
                    help="also plan every route on one mesh of the whole city, built once")
    ap.add_argument("--kernel", choices=("auto", "numba", "numpy"), default="auto",
                    help="Polyanya's search kernel (polyanya.KERNEL)")
    ap.add_argument("--trace", action="store_true")
    args = ap.parse_args()
    from docopt_cli.planning.exact import polyanya

    polyanya.KERNEL = args.kernel
    global TRACE
    TRACE = args.trace

    print(f"{time.strftime('%Y-%m-%d %H:%M')}, {os.cpu_count()} cores, Python "
          f"{sys.version.split()[0]}, {platform.processor() or platform.machine()}, numpy "
          f"{np.__version__}; kernel {args.kernel} (numba "
          f"{'installed' if polyanya.numba_available() else 'absent'}); load average "
          f"{loadavg()}")
    (city, n_feats, notes), _ = phase("load (read, project, heights)",
                                      lambda: load_city(args.default_height))
    obstacles, _ = phase("merge (buffer, union, fill)",
                         lambda: city.blocking(args.altitude, args.clearance))
    b = obstacles.bounds()
    lo, hi = b[:, :2].min(axis=0), b[:, 2:].max(axis=0)
    print(f"{n_feats} footprints -> {len(obstacles)} blocking polygons, "
          f"{len(obstacles.vertices)} vertices ({int(obstacles.convex.sum())} convex); "
          f"area {hi[0] - lo[0]:.0f} m x {hi[1] - lo[1]:.0f} m; {notes[-1] if notes else ''}")
    routes = routes_of(obstacles)
    warm_up(obstacles, routes)

    # What plan runs: each route on a mesh of its own ellipse (route_mesh_path); the first
    # mesh is timed apart (``mesh``), then the search (``search``: with any wider mesh the
    # search needed, counted in ``meshes``).
    print(f"\nplanning as `plan` does: a mesh of each route's ellipse, then the search "
          f"(fastest of {max(args.repeat, 1)})")
    print(f"{'route':<30} {'straight':>9} {'exact (Polyanya)':>20} {'mesh s':>7} {'tri':>7} "
          f"{'search s':>8} {'meshes':>6} {'total s':>7} {'expanded':>9} {'visibility graph':>20} "
          f"{'s wall':>7}  agree")
    for label, (s, g) in routes.items():
        builds, searches = [], []
        for _ in range(max(args.repeat, 1)):
            route_mesh.forget_frames()
            t1 = time.perf_counter()
            turned = route_mesh.route_polygons(obstacles, s, g)
            length = float(np.hypot(*(g - s)))
            turned.navigation_mesh = NavMesh(turned, route_mesh.route_box(length))
            t2 = time.perf_counter()
            found = exact_path(s, g, obstacles)
            t3 = time.perf_counter()
            builds.append(t2 - t1)
            searches.append(t3 - t2)
        more = re.search(r"(\d+) mesh(?:es)? built", found.message)
        meshes = 1 + (int(more.group(1)) if more else 0)
        row = (f"{label:<30} {length:9.1f} {found.length:20.12f} {min(builds):7.2f} "
               f"{len(turned.navigation_mesh):7d} {min(searches):8.2f} {meshes:6d} "
               f"{min(b + q for b, q in zip(builds, searches)):7.2f} {found.tree_size:9d}")
        if not found.success:
            row += f"  ({found.message})"
        if args.visibility == "all" or (args.visibility == "short" and label in SHORT):
            t1 = time.perf_counter()
            vis = polygon_visibility_path(s, g, obstacles, time_limit=args.time_limit)
            dt = time.perf_counter() - t1
            agree = vis.success and abs(vis.length - found.length) <= 1e-9 * found.length
            row += f" {vis.length:20.12f} {dt:7.2f}  {'yes' if agree else 'NO'}"
        print(row, flush=True)
    print(f"after the routes: max RSS {rss_mb():.1f} MiB")

    if args.whole:
        # One mesh of the whole city, built once, then every route on it (for many queries
        # in one city; the box of the polygons and every route's ends, padded).
        from docopt_cli.planning.exact.polyanya import default_box

        ends = np.array([p for pair in routes.values() for p in pair])
        mesh, _ = phase("\nmesh of the whole city", lambda: NavMesh(obstacles, default_box(
            obstacles, *ends)))
        obstacles.navigation_mesh = mesh
        print(f"  {len(mesh)} triangles, {len(mesh.vertices)} vertices, "
              f"{int(mesh.corner.sum())} corners")
        print(f"{'route':<30} {'search s':>8} {'expanded':>9}  same length")
        for label, (s, g) in routes.items():
            times = []
            for _ in range(max(args.repeat, 1)):
                t1 = time.perf_counter()
                whole = exact_path(s, g, obstacles)
                times.append(time.perf_counter() - t1)
            print(f"{label:<30} {min(times):8.2f} {whole.tree_size:9d}  "
                  f"{'yes' if whole.success and 'of the route' not in whole.message else 'NO'}"
                  f" ({whole.length!r})", flush=True)
    print(f"\nmax RSS {rss_mb():.1f} MiB; load average {loadavg()}")


if __name__ == "__main__":
    main()
