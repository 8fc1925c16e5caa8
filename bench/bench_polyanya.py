"""Polyanya on a navigation mesh over the whole Monaco extract, against the visibility-graph
planner: the same city and routes as bench_geo.py (the extract's footprints merged into
blocking polygons at 30 m, centre diagonals of growing boxes, and the footprints' bounding box
corner to corner, ends moved out of buildings along the diagonal).

The mesh is built once (timed: triangulation, adjacency, corners, pockets, point location, the
search's table); each route is then planned on it (wall and CPU time, nodes expanded), and the
short routes also by polygon_visibility_path to check that the lengths agree. Wall times on a
shared machine vary: the load average is printed before and after. Run by hand (it reads
../shared/data, which a clone does not have):

    python bench/bench_polyanya.py [--pickle blocking.pkl] [--visibility-all] [--repeat 2]

``--pickle`` loads the blocking polygons from a pickled Polygons instead of the extract (fast,
for experiments); ``--visibility-all`` runs the visibility planner on every route (the long ones
take minutes).
"""

import argparse
import os
import pickle
import platform
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from docopt_cli.planning.polyanya import NavMesh, polyanya_path  # noqa: E402
from docopt_cli.planning.polygon_visibility import polygon_visibility_path  # noqa: E402

SOURCE = ROOT.parent / "shared" / "data" / "monaco-2016.osm.pbf"

#: Lengths from polygon_visibility_path for these routes (as given with the task) [m].
VISIBILITY_LENGTHS = {"centre diagonal 1.1 km": 1125.248573627109,
                      "centre diagonal 2.2 km": 2266.526294665391,
                      "corner to corner (NW -> SE)": 12980.303414811917}


def load_blocking(altitude, clearance, default_height):
    from docopt_cli.geo.load import footprints
    from docopt_cli.geo.osm import read_osm_buildings
    from docopt_cli.geo.projection import LocalFrame
    from docopt_cli.planning.city import City
    from docopt_cli.planning.polygon_city import PolygonCity

    feats = read_osm_buildings(SOURCE)
    allc = np.concatenate(feats.rings)
    lo, hi = allc.min(axis=0), allc.max(axis=0)
    frame = LocalFrame(*(0.5 * (lo + hi)))
    polys, heights, names, _ = footprints(feats, frame, what="osm",
                                          default_height=default_height)
    city = PolygonCity(np.array(polys + [None], dtype=object)[:-1], np.zeros(len(polys)),
                       heights, tuple(names), ("building",) * len(polys),
                       City(*(np.empty(0),) * 4), frame)
    return city.blocking(altitude, clearance)


def routes_of(obstacles):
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
        # Ends inside a footprint move along the diagonal until they are out (by 1 m steps),
        # as bench_geo.py does.
        u = (g - s) / np.hypot(*(g - s))
        while obstacles.contains(s)[0]:
            s = s - u
        while obstacles.contains(g)[0]:
            g = g + u
        out[label] = (s, g)
    return out


def loadavg():
    try:
        return open("/proc/loadavg").read().split()[:3]
    except OSError:
        return ["?"]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--pickle", type=Path, help="pickled Polygons (the blocking polygons)")
    ap.add_argument("--altitude", type=float, default=30.0)
    ap.add_argument("--clearance", type=float, default=0.0)
    ap.add_argument("--default-height", type=float, default=40.0)
    ap.add_argument("--visibility-all", action="store_true")
    ap.add_argument("--time-limit", type=float, default=900.0)
    ap.add_argument("--repeat", type=int, default=1, help="plan each route this many times")
    args = ap.parse_args()

    print(f"{time.strftime('%Y-%m-%d %H:%M')}, {os.cpu_count()} cores, Python "
          f"{sys.version.split()[0]}, {platform.processor() or platform.machine()}; "
          f"load average {' '.join(loadavg())}")
    t0 = time.perf_counter()
    if args.pickle:
        with open(args.pickle, "rb") as fh:
            obstacles = pickle.load(fh)
    else:
        obstacles = load_blocking(args.altitude, args.clearance, args.default_height)
    print(f"blocking polygons: {len(obstacles)}, {len(obstacles.vertices)} vertices "
          f"({time.perf_counter() - t0:.1f} s to load and merge)")

    t0, c0 = time.perf_counter(), time.process_time()
    mesh = NavMesh(obstacles)
    build, build_cpu = time.perf_counter() - t0, time.process_time() - c0
    print(f"mesh: {len(mesh)} triangles, {len(mesh.vertices)} vertices, "
          f"{int(mesh.corner.sum())} corners, {int((mesh.pocket_exit >= 0).sum())} triangles in "
          f"pockets, {mesh.flips} slivers flipped, box {np.round(mesh.box).tolist()}; built in "
          f"{build:.2f} s wall, {build_cpu:.2f} s CPU")

    print(f"\n{'route':<30} {'straight':>9} {'polyanya':>20} {'s wall':>7} {'s CPU':>6} "
          f"{'expanded':>9} {'visibility':>20} {'s wall':>7}  agree")
    for label, (s, g) in routes_of(obstacles).items():
        walls, cpus = [], []
        for _ in range(max(args.repeat, 1)):
            t1, c1 = time.perf_counter(), time.process_time()
            found = polyanya_path(s, g, obstacles, mesh=mesh)
            walls.append(time.perf_counter() - t1)
            cpus.append(time.process_time() - c1)
        straight = float(np.hypot(*(g - s)))
        row = (f"{label:<30} {straight:9.1f} {found.length:20.12f} {min(walls):7.2f} "
               f"{min(cpus):6.2f} {found.tree_size:9d}")
        if not found.success:
            row += f"  ({found.message})"
        short = label in ("centre diagonal 1.1 km", "centre diagonal 2.2 km")
        if short or args.visibility_all:
            t1 = time.perf_counter()
            vis = polygon_visibility_path(s, g, obstacles, time_limit=args.time_limit)
            dt = time.perf_counter() - t1
            agree = abs(vis.length - found.length) <= 1e-9 * found.length
            row += f" {vis.length:20.12f} {dt:7.2f}  {'yes' if agree else 'NO'}"
        elif label in VISIBILITY_LENGTHS:
            ref = VISIBILITY_LENGTHS[label]
            agree = abs(ref - found.length) <= 1e-9 * found.length
            row += f" {ref:20.12f} {'(given)':>7}  {'yes' if agree else 'NO'}"
        print(row, flush=True)
    print(f"\nload average {' '.join(loadavg())}")


if __name__ == "__main__":
    main()
