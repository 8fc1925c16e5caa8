"""Optima past the fuel price: the weight costate may exceed ``c_w = C_f e / g`` where a minimum
airspeed bounds the optimum (issue 22). Checked against direct transcriptions of the DOC
integral with the same stall bound (SLSQP over constant-airspeed segments, tests/reference.py)
and against finite differences of the optimal DOC."""

from __future__ import annotations

import dataclasses
import functools

import numpy as np
import pytest

from docopt_cli.cruise import Status, solve_cruise
from docopt_cli.cruise.optimality import _constants
from tests.cruise.test_envelope import (
    segment_start_weights,
    slsqp,
    stall_factor,
    with_aircraft,
)
from tests.problems import KWH, efanx_problem


def dear_battery(electricity_usd_per_kwh=5000.0, **aircraft):
    """The E-Fan X of paper Table II with a battery energy far dearer than fuel (the issue's
    case: ``configs/efanx.yaml`` with ``costs.electricity: 5000 USD/kWh``)."""
    p = efanx_problem()
    p = dataclasses.replace(p, costs=dataclasses.replace(
        p.costs, electricity=electricity_usd_per_kwh / KWH))
    return with_aircraft(p, **aircraft) if aircraft else p


@functools.cache
def solved(cl_max, electricity=5000.0):
    p = dear_battery(electricity, cl_max=cl_max)
    return p, solve_cruise(p)


def stall_transcription(p, s, n=24):
    """SLSQP over ``n`` segments with each segment's stall bound at its start weight."""
    c = stall_factor(p)
    return slsqp(p, s, lambda par: [
        lambda x: x / (c * np.sqrt(segment_start_weights(x, par))) - 1.0], n=n)


def test_the_issue_case_solves():
    # Issue 22: with cl_max 1.6 (airspeed >= 1.2 x stall) a direct transcription finds about
    # 159.9 m/s falling to 158.8 m/s, 3.9748 M USD, 156.3 Ah kept; the solver used to say "the
    # DOC has no minimum".
    p, s = solved(1.6)
    assert s.success, s.message
    assert s.airspeed[0] == pytest.approx(159.9, abs=0.05)
    assert s.airspeed[-1] == pytest.approx(158.8, abs=0.05)
    assert s.total_doc == pytest.approx(3.9748e6, rel=5e-5)
    assert s.charge[-1] / 3600.0 == pytest.approx(156.3, abs=0.05)
    # The regime this is about: J_W(0) far past the fuel price, the optimum not on the bound.
    assert s.initial_costate > 10.0 * _constants(p).c_w
    assert set(s.active_limit) == {""}
    assert np.all(s.airspeed > stall_factor(p) * np.sqrt(s.weight))


@pytest.mark.parametrize("cl_max, binds", [(1.6, False), (1.4, True), (1.0, True)])
def test_past_the_fuel_price_equals_the_transcription(cl_max, binds):
    # Interior local minimum (1.6) or the stall bound (1.4, 1.0): the pointwise optimum compares
    # the two; a solver that always took the bound, or the quintic's smaller root (the local
    # maximum), or clipped the interior root, would miss the transcription's DOC.
    p, s = solved(cl_max)
    assert s.success, s.message
    assert ("stall" in set(s.active_limit)) is binds
    doc, x, _ = stall_transcription(p, s)
    assert doc >= s.total_doc * (1 - 1e-9)
    if binds:
        # Each segment flies the stall bound of its heaviest point, so the transcription's
        # excess is first order in the segment length (measured: 4.0e-4, 2.0e-4, 1.0e-4 of the
        # DOC with 12, 24, 48 segments): Richardson's extrapolation removes it.
        doc = 2.0 * stall_transcription(p, s, 48)[0] - doc
    assert doc == pytest.approx(s.total_doc, rel=1e-6)
    np.testing.assert_allclose(x, np.interp((np.arange(24) + 0.5) / 24 * p.mission.distance,
                                            s.distance, s.airspeed), rtol=2e-3)


def test_costate_past_the_fuel_price_is_the_doc_gradient():
    # J_W(0) = dDOC*/dW0: central differences of the optimal DOC in the initial weight.
    p, s = solved(1.6)
    dw = 20.0
    up = solve_cruise(dataclasses.replace(p, mission=dataclasses.replace(
        p.mission, initial_weight=p.mission.initial_weight + dw)))
    down = solve_cruise(dataclasses.replace(p, mission=dataclasses.replace(
        p.mission, initial_weight=p.mission.initial_weight - dw)))
    gradient = (up.total_doc - down.total_doc) / (2 * dw)
    assert s.initial_costate == pytest.approx(gradient, rel=1e-5)


def test_without_a_lower_bound_there_is_no_minimum_and_the_hint_names_cl_max():
    # Without a stall speed the cost per metre falls without bound toward zero airspeed past
    # the fuel price: the verdict stays, with a hint that names the bound that closes it.
    p = dear_battery()
    s = solve_cruise(p)
    assert s.status == Status.NO_OPTIMUM
    assert "cl_max" in s.message and "max_mach" not in s.message
    capped = solve_cruise(with_aircraft(p, max_mach=0.7))  # an upper bound does not help
    assert capped.status == Status.NO_OPTIMUM


def test_a_power_limit_bounds_from_below_too():
    # The low root of D v = max_power is a minimum airspeed as well: 12 MW lies above the
    # optimum's power (so it does not bind) and the optimum is the stall case's interior one.
    _, s = solved(1.6)
    powered = solve_cruise(dear_battery(max_power=12e6))
    assert powered.success, powered.message
    assert powered.total_doc == pytest.approx(s.total_doc, rel=1e-9)


@pytest.mark.parametrize("electricity", [500.0, 2000.0])
def test_siblings_with_a_stall_limit_solve(electricity):
    # Cheaper than the issue's price but still past the fuel price: the same regime.
    p, s = solved(1.6, electricity)
    assert s.success, s.message
    assert s.initial_costate > _constants(p).c_w
    assert solve_cruise(dear_battery(electricity)).status == Status.NO_OPTIMUM
    doc, _, _ = stall_transcription(p, s)
    assert doc == pytest.approx(s.total_doc, rel=1e-6)


def brute_minimum(params, w, jw, lo, hi):
    """The least of tests/reference.py's cost per metre on [lo, hi]: a dense geometric grid,
    then scipy's bounded search around its best point."""
    from scipy.optimize import minimize_scalar

    from tests.reference import cost_per_metre

    grid = lo * (hi / lo) ** np.linspace(0.0, 1.0, 4001)
    values = cost_per_metre(grid, w, jw, params)
    i = int(np.argmin(values))
    a, b = grid[max(i - 1, 0)], grid[min(i + 1, len(grid) - 1)]
    res = minimize_scalar(lambda v: cost_per_metre(v, w, jw, params), bounds=(a, b),
                          method="bounded", options={"xatol": 1e-10 * b})
    best = min((res.x, grid[i]), key=lambda v: cost_per_metre(v, w, jw, params))
    return best, cost_per_metre(best, w, jw, params)


@pytest.mark.parametrize("seed", range(6))
def test_pointwise_optimum_past_the_fuel_price_is_the_least_cost_on_the_bounds(seed):
    # Random hybrids, costates 1.01 to 100 times the fuel price and random bounds: the optimum
    # beats (or ties) a brute-force search of the cost per metre on the same interval. Among
    # them are bounds below the local maximum where the bound is cheaper than the interior
    # minimum (the costate far past the fuel price), the case a bound-or-root rule gets wrong.
    from docopt_cli.cruise.optimality import bounded_airspeed, cost_per_metre
    from tests.reference import params_from_problem

    rng = np.random.default_rng(seed)
    p = dear_battery(float(rng.uniform(1.0, 5000.0)))
    p = dataclasses.replace(p, aircraft=dataclasses.replace(
        p.aircraft, hybridization=float(rng.uniform(0.05, 0.9))))
    k, params = _constants(p), params_from_problem(p)
    kinds = set()
    for _ in range(40):
        w = float(rng.uniform(0.7, 1.0)) * p.mission.initial_weight
        jw = k.c_w * float(10.0 ** rng.uniform(0.005, 2.0))
        lo = float(rng.uniform(20.0, 200.0))
        hi = lo * float(rng.uniform(1.05, 4.0)) if rng.random() < 0.5 else np.inf
        v = bounded_airspeed(k, w, jw, lo, hi)
        top = hi if np.isfinite(hi) else 2000.0
        vb, gb = brute_minimum(params, w, jw, lo, top)
        g = cost_per_metre(k, w, jw, v)
        assert g <= gb + 1e-12 * abs(gb), (w, jw, lo, hi, v, vb)
        assert lo <= v <= hi
        kinds.add("bound" if v == lo else "upper" if v == hi else "interior")
    assert "interior" in kinds
