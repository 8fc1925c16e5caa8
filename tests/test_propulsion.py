"""Battery current, fuel flow and charge capacity (paper eqs. 1-5), against the power balance
and the units they stand for, with the g of docs/paper-notes.md in the fuel flow."""

from __future__ import annotations

import numpy as np
import pytest

from docopt_cli.propulsion import battery_current, charge_capacity, fuel_weight_rate

KWH = 3.6e6  # J


def test_battery_current_is_the_power_balance():
    # Paper eq. 4: the battery supplies U i; a share eta of it becomes the electric share beta of
    # the propulsive power D v. Random drags, airspeeds, hybridizations, efficiencies, voltages.
    rng = np.random.default_rng(13)
    n = 500
    d = rng.uniform(100.0, 1e5, n)
    v = rng.uniform(20.0, 300.0, n)
    beta = rng.uniform(0.0, 1.0, n)
    eta = rng.uniform(0.5, 1.0, n)
    u = rng.uniform(50.0, 5000.0, n)
    i = battery_current(d, v, beta, eta, u)
    np.testing.assert_allclose(eta * u * i, beta * d * v, rtol=1e-14)


def test_battery_current_by_hand():
    # E430 (paper Table III): 300 N at 36 m/s, all-electric, eta 0.7, 133.2 V:
    # 10,800 W / 0.7 / 133.2 V = 115.830 A, worked by hand.
    assert battery_current(300.0, 36.0, 1.0, 0.7, 133.2) == pytest.approx(115.830, rel=1e-5)
    assert battery_current(300.0, 36.0, 0.0, 0.7, 133.2) == 0.0  # no electric thrust


def test_fuel_weight_rate_has_g():
    # Paper eq. 5 with S_fc in kg/(N s): the engines' thrust (1 - beta) D burns a mass flow
    # S_fc (1 - beta) D [kg/s], which lowers the weight at g times that [N/s] (docs/paper-notes.md
    # section 2: the printed equation drops g). E-Fan X (paper Table I): 20 kN of drag,
    # S_fc = 2.55e-5, beta = 0.25: 0.3825 kg/s, so 3.7485 N/s at g = 9.8. By hand.
    assert fuel_weight_rate(20000.0, 2.55e-5, 0.25, 9.8) == pytest.approx(3.7485, rel=1e-12)
    rng = np.random.default_rng(17)
    d = rng.uniform(100.0, 1e5, 300)
    tsfc = rng.uniform(0.5e-5, 3e-5, 300)
    beta = rng.uniform(0.0, 1.0, 300)
    g = rng.uniform(9.78, 9.83, 300)
    mass_flow = tsfc * ((1.0 - beta) * d)  # kg/s of fuel
    np.testing.assert_allclose(fuel_weight_rate(d, tsfc, beta, g), mass_flow * g, rtol=1e-14)
    assert fuel_weight_rate(20000.0, 2.55e-5, 1.0, 9.8) == 0.0  # all-electric burns nothing


def test_charge_capacity_by_hand():
    # E-Fan X (paper Table I): 1,560 kWh at 3,000 V is 1,872,000 C, i.e. 520 Ah (docs/errors.md's
    # "520.0 Ah at 3000 V"); E430 (Table III): 13.32 kWh at 133.2 V is 360,000 C = 100 Ah.
    assert charge_capacity(1560 * KWH, 3000.0) == pytest.approx(1.872e6, rel=1e-14)
    assert charge_capacity(1560 * KWH, 3000.0) / 3600.0 == pytest.approx(520.0, rel=1e-14)
    assert charge_capacity(13.32 * KWH, 133.2) / 3600.0 == pytest.approx(100.0, rel=1e-14)
