"""The public API checks its arguments: a wrong type is a TypeError and a wrong value a
ValueError, each naming the argument, for every public function (no AttributeError,
ZeroDivisionError or a result computed from nonsense)."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

import docopt_cli as d
from docopt_cli.model import UniformWind
from docopt_cli.sweep import load_sweep, run_sweep
from tests.problems import efanx_problem

R = dataclasses.replace
P = efanx_problem()


@pytest.mark.parametrize(("part", "field", "value", "error", "words"), [
    ("aircraft", "wing_area", -1.0, ValueError, "problem.aircraft.wing_area must be > 0"),
    ("aircraft", "wing_area", math.nan, ValueError, "wing_area must be finite"),
    ("aircraft", "wing_area", "77", TypeError, "wing_area must be a number, not str"),
    ("aircraft", "cd0", True, TypeError, "cd0 must be a number, not bool"),
    ("aircraft", "hybridization", 2.0, ValueError, "hybridization must be <= 1"),
    ("aircraft", "electrical_efficiency", 0.0, ValueError, "electrical_efficiency must be > 0"),
    ("aircraft", "battery_voltage", 0.0, ValueError, "battery_voltage must be > 0"),
    ("aircraft", "stall_margin", 0.5, ValueError, "stall_margin must be >= 1"),
    ("aircraft", "max_mach", -0.7, ValueError, "max_mach must be > 0"),
    ("costs", "time", -1.0, ValueError, "problem.costs.time must be >= 0"),
    ("costs", "fuel", math.inf, ValueError, "costs.fuel must be finite"),
    ("mission", "distance", 0.0, ValueError, "problem.mission.distance must be > 0"),
    ("mission", "distance", math.inf, ValueError, "distance must be finite"),
    ("mission", "gravity", 0.0, ValueError, "gravity must be > 0"),
    ("mission", "initial_charge", -1.0, ValueError, "initial_charge must be >= 0"),
    ("mission", "air_density", None, TypeError, "air_density must be a number, not NoneType"),
])
def test_solve_cruise_names_the_bad_field(part, field, value, error, words):
    problem = R(P, **{part: R(getattr(P, part), **{field: value})})
    with pytest.raises(error, match=words):
        d.solve_cruise(problem)


@pytest.mark.parametrize(("kwargs", "error", "words"), [
    ({"steps": 0}, ValueError, "steps must be >= 2"),
    ({"steps": 16.0}, TypeError, "steps must be a whole number"),
    ({"points": 1}, ValueError, "points must be >= 2"),
    ({"rtol": math.nan}, ValueError, "rtol must be finite"),
    ({"rtol": 0.0}, ValueError, "rtol must be > 0"),
    ({"maxiter": 0}, ValueError, "maxiter must be >= 1"),
    ({"limits": "no"}, TypeError, "limits must be True or False"),
])
def test_solve_cruise_names_the_bad_option(kwargs, error, words):
    with pytest.raises(error, match=words):
        d.solve_cruise(P, **kwargs)


@pytest.mark.parametrize("bad", [None, "configs/efanx.yaml", P.aircraft])
def test_solve_cruise_wants_a_problem(bad):
    with pytest.raises(TypeError, match="problem must be a CruiseProblem"):
        d.solve_cruise(bad)


def test_uniform_wind_and_planner_settings_refuse_nonsense():
    with pytest.raises(ValueError, match=r"wind\.east must be finite"):
        UniformWind(math.nan, 0.0)
    with pytest.raises(TypeError, match=r"wind\.north must be a number"):
        UniformWind(0.0, "5")
    for kwargs, words in [({"time_limit": math.nan}, "settings.time_limit must be finite"),
                          ({"time_limit": -1.0}, "settings.time_limit must be > 0"),
                          ({"samples": 0}, "settings.samples must be >= 1"),
                          ({"algorithm": "a_star"}, "settings.algorithm must be one of"),
                          ({"sampling": "sobol"}, "settings.sampling must be one of"),
                          ({"seed": -3}, "settings.seed must be >= 0"),
                          ({"steer": 0.0}, "settings.steer must be > 0"),
                          ({"memory_limit": -1.0}, "settings.memory_limit must be > 0")]:
        with pytest.raises(ValueError, match=words):
            d.PlannerSettings(**kwargs)
    with pytest.raises(TypeError, match=r"settings\.shortcut must be True or False"):
        d.PlannerSettings(shortcut="yes")


CITY = d.City(np.array([5000.0]), np.array([2500.0]), np.array([300.0]), np.array([1e5]))
MISSION = R(P.mission, altitude=300.0)


def plan(**changes):
    args = dict(aircraft=P.aircraft, costs=P.costs, mission=MISSION, start=[0.0, 0.0],
                goal=[10000.0, 5000.0], city=CITY, settings=d.PlannerSettings(samples=100))
    kwargs = changes.pop("kwargs", {})
    args.update(changes)
    return d.plan_route(*args.values(), **kwargs)


@pytest.mark.parametrize(("changes", "error", "words"), [
    ({"start": [0.0]}, ValueError, "start must be a point"),
    ({"goal": [math.nan, 1.0]}, ValueError, "goal must be finite"),
    ({"start": "here"}, TypeError, "start must be a point"),
    ({"city": None}, TypeError, "city must be a City or PolygonCity"),
    ({"city": d.City(np.array([1.0]), np.array([1.0]), np.array([-3.0]), np.array([9.0]))},
     ValueError, "city.radius must be > 0"),
    ({"city": d.City(np.array([1.0, 2.0]), np.array([1.0]), np.array([3.0]),
                     np.array([9.0]))}, ValueError, "must have one length"),
    ({"settings": None}, TypeError, "settings must be a PlannerSettings"),
    ({"aircraft": P.costs}, TypeError, "aircraft must be a Aircraft"),
    ({"mission": R(MISSION, air_density=-1.0)}, ValueError, "mission.air_density must be > 0"),
    ({"kwargs": {"clearance": -50.0}}, ValueError, "clearance must be >= 0"),
    ({"kwargs": {"wind": (5.0, 0.0)}}, TypeError, "wind must be a UniformWind or WindField"),
    ({"kwargs": {"solver_options": "fast"}}, TypeError, "solver_options must be a dict"),
])
def test_plan_route_names_the_bad_argument(changes, error, words):
    with pytest.raises(error, match=words):
        plan(**changes)


def test_runs_and_loaders_want_their_types(tmp_path):
    with pytest.raises(TypeError, match="cfg must be a SolveConfig"):
        d.run_solve(None)
    with pytest.raises(TypeError, match="cfg must be a PlanConfig"):
        d.run_plan("configs/city.yaml")
    for bad in (None, 123):
        with pytest.raises(TypeError, match=r"path must be a str or os\.PathLike"):
            d.load_config(bad)
        with pytest.raises(TypeError, match=r"path must be a str or os\.PathLike"):
            d.load_problem(bad)
    with pytest.raises(TypeError, match="sweep must be a Sweep"):
        run_sweep(None)
    sweep = load_sweep("configs/sweep-hybridization.yaml")
    with pytest.raises(ValueError, match="cases_per_task must be >= 1"):
        run_sweep(sweep, tmp_path / "a", workers=0, cases_per_task=0)
    with pytest.raises(TypeError, match="resume must be True or False"):
        run_sweep(sweep, tmp_path / "b", workers=0, resume="yes")
    assert not (tmp_path / "a").exists() and not (tmp_path / "b").exists()
