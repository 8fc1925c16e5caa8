"""Gaps before the sixth audit in summary.json's figures (mutants planted by hand): each field
is the definition docs/solve.md and docs/wind.md give it (a DOC rate by the hour, the mean
ground speed as the distance over the time, the slowest airspeed of the flight in the air,
not of its hovers, a lift coefficient past 1.4 warned of), worked out here from the solution's
own arrays by plain arithmetic."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from docopt_cli.flight import FlightPlan, Hover, solve_flight
from docopt_cli.reports.summary import solve_summary, warnings_for
from tests.flight.test_whole import isa, taxi

R = dataclasses.replace


@pytest.fixture(scope="module")
def flight():
    problem = taxi()
    sol = solve_flight(problem, FlightPlan(0.0, 0.0, Hover(30.0, 45.0, 15.0)))
    assert sol.success
    return problem, sol


def test_a_whole_flights_summary_figures_are_their_definitions(flight):
    problem, sol = flight
    s = solve_summary(sol, problem)
    t = float(sol.time[-1])
    assert s["flight_time_s"] == pytest.approx(t, rel=1e-12)
    assert s["doc_per_hour_usd"] == pytest.approx(s["doc_usd"] / t * 3600.0, rel=1e-12)
    assert s["mean_ground_speed_mps"] == pytest.approx(40e3 / t, rel=1e-9)
    # the hovers' rows have no airspeed: the slowest airspeed is the slowest in the air
    flying = sol.airspeed[sol.airspeed > 0]
    assert np.any(sol.airspeed == 0.0)
    assert s["min_airspeed_mps"] == float(flying.min()) > 0.0
    assert s["max_airspeed_mps"] == float(sol.airspeed.max())
    # the paper's battery: the final state of charge is the charge left over the capacity
    assert s["final_state_of_charge"] == pytest.approx(
        float(sol.charge[-1]) / problem.aircraft.battery_charge_capacity, rel=1e-12)


def test_a_lift_coefficient_past_1_4_is_warned_of(flight):
    # C_L = 2 W / (rho v^2 S) at each flying sample (the ISA's density at its altitude, by
    # hand); a wing area scaled to put the largest at 1.41, then 1.39 (the threshold is 1.4)
    problem, sol = flight
    flying = sol.airspeed > 0
    rho = np.array([isa(h)[0] for h in sol.altitude[flying]])
    s = problem.aircraft.wing_area
    cl = float(np.max(2 * sol.weight[flying] / (rho * sol.airspeed[flying] ** 2 * s)))
    assert cl < 1.4
    assert not [w for w in warnings_for(sol, problem) if "lift coefficient" in w]
    for target, said in ((1.41, True), (1.39, False)):
        ac = R(problem.aircraft, wing_area=s * cl / target)
        got = [w for w in warnings_for(sol, R(problem, aircraft=ac)) if "lift coefficient" in w]
        assert bool(got) is said, (target, got)
        if said:
            assert got == ["the optimum needs a lift coefficient of 1.41: near or past stall "
                           "for most wings"]



def test_one_feasible_candidate_under_the_ceiling_is_no_choice_to_warn_of():
    # the altitude warnings compare the cheapest with the others: with one feasible candidate
    # (900 m) and the rest above the ceiling, no "cheapest cruise altitude" is said
    from tests.reports.test_audit_round3b import _flight, _row

    problem, sol = _flight()
    table = (_row(900.0, sol.doc_usd), _row(3000.0, None, "above_ceiling"),
             _row(3300.0, None, "above_ceiling"))
    warned = [w for w in warnings_for(R(sol, altitudes=table), problem)
              if "cheapest cruise altitude" in w]
    assert warned == []


@pytest.mark.parametrize(("mach", "said"), [(0.82, True), (0.79, False)])
def test_a_cruise_past_mach_0_8_without_a_mach_limit_is_warned_of(mach, said):
    # "past the drag-divergence Mach of most airframes": the warning starts past Mach 0.8; the
    # E-Fan X cruise with its airspeeds scaled so that the fastest is Mach 0.82 or 0.79, the
    # speed of sound at 8,000 m by hand from the ISA (tests/flight/test_whole.py's isa)
    import math

    import docopt_cli as d
    from tests.problems import efanx_problem

    problem = efanx_problem()
    problem = R(problem, mission=R(problem.mission, altitude=8000.0))
    sol = d.solve_cruise(problem)
    temperature = 288.15 - 0.0065 * 8000.0
    sound = math.sqrt(1.4 * 287.05287 * temperature)
    scaled = R(sol, airspeed=sol.airspeed * (mach * sound / float(sol.airspeed.max())))
    got = [w for w in warnings_for(scaled, problem) if "the optimum reaches Mach" in w]
    assert bool(got) is said, got
    if said:
        assert got[0].startswith("the optimum reaches Mach 0.82 at 8000 m")


def test_the_largest_current_and_the_lowest_voltage_are_over_the_whole_profile():
    # the E430 cruise on a pack that sags from 140 V to 120 V with 0.05 ohm: the current rises
    # along the route as the voltage falls, so the largest is not the first; the summary's
    # max_current_a and min_voltage_v are the extremes of the profile's columns
    import docopt_cli as d
    from docopt_cli.battery import Battery, Table
    from tests.problems import e430_problem

    base = e430_problem()
    pack = Battery(Table((0.0, 1.0), (120.0, 140.0)), Table.constant(0.05),
                   base.aircraft.battery_charge_capacity)
    problem = R(base, aircraft=R(base.aircraft, battery=pack))
    sol = d.solve_cruise(problem)
    assert sol.success
    assert sol.current[-1] > sol.current[0]
    s = solve_summary(sol, problem)
    assert s["max_current_a"] == float(sol.current.max())
    assert s["min_voltage_v"] == float(sol.terminal_voltage.min())
    # the terminal voltage is the open-circuit one less I R, by hand at the end
    soc = float(sol.charge[-1]) / pack.charge_capacity
    assert float(sol.terminal_voltage[-1]) == pytest.approx(
        120.0 + 20.0 * soc - 0.05 * float(sol.current[-1]), rel=1e-12)


@pytest.mark.parametrize(("rise", "said"), [(0.100, False), (0.115, True)])
def test_the_korn_warning_starts_at_drag_divergence_not_at_the_critical_mach(rise, said):
    # docs/physics.md: drag divergence is "Mcrit + 0.108, where dCD/dM reaches 0.1" ((0.1 /
    # 80)^(1/3) from the Korn quartic 20 (M - Mcrit)^4), "past it the model is an
    # extrapolation": a cruise 0.100 past its critical Mach is not warned of, one 0.115 past
    # it is. The E-Fan X cruise with its airspeeds scaled (by bisection) to that rise
    import docopt_cli as d
    from docopt_cli.model import WaveDrag
    from docopt_cli.reports.summary import max_mach_drag_rise
    from tests.problems import efanx_problem

    base = efanx_problem()
    problem = R(base, aircraft=R(base.aircraft, wave_drag=WaveDrag(0.26, 0.12, 0.87)),
                mission=R(base.mission, altitude=8000.0))
    sol = d.solve_cruise(problem)
    assert sol.success

    def scaled(k):
        return R(sol, airspeed=sol.airspeed * k)

    lo, hi = 0.5, 2.0
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if max_mach_drag_rise(scaled(mid), problem) < rise else (lo, mid)
    flown = scaled(0.5 * (lo + hi))
    assert max_mach_drag_rise(flown, problem) == pytest.approx(rise, abs=1e-9)
    got = [w for w in warnings_for(flown, problem) if "past the critical Mach number" in w]
    assert bool(got) is said, got
