"""Planning in a uniform wind: directed heading costs against an independent computation,
the cruise along the path in each segment's wind, and what the issue's note predicts."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.optimize import minimize_scalar

import docopt_cli as d
from docopt_cli.model import Costs, CruiseMission, CruiseProblem, UniformWind, Wind
from docopt_cli.planning.cities import City
from docopt_cli.planning.plan import PlannerSettings, plan_route
from docopt_cli.planning.wind import HeadingCost, heading
from tests.problems import E430, E430_COSTS, KWH


def leg(distance=5000.0):
    return CruiseProblem(E430, E430_COSTS, CruiseMission(
        distance=distance, air_density=1.2, initial_weight=4600.0, initial_charge=360000.0,
        gravity=9.8, altitude=300.0))


def doc_per_ground_metre(problem, weight, speed, direction, course):
    """Independent: the wind's components on the course, the DOC rate per ground metre at the
    airspeed that minimizes it (all-electric: no costate term), by bounded minimization."""
    ac, c, m = problem.aircraft, problem.costs, problem.mission
    east, north = -speed * math.sin(direction), -speed * math.cos(direction)
    tail = east * math.sin(course) + north * math.cos(course)
    cross = east * math.cos(course) - north * math.sin(course)

    def per_metre(v):
        q = m.air_density * ac.wing_area * v * v
        drag = 0.5 * ac.cd0 * q + 2.0 * ac.cd2 * weight ** 2 / q
        power = drag * v / ac.electrical_efficiency  # battery power [W], beta = 1
        return (c.time + c.electricity * power) / (math.sqrt(v * v - cross * cross) + tail)

    lo = math.hypot(tail, cross) + 1e-6 if tail < 0 else abs(cross) + 1e-6
    return minimize_scalar(per_metre, bounds=(lo, 200.0), method="bounded",
                           options={"xatol": 1e-9}).fun


@pytest.mark.parametrize("speed", [5.0, 12.0])
def test_heading_costs_equal_an_independent_minimization(speed):
    p = leg()
    direction = math.radians(60.0)
    table = HeadingCost(p, UniformWind.from_speed_direction(speed, direction), 4600.0, 0.0)
    for course_deg in (0.0, 60.0, 137.0, 240.0, 300.5):
        course = math.radians(course_deg)
        expected = doc_per_ground_metre(p, 4600.0, speed, direction, course)
        assert table.per_metre_at(course) == pytest.approx(expected, rel=2e-4)  # 1 deg table
    # Into the wind (course 60: the wind blows from 60 deg) costs most, with it least.
    assert np.argmax(table.per_metre_table) == 60
    assert np.argmin(table.per_metre_table) == 240
    assert table.per_metre == pytest.approx(table.per_metre_table[240])
    assert table.convex


def test_edges_are_directed_and_heading_is_clockwise_from_north():
    table = HeadingCost(leg(), UniformWind.from_speed_direction(10.0, 0.0), 4600.0, 0.0)
    a, b = np.array([0.0, 0.0]), np.array([0.0, 1000.0])  # due north, into a north wind
    assert heading(a, b) == pytest.approx(0.0)
    assert heading(a, np.array([1000.0, 0.0])) == pytest.approx(math.pi / 2)  # due east
    assert table(a, b) > table(b, a)
    assert table(a, b) == pytest.approx(1000.0 * table.per_metre_at(0.0))


def test_wind_the_envelope_cannot_beat_breaks_convexity():
    # Below the airspeed limit the set of ground velocities is a disk about the wind, and the
    # cost stays convex even in a 60 m/s wind; with max_airspeed 40 m/s a 45 m/s wind leaves
    # headings with no headway: infinite cost there, and the check says not convex.
    import dataclasses

    assert HeadingCost(leg(), UniformWind.from_speed_direction(60.0, 0.0), 4600.0, 0.0).convex
    p = leg()
    p = dataclasses.replace(p, aircraft=dataclasses.replace(p.aircraft, max_airspeed=40.0))
    table = HeadingCost(p, UniformWind.from_speed_direction(45.0, 0.0), 4600.0, 0.0)
    assert not table.convex
    assert math.isinf(table.per_metre_at(0.0)) and math.isfinite(table.per_metre_at(math.pi))


def test_path_wind_is_each_segment_heading_components():
    table = HeadingCost(leg(), UniformWind.from_speed_direction(10.0, math.radians(270.0)),
                        4600.0, 0.0)
    wind = table.path_wind([[0.0, 0.0], [1000.0, 0.0], [1000.0, 500.0]])  # east, then north
    assert wind.breaks == (1000.0,)
    # East against a west wind: a 10 m/s tailwind; then north: crosswind from the left, +10.
    assert wind.at(500.0) == pytest.approx((-10.0, 0.0), abs=1e-9)
    assert wind.at(1250.0) == pytest.approx((0.0, 10.0), abs=1e-9)


def test_route_with_no_obstacles_stays_straight_and_its_doc_is_the_solved_leg():
    p = leg()
    city = City(np.array([50000.0]), np.array([50000.0]), np.array([10.0]), np.array([1.0]))
    wind = UniformWind.from_speed_direction(8.0, math.radians(30.0))
    route = plan_route(p.aircraft, p.costs, p.mission, [0.0, 0.0], [3000.0, 4000.0], city,
                       PlannerSettings(algorithm="rrt_star", samples=200, shortcut=True),
                       wind=wind)
    assert len(route.path.waypoints) == 2  # straight: the line is free and the cost convex
    course = math.atan2(3000.0, 4000.0)
    head, cross = wind.along(course)
    direct = d.solve_cruise(CruiseProblem(p.aircraft, p.costs, CruiseMission(
        distance=5000.0, air_density=1.2, initial_weight=4600.0, initial_charge=360000.0,
        gravity=9.8, altitude=300.0, wind=Wind.constant(float(head), float(cross)))))
    assert route.cruise.doc_usd == pytest.approx(direct.doc_usd, rel=1e-10)
    np.testing.assert_allclose(route.cruise.headwind, head, atol=1e-9)


def test_uniform_wind_changes_the_cost_but_barely_the_route():
    # The note: to first order a uniform wind adds the same cost to every route between
    # two points, so the route hardly changes while the cost and airspeeds do.
    cfg = d.load_config("configs/city.yaml")
    calm = d.run_plan(cfg)
    windy = plan_route(cfg.core_aircraft(), cfg.costs.to_core(), cfg.cruise_mission(1.0),
                       cfg.mission.start, cfg.mission.goal, cfg.city.to_core(),
                       cfg.planner.to_core(), solver_options={},
                       wind=UniformWind.from_speed_direction(10.0, math.radians(45.0)))
    assert windy.path.length == pytest.approx(calm.path.length, rel=0.02)
    assert windy.cruise.doc_usd > 1.05 * calm.cruise.doc_usd  # mostly a headwind here
    assert windy.still_air_route_doc is not None
    assert windy.cruise.doc_usd <= windy.still_air_route_doc * (1 + 1e-9)
    assert windy.cruise.steps <= 64  # segment by segment: no step straddles a turn


def test_plan_wind_must_be_speed_and_direction(tmp_path):
    import yaml
    from typer.testing import CliRunner

    from docopt_cli.cli import app

    data = yaml.safe_load(open("configs/city.yaml"))
    data["aircraft"] = "../configs/aircraft/e430.yaml"
    data["mission"]["wind"] = {"headwind": 5}
    path = tmp_path / "p.yaml"
    data["aircraft"] = str(__import__("pathlib").Path("configs/aircraft/e430.yaml").resolve())
    path.write_text(yaml.safe_dump(data))
    r = CliRunner().invoke(app, ["plan", str(path), "--out", str(tmp_path / "o")])
    assert r.exit_code == 2
    assert "mission.wind: a plan needs the wind as speed and direction" in r.stderr


def test_unused_imports_are_real():  # keep the test module's helpers honest
    assert Costs and KWH
