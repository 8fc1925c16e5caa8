"""Whole configs, valid and invalid, through the real CLI in-process (hypothesis).

Invariants, whatever the input: the exit code is 0, 2 or 3; no traceback; a failed run writes
no report; a successful one has only finite numbers in its reports, keeps charge and weight
above their floors, and its DOC is the sum of its parts. CI runs a bounded number of examples
(``DOC_AERO_FUZZ_EXAMPLES``, 40 by default); a longer run by hand:
``DOC_AERO_FUZZ_EXAMPLES=2000 python -m pytest tests/cli/test_properties.py``.
"""

from __future__ import annotations

import csv
import json
import math
import os

import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from typer.testing import CliRunner

from docopt_cli.cli import app

EXAMPLES = int(os.environ.get("DOC_AERO_FUZZ_EXAMPLES", "40"))

# Values that a field may get: plausible numbers, strings with units (good and bad), and the
# hostile ones of the adversarial pass (decimal commas, spaced digits, inf/nan, expressions,
# huge and tiny numbers, wrong types).
HOSTILE = st.sampled_from([
    "inf", "nan", "-inf", ".inf", "0,06 USD/kWh", "1 800 USD/h", "9**9**9 m", "1e400 m",
    "", "  ", "fast", True, None, [], {}, "77 kg", 10 ** 400, -1, 0, 1e-300, 1e300,
])


def number(lo, hi):
    return st.floats(lo, hi, allow_nan=False, allow_infinity=False)


# Two plausible baselines, the paper's aircraft (Tables I and III), with every field perturbed.
BASELINES = [
    ({"name": "E-Fan X", "wing_area": 77.3, "cd0": 0.028, "cd2": 0.026, "tsfc": 2.55e-5,
      "battery_voltage": 3000.0, "battery_capacity": 1560 * 3.6e6,
      "electrical_efficiency": 0.9, "hybridization": 0.25},
     {"time": 0.5, "electricity": 0.06 / 3.6e6, "fuel": 0.115 / 3.6e6},
     {"distance": 450e3, "altitude": 10000.0, "initial_mass": 43877.0, "initial_soc": 0.8}),
    ({"name": "E430 [v2]", "wing_area": 11.37, "cd0": 0.035, "cd2": 0.009, "tsfc": 1.1e-5,
      "battery_voltage": 133.2, "battery_capacity": 13.32 * 3.6e6,
      "electrical_efficiency": 0.7, "hybridization": 1.0},
     {"time": 0.0005, "electricity": 0.06 / 3.6e6, "fuel": 0.115 / 3.6e6},
     {"distance": 10730.0, "altitude": 300.0, "initial_mass": 469.0, "initial_soc": 1.0}),
]
TEXT_FORMS = {"distance": lambda v: f"{v / 1000:.6g} km", "altitude": lambda v: f"{v:.6g} m",
              "battery_capacity": lambda v: f"{v / 3.6e6:.6g} kWh",
              "electricity": lambda v: f"{v * 3.6e6:.6g} USD/kWh",
              "time": lambda v: f"{v * 3600:.6g} USD/h"}


@st.composite
def solve_configs(draw):
    aircraft, costs, mission = (dict(part) for part in draw(st.sampled_from(BASELINES)))
    for section in (aircraft, costs, mission):
        for key, value in section.items():
            if isinstance(value, float) and key not in ("hybridization", "initial_soc"):
                value *= draw(number(0.7, 1.3))
                section[key] = TEXT_FORMS[key](value) if key in TEXT_FORMS and \
                    draw(st.booleans()) else value
    aircraft["hybridization"] = draw(st.sampled_from([0.0, 0.25, 0.5, 1.0]))
    mission["initial_soc"] = draw(number(0.05, 1.0))
    if draw(st.booleans()):
        aircraft["max_airspeed"] = draw(number(30, 300))
    if draw(st.booleans()):
        aircraft["cl_max"] = draw(number(0.8, 2.0))
    if draw(st.booleans()):
        mission["reserve_soc"] = draw(number(0.0, 0.5))
    config = {"aircraft": aircraft, "costs": costs, "mission": mission}
    # Half the examples get one hostile change: a bad value, a missing field, an unknown key.
    if draw(st.booleans()):
        section = draw(st.sampled_from(["aircraft", "costs", "mission"]))
        key = draw(st.sampled_from(sorted(config[section]) + ["bogus"]))
        action = draw(st.sampled_from(["value", "value", "delete"]))
        if action == "delete":
            config[section].pop(key, None)
        else:
            config[section][key] = draw(HOSTILE)
    return config


def _finite_csv(path):
    with open(path, newline="") as fh:
        rows = list(csv.DictReader(fh))
    assert rows
    for row in rows:
        for key, value in row.items():
            if key != "run_id":
                assert math.isfinite(float(value)), (key, value)
    return rows


@settings(max_examples=EXAMPLES, deadline=None,
          suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow])
@given(config=solve_configs())
def test_solve_invariants_on_whole_configs(tmp_path, config):
    path = tmp_path / "c.yaml"
    path.write_text(yaml.safe_dump(config))
    out = tmp_path / "out"
    if out.exists():
        for f in out.iterdir():
            f.unlink()
        out.rmdir()
    result = CliRunner().invoke(app, ["solve", str(path), "--out", str(out)])
    text = result.stdout + result.stderr
    assert result.exit_code in (0, 2, 3), (result.exit_code, text, config)
    assert "Traceback" not in text, text
    if result.exit_code != 0:
        assert result.stderr.startswith("doc-aero: error: "), text
        assert not out.exists(), "a failed run left a report folder"
        return
    summary = json.loads((out / "summary.json").read_text())
    rows = _finite_csv(out / "profile.csv")
    assert {r["run_id"] for r in rows} == {summary["run_id"]}
    parts = summary["doc_time_usd"] + summary["doc_electricity_usd"] + summary["doc_fuel_usd"]
    assert math.isclose(summary["doc_usd"], parts, rel_tol=1e-9, abs_tol=1e-12)
    # The floors, from the config as doc-aero resolved it (SI units).
    resolved = json.loads(CliRunner().invoke(app, ["validate", str(path), "--json"]).stdout)
    reserve = resolved["mission"]["reserve_charge"]
    capacity = resolved["aircraft"]["battery_capacity"] / resolved["aircraft"]["battery_voltage"]
    assert summary["final_charge_ah"] * 3600.0 >= reserve - 1e-9 * capacity
    charges = [float(r["charge_c"]) for r in rows]
    assert min(charges) >= -1e-9 * max(1.0, abs(charges[0])), "the battery went below empty"
    weights = [float(r["weight_n"]) for r in rows]
    assert min(weights) > 0 and weights == sorted(weights, reverse=True)
    assert summary["success"] is True and summary["solver"]["status"] == "optimal"
