"""The solver in wind (issue 12, "solve") against independent methods.

The references are in tests/reference_wind.py, written from the paper's model and the wind
convention without the package's physics: the cost per ground metre
``g(v) = [C_t + C_i beta D v / eta + (C_f e / g - J_W) s D] / V_g`` with
``V_g = sqrt(v^2 - w_c^2) - w_h``, and a direct transcription whose constant-airspeed segments
are flown exactly (in a constant wind each segment has a constant ground speed, so the weight
equation keeps its Riccati closed form).
"""

from __future__ import annotations

import dataclasses
import json
import math

import numpy as np
import pytest
from scipy.optimize import minimize_scalar
from typer.testing import CliRunner

from docopt_cli.cli import app
from docopt_cli.config import SolveConfig, load_config
from docopt_cli.cruise import (
    Status,
    electric_optimal_airspeed,
    positive_root,
    quintic_coefficients,
    solve_cruise,
)
from docopt_cli.cruise.integrate import fly_profile
from docopt_cli.cruise.optimality import _constants, optimal_airspeed
from docopt_cli.model import Costs, Wind
from docopt_cli.runs import run_solve
from tests.problems import (
    CONFIGS,
    E430,
    KWH,
    e430_kerosene_problem,
    e430_problem,
    efanx_problem,
)
from tests.reference import params_from_problem
from tests.reference_wind import (
    KNOT,
    cost_per_ground_metre,
    least_airspeed_with_headway,
    solve_transcription_wind,
    solve_transcription_wind_charge,
    transcription_doc_wind,
)

runner = CliRunner()


def in_wind(problem, headwind, crosswind=0.0, **mission):
    """The problem in a constant wind [m/s] (and other mission fields changed)."""
    return dataclasses.replace(problem, mission=dataclasses.replace(
        problem.mission, wind=Wind.constant(headwind, crosswind), **mission))


def with_aircraft(problem, **fields):
    return dataclasses.replace(problem, aircraft=dataclasses.replace(problem.aircraft,
                                                                     **fields))


def bounded_minimum(g, low, high):
    """The minimizer of ``g`` on (low, high) by scipy's bounded Brent method (its relative
    tolerance in the airspeed is sqrt(machine epsilon), 1.5e-8)."""
    res = minimize_scalar(g, bounds=(low, high), method="bounded", options={"xatol": 1e-12})
    assert res.success
    return res.x


# The E-Fan X at the printed density with 1.8 MC on board instead of 1.516 MC (the battery
# holds 1560 kWh / 3000 V = 1.872 MC): in a headwind the paper's charge would bind (see
# test_battery_binding_in_a_headwind_equals_constrained_transcription), and the
# transcription below has no charge constraint.
def efanx_roomy():
    return efanx_problem(0.4135, initial_charge=1.8e6)


# --------------------------------------------------------------------------- 1. pointwise


def random_pointwise_case(rng, i):
    """An E-Fan X- or E430-like aircraft with a random hybridization, drag polar and prices, a
    weight, a costate and a wind of up to 60 % of a typical airspeed along and across."""
    kind = ("efanx", "e430")[i % 2]
    base = efanx_problem() if kind == "efanx" else e430_problem()
    beta = (0.0, 1.0, float(rng.uniform()))[(i // 2) % 3]
    ac = dataclasses.replace(base.aircraft, hybridization=beta,
                             tsfc=2.55e-5 if kind == "efanx" else 1.1e-5,
                             cd0=base.aircraft.cd0 * rng.uniform(0.8, 1.25),
                             cd2=base.aircraft.cd2 * rng.uniform(0.8, 1.25))
    costs = Costs(time=base.costs.time * rng.uniform(0.2, 5.0),
                  electricity=0.06 / KWH * rng.uniform(0.5, 2.0),
                  fuel=0.115 / KWH * rng.uniform(0.5, 2.0))
    p = dataclasses.replace(base, aircraft=ac, costs=costs)
    fuel_per_newton = costs.fuel * ac.fuel_heating_value / p.mission.gravity
    w = p.mission.initial_weight * rng.uniform(0.7, 1.0)
    lam = rng.uniform(-0.5, 0.9) * fuel_per_newton  # negative: a fuel floor's shadow price
    typical = 250.0 if kind == "efanx" else 36.0  # [m/s], the paper's optima
    # A quarter of the cases in pure headwind or tailwind, a quarter in pure crosswind, for
    # each aircraft and hybridization alike (i cycles through the 24 combinations).
    hw, cw = rng.uniform(-0.6, 0.6, 2) * typical
    if (i // 6) % 4 == 1:
        cw = 0.0
    elif (i // 6) % 4 == 2:
        hw = 0.0
    return p, w, lam, float(hw), float(cw), typical


def test_pointwise_optimum_in_wind_equals_bounded_minimization():
    rng = np.random.default_rng(20261215)
    for i in range(120):
        p, w, lam, hw, cw, typical = random_pointwise_case(rng, i)
        par = params_from_problem(p)

        def g(v):
            return cost_per_ground_metre(v, w, lam, hw, cw, par)

        low = least_airspeed_with_headway(hw, cw)
        ref = bounded_minimum(g, low * (1 + 1e-9) + 1e-9, 10.0 * max(typical, low))
        v = optimal_airspeed(_constants(p), w, lam, typical, hw, cw)
        where = f"case {i}: beta {p.aircraft.hybridization:.2f}, wind ({hw:.1f}, {cw:.1f})"
        assert v == pytest.approx(ref, rel=1e-7), where
        # And at least as cheap per ground metre as scipy's minimizer (to rounding).
        assert g(v) <= g(ref) * (1 + 1e-13), where


def test_still_air_optimum_is_the_quintic_root_and_the_closed_form():
    rng = np.random.default_rng(7)
    for i in range(30):
        p, w, lam, _, _, typical = random_pointwise_case(rng, i)
        k = _constants(p)
        v = optimal_airspeed(k, w, lam, typical, 0.0, 0.0)
        # The paper's quintic (eq. 10), root by the package's polynomial solver.
        assert v == pytest.approx(positive_root(quintic_coefficients(w, lam, p)), rel=1e-12)
        if p.aircraft.hybridization == 1.0:  # Remark 1: the closed-form quartic root
            assert v == pytest.approx(electric_optimal_airspeed(w, p), rel=1e-12)
        # A faint wind (1 mm/s) moves the optimum by less than twice as much (dv/dw_h is
        # about 0.7 here, and the crosswind's effect is second order): the wind's root-finder
        # continues the still-air one.
        for hw, cw in ((1e-3, 0.0), (-1e-3, 0.0), (0.0, 1e-3)):
            faint = optimal_airspeed(k, w, lam, typical, hw, cw)
            assert faint == pytest.approx(v, abs=2e-3), (i, hw, cw)


# --------------------------------------------------------------------------- 2. transcription

HEAD, TAIL, CROSS = (20.0, 0.0), (-25.0, 0.0), (0.0, 30.0)  # [m/s]: 39, 49 and 58 kn


@pytest.mark.parametrize("make", [efanx_roomy, e430_problem, e430_kerosene_problem],
                         ids=["efanx", "e430", "e430-kerosene"])
@pytest.mark.parametrize("wind", [HEAD, TAIL, CROSS], ids=["head", "tail", "cross"])
def test_shooting_equals_direct_transcription_in_wind(make, wind):
    # The transcription is exact for its piecewise-constant control and feasible, so its
    # minimum lies above the continuous optimum and approaches it as O(1/N^2) (the gap from 6
    # to 12 segments falls about fourfold, 1.5e-7 -> 3.7e-8 for the E-Fan X).
    hw, cw = wind
    p = in_wind(make(), hw, cw)
    s = solve_cruise(p)
    assert s.success, s.message
    par = params_from_problem(p)
    start = 0.85 * s.airspeed.mean()  # a constant start, away from the optimum
    docs = {}
    for n in (6, 12):
        docs[n], speeds, _ = solve_transcription_wind(n, par, hw, cw, start)
        assert docs[n] >= s.doc_usd * (1 - 1e-12), n
        mid = (np.arange(n) + 0.5) / n * p.mission.distance
        np.testing.assert_allclose(speeds, np.interp(mid, s.distance, s.airspeed), rtol=1e-5)
    assert docs[12] == pytest.approx(s.doc_usd, rel=1e-6)
    gap6, gap12 = docs[6] - s.doc_usd, docs[12] - s.doc_usd
    assert gap12 <= gap6 / 3 + 1e-12 * s.doc_usd
    # The totals of the shooting profile flown through the exact segments (fine sampling).
    fine = 400
    mid = (np.arange(fine) + 0.5) / fine * p.mission.distance
    doc, tot = transcription_doc_wind(np.interp(mid, s.distance, s.airspeed), hw, cw, **par)
    assert doc == pytest.approx(s.doc_usd, rel=1e-7)
    assert tot["time"] == pytest.approx(s.flight_time, rel=1e-7)
    assert tot["charge"] == pytest.approx(s.charge_used, rel=1e-7)
    assert tot["fuel_weight"] == pytest.approx(s.weight[0] - s.weight[-1], rel=1e-6, abs=1e-9)


def test_max_airspeed_in_a_headwind_equals_bounded_transcription():
    # Airspeed limits are true airspeeds: in a 20 m/s headwind the E-Fan X's optimum falls
    # from about 272.2 to 269.8 m/s along the route; a 271 m/s limit binds over the first
    # part only.
    limit = 271.0
    p = with_aircraft(in_wind(efanx_roomy(), *HEAD), max_airspeed=limit)
    # 64 fixed steps: where the bound releases the airspeed has a kink that sends the automatic
    # step doubling to 1024 steps, for a DOC that differs by 1.5e-12 from this one.
    s = solve_cruise(p, steps=64)
    assert s.success, s.message
    assert s.airspeed.max() <= limit * (1 + 1e-12)
    active = s.active_limit == "max_airspeed"
    assert active[0] and not active[-1]
    par = params_from_problem(p)
    doc, _, _ = solve_transcription_wind(12, par, *HEAD, 0.9 * limit, bounds=(100.0, limit))
    assert doc >= s.doc_usd * (1 - 1e-12)
    assert doc == pytest.approx(s.doc_usd, rel=1e-6)


def test_battery_binding_in_a_headwind_equals_constrained_transcription():
    # configs/efanx-headwind.yaml: a 60 kn wind from 250 deg on course 225 (headwind 54 kn,
    # crosswind 25 kn from the right). The paper's 1.516 MC no longer lasts at the wind
    # optimum, so the battery's shadow price binds; SLSQP with the charge as a constraint must
    # agree, and without it the transcription is about 1 % cheaper (so the charge matters).
    p = load_config(CONFIGS / "efanx-headwind.yaml", SolveConfig).problem()
    s = solve_cruise(p)
    assert s.success and s.battery_shadow_price > 0, s.message
    assert abs(s.charge[-1]) <= 1e-9 * p.aircraft.battery_charge_capacity
    hw, cw = p.mission.wind.at(0.0)
    par = params_from_problem(p)
    start = 0.9 * s.airspeed.mean()
    doc, _, charge, res = solve_transcription_wind_charge(12, par, hw, cw, start,
                                                          p.mission.initial_charge)
    assert res.success, res.message
    assert charge <= p.mission.initial_charge * (1 + 1e-9)
    assert doc >= s.doc_usd * (1 - 1e-9)
    assert doc == pytest.approx(s.doc_usd, rel=1e-6)
    free, _, _ = solve_transcription_wind(12, par, hw, cw, start)
    assert free < s.doc_usd * (1 - 5e-3)


@pytest.mark.parametrize("cl_max, where", [(None, "nowhere"), (0.6, "all the way")])
def test_initial_costate_is_the_doc_derivative_in_a_tailwind(cl_max, where):
    # Pontryagin: J_W(0) = dDOC*/dW_0, the value of one newton more at the start, which needs
    # the weight and costate equations per ground metre. A tailwind (20 m/s, and 15 m/s across)
    # lowers the E-Fan X's optimum onto its stall bound with a small C_Lmax; the bound depends
    # on the weight, and the costate then needs -dg/dv dv_stall/dW with dg/dv of the cost per
    # GROUND metre. The derivative is a central difference of the DOC (10 N; its error is
    # about 1e-9 of J_W), solved with the same steps.
    p = with_aircraft(in_wind(efanx_roomy(), -20.0, 15.0), cl_max=cl_max)
    s = solve_cruise(p)
    assert s.success, s.message
    bound = s.active_limit == "stall"
    assert list(bound[[0, -1]]) == {"nowhere": [False, False], "all the way": [True, True]}[where]
    dw = 10.0

    def doc(w0):
        return solve_cruise(dataclasses.replace(p, mission=dataclasses.replace(
            p.mission, initial_weight=w0)), steps=s.steps).doc_usd

    w0 = p.mission.initial_weight
    assert s.initial_costate == pytest.approx((doc(w0 + dw) - doc(w0 - dw)) / (2 * dw),
                                              rel=1e-7)


def test_e430_in_a_wind_that_varies_along_the_route_equals_pointwise_quadrature():
    # An all-electric aircraft keeps its weight, so its optimum at each point depends on the
    # wind there only: the DOC is the integral of min_v g(v) over the route, computed here by
    # Gauss-Legendre on each linear piece of the wind, with scipy's bounded minimum at each node.
    # The wind's breakpoints lie at a quarter and a half of the route, RK4 nodes of the
    # automatic step doubling (with one at 5 km instead, the kink in the integrand keeps the
    # step doubling's error estimate up and it runs to 4096 steps, 40 times slower, for an
    # answer as accurate).
    p = e430_problem()
    length = p.mission.distance
    nodes = np.array([0.25, 0.5]) * length
    head = np.array([8.0, -6.0])
    cross = np.array([-5.0, 7.0])
    p = dataclasses.replace(p, mission=dataclasses.replace(
        p.mission, wind=Wind(nodes, head, cross)))
    s = solve_cruise(p)
    assert s.success, s.message
    par = params_from_problem(p)
    w = p.mission.initial_weight

    def best(hw, cw):
        def g(v):
            return cost_per_ground_metre(v, w, 0.0, hw, cw, par)
        low = least_airspeed_with_headway(hw, cw)
        return g(bounded_minimum(g, low * (1 + 1e-9) + 1e-9, 300.0))

    x, weights = np.polynomial.legendre.leggauss(12)
    t = 0.5 * (x + 1)  # nodes on [0, 1]
    ramp = (nodes[1] - nodes[0]) * sum(
        0.5 * wi * best(*(np.array([head[0], cross[0]]) * (1 - ti)
                          + np.array([head[1], cross[1]]) * ti)) for ti, wi in zip(t, weights))
    doc = nodes[0] * best(head[0], cross[0]) + ramp + (length - nodes[1]) * best(head[1],
                                                                               cross[1])
    assert s.doc_usd == pytest.approx(doc, rel=1e-8)
    # The profile's wind columns are the wind's, held beyond its first and last distances.
    np.testing.assert_allclose(s.headwind, np.interp(s.distance, nodes, head), rtol=1e-12)
    np.testing.assert_allclose(s.crosswind, np.interp(s.distance, nodes, cross), rtol=1e-12)


# --------------------------------------------------------------------------- 3. still air

# tests/cruise/test_golden.py: doc-aero's own results at commit 03e5572 (golden, not an
# independent reference; the paper's figures beside them there are the independent check).
GOLDEN_DOC = {
    "efanx-0.4135": (lambda: efanx_problem(0.4135), 2509.2714387845604),
    "efanx-0.3653": (lambda: efanx_problem(0.3653), 2363.096519801198),
    "e430": (e430_problem, 0.23358296196219375),
    "e430-kerosene": (e430_kerosene_problem, 1.4692458942710285),
}
PROFILE_FIELDS = ("distance", "time", "airspeed", "weight", "charge", "costate", "doc_time",
                  "doc_electricity", "doc_fuel")


@pytest.mark.parametrize("case", list(GOLDEN_DOC))
def test_still_air_is_unchanged_by_a_calm_wind(case):
    make, golden = GOLDEN_DOC[case]
    p = make()
    none = solve_cruise(p)
    calms = [Wind.constant(0.0, 0.0),
             # a calm wind file (several rows of zeros) and a wind of no speed by direction
             Wind(np.array([0.0, 1e3, 5e3]), np.zeros(3), np.zeros(3)),
             Wind.from_speed_direction([0.0], 0.0, math.radians(270.0), math.radians(90.0))]
    for wind in calms:
        s = solve_cruise(dataclasses.replace(p, mission=dataclasses.replace(p.mission,
                                                                            wind=wind)))
        for sol in (none, s):
            assert sol.status == Status.OPTIMAL
            assert sol.doc_usd == pytest.approx(golden, rel=1e-12)
        for name in PROFILE_FIELDS:
            np.testing.assert_allclose(getattr(s, name), getattr(none, name), rtol=1e-12,
                                       atol=0, err_msg=name)
        # still air: the ground speed is the airspeed, the wind columns are zeros
        np.testing.assert_allclose(s.ground_speed, s.airspeed, rtol=1e-12, atol=0)
        assert not s.headwind.any() and not s.crosswind.any()
        assert s.steps == none.steps and s.iterations == none.iterations


# --------------------------------------------------------------------------- 4. physics


@pytest.mark.parametrize("make, typical", [(efanx_problem, 250.0), (e430_problem, 36.0)],
                         ids=["efanx", "e430"])
def test_pointwise_optimum_rises_with_headwind(make, typical):
    # Time and energy are paid per ground metre: against the wind it pays to fly faster.
    p = make()
    k = _constants(p)
    w = p.mission.initial_weight
    lam = 0.3 * k.c_w
    winds = np.linspace(-0.6, 0.6, 49) * typical
    speeds = [optimal_airspeed(k, w, lam, typical, hw, 0.0) for hw in winds]
    assert np.all(np.diff(speeds) > 0)
    # With a crosswind too (from either side), and the crosswind alone raises it as well.
    for cw in (-0.3 * typical, 0.3 * typical):
        crossed = [optimal_airspeed(k, w, lam, typical, hw, cw) for hw in winds]
        assert np.all(np.diff(crossed) > 0)
        assert np.all(np.array(crossed) > np.array(speeds))


@pytest.mark.parametrize("make", [efanx_roomy, e430_problem], ids=["efanx", "e430"])
def test_airspeed_and_doc_of_a_leg_rise_with_headwind(make):
    base = make()
    sols = [solve_cruise(in_wind(base, hw)) for hw in (-30.0, -15.0, 0.0, 15.0, 30.0)]
    for s in sols:
        assert s.success and s.battery_shadow_price == 0, s.message
    assert np.all(np.diff([s.airspeed[0] for s in sols]) > 0)
    assert np.all(np.diff([s.airspeed.mean() for s in sols]) > 0)
    assert np.all(np.diff([s.doc_usd for s in sols]) > 0)
    # ... and the calm member is the still-air optimum (golden values in test_golden.py).
    still = solve_cruise(base)
    assert sols[2].doc_usd == pytest.approx(still.doc_usd, rel=1e-12)


@pytest.mark.parametrize("make", [efanx_roomy, e430_problem, e430_kerosene_problem],
                         ids=["efanx", "e430", "e430-kerosene"])
def test_a_crosswind_raises_the_doc_alike_from_either_side(make):
    # Crabbing into a crosswind costs ground speed at every airspeed, so every crosswind
    # costs more than still air; the side it blows from does not matter.
    base = make()
    still = solve_cruise(base).doc_usd
    docs = {cw: solve_cruise(in_wind(base, 0.0, cw)).doc_usd for cw in (-20, -8, 8, 20)}
    assert still < docs[8] < docs[20]
    assert docs[8] == pytest.approx(docs[-8], rel=1e-12)
    assert docs[20] == pytest.approx(docs[-20], rel=1e-12)


def test_flight_time_is_the_integral_of_the_inverse_ground_speed():
    # The ground speed recomputed here from the returned airspeed and the wind
    # (sqrt(v^2 - w_c^2) - w_h), not read from the solver's quadrature.
    from docopt_cli.reports.summary import solve_summary

    hw, cw = 15.0, -20.0
    p = in_wind(efanx_roomy(), hw, cw)
    s = solve_cruise(p, points=2001)
    assert s.success, s.message
    vg = np.sqrt(s.airspeed**2 - cw**2) - hw
    np.testing.assert_allclose(s.ground_speed, vg, rtol=1e-12)
    assert s.flight_time == pytest.approx(np.trapezoid(1 / vg, s.distance), rel=1e-7)
    assert np.all(s.headwind == hw) and np.all(s.crosswind == cw)
    summary = solve_summary(s, p)
    mean = summary["mean_ground_speed_mps"]
    assert mean == pytest.approx(450e3 / np.trapezoid(1 / vg, s.distance), rel=1e-7)
    # The crab slows it: without it the same airspeeds would make good v - w_h.
    assert mean < 450e3 / np.trapezoid(1 / (s.airspeed - hw), s.distance) - 0.5
    # The E430 flies one airspeed (its weight is constant): the time is L / V_g exactly.
    e = in_wind(e430_problem(), -6.0, 9.0)
    s = solve_cruise(e)
    v = s.airspeed[0]
    assert np.ptp(s.airspeed) == 0
    assert s.flight_time == pytest.approx(10730.0 / (math.sqrt(v * v - 81.0) + 6.0), rel=1e-12)


def test_a_headwind_beyond_the_envelope_is_envelope_empty_with_where():
    # The E430 limited to 50 m/s (180 km/h) against a 55 m/s headwind.
    p = with_aircraft(in_wind(e430_problem(), 55.0), max_airspeed=50.0)
    s = solve_cruise(p)
    assert s.status == Status.ENVELOPE_EMPTY and not s.has_profile
    assert "no ground speed" in s.message and "headwind of 55.0 m/s" in s.message
    assert "at 0.0 km" in s.message and "(50.0 m/s)" in s.message
    # 40 m/s of headwind alone could be beaten at 50 m/s, but not with 35 m/s across as well
    # (the aircraft crabs: sqrt(50^2 - 35^2) = 35.7 m/s < 40 m/s).
    p = with_aircraft(in_wind(e430_problem(), 40.0, 35.0), max_airspeed=50.0)
    s = solve_cruise(p)
    assert s.status == Status.ENVELOPE_EMPTY
    assert "no ground speed" in s.message and "crosswind 35.0 m/s" in s.message
    # A headwind that grows along the route from 0 to 60 m/s passes 50 m/s at 5/6 of the
    # 10.73 km (8.94 km): the message says where, within one RK4 step (10.73 km / 16).
    ramp = Wind(np.array([0.0, 10730.0]), np.array([0.0, 60.0]), np.zeros(2))
    p = with_aircraft(e430_problem(), max_airspeed=50.0)
    s = solve_cruise(dataclasses.replace(p, mission=dataclasses.replace(p.mission, wind=ramp)))
    assert s.status == Status.ENVELOPE_EMPTY and "no ground speed" in s.message
    at_km = float(s.message.split(" km")[0].split("at ")[-1])
    assert 8.94 - 0.05 <= at_km <= 8.94 + 10.73 / 16 + 0.05


# The E430 over 105 km (paper aircraft, 100 Ah): in still air it arrives only at a reduced
# airspeed. At constant weight in a constant wind, the least charge any profile draws is the
# route times the least charge per ground metre, D v / (eta U V_g), minimized over v; with the
# battery binding, the optimum is the one airspeed at which the charge per ground metre uses
# the whole battery (the Lagrangian g + nu e is minimized pointwise by one airspeed), between
# that least-charge airspeed and the unconstrained optimum.
LONG_E430 = 105e3


def e430_battery_reference(hw, cw):
    """(least charge [C], unconstrained optimum's charge [C], the DOC [USD] and airspeed
    [m/s] of the airspeed that uses the whole battery) of the E430 over 105 km, by scipy."""
    from scipy.optimize import brentq

    from tests.reference_wind import drag_force

    p = e430_problem(distance=LONG_E430)
    par = params_from_problem(p)
    w, q0 = p.mission.initial_weight, p.mission.initial_charge
    low = least_airspeed_with_headway(hw, cw) * (1 + 1e-9) + 1e-9

    def charge_per_metre(v):
        vg = math.sqrt(v * v - cw * cw) - hw
        return drag_force(v, w, par) * v / (par["eta"] * par["U"]) / vg

    def g(v):
        return cost_per_ground_metre(v, w, 0.0, hw, cw, par)

    frugal = bounded_minimum(charge_per_metre, low, 300.0)
    best = bounded_minimum(g, low, 300.0)
    least, unconstrained = LONG_E430 * charge_per_metre(frugal), LONG_E430 * charge_per_metre(best)
    if least >= q0 or unconstrained <= q0:
        return least, unconstrained, None, None
    v = brentq(lambda v: LONG_E430 * charge_per_metre(v) - q0, frugal, best, xtol=1e-13)
    return least, unconstrained, LONG_E430 * g(v), v


def test_e430_reaches_only_slower_in_a_headwind_and_crosswind():
    hw, cw = 8.0, 3.0
    least, unconstrained, doc, v = e430_battery_reference(hw, cw)
    assert least < 3.6e5 < unconstrained  # the battery binds, but can last
    s = solve_cruise(in_wind(e430_problem(distance=LONG_E430), hw, cw))
    assert s.success and s.battery_shadow_price > 0, s.message
    assert abs(s.charge[-1]) <= 1e-9 * E430.battery_charge_capacity
    assert s.doc_usd == pytest.approx(doc, rel=1e-9)
    np.testing.assert_allclose(s.airspeed, v, rtol=1e-7)


def test_e430_reaches_only_slower_in_a_5_mps_headwind():
    # As above with 5 m/s of headwind only; the same happens in still air at 103 km.
    least, unconstrained, doc, _ = e430_battery_reference(5.0, 0.0)
    assert least < 3.6e5 < unconstrained
    s = solve_cruise(in_wind(e430_problem(distance=LONG_E430), 5.0, 0.0))
    assert s.success, s.message
    assert s.doc_usd == pytest.approx(doc, rel=1e-9)


def test_e430_cannot_last_in_a_stronger_headwind_and_says_by_how_much():
    # 12 m/s against, 4 m/s across: even the least-charge airspeed leaves the battery 19.5 Ah
    # short (the reference's number); the wind optimum runs flat at Q0 / (charge per metre).
    hw, cw = 12.0, 4.0
    least, unconstrained, _, _ = e430_battery_reference(hw, cw)
    assert least > 3.6e5
    s = solve_cruise(in_wind(e430_problem(distance=LONG_E430), hw, cw))
    assert s.status == Status.BATTERY_DEPLETED
    short = (3.6e5 - least) / 3600  # [Ah], negative
    assert f"it would end with {short:.1f} Ah" in s.message
    assert "no airspeed profile keeps any charge" in s.message
    assert f"need {unconstrained / 3600:.1f} Ah" in s.message
    assert f"runs flat at {3.6e5 / unconstrained * LONG_E430 / 1e3:.3f} km" in s.message


def test_e430_just_short_in_a_headwind_says_no_profile_keeps_the_charge():
    # 10 m/s against, 4 m/s across: the least-charge airspeed leaves it 1.8 Ah short, within
    # 2 % of the 102 Ah it draws.
    least, _, _, _ = e430_battery_reference(10.0, 4.0)
    assert 0 < least - 3.6e5 < 0.02 * least
    s = solve_cruise(in_wind(e430_problem(distance=LONG_E430), 10.0, 4.0))
    assert s.status == Status.BATTERY_DEPLETED
    assert "no airspeed profile keeps any charge" in s.message
    assert "fuel" not in s.message


E430_CONFIG = """\
aircraft: {{name: E430, wing_area: 11.37 m^2, cd0: 0.035, cd2: 0.009, battery_voltage: 133.2 V,
           battery_capacity: 13.32 kWh, electrical_efficiency: 0.7, hybridization: 1{extra}}}
costs: {{time: 1.8 USD/h, electricity: 0.06 USD/kWh, fuel: 0 USD/kWh}}
mission:
  distance: 10.73 km
  altitude: 300 m
  air_density: 1.2 kg/m^3
  initial_weight: 4600 N
  initial_charge: 360000 C
  gravity: 9.8
  wind: {wind}
"""


def test_unbeatable_headwind_exits_3_through_the_cli(tmp_path):
    path = tmp_path / "c.yaml"
    path.write_text(E430_CONFIG.format(extra=", max_airspeed: 180 km/h",
                                       wind="{headwind: 110 kn}"))
    result = runner.invoke(app, ["solve", str(path), "-q", "--out", str(tmp_path / "out")])
    assert result.exit_code == 3, result.output
    # 110 kn = 56.6 m/s (1 kn = 1852 m / 3600 s); 180 km/h = 50 m/s.
    assert "no ground speed" in result.stderr and "headwind of 56.6 m/s" in result.stderr
    assert "Traceback" not in result.output
    assert not (tmp_path / "out").exists()


# --------------------------------------------------------------------------- 5. flown profiles


@pytest.mark.parametrize("make, wind", [(efanx_roomy, (15.0, -20.0)),
                                        (e430_kerosene_problem, (-12.0, 10.0)),
                                        (e430_problem, (10.0, 5.0))],
                         ids=["efanx", "e430-kerosene", "e430"])
def test_flying_the_optimum_reproduces_its_doc(make, wind):
    p = in_wind(make(), *wind)
    s = solve_cruise(p)
    flown = fly_profile(p, s.distance, s.airspeed)
    assert flown["doc_usd"] == pytest.approx(s.doc_usd, rel=1e-6)
    assert flown["flight_time"] == pytest.approx(s.flight_time, rel=1e-6)
    assert flown["final_weight"] == pytest.approx(s.weight[-1], rel=1e-9)
    assert flown["final_charge"] == pytest.approx(s.charge[-1], rel=1e-6)


def fly_reference(problem, distance, airspeed, headwind, crosswind, segments=1000):
    """DOC and totals of a sampled airspeed profile flown in a constant wind through the
    exact segments of tests/reference_wind.py (midpoint airspeeds)."""
    mid = (np.arange(segments) + 0.5) / segments * problem.mission.distance
    return transcription_doc_wind(np.interp(mid, distance, airspeed), headwind, crosswind,
                                  **params_from_problem(problem))


def test_wind_unaware_doc_is_the_still_air_profile_flown_in_the_wind(tmp_path):
    # The E-Fan X with room in its battery, in a 40 kn wind from 200 deg on course 225:
    # headwind 40 cos 25 deg = 36.3 kn, crosswind 40 sin 25 deg = 16.9 kn from the left.
    text = (CONFIGS / "efanx-headwind.yaml").read_text()
    text = text.replace("initial_charge: 1516000 C", "initial_charge: 1800000 C").replace(
        "wind: {speed: 60 kn, direction: 250 deg}", "wind: {speed: 40 kn, direction: 200 deg}")
    (tmp_path / "aircraft").mkdir()
    (tmp_path / "aircraft" / "efanx.yaml").write_text(
        (CONFIGS / "aircraft" / "efanx.yaml").read_text())
    path = tmp_path / "c.yaml"
    path.write_text(text)
    run = run_solve(load_config(path, SolveConfig))
    hw, cw = run.problem.mission.wind.at(0.0)
    assert hw == pytest.approx(40 * KNOT * math.cos(math.radians(25)), rel=1e-12)
    assert cw == pytest.approx(40 * KNOT * math.sin(math.radians(25)), rel=1e-12)
    assert run.success and run.solution.battery_shadow_price == 0
    # The still-air comparison is the same mission without wind: the golden E-Fan X result
    # (tests/cruise/test_golden.py; the extra charge does not bind in still air).
    assert run.still_air.doc_usd == pytest.approx(2509.2714387845604, rel=1e-12)
    doc, tot = fly_reference(run.problem, run.still_air.distance, run.still_air.airspeed, hw,
                             cw)
    assert tot["charge"] < 1.8e6
    assert run.wind_unaware_doc == pytest.approx(doc, rel=1e-6)
    # Ignoring the wind costs something, and never less than the wind optimum.
    assert run.wind_unaware_doc >= run.solution.doc_usd * (1 + 1e-5)


def test_wind_unaware_doc_of_the_shipped_tailwind_config():
    # configs/e430-tailwind.yaml: 10 kn tailwind, 4 kn crosswind from the right. The E430's
    # still-air optimum is one airspeed (36.14 m/s), so one exact segment flies it.
    run = run_solve(load_config(CONFIGS / "e430-tailwind.yaml", SolveConfig))
    assert run.success
    hw, cw = run.problem.mission.wind.at(0.0)
    assert (hw, cw) == pytest.approx((-10 * KNOT, -4 * KNOT), rel=1e-12)
    v = run.still_air.airspeed
    assert np.ptp(v) == 0
    doc, _ = transcription_doc_wind([v[0]], hw, cw, **params_from_problem(run.problem))
    assert run.wind_unaware_doc == pytest.approx(doc, rel=1e-9)
    assert run.wind_unaware_doc >= run.solution.doc_usd * (1 + 1e-4)
    assert run.solution.doc_usd < run.still_air.doc_usd  # a tailwind helps


def test_wind_unaware_doc_is_null_with_a_warning_where_the_battery_cannot_last(tmp_path):
    # configs/efanx-headwind.yaml: the still-air optimum leaves 86.8 kC of its 1516 kC; in a
    # 54 kn headwind its airspeed profile needs more than there is (checked here by flying it
    # through the exact segments), while the wind optimum slows down to make the battery last.
    path = CONFIGS / "efanx-headwind.yaml"
    run = run_solve(load_config(path, SolveConfig))
    assert run.success and run.wind_unaware_doc is None
    hw, cw = run.problem.mission.wind.at(0.0)
    _, tot = fly_reference(run.problem, run.still_air.distance, run.still_air.airspeed, hw, cw)
    assert tot["charge"] > run.problem.mission.initial_charge
    result = runner.invoke(app, ["solve", str(path), "--json", "--out", str(tmp_path)])
    assert result.exit_code == 0, result.output
    summary = json.loads(result.stdout)
    assert summary["wind_unaware_doc_usd"] is None
    assert summary["still_air_doc_usd"] == pytest.approx(2509.2714387845604, rel=1e-12)
    assert any("cannot be flown in this wind" in w and "battery would not last" in w
               for w in summary["warnings"])
    table = runner.invoke(app, ["solve", str(path), "--out", str(tmp_path)])
    assert table.exit_code == 0 and "cannot be flown" in table.stdout
