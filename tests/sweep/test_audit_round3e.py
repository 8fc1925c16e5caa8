"""The fifth audit of round three (docs/mutation-audit.md, "Round three, fifth audit"): what the
sweep's tests missed, each against a reference of its own (each case solved alone)."""

from __future__ import annotations

from docopt_cli.sweep import load_sweep, run_sweep

from .common import CONFIGS, assert_row_matches, single_run, write_sweep


def test_a_fuel_reserve_alone_is_kept_in_a_sweep_as_in_a_single_solve(tmp_path):
    """A fuel reserve over the empty mass (the E-Fan X's 25,645 kg) is a floor the free optimum
    would pass (it ends at 42,736 kg; the floor here is 42,760 kg): the sweep's row must keep
    it, as `doc-aero solve` does (the batched solver knows no floors; a case with a reserve is
    the scalar solver's), and its summary says what the reserve costs."""
    sweep = load_sweep(write_sweep(tmp_path, f"base: {CONFIGS / 'efanx.yaml'}\n"
                                   "vary:\n  mission.fuel_reserve: [0 kg, 17115 kg]\n"))
    result = run_sweep(sweep, tmp_path / "out", workers=0)
    free, kept = result.rows
    for row, case in zip(result.rows, sweep.cases):
        assert_row_matches(row, single_run(sweep, case, tmp_path))
    assert free["success"] and kept["success"]
    assert kept["final_weight_n"] / 9.8 >= 42760.0 * (1 - 1e-9)
    assert free["final_weight_n"] / 9.8 < 42740.0
    assert kept["doc_usd"] > free["doc_usd"]
    # docs/physics.md: a reserve adds the unconstrained optimum and what the reserve costs,
    # here the free case's own DOC (solved alone above) and the difference
    assert kept["unconstrained_doc_usd"] == free["doc_usd"]
    assert kept["limits_cost_usd"] == kept["doc_usd"] - free["doc_usd"]


def test_a_cases_csv_saved_by_excel_with_a_byte_order_mark_reads_its_first_column(tmp_path):
    """Excel's "CSV UTF-8" starts the file with a byte-order mark: the first column is still
    the field path it names (not '\\ufeffmission.distance', refused as an unknown path), and
    its cases are those of the same file without the mark."""
    rows = "mission.distance,costs.time\n200 km,900 USD/h\n300 km,\n"
    (tmp_path / "plain.csv").write_text(rows, encoding="utf-8")
    (tmp_path / "excel.csv").write_bytes(b"\xef\xbb\xbf" + rows.encode())
    base = f"base: {CONFIGS / 'efanx.yaml'}\n"
    plain = load_sweep(write_sweep(tmp_path, base + "cases: plain.csv\n", "a.yaml"))
    excel = load_sweep(write_sweep(tmp_path, base + "cases: excel.csv\n", "b.yaml"))
    assert [c.values for c in excel.cases] == [c.values for c in plain.cases] == [
        {"mission.distance": "200 km", "costs.time": "900 USD/h"},
        {"mission.distance": "300 km"}]
