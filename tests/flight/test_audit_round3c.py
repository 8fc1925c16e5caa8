"""The third audit of round three (docs/mutation-audit.md, "Round three, third audit"): what the
whole flight's tests missed, each against a reference of its own (the docs' rules, momentum
theory and the battery's circuit by hand, the flight-time ordering of the arrival's search)."""

from __future__ import annotations

import dataclasses
import math
import re

import numpy as np

from docopt_cli.battery import Battery, Table
from docopt_cli.flight import Arrival, FlightPlan, Hover, Reserve, fly, solve_flight
from docopt_cli.flight.vertical import Prices, vertical_phase
from tests.flight.test_whole import EFANX_CLIMB, TAXI, e430, efanx, isa, taxi

KWH = 3.6e6


def _with_pack(problem, pack):
    return dataclasses.replace(problem, aircraft=dataclasses.replace(problem.aircraft,
                                                                     battery=pack))


# --- mutant 2: the battery's power bound in the climb --------------------------------------------

def _on_a_350_a_pack():
    """The air taxi's whole flight on an 800 V pack limited to 350 A."""
    pack = Battery(Table.constant(800.0), Table.constant(0.0), TAXI.battery_charge_capacity,
                   max_current=350.0)
    sol = solve_flight(_with_pack(taxi(), pack), FlightPlan(0.0, 0.0))
    assert sol.success
    return sol, sol.phase == "climb"


def test_a_climb_never_draws_more_than_the_packs_current_limit():
    # docs/physics.md: "a current above max_battery_current ... cannot be drawn". 350 A at 800 V
    # is 280 kW at the terminals, 238 kW of propulsive power after the 0.85 efficiency: below
    # max_power (300 kW), so the pack's limit is the climb's.
    sol, climb = _on_a_350_a_pack()
    assert climb.any()
    assert sol.current[climb].max() <= 350.0 * (1 + 1e-9)
    assert sol.current[climb].max() >= 350.0 * (1 - 1e-6)  # and it binds


# --- mutant 6: the hover's energy is the chemical energy -----------------------------------------

def test_a_hovers_energy_is_the_open_circuit_voltage_times_the_charge_drawn():
    # With a resistance the terminal power P = (V_oc - I R) I; the chemical energy drawn (what
    # electricity is priced on, docs/physics.md) is the integral of V_oc I over the hover,
    # with I the smaller root at the charge of each moment (the open-circuit voltage falls as
    # the charge does, so the current rises): an ODE in time, by scipy here.
    from scipy.integrate import solve_ivp

    r = 0.08
    cap = TAXI.battery_charge_capacity
    pack = Battery(Table((0.0, 1.0), (700.0, 820.0)), Table.constant(r), cap)
    sol = solve_flight(_with_pack(taxi(), pack), FlightPlan(0.0, 0.0, Hover(30.0, 45.0, 15.0)))
    assert sol.success
    w = 2177 * 9.80665
    shaft = w ** 1.5 / (0.7 * math.sqrt(2 * isa(0.0)[0] * 39.6)) + w * 15.0 / 30.0
    p = shaft / 0.85

    def rates(_, y):
        v = 700.0 + 120.0 * y[0] / cap  # full at take-off: 820 V
        current = 2 * p / (v + math.sqrt(v * v - 4 * r * p))
        return [-current, v * current]

    ode = solve_ivp(rates, (0.0, 30.0), [cap, 0.0], rtol=1e-12, atol=1e-9)
    q_end, energy = ode.y[:, -1]
    take_off = sol.phases[0]
    assert take_off["name"] == "hover_takeoff"
    assert math.isclose(take_off["energy_kwh"] * KWH, energy, rel_tol=1e-9)
    assert math.isclose(sol.charge[sol.phase == "hover_takeoff"][-1], q_end, rel_tol=1e-12)
    # not the start's circuit held over the hover (what it was): as the voltage falls the
    # current rises, and the losses with it: 0.04 % more here
    v0 = 820.0
    held = v0 * 2 * p / (v0 + math.sqrt(v0 * v0 - 4 * r * p)) * 30.0
    assert energy > held * (1 + 2e-4)
    # and its electricity cost is that energy's
    assert math.isclose(take_off["doc_usd"], 0.2 * 30 + 0.15 / KWH * energy, rel_tol=1e-9)


def test_a_landing_hover_that_passes_the_packs_limit_before_its_end_cannot_be_flown():
    # The current a hover needs rises as the open-circuit voltage falls with the charge: a pack
    # whose limit admits the hover's start but not its end cannot land (once the start's
    # circuit was held over the whole hover, and such a hover was flown). The current by hand
    # at the start, the limit set 0.1 % above it, then 5 % above it (admitted to the end).
    import pytest

    from docopt_cli.flight.vertical import PhaseInfeasible, hover_phase

    r, cap = 0.06, TAXI.battery_charge_capacity
    q = 0.3 * cap  # a landing low in charge: 600 + 240 * 0.3 = 672 V open-circuit
    w = 2177 * 9.80665
    p = w ** 1.5 / (0.7 * math.sqrt(2 * isa(0.0)[0] * 39.6)) / 0.85
    v = 600.0 + 240.0 * 0.3
    start = 2 * p / (v + math.sqrt(v * v - 4 * r * p))

    def landing(limit):
        pack = Battery(Table((0.0, 1.0), (600.0, 840.0)), Table.constant(r), cap,
                       max_current=limit)
        return hover_phase(_with_pack(taxi(), pack), "hover_landing", 0.0, 45.0, 0.0, w, q,
                           isa(0.0)[0])

    with pytest.raises(PhaseInfeasible, match="by the end of the hover"):
        landing(1.001 * start)
    phase = landing(1.05 * start)
    assert phase.current[0] > start  # the mean current: above the start's
    assert phase.charge[-1] < q - 45.0 * start


# --- mutant 7: the climb's limits are named for what binds ---------------------------------------

def _climb_layers(aircraft):
    problem = dataclasses.replace(taxi(), aircraft=aircraft)
    w, q = problem.mission.initial_weight, problem.mission.initial_charge
    return vertical_phase(problem, "climb", 15.0, 1500.0, w, q, Prices(0.0, 0.0, 1e-3))


def test_a_climb_on_its_power_is_named_max_power_and_on_its_rate_max_climb_rate():
    # Two climbs where only one bound binds: a climb rate the power cannot reach (12 m/s) and a
    # power the rate never needs (2 MW). Each layer's label names the bound its thrust times
    # airspeed or its vertical speed sits on, by hand.
    on_power = _climb_layers(dataclasses.replace(TAXI, max_climb_rate=12.0))
    on_rate = _climb_layers(dataclasses.replace(TAXI, max_power=2e6))
    for phase, bound, name, other in ((on_power, 300e3, "max_power", "max_climb_rate"),
                                      (on_rate, 5.08, "max_climb_rate", "max_power")):
        power = phase.thrust * phase.airspeed
        value = power if name == "max_power" else phase.vertical_speed
        for k, label in enumerate(phase.limit):
            parts = label.split("+")
            assert math.isclose(value[k], bound, rel_tol=1e-6), (k, value[k])
            assert name in parts and other not in parts, (k, label)


# --- mutant 12: with no cruise, the descent starts where the climb ends --------------------------

def test_with_no_cruise_the_charge_never_rises_and_the_phases_draw_it_all():
    # docs/whole-flight.md: a descent regenerates nothing, so the charge never rises along the
    # flight; with the paper's battery each phase draws its energy over the pack's voltage.
    sol = solve_flight(e430(), FlightPlan(0.0, 0.0))  # 30 km at 1,500 m: climb and descent meet
    assert sol.success
    assert np.all(np.diff(sol.charge) <= 1e-9)
    drawn = sum(p["energy_kwh"] for p in sol.phases) * KWH / 133.2
    assert math.isclose(float(sol.charge[0] - sol.charge[-1]), drawn, rel_tol=1e-9)


# --- mutant 13: the phases' terminal voltage -----------------------------------------------------

def test_the_terminal_voltage_is_the_open_circuit_voltage_less_the_resistance_drop():
    # V = V_oc(soc) - I R at every sample (the circuit of docs/physics.md): below V_oc while the
    # pack discharges, in every phase.
    r = 0.08
    pack = Battery(Table((0.0, 1.0), (700.0, 820.0)), Table.constant(r),
                   TAXI.battery_charge_capacity)
    sol = solve_flight(_with_pack(taxi(), pack), FlightPlan(0.0, 0.0))
    assert sol.success
    voc = 700.0 + 120.0 * sol.charge / TAXI.battery_charge_capacity
    expected = voc - sol.current * r
    for name in ("climb", "cruise", "descent"):
        rows = sol.phase == name
        assert rows.any()
        # within 0.5 % (the phases' rows take V_oc at their layers' middles)
        assert np.all(np.abs(sol.terminal_voltage[rows] - expected[rows]) <= 5e-3 * voc[rows])
        assert np.all(sol.terminal_voltage[rows] <= voc[rows] + 1e-9)


# --- mutant 14: the reserve's fuel must remain at landing ----------------------------------------

def test_a_hybrid_that_cannot_keep_its_reserves_fuel_is_not_flown_without_it():
    # docs/whole-flight.md: the reserve's fuel "must remain at landing". The E-Fan X with 2,400 kg
    # of fuel above its zero-fuel mass and a 30-minute reserve on its engines alone (about
    # 1,500 kg) cannot keep both: either no flight, or one that lands with the reserve's fuel.
    g = 9.8
    zero_fuel = 430000.0 / g - 2400.0
    problem = dataclasses.replace(efanx(distance=300e3), aircraft=dataclasses.replace(
        EFANX_CLIMB, zero_fuel_mass=zero_fuel))
    reserve = Reserve.by_rule("faa-vfr-day", hybridization=0.0)
    sol = fly(problem, FlightPlan(0.0, 0.0), (8000.0,), reserve=reserve)
    assert sol.reserve is not None and sol.reserve["fuel_kg"] > 1000.0
    if sol.success:
        assert sol.weight[-1] / g - zero_fuel >= sol.reserve["fuel_kg"] * (1 - 1e-9)


# --- mutant 15: the arrival verdict's fastest and slowest flights --------------------------------

def test_an_arrival_sooner_than_possible_names_the_fastest_flight_faster_than_the_free_one():
    # The flight time falls as the time price rises (docs/whole-flight.md): the fastest
    # feasible flight is no slower than the free optimum, the slowest sensible one no faster.
    free = fly(e430(), FlightPlan(0.0, 0.0), (1500.0,))
    sol = fly(e430(), FlightPlan(0.0, 0.0), (1500.0,), arrival=Arrival(flight_time=60.0))
    assert free.success and not sol.success
    assert str(sol.status) == "arrival_infeasible"
    fastest, slowest = (float(t) for t in re.findall(r"\((\d+\.\d) s\)", sol.message)[1:3])
    assert fastest < free.flight_time < slowest


# --- mutant 17: the contingency's fuel -----------------------------------------------------------

def test_the_contingency_keeps_its_share_of_the_trips_fuel_in_kilograms():
    # docs/whole-flight.md: "contingency adds a share of the trip's charge and fuel". With ample
    # fuel the reserve does not bind, and what must remain at landing is the reserve's fuel plus
    # 5 % of the fuel the phases burn.
    sol = fly(efanx(distance=300e3), FlightPlan(0.0, 0.0), (8000.0,),
              reserve=Reserve.by_rule("faa-vfr-day", contingency=0.05, hybridization=0.0))
    assert sol.success
    trip = sum(p["fuel_kg"] for p in sol.phases)
    assert trip > 500.0
    assert math.isclose(sol.reserve["landing_fuel_needed_kg"],
                        sol.reserve["fuel_kg"] + 0.05 * trip, rel_tol=1e-9)


# --- mutant 19: a hybrid's holding airspeed ------------------------------------------------------

def test_a_hybrids_best_endurance_airspeed_is_the_least_power_by_a_brute_force():
    # docs/whole-flight.md: "holding is the best-endurance airspeed (least power drawn,
    # electric and fuel together ...)". The E-Fan X (25 % electric): the battery's share
    # beta D v / eta plus the fuel's heating value times its flow tsfc (1 - beta) D, in watts,
    # on a grid of 0.001 m/s over 40 to 200 m/s (no stall speed or cap).
    from docopt_cli.flight.reserve import endurance_airspeed
    from tests.problems import EFANX, efanx_problem

    w, h = 400000.0, 457.2
    rho = isa(h)[0]
    v = np.linspace(40.0, 200.0, 160001)
    q = 0.5 * rho * v * v * EFANX.wing_area
    drag = q * EFANX.cd0 + EFANX.cd2 * w * w / q
    beta = EFANX.hybridization
    power = beta * drag * v / EFANX.electrical_efficiency + \
        EFANX.fuel_heating_value * EFANX.tsfc * (1 - beta) * drag
    best = float(v[np.argmin(power)])
    assert abs(endurance_airspeed(efanx_problem(), h, w) - best) <= 2e-3


# --- the audit's third defect: a climb whose vertical-speed range is a point -------------------

def test_a_climb_held_to_its_least_rate_by_the_pack_names_both_bounds():
    # The 350 A pack above holds the climb at its least vertical speed (500 ft/min, 2.54 m/s)
    # where it draws the pack's whole current: the range of vertical speeds has shrunk to that
    # point, and the layers there sit on both bounds. Each such layer must name both, whatever
    # fraction of the (empty) range the search reports.
    sol, climb = _on_a_350_a_pack()
    at_both = climb & (np.abs(sol.vertical_speed - 0.00508 * 500) <= 1e-6) & \
        (sol.current >= 350.0 * (1 - 1e-6))
    assert at_both.any()
    for name in sol.active_limit[at_both]:
        assert "max_battery_current" in name and "min_vertical_rate" in name, name
