"""Start-up cost of the CLI, measured side by side with ``python -c "import numpy"``.

Run by hand: ``python bench/bench_start.py [--runs 15]``. The runs are interleaved (numpy,
solve, --help, numpy, ...) so that a load on the machine hits all three alike; the table gives
medians of wall time and the ratio of `doc-aero solve configs/efanx.yaml -q` to the numpy
import (target: at most 3.5x).
"""

from __future__ import annotations

import argparse
import platform
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def wall(cmd) -> float:
    start = time.perf_counter()
    subprocess.run(cmd, check=True, cwd=ROOT, stdout=subprocess.DEVNULL)
    return time.perf_counter() - start


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--runs", type=int, default=15)
    args = parser.parse_args()
    out = tempfile.mkdtemp()
    commands = {
        'python -c "import numpy"': [sys.executable, "-c", "import numpy"],
        "doc-aero solve configs/efanx.yaml -q": [sys.executable, "-m", "docopt_cli", "solve",
                                                  "configs/efanx.yaml", "-q", "--out", out],
        "doc-aero --help": [sys.executable, "-m", "docopt_cli", "--help"],
    }
    times: dict[str, list[float]] = {name: [] for name in commands}
    for cmd in commands.values():  # warm the caches (pint, .pyc) once
        wall(cmd)
    for _ in range(args.runs):
        for name, cmd in commands.items():
            times[name].append(wall(cmd))
    base = statistics.median(times['python -c "import numpy"'])
    print(f"Machine: {platform.machine()}, Python {platform.python_version()}, "
          f"{time.strftime('%Y-%m-%d')}, {args.runs} interleaved runs\n")
    print("| command | median wall [s] | min [s] | ratio to numpy import |")
    print("|---|---|---|---|")
    for name, values in times.items():
        med = statistics.median(values)
        print(f"| `{name}` | {med:.3f} | {min(values):.3f} | {med / base:.2f}x |")


if __name__ == "__main__":
    main()
