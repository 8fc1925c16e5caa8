"""The pointwise optimum: the quintic against paper eq. (10), its root against numpy.roots and
a bounded minimization, the closed-form quartic against the numeric root."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from scipy.optimize import minimize_scalar

from docopt_cli.cruise import (
    electric_optimal_airspeed,
    positive_root,
    quintic_coefficients,
)
from tests.problems import e430_kerosene_problem, e430_problem, efanx_problem
from tests.reference import cost_per_metre, params_from_problem


def paper_quintic(v, weight, jw, problem):
    """Paper eq. (10) transcribed as printed, with the two corrections of PAPER-NOTES.md:
    C_I = C_t / C_mu (not 2 C_t / C_mu) and S_fc -> g S_fc; kappa_f = e / g."""
    ac, c, m = problem.aircraft, problem.costs, problem.mission
    rho, S, beta, eta = m.air_density, ac.wing_area, ac.hybridization, ac.electrical_efficiency
    Ci, Cf = c.electricity, c.fuel  # kappa_i = 1 in SI
    c_mu, c_delta = (Ci + Cf) / 2, (Ci - Cf) / 2
    CI, CE = c.time / c_mu, c_delta / c_mu
    kappa_f = ac.fuel_heating_value / m.gravity
    jbar = (1 - CE) * kappa_f - jw / c_mu  # J_W in the paper is normalized by C_mu
    sfc = m.gravity * ac.tsfc
    return ((1 + CE) * beta * rho**2 * S**2 * ac.cd0 / eta * v**5
            + jbar * (1 - beta) * sfc * rho**2 * S**2 * ac.cd0 / 2 * v**4
            - CI * rho * S * v**2
            - 4 * (1 + CE) * beta * ac.cd2 * weight**2 / eta * v
            - 6 * jbar * (1 - beta) * sfc * ac.cd2 * weight**2)


def test_quintic_equals_paper_eq10_scaled():
    # Our coefficients are the paper's quintic times C_mu / (rho S).
    p = efanx_problem()
    c = p.costs
    scale = (c.electricity + c.fuel) / 2 / (p.mission.air_density * p.aircraft.wing_area)
    for w, jw, v in [(430000.0, 1e-3, 250.0), (400000.0, 0.0, 180.0), (420000.0, 0.02, 300.0)]:
        ours = np.polyval(quintic_coefficients(w, jw, p), v)
        assert ours == pytest.approx(scale * paper_quintic(v, w, jw, p), rel=1e-12)


def test_quintic_has_no_cube_term_and_descartes_signs():
    coeffs = quintic_coefficients(430000.0, 0.01, efanx_problem())
    assert coeffs[2] == 0.0
    assert coeffs[0] > 0 and coeffs[1] > 0 and all(coeffs[3:] < 0)


@pytest.mark.parametrize("make", [efanx_problem, e430_problem, e430_kerosene_problem])
@pytest.mark.parametrize("jw_fraction", [0.0, 0.3, 0.9])
def test_root_matches_numpy_roots_and_bounded_minimization(make, jw_fraction):
    p = make()
    w = p.mission.initial_weight
    jw = jw_fraction * p.costs.fuel * p.aircraft.fuel_heating_value / p.mission.gravity
    coeffs = quintic_coefficients(w, jw, p)
    v = positive_root(coeffs)
    # Reference 1: numpy's companion-matrix roots; exactly one positive real root.
    roots = np.roots(coeffs[np.nonzero(np.abs(coeffs) > 0)[0][0]:])
    real_pos = [r.real for r in roots if abs(r.imag) <= 1e-9 * abs(r) and r.real > 0]
    assert len(real_pos) == 1
    assert v == pytest.approx(real_pos[0], rel=1e-10)
    # Reference 2: bounded 1-D minimization of the cost per metre written from eq. (9).
    params = params_from_problem(p)
    res = minimize_scalar(lambda x: cost_per_metre(x, w, jw, params), bounds=(1.0, 2000.0),
                          method="bounded", options={"xatol": 1e-10})
    assert v == pytest.approx(res.x, rel=1e-6)


def test_closed_form_quartic_equals_numeric_root():
    p = e430_problem()
    weights = np.linspace(3000.0, 4600.0, 9)
    closed = electric_optimal_airspeed(weights, p)
    numeric = positive_root(quintic_coefficients(weights, 0.0, p))
    np.testing.assert_allclose(closed, numeric, rtol=1e-12)
    # No time cost: v^4 = -q, the minimum-drag airspeed (D'(v) = 0), a closed form of its own.
    p0 = dataclasses.replace(p, costs=dataclasses.replace(p.costs, time=0.0))
    ac, m = p.aircraft, p.mission
    v_md = (4 * ac.cd2 * m.initial_weight**2 / (ac.cd0 * (m.air_density * ac.wing_area) ** 2)) ** 0.25
    assert electric_optimal_airspeed(m.initial_weight, p0) == pytest.approx(v_md, rel=1e-12)


def test_closed_form_rejects_hybrid():
    with pytest.raises(ValueError, match="hybridization 1"):
        electric_optimal_airspeed(430000.0, efanx_problem())


def test_positive_root_rejects_bad_coefficients():
    with pytest.raises(ValueError, match="6 rows"):
        positive_root([1.0, 2.0])
    with pytest.raises(ValueError, match="signs"):
        positive_root([1.0, 1.0, 0.0, 1.0, -1.0, -1.0])
    with pytest.raises(ValueError, match="v\\^3"):
        positive_root([1.0, 1.0, 1.0, -1.0, -1.0, -1.0])
    with pytest.raises(ValueError, match="no positive root"):
        positive_root([0.0, 0.0, 0.0, -1.0, -1.0, -1.0])


def test_closed_form_is_precise_when_the_time_cost_is_small():
    # Cardano's sum cancels when the resolvent's P^3 dwarfs Q^2 (found by hypothesis: a
    # 684 kN all-electric aircraft at 1 USD/h); the closed form must still match the numeric
    # root of the quintic to rounding.
    p = e430_problem(initial_weight=683817.0)
    p = dataclasses.replace(p, aircraft=dataclasses.replace(p.aircraft, wing_area=309.0),
                            costs=dataclasses.replace(p.costs, time=1.0 / 3600))
    for w in (683817.0, 4600.0, 1e7):
        numeric = positive_root(quintic_coefficients(w, 0.0, p))
        assert electric_optimal_airspeed(w, p) == pytest.approx(numeric, rel=1e-13)
