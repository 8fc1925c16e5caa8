"""Gaps before the fifth audit in the whole flight's pack limits: a hover the pack cannot
power is refused naming the limit that binds and the powers (docs/physics.md: "a current above
max_battery_current ..., a terminal voltage below min_battery_voltage cannot be drawn", power
beyond V^2 / 4R neither), each figure by hand from momentum theory and the pack's circuit."""

from __future__ import annotations

import dataclasses
import math

import pytest

from docopt_cli.battery import Battery, Table
from docopt_cli.flight.vertical import PhaseInfeasible, hover_phase
from tests.flight.test_audit_round3b import G0, TAXI, _hover_power, _taxi

W = 2177 * G0
RHO = 1.225
#: the taxi's hover at sea level, from the pack: momentum theory over the drive's 0.85
NEED = _hover_power(W, RHO, 39.6, 0.7) / 0.85
VOLTS = 700.0


def _pack(resistance=0.0, max_current=None, min_voltage=None):
    return Battery(Table.constant(VOLTS), Table.constant(resistance),
                   TAXI.battery_charge_capacity, max_current, min_voltage)


@pytest.mark.parametrize(("pack", "limit", "words"), [
    # a current limit of 0.8 of the need at 700 V: at most 0.8 NEED (no resistance)
    (dict(max_current=0.8 * NEED / VOLTS), 0.8 * NEED, "max battery current"),
    # 0.5 ohm, matched load V^2 / 4R = 245 kW, below the need
    (dict(resistance=0.5), VOLTS ** 2 / (4 * 0.5), "battery max power"),
    # 0.1 ohm and a floor where the current reaches 0.7 of the need over 700 V: at most the
    # floor times that current
    (dict(resistance=0.1, min_voltage=VOLTS - 0.1 * 0.7 * NEED / VOLTS),
     (VOLTS - 0.1 * 0.7 * NEED / VOLTS) * 0.7 * NEED / VOLTS, "min battery voltage"),
])
def test_a_hover_beyond_the_pack_names_the_limit_that_binds(pack, limit, words):
    assert limit < NEED  # each pack falls short of the hover
    problem = _taxi(dataclasses.replace(TAXI, battery=_pack(**pack)))
    q = problem.mission.initial_charge
    with pytest.raises(PhaseInfeasible) as info:
        hover_phase(problem, "hover_takeoff", 0.0, 30.0, 0.0, W, q, RHO)
    text = str(info.value)
    assert f"the hover needs {NEED / 1e3:.4g} kW from the battery" in text
    assert f"which delivers at most {limit / 1e3:.4g} kW ({words})" in text


def test_a_hover_within_every_limit_draws_the_smaller_root_current():
    # 0.1 ohm, 2 x the need's current allowed, a floor well below: I = 2P / (V + sqrt(V^2 -
    # 4RP)), by hand
    r = 0.1
    pack = _pack(resistance=r, max_current=2 * NEED / VOLTS, min_voltage=0.5 * VOLTS)
    problem = _taxi(dataclasses.replace(TAXI, battery=pack))
    phase = hover_phase(problem, "hover_takeoff", 0.0, 30.0, 0.0, W,
                        problem.mission.initial_charge, RHO)
    want = 2 * NEED / (VOLTS + math.sqrt(VOLTS ** 2 - 4 * r * NEED))
    assert phase.current[0] == pytest.approx(want, rel=1e-9)
