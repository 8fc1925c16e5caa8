"""Flight envelope, battery reserve and fuel floor: the constrained optimum against direct
transcriptions with the same bounds and constraints (scipy), written in tests/reference.py."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from scipy.optimize import minimize

from docopt_cli.atmosphere import speed_of_sound
from docopt_cli.cruise import solve_cruise
from tests.problems import e430_problem, efanx_problem
from tests.reference import (
    params_from_problem,
    segment,
    solve_transcription,
    transcription_doc,
)

N = 24


def with_aircraft(p, **kw):
    return dataclasses.replace(p, aircraft=dataclasses.replace(p.aircraft, **kw))


def with_mission(p, **kw):
    return dataclasses.replace(p, mission=dataclasses.replace(p.mission, **kw))


def segment_start_weights(x, par):
    w, out = par["w0"], []
    for v in x:
        out.append(w)
        w = segment(v, w, par["distance"] / len(x), **{k: par[k] for k in (
            "rho", "S", "cd0", "cd2", "tsfc", "beta", "eta", "g")})[0]
    return np.array(out)


def slsqp(problem, s, constraints, n=N):
    """Minimize the transcribed DOC (scaled by the shooting DOC) from the shooting profile."""
    par = params_from_problem(problem)
    mid = (np.arange(n) + 0.5) / n * problem.mission.distance
    x0 = np.interp(mid, s.distance, s.airspeed) * 0.99

    def f(x):
        return transcription_doc(x, **par)[0] / s.total_doc

    cons = [{"type": "ineq", "fun": c} for c in constraints(par)]
    res = minimize(f, x0, method="SLSQP", constraints=cons,
                   options={"ftol": 1e-15, "maxiter": 2000})
    return res.fun * s.total_doc, res.x, par


def test_mach_limit_equals_bounded_transcription():
    # E-Fan X at the paper's results density with the BAe 146 MMO of 0.73.
    p = with_aircraft(efanx_problem(0.3653), max_mach=0.73)
    s = solve_cruise(p)
    vmax = 0.73 * speed_of_sound(10000.0)
    assert s.success and np.all(s.airspeed <= vmax * (1 + 1e-12))
    doc, speeds, _ = solve_transcription(N, params_from_problem(p), 0.95 * vmax,
                                         bounds=[(50.0, vmax)] * N)
    assert doc == pytest.approx(s.total_doc, rel=1e-6)
    assert set(s.active_limit) == {"max_mach"}
    np.testing.assert_allclose(speeds, vmax, rtol=1e-9)  # the direct method sits on its bound
    free = solve_cruise(p, limits=False)
    assert free.total_doc < s.total_doc  # limits cost money


def power_limited():
    p = efanx_problem(0.3653)
    free = solve_cruise(p)
    ac, m = p.aircraft, p.mission
    A = 0.5 * ac.cd0 * m.air_density * ac.wing_area
    K = 2 * ac.cd2 / (m.air_density * ac.wing_area)
    v, w = free.airspeed[150], free.weight[150]
    power = v * (A * v * v + K * w * w / (v * v))  # binds over the first half only
    return with_aircraft(p, max_power=power), power, A, K


def test_power_limit_equals_constrained_transcription_and_active_range():
    p, power, A, K = power_limited()
    s = solve_cruise(p)
    assert s.success and s.hamiltonian_relative < 1e-9
    doc, x, par = slsqp(p, s, lambda par: [
        lambda x: (power - x * (A * x * x + K * segment_start_weights(x, par) ** 2 / (x * x)))
        / power])
    assert doc >= s.total_doc * (1 - 1e-9)
    assert doc == pytest.approx(s.total_doc, rel=1e-6)
    # Where the direct method sits on the power bound, the solver reports max_power.
    w = segment_start_weights(x, par)
    # SLSQP stops within about 1e-3 of the bound where the DOC is flat, so "on the bound"
    # means within 0.1 % of the power limit (about 0.03 % in airspeed).
    on_bound = np.abs(x * (A * x * x + K * w * w / (x * x)) / power - 1) < 1e-3
    mid = (np.arange(N) + 0.5) / N * p.mission.distance
    reported = np.interp(mid, s.distance, (s.active_limit == "max_power").astype(float)) > 0.5
    agree = on_bound == reported
    assert agree.sum() >= N - 2  # they may differ in the segment where the limit releases
    assert reported[0] and not reported[-1]


def test_stall_limit_with_weight_dependent_bound():
    # A small C_Lmax makes the stall speed bind; it falls as fuel burns, and the costate then
    # carries the -dH/dv dv_stall/dW term (the Hamiltonian stays constant only with it).
    p = with_aircraft(efanx_problem(0.3653), cl_max=0.35, battery_capacity=1e12)
    p = dataclasses.replace(p, costs=dataclasses.replace(p.costs, time=0.05))
    p = with_mission(p, initial_charge=1e8)
    s = solve_cruise(p)
    assert s.success and set(s.active_limit) == {"stall"}
    assert s.hamiltonian_relative < 1e-9
    ac, m = p.aircraft, p.mission
    c = 1.2 * np.sqrt(2 / (m.air_density * ac.wing_area * 0.35))
    np.testing.assert_allclose(s.airspeed, c * np.sqrt(s.weight), rtol=1e-9)
    # On the bound the airspeed is fixed by the weight, so the transcription needs no
    # optimizer: fly each segment at the stall bound of its starting weight. That is a first-
    # order approximation in the segment length; Richardson extrapolation of 250 and 500
    # segments removes the first-order term.
    par = params_from_problem(p)

    def doc_on_bound(n):
        w = par["w0"]
        x = []
        for _ in range(n):
            v = c * np.sqrt(w)
            x.append(v)
            w = segment(v, w, par["distance"] / n, **{k: par[k] for k in (
                "rho", "S", "cd0", "cd2", "tsfc", "beta", "eta", "g")})[0]
        return transcription_doc(np.array(x), **par)[0]

    extrapolated = 2 * doc_on_bound(500) - doc_on_bound(250)
    assert extrapolated == pytest.approx(s.total_doc, rel=1e-7)


def test_battery_reserve_is_met_exactly_and_equals_transcription():
    p = efanx_problem(0.3653)
    cap = p.aircraft.battery_charge_capacity
    p = with_mission(p, reserve_charge=0.1 * cap)
    s = solve_cruise(p)
    assert s.success
    assert abs(s.charge[-1] - 0.1 * cap) <= 1e-9 * cap
    assert s.battery_shadow_price > 0
    q0 = p.mission.initial_charge

    def reserve(par):
        return [lambda x: (q0 - transcription_doc(x, **par)[1]["charge"] - 0.1 * cap) / cap]

    doc, _, _ = slsqp(p, s, reserve)
    assert doc >= s.total_doc * (1 - 1e-9)
    assert doc == pytest.approx(s.total_doc, rel=1e-6)


def test_fuel_floor_is_met_and_equals_transcription():
    p = efanx_problem(0.3653)
    floor_mass = 430000 / 9.8 - 1040.0
    p = with_aircraft(p, zero_fuel_mass=floor_mass)
    s = solve_cruise(p)
    assert s.success and s.fuel_shadow_price > 0
    assert s.costate[-1] == pytest.approx(-s.fuel_shadow_price, rel=1e-9)
    assert s.weight[-1] / 9.8 == pytest.approx(floor_mass, abs=1e-4)

    def fuel(par):
        return [lambda x: (transcription_doc(x, **par)[1]["final_weight"] - floor_mass * 9.8)
                / 9.8]

    doc, _, _ = slsqp(p, s, fuel)
    assert doc == pytest.approx(s.total_doc, rel=1e-6)


def test_feasible_only_at_reduced_speed():
    # The E430's optimum uses 10.65 Ah per 10.73 km; 100 Ah does not last 105 km at that
    # speed, but does at a slower one.
    p = e430_problem(distance=105e3)
    free = solve_cruise(e430_problem())  # all-electric: the same airspeed on any distance
    s = solve_cruise(p)
    assert s.success and s.battery_shadow_price > 0
    assert s.airspeed[0] < free.airspeed[0]
    assert s.charge[-1] == pytest.approx(0.0, abs=1e-9 * p.aircraft.battery_charge_capacity)


def test_infeasible_at_any_speed():
    s = solve_cruise(e430_problem(distance=300e3))
    assert not s.success and s.status == "battery_depleted"
    assert "no airspeed profile keeps any charge" in s.message


def test_fuel_floor_infeasible():
    p = with_aircraft(efanx_problem(0.3653), zero_fuel_mass=430000 / 9.8 - 1000.0)
    s = solve_cruise(p)
    assert not s.success and "no airspeed profile keeps the weight above" in s.message


def test_empty_envelope():
    p = with_aircraft(efanx_problem(0.3653), cl_max=0.2, max_mach=0.5)
    s = solve_cruise(p)
    assert s.status == "envelope_empty" and "no airspeed satisfies" in s.message
