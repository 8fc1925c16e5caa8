"""Gaps before the sixth audit in the public API's argument checks (mutants planted by hand,
each survived the suite): the bounds are the config models' (docopt_cli/checks.py: "bounds of
the config's"; VtolConfig's figure of merit in (0, 1], the climb and descent rates up to
100 m/s, a city's heights >= 0), checked on both sides of each edge."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from docopt_cli import checks
from docopt_cli.battery import (
    Battery,
    Table,
    charge_capacity_from_energy,
    current_partials,
    discharge_current,
    power_limit,
)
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


# --- the general battery (docopt_cli/battery.py), by hand --------------------------------------

def test_a_table_beyond_its_ends_never_falls_below_a_tenth_of_the_end_value():
    # "beyond [0, 1] the end pieces go on ..., but never below a tenth of the end value"
    t = Table((0.0, 1.0), (100.0, 200.0))
    assert t.at(-0.5) == (50.0, 100.0)  # the end piece, 100 + 100 * (-0.5)
    assert t.at(-2.0) == (10.0, 0.0)  # 100 - 200 = -100: held at 10
    assert t.at(-0.95) == (10.0, 0.0)  # 5, under a tenth of 100: held at 10 too
    assert t.at(1.5) == (250.0, 100.0)


def test_a_tables_mean_is_the_trapezoid_of_its_pieces():
    # (125 * 0.5 + 155 * 0.5) = 140 V, so 14 kWh is 14 kWh / 140 V = 100 Ah = 360,000 C
    t = Table((0.0, 0.5, 1.0), (100.0, 150.0, 160.0))
    assert t.mean() == pytest.approx(140.0, rel=1e-15)
    assert charge_capacity_from_energy(14 * 3.6e6, t) == pytest.approx(360000.0, rel=1e-15)


def test_the_breakpoints_are_the_tables_inner_corners_only():
    cap = 1000.0
    pack = Battery(Table((0.0, 0.3, 1.0), (100.0, 130.0, 140.0)),
                   Table((0.0, 0.6, 1.0), (0.1, 0.05, 0.05)), cap)
    assert pack.breakpoints == pytest.approx((300.0, 600.0))


def test_a_pack_with_only_a_cut_off_is_not_the_papers():
    cap = 1000.0
    assert Battery(Table.constant(700.0), Table.constant(0.0), cap).is_ideal
    assert not Battery(Table.constant(700.0), Table.constant(0.0), cap, min_voltage=600.0).is_ideal
    assert not Battery(Table.constant(700.0), Table.constant(0.0), cap, max_current=10.0).is_ideal


def test_a_low_cut_off_past_the_matched_load_leaves_the_packs_maximum_binding():
    # 700 V, 0.5 ohm: the matched load V^2 / 4R = 245 kW at 700 A; a 100 V cut-off would allow
    # (700 - 100) / 0.5 = 1200 A, past the matched load, so the maximum binds, not the cut-off
    pack = Battery(Table.constant(700.0), Table.constant(0.5), 1000.0, min_voltage=100.0)
    p, _, name = power_limit(pack, 700.0, 0.5)
    assert (p, name) == (pytest.approx(245e3, rel=1e-15), "battery_max_power")
    # a 500 V cut-off binds first: (700 - 500) / 0.5 = 400 A at 500 V, 200 kW
    pack = Battery(Table.constant(700.0), Table.constant(0.5), 1000.0, min_voltage=500.0)
    p, _, name = power_limit(pack, 700.0, 0.5)
    assert (p, name) == (pytest.approx(200e3, rel=1e-15), "min_battery_voltage")


def test_a_pack_below_its_cut_off_delivers_nothing():
    # with resistance: an open-circuit voltage under the cut-off allows no current, not a
    # negative one; without: the terminal voltage is the open-circuit one, at the cut-off is
    # allowed, below it is not
    pack = Battery(Table.constant(700.0), Table.constant(0.1), 1000.0, min_voltage=710.0)
    p, _, name = power_limit(pack, 700.0, 0.1)
    assert (p, name) == (0.0, "min_battery_voltage")
    lossless = Battery(Table.constant(700.0), Table.constant(0.0), 1000.0, min_voltage=700.0)
    assert power_limit(lossless, 700.0, 0.0) == (math.inf, 0.0, None)
    assert power_limit(lossless, 699.0, 0.0)[::2] == (0.0, "min_battery_voltage")


def test_the_current_at_the_packs_maximum_power_to_rounding_is_the_matched_load():
    # P = V^2 / 4R (1 + 1e-12): beyond the maximum by rounding only, so I = V / 2R
    v, r = 700.0, 0.5
    assert discharge_current(v * v / (4 * r) * (1 + 1e-12), v, r) == pytest.approx(700.0,
                                                                                    rel=1e-5)
    with pytest.raises(ValueError, match="beyond the battery's maximum"):
        discharge_current(v * v / (4 * r) * 1.001, v, r)


def test_the_currents_partials_are_its_finite_differences():
    v, r, p = 700.0, 0.3, 150e3
    i = discharge_current(p, v, r)
    di_dp, di_dv, di_dr = current_partials(i, v, r)
    h = 1e-3
    for got, plus, minus, step in (
            (di_dp, discharge_current(p + h * 1e3, v, r), discharge_current(p - h * 1e3, v, r),
             h * 1e3),
            (di_dv, discharge_current(p, v + h, r), discharge_current(p, v - h, r), h),
            (di_dr, discharge_current(p, v, r + h * 1e-3), discharge_current(p, v, r - h * 1e-3),
             h * 1e-3)):
        assert got == pytest.approx((plus - minus) / (2 * step), rel=1e-6)
