"""Flight envelope, battery reserve and fuel floor: the constrained optimum against direct
transcriptions with the same bounds and constraints (scipy), written in tests/reference.py."""

from __future__ import annotations

import dataclasses
import functools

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
    """Minimize the transcribed DOC from the shooting profile lowered by 1 %.

    SLSQP's quasi-Newton method starts from the identity Hessian, so the variables are the
    segment airspeeds in percent of the shooting profile and the objective is the excess over
    the shooting DOC in thousandths: the Hessian is then near the identity and SLSQP converges
    in a few dozen iterations (in physical units it needed hundreds). ``constraints(par)``
    returns functions of the physical airspeeds [m/s], each >= 0 where feasible.
    """
    par = params_from_problem(problem)
    mid = (np.arange(n) + 0.5) / n * problem.mission.distance
    profile = np.interp(mid, s.distance, s.airspeed)

    def speeds(u):
        return profile * (1.0 + u / 100.0)

    def f(u):
        return (transcription_doc(speeds(u), **par)[0] / s.total_doc - 1.0) * 1e3

    cons = [{"type": "ineq", "fun": lambda u, c=c: c(speeds(u))} for c in constraints(par)]
    res = minimize(f, np.full(n, -1.0), method="SLSQP", constraints=cons,
                   options={"ftol": 1e-10, "maxiter": 500})
    assert res.success, res.message
    x = speeds(res.x)
    return transcription_doc(x, **par)[0], x, par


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


# U.S. Standard Atmosphere 1976, Table I, at 10,000 m geometric altitude: T = 223.252 K and a
# speed of sound of 299.532 m/s (the table's value, not computed here).
SPEED_OF_SOUND_10_KM = 299.532


@pytest.mark.parametrize("max_airspeed, binding", [
    (200.0, "max_airspeed"),  # below Mach 0.73 (218.7 m/s): the airspeed cap binds
    (240.0, "max_mach"),  # above it: the Mach cap binds
])
def test_the_lower_of_max_airspeed_and_max_mach_binds(max_airspeed, binding):
    # Both caps set, each one lower in turn, below the free optimum of 273.6-275.9 m/s
    # (docs/paper.md, "Reproducing the paper"), so the lower cap binds all the way and names itself.
    p = with_aircraft(efanx_problem(0.3653), max_mach=0.73, max_airspeed=max_airspeed)
    s = solve_cruise(p)
    cap = min(max_airspeed, 0.73 * SPEED_OF_SOUND_10_KM)
    assert s.success, s.message
    assert set(s.active_limit) == {binding}
    np.testing.assert_allclose(s.airspeed, cap, rtol=1e-5)  # the table's 6 digits
    assert np.ptp(s.airspeed) == 0.0
    # A constant airspeed is flown exactly by one segment of the reference transcription.
    exact = transcription_doc([s.airspeed[0]], **params_from_problem(p))[0]
    assert s.total_doc == pytest.approx(exact, rel=1e-10)


@functools.cache
def power_limited():
    p = efanx_problem(0.3653)
    free = solve_cruise(p)
    ac, m = p.aircraft, p.mission
    A = 0.5 * ac.cd0 * m.air_density * ac.wing_area
    K = 2 * ac.cd2 / (m.air_density * ac.wing_area)
    v, w = free.airspeed[225], free.weight[225]
    power = v * (A * v * v + K * w * w / (v * v))  # binds over the first three quarters
    return with_aircraft(p, max_power=power), power, A, K


@functools.cache
def power_solution():
    """The power-limited optimum, solved once for the tests that share it (about 0.3 s)."""
    return solve_cruise(power_limited()[0])


def distance_hamiltonian(s, problem):
    """``H_r = (L - J_W f) / v`` along a returned profile [USD/m], written here from the paper's
    model: drag (eq. 8), battery current (eq. 4), fuel weight rate with ``g`` (eq. 5,
    docs/paper-notes.md) and the DOC rate ``L`` in USD/s (eq. 9, ``kappa_f = e / g``). On an
    optimum of the free-time, fixed-distance problem it is constant along the route (it is
    ``-lambda_r``); only valid without a battery shadow price."""
    ac, c, m = problem.aircraft, problem.costs, problem.mission
    v, w, jw = s.airspeed, s.weight, s.costate
    q_s = m.air_density * ac.wing_area * v * v
    drag = 0.5 * ac.cd0 * q_s + 2.0 * ac.cd2 * w * w / q_s
    current = ac.hybridization * drag * v / (ac.electrical_efficiency * ac.battery_voltage)
    f = m.gravity * ac.tsfc * (1.0 - ac.hybridization) * drag
    rate = c.time + c.electricity * ac.battery_voltage * current \
        + c.fuel * ac.fuel_heating_value / m.gravity * f
    return (rate - jw * f) / v


# C_Lmax = 0.574 (a test value, not an airframe's): at 0.3653 kg/m^3 with the 1.2 margin the stall
# bound starts just above the free optimum and falls faster than it as fuel burns off
# (sqrt(W) against about W^0.34: the free optimum goes from 275.9 to 273.6 m/s while 1,072.6 kg
# burn off, docs/paper.md "Reproducing the paper"), so it binds over roughly the first half.
PART_WAY_CL_MAX = 0.574


@functools.cache
def stall_part_way():
    p = with_aircraft(efanx_problem(0.3653), cl_max=PART_WAY_CL_MAX)
    return p, solve_cruise(p)


def stall_factor(problem):
    """``v_min / sqrt(W)``: the stall margin times ``sqrt(2 / (rho S C_Lmax))`` (eq. 6 at
    C_Lmax) [m/s per sqrt(N)]."""
    ac, m = problem.aircraft, problem.mission
    return ac.stall_margin * np.sqrt(2.0 / (m.air_density * ac.wing_area * ac.cl_max))


@pytest.mark.parametrize("case, limit", [("stall", "stall"), ("power", "max_power")])
def test_hamiltonian_is_constant_where_a_weight_dependent_limit_binds_part_way(case, limit):
    # Where a bound that depends on W binds, the costate equation needs -dg/dv dv_bound/dW;
    # without it H_r drifts by about 1e-5 of itself along these routes.
    if case == "stall":
        p, s = stall_part_way()
    else:
        p, s = power_limited()[0], power_solution()
    assert s.success, s.message
    bound = s.active_limit == limit
    assert bound[0] and not bound[-1] and set(s.active_limit) == {limit, ""}
    h = distance_hamiltonian(s, p)
    assert np.ptp(h) <= 1e-8 * abs(h.mean())
    if case == "stall":  # on the bound, the airspeed is the stall bound of the current weight
        np.testing.assert_allclose(s.airspeed[bound], stall_factor(p) * np.sqrt(s.weight[bound]),
                                   rtol=1e-12)


def test_part_way_stall_equals_constrained_transcription():
    # SLSQP over 24 constant-airspeed segments with the stall bound of each segment's start
    # weight (the heaviest point of the segment, so every segment is feasible everywhere): its
    # DOC bounds the optimum from above and approaches it as the segments shrink.
    p, s = stall_part_way()
    c = stall_factor(p)
    doc, x, par = slsqp(p, s, lambda par: [
        lambda x: x / (c * np.sqrt(segment_start_weights(x, par))) - 1.0])
    assert doc >= s.total_doc * (1 - 1e-9)
    assert doc == pytest.approx(s.total_doc, rel=1e-6)
    # Both start on the stall bound and leave it before the end. (Where the bound releases
    # the DOC is flat, and SLSQP's airspeeds scatter by about 1e-4 there: too much to place
    # the release segment by segment.)
    margin = x / (c * np.sqrt(segment_start_weights(x, par))) - 1.0
    assert margin[0] < 1e-9 and margin[-1] > 1e-4
    assert s.active_limit[0] == "stall" and s.active_limit[-1] == ""


@pytest.mark.parametrize("case", ["free", "stall", "power"])
def test_initial_costate_is_the_derivative_of_the_doc_in_the_initial_weight(case):
    # Pontryagin: J_W(0) = dDOC*/dW_0, the value of one newton more at the start. On a route
    # that starts on a bound the DOC does not depend on the costate along that arc (the flight
    # there is set by the bound, the switch by the free arc's terminal condition), so only the
    # costate shows a missing -dg/dv dv_bound/dW term (by about 0.3 % here). The derivative is a
    # central difference of the DOC, solved with the same steps (the DOC itself is checked
    # against direct transcriptions above).
    if case == "free":
        p = efanx_problem(0.3653)
        s = solve_cruise(p)
    elif case == "stall":
        p, s = stall_part_way()
    else:
        p, s = power_limited()[0], power_solution()
    dw = 10.0  # N; the central difference's error is about 1e-9 of J_W here

    def doc(w0):
        return solve_cruise(with_mission(p, initial_weight=w0), steps=s.steps).total_doc

    w0 = p.mission.initial_weight
    derivative = (doc(w0 + dw) - doc(w0 - dw)) / (2 * dw)
    assert s.initial_costate == pytest.approx(derivative, rel=1e-7)
    assert s.costate[0] == s.initial_costate


def test_power_limit_equals_constrained_transcription_and_active_range():
    p, power, A, K = power_limited()
    s = power_solution()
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
    h = distance_hamiltonian(s, p)  # recomputed from the profile
    assert np.ptp(h) <= 1e-8 * abs(h.mean())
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
        # Fuel left above the floor in tonnes, so that the constraint is of order one.
        return [lambda x: (transcription_doc(x, **par)[1]["final_weight"] - floor_mass * 9.8)
                / 9.8e3]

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


def test_inside_agrees_with_the_bounds_on_random_aircraft_weights_and_airspeeds():
    """The clip's shortcut (an airspeed strictly inside the limits, found without the power
    limit's roots) against the bounds themselves, found by Newton: wherever ``inside`` says
    yes, the airspeed lies between the bounds (each computed independently here as the roots
    of D v = P by numpy); and an airspeed within the bounds by more than a part in 1e9 is
    inside."""
    from docopt_cli.cruise.envelope import FlightEnvelope, clip
    from docopt_cli.cruise.optimality import _constants

    rng = np.random.default_rng(20261225)
    base = efanx_problem()
    checked = {True: 0, False: 0}
    for _ in range(300):
        p = with_aircraft(base, max_power=float(rng.uniform(2e6, 2e7)),
                          cl_max=float(rng.uniform(1.0, 2.0)) if rng.random() < 0.7 else None,
                          max_mach=float(rng.uniform(0.5, 0.9)) if rng.random() < 0.5 else None)
        p = with_mission(p, altitude=3000.0, air_density=0.909)
        k = _constants(p, 0.0)
        env = FlightEnvelope(p, k)
        w = float(rng.uniform(2e5, 5e5))
        a, b = env.drag_area, env.induced * w * w
        # the power's roots by numpy: a v^4 - P v + b = 0
        roots = np.roots([a, 0.0, 0.0, -env.power, b])
        real = np.sort(roots[np.abs(roots.imag) < 1e-9].real)
        real = real[real > 0]
        lo = max(real[0] if real.size else np.inf,
                 env.stall * np.sqrt(w) if env.stall is not None else 0.0)
        hi = min(real[-1] if real.size else -np.inf, env.cap)
        for v in rng.uniform(20.0, 400.0, 20):
            inside = env.inside(w, float(v))
            if inside:
                assert lo <= v <= hi
                assert clip(env, w, float(v)) == (float(v), 0.0, None)
            elif lo * (1 + 1e-9) < v < hi * (1 - 1e-9):
                raise AssertionError(f"{v} within ({lo}, {hi}) but not inside")
            checked[inside] += 1
    assert min(checked.values()) > 500  # both sides are exercised
