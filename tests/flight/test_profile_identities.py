"""The whole flight's reports obey the physics they state, row by row and phase by phase,
checked from profile.csv and summary.json alone against formulas written out here (the
battery's circuit from the config's own tables, the prices from the config's costs), on the
shipped whole-flight configs and on an air taxi with a resistive, current-limited pack.

A class of bugs the mutation audits found one at a time (a hover's energy at the terminals, a
terminal voltage of V_oc + IR, a descent started from the take-off state, a least voltage taken
at the wrong sample, a reserve's fuel in the wrong unit) breaks one of these identities.
"""

from __future__ import annotations

import copy
import csv
import json

import numpy as np
import pytest
import yaml
from typer.testing import CliRunner

from docopt_cli.cli import app
from tests.problems import CONFIGS

KWH = 3.6e6
runner = CliRunner()


def _resistive_taxi():
    """The air taxi on a pack with a voltage table, a resistance and a 900 A limit."""
    data = copy.deepcopy(yaml.safe_load((CONFIGS / "air-taxi-whole.yaml").read_text()))
    ac = data["aircraft"]
    ac["battery_voltage"] = {"state_of_charge": [0.0, 0.2, 0.8, 1.0],
                             "volts": [640.0, 740.0, 800.0, 840.0]}
    ac["battery_resistance"] = "0.06 ohm"
    ac["max_battery_current"] = "900 A"  # the hover draws about 730 A
    return data


CASES = {
    "e430-whole": lambda: yaml.safe_load((CONFIGS / "e430-whole.yaml").read_text()),
    "air-taxi-whole": lambda: yaml.safe_load((CONFIGS / "air-taxi-whole.yaml").read_text()),
    "resistive-taxi": _resistive_taxi,
}


def _hourly(text: str) -> float:
    number, unit = text.split()[:2]
    assert unit == "USD/h"
    return float(number) / 3600.0


def _per_kwh(text: str) -> float:
    number, unit = text.split()[:2]
    assert unit == "USD/kWh"
    return float(number) / KWH


def _circuit(aircraft: dict):
    """``(V_oc(soc), R(soc))`` from the config's own numbers, linear between table points."""
    v = aircraft["battery_voltage"]
    if isinstance(v, dict):
        soc, volts = np.array(v["state_of_charge"]), np.array(v["volts"])
    else:
        soc, volts = np.array([0.0, 1.0]), np.full(2, float(str(v).split()[0]))
    r = aircraft.get("battery_resistance")
    ohms = 0.0 if r is None else float(str(r).split()[0])
    return (lambda s: np.interp(s, soc, volts)), (lambda s: np.full(np.shape(s), ohms)), \
        (soc, volts)


@pytest.fixture(scope="module", params=sorted(CASES))
def flown(request, tmp_path_factory):
    tmp = tmp_path_factory.mktemp(request.param)
    data = CASES[request.param]()
    path = tmp / "c.yaml"
    path.write_text(yaml.safe_dump(data))
    result = runner.invoke(app, ["solve", str(path), "--out", str(tmp / "out"), "-q"])
    assert result.exit_code == 0, result.output
    with open(tmp / "out" / "profile.csv") as f:
        rows = list(csv.DictReader(f))
    cols = {k: np.array([float(r[k]) if k != "phase" else 0.0 for r in rows])
            for k in rows[0] if k not in ("phase", "run_id")}
    cols["phase"] = np.array([r["phase"] for r in rows])
    summary = json.loads((tmp / "out" / "summary.json").read_text())
    return data, cols, summary


def _trapezoid(y, x):
    return float(np.sum(0.5 * (y[1:] + y[:-1]) * np.diff(x)))


def test_the_doc_is_the_sum_of_its_parts_and_the_time_is_priced_by_the_hour(flown):
    data, c, summary = flown
    parts = c["doc_time_usd"] + c["doc_electricity_usd"] + c["doc_fuel_usd"] + \
        c["doc_battery_wear_usd"]
    np.testing.assert_allclose(c["doc_usd"], parts, rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(c["doc_time_usd"], _hourly(data["costs"]["time"]) * c["time_s"],
                               rtol=1e-9, atol=1e-12)
    assert summary["doc_usd"] == pytest.approx(c["doc_usd"][-1], rel=1e-9)
    assert summary["flight_time_s"] == pytest.approx(c["time_s"][-1], rel=1e-9)
    phases = summary["phases"]
    # The descent is flown from the cruise's end of the round before the last (the fixed
    # point's tolerance, 1e-7 of the route, the charge and the weight): the phases join, and
    # their sums meet the totals, to that
    assert sum(p["doc_usd"] for p in phases) == pytest.approx(summary["doc_usd"], rel=1e-7)
    assert sum(p["time_s"] for p in phases) == pytest.approx(summary["flight_time_s"], rel=1e-9)
    assert sum(p["distance_m"] for p in phases) == pytest.approx(c["distance_m"][-1], rel=1e-9)
    # time never runs back, charge never rises (no regeneration)
    assert np.all(np.diff(c["time_s"]) >= 0)
    assert np.all(np.diff(c["charge_c"]) <= 1e-7 * c["charge_c"][0])


def test_the_battery_columns_are_its_circuit(flown):
    data, c, _ = flown
    voc, r, (soc_pts, volts) = _circuit(data["aircraft"])
    soc, current = c["state_of_charge"], c["current_a"]
    # soc is the charge over one capacity: the config's energy over the mean V_oc
    energy = float(data["aircraft"]["battery_capacity"].split()[0]) * KWH
    capacity = energy / _trapezoid(volts, soc_pts)
    np.testing.assert_allclose(soc, c["charge_c"] / capacity, rtol=1e-9)
    np.testing.assert_allclose(c["voltage_v"], voc(soc) - current * r(soc), rtol=1e-9)
    np.testing.assert_allclose(c["battery_loss_w"], current ** 2 * r(soc), rtol=1e-9,
                               atol=1e-9)
    limit = data["aircraft"].get("max_battery_current")
    if limit is not None:
        amps = float(limit.split()[0])
        assert current.max() <= amps * (1 + 1e-9)


def test_charge_and_electricity_are_the_integrals_of_the_current(flown):
    data, c, summary = flown
    voc, _, _ = _circuit(data["aircraft"])
    t, q, current = c["time_s"], c["charge_c"], c["current_a"]
    price = _per_kwh(data["costs"]["electricity"])
    for phase in summary["phases"]:
        rows = c["phase"] == phase["name"]
        tt, qq, ii = t[rows], q[rows], current[rows]
        if len(tt) < 2 or tt[-1] == tt[0]:
            continue
        drawn = _trapezoid(ii, tt)
        # the rows sample each phase: the trapezoid rule over them to a part in a thousand (or
        # to a millionth of the flight's charge, for an idle descent that draws almost none)
        total = q[0] - q[-1]
        assert qq[0] - qq[-1] == pytest.approx(drawn, rel=2e-3, abs=1e-6 * total), \
            phase["name"]
        chemical = _trapezoid(voc(c["state_of_charge"][rows]) * ii, tt)
        joules = 1e-6 * total * float(np.max(voc(c["state_of_charge"])))
        assert phase["energy_kwh"] * KWH == pytest.approx(chemical, rel=2e-3, abs=joules), \
            phase["name"]
        spent = c["doc_electricity_usd"][rows]
        assert spent[-1] - spent[0] == pytest.approx(price * chemical, rel=2e-3,
                                                     abs=price * joules), phase["name"]
    # the phases follow on: each starts with the charge the last one ended with
    names = [p["name"] for p in summary["phases"]]
    for a, b in zip(names[:-1], names[1:]):  # (to the fixed point's tolerance: see above)
        end = q[c["phase"] == a][-1]
        start = q[c["phase"] == b][0]
        assert start == pytest.approx(end, abs=1e-7 * q[0]), (a, b)


def test_the_motion_columns_agree_with_each_other(flown):
    _, c, summary = flown
    x, t, h = c["distance_m"], c["time_s"], c["altitude_m"]
    for phase in summary["phases"]:
        rows = np.flatnonzero(c["phase"] == phase["name"])
        if phase["name"].startswith("hover"):
            assert np.all(np.diff(x[rows]) == 0)  # hovering covers no ground
            continue
        dt = _trapezoid(1.0 / c["ground_speed_mps"][rows], x[rows])
        assert t[rows][-1] - t[rows][0] == pytest.approx(dt, rel=2e-3), phase["name"]
        climbed = _trapezoid(c["vertical_speed_mps"][rows], t[rows])
        change = h[rows][-1] - h[rows][0]
        assert climbed == pytest.approx(change, rel=2e-2, abs=1e-6), phase["name"]
    cruise = c["phase"] == "cruise"
    assert np.all(h[cruise] == summary["cruise_altitude_m"])
    assert np.all(c["vertical_speed_mps"][cruise] == 0.0)
