"""The truthful aircraft's config keys (issue 22): every form of the battery's voltage,
capacity, resistance and limits, wear and wave drag; their reports; and bad input."""

from __future__ import annotations

import csv
import json

import pytest
import yaml
from typer.testing import CliRunner

from docopt_cli.cli import app
from docopt_cli.config import load_config
from tests.problems import CONFIGS, KWH

runner = CliRunner()

NEW_COLUMNS = ("voltage_v", "current_a", "state_of_charge", "battery_loss_w", "wave_drag_n",
               "doc_battery_wear_usd")
NEW_KEYS = ("doc_battery_wear_usd", "battery_loss_kwh", "final_state_of_charge",
            "min_voltage_v", "max_current_a", "max_mach_drag_rise")


def write(tmp_path, edit, base="e430-battery.yaml"):
    """A copy of a shipped config with ``edit(config)`` applied."""
    cfg = yaml.safe_load((CONFIGS / base).read_text())
    edit(cfg)
    path = tmp_path / "case.yaml"
    path.write_text(yaml.safe_dump(cfg))
    return path


def solve(path, tmp_path):
    out = tmp_path / "out"
    result = runner.invoke(app, ["solve", str(path), "--out", str(out)])
    return result, out


def test_battery_config_solves_with_its_columns_and_keys(tmp_path):
    result, out = solve(CONFIGS / "e430-battery.yaml", tmp_path)
    assert result.exit_code == 0, result.stderr
    summary = json.loads((out / "summary.json").read_text())
    for key in NEW_KEYS:
        assert key in summary
    assert summary["max_mach_drag_rise"] is None  # no wave drag on this aircraft
    rows = list(csv.DictReader((out / "profile.csv").open()))
    assert all(c in rows[0] for c in NEW_COLUMNS)
    # The cumulative DOC is the sum of its terms, wear included.
    last = rows[-1]
    parts = sum(float(last[k]) for k in ("doc_time_usd", "doc_electricity_usd",
                                          "doc_fuel_usd", "doc_battery_wear_usd"))
    assert float(last["doc_usd"]) == pytest.approx(parts, rel=1e-9)
    assert summary["doc_battery_wear_usd"] == pytest.approx(float(last["doc_battery_wear_usd"]),
                                                            rel=1e-9)
    # Flying the wear-blind optimum costs more, wear counted (it is no optimum of that DOC).
    assert summary["wear_unaware_doc_usd"] > summary["doc_usd"]
    # The terminal voltage is the open-circuit voltage less I R (0.08 ohm).
    cfg = load_config(CONFIGS / "e430-battery.yaml")
    table = cfg.aircraft.open_circuit_voltage()
    for row in rows[::50]:
        ocv = table.at(float(row["state_of_charge"]))[0]
        assert float(row["voltage_v"]) == pytest.approx(ocv - 0.08 * float(row["current_a"]),
                                                        rel=1e-9)
        assert float(row["battery_loss_w"]) == pytest.approx(0.08 * float(row["current_a"]) ** 2,
                                                             rel=1e-9)


def test_paper_configs_report_the_constant_battery(tmp_path):
    result, out = solve(CONFIGS / "efanx.yaml", tmp_path)
    assert result.exit_code == 0, result.stderr
    summary = json.loads((out / "summary.json").read_text())
    assert summary["doc_battery_wear_usd"] == 0.0 and summary["battery_loss_kwh"] == 0.0
    assert summary["min_voltage_v"] == 3000.0
    assert "wear_unaware_doc_usd" not in summary  # wear is not priced
    rows = list(csv.DictReader((out / "profile.csv").open()))
    # The paper's current, U i = beta D v / eta, read back from the profile.
    row = rows[100]
    v, w = float(row["airspeed_mps"]), float(row["weight_n"])
    q_s = 0.4135 * 77.3 * v * v
    drag = 0.5 * 0.028 * q_s + 2 * 0.026 * w * w / q_s
    assert float(row["current_a"]) == pytest.approx(0.25 * drag * v / (0.9 * 3000.0), rel=1e-9)
    assert float(row["state_of_charge"]) == pytest.approx(
        float(row["charge_c"]) / (1560 * KWH / 3000.0), rel=1e-10)  # 12 digits in the CSV


def test_wave_drag_config_flies_below_the_drag_rise(tmp_path):
    result, out = solve(CONFIGS / "efanx-wave-drag.yaml", tmp_path)
    assert result.exit_code == 0, result.stderr
    summary = json.loads((out / "summary.json").read_text())
    # The parabolic polar's optimum flies Mach 0.92 (docs/paper.md); with the
    # Korn wave drag it slows to about Mach 0.67, 0.10 past the critical Mach of its 0.75
    # lift coefficient (Mcrit 0.571) and short of drag divergence (Mcrit + 0.108).
    assert 0.6 < summary["max_mach"] < 0.7
    assert 0.0 < summary["max_mach_drag_rise"] < 0.108
    assert not any("Korn" in w for w in summary["warnings"])
    assert not any("parabolic" in w for w in summary["warnings"])


@pytest.mark.parametrize("form", ["energy", "charge"])
def test_capacity_as_energy_or_charge_is_the_same_pack(form, tmp_path):
    # 13.32 kWh over the curve's mean voltage is the charge; given as that charge in Ah, the
    # same problem.
    cfg = load_config(CONFIGS / "e430-battery.yaml")
    charge = cfg.aircraft.charge_capacity()
    ocv = cfg.aircraft.open_circuit_voltage()
    assert charge * ocv.mean() == pytest.approx(13.32 * KWH, rel=1e-12)

    def edit(c):
        if form == "charge":
            c["aircraft"]["battery_capacity"] = f"{charge / 3600.0!r} Ah"
    p = load_config(write(tmp_path, edit)).problem()
    assert p.aircraft.battery_charge_capacity == pytest.approx(charge, rel=1e-12)
    assert p.aircraft.battery_capacity == pytest.approx(13.32 * KWH, rel=1e-12)
    # 3 /h on that charge is the current limit.
    assert p.aircraft.battery.max_current == pytest.approx(3.0 * charge / 3600.0, rel=1e-12)


def test_affine_voltage_and_resistance_table_reach_the_core(tmp_path):
    def edit(c):
        c["aircraft"]["battery_voltage"] = {"full": "142 V", "empty": "118 V"}
        c["aircraft"]["battery_resistance"] = {"state_of_charge": [0, 0.5, 1],
                                               "ohms": ["0.12 ohm", "80 mohm", 0.07]}
    b = load_config(write(tmp_path, edit)).problem().aircraft.battery
    assert b.open_circuit_voltage.at(0.25)[0] == pytest.approx(124.0)
    assert b.resistance.at(0.75)[0] == pytest.approx(0.075)
    assert b.charge_capacity == pytest.approx(13.32 * KWH / 130.0)


def test_a_constant_lossless_battery_stays_the_papers_model(tmp_path):
    # No resistance, no limits, a number for the voltage: the paper's battery, and its solver.
    def edit(c):
        a = c["aircraft"]
        a["battery_voltage"] = "133.2 V"
        for key in ("battery_resistance", "max_c_rate", "min_battery_voltage"):
            del a[key]
        del c["costs"]["battery_wear"]
    p = load_config(write(tmp_path, edit)).problem()
    assert p.aircraft.battery is None and p.aircraft.is_paper_model and p.costs.is_paper_model


BAD = [
    (lambda c: c["aircraft"]["battery_voltage"]["state_of_charge"].__setitem__(0, 0.1),
     "aircraft.battery_voltage: state_of_charge must run from 0 to 1"),
    (lambda c: c["aircraft"].__setitem__("battery_voltage", {"full": 100, "empty": 120}),
     "aircraft.battery_voltage: empty must not exceed full"),
    (lambda c: c["aircraft"].__setitem__("battery_voltage", {"full": "140 V"}),
     "aircraft.battery_voltage.empty: required field is missing"),
    (lambda c: c["aircraft"].__setitem__("max_battery_current", "100 A"),
     "aircraft: give at most one of max_battery_current and max_c_rate"),
    (lambda c: c["costs"].__setitem__("battery_wear", {"pack_price": "20000 USD"}),
     "costs.battery_wear.cycle_life: required field is missing"),
    (lambda c: c["costs"].__setitem__("battery_wear", "5 USD/h"),
     "costs.battery_wear: '5 USD/h' has dimensions of"),
    (lambda c: c["aircraft"].__setitem__("battery_capacity", "100 m"),
     "aircraft.battery_capacity: '100 m' has dimensions of [length]; expected energy"),
    (lambda c: c["aircraft"].__setitem__("battery_resistance", -1),
     "aircraft.battery_resistance: Input should be greater than or equal to 0"),
    (lambda c: c["aircraft"].__setitem__("wave_drag", {"sweep": 15, "thickness_ratio": 0.13,
                                                        "foo": 1}),
     "aircraft.wave_drag.foo: unknown key"),
    (lambda c: c["aircraft"]["battery_voltage"]["volts"].__setitem__(2, "x"),
     "aircraft.battery_voltage.volts.2: cannot read 'x'"),
    (lambda c: c["aircraft"].__setitem__("battery_voltage", [1, 2]),
     "aircraft.battery_voltage: expected a number or a string with units, got list"),
    (lambda c: c["aircraft"].__setitem__("max_c_rate", "3 /h/s"),
     "aircraft.max_c_rate: cannot read '3 /h/s'"),
    (lambda c: c["aircraft"].__setitem__("min_battery_voltage", "200 V"),
     "min_battery_voltage: must be below the full battery's voltage"),
]


@pytest.mark.parametrize("edit, message", BAD)
def test_bad_battery_input_is_one_line_and_exit_2(edit, message, tmp_path):
    result, out = solve(write(tmp_path, edit), tmp_path)
    assert result.exit_code == 2, (result.stdout, result.stderr)
    assert message in result.stderr
    assert "Traceback" not in result.stderr and not out.exists()


@pytest.mark.parametrize("edit, limit", [
    (lambda c: c["aircraft"].update(max_battery_current="2 A", max_c_rate=None), "current"),
    (lambda c: (c["mission"].update(initial_soc=0.05),
                c["aircraft"].update(min_battery_voltage="130 V")), "min_battery_voltage"),
])
def test_a_battery_that_cannot_deliver_exits_3_naming_its_limit(edit, limit, tmp_path):
    def strip_none(c):
        edit(c)
        c["aircraft"] = {k: v for k, v in c["aircraft"].items() if v is not None}
    result, _ = solve(write(tmp_path, strip_none), tmp_path)
    assert result.exit_code == 3, (result.stdout, result.stderr)
    assert limit in result.stderr and "kW" in result.stderr


def test_an_optimum_past_drag_divergence_is_warned_about(tmp_path):
    # A block-hour cost of 20,000 USD/h pushes the wave-drag optimum to Mach 0.75, 0.16 past
    # the critical Mach (drag divergence is 0.108 past it): the Korn rise is extrapolated.
    result, out = solve(write(tmp_path, lambda c: c["costs"].update(time="20000 USD/h"),
                              "efanx-wave-drag.yaml"), tmp_path)
    assert result.exit_code == 0, result.stderr
    summary = json.loads((out / "summary.json").read_text())
    assert summary["max_mach_drag_rise"] > 0.108
    assert any("beyond drag divergence" in w for w in summary["warnings"])
