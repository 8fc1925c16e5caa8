"""Gaps before the sixth audit in the config models' bounds (mutants planted by hand, each
survived the suite): every expectation is the documented rule (docs/configs.md,
docs/config-reference.md, the models' field bounds), checked at the edge that a one-character
slip (``<`` for ``<=``) would move."""

from __future__ import annotations

import copy

import pytest
import yaml
from pydantic import ValidationError

from docopt_cli.config import SolveConfig
from docopt_cli.config.flight import AltitudeChoice
from tests.problems import CONFIGS

BASE = yaml.safe_load((CONFIGS / "air-taxi-whole.yaml").read_text())


def _config(**mission):
    data = copy.deepcopy(BASE)
    data["mission"].update(mission)
    return SolveConfig.model_validate(data)


def test_an_altitude_choice_of_one_altitude_is_refused():
    # "choose: the first altitude must be below the second": equal ends are no range
    with pytest.raises(ValidationError, match="the first altitude must be below the second"):
        AltitudeChoice(choose=(1000.0, 1000.0), step=100.0)
    with pytest.raises(ValidationError, match="the first altitude must be below the second"):
        _config(altitude={"choose": ["600 m", "600 m"], "step": "100 m"})
    # a range of one step is two candidates
    assert AltitudeChoice(choose=(1000.0, 1100.0), step=100.0).candidates == (1000.0, 1100.0)


def test_the_isa_range_of_candidate_altitudes_is_inclusive_at_both_ends():
    # docs/configs.md: "altitude ... geometric; -500 m to 20 km": both ends are altitudes,
    # a centimetre beyond either is not
    assert _config(altitude=["-500 m", "300 m"]).mission.altitude_candidates == (-500.0, 300.0)
    assert _config(altitude=["300 m", "20 km"]).mission.altitude_candidates == (300.0, 20e3)
    for beyond in ("-500.01 m", "20000.01 m"):
        with pytest.raises(ValidationError, match="outside the ISA's -500 to 20000 m"):
            _config(altitude=[beyond, "300 m"])


def test_an_arrival_flight_time_of_zero_is_refused():
    # docs/config-reference.md: flight_time is a flight time to meet, > 0 (take-off to landing
    # takes time); a window's "after" may be 0 (no earliest time)
    with pytest.raises(ValidationError, match="greater than 0"):
        _config(arrival={"flight_time": 0})
    assert _config(arrival={"flight_time": "1 s"}).mission.arrival.flight_time == 1.0
    assert _config(arrival={"after": 0, "before": "1 h"}).mission.arrival.after == 0.0


def test_the_contingency_is_at_most_half_the_trip():
    # ReserveConfig: contingency in [0, 0.5] of the trip's energy and fuel
    rule = {"rule": "easa-nco-helicopter"}
    assert _config(reserve={**rule, "contingency": 0.5}).mission.reserve.contingency == 0.5
    assert _config(reserve={**rule, "contingency": "50 %"}).mission.reserve.contingency == 0.5
    with pytest.raises(ValidationError, match=r"less than or equal to 0\.5"):
        _config(reserve={**rule, "contingency": 0.51})


def test_a_holding_reserve_holds_1500_ft_above_the_destination_by_default():
    # docs/whole-flight.md: "holding_altitude above the destination (1,500 ft by default,
    # EASA's height)"; 1,500 ft is 457.2 m (the international foot, 0.3048 m); NCO.OP.126's
    # helicopter reserve is 20 min at holding speed
    cfg = _config(reserve={"rule": "easa-nco-helicopter"})
    assert cfg.mission.reserve.holding_altitude == pytest.approx(1500 * 0.3048, abs=1e-12)
    r = cfg.core_reserve()
    assert (r.rule, r.minutes, r.speed) == ("easa-nco-helicopter", 20 * 60.0, "holding")
    assert r.holding_altitude == pytest.approx(1500 * 0.3048, abs=1e-12)
    assert (r.alternate, r.contingency, r.hybridization) == (0.0, 0.0, None)
    # and what a config sets goes through
    r = _config(reserve={"rule": "easa-nco-helicopter", "holding_altitude": "1000 ft",
                         "contingency": "5 %", "alternate": "12 km"}).core_reserve()
    assert r.holding_altitude == pytest.approx(304.8, abs=1e-9)
    assert (r.contingency, r.alternate) == (pytest.approx(0.05), 12e3)


def test_a_cruise_altitude_at_the_departure_plus_the_hover_height_is_allowed():
    # docs/whole-flight.md: with the departure and destination at the cruise altitude and no
    # climb the whole flight is the cruise; the config refuses only a cruise altitude *below*
    # the ends (with the hover height): 285 m + the 15 m hover is 300 m
    ok = _config(altitude="300 m", departure_elevation="285 m", destination_elevation="0 m")
    assert ok.mission.altitude == 300.0
    with pytest.raises(ValidationError, match="below the departure or destination"):
        _config(altitude="299.99 m", departure_elevation="285 m")
    # a list whose highest candidate is exactly at the floor is allowed too
    assert _config(altitude=["200 m", "300 m"],
                   destination_elevation="285 m").mission.altitude_candidates == (200.0, 300.0)


# --- the battery's and the wave drag's config (docs/configs.md) --------------------------------

E430 = yaml.safe_load((CONFIGS / "aircraft" / "e430.yaml").read_text())


def _aircraft(**keys):
    from docopt_cli.config.solve import AircraftConfig

    return AircraftConfig.model_validate({**E430, **keys})


def test_a_constant_battery_voltage_runs_from_1_v_to_100_kv():
    # docs/configs.md: "a number, 1 V to 100 kV (the paper's constant voltage)"
    assert _aircraft(battery_voltage="1 V").battery_voltage == 1.0
    assert _aircraft(battery_voltage="100 kV").battery_voltage == 1e5
    for bad in ("0.99 V", "100.001 kV"):
        with pytest.raises(ValidationError):
            _aircraft(battery_voltage=bad)


def test_a_voltage_table_runs_from_empty_to_full_strictly_increasing():
    # "{state_of_charge: [0, ..., 1], volts: [...]} (a table, linear between points)"
    ok = _aircraft(battery_voltage={"state_of_charge": [0, 0.5, 1], "volts": [100, 120, 140]})
    assert ok.open_circuit_voltage().at(0.75)[0] == pytest.approx(130.0)
    with pytest.raises(ValidationError, match="must run from 0 to 1"):
        _aircraft(battery_voltage={"state_of_charge": [0, 0.9], "volts": [100, 140]})
    with pytest.raises(ValidationError, match="must increase"):
        _aircraft(battery_voltage={"state_of_charge": [0, 0.5, 0.5, 1],
                                   "volts": [100, 110, 120, 140]})
    with pytest.raises(ValidationError, match=r"volts must lie in \(0, 100 kV\]"):
        _aircraft(battery_voltage={"state_of_charge": [0, 1], "volts": [0, 140]})
    assert _aircraft(battery_voltage={"state_of_charge": [0, 1],
                                      "volts": [1e-3, 1e5]}).open_circuit_voltage().values \
        == (1e-3, 1e5)


def test_a_voltage_range_may_be_flat_but_not_rise_as_it_empties():
    # "empty must not exceed full": equal ends are a constant voltage written as a range
    flat = _aircraft(battery_voltage={"full": "133.2 V", "empty": "133.2 V"})
    assert flat.open_circuit_voltage().values == (133.2, 133.2)
    with pytest.raises(ValidationError, match="empty must not exceed full"):
        _aircraft(battery_voltage={"full": "133.2 V", "empty": "133.3 V"})


def test_a_resistance_table_may_be_zero_and_up_to_1000_ohm():
    # ResistanceTable: "ohms must lie in [0, 1000]" (a lossless end of the table is allowed)
    ok = _aircraft(battery_resistance={"state_of_charge": [0, 1], "ohms": [0, 1000]})
    assert ok.battery_resistance.table().values == (0.0, 1000.0)
    with pytest.raises(ValidationError, match=r"ohms must lie in \[0, 1000\]"):
        _aircraft(battery_resistance={"state_of_charge": [0, 1], "ohms": [0, 1000.5]})


def test_the_woehler_curve_defaults_to_depth_0_8_and_exponent_1_5():
    # docs/configs.md: "{pack_price, cycle_life, at_depth, exponent} (USD, cycles, depth 0.8
    # and exponent 1.5 by default)"
    from docopt_cli.config.battery import WoehlerConfig

    core = WoehlerConfig(pack_price="20000 USD", cycle_life=3000).to_core()
    assert (core.pack_price, core.cycle_life, core.at_depth, core.exponent) == \
        (20000.0, 3000.0, 0.8, 1.5)


def test_the_wave_drag_bounds_are_open_where_the_model_says():
    # WaveDragConfig: thickness ratio in (0, 0.5), sweep in [0, 60) deg, airfoil factor in
    # (0.5, 1.2], 0.87 by default (Korn's conventional sections)
    from docopt_cli.config.battery import WaveDragConfig

    ok = WaveDragConfig(sweep="59.9 deg", thickness_ratio=0.499)
    assert ok.airfoil_factor == 0.87
    assert WaveDragConfig(sweep=0, thickness_ratio=0.1, airfoil_factor=1.2).airfoil_factor == 1.2
    for bad in (dict(sweep="60 deg", thickness_ratio=0.1),
                dict(sweep=10, thickness_ratio=0.5),
                dict(sweep=10, thickness_ratio=0.1, airfoil_factor=0.5)):
        with pytest.raises(ValidationError):
            WaveDragConfig(**bad)


def test_a_cut_off_between_the_empty_and_full_voltage_is_allowed():
    # "min_battery_voltage: must be below the full battery's voltage" (the full one, 400 V
    # here, not the empty one's 300 V)
    pack = {"battery_voltage": {"full": "400 V", "empty": "300 V"}}
    assert _aircraft(**pack, min_battery_voltage="350 V").min_battery_voltage == 350.0
    with pytest.raises(ValidationError, match="below the full battery's voltage"):
        _aircraft(**pack, min_battery_voltage="400 V")


def test_a_c_rate_is_a_current_of_that_many_capacities_an_hour():
    # 13.32 kWh at 133.2 V is 100 Ah = 360,000 C; 3 C is 300 A
    core = _aircraft(max_c_rate="3 /h", battery_resistance="0.01 ohm").to_core()
    assert core.battery.max_current == pytest.approx(300.0, rel=1e-12)
    assert core.battery.charge_capacity == pytest.approx(360000.0, rel=1e-12)


def test_the_empty_mass_must_be_below_the_maximum_take_off_mass():
    with pytest.raises(ValidationError, match="empty_mass must be below max_takeoff_mass"):
        _aircraft(empty_mass="472 kg")
    assert _aircraft(empty_mass="471.9 kg").empty_mass == 471.9


def test_the_least_vertical_rate_is_500_ft_per_minute_by_default():
    # docs: 500 ft/min, the rate air traffic control expects (AIM 4-4-10): 500 * 0.3048 / 60
    # = 2.54 m/s, and it reaches the core's flight plan
    cfg = _config()
    assert cfg.mission.min_vertical_rate == pytest.approx(2.54, abs=1e-12)
    assert cfg.flight_plan().min_vertical_rate == pytest.approx(2.54, abs=1e-12)


def test_a_hover_rises_at_most_1000_m_and_lasts_at_most_an_hour():
    # HoverConfig: height in [0, 1000] m, take-off and landing times in [0, 3600] s
    hover = {"takeoff": "1 h", "landing": 0, "height": "1000 m"}
    ok = _config(hover=hover, altitude="1500 m")
    assert (ok.mission.hover.takeoff, ok.mission.hover.height) == (3600.0, 1000.0)
    for bad in ({**hover, "height": "1000.5 m"}, {**hover, "takeoff": "3601 s"},
                {**hover, "landing": "3601 s"}):
        with pytest.raises(ValidationError, match="less than or equal to"):
            _config(hover=bad, altitude="1500 m")
