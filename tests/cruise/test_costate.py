"""The costate equation against finite differences of the Hamiltonian, and the costate and
Hamiltonian along solved routes."""

from __future__ import annotations

import numpy as np
import pytest

from docopt_cli.aerodynamics import drag
from docopt_cli.cruise import (
    costate_rate,
    hamiltonian,
    solve_cruise,
)
from tests.problems import efanx_problem
from tests.reference import cost_per_metre, params_from_problem


def test_costate_rate_is_minus_dH_dW_by_finite_differences():
    # dJ_W/dr = -dH_r/dW at fixed v, H_r = cost per metre - J_W f / v (distance domain).
    p = efanx_problem()
    params = params_from_problem(p)
    v, w, jw = 260.0, 425000.0, 0.004

    def h_dist(weight):
        return cost_per_metre(v, weight, jw, params)  # includes the -J_W f / v term

    dw = 1.0
    dh_dw = (h_dist(w + dw) - h_dist(w - dw)) / (2 * dw)
    assert costate_rate(v, w, jw, p) / v == pytest.approx(-dh_dw, rel=1e-7)


def test_costate_ends_at_zero_and_hamiltonian_vanishes():
    p = efanx_problem()
    s = solve_cruise(p)
    assert s.costate_residual < 1e-10
    assert abs(s.costate[-1]) < 1e-10 * p.costs.fuel * p.aircraft.fuel_heating_value / 9.8
    assert s.quintic_residual < 1e-10
    assert s.hamiltonian_relative < 1e-9
    # Independently: H_t = L + lambda_r v - J_W f with lambda_r from the start of the route.
    ac, c = p.aircraft, p.costs
    d = drag(s.airspeed, s.weight, p.mission.air_density, ac.wing_area, ac.cd0, ac.cd2)
    f = 9.8 * ac.tsfc * (1 - ac.hybridization) * d
    rate = c.time + c.electricity * ac.hybridization * d * s.airspeed / 0.9 \
        + c.fuel * ac.fuel_heating_value / 9.8 * f
    lam_r = -(rate[0] - s.costate[0] * f[0]) / s.airspeed[0]
    h = hamiltonian(s.airspeed, s.weight, s.costate, lam_r, p)
    assert np.max(np.abs(h)) < 1e-9 * rate.mean()
