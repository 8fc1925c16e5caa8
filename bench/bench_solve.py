"""Benchmark of `doc-aero solve`: compute time of one solve, and the whole CLI call.

Run by hand (never in CI): ``python bench/bench_solve.py``. It prints a Markdown table for
docs/performance.md. Compared side by side in the same run:

- the shipped solver (safeguarded Newton on the quintic, warm-started along the route);
- the same shooting and integration with ``numpy.roots`` (a general polynomial solver) at
  every stage, the approach the issue asks to beat.

A second table times the general model (issue 22: a battery with voltage and resistance by
state of charge, current limits, wear, wave drag), one solve of each shipped config that uses
it and of the E-Fan X with a resistive pack, against the paper's solver on the same aircraft
where they coincide.

A third table times the whole flight (issue 23): each shipped whole-flight config as `solve`
runs it (the altitude choice, the reserve by rule), with the numpy phase search and, side by
side in the same run where numba is installed, the compiled one (a sweep's workers use it),
and one fixed-altitude flight of each of the reference's examples beside the independent
direct transcription of tests/reference_whole.py (SLSQP over piecewise-constant controls), in
the same run. OpenAP's optimizer (opentop, CompleteFlight, CasADi/IPOPT collocation) takes
about 90 s for an airliner flight on a machine like this one (the issue's measurement;
opentop is not installed here).
"""

from __future__ import annotations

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

from docopt_cli import cruise  # noqa: E402
from docopt_cli.config import SolveConfig, load_config  # noqa: E402
from docopt_cli.cruise import optimality  # noqa: E402


def timed(fn, repeat):
    """Median and minimum process time [s] of ``fn()`` over ``repeat`` calls."""
    fn()  # warm-up
    times = []
    for _ in range(repeat):
        t0 = time.process_time()
        fn()
        times.append(time.process_time() - t0)
    return statistics.median(times), min(times)


def numpy_roots_root(c5, c4, c2, c1, c0, v, rtol, maxiter):
    """Drop-in for the integrator's root solver: numpy.roots, then the positive real root."""
    roots = np.roots([c5, c4, 0.0, c2, c1, c0] if c5 != 0 else [c4, 0.0, c2, c1, c0])
    pos = roots[(np.abs(roots.imag) <= 1e-9 * np.abs(roots)) & (roots.real > 0)].real
    return float(pos[0])


def main():
    repeat = int(os.environ.get("BENCH_REPEAT", "50"))
    rows = []
    for name in ("efanx", "efanx-paper-results", "e430", "e430-kerosene"):
        problem = load_config(ROOT / "configs" / f"{name}.yaml", SolveConfig).problem()
        sol = cruise.solve_cruise(problem)
        ref = cruise.solve_cruise(problem, steps=4096)
        fast = timed(lambda: cruise.solve_cruise(problem), repeat)
        original = optimality._root_scalar
        optimality._root_scalar = numpy_roots_root
        try:
            slow = timed(lambda: cruise.solve_cruise(problem), max(5, repeat // 5))
            slow_sol = cruise.solve_cruise(problem)
        finally:
            optimality._root_scalar = original
        rows.append((name, fast[0] * 1e3, slow[0] * 1e3, slow[0] / fast[0],
                     abs(sol.total_doc / ref.total_doc - 1),
                     abs(slow_sol.total_doc / sol.total_doc - 1), sol.steps, sol.iterations))

    general = []
    for name, label in (("efanx-wave-drag", "E-Fan X, Korn wave drag"),
                        ("e430-battery", "E430, voltage table, 0.08 ohm, 3C, cut-off, Woehler"),
                        ("efanx-resistive", "E-Fan X, 2700-3300 V, 0.1 ohm (hybrid, J_Q)")):
        if name == "efanx-resistive":
            import dataclasses

            from docopt_cli.battery import Battery, Table, charge_capacity_from_energy

            base = load_config(ROOT / "configs" / "efanx.yaml", SolveConfig).problem()
            ocv = Table((0.0, 1.0), (2700.0, 3300.0))
            pack = Battery(ocv, Table.constant(0.1), charge_capacity_from_energy(
                base.aircraft.battery_capacity, ocv))
            problem = dataclasses.replace(base, aircraft=dataclasses.replace(
                base.aircraft, battery=pack))
        else:
            problem = load_config(ROOT / "configs" / f"{name}.yaml", SolveConfig).problem()
        sol = cruise.solve_cruise(problem)
        t = timed(lambda: cruise.solve_cruise(problem), max(5, repeat // 2))
        general.append((label, t[0] * 1e3, t[1] * 1e3, sol.steps, sol.iterations,
                        sol.status.value))

    whole = []
    from docopt_cli.flight import vertical
    from docopt_cli.runs import run_solve

    compiled = vertical.load_phase_kernel()  # numba's import and the cached kernel's load
    for name in ("efanx-whole", "e430-whole", "air-taxi-whole"):
        cfg = load_config(ROOT / "configs" / f"{name}.yaml", SolveConfig)
        # the phase search's two forms (the same floats either way), alternated round by
        # round so that the machine's drift falls on both alike
        modes = ("numpy", "compiled") if compiled else ("numpy",)
        samples: dict[str, list[float]] = {mode: [] for mode in modes}
        for r in range(1 + max(5, repeat // 5)):
            for mode in modes:
                vertical.PHASE_KERNEL = mode
                t0 = time.process_time()
                out = run_solve(cfg)
                if r:  # the first round warms up
                    samples[mode].append(time.process_time() - t0)
                if mode == "numpy":
                    run = out  # the table's altitude, DOC and candidates: as solve runs
        vertical.PHASE_KERNEL = "numpy"  # as `doc-aero solve` runs (the tables below too)
        t = statistics.median(samples["numpy"]), min(samples["numpy"])
        tc = (statistics.median(samples["compiled"]), min(samples["compiled"])) if compiled \
            else (math.nan, math.nan)
        # the candidates flown (those above the aircraft's ceiling are listed, not flown)
        n = max(sum(a["status"] != "above_ceiling" for a in run.solution.altitudes), 1)
        whole.append((name, t[0], t[1], n, run.solution.cruise_altitude, run.solution.doc_usd,
                      tc[0], t[0] / tc[0]))
    from tests import reference_whole as reference
    from tests.flight.against_reference import solve_dict

    versus = []
    for name, make in sorted(reference.EXAMPLES.items()):
        p = make()
        ours = solve_dict(p)
        t_ours = timed(lambda: solve_dict(p), max(3, repeat // 10))
        t0 = time.process_time()
        theirs = reference.whole_flight(p)
        t_ref = time.process_time() - t0
        versus.append((name, t_ours[0] * 1e3, t_ref, t_ref / t_ours[0], ours.doc_usd,
                       theirs["doc"]))

    cli = []
    env = dict(os.environ)
    exe = [sys.executable, "-m", "docopt_cli"]
    for _ in range(10):
        t0 = time.perf_counter()
        subprocess.run(exe + ["solve", str(ROOT / "configs" / "efanx.yaml"), "-q", "--out",
                              "/tmp/doc-aero-bench"], check=True, env=env, cwd=ROOT)
        cli.append(time.perf_counter() - t0)
    help_t = []
    for _ in range(10):
        t0 = time.perf_counter()
        subprocess.run(exe + ["--help"], check=True, env=env, cwd=ROOT,
                       stdout=subprocess.DEVNULL)
        help_t.append(time.perf_counter() - t0)

    print(f"Machine: {platform.processor() or platform.machine()}, {os.cpu_count()} cores, "
          f"Python {platform.python_version()}, {time.strftime('%Y-%m-%d')}")
    print()
    print("| scenario | solve [ms] | with numpy.roots [ms] | ratio | DOC error vs 4096 steps "
          "| numpy.roots DOC difference | RK4 steps | shooting iterations |")
    print("|---|---|---|---|---|---|---|---|")
    for r in rows:
        print(f"| {r[0]} | {r[1]:.2f} | {r[2]:.1f} | {r[3]:.0f}x | {r[4]:.1e} | {r[5]:.1e} | "
              f"{r[6]} | {r[7]} |")
    print()
    print("| general model | solve [ms] median | min | RK4 steps | integrations | status |")
    print("|---|---|---|---|---|---|")
    for g in general:
        print(f"| {g[0]} | {g[1]:.1f} | {g[2]:.1f} | {g[3]} | {g[4]} | {g[5]} |")
    print()
    print("| whole-flight config | solve [s] median | min | candidate altitudes flown | per "
          "candidate [ms] | chosen [m] | DOC [USD] | compiled phase search [s] median | "
          "ratio |")
    print("|---|---|---|---|---|---|---|---|---|")
    for w in whole:
        print(f"| {w[0]} | {w[1]:.2f} | {w[2]:.2f} | {w[3]} | {w[1] / w[3] * 1e3:.0f} | "
              f"{w[4]:.0f} | {w[5]:.4g} | {w[6]:.2f} | "
              + (f"{w[7]:.2f}x |" if math.isfinite(w[7]) else "(no numba) |"))
    print()
    print("| fixed-altitude whole flight | ours [ms] | direct transcription [s] | ratio | "
          "DOC ours | DOC transcription |")
    print("|---|---|---|---|---|---|")
    for v in versus:
        print(f"| {v[0]} | {v[1]:.0f} | {v[2]:.2f} | {v[3]:.0f}x | {v[4]:.6g} | {v[5]:.6g} |")
    print()
    print(f"CLI `doc-aero solve configs/efanx.yaml` wall time: median "
          f"{statistics.median(cli):.2f} s, min {min(cli):.2f} s (10 runs)")
    print(f"CLI `doc-aero --help` wall time: median {statistics.median(help_t):.2f} s, "
          f"min {min(help_t):.2f} s (10 runs)")


if __name__ == "__main__":
    main()
