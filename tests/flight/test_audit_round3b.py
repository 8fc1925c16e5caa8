"""Tests written for the second audit of round three (docs/mutation-audit.md, "Round three,
second audit"): each against a reference of its own (a hand calculation, a brute force), for a
mutant of bench/mutation_audit_round3b.py the suite missed."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from docopt_cli.battery import Battery, Table
from docopt_cli.flight.roots import illinois
from docopt_cli.flight.vertical import PhaseInfeasible, hover_phase
from docopt_cli.model import Aircraft, Costs, CruiseMission, CruiseProblem, Vtol

KWH = 3.6e6
G0 = 9.80665
#: a VTOL air taxi (the shape of tests/flight/test_whole.py's, written out here)
TAXI = Aircraft("taxi", 12.0, 0.035, 0.045, 0.0, 800.0, 150 * KWH, 0.85, 1.0, 11.94 * KWH,
                empty_mass=1700.0, cl_max=1.4, max_power=300e3, max_airspeed=89.0,
                max_climb_rate=5.08, max_descent_rate=4.064, vtol=Vtol(39.6, 0.7))
COSTS = Costs(0.2, 0.15 / KWH, 0.0)


def _taxi(aircraft=TAXI, altitude=600.0, distance=40e3):
    rho = 1.225 * (1 - 2.25577e-5 * altitude) ** 4.2559  # ISA troposphere, by hand
    m = CruiseMission(distance, rho, 2177 * G0, aircraft.battery_charge_capacity,
                      altitude=altitude)
    return CruiseProblem(aircraft, COSTS, m)


# --- mutant 1: Illinois returns the better end when it already meets the tolerance -----------

def test_illinois_returns_the_end_that_already_meets_ftol_without_evaluating():
    calls = []

    def fn(x):
        calls.append(x)
        return x - 0.3

    # the ends' values by hand: fn(0) is within ftol of a root already, fn(1) is not
    x, fx = illinois(fn, 0.3 - 1e-12, -1e-12, 1.0, 0.7, 1e-9, 0.0)
    assert (x, fx) == (0.3 - 1e-12, -1e-12)
    assert calls == []
    # the same with the ends given the other way round
    x, fx = illinois(fn, 1.0, 0.7, 0.3 + 1e-12, 1e-12, 1e-9, 0.0)
    assert (x, fx) == (0.3 + 1e-12, 1e-12)
    assert calls == []


# --- mutant 2: the hover's verdict compares the battery's power, not the shaft's ---------------

def _hover_power(w, rho, area, fm):
    """Momentum theory by hand: the ideal induced power over the figure of merit."""
    return w * math.sqrt(w / (2.0 * rho * area)) / fm


def test_a_hover_is_refused_on_the_battery_power_it_needs_not_the_shaft_power():
    w = 2177 * G0
    rho = 1.225  # the ISA at sea level
    shaft = _hover_power(w, rho, 39.6, 0.7)
    battery_power = shaft / 0.85  # all electric, through the drive's efficiency
    volts = 700.0
    # a pack limited by its current to a power between the two
    i_max = 0.5 * (shaft + battery_power) / volts
    pack = Battery(Table.constant(volts), Table.constant(0.0), TAXI.battery_charge_capacity,
                   max_current=i_max)
    problem = _taxi(dataclasses.replace(TAXI, battery=pack))
    q = problem.mission.initial_charge
    with pytest.raises(PhaseInfeasible, match="the hover needs"):
        hover_phase(problem, "hover_landing", 0.0, 45.0, 0.0, w, q, rho)
    # and a hybrid whose battery takes half: the battery's share fits though the shaft's
    # power does not
    hybrid = dataclasses.replace(TAXI, battery=dataclasses.replace(
        pack, max_current=0.75 * battery_power / volts), hybridization=0.5, tsfc=1e-5)
    phase = hover_phase(_taxi(hybrid), "hover_landing", 0.0, 45.0, 0.0, w, q, rho)
    assert phase.current[0] == pytest.approx(0.5 * battery_power / volts, rel=1e-12)


# --- mutant 12: no candidate altitude feasible: the first (lowest) one's failure -------------

def test_with_no_feasible_altitude_the_lowest_candidates_failure_is_reported():
    from docopt_cli.flight import FlightPlan
    from docopt_cli.flight.whole import choose_altitude

    # 150 kWh cannot carry 2.2 t over 400 km at any of these altitudes: 400 km at a
    # lift-to-drag ratio under 20 take W d / (L/D) = 2177 * 9.8 * 4e5 / 20 = 427 MJ, 119 kWh
    # at the propeller, 140 kWh from the pack, before the climb and the 11.94 kWh reserve
    problem = _taxi(distance=400e3)
    sol = choose_altitude(problem, FlightPlan(0.0, 0.0), (600.0, 900.0, 1200.0))
    assert not sol.success
    assert [row["altitude_m"] for row in sol.altitudes] == [600.0, 900.0, 1200.0]
    assert all(row["doc_usd"] is None for row in sol.altitudes)
    assert sol.message == sol.altitudes[0]["message"] != sol.altitudes[-1]["message"]


# --- mutant 7: a descent at the idle glide is labelled idle_thrust ----------------------------

def _isa_density(z):
    """The ISA troposphere's density at geometric altitude ``z`` [m], by hand."""
    h = 6356766.0 * z / (6356766.0 + z)
    t = 288.15 - 0.0065 * h
    return 101325.0 * (t / 288.15) ** (G0 / (0.0065 * 287.05287)) / (287.05287 * t)


def test_a_descent_at_the_idle_glide_names_idle_thrust(monkeypatch):
    from docopt_cli.flight import FlightPlan, solve_flight, whole
    from tests.problems import E430, E430_COSTS

    ac = dataclasses.replace(E430, cl_max=1.5, max_power=40e3, max_climb_rate=4.0,
                             max_descent_rate=5.0)
    m = CruiseMission(30e3, _isa_density(1500.0), 4600.0, 342000.0, gravity=9.8,
                      altitude=1500.0)
    phases = []
    flown = whole.vertical_phase

    def spy(*args, **kw):
        phases.append(flown(*args, **kw))
        return phases[-1]

    monkeypatch.setattr(whole, "vertical_phase", spy)
    sol = solve_flight(CruiseProblem(ac, E430_COSTS, m), FlightPlan(0.0, 0.0))
    assert sol.success
    descent = [p for p in phases if p.name == "descent"][-1]
    mid = 0.5 * (descent.altitude[1:] + descent.altitude[:-1])
    w = 0.5 * (descent.weight[1:] + descent.weight[:-1])
    for k, (h, v, vz) in enumerate(zip(mid, descent.airspeed, descent.vertical_speed)):
        # the idle glide by hand: W sin g = q S (C_D0 + C_D2 (W cos g / q S)^2)
        qs = 0.5 * _isa_density(h) * ac.wing_area * v * v
        sin = 0.0
        for _ in range(50):
            cl = w[k] * math.sqrt(1.0 - sin * sin) / qs
            sin = qs * (ac.cd0 + ac.cd2 * cl * cl) / w[k]
        assert -vz == pytest.approx(v * sin, rel=1e-9)
        assert -vz > 500 * 0.3048 / 60 * 1.01  # steeper than the least rate: not on it
        assert descent.limit[k] == "idle_thrust"


# --- mutant 15: a holding reserve is flown 1,500 ft above the destination ---------------------

@pytest.mark.parametrize("elevation", [0.0, 500.0, 1200.0])
def test_a_holding_reserve_holds_1500_ft_above_the_destination_not_above_sea_level(elevation):
    from docopt_cli.flight import Reserve, fly_reserve

    problem = _taxi()
    reserve = Reserve.by_rule("easa-nco-helicopter")
    flight = fly_reserve(problem, reserve, 2177 * G0, problem.mission.reserve_charge, 50.0,
                         600.0, elevation)
    # NCO.OP.126: 450 m (1,500 ft) above the destination, 1,500 ft = 457.2 m by definition
    assert flight.altitude == pytest.approx(elevation + 1500 * 0.3048, abs=1e-9)
    assert flight.duration == pytest.approx(20 * 60.0)


# --- mutant 11: with no room to cruise, the landing hover's draw counts against the reserve ---

def test_with_no_room_to_cruise_a_landing_hover_below_the_reserve_is_refused():
    from docopt_cli.flight import FlightPlan, Hover, solve_flight

    plan = FlightPlan(0.0, 0.0, Hover(30.0, 300.0, 15.0))
    free = solve_flight(_taxi(altitude=300.0, distance=14e3), plan)
    assert free.success and [p["distance_m"] for p in free.phases][2] == 0.0  # no cruise
    landing = free.charge[free.phase == "hover_landing"]
    start, end = float(landing[0]), float(landing[-1])
    # by hand: a 300 s hover draws P t / V of the pack's charge (well over an ampere-hour)
    assert start - end > 3600.0
    reserve = 0.5 * (start + end)  # kept until the landing hover, not after it
    m = dataclasses.replace(_taxi(altitude=300.0, distance=14e3).mission,
                            reserve_charge=reserve)
    sol = solve_flight(dataclasses.replace(_taxi(altitude=300.0, distance=14e3), mission=m),
                       plan)
    # the phases do not depend on the reserve with no cruise to trade it: the flight would
    # land at `end`, below the reserve
    assert not sol.success and str(sol.status) == "battery_depleted"
    assert "with no room to cruise" in sol.message


# --- late mutant 46: the fuel the descent and landing burn is kept on board in kg, not N ------

def test_a_hybrid_keeps_for_its_landing_hover_the_fuel_it_burns_and_no_more():
    from docopt_cli.flight import FlightPlan, Hover, solve_flight

    ac = dataclasses.replace(TAXI, hybridization=0.5, tsfc=2.55e-5)
    costs = dataclasses.replace(COSTS, fuel=0.115 / KWH)
    m = CruiseMission(60e3, 1.155, 1800.0 * G0, ac.battery_charge_capacity, altitude=600.0)
    sol = solve_flight(CruiseProblem(ac, costs, m), FlightPlan(0.0, 0.0, Hover(30.0, 60.0, 15.0)))
    # 100 kg of fuel above the empty mass; the landing hover burns by hand the thrust W for
    # 60 s at the engines' half: tsfc (1 - h) W t, about 13 kg, and the whole flight about 40
    assert sol.success, sol.message
    landing = next(p for p in sol.phases if p["name"] == "hover_landing")
    w_land = float(sol.weight[sol.phase == "hover_landing"][0])
    assert landing["fuel_kg"] == pytest.approx(2.55e-5 * 0.5 * w_land * 60.0, rel=1e-9)
    burnt = sum(p["fuel_kg"] for p in sol.phases)
    assert burnt < 50.0
    assert float(sol.weight[-1]) / G0 == pytest.approx(1800.0 - burnt, rel=1e-9)


# --- late mutant 47: the airspeed cap is named by the lower of the two caps ------------------

@pytest.mark.parametrize("max_airspeed", [None, 95.0, 120.0])
def test_the_mach_cap_is_named_where_it_is_the_lower_cap(monkeypatch, max_airspeed):
    from docopt_cli.flight import FlightPlan, solve_flight, whole

    ac = dataclasses.replace(TAXI, max_airspeed=max_airspeed, max_mach=0.26)
    phases = []
    flown = whole.vertical_phase

    def spy(*args, **kw):
        phases.append(flown(*args, **kw))
        return phases[-1]

    monkeypatch.setattr(whole, "vertical_phase", spy)
    sol = solve_flight(_taxi(ac), FlightPlan(0.0, 0.0))
    assert sol.success
    descent = [p for p in phases if p.name == "descent"][-1]
    mid = 0.5 * (descent.altitude[1:] + descent.altitude[:-1])
    t = 288.15 - 0.0065 * 6356766.0 * mid / (6356766.0 + mid)
    mach_cap = 0.26 * np.sqrt(1.4 * 287.05287 * t)  # by hand: about 88 m/s
    at_cap = np.flatnonzero(np.abs(descent.airspeed / mach_cap - 1.0) < 1e-6)
    assert at_cap.size  # the taxi's descent rides its airspeed cap (as at max_airspeed 89 m/s)
    for k in at_cap:
        assert descent.limit[k].split("+")[0] == "max_mach"


# --- late mutant 48: a holding reserve slows down as the fuel burns --------------------------

def test_a_thermal_holding_reserve_burns_breguets_endurance_fuel():
    from docopt_cli.flight import Reserve, fly_reserve

    ac = dataclasses.replace(TAXI, tsfc=2e-4)
    problem = _taxi(ac)
    reserve = Reserve.by_rule("easa-nco-aeroplane-night", hybridization=0.0)  # 45 min
    w0 = 2177 * G0
    flight = fly_reserve(problem, reserve, w0, 0.0, 50.0, 600.0, 0.0)
    # Breguet by hand: at the minimum-drag airspeed of a parabolic polar the drag is
    # 2 W sqrt(C_D0 C_D2) whatever the weight, so dW/dt = -g tsfc 2 sqrt(C_D0 C_D2) W
    k = G0 * 2e-4 * 2.0 * math.sqrt(ac.cd0 * ac.cd2)
    assert flight.duration == 45 * 60.0
    assert flight.fuel_weight == pytest.approx(w0 * (1.0 - math.exp(-k * 45 * 60.0)),
                                               rel=1e-6)
    assert flight.fuel_weight > 0.25 * w0  # a third of the weight burnt: the speed must follow
    rho = _isa_density(1500 * 0.3048)
    v_md = math.sqrt(2.0 * w0 / (rho * ac.wing_area)) * (ac.cd2 / ac.cd0) ** 0.25
    assert flight.airspeed == pytest.approx(v_md, rel=1e-6)
    assert flight.charge == 0.0 and flight.energy == 0.0
