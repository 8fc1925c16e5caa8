"""Gaps in the tests of the solution's totals, statuses and messages found before the fifth
audit, against references of their own: the Status docstrings (what each status means),
docs/errors.md (every infeasible mission is exit 3), docopt_cli.units.readable's docstring, and
totals computed by hand from the arrays."""

from __future__ import annotations

import math

import numpy as np
import pytest

from docopt_cli.cruise.solution import MESSAGES, CruiseSolution, Status, status_message
from docopt_cli.units import readable

# Each reason's status, read from what its message says against the Status docstrings:
# BATTERY_DEPLETED "the battery runs flat (or below its reserve)", BELOW_EMPTY_WEIGHT "the
# weight falls below the empty or zero-fuel mass", NO_OPTIMUM "the DOC has no minimum",
# SHOOTING_FAILED "did not converge" (no verdict), ENVELOPE_EMPTY "no airspeed satisfies the
# aircraft's limits somewhere", PHASE_INFEASIBLE a climb, descent or hover that cannot be flown
# or leaves no cruise, ARRIVAL_INFEASIBLE "no profile meets the arrival time".
MEANING = {
    "optimal": Status.OPTIMAL,
    "no_cruise": Status.OPTIMAL,  # "optimal profile found: ... no cruise between"
    "free_energy": Status.NO_OPTIMUM,
    "free_fuel": Status.NO_OPTIMUM,
    "infinitely_slow": Status.NO_OPTIMUM,
    "weight_dearer_than_fuel": Status.NO_OPTIMUM,
    "charge_pays_off": Status.NO_OPTIMUM,
    "shooting_failed": Status.SHOOTING_FAILED,
    "numerical_failure": Status.SHOOTING_FAILED,
    "weather_unsettled": Status.SHOOTING_FAILED,
    "arrival_unsettled": Status.SHOOTING_FAILED,
    "phases_unsettled": Status.SHOOTING_FAILED,
    "no_headway": Status.ENVELOPE_EMPTY,
    "envelope_empty": Status.ENVELOPE_EMPTY,
    "battery_short": Status.ENVELOPE_EMPTY,  # no admissible airspeed within the pack's power
    "weight_exhausted": Status.BELOW_EMPTY_WEIGHT,
    "fuel_exhausted": Status.BELOW_EMPTY_WEIGHT,
    "floor_unreachable": Status.BELOW_EMPTY_WEIGHT,
    "battery_depleted": Status.BATTERY_DEPLETED,
    "reserve_unreachable": Status.BATTERY_DEPLETED,
    "reserve_no_optimum": Status.BATTERY_DEPLETED,
    "hover_battery_short": Status.BATTERY_DEPLETED,
    "flight_battery_short": Status.BATTERY_DEPLETED,
    "phase_infeasible": Status.PHASE_INFEASIBLE,
    "flight_too_short": Status.PHASE_INFEASIBLE,
    "arrival_infeasible": Status.ARRIVAL_INFEASIBLE,
}


def test_every_reason_has_the_status_its_message_describes():
    assert set(MESSAGES) == set(MEANING)
    wrong = {r: (MESSAGES[r][0].value, MEANING[r].value) for r in MESSAGES
             if MESSAGES[r][0] != MEANING[r]}
    assert wrong == {}


def test_the_status_values_are_the_strings_of_summary_json():
    # docs/weather.md and docs/whole-flight.md name these in summary.json's status
    assert {s.value for s in Status} == {
        "optimal", "battery_depleted", "below_empty_weight", "no_optimum", "shooting_failed",
        "envelope_empty", "phase_infeasible", "arrival_infeasible"}
    assert str(Status.SHOOTING_FAILED) == "shooting_failed"


def _solution(status=Status.OPTIMAL, gravity=9.80665):
    x = np.linspace(0.0, 1e5, 5)
    w = np.array([5e4, 4.9e4, 4.8e4, 4.7e4, 4.6e4])
    q = np.array([3.6e5, 3.0e5, 2.4e5, 1.8e5, 1.2e5])
    t = x / 50.0
    z = np.zeros(5)
    return CruiseSolution(status, "m", x, t, np.full(5, 50.0), w, q, z, t * 0.5, t * 0.1,
                          t * 0.2, gravity=gravity,
                          doc_battery_wear=np.linspace(0.0, 3.0, 5))


def test_the_totals_are_those_of_the_arrays_by_hand():
    s = _solution(gravity=9.8)
    assert s.flight_time == pytest.approx(2000.0)
    assert s.charge_used == pytest.approx(2.4e5)  # 3.6e5 - 1.2e5 C drawn, positive
    assert s.fuel_mass == pytest.approx(4e3 / 9.8)  # by the mission's own gravity
    # the DOC is its three parts plus the battery's wear (docs/guarantees.md: the sum)
    assert s.doc_usd == pytest.approx(2000.0 * (0.5 + 0.1 + 0.2) + 3.0)
    assert s.success and s.has_profile
    failed = _solution(Status.BATTERY_DEPLETED)
    assert not failed.success and failed.has_profile


def test_a_solution_without_a_profile_has_no_totals():
    e = np.empty(0)
    s = CruiseSolution(Status.NO_OPTIMUM, "m", e, e, e, e, e, e, e, e, e)
    assert not s.has_profile and not s.success
    for value in (s.doc_usd, s.flight_time, s.charge_used, s.fuel_mass):
        assert math.isnan(value)


@pytest.mark.parametrize(("value", "decimals", "text"), [
    (0.001, 3, "0.001"), (0.001, 1, "0.0"), (0.00099, 3, "0.00099"), (-0.001, 3, "-0.001"),
    (999_999_999.0, 1, "999999999.0"), (1e9, 1, "1e+09"), (2.5e6, 1, "2500000.0"),
    (0.0, 2, "0.00"), (1.5e-7, 1, "1.5e-07"), (-3e12, 1, "-3e+12")])
def test_readable_numbers_are_fixed_point_from_a_thousandth_to_a_billion(value, decimals, text):
    # units.readable: "fixed-point with decimals in the range people read (1e-3 to 1e9), else
    # three significant digits in exponent form"
    assert readable(value, decimals) == text


def test_a_message_shows_outlandish_numbers_in_three_digits_and_plain_ones_as_formatted():
    status, text = status_message("battery_depleted", what="runs flat", at_km=2.5e6,
                                  length_km=4e12, need_ah=1.5e-9, have_ah=100.0)
    assert status is Status.BATTERY_DEPLETED
    assert text == ("the battery runs flat at 2500000.000 km of 4e+12 km (it would need "
                    "1.5e-09 Ah, 100.0 Ah on board)")


# --- the pack's power limit and its name, against a brute force ---------------------------------

from docopt_cli.battery import Battery, Table, discharge_current, power_limit  # noqa: E402


def _brute_limit(v, r, i_max, v_min):
    """The largest terminal power (V - R I) I over a fine grid of admissible currents, and
    which of docs/physics.md's limits stops it: the current limit, the terminal-voltage floor,
    or V^2 / 4R (the matched load)."""
    top = v / (2 * r) if r > 0 else (i_max if i_max is not None else 1e6)
    caps = {"battery_max_power": top if r > 0 else np.inf}
    if i_max is not None:
        caps["max_battery_current"] = i_max
    if v_min is not None:
        caps["min_battery_voltage"] = (v - v_min) / r if r > 0 else (0.0 if v < v_min
                                                                      else np.inf)
    i_best = max(0.0, min(caps.values()))
    grid = np.linspace(0.0, i_best, 200_001)
    p = ((v - r * grid) * grid).max()
    name = min(caps, key=caps.get)
    return p, name


@pytest.mark.parametrize(("v", "r", "i_max", "v_min"), [
    (400.0, 0.1, 300.0, None),     # current limit far below the matched load's 2,000 A
    (400.0, 0.1, None, 350.0),     # voltage floor: 500 A
    (400.0, 0.1, None, None),      # the matched load: 400 kW at 2,000 A
    (400.0, 0.1, 600.0, 360.0),    # the floor (400 A) before the current limit (600 A)
    (400.0, 0.1, 350.0, 360.0),    # the current limit (350 A) before the floor (400 A)
    (133.2, 0.08, 3000.0, 50.0),   # the matched load (832.5 A) before both
])
def test_the_packs_power_limit_and_its_name_match_a_brute_force(v, r, i_max, v_min):
    battery = Battery(Table.constant(v), Table.constant(r), 3.6e5, i_max, v_min)
    p, _, name = power_limit(battery, v, r)
    want_p, want_name = _brute_limit(v, r, i_max, v_min)
    assert p == pytest.approx(want_p, rel=1e-9)
    assert name == want_name


def test_a_pack_without_resistance_below_its_voltage_floor_delivers_nothing():
    battery = Battery(Table.constant(300.0), Table.constant(0.0), 3.6e5, None, 320.0)
    assert power_limit(battery, 300.0, 0.0)[0] == 0.0
    assert power_limit(battery, 300.0, 0.0)[2] == "min_battery_voltage"
    # at the floor itself the pack may still be drawn (no resistance: no sag)
    assert power_limit(battery, 320.0, 0.0) == (math.inf, 0.0, None)


@pytest.mark.parametrize(("p", "v", "r"), [(1e5, 400.0, 0.1), (3.9e5, 400.0, 0.1),
                                           (5e3, 133.2, 0.08), (2e4, 300.0, 0.0)])
def test_the_discharge_current_is_the_smaller_root_of_the_terminal_power(p, v, r):
    # docs/physics.md: the current is the smaller root of P = (V_oc - I R) I
    i = discharge_current(p, v, r)
    assert (v - r * i) * i == pytest.approx(p, rel=1e-12)
    if r > 0:
        assert i <= v / (2 * r)
        assert i == pytest.approx((v - math.sqrt(v * v - 4 * r * p)) / (2 * r), rel=1e-9)


def test_a_table_goes_on_past_its_ends_but_never_below_a_tenth_of_the_end_value():
    # battery.Table.at: "beyond [0, 1] the end pieces go on ..., but never below a tenth of the
    # end value": 100 V at empty, 200 V full, linear
    t = Table((0.0, 1.0), (100.0, 200.0))
    assert t.at(0.25) == (125.0, 100.0)
    assert t.at(-0.5) == (50.0, 100.0)       # the end piece goes on
    assert t.at(-2.0) == (10.0, 0.0)         # 100 - 200 = -100: held at a tenth of 100 V
    assert t.at(-0.95) == (10.0, 0.0)        # 100 - 95 = 5 V, below a tenth: held at 10 V
    assert t.at(-0.85) == (pytest.approx(15.0), 100.0)  # 15 V, above a tenth: goes on
    assert t.at(1.5) == (250.0, 100.0)
    falling = Table((0.0, 1.0), (2.0, 0.5))  # a resistance falling with the charge
    assert falling.at(1.5) == (pytest.approx(0.05), 0.0)  # -0.25: held at 0.1 * 0.5 ohm
