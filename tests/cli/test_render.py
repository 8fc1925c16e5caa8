"""Every command's terminal table (no --json, no --quiet): it runs, and shows the summary's
values in the right rows.

The table is parsed row by row (``label | value | unit``); warnings are compared with white
space flattened, as rich may wrap them. Values are compared with what the same run wrote to
summary.json (the table must present the report, not something else), and with independent
figures where there are some.
"""

from __future__ import annotations

import json
import math
import re

import pytest
from typer.testing import CliRunner

from docopt_cli.cli import app
from tests.problems import CONFIGS

runner = CliRunner(env={"COLUMNS": "250"})



def usd(x: float) -> str:
    """The tables' money: cents from 100 USD up, else four significant digits (so that a
    drone's fraction of a cent, or two planners' 0.2356 and 0.2349 USD, are not rounded to
    the same cents)."""
    return f"{x:,.2f}" if abs(x) >= 100 or x == 0 else f"{x:.4g}"

def _table(output):
    """{label: (value, unit)} from rich's box-drawn rows."""
    rows = {}
    for line in output.splitlines():
        cells = [c.strip() for c in re.split(r"[│|]", line)]
        if len(cells) == 5 and cells[1] and cells[1] != "quantity":
            assert cells[1] not in rows, f"row {cells[1]!r} shown twice"
            rows[cells[1]] = (cells[2], cells[3])
    return rows


def _run(command, config, out):
    result = runner.invoke(app, [command, str(config), "--out", str(out)])
    assert result.exit_code == 0, (result.stdout, result.stderr)
    assert result.stderr == ""
    summary = json.loads((out / "summary.json").read_text())
    return result.stdout, _table(result.stdout), summary


def _check_cruise_rows(rows, s):
    assert rows["distance"] == (f"{s['distance_m'] / 1000:,.3f}", "km")
    assert rows["flight time"][0].startswith(f"{s['flight_time_s']:,.1f} (")
    assert rows["DOC total"] == (usd(s['doc_usd']), "USD")
    assert rows["DOC per hour"] == (f"{s['doc_per_hour_usd']:,.2f}", "USD/h")
    assert rows["charge used"] == (f"{s['charge_used_ah']:,.2f}", "Ah")
    for part in ("time", "electricity", "fuel"):
        assert rows[f"DOC: {part}"] == (usd(s[f'doc_{part}_usd']), "USD")


def _flat(text):
    """Text with every run of white space made one space (rich may wrap long lines)."""
    return " ".join(text.split())


def _warnings_shown(stdout, summary):
    assert stdout.count("warning: ") == len(summary["warnings"])
    for w in summary["warnings"]:
        assert _flat(f"warning: {w}") in _flat(stdout)


def _wrote(stdout, out, names):
    line = next(ln for ln in stdout.splitlines() if ln.startswith("wrote "))
    assert line == "wrote " + ", ".join(str(out / n) for n in names)


def test_plan_table_on_the_shipped_city(tmp_path):
    out = tmp_path / "out"
    stdout, rows, s = _run("plan", CONFIGS / "city.yaml", out)
    assert "Planned route" in stdout and "Minimum-DOC cruise: Yuneec E430" in stdout
    assert rows["planner"] == ("rrt_star", "")
    assert rows["path length"] == (f"{s['path_length_m'] / 1000:,.4f}", "km")
    # The straight line from (200, 4800) to (9800, 100) (configs/city.yaml).
    assert rows["straight line"] == (f"{math.hypot(9600, 4700) / 1000:,.4f}", "km")
    assert rows["exact optimum"] == (f"{s['optimal_length_m'] / 1000:,.4f}", "km")
    assert rows["suboptimality"] == (f"{s['suboptimality'] * 100:.3f}", "%")
    assert rows["samples / tree nodes"] == (f"250 / {s['tree_size']}", "")  # 250 in the config
    assert rows["blocking obstacles"] == (str(s["blocking_obstacles"]), "")
    assert rows["planning time"][1] == "s"
    _check_cruise_rows(rows, s)
    # Paper Section V-B: 130 km/h, constant (130.1 km/h, docs/paper.md, Reproducing the paper).
    assert rows["airspeed (start -> end)"] == ("130.1 -> 130.1", "km/h")
    assert re.search(r"^solver: optimal, \d+ shooting iterations", stdout, re.M)
    _wrote(stdout, out, ["path.csv", "profile.csv", "summary.json"])


def test_plan_table_with_the_exact_planner(tmp_path):
    cfg = tmp_path / "c.yaml"
    cfg.write_text(
        f"aircraft: {CONFIGS / 'aircraft' / 'e430.yaml'}\n"
        "costs: {time: 1.8 USD/h, electricity: 0.06 USD/kWh, fuel: 0}\n"
        "mission: {start: [0, 0], goal: [1000, 0], altitude: 300 m, initial_weight: 4600 N,"
        " initial_charge: 360000 C}\n"
        "city: {obstacles: [{x: 500, y: 0, radius: 100, height: 400}]}\n"
        "planner: {algorithm: visibility}\n")
    out = tmp_path / "out"
    stdout, rows, s = _run("plan", cfg, out)
    assert rows["planner"] == ("visibility", "")
    # Tangent, arc, tangent round one disk: 2 sqrt(500^2 - 100^2) + 100 (pi - 2 acos(1/5)).
    exact = 2 * math.sqrt(500**2 - 100**2) + 100 * (math.pi - 2 * math.acos(0.2))
    assert rows["exact optimum"] == (f"{exact / 1000:,.4f}", "km")
    assert rows["path length"] == (f"{exact / 1000:,.4f}", "km")
    assert rows["straight line"] == ("1.0000", "km")
    assert rows["suboptimality"] == ("0.000", "%")
    assert rows["blocking obstacles"] == ("1", "")
    _check_cruise_rows(rows, s)
    _wrote(stdout, out, ["path.csv", "profile.csv", "summary.json"])


def test_solve_table_with_the_mach_warning(tmp_path):
    out = tmp_path / "out"
    stdout, rows, s = _run("solve", CONFIGS / "efanx.yaml", out)
    assert "Minimum-DOC cruise: Airbus E-Fan X" in stdout
    _check_cruise_rows(rows, s)
    # docs/paper.md, Reproducing the paper (printed density 0.4135): 2,509.27 USD, 1,740.4 s,
    # Mach 0.87; checked against the direct transcription in tests/cruise.
    assert rows["DOC total"] == ("2,509.27", "USD")
    assert rows["flight time"] == ("1,740.4 (29.0 min)", "s")
    assert rows["Mach range"][0].endswith(" - 0.867")
    assert "DOC without limits/reserves" not in rows and "what the limits cost" not in rows
    _warnings_shown(stdout, s)
    assert "warning: the optimum reaches Mach 0.87 at 10000 m: past the drag-divergence " \
        "Mach" in _flat(stdout)
    _wrote(stdout, out, ["profile.csv", "summary.json"])


def test_solve_table_with_what_the_limits_cost(tmp_path):
    out = tmp_path / "out"
    stdout, rows, s = _run("solve", CONFIGS / "efanx-limits.yaml", out)
    _check_cruise_rows(rows, s)
    # The MMO 0.73 binds over the whole route (configs/efanx-limits.yaml, docs/physics.md,
    # Limits and reserves).
    assert rows["Mach range"] == ("0.730 - 0.730", "")
    # Without limits it is the paper-results scenario: 2,363.10 USD (docs/paper.md, Reproducing the
    # paper, density 0.3653).
    assert rows["DOC without limits/reserves"] == ("2,363.10", "USD")
    cost = rows["what the limits cost"]
    assert cost == (usd(s['limits_cost_usd']), "USD")
    total = float(rows["DOC total"][0].replace(",", ""))
    assert float(cost[0].replace(",", "")) == pytest.approx(total - 2363.10, abs=0.011)
    assert "battery shadow price" not in rows and "fuel shadow price" not in rows
    _warnings_shown(stdout, s)
    assert "warning: the max_mach limit binds from 0.0 km to 450.0 km" in _flat(stdout)
    _wrote(stdout, out, ["profile.csv", "summary.json"])


@pytest.mark.parametrize("extra, row, key, unit, warning", [
    ("reserve_soc: 0.1", "battery shadow price", "battery_shadow_price_usd_per_kwh", "USD/kWh",
     "warning: the battery reserve binds"),
    ("fuel_mass: 1100 kg", "fuel shadow price", "fuel_shadow_price_usd_per_kg", "USD/kg",
     "warning: the fuel on board binds"),
], ids=["battery_reserve", "fuel_floor"])
def test_solve_table_with_a_shadow_price(tmp_path, extra, row, key, unit, warning):
    # The E-Fan X scenario leaves 24.1 Ah of 520 Ah and burns 1,141.7 kg (docs/paper.md): a 10 %
    # reserve (52 Ah) and 1,100 kg of fuel both bind.
    cfg = tmp_path / "c.yaml"
    cfg.write_text((CONFIGS / "efanx.yaml").read_text()
                   .replace("aircraft/efanx.yaml", str(CONFIGS / "aircraft" / "efanx.yaml"))
                   .replace("mission:\n", f"mission:\n  {extra}\n"))
    out = tmp_path / "out"
    stdout, rows, s = _run("solve", cfg, out)
    assert s[key] > 0
    assert rows[row] == (f"{s[key]:,.4f}", unit)
    assert rows["what the limits cost"] == (usd(s['limits_cost_usd']), "USD")
    assert rows["DOC without limits/reserves"] == ("2,509.27", "USD")  # as efanx.yaml, above
    _warnings_shown(stdout, s)
    assert warning in _flat(stdout)
    _check_cruise_rows(rows, s)
