"""The DOC rates (paper eq. 9) and the price of a newton of fuel, against the integrand written
out with its units, and hand-worked numbers."""

from __future__ import annotations

import numpy as np
import pytest

from docopt_cli.cost import doc_rates, fuel_weight_price

KWH = 3.6e6  # J


def test_fuel_weight_price_by_hand():
    # Paper Section V-A: kerosene at 0.115 USD/kWh and 11.94 kWh/kg costs 1.3731 USD/kg; with
    # g = 9.8 m/s^2 (the paper's) a newton of it is 1 / 9.8 kg, so 0.140112 USD/N.
    assert fuel_weight_price(0.115 / KWH, 11.94 * KWH, 9.8) == pytest.approx(0.1401122, rel=1e-6)


def test_fuel_weight_price_is_price_per_kilogram_over_g():
    # USD/J * J/kg = USD/kg; one newton of fuel weighs 1/g kg. Random prices, fuels, gravities.
    rng = np.random.default_rng(3)
    price = rng.uniform(0.01, 0.5, 200) / KWH
    heating = rng.uniform(10.0, 40.0, 200) * KWH
    g = rng.uniform(9.78, 9.83, 200)
    per_kg = price * heating
    np.testing.assert_allclose(fuel_weight_price(price, heating, g), per_kg * (1.0 / g),
                               rtol=1e-14)


def test_doc_rates_by_hand():
    # 1800 USD/h of block time; 1 MW from the battery at 0.06 USD/kWh is 60 USD/h; a weight rate
    # of 3.7485 N/s of kerosene (0.3825 kg/s at g = 9.8) at 0.115 USD/kWh and 11.94 kWh/kg is
    # 0.3825 * 1.3731 = 0.525211 USD/s. All worked by hand.
    rt, re, rf = doc_rates(0.5, 0.06 / KWH, 0.115 / KWH, 1e6, 3.7485, 11.94 * KWH, 9.8)
    assert rt == 0.5
    assert re == pytest.approx(60.0 / 3600.0, rel=1e-12)
    assert rf == pytest.approx(0.3825 * 1.3731, rel=1e-9)


def test_doc_rates_are_the_integrand_of_eq9():
    # C_t + C_i U i + C_f kappa_f f with kappa_f = e / g (USD/s), on random arrays: the time term
    # is C_t at every point, the energy terms are price times power.
    rng = np.random.default_rng(5)
    n = 100
    time_cost = 0.37
    c_e, c_f = 0.08 / KWH, 0.12 / KWH
    power = rng.uniform(0.0, 5e6, n)  # W
    f = rng.uniform(0.0, 10.0, n)  # N/s
    e, g = 11.94 * KWH, 9.80665
    rt, re, rf = doc_rates(time_cost, c_e, c_f, power, f, e, g)
    assert np.shape(rt) == (n,) and np.all(rt == time_cost)
    np.testing.assert_allclose(re, c_e * power, rtol=1e-15)
    fuel_power = f / g * e  # kg/s times J/kg
    np.testing.assert_allclose(rf, c_f * fuel_power, rtol=1e-14)
