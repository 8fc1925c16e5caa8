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


def maybe(strategy, hostile_share=0.15):
    """Mostly ``strategy``, sometimes a hostile value."""
    return st.one_of(strategy, HOSTILE) if hostile_share else strategy


@st.composite
def solve_configs(draw):
    beta = draw(st.sampled_from([0.0, 0.25, 0.5, 1.0]))
    aircraft = {
        "name": draw(st.sampled_from(["A", "E430 [v2]", "x[/b]"])),
        "wing_area": draw(maybe(number(5, 150))),
        "cd0": draw(maybe(number(0.01, 0.06))),
        "cd2": draw(maybe(number(0.0, 0.1))),
        "tsfc": draw(maybe(st.one_of(number(5e-6, 4e-5), st.just("25.5 mg/N/s")))),
        "battery_voltage": draw(maybe(number(100, 4000))),
        "battery_capacity": draw(maybe(st.one_of(number(1e7, 1e10),
                                                 st.just("1560 kWh")))),
        "electrical_efficiency": draw(maybe(number(0.5, 1.0))),
        "hybridization": beta,
    }
    if draw(st.booleans()):
        aircraft["max_airspeed"] = draw(maybe(number(30, 300)))
    if draw(st.booleans()):
        aircraft["cl_max"] = draw(maybe(number(0.8, 2.0)))
    costs = {
        "time": draw(maybe(st.one_of(number(0, 2), st.just("1800 USD/h")))),
        "electricity": draw(maybe(st.one_of(number(0, 1e-7), st.just("0.06 USD/kWh")))),
        "fuel": draw(maybe(st.one_of(number(1e-9, 1e-7), st.just("0.115 USD/kWh")))),
    }
    mission = {
        "distance": draw(maybe(st.one_of(number(1e3, 1e6), st.just("450 km")))),
        "altitude": draw(maybe(number(0, 12000))),
        "initial_mass": draw(maybe(number(300, 60000))),
        "initial_soc": draw(maybe(number(0.0, 1.0))),
    }
    if draw(st.booleans()):
        mission["reserve_soc"] = draw(maybe(number(0.0, 0.5)))
    config = {"aircraft": aircraft, "costs": costs, "mission": mission}
    if draw(st.integers(0, 9)) == 0:  # an unknown key or a missing section
        config[draw(st.sampled_from(["aircraft", "costs", "mission"]))] = {"bogus": 1}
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
    assert summary["final_charge_ah"] >= reserve_ah - 1e-6
    weights = [float(r["weight_n"]) for r in rows]
    assert min(weights) > 0 and weights == sorted(weights, reverse=True)
    assert summary["success"] is True and summary["solver"]["status"] == "optimal"
