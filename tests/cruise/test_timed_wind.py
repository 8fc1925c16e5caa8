"""A wind that changes in time as well as along the route (model.TimedWind, what a weather
file gives): the interpolation against its definition, and the solve against independent
references:

- an all-electric aircraft (constant weight, so the pointwise optimum depends on the wind met
  there only) in a wind that changes in time alone: the flight time and DOC are an ODE in
  distance, ``dt/dx = 1 / V_g``, ``dDOC/dx = min_v g(v; wind(t))``, integrated here by scipy's
  ``solve_ivp`` with scipy's bounded minimization at each evaluation (tests/reference_wind.py's
  cost per ground metre, none of the package's physics);
- a hybrid (E-Fan X) and the general model (E430 with a battery model): the solve is the fixed
  point of "solve in the wind met at the times flown": a frozen wind along distance, sampled
  independently at the solution's own times at 2,001 points, solved with the package's
  still-in-time solver, gives the same DOC and flight time.
"""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.optimize import minimize_scalar

from docopt_cli.config import SolveConfig, load_config
from docopt_cli.cruise import solve_cruise
from docopt_cli.cruise.integrate import fly_profile
from docopt_cli.model import TimedWind, Wind
from tests.problems import e430_problem, efanx_problem
from tests.reference import params_from_problem
from tests.reference_wind import cost_per_ground_metre, ground_speed, least_airspeed_with_headway

ROOT = Path(__file__).resolve().parents[2]


def with_wind(problem, wind):
    return dataclasses.replace(problem, mission=dataclasses.replace(problem.mission, wind=wind))


# ------------------------------------------------------------------------- interpolation


def test_timed_wind_interpolates_as_defined():
    rng = np.random.default_rng(3)
    d = np.sort(np.concatenate([[0.0, 3.0e5], rng.uniform(0, 3.0e5, 30)]))
    kink = float(d[12])
    t = np.array([0.0, 3600.0, 7200.0])
    # continuous, of degree <= 5 on each side of the kink (the quintic splines reproduce
    # such pieces), linear in time
    def left(x):
        return 1e-10 * (x / 1e3) ** 5 - 2e-2 * x / 1e3 + 4.0

    def head(x, k):
        right = left(kink) + 3e-2 * (x - kink) / 1e3 - 1e-4 * ((x - kink) / 1e3) ** 2
        return np.where(x <= kink, left(x), right) * (1.0 + k)

    def cross(x, k):
        return (2.0 - 1e-8 * (x / 1e3) ** 3) * (1.0 - 0.5 * k)

    hw = np.array([head(d, k) for k in range(3)])
    cw = np.array([cross(d, k) for k in range(3)])
    w = TimedWind(d, hw, cw, time=t, kinks=(kink,))
    assert w.timed and w.joints == (kink,) and not w.is_calm
    x = rng.uniform(-1e4, 3.1e5, 400)
    tt = rng.uniform(-600.0, 8000.0, 400)
    got_h, got_c = w.at(x, tt)
    xc = np.clip(x, 0.0, 3.0e5)
    k = np.clip(tt, 0.0, 7200.0) / 3600.0  # linear between the times, held beyond
    lo = np.minimum(np.floor(k), 1.0)
    f = k - lo
    want_h = (1 - f) * head(xc, lo) + f * head(xc, lo + 1)
    want_c = (1 - f) * cross(xc, lo) + f * cross(xc, lo + 1)
    np.testing.assert_allclose(got_h, want_h, rtol=0, atol=1e-9)
    np.testing.assert_allclose(got_c, want_c, rtol=0, atol=1e-9)
    # the integrators' scalar reading is the same, to the last bits
    scalar = np.array([w.at(float(a), float(b)) for a, b in zip(x, tt)])
    np.testing.assert_allclose(scalar[:, 0], got_h, rtol=1e-14, atol=1e-14)
    np.testing.assert_allclose(scalar[:, 1], got_c, rtol=1e-14, atol=1e-14)
    # the samples themselves, at the given times
    np.testing.assert_allclose(w.at(d, np.full(d.shape, 3600.0))[0], hw[1], atol=1e-12)


@pytest.mark.parametrize(("kwargs", "fragment"), [
    ({"distance": np.array([0.0, 1.0, 1.0])}, "distance must increase"),
    ({"time": np.array([10.0, 5.0])}, "time must increase"),
    ({"headwind": np.full((2, 3), math.nan)}, "headwind must be finite"),
    ({"crosswind": np.zeros((3, 2))}, "crosswind must be finite, of shape (2, 3)"),
    ({"kinks": (1.5,)}, "each kink must be one of the distances"),
    ({"kinks": (0.0,)}, "each kink must be one of the distances"),
])
def test_timed_wind_refuses_what_it_cannot_read(kwargs, fragment):
    base = dict(distance=np.array([0.0, 1.0, 2.0]), headwind=np.zeros((2, 3)),
                crosswind=np.zeros((2, 3)), time=np.array([0.0, 60.0]))
    with pytest.raises(ValueError, match=fragment.replace("(", r"\(").replace(")", r"\)")):
        TimedWind(**{**base, **kwargs})
    with pytest.raises(ValueError, match="needs the time"):
        TimedWind(**base).at(1.0)


# ----------------------------------------------------------------- the electric aircraft


def _pointwise_minimum(par, w, hw, cw):
    """``(min_v g, v*)`` by scipy's bounded Brent method."""
    def g(v):
        return cost_per_ground_metre(v, w, 0.0, hw, cw, par)
    low = least_airspeed_with_headway(hw, cw) * (1 + 1e-9) + 1e-9
    res = minimize_scalar(g, bounds=(low, 200.0), method="bounded",
                          options={"xatol": 1e-10})
    assert res.success
    return res.fun, res.x


def test_electric_aircraft_in_a_wind_that_changes_in_time_equals_an_ode_in_distance():
    p = e430_problem(distance=60e3)  # about half an hour at 36 m/s
    # a headwind dying and turning into a tailwind over the flight, with a steady crosswind;
    # uniform along the route (two distances)
    times = np.array([0.0, 600.0, 1500.0, 4000.0])
    head_t = np.array([9.0, 6.0, -4.0, -6.0])
    cross_t = np.array([3.0, 3.0, 2.0, 0.0])
    d = np.array([0.0, p.mission.distance])
    wind = TimedWind(d, np.repeat(head_t[:, None], 2, 1), np.repeat(cross_t[:, None], 2, 1),
                     time=times)
    s = solve_cruise(with_wind(p, wind))
    assert s.success, s.message
    par = params_from_problem(p)
    w = p.mission.initial_weight

    def rates(x, y):
        hw = float(np.interp(y[0], times, head_t))
        cw = float(np.interp(y[0], times, cross_t))
        g, v = _pointwise_minimum(par, w, hw, cw)
        return [1.0 / ground_speed(v, hw, cw), g]

    # the times' kinks (600 s, 1500 s) fall inside steps: a tight tolerance carries it
    ref = solve_ivp(rates, (0.0, p.mission.distance), [0.0, 0.0], method="DOP853",
                    rtol=1e-11, atol=1e-9)
    t_ref, doc_ref = ref.y[:, -1]
    assert s.flight_time == pytest.approx(t_ref, rel=1e-8)  # 2e-9 measured
    assert s.doc_usd == pytest.approx(doc_ref, rel=1e-8)
    # the profile's wind is the wind at the time the aircraft is at each point
    np.testing.assert_allclose(s.headwind, np.interp(s.time, times, head_t), atol=1e-12)
    np.testing.assert_allclose(s.crosswind, np.interp(s.time, times, cross_t), atol=1e-12)
    # and the flight meets the change: the headwind at departure, the tailwind at arrival
    assert s.headwind[0] == pytest.approx(9.0) and s.headwind[-1] < -4.0


# ------------------------------------------------------- the fixed point, hybrid and general


def _route_wind(length):
    """A wind along a route of ``length`` [m] that changes in time: head and cross components
    at 41 distances for three times, and its exact definition."""
    def head(x, t):
        return 15.0 * np.cos(x / length * 2.5) * (1.0 - t / 5400.0) - 5.0 * t / 5400.0

    def cross(x, t):
        return 6.0 * np.sin(x / length * 3.0 + t / 3000.0)

    d = np.linspace(0.0, length, 41)
    times = np.array([0.0, 2700.0, 5400.0])
    # (cross: linear in time only between the times; the table is what the solve flies)
    return TimedWind(d, np.array([head(d, t) for t in times]),
                     np.array([cross(d, t) for t in times]), time=times)


def _frozen(wind, solution, n=2001):
    """The timed wind as met at the solution's times: a wind along distance, 2,001 samples
    linear between them, sampled at the times interpolated from the solution's profile."""
    x = np.linspace(0.0, solution.distance[-1], n)
    t = np.interp(x, solution.distance, solution.time)
    head, cross = wind.at(x, t)
    return Wind(x, head, cross)


@pytest.mark.parametrize("make", [
    pytest.param(lambda: efanx_problem(0.7364, distance=350e3, altitude=5000.0), id="efanx"),
    pytest.param(lambda: load_config(ROOT / "configs" / "e430-battery.yaml",
                                     SolveConfig).problem(), id="e430-battery"),
])
def test_timed_wind_solve_is_the_fixed_point_of_the_wind_met(make):
    p = make()
    wind = _route_wind(p.mission.distance)
    s = solve_cruise(with_wind(p, wind))
    assert s.success, s.message
    frozen = solve_cruise(with_wind(p, _frozen(wind, s)))
    assert frozen.success, frozen.message
    # (the frozen wind's linear interpolation between its samples: 3e-8 measured)
    assert frozen.doc_usd == pytest.approx(s.doc_usd, rel=1e-7)
    assert frozen.flight_time == pytest.approx(s.flight_time, rel=1e-7)
    np.testing.assert_allclose(frozen.airspeed, s.airspeed, rtol=1e-5)
    # the wind in the profile is the wind at each point's time
    head, cross = wind.at(s.distance, s.time)
    np.testing.assert_allclose(s.headwind, head, atol=1e-12)
    np.testing.assert_allclose(s.crosswind, cross, atol=1e-12)
    # flying the optimum's own airspeeds through the timed wind costs what the solve says
    flown = fly_profile(with_wind(p, wind), s.distance, s.airspeed, steps=2048)
    assert flown is not None
    assert flown["doc_usd"] == pytest.approx(s.doc_usd, rel=5e-6)  # 1e-6 measured
    assert flown["flight_time"] == pytest.approx(s.flight_time, rel=5e-6)
