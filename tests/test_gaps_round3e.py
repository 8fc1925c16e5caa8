"""Gaps in the API's argument checks found before the fifth audit, against an independent
reference: the config models' own bounds (docs/guarantees.md: the API "checks its arguments
... a value out of the config's bounds (or NaN, or infinite) a ValueError ... naming the
argument", and docopt_cli/checks.py: they "accept everything those models accept")."""

from __future__ import annotations

import dataclasses
import math

import pytest

from docopt_cli import checks
from docopt_cli.checks import check_problem
from docopt_cli.config.solve import AircraftConfig, CostsConfig, SolveMission
from tests.problems import efanx_problem

R = dataclasses.replace
P = efanx_problem()
MODELS = (("aircraft", AircraftConfig), ("costs", CostsConfig), ("mission", SolveMission))


def _bounds(field) -> dict:
    out = {}
    for meta in field.metadata:
        for key in ("gt", "ge", "lt", "le"):
            if getattr(meta, key, None) is not None:
                out[key] = float(getattr(meta, key))
    return out


def _bounded_fields():
    """(part, field, bounds) of every number field that the config bounds and the core
    dataclass holds under the same name."""
    rows = []
    for part, model in MODELS:
        core = {f.name for f in dataclasses.fields(getattr(P, part))}
        for name, field in model.model_fields.items():
            b = _bounds(field)
            if name in core and b:
                rows.append((part, name, b))
    return rows


FIELDS = _bounded_fields()


def _with(part, name, value):
    return R(P, **{part: R(getattr(P, part), **{name: value})})


def test_the_table_covers_the_fields_the_guarantee_names():
    names = {f"{p}.{n}" for p, n, _ in FIELDS}
    assert {"aircraft.wing_area", "aircraft.cd2", "aircraft.tsfc", "aircraft.stall_margin",
            "aircraft.electrical_efficiency", "aircraft.zero_fuel_mass", "costs.fuel",
            "mission.fuel_reserve", "mission.reserve_charge"} <= names


@pytest.mark.parametrize(("part", "name", "bounds"), FIELDS,
                         ids=[f"{p}.{n}" for p, n, _ in FIELDS])
def test_every_value_the_config_accepts_the_api_accepts(part, name, bounds):
    # at an inclusive bound, and just inside an exclusive one
    for key, b in bounds.items():
        step = 1e-9 * max(1.0, abs(b))
        value = {"ge": b, "le": b, "gt": b + step, "lt": b - step}[key]
        check_problem(_with(part, name, value))


@pytest.mark.parametrize(("part", "name", "bounds"), FIELDS,
                         ids=[f"{p}.{n}" for p, n, _ in FIELDS])
def test_every_value_beyond_the_configs_bounds_or_not_finite_is_refused_naming_it(part, name,
                                                                                  bounds):
    where = f"problem.{part}.{name}"
    for key, b in bounds.items():
        step = 1e-6 * max(1.0, abs(b))
        value = {"ge": b - step, "gt": b, "le": b + step, "lt": b}[key]
        with pytest.raises(ValueError, match=rf"^{where} must be"):
            check_problem(_with(part, name, value))
    for value in (math.nan, math.inf, -math.inf):
        with pytest.raises(ValueError, match=rf"^{where} must be finite"):
            check_problem(_with(part, name, value))


@pytest.mark.parametrize("value", [math.nan, -1.0, math.inf])
def test_the_battery_wear_price_is_checked_as_the_other_prices(value):
    # costs.battery_wear, a price in USD/J as costs.electricity, ge 0 in the config
    with pytest.raises(ValueError, match=r"^problem\.costs\.battery_wear must be"):
        check_problem(R(P, costs=R(P.costs, battery_wear=value)))
    check_problem(R(P, costs=R(P.costs, battery_wear=0.0)))


def test_number_and_integer_bounds_are_inclusive_or_exclusive_as_named():
    # checks.number: "within the bounds": ge and le include the bound, gt and lt do not
    assert checks.number(1.0, "x", ge=1.0, le=1.0) == 1.0
    for kwargs in ({"gt": 1.0}, {"lt": 1.0}):
        with pytest.raises(ValueError, match=r"^x must be [<>] 1, not 1$"):
            checks.number(1.0, "x", **kwargs)
    # checks.integer: run_sweep's cases_per_task is 1 to 100,000 (sweep.SweepFile's bounds)
    assert checks.integer(100_000, "cases_per_task", ge=1, le=100_000) == 100_000
    assert checks.integer(1, "cases_per_task", ge=1, le=100_000) == 1
    with pytest.raises(ValueError, match=r"^cases_per_task must be <= 100000, not 100001$"):
        checks.integer(100_001, "cases_per_task", ge=1, le=100_000)
    with pytest.raises(ValueError, match=r"^cases_per_task must be >= 1, not 0$"):
        checks.integer(0, "cases_per_task", ge=1, le=100_000)


def test_a_city_checks_its_cylinders_as_the_config_does():
    # config/plan.py's obstacle: radius > 0 and height >= 0 (a cylinder on the ground is one)
    import numpy as np

    from docopt_cli.planning.cities import City

    def city(radius, height):
        return City(np.array([0.0, 100.0]), np.array([0.0, 0.0]), np.array([10.0, radius]),
                    np.array([50.0, height]))

    checks.check_city(city(5.0, 0.0))
    with pytest.raises(ValueError, match=r"^city\.height must be >= 0"):
        checks.check_city(city(5.0, -1e-9))
    with pytest.raises(ValueError, match=r"^city\.radius must be > 0"):
        checks.check_city(city(0.0, 10.0))


def test_an_aircrafts_rotors_are_checked_as_the_config_does():
    # config/flight.py's VtolConfig: disk_area in (0, 1e4] m^2, figure_of_merit in (0, 1]
    from docopt_cli.model import Vtol

    def with_vtol(vtol):
        return R(P, aircraft=R(P.aircraft, vtol=vtol))

    check_problem(with_vtol(Vtol(1e4, 1.0)))
    for vtol, words in ((Vtol(0.0, 0.7), "vtol.disk_area must be > 0"),
                        (Vtol(math.nan, 0.7), "vtol.disk_area must be finite"),
                        (Vtol(40.0, 1.5), "vtol.figure_of_merit must be <= 1"),
                        (Vtol(40.0, 0.0), "vtol.figure_of_merit must be > 0")):
        with pytest.raises(ValueError, match=rf"^problem\.aircraft\.{words}"):
            check_problem(with_vtol(vtol))
    with pytest.raises(TypeError, match=r"^problem\.aircraft\.vtol must be a Vtol"):
        check_problem(with_vtol((40.0, 0.7)))


@pytest.mark.parametrize(("field", "value", "words"), [
    ("max_climb_rate", math.nan, "max_climb_rate must be finite"),
    ("max_climb_rate", -3.0, "max_climb_rate must be > 0"),
    ("max_descent_rate", 150.0, "max_descent_rate must be <= 100"),
    ("ceiling", math.nan, "ceiling must be finite"),
])
def test_a_whole_flight_refuses_a_bad_climb_limit_or_ceiling_naming_it(field, value, words):
    # before the fix, a NaN or negative climb rate flew the climb and answered "the aircraft
    # cannot climb at the least vertical speed", and a NaN ceiling was ignored
    import docopt_cli as d
    from docopt_cli.flight import FlightPlan
    from tests.flight.test_whole import E430_CLIMB
    from tests.problems import e430_problem

    p = e430_problem()
    p = R(p, aircraft=R(E430_CLIMB, **{field: value}),
          mission=R(p.mission, distance=30e3, altitude=600.0))
    with pytest.raises(ValueError, match=rf"^problem\.aircraft\.{words}"):
        d.solve_flight(p, FlightPlan())
