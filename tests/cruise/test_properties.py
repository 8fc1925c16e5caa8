"""Property tests over random plausible aircraft, prices and missions (hypothesis)."""

from __future__ import annotations

import numpy as np
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st

from docopt_cli.cruise import positive_root, quintic_coefficients, solve_cruise
from docopt_cli.model import Aircraft, Costs, CruiseMission, CruiseProblem
from tests.reference import params_from_problem, solve_transcription

KWH = 3.6e6


@st.composite
def problems(draw, hybridization=None):
    """Transport to light aircraft: wing loading 300-6000 N/m^2, L/D 8-30, cruise in the
    atmosphere, block-hour costs of 1-5000 USD/h, energy at 0.01-0.5 USD/kWh."""
    beta = draw(st.one_of(st.just(0.0), st.just(1.0), st.floats(0.0, 1.0))) \
        if hybridization is None else hybridization
    area = draw(st.floats(5.0, 400.0))
    loading = draw(st.floats(300.0, 6000.0))
    ac = Aircraft(
        name="random", wing_area=area, cd0=draw(st.floats(0.012, 0.06)),
        cd2=draw(st.floats(0.01, 0.1)), tsfc=draw(st.floats(0.5e-5, 3e-5)),
        battery_voltage=draw(st.floats(50.0, 5000.0)), battery_capacity=1e12,
        electrical_efficiency=draw(st.floats(0.5, 1.0)), hybridization=beta,
        fuel_heating_value=draw(st.floats(10.0, 13.0)) * KWH)
    costs = Costs(time=draw(st.floats(1.0, 5000.0)) / 3600,
                  electricity=draw(st.floats(0.01, 0.5)) / KWH,
                  fuel=draw(st.floats(0.01, 0.5)) / KWH)
    mission = CruiseMission(distance=draw(st.floats(5e3, 1500e3)),
                            air_density=draw(st.floats(0.3, 1.25)),
                            initial_weight=loading * area, initial_charge=1e12, gravity=9.80665)
    return CruiseProblem(ac, costs, mission)


@settings(max_examples=200, deadline=None)
@given(problems(), st.floats(0.0, 0.999), st.floats(0.5, 1.0))
def test_exactly_one_positive_root(problem, jw_fraction, weight_fraction):
    w = problem.mission.initial_weight * weight_fraction
    c_w = problem.costs.fuel * problem.aircraft.fuel_heating_value / problem.mission.gravity
    coeffs = quintic_coefficients(w, jw_fraction * c_w, problem)
    # numpy's companion-matrix roots as the reference, in the scaled variable u = v / v_s so
    # that the coefficients are balanced (scaling moves no root across zero); a leading
    # coefficient below 1e-13 of the largest (e.g. hybridization 1e-268) then only adds a
    # spurious huge root, so it is dropped.
    v_s = positive_root(coeffs)
    scaled = coeffs * v_s ** np.arange(5, -1, -1)
    scaled = scaled / np.abs(scaled).max()
    lead = np.nonzero(np.abs(scaled) > 1e-13)[0][0]
    roots = np.roots(scaled[lead:])
    positive = [r.real for r in roots if abs(r.imag) <= 1e-7 * abs(r) and r.real > 0]
    assert len(positive) == 1
    assert abs(positive[0] - 1.0) < 1e-8


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(problems())
def test_costate_ends_at_zero_and_hamiltonian_is_constant(problem):
    s = solve_cruise(problem)
    # Very long routes: carrying weight may cost more than fuel (no optimum), or the fuel burn
    # may exceed the weight; both are reported, not solved.
    assume(s.status not in ("no_optimum", "below_empty_weight"))
    assert s.success, s.message
    assert s.costate_residual < 1e-9
    assert s.quintic_residual < 1e-9
    assert s.hamiltonian_relative < 1e-8
    # The costate only decreases along the route, to zero (to rounding at the costate's scale).
    c_w = problem.costs.fuel * problem.aircraft.fuel_heating_value / problem.mission.gravity
    scale = c_w if problem.aircraft.hybridization < 1 else abs(s.costate[0])
    assert np.all(np.diff(s.costate) <= 1e-11 * scale)
    assert np.all(s.costate >= -1e-9 * scale)


@settings(max_examples=12, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(problems())
def test_doc_agrees_with_direct_transcription(problem):
    s = solve_cruise(problem)
    assume(s.success)
    n = 12
    doc_direct, _, _ = solve_transcription(n, params_from_problem(problem), s.airspeed.mean())
    # The transcription is a feasible control: never cheaper than the optimum (up to rounding),
    # and within its discretization error, which is second order in the airspeed variation
    # within a segment.
    variation = np.ptp(s.airspeed) / s.airspeed.mean()
    assert doc_direct >= s.total_doc * (1 - 1e-10)
    assert doc_direct / s.total_doc - 1 <= 1e-7 + (variation / n) ** 2
