"""Invariants of the general model's optimum over random packs, prices and wear (hypothesis),
each recomputed here from the returned profile with the model written out afresh: the
Hamiltonian per metre is constant along the route, the costates end where the terminal
conditions put them, and the current is the smaller root at the returned airspeed."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from docopt_cli.battery import Battery, Table, charge_capacity_from_energy
from docopt_cli.cruise import solve_cruise
from docopt_cli.model import Woehler
from tests.problems import KWH, e430_problem, efanx_problem


@st.composite
def packs(draw):
    """An E430 or an E-Fan X with a random sagging, resistive pack and random wear."""
    hybrid = draw(st.booleans())
    p = efanx_problem() if hybrid else e430_problem()
    ac = p.aircraft
    u = ac.battery_voltage
    empty = u * draw(st.floats(0.7, 0.95))
    full = u * draw(st.floats(1.0, 1.2))
    ocv = Table((0.0, draw(st.floats(0.2, 0.8)), 1.0),
                (empty, empty + draw(st.floats(0.3, 0.7)) * (full - empty), full))
    # Resistances of 0.1 % to 3 % of the voltage over the paper's current (hundreds of A for
    # the E-Fan X, about 100 A for the E430).
    current = 800.0 if hybrid else 110.0
    r = u / current * draw(st.floats(0.001, 0.03))
    capacity = charge_capacity_from_energy(ac.battery_capacity, ocv)
    pack = Battery(ocv, Table.constant(r), capacity)
    costs = p.costs
    if draw(st.booleans()):
        costs = dataclasses.replace(costs, battery_wear=draw(st.floats(0.0, 2.0)) / KWH)
    else:
        price = draw(st.floats(1e3, 1e5)) * (100.0 if hybrid else 1.0)
        costs = dataclasses.replace(costs, woehler=Woehler(price, 2000.0, 0.8,
                                                           draw(st.floats(1.0, 2.5))))
    q0 = draw(st.floats(0.6, 0.97)) * capacity
    mission = dataclasses.replace(p.mission, initial_charge=q0,
                                  distance=p.mission.distance * draw(st.floats(0.3, 1.0)))
    return dataclasses.replace(p, aircraft=dataclasses.replace(ac, battery=pack), costs=costs,
                               mission=mission)


def recomputed(p, s):
    """``(H per metre, current)`` along the profile from the model written out here."""
    ac, c, m = p.aircraft, p.costs, p.mission
    b = ac.battery
    soc = s.charge / b.charge_capacity
    voc = np.interp(soc, b.open_circuit_voltage.soc, b.open_circuit_voltage.values)
    r = b.resistance.values[0]
    v, w = s.airspeed, s.weight
    q_s = m.air_density * ac.wing_area * v * v
    drag = 0.5 * ac.cd0 * q_s + 2 * ac.cd2 * w * w / q_s
    power = ac.hybridization * drag * v / ac.electrical_efficiency
    current = (voc - np.sqrt(voc * voc - 4 * r * power)) / (2 * r)
    fuel_rate = m.gravity * ac.tsfc * (1 - ac.hybridization) * drag  # N/s
    c_w = c.fuel * ac.fuel_heating_value / m.gravity
    rate = c.time + (c.electricity + c.battery_wear) * voc * current + c_w * fuel_rate
    return (rate - s.costate * fuel_rate - s.charge_costate * current) / v, current


@settings(max_examples=12, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(packs())
def test_general_optimum_invariants(p):
    s = solve_cruise(p)
    if not s.has_profile:  # an infeasible draw (the battery too small for the route)
        assert s.status.value in ("battery_depleted", "envelope_empty"), s.message
        return
    h, current = recomputed(p, s)
    np.testing.assert_allclose(current, s.current, rtol=1e-9)
    assert np.ptp(h) <= 1e-7 * abs(h.mean())
    # Terminal conditions: J_W(r_f) = 0; J_Q(r_f) = dPhi/dQ_f (a Woehler cost's slope), or
    # below it by the shadow price of a binding reserve.
    assert abs(s.costate[-1]) <= 1e-9 * max(abs(s.costate[0]), 1e-12) + 1e-15
    wo = p.costs.woehler
    slope = 0.0
    if wo is not None:
        depth = (p.mission.initial_charge - s.charge[-1]) / p.aircraft.battery.charge_capacity
        slope = -wo.pack_price * wo.exponent * depth ** (wo.exponent - 1) / (
            wo.at_depth ** wo.exponent * wo.cycle_life) / p.aircraft.battery.charge_capacity
    if s.battery_shadow_price == 0.0:
        assert math.isclose(s.charge_costate[-1], slope, rel_tol=1e-7, abs_tol=1e-15)
    else:
        assert s.charge_costate[-1] < slope


def test_hamiltonian_constant_across_a_corner_of_the_voltage_table():
    """A case the search above found: a step that ends at the corner of the voltage table (SOC
    0.47) once took its last stage's slope from the piece below it (the stage's predicted
    charge lies past the corner by more than the rounding nudge), a first-order error that
    put H off by 1.2e-6 after the corner. The piece is now named, and H is constant."""
    p = efanx_problem()
    pack = Battery(Table((0.0, 0.4708384282287546, 1.0),
                         (2787.6886149011243, 2893.844307450562, 3000.0)),
                   Table.constant(0.05859375), 1938597.2957072896)
    costs = dataclasses.replace(p.costs, woehler=Woehler(1e5, 2000.0, 0.8, 1.0))
    mission = dataclasses.replace(p.mission, initial_charge=1469093.2631531805,
                                  distance=393750.0)
    p = dataclasses.replace(p, aircraft=dataclasses.replace(p.aircraft, battery=pack),
                            costs=costs, mission=mission)
    s = solve_cruise(p)
    assert s.status.value == "optimal"
    soc = s.charge / pack.charge_capacity
    assert soc[0] > 0.4708 > soc[-1]  # the flight crosses the corner
    h, _ = recomputed(p, s)
    assert np.ptp(h) <= 1e-10 * abs(h.mean())
