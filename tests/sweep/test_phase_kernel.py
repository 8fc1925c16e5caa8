"""A sweep's workers load the compiled phase search when a task holds more than one whole
flight (loading it costs about a whole flight's phase searches), and the rows are the single
runs' with the numpy search, field for field."""

from __future__ import annotations

import pytest

from docopt_cli.flight import vertical
from docopt_cli.sweep import load_sweep, run_sweep

from .common import CONFIGS, assert_row_matches, single_run, write_sweep

pytest.importorskip("numba")

WHOLE = f"""
base: {CONFIGS / 'e430-whole.yaml'}
vary:
  mission.altitude: ["900 m", "1500 m"]
"""


@pytest.fixture
def calls(monkeypatch):
    """The loads asked for, the compiled search unloaded first (an in-process sweep)."""
    monkeypatch.setattr(vertical, "_LOADED", [])
    monkeypatch.setattr(vertical, "PHASE_KERNEL", "auto")
    seen = []
    load = vertical.load_phase_kernel
    monkeypatch.setattr(vertical, "load_phase_kernel", lambda: seen.append(1) or load())
    return seen


def test_a_task_of_whole_flights_loads_the_compiled_search_and_rows_are_the_same(
        tmp_path, calls, monkeypatch):
    sweep = load_sweep(write_sweep(tmp_path, WHOLE))
    result = run_sweep(sweep, tmp_path / "out", workers=0, cases_per_task=2)
    assert calls == [1]
    assert vertical.phase_kernel() is not None
    monkeypatch.setattr(vertical, "PHASE_KERNEL", "numpy")
    for row, case in zip(result.rows, sweep.cases):
        assert row["exit_class"] == "ok"
        assert_row_matches(row, single_run(sweep, case, tmp_path))


def test_a_task_of_one_whole_flight_does_not(tmp_path, calls):
    sweep = load_sweep(write_sweep(tmp_path, WHOLE))
    run_sweep(sweep, tmp_path / "out", workers=0, cases_per_task=1)
    assert calls == []
    assert vertical.phase_kernel() is None
