"""Helpers of the sweep tests: sweep files in a temporary folder, single runs to compare with."""

from __future__ import annotations

import json
import signal
import subprocess
from pathlib import Path

import yaml
from typer.testing import CliRunner

from docopt_cli.cli import app
from docopt_cli.sweep.cases import case_data

ROOT = Path(__file__).resolve().parents[2]
CONFIGS = ROOT / "configs"
#: Fields that describe a run (or its wall time), not the case.
RUN_ONLY = ("tool", "run_id", "config", "planning_time_s")


def start_interruptible(args, **kwargs) -> subprocess.Popen:
    """``subprocess.Popen(args, **kwargs)`` with SIGINT at its default in the child even where
    this process ignores it: a suite started in the background of a shell without job control
    inherits SIGINT ignored, and Python then keeps it ignored, so that the Ctrl-C tests' sweep
    would never see the interrupt they send (and run to its end, exit 0)."""
    ignored = signal.getsignal(signal.SIGINT) == signal.SIG_IGN
    if ignored:
        signal.signal(signal.SIGINT, signal.SIG_DFL)
    try:
        return subprocess.Popen(args, **kwargs)
    finally:
        if ignored:
            signal.signal(signal.SIGINT, signal.SIG_IGN)


def write_sweep(folder: Path, text: str, name: str = "sweep.yaml") -> Path:
    path = folder / name
    path.write_text(text)
    return path


def flatten(summary: dict, prefix: str = "") -> dict:
    """summary.json as a results row: nested fields dotted, lists as JSON text (written here
    independently of docopt_cli.sweep.worker.flatten)."""
    out = {}
    for key, value in summary.items():
        if not prefix and key in RUN_ONLY:
            continue
        if isinstance(value, dict):
            out.update(flatten(value, f"{prefix}{key}."))
        elif isinstance(value, list):
            out[prefix + key] = json.dumps(value)
        else:
            out[prefix + key] = value
    return out


def single_run(sweep, case, folder: Path) -> dict:
    """The summary of ``doc-aero solve|plan --json`` on the case written as a config file of
    its own (the base with the case's fields set), flattened like a row."""
    data = case_data(sweep.base_data, case.values)
    city = data.get("city")
    if isinstance(city, dict) and "obstacles_file" in city:
        city = dict(city)
        city["obstacles_file"] = str(Path(sweep.base_dirs["city"]) / city["obstacles_file"])
        data["city"] = city
    path = folder / f"case{case.index}.yaml"
    path.write_text(yaml.safe_dump(data))
    result = CliRunner().invoke(app, [sweep.kind, str(path), "--json", "--out",
                                      str(folder / f"out{case.index}")])
    assert result.exit_code in (0, 3), result.output
    return flatten(json.loads(result.stdout))


def assert_row_matches(row: dict, expected: dict) -> None:
    """Every summary field of the single run is in the row, with the same value."""
    for key, value in expected.items():
        if key in RUN_ONLY:
            continue
        assert key in row, key
        assert row[key] == value, (key, row[key], value)
