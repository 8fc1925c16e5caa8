"""Benchmark of solving through a weather file (issue 24), run by hand (never in CI):

    python bench/bench_weather.py

Side by side in one run, each the median of several repeats of process CPU time (the
machine's other load moves wall-clock times, less so CPU time):

- reading the file (cfgrib indexes the GRIB messages; once per process or sweep worker);
- the level cruise of configs/efanx-weather.yaml: the still-air solve of the same mission (the
  issue's yardstick), the solve alone in the wind table it flies (a TimedWind), and the whole
  solve through the file (tabulating the wind along the route included, reading excluded);
- the whole flight of configs/efanx-whole-weather.yaml through the file, against the same whole
  flight in still air.

It prints a Markdown table for docs/weather.md.
"""

from __future__ import annotations

import dataclasses
import os
import platform
import statistics
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from docopt_cli.config import SolveConfig, load_config  # noqa: E402
from docopt_cli.cruise import solve_cruise  # noqa: E402
from docopt_cli.flight import fly  # noqa: E402
from docopt_cli.runs import run_solve, solver_options  # noqa: E402
from docopt_cli.weather.flight import fly_through_weather  # noqa: E402
from docopt_cli.weather.read import clear_weather_cache, read_weather  # noqa: E402
from docopt_cli.weather.route import solve_through_weather  # noqa: E402


def cpu(fn, repeat):
    """Median process CPU time of ``fn()`` [s] over ``repeat`` calls, after one warm call."""
    fn()
    times = []
    for _ in range(repeat):
        t = time.process_time()
        fn()
        times.append(time.process_time() - t)
    return statistics.median(times)


def main():
    level = load_config(ROOT / "configs" / "efanx-weather.yaml", SolveConfig)
    whole = load_config(ROOT / "configs" / "efanx-whole-weather.yaml", SolveConfig)
    w = level.weather
    path = w.source.path
    def fresh_read():
        clear_weather_cache()  # a first read, not the cache's
        return read_weather(path)

    read = cpu(fresh_read, 3)
    grid = w.source.grid(w.member)
    route = level.mission.route.core()
    problem = level.problem()
    options = solver_options(level)
    converged = run_solve(level).problem  # the mission with its table of the wind
    calm = dataclasses.replace(converged, mission=dataclasses.replace(converged.mission,
                                                                      wind=None))
    t_calm = cpu(lambda: solve_cruise(calm, **options), 20)
    t_wind = cpu(lambda: solve_cruise(converged, **options), 20)
    t_fixed = cpu(lambda: solve_through_weather(problem, grid, route, w.departure_seconds,
                                                hold_edges=w.hold_edges,
                                                solver_options=options), 10)
    wp = whole.problem()
    wo = solver_options(whole)
    ww = whole.weather
    plan, cand = whole.flight_plan(), whole.mission.altitude_candidates
    wgrid = ww.source.grid(ww.member)
    wroute = whole.mission.route.core()
    extra = dict(arrival=whole.core_arrival(), reserve=whole.core_reserve())
    t_whole_calm = cpu(lambda: fly(wp, plan, cand, **extra, **wo), 3)
    t_whole = cpu(lambda: fly_through_weather(wp, plan, cand, wgrid, wroute, ww.departure_seconds,
                                              hold_edges=ww.hold_edges, **extra, **wo), 3)
    print(f"<!-- bench/bench_weather.py, {time.strftime('%Y-%m-%d %H:%M')}, "
          f"{platform.processor() or platform.machine()}, {os.cpu_count()} cores, load "
          f"{os.getloadavg()[0]:.1f}, Python {platform.python_version()} -->")
    print("| run (process CPU time, median) | time | against the still-air solve |")
    print("|---|---|---|")
    print(f"| reading `{path.name}` (once per process) | {read * 1e3:.0f} ms | |")
    print(f"| level cruise, still air (the same mission without wind) | {t_calm * 1e3:.1f} ms "
          "| 1 |")
    print(f"| level cruise, the solve alone in its table of the wind | {t_wind * 1e3:.1f} ms | "
          f"{t_wind / t_calm:.1f}x |")
    print(f"| level cruise through the file (tabulating the wind included) | "
          f"{t_fixed * 1e3:.1f} ms | {t_fixed / t_calm:.1f}x |")
    print(f"| whole flight, {len(cand)} candidate altitudes, still air | {t_whole_calm:.2f} s | |")
    print(f"| whole flight through the file | {t_whole:.2f} s | {t_whole / t_whole_calm:.1f}x "
          "the still-air whole flight |")


if __name__ == "__main__":
    main()
