"""Config loading: validation messages, section files, YAML safety."""

from __future__ import annotations

import textwrap

import pytest

from docopt_cli.config import ConfigError, SolveConfig, load_config
from tests.problems import CONFIGS, EFANX, EFANX_COSTS, efanx_problem


def test_shipped_config_matches_paper_tables():
    cfg = load_config(CONFIGS / "efanx.yaml", SolveConfig)
    p = cfg.problem()
    ref = efanx_problem(0.4135)
    assert p.aircraft == EFANX.__class__(**{**EFANX.__dict__, "name": "Airbus E-Fan X"})
    for field in ("time", "electricity", "fuel"):
        assert getattr(p.costs, field) == pytest.approx(getattr(EFANX_COSTS, field), rel=1e-12)
    assert p.mission == ref.mission


def _write(tmp_path, text, name="c.yaml"):
    path = tmp_path / name
    path.write_text(textwrap.dedent(text))
    return path


BASE = """\
aircraft: {aircraft}
costs: {{time: 1800 USD/h, electricity: 0.06 USD/kWh, fuel: 0.115 USD/kWh}}
mission: {{distance: 450 km, altitude: 10 km, initial_weight: 430000 N,
           initial_charge: 1516000 C{extra}}}
"""


def _aircraft(**over):
    fields = dict(wing_area="77.3 m^2", cd0=0.028, cd2=0.026, tsfc="2.55e-5 kg/N/s",
                  battery_voltage="3000 V", battery_capacity="1560 kWh",
                  electrical_efficiency=0.9, hybridization=0.25)
    fields.update(over)
    return "{" + ", ".join(f"{k}: {v}" for k, v in fields.items() if v is not None) + "}"


def _problems(tmp_path, text):
    with pytest.raises(ConfigError) as info:
        load_config(_write(tmp_path, text), SolveConfig)
    return info.value.problems


def test_isa_density_when_not_given(tmp_path):
    cfg = load_config(_write(tmp_path, BASE.format(aircraft=_aircraft(), extra="")))
    assert cfg.problem().mission.air_density == pytest.approx(0.41351, abs=1e-5)  # ISA table


def test_initial_mass_uses_gravity(tmp_path):
    text = BASE.format(aircraft=_aircraft(), extra=", gravity: 9.8").replace(
        "initial_weight: 430000 N", "initial_mass: 40 t")
    assert load_config(_write(tmp_path, text)).problem().mission.initial_weight == 40000 * 9.8


@pytest.mark.parametrize("over, phrase", [
    (dict(wing_area="77 kg"), "aircraft.wing_area: '77 kg' has dimensions of [mass]"),
    (dict(wing_area=-1), "aircraft.wing_area: Input should be greater than 0"),
    (dict(electrical_efficiency=1.2), "aircraft.electrical_efficiency: Input should be less"),
    (dict(hybridization=2), "aircraft.hybridization"),
    (dict(wing_aera=70), "aircraft.wing_aera: unknown key; did you mean 'wing_area'?"),
    (dict(cd0=None), "aircraft.cd0: required field is missing"),
    (dict(hybridization=0.5, tsfc=0), "aircraft.tsfc: must be > 0 when hybridization < 1"),
])
def test_aircraft_errors_name_the_field(tmp_path, over, phrase):
    problems = _problems(tmp_path, BASE.format(aircraft=_aircraft(**over), extra=""))
    assert any(phrase in p for p in problems), problems


def test_both_energy_prices_zero(tmp_path):
    text = BASE.format(aircraft=_aircraft(), extra="").replace(
        "electricity: 0.06 USD/kWh, fuel: 0.115 USD/kWh", "electricity: 0, fuel: 0")
    assert any("costs: electricity and fuel prices are both zero" in p
               for p in _problems(tmp_path, text))


def test_charge_above_capacity(tmp_path):
    text = BASE.format(aircraft=_aircraft(), extra="").replace("1516000 C", "600 A*h")
    assert any("mission.initial_charge" in p and "exceeds the battery capacity" in p
               for p in _problems(tmp_path, text))


def test_weight_and_mass_both_given(tmp_path):
    text = BASE.format(aircraft=_aircraft(), extra=", initial_mass: 40 t")
    assert any("exactly one of initial_weight and initial_mass" in p
               for p in _problems(tmp_path, text))


def test_section_from_file_and_error_names_the_file(tmp_path):
    (tmp_path / "ac.yaml").write_text("wing_area: 77 kg\ncd0: 0.028\ncd2: 0.026\n"
                                      "battery_voltage: 3000\nbattery_capacity: 1560 kWh\n"
                                      "electrical_efficiency: 0.9\nhybridization: 1\n")
    problems = _problems(tmp_path, BASE.format(aircraft="ac.yaml", extra=""))
    assert any(p.startswith("aircraft.wing_area:") and "ac.yaml" in p for p in problems)


def test_a_section_file_must_hold_the_section_not_another_reference(tmp_path):
    # Only the main config names section files; a section file holding a string (which once
    # started a chain of references, and echoed the text of whatever file it named) is refused
    # without repeating its contents.
    (tmp_path / "a.yaml").write_text("b.yaml\n")
    (tmp_path / "b.yaml").write_text("secret: text\n")
    problems = _problems(tmp_path, BASE.format(aircraft="a.yaml", extra=""))
    assert any("must hold a mapping of fields, not a str" in p for p in problems)
    assert not any("b.yaml" in p or "secret" in p for p in problems)


def test_a_config_naming_itself_is_a_reference_loop(tmp_path):
    problems = _problems(tmp_path, BASE.format(aircraft="c.yaml", extra=""))
    assert any("reference loop" in p for p in problems)


def test_missing_reference(tmp_path):
    problems = _problems(tmp_path, BASE.format(aircraft="nowhere.yaml", extra=""))
    assert any("aircraft: referenced file 'nowhere.yaml' not found" in p for p in problems)


@pytest.mark.parametrize("text, phrase", [
    ("- 1\n- 2\n", "must be a mapping of sections"),
    ("", "is empty"),
    ("aircraft: {a: 1\n", "invalid YAML"),
    ("a: 1\na: 2\n", "duplicate key 'a'"),
    ("a: !!python/object:os.system {}\n", "not allowed"),
])
def test_yaml_problems(tmp_path, text, phrase):
    problems = _problems(tmp_path, text)
    assert any(phrase in p for p in problems), problems


def test_alias_bomb_is_rejected_quickly(tmp_path):
    lines = ['a0: &a0 ["x","x","x","x","x","x","x","x","x","x"]']
    for i in range(1, 9):
        lines.append(f"a{i}: &a{i} [" + ",".join([f"*a{i - 1}"] * 10) + "]")
    problems = _problems(tmp_path, "\n".join(lines) + "\n")
    assert any("expands to more than" in p for p in problems)


def test_syntax_error_has_line_and_column(tmp_path):
    problems = _problems(tmp_path, "aircraft:\n  wing_area: [1, 2\ncosts: 3\n")
    assert any("line" in p and "column" in p for p in problems)
