"""The third audit of round three (docs/mutation-audit.md, "Round three, third audit"): the
summary's battery totals over a whole flight, whose least terminal voltage is in its climb."""

from __future__ import annotations

import dataclasses

import numpy as np

from docopt_cli.battery import Battery, Table
from docopt_cli.flight import FlightPlan, solve_flight
from docopt_cli.reports.summary import solve_summary
from tests.flight.test_whole import TAXI, taxi

# --- mutant 50: the least voltage of the flight --------------------------------------------------

def test_the_least_terminal_voltage_is_the_flights_not_the_landings():
    # V = V_oc - I R: the climb draws the most current, so the least voltage is there, above
    # what the pack shows at landing; the summary's min_voltage_v is the least over the flight
    r = 0.2
    pack = Battery(Table((0.0, 1.0), (700.0, 820.0)), Table.constant(r),
                   TAXI.battery_charge_capacity)
    problem = dataclasses.replace(taxi(), aircraft=dataclasses.replace(TAXI, battery=pack))
    sol = solve_flight(problem, FlightPlan(0.0, 0.0))
    assert sol.success
    voc = 700.0 + 120.0 * sol.charge / TAXI.battery_charge_capacity
    by_hand = voc - sol.current * r
    least = float(np.min(by_hand))
    assert least < float(by_hand[-1]) - 10.0  # the climb's sag, not the landing's voltage
    summary = solve_summary(sol, problem)
    assert abs(summary["min_voltage_v"] - least) <= 5e-3 * least
    assert summary["max_current_a"] == float(np.max(sol.current))
