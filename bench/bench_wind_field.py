"""Wind-field benchmark (issue 12): the shipped sheltered corridor (configs/city-wind-field.yaml)
planned in still air, in the field by informed RRT* and by RRT*, and the still-air route flown
in the field, each with its route length, DOC and planning time (wall time of the planner,
the exact still-air run included where it is used).

Run by hand: ``python bench/bench_wind_field.py [--runs 3]``. Prints a Markdown table for
docs/wind.md (median planning time of the runs; the routes are seeded, so the same every run).
"""

from __future__ import annotations

import argparse
import os
import platform
import statistics
import sys
import tempfile
import time
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from docopt_cli.config import load_config  # noqa: E402
from docopt_cli.runs import run_plan  # noqa: E402

CONFIG = ROOT / "configs" / "city-wind-field.yaml"


def variant(folder: Path, name: str, field: bool, algorithm: str) -> Path:
    """The corridor config with or without its field and with this planner, in ``folder``."""
    data = yaml.safe_load(CONFIG.read_text())
    data["aircraft"] = str(ROOT / "configs" / data["aircraft"])
    if field:
        data["mission"]["wind_field"] = str(ROOT / "configs" / data["mission"]["wind_field"])
    else:
        data["mission"].pop("wind_field")
    data["planner"]["algorithm"] = algorithm
    path = folder / f"{name}.yaml"
    path.write_text(yaml.safe_dump(data))
    return path


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--runs", type=int, default=3)
    args = ap.parse_args()
    print(f"{time.strftime('%Y-%m-%d %H:%M')}, {os.cpu_count()} cores, Python "
          f"{sys.version.split()[0]}, {platform.processor() or platform.machine()}, load "
          f"{os.getloadavg()[0]:.1f}\n")
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        for label, field, algorithm in (
                ("still air (the same city without the field)", False, "informed_rrt_star"),
                ("informed RRT* in the field (3,000 samples, shortcut)", True,
                 "informed_rrt_star"),
                ("RRT* in the field (3,000 samples, shortcut)", True, "rrt_star")):
            cfg = load_config(variant(folder, algorithm + str(field), field, algorithm))
            times = []
            for _ in range(args.runs):
                route = run_plan(cfg)
                times.append(route.path.planning_time)
            rows.append((label, route.path.length, route.cruise.doc_usd,
                         statistics.median(times), route.still_air_route_doc))
    print("| | route | DOC | planning time |")
    print("|---|---|---|---|")
    still = next(r[4] for r in rows if r[4] is not None)
    calm = rows[0]
    print(f"| {calm[0]} | {calm[1] / 1000:.3f} km | {calm[2]:.4f} USD | {calm[3]:.1f} s |")
    print(f"| the still-air route flown in the field | | {still:.4f} USD | |")
    for label, length, doc, t, _ in rows[1:]:
        print(f"| {label} | {length / 1000:.3f} km | {doc:.4f} USD | {t:.1f} s |")
    best = min(r[2] for r in rows[1:])
    print(f"\nPlanning with the field saves {(1 - best / still) * 100:.0f} % against flying the "
          "still-air route in it.")


if __name__ == "__main__":
    main()
