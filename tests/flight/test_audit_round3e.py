"""The fifth audit of round three (docs/mutation-audit.md, "Round three, fifth audit"): what the
flight's tests missed, each against a reference of its own (the battery's circuit by hand)."""

from __future__ import annotations

import dataclasses
import math

import pytest

from docopt_cli.battery import Battery, Table
from docopt_cli.flight.reserve import Reserve, fly_reserve
from tests.flight.test_whole import TAXI, isa, taxi


@pytest.mark.parametrize("resistance", [0.0, 0.05, 0.4])
def test_a_reserve_draws_the_current_of_the_packs_circuit(resistance):
    """An all-electric reserve flown at a constant airspeed and weight draws a constant power
    P = D v / eta; through a pack of open-circuit voltage V and resistance R the current is
    the smaller root of V I - R I^2 = P, the charge it takes I t and the chemical energy V I t
    (docs/physics.md), by hand here: not P / V, which ignores the losses."""
    volts = 800.0
    pack = Battery(Table.constant(volts), Table.constant(resistance),
                   TAXI.battery_charge_capacity)
    problem = dataclasses.replace(taxi(), aircraft=dataclasses.replace(TAXI, battery=pack))
    reserve = Reserve.by_rule("custom", minutes=20 * 60.0, speed="cruise", alternate=12e3)
    v, h, w = 55.0, 600.0, 2177 * 9.80665
    flown = fly_reserve(problem, reserve, w, 0.2 * pack.charge_capacity, v, h, 0.0)
    rho = isa(h)[0]
    q = 0.5 * rho * v * v
    cl = w / (q * TAXI.wing_area)
    p = q * TAXI.wing_area * (TAXI.cd0 + TAXI.cd2 * cl * cl) * v / TAXI.electrical_efficiency
    current = p / volts if resistance == 0 else \
        (volts - math.sqrt(volts * volts - 4 * resistance * p)) / (2 * resistance)
    duration = 20 * 60.0 + 12e3 / v
    assert math.isclose(flown.duration, duration, rel_tol=1e-12)
    assert math.isclose(flown.charge, current * duration, rel_tol=1e-9)
    assert math.isclose(flown.energy, volts * current * duration, rel_tol=1e-9)
    if resistance:  # the losses show: more than P / V
        assert flown.charge > p / volts * duration * (1 + 1e-4)


@pytest.mark.parametrize("cap", [2, 3])
def test_a_flight_that_does_not_settle_in_its_rounds_says_how_many(cap, monkeypatch):
    """The climb-cruise-descent fixed point held to ``cap`` rounds (the E-Fan X needs about
    five): no verdict (shooting_failed, no profile), the message naming the rounds it was
    allowed and a distance still moving by more than the convergence test's tolerance; with
    the real cap the same flight settles, in more rounds than ``cap``."""
    import re

    from docopt_cli.cruise import Status
    from docopt_cli.flight import FlightPlan, solve_flight, whole
    from tests.flight.test_whole import efanx

    settled = solve_flight(efanx(), FlightPlan(0.0, 0.0))
    assert settled.has_profile and settled.rounds > cap
    monkeypatch.setattr(whole, "ROUNDS", cap)
    flight = solve_flight(efanx(), FlightPlan(0.0, 0.0))
    assert flight.status is Status.SHOOTING_FAILED and not flight.has_profile
    assert f"did not settle in {cap} rounds" in flight.message
    moved = float(re.search(r"still moved by ([0-9.e+-]+) m", flight.message).group(1))
    assert moved > whole.ROUND_RTOL * 450e3
