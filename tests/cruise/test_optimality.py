"""The pointwise optimum: the quintic against paper eq. (10), its root against numpy.roots and
a bounded minimization, the closed-form quartic against the numeric root."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from scipy.optimize import minimize_scalar

from docopt_cli.cruise import (
    electric_optimal_airspeed,
    optimality,
    positive_root,
    quintic_coefficients,
)
from docopt_cli.model import Aircraft, Costs, CruiseMission, CruiseProblem
from tests.problems import KWH, e430_kerosene_problem, e430_problem, efanx_problem
from tests.reference import cost_per_metre, params_from_problem


def paper_quintic(v, weight, jw, problem):
    """Paper eq. (10) transcribed as printed, with the two corrections of docs/paper-notes.md:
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
    rho_s = m.air_density * ac.wing_area
    v_md = (4 * ac.cd2 * m.initial_weight**2 / (ac.cd0 * rho_s**2)) ** 0.25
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


# --------------------------------------------------------------------------- the pointwise seam


def random_problem(rng):
    """A plausible aircraft, prices and mission (the ranges of test_properties.py): wing
    loading 300-6000 N/m^2, block-hour costs of 1-5000 USD/h, energy at 0.01-0.5 USD/kWh; the
    hybridization is 0, 1 or in between."""
    beta = rng.choice([0.0, 1.0, rng.uniform(0.0, 1.0)])
    area = rng.uniform(5.0, 400.0)
    ac = Aircraft(name="random", wing_area=area, cd0=rng.uniform(0.012, 0.06),
                  cd2=rng.uniform(0.01, 0.1), tsfc=rng.uniform(0.5e-5, 3e-5),
                  battery_voltage=rng.uniform(50.0, 5000.0), battery_capacity=1e12,
                  electrical_efficiency=rng.uniform(0.5, 1.0), hybridization=beta,
                  fuel_heating_value=rng.uniform(10.0, 13.0) * KWH)
    costs = Costs(time=rng.uniform(1.0, 5000.0) / 3600, electricity=rng.uniform(0.01, 0.5) / KWH,
                  fuel=rng.uniform(0.01, 0.5) / KWH)
    mission = CruiseMission(distance=100e3, air_density=rng.uniform(0.3, 1.25),
                            initial_weight=rng.uniform(300.0, 6000.0) * area,
                            initial_charge=1e12, gravity=rng.uniform(9.78, 9.83))
    return CruiseProblem(ac, costs, mission)


def cost_per_metre_written_out(v, w, jw, problem):
    """g(v) = C_t / v + a D + (c_w - J_W) s D / v [USD/m] with a = C_i beta / eta,
    s = g S_fc (1 - beta), c_w = C_f e / g and D from the drag polar (paper eqs. 4-9, the g of
    docs/paper-notes.md), from the problem's attributes only."""
    ac, c, m = problem.aircraft, problem.costs, problem.mission
    rho_s = m.air_density * ac.wing_area
    d = 0.5 * ac.cd0 * rho_s * v * v + 2.0 * ac.cd2 * w * w / (rho_s * v * v)
    a = c.electricity * ac.hybridization / ac.electrical_efficiency
    s = m.gravity * ac.tsfc * (1.0 - ac.hybridization)
    c_w = c.fuel * ac.fuel_heating_value / m.gravity
    return c.time / v + a * d + (c_w - jw) * s * d / v


def minimum_drag_airspeed(w, problem):
    """(2 W / (rho S))^(1/2) (C_D2 / C_D0)^(1/4): where parasite and induced drag are equal."""
    ac, m = problem.aircraft, problem.mission
    return (2.0 * w / (m.air_density * ac.wing_area)) ** 0.5 * (ac.cd2 / ac.cd0) ** 0.25


def random_points(rng, n):
    """n (problem, weight, costate, guess) with the costate between minus half the fuel price
    per newton (a fuel floor makes it negative) and 0.95 of it."""
    for _ in range(n):
        p = random_problem(rng)
        w = p.mission.initial_weight * rng.uniform(0.5, 1.0)
        c_w = p.costs.fuel * p.aircraft.fuel_heating_value / p.mission.gravity
        jw = rng.uniform(-0.5, 0.95) * c_w
        guess = minimum_drag_airspeed(w, p) * rng.uniform(0.3, 5.0)
        yield p, w, jw, guess


def test_optimal_airspeed_minimizes_the_cost_per_metre():
    # The solver's pointwise optimum (the quintic's root, or the closed-form quartic at
    # hybridization 1) against scipy's bounded Brent minimization of g written out above.
    rng = np.random.default_rng(20261215)
    for p, w, jw, guess in random_points(rng, 300):
        k = optimality._constants(p)
        v = optimality.optimal_airspeed(k, w, jw, guess)
        v_md = minimum_drag_airspeed(w, p)
        res = minimize_scalar(lambda x: cost_per_metre_written_out(x, w, jw, p),
                              bounds=(0.1 * v_md, 50.0 * v_md), method="bounded",
                              options={"xatol": 1e-12 * v_md})
        assert 0.1 * v_md < res.x < 50.0 * v_md  # an interior minimum
        assert v == pytest.approx(res.x, rel=1e-6), (p, w, jw)
        # No airspeed is cheaper than the solver's (to rounding of g).
        g_v = cost_per_metre_written_out(v, w, jw, p)
        assert g_v <= res.fun * (1 + 1e-14)
        for x in (v * (1 - 1e-6), v * (1 + 1e-6)):
            assert g_v <= cost_per_metre_written_out(x, w, jw, p) * (1 + 1e-15)


def test_cost_slope_is_the_derivative_of_the_cost_per_metre():
    # Central difference of g written out above, at airspeeds from 0.3 to 3 times the
    # minimum-drag airspeed; its truncation and rounding errors are below 1e-9 of g / v.
    rng = np.random.default_rng(99)
    for p, w, jw, _ in random_points(rng, 300):
        k = optimality._constants(p)
        v = minimum_drag_airspeed(w, p) * rng.uniform(0.3, 3.0)
        h = 1e-5 * v
        fd = (cost_per_metre_written_out(v + h, w, jw, p)
              - cost_per_metre_written_out(v - h, w, jw, p)) / (2 * h)
        scale = cost_per_metre_written_out(v, w, jw, p) / v
        assert abs(optimality.cost_slope(k, w, jw, v) - fd) <= 1e-7 * scale, (p, w, jw, v)


def test_closed_form_with_a_time_cost_too_small_to_square():
    # Found by the CLI property test: with p ~ 1e-170 the resolvent's p^2 / 8 underflows and
    # Cardano's m is 0, which once divided by zero. v^4 + p v + q = 0 then has the root
    # (-q)^(1/4) to within |p| / (-q)^(3/4) relative (a first-order expansion in p).
    import warnings

    from docopt_cli.cruise.optimality import _quartic_root

    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert _quartic_root(-1e-170, -16.0) == pytest.approx(2.0, rel=1e-15)
        v = _quartic_root(-1.0, np.array([-16.0, -1e-300]))
    # v^4 + p v + q = 0 checked directly, and the tiny-q root is 1 (v^3 = -p).
    assert v[0] ** 4 - v[0] - 16.0 == pytest.approx(0.0, abs=1e-12)
    assert v[1] == pytest.approx(1.0, rel=1e-15)
