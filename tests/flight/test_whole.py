"""The whole flight (issue 23) against what can be checked without the solver: the level-cruise
limit, hover by hand, each layer's optimum by brute force, the arrival time by a bisection by
hand, and each reserve rule by flying it independently."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from docopt_cli.cruise import solve_cruise
from docopt_cli.flight import Arrival, FlightPlan, Hover, Reserve, fly, solve_flight
from docopt_cli.flight.reserve import RULES
from docopt_cli.flight.vertical import MIN_VERTICAL_RATE, Prices, vertical_phase
from docopt_cli.flight.whole import isa_mission
from docopt_cli.model import Aircraft, Costs, CruiseMission, CruiseProblem, Vtol
from tests.problems import E430, E430_COSTS, EFANX, EFANX_COSTS, KWH

G0, R_AIR = 9.80665, 287.05287


def isa(z):
    """ISA density and speed of sound at geometric altitude z (troposphere and above), for the
    tests' own arithmetic."""
    h = 6356766.0 * z / (6356766.0 + z)
    if h <= 11000.0:
        t = 288.15 - 0.0065 * h
        p = 101325.0 * (t / 288.15) ** (G0 / (0.0065 * R_AIR))
    else:
        t = 216.65
        p = 101325.0 * (216.65 / 288.15) ** (G0 / (0.0065 * R_AIR)) * \
            math.exp(-G0 * (h - 11000.0) / (R_AIR * t))
    return p / (R_AIR * t), math.sqrt(1.4 * R_AIR * t)


EFANX_CLIMB = dataclasses.replace(EFANX, cl_max=1.5, max_mach=0.73, max_power=9e6,
                                  max_climb_rate=15.24, max_descent_rate=15.24)
E430_CLIMB = dataclasses.replace(E430, cl_max=1.5, max_power=40e3, max_climb_rate=4.0,
                                 max_descent_rate=5.0)
TAXI = Aircraft("taxi", 12.0, 0.035, 0.045, 0.0, 800.0, 150 * KWH, 0.85, 1.0, 11.94 * KWH,
                empty_mass=1700.0, cl_max=1.4, max_power=300e3, max_airspeed=89.0,
                max_climb_rate=5.08, max_descent_rate=4.064, vtol=Vtol(39.6, 0.7))
TAXI_COSTS = Costs(0.2, 0.15 / KWH, 0.0)


def efanx(altitude=8000.0, distance=450e3):
    m = CruiseMission(distance, isa(altitude)[0], 430000.0, 1516000.0, gravity=9.8,
                      altitude=altitude)
    return CruiseProblem(EFANX_CLIMB, EFANX_COSTS, m)


def e430(altitude=1500.0, distance=30e3, **kw):
    m = CruiseMission(distance, isa(altitude)[0], 4600.0, 342000.0, gravity=9.8,
                      altitude=altitude, **kw)
    return CruiseProblem(E430_CLIMB, E430_COSTS, m)


def taxi(altitude=600.0, distance=40e3, **kw):
    m = CruiseMission(distance, isa(altitude)[0], 2177 * 9.80665,
                      TAXI.battery_charge_capacity, altitude=altitude, **kw)
    return CruiseProblem(TAXI, TAXI_COSTS, m)


# --- the level-cruise limit ------------------------------------------------------------------

@pytest.mark.parametrize("make", [efanx, e430])
def test_a_flight_without_climb_or_descent_is_todays_cruise_bit_for_bit(make):
    problem = make()
    h = problem.mission.altitude
    flight = solve_flight(problem, FlightPlan(h, h))
    cruise = solve_cruise(problem)
    assert flight.success and cruise.success
    assert flight.doc_usd == cruise.doc_usd
    assert np.array_equal(flight.airspeed, cruise.airspeed)
    assert np.array_equal(flight.weight, cruise.weight)
    assert [p["name"] for p in flight.phases] == ["cruise"]
    assert set(flight.phase) == {"cruise"}


def test_the_flight_converges_to_the_level_cruise_as_the_climb_shrinks():
    # A climb and descent of a few metres cost a few metres' worth of potential energy and time
    # more than the level cruise: the difference shrinks with the height.
    base = solve_cruise(e430(altitude=300.0)).doc_usd
    gaps = []
    for dh in (80.0, 40.0, 20.0):
        sol = solve_flight(e430(altitude=300.0), FlightPlan(300.0 - dh, 300.0 - dh))
        assert sol.success
        gaps.append(sol.doc_usd - base)
    assert gaps[0] > gaps[1] > gaps[2] > 0
    assert gaps[2] / gaps[0] < 0.4


# --- hover ----------------------------------------------------------------------------------

def test_hover_phases_draw_momentum_theorys_power():
    problem = taxi()
    sol = solve_flight(problem, FlightPlan(0.0, 0.0, Hover(30.0, 45.0, 15.0)))
    assert sol.success
    w = 2177 * 9.80665
    rho0 = isa(0.0)[0]
    p_hover = w ** 1.5 / (0.7 * math.sqrt(2 * rho0 * 39.6))
    take_off, landing = sol.phases[0], sol.phases[-1]
    assert take_off["name"] == "hover_takeoff" and landing["name"] == "hover_landing"
    # an ideal battery: the energy drawn is the power over the efficiency, times the time
    assert take_off["energy_kwh"] * KWH == pytest.approx((p_hover + w * 15.0 / 30.0) * 30.0 /
                                                         0.85, rel=1e-12)
    assert landing["energy_kwh"] * KWH == pytest.approx(p_hover * 45.0 / 0.85, rel=1e-12)
    assert take_off["doc_usd"] == pytest.approx(0.2 * 30 + 0.15 / KWH * take_off["energy_kwh"] *
                                                KWH, rel=1e-12)
    assert take_off["distance_m"] == 0.0
    # the climb starts and the descent ends at the hover height
    alt = sol.altitude[sol.phase == "climb"]
    assert alt[0] == 15.0 and sol.altitude[sol.phase == "descent"][-1] == 15.0


# --- each layer's optimum ---------------------------------------------------------------------

def _phi_brute(problem, climb, h, w, prices, min_rate, hw=0.0, cw=0.0):
    """The least cost per metre of altitude at one altitude by a fine grid over the airspeed
    and the vertical speed directly (not the solver's fraction of the range), from the
    definitions: lift W cos(g), T = D + W sin(g) >= 0, P = T v <= max_power, I = beta P /
    (eta U) for the paper's battery."""
    ac, c, g = problem.aircraft, problem.costs, problem.mission.gravity
    rho, a = isa(h)
    v = np.linspace(40.0, 0.73 * a, 1500)[:, None]
    top = ac.max_climb_rate if climb else ac.max_descent_rate
    vz = np.linspace(min_rate, top, 1500)[None, :]
    sin = vz / v
    cos = np.sqrt(1 - sin ** 2)
    q = 0.5 * rho * v * v * ac.wing_area
    drag = q * ac.cd0 + ac.cd2 * (w * cos) ** 2 / q
    t = drag + w * sin if climb else np.maximum(drag - w * sin, 0.0)
    ok = (t * v <= ac.max_power) & (v >= 1.2 * np.sqrt(2 * w / (rho * ac.wing_area * 1.5)))
    current = ac.hybridization * t * v / ac.electrical_efficiency / ac.battery_voltage
    mu = c.electricity * ac.battery_voltage - prices.charge
    c_w = c.fuel * ac.fuel_heating_value / g
    s = g * ac.tsfc * (1 - ac.hybridization)
    n = c.time + mu * current + (c_w - prices.weight) * s * t
    vg = np.sqrt(np.maximum((v * cos) ** 2 - cw * cw, 0.0)) - hw
    ok = ok & (v * cos > abs(cw)) & (vg > 0)
    phi = np.where(ok, (n - prices.metre * vg) / vz, np.inf)
    return float(phi.min())


def _efanx_phi(phase, k, h, w, climb, hw=0.0, cw=0.0):
    """``(Phi, V_g)`` of layer ``k`` of an E-Fan X ``phase`` (EFANX_CLIMB, the prices
    Prices(2.4e-4, 0, 6.5e-3)) at its own airspeed and vertical speed, costed from the
    definitions with the aircraft's and costs' numbers written out: lift W cos(g),
    T = D + W sin(g) (a descent's at least 0), N = C_t + C_e beta T v / eta + (c_w - J_W) s T,
    Phi = (N - G* V_g) / v_z."""
    rho = isa(h)[0]
    v, vz = phase.airspeed[k], abs(phase.vertical_speed[k])
    sin = vz / v
    cos = math.sqrt(1 - sin * sin)
    q = 0.5 * rho * v * v * 77.3
    drag = q * 0.028 + 0.026 * (w * cos) ** 2 / q
    t = drag + w * sin if climb else max(drag - w * sin, 0.0)
    n = 0.5 + 0.06 / KWH * 0.25 * t * v / 0.9 + (0.115 / KWH * 11.94 * KWH / 9.8 - 2.4e-4) * \
        9.8 * 2.55e-5 * 0.75 * t
    vg = math.sqrt((v * cos) ** 2 - cw * cw) - hw
    return (n - 6.5e-3 * vg) / vz, vg


@pytest.mark.parametrize("climb", [True, False])
def test_each_layer_is_no_worse_than_a_brute_force_of_its_cost(climb):
    problem = dataclasses.replace(efanx(), aircraft=dataclasses.replace(
        EFANX_CLIMB, cl_max=1.5))
    prices = Prices(weight=2.4e-4, charge=0.0, metre=6.5e-3)
    start, end = (0.0, 8000.0) if climb else (8000.0, 0.0)
    phase = vertical_phase(problem, "climb" if climb else "descent", start, end, 430000.0,
                           1.5e6, prices)
    mid = 0.5 * (phase.altitude[1:] + phase.altitude[:-1])
    w_mid = 0.5 * (phase.weight[1:] + phase.weight[:-1])
    for k in (0, len(mid) // 2, len(mid) - 1):
        brute = _phi_brute(problem, climb, mid[k], w_mid[k], prices, MIN_VERTICAL_RATE)
        # the solver's optimum, costed by the same definitions
        phi, _ = _efanx_phi(phase, k, mid[k], w_mid[k], climb)
        assert phi <= brute + 1e-9 * abs(brute)
        assert phi == pytest.approx(brute, rel=2e-4)  # the brute force's grid is coarser


def test_a_climb_beyond_the_power_at_the_least_rate_is_refused_with_the_altitude():
    weak = dataclasses.replace(EFANX_CLIMB, max_power=4e6)
    problem = dataclasses.replace(efanx(altitude=11000.0), aircraft=weak)
    sol = solve_flight(problem, FlightPlan())
    assert not sol.success and str(sol.status) == "phase_infeasible"
    assert "climb cannot be flown at" in sol.message and "4000 kW" in sol.message, sol.message


def test_a_route_too_short_for_the_climb_and_descent_is_infeasible():
    sol = solve_flight(efanx(altitude=11000.0, distance=100e3), FlightPlan())
    assert not sol.success
    assert "need more than the route's 100.0 km" in sol.message


# --- arrival on time --------------------------------------------------------------------------

def test_the_arrival_time_is_met_and_its_price_matches_a_bisection_by_hand():
    problem = e430(altitude=900.0)
    plan = FlightPlan(0.0, 0.0)
    free = fly(problem, plan, (900.0,))
    target = free.flight_time * 0.93
    sol = fly(problem, plan, (900.0,), arrival=Arrival(flight_time=target))
    assert sol.success
    assert abs(sol.flight_time - target) <= 1.0
    implied = sol.arrival["implied_time_cost_usd_per_h"] / 3600.0

    def time_at(price):
        costs = dataclasses.replace(problem.costs, time=price)
        return fly(dataclasses.replace(problem, costs=costs), plan, (900.0,)).flight_time

    lo, hi = problem.costs.time, problem.costs.time
    while time_at(hi) > target:
        hi *= 2.0
    for _ in range(40):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if time_at(mid) > target else (lo, mid)
    assert implied == pytest.approx(0.5 * (lo + hi), rel=1e-3)
    # the DOC is priced at the config's own time cost, and costs more than the free optimum
    assert sol.doc_time[-1] == pytest.approx(problem.costs.time * sol.flight_time, rel=1e-12)
    assert sol.doc_usd > free.doc_usd
    assert sol.arrival["arrival_cost_usd"] == pytest.approx(sol.doc_usd - free.doc_usd)


def test_an_arrival_window_around_the_free_optimum_changes_nothing():
    problem = e430(altitude=900.0)
    free = fly(problem, FlightPlan(), (900.0,))
    sol = fly(problem, FlightPlan(), (900.0,), arrival=Arrival(after=free.flight_time - 60,
                                                               before=free.flight_time + 60))
    assert sol.doc_usd == free.doc_usd
    assert abs(sol.arrival["arrival_cost_usd"]) < 1e-12


def test_an_arrival_too_early_says_the_earliest_and_latest_times():
    problem = e430(altitude=900.0)
    sol = fly(problem, FlightPlan(), (900.0,), arrival=Arrival(flight_time=60.0))
    assert not sol.success and str(sol.status) == "arrival_infeasible"
    assert "the fastest feasible flight takes" in sol.message
    assert "the slowest sensible one (no time cost)" in sol.message


# --- reserves by rule -------------------------------------------------------------------------

def _endurance_power(ac, rho, w):
    """The least propulsive power of level flight (within the stall speed): by a grid."""
    v = np.linspace(1.2 * math.sqrt(2 * w / (rho * ac.wing_area * ac.cl_max)), 120.0, 200001)
    q = 0.5 * rho * v * v * ac.wing_area
    p = (q * ac.cd0 + ac.cd2 * w * w / q) * v
    return float(p.min())


@pytest.mark.parametrize("rule, distance, fraction", [("easa-nco-helicopter", 60e3, 0.7),
                                                      ("easa-nco-aeroplane-day", 70e3, 0.85)])
def test_a_holding_reserve_left_at_landing_flies_exactly_the_rules_minutes(rule, distance,
                                                                           fraction):
    # a route and a start charge where the reserve binds (the free optimum would land with
    # less) but can be kept
    cap = TAXI.battery_charge_capacity
    floor = 0.1 * cap
    base = taxi(distance=distance)
    problem = dataclasses.replace(base, mission=dataclasses.replace(
        base.mission, initial_charge=fraction * cap, reserve_charge=floor))
    plan = FlightPlan(0.0, 0.0, Hover(30.0, 45.0, 15.0))
    sol = fly(problem, plan, (600.0,), reserve=Reserve.by_rule(rule))
    assert sol.success
    free = fly(problem, plan, (600.0,))
    minutes = RULES[rule][0]
    # fly it by hand: all-electric, constant weight, the paper's battery: constant power
    rho = isa(457.2)[0]
    w = float(sol.weight[-1])
    power = _endurance_power(TAXI, rho, w) / 0.85
    charge = power * minutes * 60 / 800.0
    assert sol.charge[-1] - floor == pytest.approx(charge, rel=1e-6)
    assert free.charge[-1] < sol.charge[-1] - 0.01 * cap  # it binds
    assert sol.reserve["minutes"] == minutes


def test_a_cruise_speed_reserve_flies_the_alternate_then_the_minutes_at_the_final_cruise():
    floor = 0.05 * E430_CLIMB.battery_charge_capacity
    problem = e430(altitude=900.0, distance=40e3, reserve_charge=floor)
    reserve = Reserve.by_rule("custom", alternate=10e3, minutes=1200.0, speed="cruise")
    sol = fly(problem, FlightPlan(), (900.0,), reserve=reserve)
    assert sol.success
    v = float(sol.cruise.airspeed[-1])
    rho = isa(900.0)[0]
    q = 0.5 * rho * v * v * 11.37
    power = (q * 0.035 + 0.009 * 4600.0 ** 2 / q) * v / 0.7
    seconds = 1200 + 10e3 / v
    assert sol.charge[-1] - floor == pytest.approx(power * seconds / 133.2, rel=1e-8)
    # the reserve binds: without it the flight ends with less
    assert fly(problem, FlightPlan(), (900.0,)).charge[-1] < sol.charge[-1] - 1.0


def test_the_contingency_adds_its_share_of_the_trip():
    problem = taxi(reserve_charge=0.1 * TAXI.battery_charge_capacity)
    plan = FlightPlan(0.0, 0.0, Hover(30.0, 45.0, 15.0))
    plain = fly(problem, plan, (600.0,), reserve=Reserve.by_rule("easa-nco-helicopter"))
    more = fly(problem, plan, (600.0,), reserve=Reserve.by_rule("easa-nco-helicopter",
                                                                  contingency=0.05))
    trip = float(more.charge[0] - more.charge[-1])
    need = more.reserve["landing_charge_needed_ah"] * 3600 - plain.reserve[
        "landing_charge_needed_ah"] * 3600
    assert need == pytest.approx(0.05 * trip, rel=1e-6)


# --- the altitude choice ----------------------------------------------------------------------

def test_the_chosen_altitude_is_the_cheapest_candidate():
    problem = e430(altitude=300.0, distance=40e3)
    sol = fly(problem, FlightPlan(), (300.0, 900.0, 1500.0))
    docs = {a["altitude_m"]: a["doc_usd"] for a in sol.altitudes}
    assert sol.cruise_altitude == min(docs, key=lambda h: docs[h] if docs[h] else math.inf)
    for h, doc in docs.items():  # each candidate is the fixed-altitude flight
        one = solve_flight(isa_mission(problem, h), FlightPlan())
        assert doc == one.doc_usd


# --- duality: a binding reserve is a price of charge ----------------------------------------

@pytest.mark.parametrize("make, plan", [
    (lambda: taxi(distance=60e3), FlightPlan(0.0, 0.0, Hover(30.0, 45.0, 15.0))),
    (lambda: e430(altitude=900.0, distance=40e3), FlightPlan(0.0, 0.0))])
def test_a_binding_reserve_flies_as_its_shadow_price_on_electricity(make, plan):
    # Lagrangian duality for the paper's battery: the flight that keeps a binding reserve is
    # the free flight at an electricity price raised by the reserve's shadow price; this ties
    # the climb's and descent's prices of charge to the cruise's (J_Q).
    base = make()
    free = solve_flight(base, plan)
    reserve = float(free.charge[-1]) + 0.05 * base.aircraft.battery_charge_capacity
    kept = solve_flight(dataclasses.replace(base, mission=dataclasses.replace(
        base.mission, reserve_charge=reserve)), plan)
    assert kept.success and kept.charge[-1] == pytest.approx(reserve, rel=1e-7)
    nu = kept.cruise.battery_shadow_price
    assert nu > 0
    priced = solve_flight(dataclasses.replace(base, costs=dataclasses.replace(
        base.costs, electricity=base.costs.electricity + nu)), plan)
    assert priced.flight_time == pytest.approx(kept.flight_time, rel=1e-6)
    assert priced.charge[-1] == pytest.approx(kept.charge[-1], rel=1e-6)


def test_a_hover_that_drains_the_battery_is_infeasible_not_a_crash():
    problem = taxi()
    low = dataclasses.replace(problem, mission=dataclasses.replace(
        problem.mission, initial_charge=0.01 * TAXI.battery_charge_capacity))
    sol = solve_flight(low, FlightPlan(0.0, 0.0, Hover(30.0, 45.0, 15.0)))
    assert str(sol.status) == "battery_depleted"
    assert "the take-off hover alone draws" in sol.message


def _can_climb(h, w, max_power, min_rate=MIN_VERTICAL_RATE, air=None):
    """Whether some airspeed within the stall speed (cl_max 1.5, margin 1.2) and Mach 0.73
    climbs at min_rate within max_power at altitude h and weight w: a brute force from the
    definitions (lift W cos(g), T = D + W sin(g)), in the ISA or in ``air(h) -> (rho, a)``."""
    rho, a = isa(h) if air is None else air(h)
    v = np.linspace(1.2 * math.sqrt(2 * w / (rho * 77.3 * 1.5)), 0.73 * a, 20001)
    sin = min_rate / v
    cos = np.sqrt(1 - sin * sin)
    q = 0.5 * rho * v * v * 77.3
    thrust = q * 0.028 + 0.026 * (w * cos) ** 2 / q + w * sin
    return bool(np.any(thrust * v <= max_power))


def test_the_climbs_infeasible_verdict_sits_at_the_brute_forces_frontier():
    # The "cannot climb" verdict names the layer where no airspeed climbs at the least rate at
    # the weight the climb reaches there (the climb's own fuel integration, which the direct
    # transcription checks elsewhere): a brute force over the airspeed agrees that none climbs
    # in that layer, and that one does in the layer below. (The search once judged every layer
    # at the take-off weight, and put this verdict 1,000 m too low.)
    weak = dataclasses.replace(EFANX_CLIMB, max_power=4e6)
    problem = dataclasses.replace(efanx(altitude=11000.0), aircraft=weak)
    sol = solve_flight(problem, FlightPlan())
    assert str(sol.status) == "phase_infeasible"
    at = float(sol.message.split("cannot be flown at ")[1].split(" m")[0])
    layer = 200.0  # the layers of an 11 km climb from sea level (at most 200 m)
    reached = vertical_phase(problem, "climb", 0.0, at, 430000.0, 1516000.0,
                             Prices(2.4e-4, 0.0, 6.5e-3))
    w = float(reached.weight[-1])
    assert not _can_climb(at + 0.5 * layer, w, 4e6)
    assert _can_climb(at - 0.5 * layer, w, 4e6)
    assert at > 6000.0  # well above where the take-off weight stops climbing
    assert not _can_climb(5900.0, 430000.0, 4e6)


def test_on_a_hot_day_the_climbs_verdict_sits_lower_at_the_brute_forces_frontier():
    # The same weak E-Fan X through air 30 K hotter than the ISA at the same pressure (given
    # as air by altitude): thinner air, a lower frontier; the verdict's layer against the
    # brute force in that air, and the layer below it.
    from docopt_cli.flight import PhaseInfeasible

    def hot(h):  # density p / (R (T + 30)), speed of sound sqrt(gamma R (T + 30))
        rho, a = isa(h)
        t = a * a / (1.4 * 287.05287)
        return rho * t / (t + 30.0), math.sqrt(1.4 * 287.05287 * (t + 30.0))

    def air(h):
        rho, a = np.vectorize(hot)(np.asarray(h, dtype=float))
        return rho, a, 0.0, 0.0

    weak = dataclasses.replace(EFANX_CLIMB, max_power=4e6)
    problem = dataclasses.replace(efanx(altitude=11000.0), aircraft=weak)
    prices = Prices(2.4e-4, 0.0, 6.5e-3)
    verdicts = {}
    for name, given in (("isa", None), ("hot", air)):
        with pytest.raises(PhaseInfeasible) as info:
            vertical_phase(problem, "climb", 0.0, 11000.0, 430000.0, 1516000.0, prices,
                           air=given)
        verdicts[name] = info.value.altitude
    at = verdicts["hot"]
    assert at < verdicts["isa"] - 200.0  # the hot day's ceiling is lower
    reached = vertical_phase(problem, "climb", 0.0, at, 430000.0, 1516000.0, prices, air=air)
    w = float(reached.weight[-1])
    layer = 200.0
    assert not _can_climb(at + 0.5 * layer, w, 4e6, air=hot)
    assert _can_climb(at - 0.5 * layer, w, 4e6, air=hot)


# --- the aircraft's ceiling ------------------------------------------------------------------

def test_candidates_above_the_ceiling_are_listed_not_flown_and_the_rest_unchanged():
    problem = e430(altitude=300.0, distance=40e3)
    free = fly(problem, FlightPlan(), (300.0, 900.0, 1500.0))
    capped = dataclasses.replace(problem,
                                 aircraft=dataclasses.replace(problem.aircraft, ceiling=1000.0))
    sol = fly(capped, FlightPlan(), (300.0, 900.0, 1500.0))
    rows = {a["altitude_m"]: a for a in sol.altitudes}
    assert rows[1500.0]["status"] == "above_ceiling" and rows[1500.0]["doc_usd"] is None
    assert "ceiling (1,000 m)" in rows[1500.0]["message"]
    for h in (300.0, 900.0):  # the candidates under it: the same flights as without a ceiling
        assert rows[h]["doc_usd"] == next(a["doc_usd"] for a in free.altitudes
                                          if a["altitude_m"] == h)
    assert sol.cruise_altitude <= 1000.0
    best = min((h for h in (300.0, 900.0)), key=lambda h: rows[h]["doc_usd"])
    assert sol.cruise_altitude == best


def test_candidates_below_the_ends_are_listed_not_flown_and_the_rest_unchanged():
    # a destination at 600 m: the candidate at 300 m can be neither descended to it from nor
    # flown (no climb of negative height); it is listed, not flown, and the others are the
    # same flights as when flown alone
    problem = e430(altitude=300.0, distance=40e3)
    plan = FlightPlan(destination_elevation=600.0)
    sol = fly(problem, plan, (300.0, 600.0, 900.0, 1500.0))
    rows = {a["altitude_m"]: a for a in sol.altitudes}
    assert rows[300.0]["status"] == "below_ends" and rows[300.0]["doc_usd"] is None
    assert "below the departure or destination (600 m" in rows[300.0]["message"]
    for h in (600.0, 900.0, 1500.0):  # at the floor itself and above: flown
        alone = solve_flight(isa_mission(problem, h), plan)
        assert rows[h]["doc_usd"] == pytest.approx(alone.doc_usd, rel=1e-9)
    assert sol.cruise_altitude == min((600.0, 900.0, 1500.0), key=lambda h: rows[h]["doc_usd"])
    with pytest.raises(ValueError, match="below the departure or destination"):
        fly(problem, plan, (300.0, 450.0))


def test_a_candidate_at_the_ceiling_itself_is_flown():
    # the ceiling is the highest altitude the aircraft may fly at: a candidate equal to it
    # is flown, the next one up is not
    problem = e430(altitude=300.0, distance=40e3)
    capped = dataclasses.replace(problem,
                                 aircraft=dataclasses.replace(problem.aircraft, ceiling=900.0))
    rows = {a["altitude_m"]: a for a in fly(capped, FlightPlan(), (300.0, 900.0, 1500.0))
            .altitudes}
    assert rows[900.0]["status"] != "above_ceiling" and rows[900.0]["doc_usd"] is not None
    assert rows[1500.0]["status"] == "above_ceiling"
    assert solve_flight(isa_mission(capped, 900.0), FlightPlan()).success


def test_a_cruise_altitude_above_the_ceiling_is_refused_by_the_api():
    problem = e430(altitude=1500.0, distance=40e3)
    capped = dataclasses.replace(problem,
                                 aircraft=dataclasses.replace(problem.aircraft, ceiling=1000.0))
    with pytest.raises(ValueError, match="above the aircraft's ceiling"):
        solve_flight(capped, FlightPlan())
    with pytest.raises(ValueError, match="every candidate cruise altitude is above"):
        fly(capped, FlightPlan(), (1500.0, 2000.0))


# --- the air by altitude (weather) -----------------------------------------------------------

def _isa_air(head, cross=0.0):
    from docopt_cli.atmosphere import air_density, speed_of_sound

    def at(h, f):
        return np.broadcast_to(f(h) if callable(f) else f, np.shape(h))

    return lambda h: (air_density(h), speed_of_sound(h), at(h, head), at(h, cross))


@pytest.mark.parametrize("climb", [True, False])
def test_the_isa_given_as_air_flies_as_the_default_bit_for_bit(climb):
    problem = e430()
    prices = Prices(weight=0.0, charge=-1e-5, metre=4e-4)
    a, b = (0.0, 1500.0) if climb else (1500.0, 0.0)
    name = "climb" if climb else "descent"
    plain = vertical_phase(problem, name, a, b, 4600.0, 3.4e5, prices, wind=(5.0, 3.0))
    aired = vertical_phase(problem, name, a, b, 4600.0, 3.4e5, prices, air=_isa_air(5.0, 3.0))
    for f in ("airspeed", "vertical_speed", "distance", "time", "charge", "doc"):
        assert np.array_equal(getattr(plain, f), getattr(aired, f)), f


@pytest.mark.parametrize("climb", [True, False])
def test_each_layer_in_wind_shear_is_no_worse_than_a_brute_force_in_its_wind(climb):
    # A headwind and a crosswind that grow with height (a jet-stream shear), each layer
    # against a brute force of its cost at its own altitude, weight and wind.
    problem = dataclasses.replace(efanx(), aircraft=dataclasses.replace(
        EFANX_CLIMB, cl_max=1.5))
    prices = Prices(weight=2.4e-4, charge=0.0, metre=6.5e-3)
    head = lambda h: 5.0 + 0.004 * np.asarray(h)  # noqa: E731
    cross = lambda h: 2.0 + 0.003 * np.asarray(h)  # noqa: E731
    start, end = (0.0, 8000.0) if climb else (8000.0, 0.0)
    name = "climb" if climb else "descent"
    phase = vertical_phase(problem, name, start, end, 430000.0, 1.5e6, prices,
                           air=_isa_air(head, cross))
    calm = vertical_phase(problem, name, start, end, 430000.0, 1.5e6, prices)
    mid = 0.5 * (phase.altitude[1:] + phase.altitude[:-1])
    w_mid = 0.5 * (phase.weight[1:] + phase.weight[:-1])
    for k in (0, len(mid) // 2, len(mid) - 1):
        hw, cw = float(head(mid[k])), float(cross(mid[k]))
        brute = _phi_brute(problem, climb, mid[k], w_mid[k], prices, MIN_VERTICAL_RATE, hw, cw)
        phi, vg = _efanx_phi(phase, k, mid[k], w_mid[k], climb, hw, cw)
        assert phi <= brute + 1e-9 * abs(brute)
        assert phi == pytest.approx(brute, rel=2e-4)
        # the ground it covers is the wind's
        assert np.diff(phase.distance)[k] == pytest.approx(
            vg * abs(mid[1] - mid[0]) / abs(phase.vertical_speed[k]), rel=1e-9)
    assert not np.allclose(phase.airspeed, calm.airspeed, rtol=1e-4)  # the wind matters


@pytest.mark.parametrize("make, plan", [
    (lambda: taxi(distance=60e3), FlightPlan(0.0, 0.0, Hover(30.0, 45.0, 15.0))),
    (lambda: e430(altitude=900.0, distance=40e3), FlightPlan(100.0, 20.0))])
def test_a_flight_through_the_isa_given_as_air_is_the_default_flight(make, plan):
    from docopt_cli.flight import FlightAir

    problem = make()
    isa_air = FlightAir(_isa_air(0.0), _isa_air(0.0), isa_mission)
    candidates = (problem.mission.altitude, problem.mission.altitude + 300.0)
    plain = fly(problem, plan, candidates)
    aired = fly(problem, plan, candidates, air=isa_air)
    assert aired.doc_usd == plain.doc_usd
    assert np.array_equal(aired.airspeed, plain.airspeed)
    assert aired.altitudes == plain.altitudes


def test_a_headwind_aloft_over_the_departure_slows_the_climbs_ground_and_costs_more():
    from docopt_cli.flight import FlightAir

    problem = e430(altitude=900.0, distance=40e3)
    plan = FlightPlan()
    calm = solve_flight(isa_mission(problem, 900.0), plan)
    windy = FlightAir(_isa_air(lambda h: 0.01 * np.asarray(h)), _isa_air(0.0), isa_mission)
    sol = solve_flight(isa_mission(problem, 900.0), plan, air=windy)
    climb = {p["name"]: p for p in sol.phases}["climb"]
    calm_climb = {p["name"]: p for p in calm.phases}["climb"]
    assert climb["distance_m"] < calm_climb["distance_m"]
    assert sol.doc_usd > calm.doc_usd
    rows = sol.phase == "climb"
    assert sol.headwind[rows].max() > 5.0  # the profile reports the wind of each layer
    assert np.all(np.diff(sol.headwind[rows]) >= 0)


@pytest.mark.parametrize("make", [efanx, e430])
def test_the_rounds_quick_cruises_change_nothing_and_a_failed_one_is_solved_again(make,
                                                                                 monkeypatch):
    """The fixed point's intermediate cruises are solved with two profile points at the last
    round's RK4 steps (only their ends are read): the flight is the one every round's full
    solve gives, bit for bit; and an intermediate cruise that fails is solved again in full
    (its verdict must be the full solve's, not the quick one's: here the quick one is made to
    fail, and the flight still succeeds with the same DOC)."""
    import docopt_cli.flight.whole as whole
    from docopt_cli.cruise.solution import _empty_solution

    problem = make(distance=450e3 if make is efanx else 60e3)
    plan = FlightPlan(0.0, 0.0)
    real = whole.solve_cruise
    quick_calls = []

    def full_only(prob, **options):
        return real(prob, **{**options, "points": 301, "steps": None})

    def quick_fails(prob, **options):
        if options.get("points") == 2:
            quick_calls.append(options)
            return _empty_solution("shooting_failed", 16, maxiter=50, residual=1.0)
        return real(prob, **options)

    fast = solve_flight(problem, plan)
    monkeypatch.setattr(whole, "solve_cruise", full_only)
    slow = solve_flight(problem, plan)
    monkeypatch.setattr(whole, "solve_cruise", quick_fails)
    again = solve_flight(problem, plan)
    assert fast.success and fast.rounds >= 2
    assert fast.doc_usd == slow.doc_usd == again.doc_usd
    assert np.array_equal(fast.airspeed, slow.airspeed)
    assert quick_calls  # the quick solves were tried


def _flown_with_phases(monkeypatch, problem, plan, **forced):
    """The whole flight with every climb and descent searched with ``forced`` keywords of
    vertical_phase (``settle=True``, ``warm=None``): the reference the speed-ups must meet."""
    import docopt_cli.flight.whole as whole

    real = whole.vertical_phase
    monkeypatch.setattr(whole, "vertical_phase", lambda *a, **k: real(*a, **{**k, **forced}))
    return solve_flight(problem, plan)


@pytest.mark.parametrize("make", [efanx, taxi])
def test_one_pass_phases_in_the_rounds_settle_to_the_fully_settled_flight(make, monkeypatch):
    """In the rounds, a phase warm-started on the same layers takes one pass of its search
    (the rounds repeat it from the states it left): the flight equals the one whose every
    phase settles its layers' states within each round: the DOC to 1e-9, each phase's time
    and ground distance to the rounds' tolerance (ROUND_RTOL of the flight's; 1e-11 of the
    DOC, 2e-9 of the climb's time measured on the E-Fan X)."""
    import docopt_cli.flight.whole as whole

    problem = make()
    plan = FlightPlan(0.0, 0.0, Hover(30.0, 45.0, 15.0))
    quick = solve_flight(problem, plan)
    settled = _flown_with_phases(monkeypatch, problem, plan, settle=True)
    assert quick.success and settled.success
    assert quick.doc_usd == pytest.approx(settled.doc_usd, rel=1e-9)
    assert [a["name"] for a in quick.phases] == [b["name"] for b in settled.phases]
    for a, b in zip(quick.phases, settled.phases):
        assert a["time_s"] == pytest.approx(b["time_s"], abs=whole.ROUND_RTOL * quick.flight_time)
        assert a["distance_m"] == pytest.approx(b["distance_m"],
                                                abs=whole.ROUND_RTOL * problem.mission.distance)


@pytest.mark.parametrize("make", [lambda: taxi(altitude=900.0, distance=40e3),
                                  lambda: e430(altitude=1500.0, distance=30e3)])
def test_a_flight_with_no_room_to_cruise_is_the_same_from_warm_or_cold_searches(make,
                                                                              monkeypatch):
    """With no room to cruise, the price of a ground metre is found by Illinois, each trial
    flying both phases; their searches start from the phases at the nearest price tried so
    far. The flight equals the one whose every trial searches from the whole grid to the
    search's own tolerance (ROUND_RTOL of the route in the distance the phases cover, so of
    the DOC too: 4e-8 measured on the air taxi), and covers the route."""
    import docopt_cli.flight.whole as whole

    problem = make()
    plan = FlightPlan(0.0, 0.0)
    warm = solve_flight(problem, plan)
    cold = _flown_with_phases(monkeypatch, problem, plan, warm=None)
    assert warm.success and cold.success
    assert [p["name"] for p in warm.phases] == ["climb", "cruise", "descent"]
    assert [p["distance_m"] for p in warm.phases][1] == 0.0  # no room to cruise
    assert warm.doc_usd == pytest.approx(cold.doc_usd, rel=whole.ROUND_RTOL)
    tol = whole.ROUND_RTOL * problem.mission.distance
    for a, b in zip(warm.phases, cold.phases):
        assert a["distance_m"] == pytest.approx(b["distance_m"], abs=tol)
    assert sum(p["distance_m"] for p in warm.phases) == \
        pytest.approx(problem.mission.distance, abs=2 * tol)


@pytest.mark.parametrize("climb", [True, False])
def test_a_warm_started_phase_settles_its_layers_as_a_cold_one(climb):
    """vertical_phase's warm start (the same phase at a nearby price) changes where its search
    starts, not what it finds: by default it settles the layers' weights at the states it flies
    (as a cold start does), so the phase equals the cold one to the search's resolution; the
    one-pass form (``settle=False``, for the whole flight's rounds) keeps the warm phase's
    states and differs by more (the layers' states are the other price's)."""
    problem = dataclasses.replace(efanx(), aircraft=dataclasses.replace(
        EFANX_CLIMB, cl_max=1.5))
    prices = Prices(weight=2.4e-4, charge=0.0, metre=6.5e-3)
    near = Prices(weight=2.4e-4, charge=0.0, metre=6.5e-3 * 1.05)
    start, end = (0.0, 8000.0) if climb else (8000.0, 0.0)
    name = "climb" if climb else "descent"
    other = vertical_phase(problem, name, start, end, 430000.0, 1.5e6, near)
    cold = vertical_phase(problem, name, start, end, 430000.0, 1.5e6, prices)
    warm = vertical_phase(problem, name, start, end, 430000.0, 1.5e6, prices, warm=other)
    once = vertical_phase(problem, name, start, end, 430000.0, 1.5e6, prices, warm=other,
                          settle=False)
    # measured: the settled warm phase within 3e-7 of the fuel burnt (the cold one stops
    # after three passes too), the one-pass one 2e-5 to 3e-4 away
    burnt = cold.weight[0] - cold.weight[-1]
    assert abs(warm.weight[-1] - cold.weight[-1]) <= 1e-6 * burnt
    assert warm.duration == pytest.approx(cold.duration, rel=1e-6)
    assert abs(once.weight[-1] - cold.weight[-1]) > 10 * abs(warm.weight[-1] - cold.weight[-1])
