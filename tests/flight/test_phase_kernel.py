"""The compiled phase search (docopt_cli/flight/_phase_numba.py) against the numpy one it
transcribes: the same points and the same floats, layer by layer on random aircraft (climb and
descent; the Korn rise; a resistive pack; a crosswind; no power bound; a rate limit; warm starts
that hold and warm starts that fall back), and whole flights of the shipped configs equal to the
last digit. Without numba there is nothing to compare (the numpy search is the only one)."""

from __future__ import annotations

import dataclasses
import sys

import numpy as np
import pytest

from docopt_cli.battery import Battery, Table
from docopt_cli.flight import FlightPlan, Hover, solve_flight, vertical
from docopt_cli.flight.vertical import MIN_VERTICAL_RATE, Prices, _Layers, _search
from docopt_cli.model import WaveDrag
from tests.flight.test_whole import EFANX_CLIMB, e430, efanx, taxi

pytest.importorskip("numba")


@pytest.fixture(scope="module", autouse=True)
def _loaded():
    """The compiled search loaded for these tests, and unloaded after them (so that "auto"
    runs the numpy search in the other tests of the process, as it does in a CLI call)."""
    before = list(vertical._LOADED)
    assert vertical.load_phase_kernel()
    yield
    vertical._LOADED[:] = before


def _both(layers, warm=None, monkeypatch=None):
    """The search's ``(v, u, phi)`` by numpy and compiled."""
    out = []
    for mode in ("numpy", "compiled"):
        monkeypatch.setattr(vertical, "PHASE_KERNEL", mode)
        out.append(_search(layers, warm))
    return out


def _equal_searches(layers, monkeypatch, warm=None):
    """The numpy search's ``(v, u, phi)``, after checking the compiled one's equal to it."""
    ours, compiled = _both(layers, warm, monkeypatch=monkeypatch)
    for a, b in zip(ours, compiled):
        assert np.array_equal(a, b, equal_nan=True)
    return ours


def _random_layers(rng, climb):
    make = [efanx, e430, taxi][rng.integers(3)]
    base = make()
    ac = base.aircraft
    changes = dict(cd0=ac.cd0 * rng.uniform(0.7, 1.4), cd2=ac.cd2 * rng.uniform(0.7, 1.4))
    if rng.random() < 0.4:
        changes["wave_drag"] = WaveDrag(rng.uniform(0.0, 0.5), rng.uniform(0.08, 0.14),
                                        rng.uniform(0.87, 0.95))
    if rng.random() < 0.4:
        volts = ac.battery_voltage
        changes["battery"] = Battery(Table.constant(volts), Table.constant(
            rng.uniform(0.0, 0.05) * volts * volts / max(ac.max_power or 1e6, 1e5)),
            ac.battery_charge_capacity)
    if rng.random() < 0.3:
        changes["max_power"] = None
    if rng.random() < 0.3:
        changes["max_climb_rate" if climb else "max_descent_rate"] = None
    problem = dataclasses.replace(base, aircraft=dataclasses.replace(ac, **changes))
    top = base.mission.altitude
    n = int(rng.integers(8, 30))
    mid = np.sort(rng.uniform(0.0, top, n))
    w = base.mission.initial_weight * (1 - np.linspace(0, 0.02, n))
    q = base.mission.initial_charge * (1 - np.linspace(0, 0.1, n))
    prices = Prices(weight=rng.uniform(0, 3e-4) * (ac.hybridization < 1),
                    charge=-rng.uniform(0, 2e-5), metre=rng.uniform(2e-4, 2e-2) *
                    (base.mission.initial_weight / 430000.0) ** 0.5)
    wind = (rng.uniform(-10, 10), rng.uniform(-8, 8) if rng.random() < 0.5 else 0.0)
    return _Layers(problem, climb, mid if climb else mid[::-1], w, q, prices,
                   MIN_VERTICAL_RATE * rng.uniform(0.5, 2.0), wind)


@pytest.mark.parametrize("seed", range(24))
def test_the_compiled_search_finds_numpys_points_float_for_float(seed, monkeypatch):
    rng = np.random.default_rng(seed)
    layers = _random_layers(rng, climb=bool(seed % 2))
    cold_np = _equal_searches(layers, monkeypatch)
    # warm starts: one near the optimum (the window holds), one far (it falls back to cold)
    for shift in (1e-4, 0.2):
        v = np.clip(cold_np[0] * (1 + shift), layers.v_lo.ravel(), layers.v_hi.ravel())
        warm = (v, np.clip(cold_np[1] + shift, 0.0, 1.0))
        _equal_searches(layers, monkeypatch, warm)


def test_a_layer_without_an_admissible_point_is_inf_in_both(monkeypatch):
    """A climb at more than the power allows at the least rate: each search's best is inf in the
    top layers (the verdict's input), at the same layers."""
    weak = dataclasses.replace(efanx(), aircraft=dataclasses.replace(EFANX_CLIMB,
                                                                      max_power=4e6))
    mid = np.linspace(100.0, 11900.0, 60)
    layers = _Layers(weak, True, mid, np.full(60, 430000.0), np.full(60, 1.5e6),
                     Prices(2.4e-4, 0.0, 6.5e-3), MIN_VERTICAL_RATE, (0.0, 0.0))
    best = _equal_searches(layers, monkeypatch)[2]
    assert np.isinf(best).any() and np.isfinite(best).any()


@pytest.mark.parametrize(("make", "hover"), [(efanx, None), (e430, None),
                                             (taxi, Hover(30.0, 45.0, 15.0))])
def test_a_whole_flight_is_the_same_to_the_last_digit(make, hover, monkeypatch):
    problem = make()
    plan = FlightPlan(0.0, 0.0, hover)
    flights = []
    for mode in ("numpy", "compiled"):
        monkeypatch.setattr(vertical, "PHASE_KERNEL", mode)
        flights.append(solve_flight(problem, plan))
    a, b = flights
    assert a.doc_usd == b.doc_usd and a.phases == b.phases and a.rounds == b.rounds
    for name in ("airspeed", "vertical_speed", "weight", "charge", "doc", "active_limit"):
        assert np.array_equal(getattr(a, name), getattr(b, name)), name


def test_auto_uses_the_compiled_search_once_loaded_and_numpy_before(monkeypatch):
    monkeypatch.setattr(vertical, "PHASE_KERNEL", "auto")
    assert vertical.phase_kernel() is sys.modules["docopt_cli.flight._phase_numba"]
    monkeypatch.setattr(vertical, "_LOADED", [])
    assert vertical.phase_kernel() is None  # not loaded: numpy, no numba import
    monkeypatch.setattr(vertical, "PHASE_KERNEL", "numpy")
    assert not vertical.load_phase_kernel()


def test_an_unknown_kernel_setting_is_refused(monkeypatch):
    monkeypatch.setattr(vertical, "PHASE_KERNEL", "fortran")
    with pytest.raises(ValueError, match="unknown PHASE_KERNEL 'fortran'"):
        vertical.phase_kernel()


def test_a_kernel_that_fails_to_compile_leaves_the_numpy_search(monkeypatch):
    """An accelerator only: where numba cannot compile the search, load_phase_kernel says so
    and "auto" keeps numpy (the flight is flown, with the same results)."""
    def broken(kernel):
        raise RuntimeError("numba: cannot compile")

    monkeypatch.setattr(vertical, "_LOADED", [])
    monkeypatch.setattr(vertical, "_warm_up", broken)
    monkeypatch.setattr(vertical, "PHASE_KERNEL", "auto")
    assert not vertical.load_phase_kernel()
    assert vertical.phase_kernel() is None


@pytest.mark.parametrize("climb", [True, False])
def test_the_cases_random_aircraft_seldom_meet_are_the_same_too(climb, monkeypatch):
    """Cases the random layers reach seldom or never, each checked to be reached: the E-Fan X
    with a Korn rise active in the descent as in the climb (the drag above the polar's); a
    climb without any power bound (no max_power, a lossless fuel-only aircraft); a constant
    crosswind whose square a float's ** would round differently from cw * cw (the review's
    20.348612693863807, for which x ** 2 != x * x)."""
    wavy = dataclasses.replace(EFANX_CLIMB, wave_drag=WaveDrag(0.4, 0.14, 0.95))
    mid = np.linspace(100.0, 9900.0, 25)
    prices = Prices(2.4e-4, 0.0, 6.5e-3)
    layers = _Layers(dataclasses.replace(efanx(), aircraft=wavy), climb,
                     mid if climb else mid[::-1], np.full(25, 430000.0), np.full(25, 1.5e6),
                     prices, MIN_VERTICAL_RATE, (0.0, 0.0))
    v, u, _ = _equal_searches(layers, monkeypatch)
    at = (v.reshape(-1, 1, 1), u.reshape(-1, 1, 1))
    korn = layers.cost(*at, detail=True)["thrust"]
    layers.korn = None  # the same points on the polar alone
    assert np.any(korn > layers.cost(*at, detail=True)["thrust"] * (1 + 1e-6))
    thermal = dataclasses.replace(EFANX_CLIMB, max_power=None, hybridization=0.0)
    layers = _Layers(dataclasses.replace(efanx(), aircraft=thermal), climb,
                     mid if climb else mid[::-1], np.full(25, 430000.0), np.full(25, 1.5e6),
                     prices, MIN_VERTICAL_RATE, (3.0, 20.348612693863807))
    assert not np.isfinite(layers.pb).any()  # no power bound at all
    _equal_searches(layers, monkeypatch)


def test_a_warm_start_of_the_wrong_length_is_refused_before_the_compiled_search(monkeypatch):
    """numba does not check bounds: a warm start of another phase's layer count would be read
    past its end, so it is refused, naming what it needs."""
    mid = np.linspace(100.0, 7900.0, 12)
    layers = _Layers(efanx(), True, mid, np.full(12, 430000.0), np.full(12, 1.5e6),
                     Prices(2.4e-4, 0.0, 6.5e-3), MIN_VERTICAL_RATE, (0.0, 0.0))
    monkeypatch.setattr(vertical, "PHASE_KERNEL", "compiled")
    with pytest.raises(ValueError, match="a warm start needs one airspeed and one fraction a "
                                         "layer"):
        _search(layers, (np.full(11, 150.0), np.full(11, 0.5)))
