"""The drag polar's two forms and the stall speed, each against an independent form: the same
drag written as A v^2 + K W^2 / v^2, and the lift coefficient at the stall speed."""

from __future__ import annotations

import numpy as np
import pytest

from docopt_cli.aerodynamics import drag, drag_factors, lift_coefficient, stall_speed


def random_airframes(rng, n):
    """Plausible ranges: light aircraft to transports, sea level to the stratosphere."""
    return dict(
        airspeed=rng.uniform(20.0, 300.0, n),
        weight=rng.uniform(3e3, 6e5, n),
        air_density=rng.uniform(0.2, 1.3, n),
        wing_area=rng.uniform(8.0, 400.0, n),
        cd0=rng.uniform(0.01, 0.06, n),
        cd2=rng.uniform(0.005, 0.1, n),
    )


def test_drag_factors_give_the_same_drag():
    # drag_factors' (A, K) must rebuild drag(): D = A v^2 + K W^2 / v^2 (paper eq. 8). The
    # solver's optimum uses (A, K) and its DOC rates use drag(): they must agree.
    rng = np.random.default_rng(20261215)
    x = random_airframes(rng, 1000)
    a, k = drag_factors(x["air_density"], x["wing_area"], x["cd0"], x["cd2"])
    v, w = x["airspeed"], x["weight"]
    np.testing.assert_allclose(a * v**2 + k * w**2 / v**2,
                               drag(v, w, x["air_density"], x["wing_area"], x["cd0"], x["cd2"]),
                               rtol=1e-13)


def test_drag_equals_the_drag_polar_written_out():
    # C_D = C_D0 + C_D2 C_L^2 with C_L = 2 W / (rho S v^2), D = C_D rho v^2 S / 2 (paper
    # eqs. 6-8), written here with the dynamic pressure.
    rng = np.random.default_rng(7)
    x = random_airframes(rng, 1000)
    v, w, rho, s = x["airspeed"], x["weight"], x["air_density"], x["wing_area"]
    q = 0.5 * rho * v**2
    cl = w / (q * s)
    expected = q * s * (x["cd0"] + x["cd2"] * cl**2)
    np.testing.assert_allclose(drag(v, w, rho, s, x["cd0"], x["cd2"]), expected, rtol=1e-13)
    np.testing.assert_allclose(lift_coefficient(v, w, rho, s), cl, rtol=1e-14)


def test_drag_factors_by_hand():
    # E-Fan X at 0.4135 kg/m^3 (paper Tables I-II): A = 0.028 * 0.4135 * 77.3 / 2 and
    # K = 2 * 0.026 / (0.4135 * 77.3), worked by hand: 0.44749 kg/m and 1.62685e-3 m/kg.
    a, k = drag_factors(0.4135, 77.3, 0.028, 0.026)
    assert a == pytest.approx(0.4474897, rel=1e-6)
    assert k == pytest.approx(1.626853e-3, rel=1e-6)


def test_lift_coefficient_at_the_stall_speed_is_cl_max():
    # Level flight at the stall speed needs exactly C_Lmax (paper eq. 6): L = W = q S C_Lmax.
    rng = np.random.default_rng(11)
    x = random_airframes(rng, 1000)
    cl_max = rng.uniform(0.8, 2.5, 1000)
    v_s = stall_speed(x["weight"], x["air_density"], x["wing_area"], cl_max)
    np.testing.assert_allclose(lift_coefficient(v_s, x["weight"], x["air_density"],
                                                x["wing_area"]), cl_max, rtol=1e-13)
    # And the lift there, 1/2 rho v^2 S C_Lmax, is the weight.
    np.testing.assert_allclose(0.5 * x["air_density"] * v_s**2 * x["wing_area"] * cl_max,
                               x["weight"], rtol=1e-13)


def test_stall_speed_by_hand():
    # E430 (paper Table III) at 4600 N, 1.2 kg/m^3, 11.37 m^2 with C_Lmax = 1.5:
    # sqrt(2 * 4600 / (1.2 * 11.37 * 1.5)) = sqrt(449.526) = 21.2020 m/s, worked by hand.
    assert stall_speed(4600.0, 1.2, 11.37, 1.5) == pytest.approx(21.2020, rel=1e-5)
