"""Gaps in the sweep files' tests found before the fifth audit, each against docs/sweep.md's
own words: ranges "as numpy.linspace" with both ends, "start and stop of a range in the same
unit", "null removes a field from the base", zip "lists of equal length", the either/or pairs
whose one field set in a case drops the other from the base."""

from __future__ import annotations

import pytest

from docopt_cli.config import ConfigError
from docopt_cli.sweep import load_sweep
from docopt_cli.sweep.cases import case_data, validate_case
from docopt_cli.sweep.spec import Range

from .common import CONFIGS, write_sweep

BASE = f"base: {CONFIGS / 'efanx.yaml'}\n"


def test_a_range_holds_both_ends_as_numpy_linspace():
    # written here: 100 + k * (900 - 100) / 16 for k = 0 .. 16
    got = Range(start="100 km", stop="900 km", num=17).values()
    assert got == [f"{100.0 + k * 50.0!r} km" for k in range(17)]
    assert Range(start=0, stop=1, num=3).values() == [0.0, 0.5, 1.0]
    assert Range(start=2.5, stop=2.5, num=1).values() == [2.5]


@pytest.mark.parametrize(("start", "stop"), [("100 km", "900 m"), ("100 km", 900),
                                             (100, "900 km")])
def test_a_range_in_two_units_is_refused_naming_the_field(tmp_path, start, stop):
    text = BASE + f"vary:\n  mission.distance: {{start: {start!r}, stop: {stop!r}, num: 3}}\n"
    with pytest.raises(ConfigError, match=r"vary\.mission\.distance: start and stop must be "
                                          r"written in the same unit"):
        load_sweep(write_sweep(tmp_path, text))


def test_zip_lists_of_unequal_length_are_refused(tmp_path):
    for lengths in ((2, 3), (3, 1), (2, 2, 3)):
        keys = ("costs.fuel", "costs.electricity", "costs.time")[:len(lengths)]
        text = BASE + "zip:\n" + "".join(
            f"  {k}: [{', '.join(['1'] * n)}]\n" for k, n in zip(keys, lengths))
        with pytest.raises(ConfigError, match=r"zip: the lists must have equal lengths "
                                              rf"\(they have {', '.join(map(str, lengths))}\)"):
            load_sweep(write_sweep(tmp_path, text))
    ok = load_sweep(write_sweep(tmp_path, BASE + "zip:\n  costs.fuel: [1, 2]\n"
                                                 "  costs.electricity: [3, 4]\n"))
    assert [c.values for c in ok.cases] == [{"costs.fuel": 1, "costs.electricity": 3},
                                            {"costs.fuel": 2, "costs.electricity": 4}]


def test_an_empty_list_of_values_is_refused(tmp_path):
    with pytest.raises(ConfigError, match=r"vary\.costs\.fuel: the list of values is empty"):
        load_sweep(write_sweep(tmp_path, BASE + "vary:\n  costs.fuel: []\n"))


def test_null_removes_the_field_from_the_base():
    base = {"mission": {"distance": "450 km", "fuel_reserve": "100 kg"}, "costs": {"fuel": 1}}
    got = case_data(base, {"mission.fuel_reserve": None})
    assert got["mission"] == {"distance": "450 km"}
    assert base["mission"] == {"distance": "450 km", "fuel_reserve": "100 kg"}  # not touched
    assert got["costs"] is base["costs"] or got["costs"] == base["costs"]


@pytest.mark.parametrize(("given", "other"), [
    ("mission.initial_weight", "mission.initial_mass"),
    ("mission.initial_mass", "mission.initial_weight"),
    ("mission.initial_charge", "mission.initial_soc"),
    ("mission.initial_soc", "mission.initial_charge"),
    ("mission.reserve_soc", "mission.reserve_charge"),
    ("mission.reserve_charge", "mission.reserve_soc"),
])
def test_setting_one_field_of_an_either_or_pair_drops_the_other(given, other):
    name = other.split(".")[1]
    base = {"mission": {name: 0.5, "distance": "10 km"}}
    got = case_data(base, {given: 0.25})
    assert got["mission"] == {given.split(".")[1]: 0.25, "distance": "10 km"}


def test_a_case_with_a_reserve_charge_on_a_base_with_a_reserve_soc_validates(tmp_path):
    # a base that keeps a reserve by state of charge; a case gives it in Ah instead
    sweep = load_sweep(write_sweep(tmp_path, f"base: {CONFIGS / 'e430.yaml'}\n"
                                   "vary:\n  mission.reserve_charge: ['5 Ah', '10 Ah']\n"))
    sweep.base_data["mission"] = {**sweep.base_data["mission"], "reserve_soc": 0.2}
    cfg = validate_case(sweep.kind, sweep.base_data, sweep.base_dirs, sweep.cases[1])
    assert cfg.mission.reserve_charge == pytest.approx(10 * 3600.0)
    assert cfg.mission.reserve_soc is None


def test_the_largest_number_of_cases_is_allowed_and_one_more_is_not(tmp_path, monkeypatch):
    # sweep.spec.MAX_CASES: "Largest number of cases in one sweep" (a bound that includes
    # itself), here lowered to 6 so that the sweep stays small
    from docopt_cli.sweep import spec

    monkeypatch.setattr(spec, "MAX_CASES", 6)
    ok = load_sweep(write_sweep(tmp_path, BASE + "vary:\n  costs.fuel: [1, 2, 3]\n"
                                                 "  costs.time: [1, 2]\n"))
    assert len(ok.cases) == 6
    with pytest.raises(ConfigError, match=r"the sweep has 7 cases, more than the 6 "):
        load_sweep(write_sweep(tmp_path, BASE + "vary:\n  costs.fuel: [1, 2, 3, 4, 5, 6, 7]\n"))


PLAN = """
aircraft: {path}/aircraft/e430.yaml
costs: {{time: 1.8 USD/h, electricity: 0.06 USD/kWh, fuel: 0}}
mission:
  start: [0, 0]
  goal: [3500, 0]
  altitude: 300 m
  air_density: 1.2 kg/m^3
  initial_weight: 4600 N
  initial_charge: 360000 C
  gravity: 9.8
city:
  obstacles:
    - {{x: 1500, y: 0, radius: 300, height: 400}}
planner: {{algorithm: visibility}}
"""


def test_a_plan_case_whose_cruise_runs_the_battery_flat_is_an_infeasible_row(tmp_path):
    # docs/sweep.md: exit_class ok or infeasible, as the exit of doc-aero plan on the case (0
    # or 3). About 3.7 km around the disk take some 3.7 Ah of the E430's (10.8 Ah for 10.9 km,
    # README); 0.5 Ah cannot fly it
    from docopt_cli.sweep import run_sweep

    (tmp_path / "city.yaml").write_text(PLAN.format(path=CONFIGS))
    sweep = load_sweep(write_sweep(tmp_path, "base: city.yaml\nvary:\n"
                                   "  mission.initial_charge: ['100 Ah', '0.5 Ah']\n"))
    rows = run_sweep(sweep, tmp_path / "out", workers=0).rows
    assert [r["exit_class"] for r in rows] == ["ok", "infeasible"]
    assert rows[1]["success"] is False
    assert rows[1]["solver.status"] == "battery_depleted"
