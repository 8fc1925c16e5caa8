"""Gaps before the sixth audit in the whole flight's reports (mutants planted by hand, each
survived the suite): every expected figure is worked out here by hand from the polar, the
paper's constant-voltage battery and the rule's minutes, not copied from the package."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from docopt_cli.battery import Battery, Table
from docopt_cli.flight import FlightPlan, Hover, Reserve, fly, solve_flight
from docopt_cli.flight.mission import Arrival
from docopt_cli.model import Costs
from tests.flight.test_whole import E430_CLIMB, TAXI, e430, isa, taxi

KWH = 3.6e6


def test_the_reserve_block_reports_the_reserve_flights_own_charge_not_the_floor_under_it():
    # the e430 (all electric, 133.2 V constant, eta 0.7, S 11.37 m^2, CD0 0.035, CD2 0.009,
    # 4600 N) with a battery floor of 5 % under a reserve its short flight keeps anyway: the
    # reserve's charge is what its 10 min and 5 km alternate at the final cruise airspeed
    # draw, P t / U, whatever the floor (a mutant that reports the start charge, floor
    # included, is off by the floor)
    floor = 0.05 * E430_CLIMB.battery_charge_capacity
    problem = e430(altitude=900.0, distance=15e3, reserve_charge=floor)
    reserve = Reserve.by_rule("custom", alternate=5e3, minutes=600.0, speed="cruise")
    sol = fly(problem, FlightPlan(), (900.0,), reserve=reserve)
    assert sol.success
    v = float(sol.cruise.airspeed[-1])
    q = 0.5 * isa(900.0)[0] * v * v * 11.37
    power = (q * 0.035 + 0.009 * 4600.0 ** 2 / q) * v / 0.7
    seconds = 600 + 5e3 / v
    charge = power * seconds / 133.2
    block = sol.reserve
    assert block["charge_ah"] == pytest.approx(charge / 3600.0, rel=1e-8)
    assert block["energy_kwh"] == pytest.approx(charge * 133.2 / KWH, rel=1e-8)
    assert block["duration_s"] == pytest.approx(seconds, rel=1e-12)
    assert block["airspeed_mps"] == v
    assert block["minutes"] == 10.0
    # what must remain at landing is the floor plus the reserve flight, and it does
    assert block["landing_charge_needed_ah"] == pytest.approx((floor + charge) / 3600.0,
                                                              rel=1e-8)
    assert sol.charge[-1] > floor + charge


def _at_time_price(problem, price):
    return dataclasses.replace(problem, costs=dataclasses.replace(problem.costs, time=price))


def test_an_arrival_at_exactly_the_slowest_flights_time_is_met_at_no_time_price():
    # docs/whole-flight.md: the flight time falls as the time price rises, the slowest sensible
    # flight is the one with no time cost. Its own flight time is therefore reachable, at an
    # implied price of 0 USD/h (a mutant that widens the "too late" test by the tolerance
    # refuses it as infeasible)
    problem = e430(altitude=900.0)
    slowest = fly(_at_time_price(problem, 0.0), FlightPlan(), (900.0,))
    assert slowest.success
    sol = fly(problem, FlightPlan(), (900.0,), arrival=Arrival(flight_time=slowest.flight_time))
    assert sol.success, sol.message
    assert sol.flight_time == slowest.flight_time
    assert sol.arrival["implied_time_cost_usd_per_h"] == 0.0
    # priced at the config's own time cost: the zero-price flight's DOC plus its time at it
    assert sol.doc_time[-1] == pytest.approx(problem.costs.time * sol.flight_time, rel=1e-12)


def test_an_arrival_beyond_an_hour_is_quoted_in_hours_minutes_and_seconds():
    # 7384 s is 2 h 3 min 4 s by hand (7384 = 2 * 3600 + 3 * 60 + 4); the e430's slowest
    # sensible flight over 30 km takes well under that, so the time cannot be met and the
    # verdict quotes it (minutes within the hour, not 123 of them)
    problem = e430(altitude=900.0)
    sol = fly(problem, FlightPlan(), (900.0,), arrival=Arrival(flight_time=7384.0))
    assert not sol.success and str(sol.status) == "arrival_infeasible"
    assert "no flight meets a flight time of 2 h 03 min 04 s (7384.0 s)" in sol.message
    window = fly(problem, FlightPlan(), (900.0,), arrival=Arrival(after=3 * 3600.0 + 59.6))
    assert not window.success
    # 10859.6 s rounds to 10860 s = 3 h 01 min 00 s
    assert "between 3 h 01 min 00 s (10859.6 s) and any" in window.message


def test_a_fuel_only_vtol_with_an_empty_battery_hovers_on_its_fuel():
    # the taxi as a thermal helicopter (hybridization 0, TSFC 1e-5 kg/(N s)), its battery
    # empty and no battery reserve: the hover draws no charge, so it leaves exactly the reserve
    # (0 Ah above 0 Ah), which is not "more than on board"; the take-off hover burns, by hand,
    # S_fc W t = 1e-5 * 2177 g0 * 30 s of fuel (thrust W in hover, eq. 5 of the paper)
    thermal = dataclasses.replace(TAXI, hybridization=0.0, tsfc=1e-5)
    base = taxi()
    problem = dataclasses.replace(base, aircraft=thermal, costs=Costs(0.2, 0.15 / KWH, 0.8),
                                  mission=dataclasses.replace(base.mission, initial_charge=0.0,
                                                              reserve_charge=0.0))
    sol = solve_flight(problem, FlightPlan(0.0, 0.0, Hover(30.0, 45.0, 15.0)))
    assert sol.success, sol.message
    assert sol.charge.max() == 0.0
    hover = sol.phases[0]
    assert hover["name"] == "hover_takeoff"
    assert hover["fuel_kg"] == pytest.approx(1e-5 * 2177 * 9.80665 * 30.0, rel=1e-12)


@pytest.mark.parametrize(("departure", "destination", "hover"), [
    (0.0, 800.0, None), (800.0, 0.0, None), (0.0, 590.0, Hover(30.0, 45.0, 15.0))])
def test_a_cruise_below_either_end_is_refused_by_the_api(departure, destination, hover):
    # solve_flight: "the cruise altitude is below the departure or destination (with the hover
    # height)": at 600 m, an end at 800 m (or 590 m plus a 15 m hover) lies above it, whichever
    # end it is
    problem = taxi(altitude=600.0)
    with pytest.raises(ValueError, match="is below the departure or destination"):
        solve_flight(problem, FlightPlan(departure, destination, hover))


def test_with_no_room_to_cruise_a_reserve_just_under_the_landing_charge_is_kept():
    # the taxi over 14 km at 300 m: the climb and descent meet with no cruise between (as in
    # tests/flight/test_audit_round3b.py); with no cruise to trade it, the reserve does not
    # change the phases, so a reserve 1e-5 of the pack below what the flight lands with is
    # kept (a verdict widened by a tolerance of 1e-3 of the pack refuses it), and one 1e-5
    # above is not
    from tests.flight.test_audit_round3b import _taxi as taxi_at

    plan = FlightPlan(0.0, 0.0, Hover(30.0, 45.0, 15.0))
    problem = taxi_at(altitude=300.0, distance=14e3)
    free = solve_flight(problem, plan)
    assert free.success and [p["distance_m"] for p in free.phases][2] == 0.0  # no cruise
    cap = TAXI.battery_charge_capacity
    land = float(free.charge[-1])

    def with_reserve(r):
        m = dataclasses.replace(problem.mission, reserve_charge=r)
        return solve_flight(dataclasses.replace(problem, mission=m), plan)

    kept = with_reserve(land - 1e-5 * cap)
    assert kept.success, kept.message
    assert float(kept.charge[-1]) == pytest.approx(land, rel=1e-9)
    short = with_reserve(land + 1e-5 * cap)
    assert not short.success and str(short.status) == "battery_depleted"
    assert "with no room to cruise" in short.message


def test_a_hover_the_pack_cannot_power_is_a_phase_verdict_in_words():
    # docs/errors.md's class 3 messages are sentences: the phase is named in words ("the hover
    # takeoff cannot be flown at 0 m: ..."), not by its identifier; the pack here delivers at
    # most 700 V * 100 A = 70 kW, far below the taxi's hover (momentum theory: some 400 kW)
    pack = Battery(Table.constant(700.0), Table.constant(0.0), TAXI.battery_charge_capacity,
                   max_current=100.0)
    problem = dataclasses.replace(taxi(), aircraft=dataclasses.replace(TAXI, battery=pack))
    sol = solve_flight(problem, FlightPlan(0.0, 0.0, Hover(30.0, 45.0, 15.0)))
    assert not sol.success and str(sol.status) == "phase_infeasible"
    assert sol.message.startswith("the hover takeoff cannot be flown at 0 m: the hover needs ")
    assert "which delivers at most 70 kW (max battery current)" in sol.message


def test_a_whole_flights_battery_loss_counts_its_hovers():
    # the taxi on an 800 V, 0.05 ohm pack, from and to pads 15 m under its 600 m cruise: the
    # hovers rise straight to the cruise altitude (no climb, no descent), so the flight's
    # I^2 R loss is the cruise's plus the two hovers', each at a constant power by momentum
    # theory, P = (W^1.5 / (FM sqrt(2 rho A)) + W h / t) / eta, drawn at the smaller root
    # I = 2P / (V + sqrt(V^2 - 4RP)) for its t seconds (all electric: W does not change)
    volts, ohms = 800.0, 0.05
    pack = Battery(Table.constant(volts), Table.constant(ohms), TAXI.battery_charge_capacity)
    problem = dataclasses.replace(taxi(), aircraft=dataclasses.replace(TAXI, battery=pack))
    sol = solve_flight(problem, FlightPlan(585.0, 585.0, Hover(30.0, 45.0, 15.0)))
    assert sol.success, sol.message
    assert [p["name"] for p in sol.phases] == ["hover_takeoff", "cruise", "hover_landing"]
    w, rho = 2177 * 9.80665, isa(585.0)[0]
    induced = w ** 1.5 / (0.7 * math.sqrt(2 * rho * 39.6))

    def loss(power, seconds):
        i = 2 * power / (volts + math.sqrt(volts ** 2 - 4 * ohms * power))
        return i * i * ohms * seconds

    hovers = loss((induced + w * 15.0 / 30.0) / 0.85, 30.0) + loss(induced / 0.85, 45.0)
    assert sol.battery_loss_energy - sol.cruise.battery_loss_energy == pytest.approx(
        hovers, rel=1e-9)


def test_the_cruise_energy_of_a_sagging_pack_is_the_integral_of_its_voltage():
    # the e430 on a pack whose open-circuit voltage falls from 140 V full to 120 V empty, with
    # free electricity and a wear price per kWh (so the energy is not read off the electricity
    # bill): the cruise's chemical energy is the integral of V_oc over the charge it draws,
    # by hand 120 (q_a - q_b) + 10 (q_a^2 - q_b^2) / Q_cap for V_oc = 120 + 20 Q / Q_cap
    cap = E430_CLIMB.battery_charge_capacity
    pack = Battery(Table((0.0, 1.0), (120.0, 140.0)), Table.constant(0.0), cap)
    problem = dataclasses.replace(e430(altitude=900.0),
                                  aircraft=dataclasses.replace(E430_CLIMB, battery=pack),
                                  costs=Costs(0.0005, 0.0, 0.0, battery_wear=0.1 / KWH))
    sol = solve_flight(problem, FlightPlan())
    assert sol.success, sol.message
    qa, qb = float(sol.cruise.charge[0]), float(sol.cruise.charge[-1])
    assert qa > qb
    energy = 120.0 * (qa - qb) + 10.0 * (qa * qa - qb * qb) / cap
    cruise = next(p for p in sol.phases if p["name"] == "cruise")
    assert cruise["energy_kwh"] == pytest.approx(energy / KWH, rel=1e-12)


@pytest.mark.parametrize("headwind", [8.0, -8.0])
def test_the_climb_and_descent_ground_speed_is_what_covers_their_ground(headwind):
    # kinematics: the ground the climb and descent cover in each interval of the profile is
    # the ground speed times the time; in an 8 m/s head- or tailwind (3 m/s across) the
    # reported ground speed (the mean of an interval's ends) must say so, within 0.5 % (a
    # ground speed with the headwind's sign flipped is 16 m/s off); and at each row it is the
    # wind triangle's: the horizontal airspeed sqrt(v^2 - v_z^2), crabbed into the crosswind,
    # less the headwind
    from docopt_cli.model import Wind

    problem = e430(altitude=900.0, wind=Wind.constant(headwind, 3.0))
    sol = solve_flight(problem, FlightPlan())
    assert sol.success, sol.message
    for name in ("climb", "descent"):
        rows = np.flatnonzero(sol.phase == name)
        dx, dt = np.diff(sol.distance[rows]), np.diff(sol.time[rows])
        vg = 0.5 * (sol.ground_speed[rows][1:] + sol.ground_speed[rows][:-1])
        np.testing.assert_allclose(vg, dx / dt, rtol=0.005)
        assert np.all(sol.headwind[rows] == headwind)
        assert np.all(sol.crosswind[rows] == 3.0)
        v, vz = sol.airspeed[rows], sol.vertical_speed[rows]
        np.testing.assert_allclose(sol.ground_speed[rows],
                                   np.sqrt(v * v - vz * vz - 9.0) - headwind, rtol=1e-12)


def test_a_long_hover_on_a_sagging_pack_draws_the_closed_form_charge():
    # a lossless pack whose open-circuit voltage is affine in the charge, V = a + B Q, at the
    # hover's constant power P: dQ/dt = -P / (a + B Q), so a Q + B Q^2 / 2 falls by P t (a
    # closed form); and with no resistance the chemical energy drawn is P t exactly. A 10 min
    # hover of the taxi draws some 60 % of the pack, where the current rises by a half
    from docopt_cli.flight.vertical import hover_phase
    from tests.flight.test_audit_round3b import _hover_power
    from tests.flight.test_audit_round3b import _taxi as taxi_at

    cap = TAXI.battery_charge_capacity
    a, b = 500.0, 400.0
    pack = Battery(Table((0.0, 1.0), (a, a + b)), Table.constant(0.0), cap)
    problem = taxi_at(dataclasses.replace(TAXI, battery=pack))
    w, t = 2177 * 9.80665, 600.0
    phase = hover_phase(problem, "hover_landing", 0.0, t, 0.0, w, cap, 1.225)
    power = _hover_power(w, 1.225, 39.6, 0.7) / 0.85
    slope = b / cap
    c = a * cap + 0.5 * slope * cap * cap - power * t
    q_end = (-a + math.sqrt(a * a + 2 * slope * c)) / slope
    assert 0.5 < (cap - q_end) / cap < 0.7
    assert phase.charge[-1] == pytest.approx(q_end, rel=1e-6)
    assert phase.energy[-1] == pytest.approx(power * t, rel=1e-12)
    assert phase.current[0] == pytest.approx((cap - q_end) / t, rel=1e-6)  # the mean


@pytest.mark.parametrize("top", [2100.0, 1700.0])
def test_no_layer_of_a_climb_or_descent_is_thicker_than_200_m(top):
    # vertical.py: "Largest altitude step of a climb or descent [m]; at least MIN_LAYERS
    # layers": 2,100 m climbed in 200 m layers is 11 of them (10 would be 210 m thick), 1,700
    # m is 9; never fewer than 8
    from docopt_cli.flight.vertical import Prices, vertical_phase

    problem = e430(altitude=top + 300.0)
    prices = Prices(0.0, 0.0, 0.0)
    up = vertical_phase(problem, "climb", 300.0, top + 300.0, 4600.0, 3.4e5, prices)
    down = vertical_phase(problem, "descent", top + 300.0, 300.0, 4600.0, 3.4e5, prices)
    for phase in (up, down):
        steps = np.abs(np.diff(phase.altitude))
        assert steps.max() <= 200.0 + 1e-9
        assert len(steps) == math.ceil(top / 200.0)


def test_a_climb_with_power_to_spare_is_held_at_the_steepest_path_of_30_degrees():
    # vertical.py: the steepest flight path the search allows is sin(gamma) = 0.5 (30 deg);
    # the e430 with 10 MW and no climb-rate limit climbs on that bound
    from docopt_cli.flight.vertical import Prices, vertical_phase

    strong = dataclasses.replace(E430_CLIMB, max_power=1e7, max_climb_rate=None)
    problem = dataclasses.replace(e430(altitude=1500.0), aircraft=strong)
    climb = vertical_phase(problem, "climb", 300.0, 1500.0, 4600.0, 3.4e5,
                           Prices(0.0, 0.0, 0.0))
    sin = climb.vertical_speed / climb.airspeed
    assert sin.max() == pytest.approx(0.5, rel=1e-9)
    assert "max_flight_path_angle" in "+".join(climb.limit)


def test_a_descent_steeper_than_the_aircraft_may_fly_names_the_least_rate():
    # the e430 may descend at 5 m/s at most: a least vertical speed of 6 m/s cannot be flown,
    # and the verdict says so for the descent ("descends", not "climbs")
    from docopt_cli.flight.vertical import PhaseInfeasible, Prices, vertical_phase

    with pytest.raises(PhaseInfeasible) as info:
        vertical_phase(e430(altitude=1500.0), "descent", 1500.0, 300.0, 4600.0, 3.4e5,
                       Prices(0.0, 0.0, 0.0), min_rate=6.0)
    assert info.value.reason == "no airspeed descends at 6 m/s or more within the aircraft's " \
        "limits"
    assert info.value.altitude == 1500.0  # the first layer already
