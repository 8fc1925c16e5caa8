"""Gaps before the sixth audit in the public API's argument checks (mutants planted by hand,
each survived the suite): the bounds are the config models' (docopt_cli/checks.py: "bounds of
the config's"; VtolConfig's figure of merit in (0, 1], the climb and descent rates up to
100 m/s, a city's heights >= 0), checked on both sides of each edge."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from docopt_cli import checks
from docopt_cli.model import Vtol
from docopt_cli.planning.cities import City
from tests.flight.test_whole import TAXI, taxi

R = dataclasses.replace


def test_a_figure_of_merit_is_at_most_one_and_a_disk_area_at_most_1e4():
    checks.check_aircraft(R(TAXI, vtol=Vtol(39.6, 1.0)))  # an ideal rotor: allowed
    checks.check_aircraft(R(TAXI, vtol=Vtol(1e4, 0.7)))
    with pytest.raises(ValueError, match=r"aircraft\.vtol\.figure_of_merit must be <= 1"):
        checks.check_aircraft(R(TAXI, vtol=Vtol(39.6, 1.01)))
    with pytest.raises(ValueError, match=r"aircraft\.vtol\.disk_area must be <= 10000"):
        checks.check_aircraft(R(TAXI, vtol=Vtol(1.01e4, 0.7)))


@pytest.mark.parametrize("field", ["max_climb_rate", "max_descent_rate"])
def test_the_climb_and_descent_rates_are_at_most_100_m_per_s(field):
    checks.check_aircraft(R(TAXI, **{field: 100.0}))
    with pytest.raises(ValueError, match=rf"aircraft\.{field} must be <= 100, not 100\.5"):
        checks.check_aircraft(R(TAXI, **{field: 100.5}))
    with pytest.raises(ValueError, match=rf"aircraft\.{field} must be > 0"):
        checks.check_aircraft(R(TAXI, **{field: 0.0}))


def test_a_polar_without_induced_drag_is_allowed_and_a_negative_one_is_not():
    # AircraftConfig: cd2 >= 0 (the paper's polar with no induced drag is a model, if odd)
    checks.check_aircraft(R(TAXI, cd2=0.0))
    with pytest.raises(ValueError, match=r"aircraft\.cd2 must be >= 0"):
        checks.check_aircraft(R(TAXI, cd2=-1e-6))


def test_a_fuel_reserve_is_never_negative():
    m = taxi().mission
    checks.check_mission(R(m, fuel_reserve=0.0))
    with pytest.raises(ValueError, match=r"mission\.fuel_reserve must be >= 0"):
        checks.check_mission(R(m, fuel_reserve=-1.0))


def test_a_city_of_ground_level_cylinders_is_allowed_and_one_below_ground_is_not():
    # "heights >= 0, radii > 0"
    one = np.array([1.0])
    checks.check_city(City(one, one, one, np.array([0.0])))
    with pytest.raises(ValueError, match=r"city\.height must be >= 0"):
        checks.check_city(City(one, one, one, np.array([-0.1])))
    with pytest.raises(ValueError, match=r"city\.radius must be > 0"):
        checks.check_city(City(one, one, np.array([0.0]), one))


def test_bounds_are_strict_or_not_as_they_say():
    assert checks.number(1e-300, "x", gt=0) == 1e-300
    with pytest.raises(ValueError, match="x must be > 0, not 0"):
        checks.number(0.0, "x", gt=0)
    assert checks.number(0.0, "x", ge=0) == 0.0
    assert checks.number(1.0, "x", le=1) == 1.0
    with pytest.raises(ValueError, match="x must be < 1, not 1"):
        checks.number(1.0, "x", lt=1)
    assert checks.integer(2, "steps", ge=2) == 2
    assert checks.integer(5, "n", le=5) == 5
    with pytest.raises(ValueError, match="steps must be >= 2, not 1"):
        checks.integer(1, "steps", ge=2)
    with pytest.raises(ValueError, match="n must be <= 5, not 6"):
        checks.integer(6, "n", le=5)
