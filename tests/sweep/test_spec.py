"""Sweep files: expanding the cases, and refusing bad ones with a line that names the field."""

from __future__ import annotations

import dataclasses

import pytest

from docopt_cli.config import ConfigError
from docopt_cli.sweep import load_sweep
from docopt_cli.sweep.cases import CaseInvalid, case_data, validate_case

from .common import CONFIGS, write_sweep

BASE = f"base: {CONFIGS / 'efanx.yaml'}\n"


def test_full_factorial_zip_and_range(tmp_path):
    sweep = load_sweep(write_sweep(tmp_path, BASE + """
vary:
  aircraft.hybridization: [0, 0.5]
  mission.distance: {start: "100 km", stop: "300 km", num: 3}
zip:
  costs.fuel: ["0.1 USD/kWh", "0.2 USD/kWh"]
  costs.electricity: ["0.05 USD/kWh", "0.07 USD/kWh"]
"""))
    assert len(sweep.cases) == 2 * 3 * 2
    assert sweep.varied == ["aircraft.hybridization", "mission.distance", "costs.fuel",
                            "costs.electricity"]
    # numpy.linspace(100, 300, 3), in the unit of start
    assert [c.values["mission.distance"] for c in sweep.cases[:6:2]] == \
        ["100.0 km", "200.0 km", "300.0 km"]
    assert sweep.cases[1].values == {"aircraft.hybridization": 0, "mission.distance": "100.0 km",
                                     "costs.fuel": "0.2 USD/kWh",
                                     "costs.electricity": "0.07 USD/kWh"}


def test_cases_csv(tmp_path):
    (tmp_path / "cases.csv").write_text("mission.distance,aircraft.hybridization\n"
                                        "200 km,0.1\n300 km,\n")
    sweep = load_sweep(write_sweep(tmp_path, BASE + "cases: cases.csv\n"))
    assert [c.values for c in sweep.cases] == [
        {"mission.distance": "200 km", "aircraft.hybridization": "0.1"},
        {"mission.distance": "300 km"}]  # an empty cell keeps the base's value
    cfg = validate_case("solve", sweep.base_data, sweep.base_dirs, sweep.cases[0])
    assert cfg.mission.distance == 200e3 and cfg.aircraft.hybridization == 0.1


def test_either_or_field_drops_the_other_from_the_base(tmp_path):
    sweep = load_sweep(write_sweep(tmp_path, BASE + "vary:\n  mission.initial_mass: [40000]\n"
                                   "  mission.initial_soc: [0.5]\n"))
    data = case_data(sweep.base_data, sweep.cases[0].values)
    assert "initial_weight" not in data["mission"] and "initial_charge" not in data["mission"]
    assert "initial_weight" in sweep.base_data["mission"]  # the base is not changed
    cfg = validate_case("solve", sweep.base_data, sweep.base_dirs, sweep.cases[0])
    assert cfg.mission.weight == pytest.approx(40000 * 9.8)


@pytest.mark.parametrize("body, message", [
    ("vary:\n  foo.bar: [1]\n", "unknown section 'foo'"),
    ("vary:\n  distance: [1]\n", "is not a field path"),
    ("zip:\n  mission.distance: [1, 2]\n  costs.fuel: [1]\n", "equal lengths"),
    ("vary:\n  mission.distance: {start: '1 km', stop: '2 mi', num: 2}\n", "same unit"),
    ("vary:\n  mission.distance: []\n", "empty"),
    ("vary:\n  mission.distance: [1]\nzip:\n  mission.distance: [2]\n", "set twice"),
    ("vary:\n  city.clearance: [1]\n", "solve config"),
    ("cases: nowhere.csv\n", "no such file"),
    ("vary:\n  mission.distance: [1]\nextra: 1\n", "extra: unknown key"),
])
def test_bad_sweep_files(tmp_path, body, message):
    with pytest.raises(ConfigError, match=message):
        load_sweep(write_sweep(tmp_path, BASE + body))


@pytest.mark.parametrize("end, message", [
    ("'1_00 km'", "without thousands separators"),  # the same cell as in a config: refused
    ("'30,5 km'", "with a decimal point"),
    ("'1 000 km'", "no spaces inside"),
    ("'1e400 km'", "is not a finite number"),  # was inf, then each case refused with a warning
    (".inf", "is not a finite number"),
    ("'nan km'", "is not a number with a unit"),
    ("'km'", "is not a number with a unit"),
])
def test_a_range_end_is_read_as_every_quantity_is(tmp_path, end, message):
    """The range's ends are numbers in the syntax of quantity strings (one number syntax
    everywhere): what a config refuses, a range refuses at the sweep file, naming the field,
    before any case is made."""
    body = f"vary:\n  mission.distance: {{start: {end}, stop: '200 km', num: 3}}\n"
    with pytest.raises(ConfigError, match=message) as err:
        load_sweep(write_sweep(tmp_path, BASE + body))
    assert "vary.mission.distance" in str(err.value)


def test_range_ends_in_the_syntax_of_quantities_are_read_as_a_config_reads_them(tmp_path):
    sweep = load_sweep(write_sweep(tmp_path, BASE + (
        "vary:\n  mission.distance: {start: 100km, stop: ' 1.5e2 km ', num: 2}\n"
        "  costs.time: {start: +1, stop: 3.0, num: 2}\n")))
    values = [c.values for c in sweep.cases]
    assert [v["mission.distance"] for v in values[::2]] == ["100.0 km", "150.0 km"]
    assert [v["costs.time"] for v in values[:2]] == [1.0, 3.0]


def test_invalid_case_names_the_case_and_the_field(tmp_path):
    sweep = load_sweep(write_sweep(tmp_path, BASE + "vary:\n  aircraft.hybridization: "
                                   "[0.5, 1.5]\n"))
    with pytest.raises(CaseInvalid) as info:
        validate_case("solve", sweep.base_data, sweep.base_dirs, sweep.cases[1])
    line = info.value.problems[0]
    assert line.startswith("case 1 (aircraft.hybridization=1.5): aircraft.hybridization:")


@pytest.mark.parametrize(("path", "says"), [
    ("mission.distance.km", "mission.distance: is a value, not a section: it has no field km"),
    ("mission.distance.a.b", "mission.distance: is a value, not a section: it has no field a"),
])
def test_a_field_under_a_value_is_named(tmp_path, path, says):
    # the fourth audit's second defect: the field's own name was missing when it sits
    # directly under a plain value
    sweep = load_sweep(write_sweep(tmp_path, BASE + "vary:\n  aircraft.hybridization: [0.5]\n"))
    case = dataclasses.replace(sweep.cases[0], values={path: 5})
    with pytest.raises(CaseInvalid) as info:
        case_data(sweep.base_data, case.values)
    assert info.value.problems == [says]
    # and validating the case names the case first (the fourth audit's mutant 30)
    with pytest.raises(CaseInvalid) as info:
        validate_case("solve", sweep.base_data, sweep.base_dirs, case)
    assert info.value.problems == [f"{case.label()}: {says}"]
    assert case.label().startswith("case ")


def test_unknown_field_suggests_the_right_one(tmp_path):
    # Said once, when the sweep is read (not once per case).
    with pytest.raises(ConfigError, match="did you mean 'hybridization'"):
        load_sweep(write_sweep(tmp_path, BASE + "vary:\n  aircraft.hybridisation: [0.5]\n"))
    # A case set up by hand is still checked by the models.
    sweep = load_sweep(write_sweep(tmp_path, BASE + "vary:\n  aircraft.hybridization: [0.5]\n"))
    case = dataclasses.replace(sweep.cases[0], values={"aircraft.hybridisation": 0.5})
    with pytest.raises(CaseInvalid, match="did you mean 'hybridization'"):
        validate_case("solve", sweep.base_data, sweep.base_dirs, case)


@pytest.mark.parametrize("name, cases", [("sweep-hybridization", 102),
                                         ("sweep-vertiports", 30)])
def test_shipped_sweeps_validate(name, cases):
    sweep = load_sweep(CONFIGS / f"{name}.yaml")
    assert len(sweep.cases) == cases
    for case in sweep.cases:
        validate_case(sweep.kind, sweep.base_data, sweep.base_dirs, case)
