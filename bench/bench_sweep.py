"""Benchmark of `doc-aero sweep`: throughput against cases per task and workers, feasible and
infeasible E-Fan X cases, and against one `doc-aero solve` process per case.

Run by hand (never in CI): ``python bench/bench_sweep.py`` (``BENCH_CASES`` scales the sweeps,
default 20000). It prints a Markdown table for docs/performance.md. Every sweep runs as its own
``python -m docopt_cli sweep`` process; the table gives its wall-clock throughput as
``sweep.json`` reports it (validation, workers, checkpoint and results included; process start
excluded) and its CPU time per case (the sweep and its workers together), which does not
depend on what else the machine runs.
"""

from __future__ import annotations

import datetime
import json
import os
import platform
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
EFANX = ROOT / "configs" / "efanx.yaml"

FEASIBLE = """
base: {base}
vary:
  mission.distance: {{start: "100 km", stop: "450 km", num: {n}}}
  costs.time: {{start: "1500 USD/h", stop: "2000 USD/h", num: 10}}
"""
# All battery, or mostly: the battery runs flat at the minimum-DOC airspeed and even the most
# frugal airspeed cannot keep it (infeasible, found without a shadow-price search).
INFEASIBLE = """
base: {base}
vary:
  mission.distance: {{start: "500 km", stop: "900 km", num: {n}}}
  aircraft.hybridization: [0.6, 0.7, 0.8, 0.9, 1.0, 0.65, 0.75, 0.85, 0.95, 0.99]
"""


def children_cpu() -> float:
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


def sweep(folder: Path, text: str, n: int, workers: int, per_task: int | None) -> dict:
    """One sweep in its own process: its sweep.json and CPU seconds per case."""
    path = folder / "sweep.yaml"
    path.write_text(text.format(base=EFANX, n=n))
    cmd = [sys.executable, "-m", "docopt_cli", "sweep", str(path), "--out",
           str(folder / "out"), "--json", "--workers", str(workers)]
    if per_task:
        cmd += ["--cases-per-task", str(per_task)]
    cpu0 = children_cpu()
    out = subprocess.run(cmd, check=True, capture_output=True, text=True, cwd=ROOT).stdout
    summary = json.loads(out)
    summary["cpu_per_case_ms"] = (children_cpu() - cpu0) / summary["cases"] * 1e3
    return summary


def one_process_per_case(folder: Path, repeat: int = 10) -> tuple[float, float]:
    """Cases per second, and CPU ms per case, when each case is its own `doc-aero solve`
    process."""
    t0, cpu0 = time.perf_counter(), children_cpu()
    for i in range(repeat):
        subprocess.run([sys.executable, "-m", "docopt_cli", "solve", str(EFANX), "-q",
                        "--out", str(folder / f"solve{i}")], check=True, cwd=ROOT)
    return repeat / (time.perf_counter() - t0), (children_cpu() - cpu0) / repeat * 1e3


def main():
    total = int(os.environ.get("BENCH_CASES", "20000"))
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        per_process, cpu_ms = one_process_per_case(folder)
        rows.append(("one `doc-aero solve` process per case", "feasible", "-", "-",
                     per_process, cpu_ms, "-"))
        for per_task in (1, 16, 128, 1024):
            n = max(10, (total if per_task >= 16 else total // 10) // 10)
            s = sweep(folder, FEASIBLE, n, 1, per_task)
            rows.append(("sweep", "feasible", 1, per_task, s["throughput_cases_per_s"],
                         s["cpu_per_case_ms"], s["cases"]))
        for workers in (1, 2):
            s = sweep(folder, FEASIBLE, total // 10, workers, None)
            rows.append(("sweep", "feasible", workers, s["cases_per_task"],
                         s["throughput_cases_per_s"], s["cpu_per_case_ms"], s["cases"]))
        for workers in (1, 2):
            s = sweep(folder, INFEASIBLE, total // 10, workers, None)
            assert s["counts"]["infeasible"] == s["cases"], s["counts"]
            rows.append(("sweep", "infeasible", workers, s["cases_per_task"],
                         s["throughput_cases_per_s"], s["cpu_per_case_ms"], s["cases"]))
    cpu = platform.processor() or platform.machine()
    try:
        with open("/proc/cpuinfo") as fh:
            cpu = next(line.split(":", 1)[1].strip() for line in fh
                       if line.startswith("model name"))
    except (OSError, StopIteration):
        pass
    load = os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")
    print(f"Machine: {cpu}, {os.cpu_count()} cores, Python {platform.python_version()}, "
          f"{datetime.date.today().isoformat()}, load average {load:.1f} at the end\n")
    print("| how | cases | workers | cases per task | cases/s (wall) | CPU ms per case "
          "| sweep size |")
    print("|---|---|---|---|---|---|---|")
    for how, kind, workers, per_task, rate, cpu_ms, n in rows:
        print(f"| {how} | {kind} | {workers} | {per_task} | {rate:,.0f} | {cpu_ms:.2f} | "
              f"{n if isinstance(n, str) else f'{n:,}'} |")


if __name__ == "__main__":
    main()
