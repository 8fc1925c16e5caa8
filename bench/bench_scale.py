"""Scale benchmark (issue 11): seeded random cities at the paper's density (500 buildings per
50 km^2, radius 20-80 m, height 200-400 m, flight at 300 m) and at four times it, from
10 km x 5 km to 100 km x 100 km, crossed corner to corner.

For each city: the exact planner's wall time (the walled-in test and the search, as
``plan_route`` runs them; city generation and scipy's first imports excluded, the imports
reported apart) and the peak resident memory of its
process (each exact run in a fresh process, so the figure is that run's own, Python and
numpy included); then the sampling planners with a time budget (informed RRT* with
shortcutting, its first path from the informed batch roadmap and from RRT-Connect, plain
RRT*; the compiled segment test loaded before each timed call, as ``rrt_star`` does before
its clock starts) and, when installed (``pip install '.[bench]'``), OMPL's RRT*,
InformedRRT* and BIT* on the same city and budget, each as the excess of its path over the
exact one and its wall time.

Run by hand: ``python bench/bench_scale.py [--seeds 1] [--budget 1] [--cities 0,1,2]
[--no-ompl]``. Prints Markdown tables for docs/performance.md.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import platform
import statistics
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "bench"))

# (label, buildings, extent [m])
CITIES = [
    ("10 x 5 km", 500, (10_000.0, 5_000.0)),
    ("10 x 5 km, 4x dense", 2_000, (10_000.0, 5_000.0)),
    ("20 x 20 km, 4x dense", 16_000, (20_000.0, 20_000.0)),
    ("50 x 50 km", 25_000, (50_000.0, 50_000.0)),
    ("100 x 100 km", 100_000, (100_000.0, 100_000.0)),
    ("100 x 100 km, 4x dense", 400_000, (100_000.0, 100_000.0)),
]
ALTITUDE = 300.0


def build(buildings, extent, seed):
    """The city, its blocking disks, and corner-to-corner end points outside every disk: from
    200 m inside the top-left corner to 200 m inside the bottom-right one (the paper's
    diagonal); an end inside a building moves along the diagonal, 5 m at a time, until it is
    free."""
    from docopt_cli.planning.cities import blocking_disks, containing_disk, random_city

    city = random_city(buildings, extent, (20.0, 80.0), (200.0, 400.0),
                       np.random.default_rng(seed))
    disks = blocking_disks(city, ALTITUDE)
    ends = []
    w, d = extent
    for corner, other in (((200.0, d - 200.0), (w, 0.0)), ((w - 200.0, 200.0), (0.0, d))):
        p = np.array(corner)
        u = np.array(other) - p
        u /= math.hypot(*u)
        while containing_disk(disks, p) is not None or (
                np.abs(np.hypot(*(disks.centers - p).T) - disks.radii) < 1.0).any():
            p = p + 5.0 * u
        ends.append(p)
    return city, disks, ends[0], ends[1]


def exact_child(buildings, width, depth, seed):
    """One exact run in this (fresh) process: prints a JSON line."""
    import resource

    from docopt_cli.planning.exact import visibility_path
    from docopt_cli.planning.exact.disks import separated

    _city, disks, s, g = build(buildings, (width, depth), seed)
    # scipy's sparse-graph and spatial modules, imported on first use, are a fresh process's
    # start-up (about 0.7 s here), not planning: imported before timing, reported apart.
    t_import = time.perf_counter()
    import scipy.sparse.csgraph
    import scipy.spatial  # noqa: F401

    imports = time.perf_counter() - t_import
    t0 = time.perf_counter()
    walled = separated(s, g, disks)
    r = visibility_path(s, g, disks, check_separation=False)
    elapsed = time.perf_counter() - t0
    rss = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0  # kB -> MB on Linux
    print(json.dumps(dict(time=elapsed, imports=imports, rss_mb=rss,
                          success=r.success and not walled,
                          length=r.optimal_length, considered=r.obstacles_considered,
                          blocking=len(disks), straight=math.hypot(*(g - s)),
                          message=r.message)))


def run_exact(buildings, extent, seed):
    out = subprocess.run([sys.executable, __file__, "--exact-child", str(buildings),
                          str(extent[0]), str(extent[1]), str(seed)], capture_output=True,
                         text=True, check=True, cwd=ROOT)
    return json.loads(out.stdout.strip().splitlines()[-1])


def run_ours(disks, city, s, g, seed, budget, informed, first_path="roadmap"):
    from docopt_cli.planning.cities import planning_area
    from docopt_cli.planning.sampling.rrt import rrt_star

    area = planning_area(city, s, g, disks)
    # Start-up, before the planner's clock as in rrt_star: the compiled segment test loaded
    # (numba imported: about 0.5 s in a fresh process, once).
    disks.preload()
    t0 = time.perf_counter()
    r = rrt_star(s, g, disks, area, samples=10 ** 7, time_limit=budget, informed=informed,
                 do_shortcut=informed, sampling="gaussian" if informed else "uniform",
                 rng=np.random.default_rng(seed), first_path=first_path)
    elapsed = time.perf_counter() - t0
    return (r.length if r.success else None), elapsed, r.samples


def summarize(ratios, times):
    ok = [r for r in ratios if r is not None]
    rate = f"{len(ok)}/{len(ratios)}"
    t = f"{statistics.median(times):.2f} (max {max(times):.2f})"
    if not ok:
        return f"none ({rate})", t
    worst = max(ok)
    return (f"{(statistics.median(ok) - 1) * 100:.3f} % (worst {(worst - 1) * 100:.3f} %, "
            f"{rate})", t)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--seeds", type=int, default=1)
    ap.add_argument("--budget", type=float, default=1.0)
    ap.add_argument("--cities", default=",".join(str(k) for k in range(len(CITIES))))
    ap.add_argument("--no-ompl", action="store_true")
    ap.add_argument("--no-sampling", action="store_true")
    ap.add_argument("--exact-child", nargs=4)
    args = ap.parse_args()
    if args.exact_child:
        n, w, d, seed = args.exact_child
        exact_child(int(n), float(w), float(d), int(seed))
        return
    ompl = None
    if not args.no_ompl:
        from bench_plan import ompl_planners

        ompl = ompl_planners()
    print(f"Machine: {platform.processor() or platform.machine()}, {os.cpu_count()} cores, "
          f"Python {platform.python_version()}, numpy {np.__version__}, "
          f"{time.strftime('%Y-%m-%d')}; seeds: {args.seeds}; budget {args.budget:g} s; "
          f"OMPL: {'yes' if ompl else 'not installed'}")
    print()
    print("| city | buildings (blocking) | exact: time [s] | scipy imports [s] | "
          "exact: peak memory [MB] | disks considered | exact length [km] (straight) |")
    print("|---|---|---|---|---|---|---|")
    sampling_rows = []
    for k in (int(x) for x in args.cities.split(",")):
        label, buildings, extent = CITIES[k]
        exact = [run_exact(buildings, extent, seed) for seed in range(1, args.seeds + 1)]
        e0 = exact[0]
        print(f"| {label} | {buildings:,} ({e0['blocking']:,}) | "
              f"{statistics.median(e['time'] for e in exact):.2f} (max "
              f"{max(e['time'] for e in exact):.2f}) | "
              f"{statistics.median(e['imports'] for e in exact):.2f} | "
              f"{max(e['rss_mb'] for e in exact):.0f} | "
              f"{statistics.median(e['considered'] for e in exact):.0f} | "
              f"{e0['length'] / 1000:.3f} ({e0['straight'] / 1000:.3f}) |", flush=True)
        if args.no_sampling:
            continue
        rows = {}
        runs = [build(buildings, extent, seed) for seed in range(1, args.seeds + 1)]

        def add(name, fn):
            ratios, times = [], []
            for seed, ((city, disks, s, g), e) in enumerate(zip(runs, exact), start=1):
                length, elapsed = fn(seed, city, disks, s, g)
                ratios.append(None if length is None else length / e["length"])
                times.append(elapsed)
            rows[name] = (ratios, times)

        b = args.budget
        add(f"informed_rrt_star + shortcut, {b:g} s", lambda seed, city, disks, s, g:
            run_ours(disks, city, s, g, seed, b, True)[:2])
        add(f"informed_rrt_star + shortcut, RRT-Connect first path, {b:g} s",
            lambda seed, city, disks, s, g:
            run_ours(disks, city, s, g, seed, b, True, "connect")[:2])
        add(f"rrt_star (uniform), {b:g} s", lambda seed, city, disks, s, g:
            run_ours(disks, city, s, g, seed, b, False)[:2])
        if ompl:
            from bench_plan import run_ompl

            from docopt_cli.planning.cities import planning_area

            ob, og = ompl
            for name in ("RRTstar", "InformedRRTstar", "BITstar"):
                def fn(seed, city, disks, s, g, name=name):
                    t0 = time.perf_counter()
                    length, _ = run_ompl(ob, og, name, disks, planning_area(city, s, g, disks),
                                         b, start=s, goal=g)
                    return length, time.perf_counter() - t0
                add(f"OMPL {name}, {b:g} s", fn)
        sampling_rows.append((label, rows))
    for label, rows in sampling_rows:
        print()
        print(f"Sampling planners, {label}:")
        print()
        print("| planner | excess over the exact path (median, worst, found) | "
              "wall time [s] (median, max) |")
        print("|---|---|---|")
        for name, (ratios, times) in rows.items():
            excess, t = summarize(ratios, times)
            print(f"| {name} | {excess} | {t} |")


if __name__ == "__main__":
    main()
