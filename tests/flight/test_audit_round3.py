"""Round three mutation audit (docs/mutation-audit.md): the whole flight where the first pass
left planted bugs alive. Each check is against an independent reference: the ISA, drag polar,
momentum theory and rule tables written out here, brute forces over a grid, or the docs."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from docopt_cli.flight import FlightPlan, solve_flight
from docopt_cli.flight.whole import isa_mission
from docopt_cli.model import CruiseMission, CruiseProblem, Wind
from tests.problems import E430, E430_COSTS, KWH

G0, R_AIR = 9.80665, 287.05287
E430_CLIMB = dataclasses.replace(E430, cl_max=1.5, max_power=40e3, max_climb_rate=4.0,
                                 max_descent_rate=5.0)


def isa(z):
    """ISA density and speed of sound at geometric altitude z in the troposphere."""
    h = 6356766.0 * z / (6356766.0 + z)
    t = 288.15 - 0.0065 * h
    p = 101325.0 * (t / 288.15) ** (G0 / (0.0065 * R_AIR))
    return p / (R_AIR * t), math.sqrt(1.4 * R_AIR * t)


def e430(altitude=900.0, distance=30e3, wind=None, **kw):
    m = CruiseMission(distance, isa(altitude)[0], 4600.0, 342000.0, gravity=9.8,
                      altitude=altitude, wind=wind, **kw)
    return isa_mission(CruiseProblem(E430_CLIMB, E430_COSTS, m), altitude)


def _e430_drag(v, lift, rho):
    q = 0.5 * rho * v * v * 11.37
    return q * 0.035 + 0.009 * lift ** 2 / q


def _e430_rate(thrust, v):
    """The E430's cost rate [USD/s] (all electric, the paper's battery, no charge price)."""
    return 0.0005 + 0.06 / KWH * thrust * v / 0.7


# --- the price of a ground metre in wind ------------------------------------------------------

@pytest.mark.parametrize("headwind", [12.0, -12.0])
def test_in_wind_each_climb_layer_is_the_brute_force_optimum_at_the_cruises_ground_price(
        headwind):
    # mutant 12 (the metre price per metre of air, not of ground): each metre the climb covers
    # is a ground metre the cruise does not fly, priced at the cruise's cost rate over its
    # ground speed where the two meet. The test prices it by hand from the cruise's first
    # sample (level flight: thrust = drag), then minimizes each layer's cost per metre of
    # altitude by brute force over (v, v_z).
    problem = e430(wind=Wind.constant(headwind, 0.0))
    sol = solve_flight(problem, FlightPlan())
    assert sol.success
    cr = sol.cruise
    v0, w = float(cr.airspeed[0]), 4600.0
    price = _e430_rate(_e430_drag(v0, w, isa(900.0)[0]), v0) / (v0 - headwind)
    climb = sol.phase == "climb"
    alt, x, t = sol.altitude[climb], sol.distance[climb], sol.time[climb]
    assert alt[0] == 0.0 and alt[-1] == 900.0
    # each layer's controls from its own rise, run and time (the profile's edges)
    vz_l = np.diff(alt) / np.diff(t)
    horizontal = np.diff(x) / np.diff(t) + headwind
    v_l = np.hypot(horizontal, vz_l)
    for k, h in enumerate(0.5 * (alt[1:] + alt[:-1])):
        rho = isa(h)[0]
        v = np.linspace(1.2 * math.sqrt(2 * w / (rho * 11.37 * 1.5)), 90.0, 2001)[:, None]
        vz = np.linspace(2.54, 4.0, 1501)[None, :]
        sin = vz / v
        cos = np.sqrt(1 - sin * sin)
        thrust = _e430_drag(v, w * cos, rho) + w * sin
        ok = thrust * v <= 40e3
        phi = np.where(ok, (_e430_rate(thrust, v) - price * (v * cos - headwind)) / vz, np.inf)
        brute = float(phi.min())
        sin_s = vz_l[k] / v_l[k]
        cos_s = math.sqrt(1 - sin_s * sin_s)
        t_s = _e430_drag(v_l[k], w * cos_s, rho) + w * sin_s
        mine = (_e430_rate(t_s, v_l[k]) - price * (v_l[k] * cos_s - headwind)) / vz_l[k]
        assert mine <= brute + 1e-9 * abs(brute)  # no worse than the grid's best
        assert mine == pytest.approx(brute, rel=1e-5), (h, v_l[k], vz_l[k])


# --- the take-off hover's verdict -------------------------------------------------------------

def test_a_take_off_hover_that_eats_into_the_reserve_is_the_hovers_verdict():
    # mutant 13 (the hover judged against an empty battery, not the reserve): the flight is
    # refused for the hover, with the hover's draw computed here by momentum theory
    from docopt_cli.flight import Hover
    from docopt_cli.model import Aircraft, Costs, Vtol

    taxi = Aircraft("taxi", 12.0, 0.035, 0.045, 0.0, 800.0, 150 * KWH, 0.85, 1.0, 11.94 * KWH,
                    empty_mass=1700.0, cl_max=1.4, max_power=300e3, max_airspeed=89.0,
                    max_climb_rate=5.08, max_descent_rate=4.064, vtol=Vtol(39.6, 0.7))
    w = 2177 * 9.80665
    p = w ** 1.5 / (0.7 * math.sqrt(2 * isa(0.0)[0] * 39.6)) + w * 15.0 / 30.0
    drawn = p / 0.85 * 30.0 / 800.0  # [C]: the paper's battery at 800 V
    cap = taxi.battery_charge_capacity
    reserve = 0.1 * cap
    m = CruiseMission(40e3, isa(600.0)[0], w, reserve + 0.5 * drawn, altitude=600.0,
                      reserve_charge=reserve)
    problem = isa_mission(CruiseProblem(taxi, Costs(0.2, 0.15 / KWH, 0.0), m), 600.0)
    sol = solve_flight(problem, FlightPlan(0.0, 0.0, Hover(30.0, 45.0, 15.0)))
    assert not sol.success and str(sol.status) == "battery_depleted"
    assert sol.message == (f"the take-off hover alone draws {drawn / 3600:.1f} Ah, more than "
                           f"the {0.5 * drawn / 3600:.1f} Ah on board above the reserve")


# --- the battery-short verdict after the climb ------------------------------------------------

def test_a_climb_that_eats_into_the_reserve_is_refused_after_the_climb():
    # mutant 15 (the reserve compared with the take-off charge, not with what the climb
    # leaves): the climb to 900 m draws at least the potential energy W h over the
    # efficiency; with 40 % of that above the reserve at take-off, the flight is short after
    # the climb by at least the other 60 %
    w, h, u, eta = 4600.0, 900.0, 133.2, 0.7
    potential = w * h / eta / u  # [C], a lower bound of the climb's charge
    reserve = 0.3 * E430_CLIMB.battery_charge_capacity
    problem = e430(reserve_charge=reserve)
    problem = dataclasses.replace(problem, mission=dataclasses.replace(
        problem.mission, initial_charge=reserve + 0.4 * potential))
    sol = solve_flight(problem, FlightPlan())
    assert not sol.success and str(sol.status) == "battery_depleted"
    head = "the climb to 900 m, the descent, the landing and the reserve need "
    assert sol.message.startswith(head), sol.message
    short_ah = float(sol.message[len(head):].split(" Ah")[0])
    assert short_ah >= 0.6 * potential / 3600 - 0.05


# --- a fixed point that does not settle -------------------------------------------------------

def test_a_fixed_point_cut_short_is_no_verdict(monkeypatch):
    # mutant 16 (the unsettled flight returned as an answer): the docs say a flight that has
    # not settled in its rounds is no verdict (shooting_failed), not an answer. One
    # round cannot settle a climb (it starts from no climb at all, and settling is judged
    # between two rounds).
    rounds = 1
    from docopt_cli.flight import whole

    problem = e430()
    assert solve_flight(problem, FlightPlan()).rounds > rounds
    monkeypatch.setattr(whole, "ROUNDS", rounds)
    sol = solve_flight(problem, FlightPlan())
    assert not sol.success and str(sol.status) == "shooting_failed"
    assert f"did not settle in {rounds} rounds" in sol.message
    assert sol.distance.size == 0  # no profile to mistake for an answer


# --- reserves by rule -------------------------------------------------------------------------

#: docs/whole-flight.md's table (from 14 CFR 91.151, 91.167 and EU 965/2012 NCO.OP.125/126)
RULE_TABLE = {
    "faa-vfr-day": (30, "cruise"), "faa-vfr-night": (45, "cruise"),
    "faa-vfr-helicopter": (20, "cruise"), "faa-ifr": (45, "cruise"),
    "easa-nco-aeroplane-day": (30, "holding"), "easa-nco-aeroplane-night": (45, "holding"),
    "easa-nco-helicopter": (20, "holding"), "easa-nco-helicopter-ifr": (30, "holding"),
}


@pytest.mark.parametrize("rule", sorted(RULE_TABLE))
def test_each_rule_has_the_minutes_and_speed_of_the_regulation(rule):
    # mutant 20 (faa-vfr-night at 30 minutes): the minutes written here from the docs' table,
    # not read from the package's
    from docopt_cli.flight import Reserve

    minutes, speed = RULE_TABLE[rule]
    r = Reserve.by_rule(rule, alternate=40e3 if rule == "faa-ifr" else 0.0)
    assert (r.minutes, r.speed) == (60.0 * minutes, speed)


def _min_level_power(w, rho):
    """The E430's least propulsive power in level flight above 1.2 times its stall speed
    (cl_max 1.5): a fine grid."""
    v = np.linspace(1.2 * math.sqrt(2 * w / (rho * 11.37 * 1.5)), 90.0, 400001)
    return float((_e430_drag(v, w, rho) * v).min())


@pytest.mark.parametrize("elevation", [0.0, 1200.0])
def test_a_holding_reserve_is_flown_above_the_destination(elevation):
    # mutant 22 (the holding altitude taken above sea level, not above the destination):
    # EASA's holding is 1,500 ft (457.2 m) above the destination; flown at the least power
    # there (all electric, constant weight, the paper's 133.2 V battery at 70 %)
    from docopt_cli.flight import Reserve, fly_reserve

    w = 4400.0
    flight = fly_reserve(e430(), Reserve.by_rule("easa-nco-aeroplane-day"), w, 1000.0,
                         40.0, 900.0, elevation)
    assert flight.altitude == pytest.approx(elevation + 457.2, abs=1e-9)
    charge = _min_level_power(w, isa(elevation + 457.2)[0]) / 0.7 * 1800.0 / 133.2
    assert flight.charge == pytest.approx(charge, rel=1e-6)
    assert flight.start_charge == pytest.approx(1000.0 + charge, rel=1e-9)


# --- arrival on time --------------------------------------------------------------------------

@pytest.fixture(scope="module")
def e430_free():
    from docopt_cli.flight import fly

    problem = e430()
    free = fly(problem, FlightPlan(), (900.0,))
    assert free.success
    return problem, free


def test_a_later_arrival_is_met_and_priced_at_the_configs_time_cost(e430_free):
    # mutant 27 (the slow side's verdict inverted) and mutant 25 (the phases repriced with the
    # wrong sign): a flight time 3 % later than the free optimum is met (a slower flight at a
    # lower time price), and its DOC, and each phase's, is priced at the config's own time
    # cost: the phases add up to the total, and the time term is the config's price times
    # the flight time
    from docopt_cli.flight import Arrival, fly

    problem, free = e430_free
    target = 1.03 * free.flight_time
    sol = fly(problem, FlightPlan(), (900.0,), arrival=Arrival(flight_time=target))
    assert sol.success, sol.message
    assert abs(sol.flight_time - target) <= 1.0
    assert sol.arrival["implied_time_cost_usd_per_h"] < problem.costs.time * 3600.0
    assert sol.doc_usd > free.doc_usd  # the free optimum is the cheapest at the config's price
    assert sum(p["doc_usd"] for p in sol.phases) == pytest.approx(sol.doc_usd, rel=1e-9)
    assert sum(p["time_s"] for p in sol.phases) == pytest.approx(sol.flight_time, rel=1e-12)
    electricity = sum(p["energy_kwh"] for p in sol.phases) * 0.06
    assert sol.doc_usd == pytest.approx(problem.costs.time * sol.flight_time + electricity,
                                        rel=1e-9)


@pytest.mark.parametrize("side", ["later", "earlier"])
def test_a_window_missed_by_the_free_flight_is_met_at_its_cheaper_end(e430_free, side):
    # mutant 26 (the window's far end aimed at): a brute force over the window's two ends,
    # each flown as an exact flight time; the window's flight is the cheaper of the two
    from docopt_cli.flight import Arrival, fly

    problem, free = e430_free
    t = free.flight_time
    after, before = (1.02 * t, 1.05 * t) if side == "later" else (0.95 * t, 0.98 * t)
    ends = [fly(problem, FlightPlan(), (900.0,), arrival=Arrival(flight_time=x))
            for x in (after, before)]
    assert all(e.success for e in ends)
    cheaper = min(ends, key=lambda e: e.doc_usd)
    sol = fly(problem, FlightPlan(), (900.0,), arrival=Arrival(after=after, before=before))
    assert sol.success, sol.message
    assert sol.flight_time == pytest.approx(cheaper.flight_time, abs=1.0)
    assert sol.doc_usd == pytest.approx(cheaper.doc_usd, rel=1e-6)
