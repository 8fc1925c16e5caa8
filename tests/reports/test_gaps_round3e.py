"""Gaps in the summaries' warnings found before the fifth audit: the shadow prices said in the
units the warnings name (1 kWh = 3.6e6 J; a kilogram weighs g newtons), the binding battery
called a reserve only when there is one, and the Mach warning only without a Mach limit."""

from __future__ import annotations

import dataclasses

import pytest

import docopt_cli as d
from docopt_cli.reports.summary import warnings_for
from tests.problems import efanx_problem

R = dataclasses.replace


@pytest.fixture(scope="module")
def efanx():
    problem = efanx_problem()
    return problem, d.solve_cruise(problem)


def _one(warnings, start):
    found = [w for w in warnings if w.startswith(start)]
    assert len(found) == 1, warnings
    return found[0]


def test_a_binding_battery_is_priced_per_kilowatt_hour(efanx):
    problem, sol = efanx
    # 2.5e-8 USD/J is 2.5e-8 * 3.6e6 = 0.0900 USD/kWh
    text = _one(warnings_for(R(sol, battery_shadow_price=2.5e-8), problem), "the battery")
    assert text.endswith("as if battery energy cost 0.0900 USD/kWh more")


@pytest.mark.parametrize(("reserve", "start"), [
    (0.0, "the battery's charge binds (without it the optimum would run the battery flat)"),
    (1.0, "the battery reserve binds"),
    (36000.0, "the battery reserve binds")])
def test_a_binding_battery_is_called_a_reserve_only_when_there_is_one(efanx, reserve, start):
    problem, sol = efanx
    p = R(problem, mission=R(problem.mission, reserve_charge=reserve))
    text = _one(warnings_for(R(sol, battery_shadow_price=1e-8), p), "the battery")
    assert text.startswith(start + ":")


def test_fuel_on_board_that_binds_is_priced_per_kilogram(efanx):
    problem, sol = efanx
    # 0.01 USD/N at g = 9.8 m/s^2 (the paper's, efanx_problem's) is 0.098 USD a kilogram
    assert problem.mission.gravity == 9.8
    text = _one(warnings_for(R(sol, fuel_shadow_price=0.01), problem), "the fuel on board")
    assert text.endswith("each kg left at the destination were worth 0.098 USD")
    assert not [w for w in warnings_for(sol, problem) if w.startswith("the fuel on board")]


def test_the_mach_warning_is_given_without_a_mach_limit_only(efanx):
    # README: the international scenario "reaches Mach 0.87 at 10000 m: past the
    # drag-divergence Mach of most airframes"; with aircraft.max_mach set, the limit is the
    # user's and no warning is given
    problem, sol = efanx
    text = _one(warnings_for(sol, problem), "the optimum reaches Mach")
    assert text.startswith("the optimum reaches Mach 0.87 at 10000 m")
    capped = R(problem, aircraft=R(problem.aircraft, max_mach=0.9))
    assert not [w for w in warnings_for(sol, capped) if "reaches Mach" in w]


def test_every_row_of_every_csv_ends_with_the_runs_id(efanx):
    # docs/guarantees.md: "Every file of a run carries the same run_id (a field of
    # summary.json, the last column of every CSV)"
    import csv
    import io

    import numpy as np

    from docopt_cli.reports.formats import path_csv, profile_csv

    _, sol = efanx
    for text in (profile_csv(sol, run_id="r-42"),
                 path_csv(np.array([[0.0, 0.0], [3.0, 4.0], [6.0, 8.0]]), run_id="r-42")):
        rows = list(csv.reader(io.StringIO(text)))
        assert rows[0][-1] == "run_id"
        assert len(rows) > 2 and all(row[-1] == "r-42" for row in rows[1:])
        assert {len(row) for row in rows} == {len(rows[0])}
