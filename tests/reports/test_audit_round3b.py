"""Tests written for the second audit of round three (docs/mutation-audit.md, "Round three,
second audit"): each against a reference of its own, for a mutant of
bench/mutation_audit_round3b.py the suite missed."""

from __future__ import annotations

import dataclasses

import pytest

from docopt_cli.flight import FlightPlan, solve_flight
from docopt_cli.flight.whole import isa_mission
from docopt_cli.model import CruiseMission, CruiseProblem
from docopt_cli.reports.summary import warnings_for
from tests.problems import E430, E430_COSTS


def _flight():
    ac = dataclasses.replace(E430, cl_max=1.5, max_power=40e3, max_climb_rate=4.0,
                             max_descent_rate=5.0, ceiling=2500.0)
    problem = isa_mission(CruiseProblem(ac, E430_COSTS, CruiseMission(
        30e3, 1.0, 4600.0, 342000.0, gravity=9.8, altitude=900.0)), 900.0)
    sol = solve_flight(problem, FlightPlan())
    assert sol.success
    return problem, sol


@pytest.fixture(scope="module")
def flight():
    return _flight()


def _row(h, doc, status="optimal"):
    return {"altitude_m": h, "doc_usd": doc, "status": status, "message": ""}


# --- mutant 42: the ceiling's warning is for the highest candidate under it --------------------

@pytest.mark.parametrize("others, want", [
    ([300.0, 600.0], "the highest candidate under the aircraft's ceiling (900 m)"),
    ([1200.0, 1500.0], "the lowest feasible candidate (900 m)"),
])
def test_the_ceiling_warning_is_for_the_highest_candidate_under_it(flight, others, want):
    problem, sol = flight
    table = [_row(h, sol.doc_usd + 1.0) for h in others] + [_row(900.0, sol.doc_usd),
                                                            _row(3000.0, None, "above_ceiling")]
    warned = [w for w in warnings_for(dataclasses.replace(sol, altitudes=tuple(table)), problem)
              if "cheapest cruise altitude" in w]
    assert len(warned) == 1 and want in warned[0]
