"""Side-by-side timing of the shipped whole-flight configs in two checkouts of doc-aero (this
one and another, e.g. an older commit), for ratios measured in one run.

Run by hand (never in CI)::

    git worktree add /tmp/old <commit>
    python bench/bench_whole_versus.py /tmp/old [--rounds 6]

Each round runs `run_solve` on every config in a fresh interpreter per checkout, alternating
between the two (so that a change of the machine's load falls on both), and keeps the least
process time of three calls after a warm-up; it prints the median over the rounds for each
checkout, their ratio, and the DOCs (to show both solve the same flights).
"""

from __future__ import annotations

import argparse
import statistics
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
CONFIGS = ("efanx-whole", "e430-whole", "air-taxi-whole")
CODE = """
import sys, time
sys.path.insert(0, {root!r})
from docopt_cli.config import SolveConfig, load_config
from docopt_cli.runs import run_solve
for name in {names!r}:
    cfg = load_config({root!r} + "/configs/" + name + ".yaml", SolveConfig)
    run = run_solve(cfg)  # the warm-up
    times = []
    for _ in range(3):
        t0 = time.process_time()
        run_solve(cfg)
        times.append(time.process_time() - t0)
    print(name, min(times), run.solution.doc_usd)
"""


def one(root: Path) -> dict:
    out = subprocess.run([sys.executable, "-c", CODE.format(root=str(root), names=CONFIGS)],
                         capture_output=True, text=True, check=True, cwd="/")
    rows = (line.split() for line in out.stdout.splitlines())
    return {name: (float(t), float(doc)) for name, t, doc in rows}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("other", type=Path, help="another checkout of doc-aero")
    parser.add_argument("--rounds", type=int, default=6)
    args = parser.parse_args()
    runs: dict[str, list] = {"this": [], "other": []}
    for _ in range(args.rounds):
        runs["other"].append(one(args.other.resolve()))
        runs["this"].append(one(ROOT))
    print(f"{time.strftime('%Y-%m-%d %H:%M')}, {args.rounds} rounds")
    print("| config | other [s] | this [s] | other / this | DOC other | DOC this |")
    print("|---|---|---|---|---|---|")
    for name in CONFIGS:
        a = statistics.median(r[name][0] for r in runs["other"])
        b = statistics.median(r[name][0] for r in runs["this"])
        print(f"| {name} | {a:.2f} | {b:.2f} | {a / b:.2f} | {runs['other'][0][name][1]:.10g} "
              f"| {runs['this'][0][name][1]:.10g} |")


if __name__ == "__main__":
    main()
