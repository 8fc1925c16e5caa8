"""Sweeps over the truthful aircraft's keys (issue 22): the battery's and the wear's columns
follow into results.csv, and every row equals the single solve of its case."""

from __future__ import annotations

from docopt_cli.sweep import load_sweep, run_sweep

from .common import CONFIGS, assert_row_matches, single_run, write_sweep

SWEEP = f"""
base: {CONFIGS / 'e430-battery.yaml'}
vary:
  costs.battery_wear.pack_price: ["5000 USD", "40000 USD"]
  aircraft.battery_resistance: ["0.02 ohm", "0.08 ohm"]
"""


def test_battery_columns_follow_and_rows_equal_single_solves(tmp_path):
    sweep = load_sweep(write_sweep(tmp_path, SWEEP))
    result = run_sweep(sweep, tmp_path / "out", workers=1, cases_per_task=2)
    assert len(result.rows) == 4
    for row, case in zip(result.rows, sweep.cases):
        assert_row_matches(row, single_run(sweep, case, tmp_path))
        for key in ("doc_battery_wear_usd", "battery_loss_kwh", "final_state_of_charge",
                    "min_voltage_v", "max_current_a", "wear_unaware_doc_usd"):
            assert row[key] is not None, key
    by = {(r["input.costs.battery_wear.pack_price"], r["input.aircraft.battery_resistance"]): r
          for r in result.rows}
    # A dearer pack: more wear paid, a slower flight to spare it; more resistance: more loss.
    assert by[(40000.0, 0.08)]["doc_battery_wear_usd"] > by[(5000.0, 0.08)][
        "doc_battery_wear_usd"]
    assert by[(5000.0, 0.08)]["battery_loss_kwh"] > by[(5000.0, 0.02)]["battery_loss_kwh"]
