"""solve_cruise against the paper's tables, direct transcriptions and closed forms; infeasible
and ill-posed missions."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from scipy.optimize import minimize_scalar

from docopt_cli.aerodynamics import drag
from docopt_cli.cruise import (
    Status,
    solve_cruise,
)
from docopt_cli.cruise.batch import solve_batch
from docopt_cli.model import Aircraft, Costs, CruiseMission, CruiseProblem
from tests.problems import KWH, e430_kerosene_problem, e430_problem, efanx_problem
from tests.reference import (
    cost_per_metre,
    params_from_problem,
    segment,
    solve_transcription,
    transcription_doc,
)


def test_urban_scenario_paper_table():
    # Paper Section V-B: 130 km/h constant, 297 s, 10.7 Ah, 0.23 USD, 2.79 USD/h;
    # docs/paper-notes.md: 130.1 km/h (36.14 m/s) over a flown 10.73 km.
    s = solve_cruise(e430_problem())
    assert s.success
    assert np.ptp(s.airspeed) == pytest.approx(0.0, abs=1e-9)
    assert s.airspeed[0] * 3.6 == pytest.approx(130.1, abs=0.05)
    assert s.flight_time == pytest.approx(297, abs=1.0)
    assert s.charge_used / 3600 == pytest.approx(10.7, abs=0.06)
    assert s.total_doc == pytest.approx(0.23, abs=0.005)
    assert s.total_doc / s.flight_time * 3600 == pytest.approx(2.79, rel=0.02)
    assert s.weight[-1] == s.weight[0]


def test_urban_kerosene_variant():
    # Paper: 1.48 USD; docs/paper-notes.md: about 1.47 at the kerosene airframe's own optimum.
    s = solve_cruise(e430_kerosene_problem())
    assert s.success
    assert s.total_doc == pytest.approx(1.47, abs=0.01)
    assert s.total_doc / solve_cruise(e430_problem()).total_doc > 6  # "over six-fold"


def test_international_scenario_printed_density():
    # docs/paper-notes.md: with the printed 0.4135 kg/m^3 the optimum flies ~1,740 s, burns
    # ~1,142 kg.
    s = solve_cruise(efanx_problem(0.4135))
    assert s.success
    assert s.flight_time == pytest.approx(1740, rel=2e-3)
    assert s.fuel_mass == pytest.approx(1142, rel=2e-3)


def test_international_scenario_reproduces_paper_results_at_0_3653():
    # Paper Section V-A: 1,638 s, 1,072 kg, 396 Ah, 2,362.16 USD, 5,191.56 USD/h;
    # docs/paper-notes.md: all within 0.1 % with rho = 0.3653 kg/m^3.
    s = solve_cruise(efanx_problem(0.3653))
    assert s.success
    assert s.flight_time == pytest.approx(1638, rel=1e-3)
    assert s.fuel_mass == pytest.approx(1072, rel=1e-3)
    assert s.charge_used / 3600 == pytest.approx(396, rel=1e-3)
    assert s.total_doc == pytest.approx(2362.16, rel=1e-3)
    assert s.total_doc / s.flight_time * 3600 == pytest.approx(5191.56, rel=1e-3)
    # Paper Fig. 3: the airspeed falls with the weight; NOTES: about 275 m/s.
    assert np.all(np.diff(s.airspeed) < 0)
    assert s.airspeed[0] == pytest.approx(275, abs=2)


@pytest.mark.parametrize("make", [lambda: efanx_problem(0.3653), e430_kerosene_problem,
                                  e430_problem])
def test_shooting_equals_direct_transcription(make):
    # The piecewise-constant direct transcription is exact for its control and feasible, so it
    # bounds the optimum from above and approaches it as O(1/N^2).
    p = make()
    s = solve_cruise(p)
    params = params_from_problem(p)
    doc_direct, speeds, _ = solve_transcription(24, params, s.airspeed.mean())
    assert doc_direct >= s.total_doc * (1 - 1e-12)
    assert doc_direct == pytest.approx(s.total_doc, rel=1e-6)
    # The direct method's airspeeds follow the shooting profile.
    mid = (np.arange(24) + 0.5) / 24 * p.mission.distance
    np.testing.assert_allclose(speeds, np.interp(mid, s.distance, s.airspeed), rtol=1e-3)


def test_totals_equal_transcription_of_the_shooting_profile():
    # Flying the shooting airspeeds (sampled finely) through the exact segment model gives the
    # same time, charge and fuel.
    p = efanx_problem(0.3653)
    s = solve_cruise(p, points=2001)
    params = params_from_problem(p)
    mid = 0.5 * (s.distance[1:] + s.distance[:-1])
    doc, tot = transcription_doc(np.interp(mid, s.distance, s.airspeed), **params)
    assert doc == pytest.approx(s.total_doc, rel=1e-8)
    assert tot["time"] == pytest.approx(s.flight_time, rel=1e-7)
    assert tot["charge"] == pytest.approx(s.charge_used, rel=1e-7)
    assert tot["fuel_weight"] == pytest.approx(s.weight[0] - s.weight[-1], rel=1e-6)


def test_automatic_steps_converge():
    # The E430 on kerosene over 2,000 km burns about a third of its weight (156 of 469 kg): a
    # route on which 16 RK4 steps (the first try of the step doubling) are not enough, so the
    # automatic choice has to double several times. It must agree with a fine fixed-step solve
    # (512 steps, whose own error is below 1e-13) far better than the coarse first try does.
    p = e430_kerosene_problem(distance=2000e3)
    auto = solve_cruise(p)
    assert auto.success and auto.status == Status.OPTIMAL, auto.message
    assert auto.steps > 16
    fine = solve_cruise(p, steps=512)
    coarse = solve_cruise(p, steps=16)
    assert fine.success and coarse.success
    assert auto.total_doc == pytest.approx(fine.total_doc, rel=1e-12)
    np.testing.assert_allclose(auto.airspeed, fine.airspeed, rtol=1e-11)
    np.testing.assert_allclose(auto.weight, fine.weight, rtol=1e-12)
    # The coarse solve's error is about 2e-10 of the DOC, over a thousand times the automatic
    # one's; the automatic solve must not be the coarse one.
    assert abs(coarse.total_doc / fine.total_doc - 1) > 1e-11
    assert abs(coarse.total_doc / fine.total_doc - 1) > \
        100 * abs(auto.total_doc / fine.total_doc - 1)


def test_profile_is_monotone_and_consistent():
    s = solve_cruise(efanx_problem())
    assert s.distance[0] == 0 and s.distance[-1] == 450e3 and len(s.distance) == 301
    assert np.all(np.diff(s.time) > 0)
    assert np.all(np.diff(s.charge) < 0)
    assert np.all(np.diff(s.weight) < 0)
    assert np.all(np.diff(s.doc) > 0)
    # dt/dr = 1/v: the time is the integral of the inverse airspeed.
    assert s.flight_time == pytest.approx(np.trapezoid(1 / s.airspeed, s.distance), rel=1e-6)


def test_battery_runs_flat_at_the_right_distance():
    # All-electric: constant current, so the charge lasts Q0 / i seconds, Q0 v / i metres.
    p = e430_problem(distance=200e3, initial_charge=36000.0)
    s = solve_cruise(p)
    assert not s.success and s.status == "battery_depleted"
    v = s.airspeed[0]
    ac = p.aircraft
    d = drag(v, 4600.0, 1.2, ac.wing_area, ac.cd0, ac.cd2)
    i = d * v / (ac.electrical_efficiency * ac.battery_voltage)
    assert s.infeasible_at == pytest.approx(36000.0 / i * v, rel=1e-3)
    assert "battery runs flat" in s.message and "km" in s.message


def test_weight_below_empty_mass_is_reported():
    p = efanx_problem(0.3653, distance=3000e3, initial_charge=1e9)
    p = dataclasses.replace(p, aircraft=dataclasses.replace(p.aircraft, empty_mass=43000.0))
    s = solve_cruise(p)
    assert s.status == "below_empty_weight"
    assert 0 < s.infeasible_at < 3000e3
    i = np.searchsorted(s.distance, s.infeasible_at)
    assert s.weight[i] <= 43000.0 * 9.8 <= s.weight[i - 1]


@pytest.mark.parametrize("costs, beta, phrase", [
    (Costs(0.5, 0.0, 0.1 / KWH), 1.0, "free"),
    (Costs(0.5, 0.06 / KWH, 0.0), 0.5, "fuel is free"),
])
def test_ill_posed_prices_are_reported(costs, beta, phrase):
    p = efanx_problem()
    p = CruiseProblem(dataclasses.replace(p.aircraft, hybridization=beta), costs, p.mission)
    s = solve_cruise(p)
    assert not s.success and s.status == "no_optimum"
    assert phrase in s.message


def test_zero_electricity_price_hybrid_works():
    # Free electricity at beta = 0.25 still has a unique optimum (the fuel is priced): the
    # quintic loses its v^5 and v terms and is a quadratic in v^2 after division by v^0.
    p = efanx_problem()
    p = dataclasses.replace(p, costs=dataclasses.replace(p.costs, electricity=0.0))
    s = solve_cruise(p)
    assert s.success and s.doc_electricity[-1] == 0.0
    params = params_from_problem(p)
    w, jw = s.weight[0], s.costate[0]
    res = minimize_scalar(lambda x: cost_per_metre(x, w, jw, params), bounds=(10, 1000),
                          method="bounded", options={"xatol": 1e-10})
    assert s.airspeed[0] == pytest.approx(res.x, rel=1e-6)


def test_pure_fuel_aircraft_works():
    p = efanx_problem()
    p = dataclasses.replace(p, aircraft=dataclasses.replace(p.aircraft, hybridization=0.0))
    s = solve_cruise(p)
    assert s.success and s.charge_used == 0.0 and s.doc_electricity[-1] == 0.0
    assert s.hamiltonian_relative < 1e-9


def test_bad_arguments_raise_value_error():
    with pytest.raises(ValueError, match="points"):
        solve_cruise(e430_problem(), points=1)
    with pytest.raises(ValueError, match="steps"):
        solve_cruise(e430_problem(), steps=1)
    with pytest.raises(ValueError, match="distance"):
        solve_cruise(e430_problem(distance=-1.0))
    assert math.isfinite(solve_cruise(e430_problem()).total_doc)


def _cheap_time_hybrid(distance):
    """The property test's failing example (hypothesis, test_properties.py): a small hybrid
    (5 m^2, hybridization 0.875) with a time cost of 1 USD/h, electricity at 0.5 USD/kWh and
    fuel at 0.01 USD/kWh. Battery energy is so dear against fuel that the weight costate
    J_W(0) approaches the fuel price per newton c_w as the route grows; at about 320,086.3 m
    it reaches it, and beyond there is no optimum."""
    ac = Aircraft(name="random", wing_area=5.0, cd0=0.0546875, cd2=0.09375, tsfc=5e-06,
                  battery_voltage=50.0, battery_capacity=1e12, electrical_efficiency=0.5,
                  hybridization=0.875, fuel_heating_value=36e6)
    costs = Costs(time=1.0 / 3600, electricity=0.5 / KWH, fuel=0.01 / KWH)
    mission = CruiseMission(distance=distance, air_density=1.0, initial_weight=1500.0,
                            initial_charge=1e12, gravity=9.80665)
    return CruiseProblem(ac, costs, mission)


def _fuel_price_per_newton(p):
    return p.costs.fuel * p.aircraft.fuel_heating_value / p.mission.gravity


def _dump_then_cruise(p, speeds, dump_airspeed, dump_length):
    """DOC of burning fuel almost at a standstill over ``dump_length`` metres, then flying the
    rest of the route at the transcription's ``speeds`` (the exact segment model)."""
    params = params_from_problem(p)
    seg = {key: params[key] for key in ("rho", "S", "cd0", "cd2", "tsfc", "beta", "eta", "g")}
    w1, t, energy, fuel = segment(dump_airspeed, params["w0"], dump_length, **seg)
    dump = params["c_time"] * t + params["c_elec"] * energy + \
        params["c_fuel"] * params["heating_value"] / params["g"] * fuel
    rest = dict(params, distance=params["distance"] - dump_length, w0=w1)
    return dump + transcription_doc(speeds, **rest)[0], fuel


def test_cheap_time_hybrid_just_inside_the_frontier_converges():
    # 0.27 m short of the frontier: J_W(0) is within 1e-6 of c_w and the shooting still
    # converges, the costate ends at zero and the DOC is the transcription's.
    p = _cheap_time_hybrid(320086.0)
    s = solve_cruise(p)
    assert s.status == Status.OPTIMAL, s.message
    c_w = _fuel_price_per_newton(p)
    assert 1 - 1e-6 < s.initial_costate / c_w < 1
    assert s.costate_residual < 1e-9
    assert abs(s.costate[-1]) < 1e-9 * c_w
    assert s.hamiltonian_relative < 1e-8
    doc_direct, _, _ = solve_transcription(12, params_from_problem(p), s.airspeed.mean())
    assert doc_direct >= s.total_doc * (1 - 1e-12)
    assert doc_direct == pytest.approx(s.total_doc, rel=1e-7)


def test_cheap_time_hybrid_past_the_frontier_has_no_optimum():
    # The failing example itself, 0.73 m past the frontier: even J_W(0) = c_w leaves the
    # costate 2.3e-8 USD/N short of zero at the destination, so no J_W(0) below the fuel price
    # ends at zero. The shooting used to bisect toward c_w, which it never evaluates, and ran
    # out of its 50 iterations ("shooting did not converge") before the bracket closed to
    # 1e-15; it now tries c_w itself and reports the missing optimum.
    s = solve_cruise(_cheap_time_hybrid(320087.0))
    assert s.status == Status.NO_OPTIMUM, s.message
    assert "the weight costate reaches the fuel price" in s.message
    # The shooting evaluations spent before the verdict are reported (0 before): measured 3,
    # J_W(0) = 0, a secant step, then the limit c_w itself.
    assert 2 <= s.iterations <= 10
    # The same verdict at a fixed number of steps, and from the batched solver.
    assert solve_cruise(_cheap_time_hybrid(320087.0), steps=64).status == Status.NO_OPTIMUM
    out = solve_batch([_cheap_time_hybrid(320087.0), _cheap_time_hybrid(300e3)])
    assert out[0].status == Status.NO_OPTIMUM
    assert out[1].status == Status.OPTIMAL
    assert out[1].total_doc == pytest.approx(solve_cruise(_cheap_time_hybrid(300e3)).total_doc,
                                             rel=1e-14)


def test_no_optimum_past_the_frontier_is_true():
    # Past the frontier the minimum-DOC profile does not exist: carrying a newton costs more
    # than c_w, so burning fuel almost at a standstill (1 cm/s over 0.1 mm: 50 N, hardly any
    # time or battery energy) and then cruising beats the direct transcription's best profile.
    # Inside the frontier the same manoeuvre only adds cost.
    for distance, optimum in ((300e3, True), (400e3, False)):
        p = _cheap_time_hybrid(distance)
        s = solve_cruise(p)
        assert (s.status == Status.OPTIMAL) is optimum, s.message
        doc_direct, speeds, _ = solve_transcription(12, params_from_problem(p), 29.3)
        dumped, fuel = _dump_then_cruise(p, speeds, 0.01, 1e-4)
        assert fuel == pytest.approx(50.0, rel=1e-3)
        if optimum:
            assert doc_direct == pytest.approx(s.total_doc, rel=1e-7)
            assert dumped > doc_direct
        else:
            assert dumped < doc_direct - 0.05


def test_hybrid_with_battery_energy_dearer_than_fuel_has_no_optimum():
    # Electricity at 5000 USD/kWh on the E-Fan X (a config's "shooting did not converge"): a
    # newton carried costs far more in battery energy than the fuel that could shed it.
    p = efanx_problem()
    p = dataclasses.replace(p, costs=dataclasses.replace(p.costs, electricity=5000 / KWH))
    for limits in (True, False):
        s = solve_cruise(p, limits=limits)
        assert s.status == Status.NO_OPTIMUM, s.message
        assert "the weight costate reaches the fuel price" in s.message
