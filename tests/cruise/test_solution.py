"""CruiseSolution's totals against its own profile, and the Status values of summary.json."""

from __future__ import annotations

import dataclasses
import json
import math

import pytest

from docopt_cli.cruise import CruiseSolution, Status, solve_cruise
from docopt_cli.model import Costs, CruiseProblem
from tests.problems import KWH, e430_problem, efanx_problem


@pytest.mark.parametrize("make", [
    lambda: efanx_problem(0.3653),  # hybrid: fuel, charge and all three DOC terms non-zero
    lambda: e430_problem(distance=200e3, initial_charge=36000.0),  # battery_depleted, profile
])
def test_totals_are_the_profile_end_values(make):
    p = make()
    s = solve_cruise(p)
    assert s.has_profile
    # Each total is the end value of its profile column; the fuel mass uses the mission's g
    # (9.8 here, as in the paper), not standard gravity.
    assert s.doc_usd == pytest.approx(s.doc_time[-1] + s.doc_electricity[-1] + s.doc_fuel[-1],
                                      rel=1e-15)
    assert s.doc_usd == pytest.approx(s.doc[-1], rel=1e-15)
    assert s.total_doc == s.doc_usd
    assert s.flight_time == pytest.approx(s.time[-1], rel=1e-15)
    assert p.mission.gravity == 9.8
    assert s.fuel_mass == pytest.approx((s.weight[0] - s.weight[-1]) / 9.8, rel=1e-15)
    assert s.charge_used == pytest.approx(s.charge[0] - s.charge[-1], rel=1e-15)
    # The profile starts where the mission does.
    assert s.time[0] == 0.0 and s.doc[0] == 0.0
    assert s.weight[0] == p.mission.initial_weight
    assert s.charge[0] == p.mission.initial_charge
    if p.aircraft.hybridization < 1:
        assert s.fuel_mass > 0 and s.charge_used > 0 and s.doc_fuel[-1] > 0


def test_totals_are_nan_without_a_profile():
    # Free electricity for an all-electric aircraft: no optimum, no profile.
    p = efanx_problem()
    p = CruiseProblem(dataclasses.replace(p.aircraft, hybridization=1.0),
                      Costs(0.5, 0.0, 0.1 / KWH), p.mission)
    s = solve_cruise(p)
    assert s.status == Status.NO_OPTIMUM and not s.has_profile and not s.success
    for total in (s.doc_usd, s.total_doc, s.flight_time, s.fuel_mass, s.charge_used):
        assert math.isnan(total)


def test_status_values_are_the_strings_of_summary_json():
    # docs/solve.md: summary.json's solver.status; the strings scripts compare with.
    expected = {
        Status.OPTIMAL: "optimal",
        Status.BATTERY_DEPLETED: "battery_depleted",
        Status.BELOW_EMPTY_WEIGHT: "below_empty_weight",
        Status.NO_OPTIMUM: "no_optimum",
        Status.SHOOTING_FAILED: "shooting_failed",
        Status.ENVELOPE_EMPTY: "envelope_empty",
    }
    for status, text in expected.items():
        assert status == text and status.value == text and str(status) == text
        assert f"{status}" == text
        assert json.dumps(status) == json.dumps(text)
        assert json.dumps({"status": status}) == f'{{"status": "{text}"}}'
        assert Status(text) is status


def test_success_is_status_optimal():
    s = solve_cruise(efanx_problem(0.3653))
    assert s.status == Status.OPTIMAL and s.success
    for status in Status:
        other = dataclasses.replace(s, status=status)
        assert isinstance(other, CruiseSolution)
        assert other.success is (status == Status.OPTIMAL)
    # A mission that fails but still has its profile is not a success.
    depleted = solve_cruise(e430_problem(distance=200e3, initial_charge=36000.0))
    assert depleted.status == Status.BATTERY_DEPLETED and depleted.has_profile
    assert not depleted.success
