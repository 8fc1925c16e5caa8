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
