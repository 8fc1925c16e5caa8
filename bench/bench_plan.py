"""Planning benchmark: path length relative to the exact optimum, and time, for each planner,
over several seeds, on the paper's city and on a dense one. OMPL (RRT*, InformedRRT*, BIT*)
runs on the same cities with the same time budgets, in the same process, when installed
(``pip install '.[bench]'``).

Run by hand: ``python bench/bench_plan.py [--seeds 5] [--budgets 0.25,0.5,1]``. Prints
Markdown tables for docs/performance.md.
"""

from __future__ import annotations

import argparse
import math
import os
import platform
import statistics
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from docopt_cli.planning.cities import (  # noqa: E402
    blocking_disks,
    containing_disk,
    planning_area,
    random_city,
)
from docopt_cli.planning.exact import visibility_path  # noqa: E402
from docopt_cli.planning.obstacles.disks import DiskIndex  # noqa: E402
from docopt_cli.planning.paths import path_length  # noqa: E402
from docopt_cli.planning.sampling.rrt import rrt_star  # noqa: E402

START, GOAL = np.array([200.0, 4800.0]), np.array([9800.0, 100.0])
CITIES = {
    "paper (500 buildings, r 20-80 m)": dict(buildings=500, radius=(20, 80)),
    "dense (2000 buildings, r 20-80 m)": dict(buildings=2000, radius=(20, 80)),
}


def cities(spec, seeds):
    out, seed = [], 0
    while len(out) < seeds:
        seed += 1
        city = random_city(spec["buildings"], (10000, 5000), spec["radius"], (200, 400),
                           np.random.default_rng(seed))
        disks = blocking_disks(city, 300.0)
        if containing_disk(disks, START) is None and containing_disk(disks, GOAL) is None:
            out.append((seed, city, disks))
    return out


def ompl_planners():
    try:
        from ompl import base as ob
        from ompl import geometric as og
    except ImportError:
        return None
    try:
        from ompl import util as ou

        ou.setLogLevel(ou.LogLevel.LOG_NONE)
    except Exception:
        pass
    return ob, og


def run_ompl(ob, og, name, disks, area, budget, start=START, goal=GOAL):
    """One OMPL run with an exact segment-versus-disk motion validator. Returns (length or
    None, wall seconds)."""
    index = DiskIndex(disks)
    space = ob.RealVectorStateSpace(2)
    bounds = ob.RealVectorBounds(2)
    bounds.setLow(0, area[0])
    bounds.setLow(1, area[1])
    bounds.setHigh(0, area[2])
    bounds.setHigh(1, area[3])
    space.setBounds(bounds)
    si = ob.SpaceInformation(space)
    si.setStateValidityChecker(lambda s: index.point_free(np.array([s[0], s[1]])))

    class Exact(ob.MotionValidator):
        def checkMotion(self, s1, s2, *args):
            a = np.array([s1[0], s1[1]])
            b = np.array([s2[0], s2[1]])
            return not index.segments_collide(a[None, :], b[None, :])[0]

    validator = Exact(si)
    si.setMotionValidator(validator)
    si.setup()
    s_state, g_state = space.allocState(), space.allocState()
    s_state[0], s_state[1], g_state[0], g_state[1] = *start, *goal
    pdef = ob.ProblemDefinition(si)
    pdef.setStartAndGoalStates(s_state, g_state)
    pdef.setOptimizationObjective(ob.PathLengthOptimizationObjective(si))
    planner = getattr(og, name)(si)
    planner.setProblemDefinition(pdef)
    planner.setup()
    t0 = time.perf_counter()
    planner.solve(budget)
    elapsed = time.perf_counter() - t0
    if not pdef.hasExactSolution():
        return None, elapsed
    path = pdef.getSolutionPath()
    pts = np.array([[path.getState(i)[0], path.getState(i)[1]]
                    for i in range(path.getStateCount())])
    return path_length(pts), elapsed


def summarize(ratios, times):
    ok = [r for r in ratios if r is not None]
    rate = f"{len(ok)}/{len(ratios)}"
    if not ok:
        return f"none ({rate})", f"{statistics.median(times):.2f}"
    worst = max(ok)
    return (f"{(statistics.median(ok) - 1) * 100:.3f} % (worst {(worst - 1) * 100:.3f} %, "
            f"{rate})", f"{statistics.median(times):.2f}")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--seeds", type=int, default=5)
    ap.add_argument("--budgets", default="0.25,0.5,1")
    ap.add_argument("--no-ompl", action="store_true")
    args = ap.parse_args()
    budgets = [float(b) for b in args.budgets.split(",")]
    ompl = None if args.no_ompl else ompl_planners()
    print(f"Machine: {platform.machine()}, {os.cpu_count()} cores, Python "
          f"{platform.python_version()}, {time.strftime('%Y-%m-%d')}; seeds: {args.seeds}; "
          f"OMPL: {'yes' if ompl else 'not installed'}")
    for label, spec in CITIES.items():
        runs = cities(spec, args.seeds)
        rows = {}
        exact_t, opts = [], []
        for _seed, _city, disks in runs:
            t0 = time.perf_counter()
            opt = visibility_path(START, GOAL, disks).optimal_length
            exact_t.append(time.perf_counter() - t0)
            opts.append(opt)
        rows["visibility (exact)"] = ([1.0] * len(runs), exact_t)

        def add(name, fn):
            ratios, times = [], []
            for (seed, city, disks), opt in zip(runs, opts):
                area = planning_area(city, START, GOAL)
                t0 = time.perf_counter()
                length = fn(seed, disks, area)
                times.append(time.perf_counter() - t0)
                ratios.append(None if length is None else length / opt)
            rows[name] = (ratios, times)

        def ours(**kw):
            def fn(seed, disks, area):
                r = rrt_star(START, GOAL, disks, area, rng=np.random.default_rng(seed), **kw)
                return r.length if r.success else None
            return fn

        add("doc-aero rrt_star, 250 gaussian samples (paper)", ours(samples=250))
        add("doc-aero rrt_star, 250 samples + shortcut", ours(samples=250, do_shortcut=True))
        add("doc-aero rrt_star, 3000 samples + shortcut", ours(samples=3000, do_shortcut=True))
        for b in budgets:
            add(f"doc-aero rrt_star, {b:g} s", ours(samples=10**7, time_limit=b,
                                                     sampling="uniform"))
            add(f"doc-aero informed_rrt_star + shortcut, {b:g} s",
                ours(samples=10**7, time_limit=b, informed=True, do_shortcut=True))
        if ompl:
            ob, og = ompl
            for name in ("RRTstar", "InformedRRTstar", "BITstar"):
                for b in budgets:
                    add(f"OMPL {name}, {b:g} s",
                        lambda seed, disks, area, name=name, b=b:
                        run_ompl(ob, og, name, disks, area, b)[0])
        print()
        print(f"### {label}: median blocking disks "
              f"{statistics.median(len(d) for _, _, d in runs):.0f}, median optimum "
              f"{statistics.median(opts):.1f} m (straight {math.hypot(*(GOAL - START)):.1f} m)")
        print()
        print("| planner | excess length over the exact optimum (median, worst, found) | "
              "wall time [s] (median) |")
        print("|---|---|---|")
        for name, (ratios, times) in rows.items():
            excess, t = summarize(ratios, times)
            print(f"| {name} | {excess} | {t} |")


if __name__ == "__main__":
    main()
