"""Benchmark of the compiled tangent-graph A* (docopt_cli/planning/exact/tangent.py and its
kernels, _tangent_numba.py) on the scale benchmark's seeded random cities
(bench/bench_scale.py's ``build``), corner to corner.

Each city runs in a fresh process: the city is generated (not timed), then the process loads
numba's compiled kernel from its on-disk cache (timed apart: a first query on a one-disk
problem; the one-off compilation happens before, in this parent process), then plans once
(timed: the grid of the city's disks and the search, ``tangent_search``). Printed per city: the
load time, the planning time, their sum (the figure of a fresh process), the time of
``tangent_path`` on a fresh copy of the disks (grid, search, and the PlanResult's waypoints with
the arcs sampled, which builds the city's k-d tree), the peak resident memory of the
process (Python, numpy, numba and the city included) and its growth during planning, the nodes
expanded and pushed, the circles whose tangents were generated and the disks their scans met,
the exact segment tests and the tangents certified blocked without one, the exact length and
whether it equals the reference (``visibility_path``'s length, seed 0) to 1e-9.

Run by hand: ``python bench/bench_tangent.py [--cities 0,1,2] [--repeat 1]``.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import platform
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "bench"))

# (label, buildings, extent [m], reference length [m] of visibility_path, seed 0)
CITIES = [
    ("20 x 20 km, 4x dense", 16_000, (20_000.0, 20_000.0), 27600.302432500954),
    ("100 x 100 km", 100_000, (100_000.0, 100_000.0), 140878.73388138038),
    ("100 x 100 km, 4x dense", 400_000, (100_000.0, 100_000.0), 141139.76922774705),
]


def _rss_mb() -> float:
    import resource

    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0  # kB on Linux


def child(k: int, repeat: int):
    """One city in this (fresh) process: prints a JSON line."""
    import numpy as np

    t0 = time.perf_counter()
    from docopt_cli.planning.exact import tangent
    from docopt_cli.planning.obstacles.disks import Disks
    t_import = time.perf_counter() - t0

    from bench_scale import build

    label, buildings, extent, reference = CITIES[k]
    _city, disks, s, g = build(buildings, extent, 0)
    # Load the compiled kernel (numba's cache) on a one-disk problem.
    one = Disks(np.array([[0.0, 0.0]]), np.array([1.0]), np.arange(1))
    t0 = time.perf_counter()
    tangent.tangent_search([-3.0, 0.1], [3.0, 0.0], one)
    t_load = time.perf_counter() - t0
    rss_before = _rss_mb()
    times = []
    for _ in range(repeat):  # a fresh copy of the disks each time: the grid is rebuilt
        d = Disks(disks.centers.copy(), disks.radii.copy(), disks.index.copy())
        t0 = time.perf_counter()
        res = tangent.tangent_search(s, g, d)
        times.append(time.perf_counter() - t0)
    # The PlanResult as a planner returns it (waypoints: arcs sampled, refined against the
    # disks near each arc through the city's k-d tree, built here), on a fresh copy.
    d = Disks(disks.centers.copy(), disks.radii.copy(), disks.index.copy())
    t0 = time.perf_counter()
    plan = tangent.tangent_path(s, g, d)
    t_path = time.perf_counter() - t0
    print(json.dumps(dict(
        path_s=t_path, path_ok=bool(plan.success and plan.optimal_length == res.length),
        label=label, buildings=buildings, blocking=len(disks), import_s=t_import,
        load_s=t_load, plan_s=times[0], plan_min_s=min(times), rss_mb=_rss_mb(),
        rss_before_mb=rss_before, expanded=res.expanded, pushed=res.pushed, lists=res.lists,
        scanned=res.scanned,
        tests=res.tests, certified=res.certified, rounds=res.rounds, length=res.length,
        reference=reference, straight=math.hypot(*(g - s)),
        equal=bool(abs(res.length - reference) <= 1e-9 * reference))))


def run_child(k: int, repeat: int):
    out = subprocess.run([sys.executable, __file__, "--child", str(k), "--repeat", str(repeat)],
                         capture_output=True, text=True, check=True, cwd=ROOT)
    return json.loads(out.stdout.strip().splitlines()[-1])


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--cities", default=",".join(str(k) for k in range(len(CITIES))))
    ap.add_argument("--repeat", type=int, default=1,
                    help="plans per process (the time of the first and the least)")
    ap.add_argument("--child", type=int)
    args = ap.parse_args()
    if args.child is not None:
        child(args.child, args.repeat)
        return
    import numpy as np

    from docopt_cli.planning.exact import tangent
    from docopt_cli.planning.obstacles.disks import Disks

    # Compile (or load) the kernel here once, so that the children only load it.
    t0 = time.perf_counter()
    tangent.tangent_search([-3.0, 0.1], [3.0, 0.0],
                      Disks(np.array([[0.0, 0.0]]), np.array([1.0]), np.arange(1)))
    warm = time.perf_counter() - t0
    import numba

    print(f"Machine: {platform.processor() or platform.machine()}, {os.cpu_count()} cores, "
          f"Python {platform.python_version()}, numpy {np.__version__}, numba "
          f"{numba.__version__}, {time.strftime('%Y-%m-%d')}; kernel compiled or loaded in "
          f"the parent in {warm:.1f} s")
    print()
    print("| city | buildings (blocking) | cache load [s] | planning [s] | fresh process "
          "total [s] | with waypoints [s] | peak RSS [MB] (before planning) | expanded / "
          "pushed | circles "
          "listed / disks scanned | exact tests / certified | length [m] | = reference (1e-9) "
          "|")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|")
    for k in (int(x) for x in args.cities.split(",")):
        r = run_child(k, args.repeat)
        plan = f"{r['plan_s']:.2f}" + (f" (min {r['plan_min_s']:.2f})" if args.repeat > 1
                                       else "")
        print(f"| {r['label']} | {r['buildings']:,} ({r['blocking']:,}) | {r['load_s']:.2f} | "
              f"{plan} | {r['load_s'] + r['plan_s']:.2f} | {r['path_s']:.2f}"
              f"{'' if r['path_ok'] else ' (MISMATCH)'} | {r['rss_mb']:.0f} "
              f"({r['rss_before_mb']:.0f}) | {r['expanded']:,} / {r['pushed']:,} | "
              f"{r['lists']:,} / {r['scanned']:,} | {r['tests']:,} / {r['certified']:,} | "
              f"{r['length']:.6f} | "
              f"{'yes' if r['equal'] else 'NO'} ({r['length'] - r['reference']:+.2e}) |",
              flush=True)
    print()
    print("Module import (numpy, numba, the package) is not counted above; in the children it "
          "took about", f"{r['import_s']:.2f} s.")


if __name__ == "__main__":
    main()
