"""The general model (issue 22): a battery with voltage and resistance by state of charge,
current limits, battery wear and wave drag. The PMP solver against the independent direct
transcription of tests/reference_battery.py (its own code, from the issue's model), against
the paper's quintic solver where the models coincide, and its costates against finite
differences of the optimal DOC."""

from __future__ import annotations

import dataclasses
import functools
import math

import numpy as np
import pytest

from docopt_cli.atmosphere import speed_of_sound
from docopt_cli.battery import Battery, Table, charge_capacity_from_energy
from docopt_cli.cruise import Status, solve_cruise
from docopt_cli.model import WaveDrag, Woehler
from tests.problems import KWH, e430_problem, efanx_problem
from tests.reference_battery import solve_reference

AFFINE = Table((0.0, 1.0), (118.0, 142.0))
# A sagging discharge curve (volts of a 36-cell pack at 3.3-4.15 V a cell; a test table).
TABLE = Table((0.0, 0.1, 0.5, 0.9, 1.0), (118.8, 126.0, 133.2, 144.0, 149.4))
WAVE = WaveDrag(sweep=math.radians(15.0), thickness_ratio=0.13, airfoil_factor=0.87)


def with_aircraft(p, **kw):
    return dataclasses.replace(p, aircraft=dataclasses.replace(p.aircraft, **kw))


def with_costs(p, **kw):
    return dataclasses.replace(p, costs=dataclasses.replace(p.costs, **kw))


def with_mission(p, **kw):
    return dataclasses.replace(p, mission=dataclasses.replace(p.mission, **kw))


def e430(ocv=AFFINE, resistance=0.08, max_current=None, **costs):
    """The paper's E430 (Table III) with a pack of 13.32 kWh from empty to full, starting with
    the paper's 100 Ah or 97 % of its capacity, whichever is less (the table's 13.32 kWh hold
    only 99.3 Ah)."""
    capacity = charge_capacity_from_energy(13.32 * KWH, ocv)
    battery = Battery(ocv, Table.constant(resistance), capacity, max_current=max_current)
    p = with_aircraft(e430_problem(initial_charge=min(360000.0, 0.97 * capacity)),
                      battery=battery)
    return with_costs(p, **costs) if costs else p


def efanx(**aircraft):
    """The paper's E-Fan X (Table II, printed density)."""
    return with_aircraft(efanx_problem(), **aircraft)


def hybrid_battery(resistance=0.5):
    """An E-Fan X pack with an affine 2,700-3,300 V open-circuit voltage (the paper's 3,000 V
    on average, so the same 1,560 kWh is the same charge) and a resistance."""
    ocv = Table((0.0, 1.0), (2700.0, 3300.0))
    return Battery(ocv, Table.constant(resistance), charge_capacity_from_energy(1560 * KWH, ocv))


def reference_params(problem):
    """The reference's problem dict, by plain attribute reads of the package's problem."""
    ac, c, m = problem.aircraft, problem.costs, problem.mission
    b = ac.battery
    p = dict(distance=m.distance, w0=m.initial_weight, q0=m.initial_charge,
             q_capacity=ac.battery_charge_capacity, rho=m.air_density, S=ac.wing_area,
             cd0=ac.cd0, cd2=ac.cd2, tsfc=ac.tsfc, beta=ac.hybridization,
             eta=ac.electrical_efficiency, g=m.gravity, heating_value=ac.fuel_heating_value,
             c_time=c.time, c_elec=c.electricity, c_fuel=c.fuel, wear_per_joule=c.battery_wear,
             cl_max=ac.cl_max, stall_margin=ac.stall_margin, reserve_charge=m.reserve_charge)
    if b is None:
        p.update(ocv_soc=[0.0], ocv_volts=[ac.battery_voltage])
    else:
        p.update(ocv_soc=list(b.open_circuit_voltage.soc),
                 ocv_volts=list(b.open_circuit_voltage.values),
                 resistance=(list(b.resistance.soc), list(b.resistance.values))
                 if len(b.resistance.soc) > 1 else b.resistance.values[0],
                 max_current=b.max_current)
    if c.woehler is not None:
        w = c.woehler
        p["woehler"] = dict(pack_price=w.pack_price, cycle_life=w.cycle_life,
                            at_depth=w.at_depth, exponent=w.exponent)
    if ac.wave_drag is not None:
        wd = ac.wave_drag
        p["wave"] = dict(sweep=wd.sweep, tc=wd.thickness_ratio, ka=wd.airfoil_factor,
                         speed_of_sound=speed_of_sound(m.altitude))
    caps = [x for x in (ac.max_airspeed, None if ac.max_mach is None else
                        ac.max_mach * speed_of_sound(m.altitude)) if x is not None]
    p["v_max"] = min(caps) if caps else None
    return p


CASES = {
    "electric, affine voltage and resistance": lambda: e430(),
    "electric, table voltage": lambda: e430(ocv=TABLE, resistance=0.05),
    "electric, throughput wear": lambda: e430(battery_wear=0.96 / KWH),
    "electric, Woehler wear": lambda: e430(woehler=Woehler(20000.0, 2000.0, 0.8, 1.5)),
    "electric, current limit part-way": lambda: e430(max_current=113.0),
    "hybrid, affine voltage and resistance": lambda: efanx(battery=hybrid_battery()),
    "hybrid, Woehler wear": lambda: with_costs(
        efanx(battery=hybrid_battery()), woehler=Woehler(1.2e6, 3000.0, 0.8, 1.5)),
    "hybrid, wave drag": lambda: efanx(wave_drag=WAVE),
    "hybrid, wave drag and max_mach": lambda: efanx(wave_drag=WAVE, max_mach=0.65),
}


@functools.cache
def solved(name):
    p = CASES[name]()
    return p, solve_cruise(p)


@functools.cache
def reference(name):
    # Where the voltage table has breakpoints the optimum has kinks, and the transcription's
    # error falls as n^-2 only (measured against the solver: +2.8e-9, -4.6e-10, -4.8e-11 at
    # 32, 64, 128 segments): 64 segments there.
    p, s = solved(name)
    return solve_reference(reference_params(p), n=64 if "table" in name else 32,
                           v_guess=float(s.airspeed.mean()))


@pytest.mark.parametrize("name", list(CASES))
def test_pmp_equals_the_direct_transcription(name):
    # The reference's DOC is exact to about 1e-11 on these smooth optima (its own tests); the
    # DOC is flat at the optimum, so the airspeeds agree less closely (SLSQP's tolerance).
    p, s = solved(name)
    assert s.success, s.message
    ref = reference(name)
    assert s.total_doc == pytest.approx(ref["doc"], rel=2e-9)
    assert s.total_doc <= ref["doc"] * (1 + 1e-9)  # the transcription bounds it from above
    np.testing.assert_allclose(np.interp(ref["r"], s.distance, s.airspeed), ref["v"],
                               rtol=2e-4)
    # (The airspeeds differ by up to 4e-6 where the DOC is flat, so the current and the
    # terminal voltage, which follow the airspeed, agree to about 1e-5.)
    capacity = p.aircraft.battery_charge_capacity
    assert s.charge[-1] == pytest.approx(ref["final_charge"], rel=1e-6, abs=1e-9 * capacity)
    assert s.flight_time == pytest.approx(ref["time"], rel=1e-6)
    assert s.battery_loss_energy == pytest.approx(ref["loss_energy"], rel=1e-5, abs=1e-6)
    assert float(s.current.max()) == pytest.approx(ref["max_current"], rel=2e-5)
    assert float(s.terminal_voltage.min()) == pytest.approx(ref["min_voltage"], rel=1e-5)
    # The reference's wear is a difference of priced energies: rounding of ~1e-7 USD.
    wear = ref["doc_wear_throughput"] + ref["doc_wear_woehler"]
    assert float(s.doc_battery_wear[-1]) == pytest.approx(wear, rel=1e-6,
                                                          abs=1e-9 * s.total_doc)


def test_the_current_limit_binds_part_way_where_the_transcription_says():
    # The current rises as the voltage sags: 113 A binds from about 3.7 km (the reference's
    # estimate from its 32, 64 and 128 segments: 4.02, 3.86, 3.77 km) to the end.
    _, s = solved("electric, current limit part-way")
    bound = s.active_limit == "max_battery_current"
    assert not bound[0] and bound[-1]
    start = s.distance[np.argmax(bound)]
    # The reference places the start to within about 0.1 km at 32 segments (4.02, 3.86 and
    # 3.77 km at 32, 64 and 128 on its first case; this one starts with 357.8 Ah).
    ref_start = min(reference("electric, current limit part-way")["binding"]["current"])
    assert abs(start - ref_start) < 0.4e3
    np.testing.assert_allclose(s.current[bound], 113.0, rtol=1e-9)
    assert np.all(s.current <= 113.0 * (1 + 1e-9))


def test_max_mach_binds_with_wave_drag():
    _, s = solved("hybrid, wave drag and max_mach")
    assert set(s.active_limit) == {"max_mach"}
    np.testing.assert_allclose(s.airspeed, 0.65 * speed_of_sound(10000.0), rtol=1e-12)
    free = solved("hybrid, wave drag")[1]
    assert s.total_doc > free.total_doc
    assert float(free.wave_drag.max()) > 0.0  # the free optimum flies in the drag rise


@pytest.mark.parametrize("case", ["paper hybrid", "paper electric", "past the fuel price"])
def test_general_solver_equals_the_quintic_where_the_models_coincide(case):
    # A current limit far above any current makes the battery "non-ideal" and sends the
    # problem to the general solver; the optimum is then the paper's, found by the quintic.
    huge = dict(max_current=1e9)
    if case == "paper hybrid":
        p = efanx_problem()
    elif case == "paper electric":
        p = e430_problem()
    else:  # issue 22's case: 5000 USD/kWh with a stall limit
        p = with_costs(efanx(cl_max=1.6), electricity=5000.0 / KWH)
    ac = p.aircraft
    ideal = Battery(Table.constant(ac.battery_voltage), Table.constant(0.0),
                    ac.battery_charge_capacity, **huge)
    quintic, general = solve_cruise(p), solve_cruise(with_aircraft(p, battery=ideal))
    assert quintic.success and general.success
    assert general.total_doc == pytest.approx(quintic.total_doc, rel=1e-11)
    np.testing.assert_allclose(general.airspeed, quintic.airspeed, rtol=1e-9)
    assert general.initial_costate == pytest.approx(quintic.initial_costate, rel=1e-7,
                                                    abs=1e-12)


def _doc(p):
    s = solve_cruise(p)
    assert s.success, s.message
    return s.total_doc


@pytest.mark.parametrize("name", ["hybrid, Woehler wear", "electric, current limit part-way"])
def test_costates_are_the_gradients_of_the_optimal_doc(name):
    # J_W(0) = dDOC*/dW0 and J_Q(0) = dDOC*/dQ0 (central differences of re-solved optima).
    p, s = solved(name)
    m = p.mission
    dw, dq = 1e-4 * m.initial_weight, 1e-4 * m.initial_charge
    grad_w = (_doc(with_mission(p, initial_weight=m.initial_weight + dw))
              - _doc(with_mission(p, initial_weight=m.initial_weight - dw))) / (2 * dw)
    grad_q = (_doc(with_mission(p, initial_charge=m.initial_charge + dq))
              - _doc(with_mission(p, initial_charge=m.initial_charge - dq))) / (2 * dq)
    assert s.initial_costate == pytest.approx(grad_w, rel=1e-4)
    # A Woehler cost depends on the initial charge itself too (its depth is Q0 - Qf): the
    # DOC's gradient is J_Q(0) plus that explicit term, -dPhi/dQf = -J_Q(r_f) here.
    explicit = -s.charge_costate[-1] if p.costs.woehler is not None else 0.0
    assert s.initial_charge_costate + explicit == pytest.approx(grad_q, rel=1e-4)
    assert s.initial_charge_costate < 0.0  # the charge is worth keeping


def test_a_binding_reserve_with_a_sagging_battery():
    # The reserve's shadow price is a terminal charge costate here: the transcription with the
    # same final-charge constraint agrees.
    p = with_mission(e430(), reserve_charge=93.0 * 3600.0)
    s = solve_cruise(p)
    assert s.success, s.message
    assert s.charge[-1] == pytest.approx(93.0 * 3600.0, rel=1e-9)
    assert s.battery_shadow_price > 0.0
    ref = solve_reference(reference_params(p), v_guess=float(s.airspeed.mean()))
    assert s.total_doc == pytest.approx(ref["doc"], rel=2e-9)


def test_a_current_limit_below_the_least_power_is_reported():
    s = solve_cruise(e430(max_current=20.0))
    assert s.status == Status.ENVELOPE_EMPTY
    assert "max_battery_current" in s.message and "kW" in s.message


def test_without_a_lower_bound_past_the_fuel_price_there_is_no_minimum():
    # A lossless pack without limits (but the general solver's voltage table) at 5000 USD/kWh:
    # nothing bounds the airspeed below. A resistance does: at vanishing airspeed the induced
    # drag's power exceeds what the pack can deliver (V^2 / 4R), and its low root is then a
    # minimum airspeed.
    ocv = Table((0.0, 1.0), (2700.0, 3300.0))
    lossless = Battery(ocv, Table.constant(0.0), charge_capacity_from_energy(1560 * KWH, ocv))
    p = with_costs(efanx(battery=lossless), electricity=5000.0 / KWH)
    s = solve_cruise(p)
    assert s.status == Status.NO_OPTIMUM and "cl_max" in s.message
    for bound in (dict(cl_max=1.6), dict(battery=hybrid_battery())):
        bounded = solve_cruise(with_aircraft(p, **bound))
        assert bounded.success, bounded.message


def test_an_overdrawn_hybrid_is_a_flat_battery_not_a_missing_optimum():
    # Found by a fuzzer: a small, sagging pack with dear wear on a long route. Every trial
    # overdraws it far past empty, where no optimum exists; the verdict is the battery's (even
    # the flight of least current per metre ends 655 Ah short), not "no minimum".
    ocv = Table((0.0, 0.021852664380261455, 0.09467787873588906, 0.21447855773402769, 1.0),
                (1907.3857030851125, 2374.01555160513, 2708.324636991638, 3221.004758822575,
                 3753.67725843905))
    pack = Battery(ocv, Table.constant(0.0012124400600941928), 708881.5015145441)
    p = with_costs(efanx(battery=pack, cl_max=1.294983002011684),
                   battery_wear=5.900996462289e-07)
    p = with_mission(p, distance=372757.2593371714, initial_charge=589365.0095086892)
    s = solve_cruise(p)
    assert s.status == Status.BATTERY_DEPLETED, s.message
    assert "no airspeed profile keeps any charge" in s.message


def test_a_stall_speed_past_the_packs_power_is_reported():
    # Found by a fuzzer: the pack's maximum power (V^2 / 4R) lies below the power of the
    # slowest admissible airspeed (the stall bound, above the minimum-power airspeed), so no
    # airspeed can be flown: one line naming the limit, not a numerical failure.
    # (2.3 ohm: the pack gives at most 1.1 MW at its terminals, 4.0 MW of propulsion, between
    # the least power, 3.3 MW at 122 m/s, and the stall bound's 4.95 MW at 197 m/s.)
    p = efanx(battery=hybrid_battery(resistance=2.3), cl_max=1.0)
    s = solve_cruise(p)
    assert s.status == Status.ENVELOPE_EMPTY, s.message
    assert "battery_max_power" in s.message
