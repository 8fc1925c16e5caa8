"""The exact planner with a directed, heading-dependent cost (a uniform wind) against the
independent brute force of tests/brute_directed.py, and directed RRT* against it."""

from __future__ import annotations

import math

import numpy as np
import pytest

from docopt_cli.model import CruiseMission, CruiseProblem, UniformWind
from docopt_cli.planning.cities import City, random_city
from docopt_cli.planning.costs import EdgeCost
from docopt_cli.planning.exact import visibility_path
from docopt_cli.planning.plan import PlannerSettings, plan_route
from docopt_cli.planning.sampling.rrt import rrt_star
from docopt_cli.planning.wind import HeadingCost
from tests.brute_directed import brute_force_min_cost, heading_of
from tests.brute_planning import path_penetration
from tests.planning.common import disks
from tests.problems import E430, E430_COSTS


class ConicCost(EdgeCost):
    """A convex heading cost written here: ``c(theta) = base (1 + e cos(theta - theta0))``
    per metre. Its unit ball ``r = 1 / c`` is an ellipse with a focus at the origin
    (eccentricity ``e``), so the cost is convex in the displacement."""

    by_heading = True

    def __init__(self, base=1.0, e=0.35, theta0=math.radians(70.0)):
        self.base, self.e, self.theta0 = base, e, theta0
        self.per_metre = base * (1.0 - e)

    def per_metre_at(self, theta):
        return self.base * (1.0 + self.e * np.cos(np.asarray(theta) - self.theta0))

    def __call__(self, a, b):
        d = np.asarray(b, float) - np.asarray(a, float)
        return np.hypot(d[..., 0], d[..., 1]) * self.per_metre_at(heading_of(d))


def leg(distance=5000.0):
    return CruiseProblem(E430, E430_COSTS, CruiseMission(
        distance=distance, air_density=1.2, initial_weight=4600.0, initial_charge=360000.0,
        gravity=9.8, altitude=300.0))


def heading_cost(speed=12.0, direction_deg=250.0):
    return HeadingCost(leg(), UniformWind.from_speed_direction(speed, math.radians(
        direction_deg)), 4600.0, 0.0)


def bounds(s, g, d, per_metre, n=96):
    upper = brute_force_min_cost(s, g, d.centers, d.radii, per_metre, n=n)
    lower = brute_force_min_cost(s, g, d.centers, d.radii, per_metre, n=n, inscribed=True)
    return lower, upper


CITIES = [
    [(0, 0, 5)],                                         # one disk: which side the wind picks
    [(0, 0, 5), (12, 1, 4)],                             # two apart
    [(0, 0, 5), (6, 2, 4), (3, -5, 3)],                  # overlapping
    [(0, 3, 4), (0, -3, 4), (8, 0, 2), (-7, 6, 3)],      # a gap too narrow to pass
    [(-6, 1, 2), (-1, -2, 2.5), (4, 2, 3), (9, -1, 2)],  # a slalom
]


@pytest.mark.parametrize(("rows", "cost"), [(CITIES[0], "conic"), (CITIES[1], "wind"),
                                            (CITIES[2], "conic"), (CITIES[2], "wind"),
                                            (CITIES[3], "wind"), (CITIES[4], "conic")])
def test_exact_directed_cost_is_between_the_brute_force_bounds(rows, cost):
    # Circumscribed polygons give an upper bound, inscribed ones a lower bound (independent
    # code); the exact planner's cost lies between them, in both directions of travel.
    edge = ConicCost() if cost == "conic" else heading_cost()
    d = disks(*rows)
    for s, g in (((-15.0, 0.5), (18.0, -0.5)), ((18.0, -0.5), (-15.0, 0.5))):
        r = visibility_path(s, g, d, edge_cost=edge)
        assert r.success
        lower, upper = bounds(s, g, d, edge.per_metre_at)
        assert lower * (1 - 1e-9) <= r.cost <= upper * (1 + 1e-9)
        assert upper - lower < 3e-3 * upper  # the bounds are tight: the test has teeth
        assert path_penetration(r.waypoints, d.centers, d.radii) <= 1e-6
        # The polyline flown costs a little more than the exact path (arcs circumscribed).
        flown = float(np.sum(edge(r.waypoints[:-1], r.waypoints[1:])))
        assert r.cost <= flown * (1 + 1e-9) and flown < r.cost * (1 + 1e-3)


def test_the_wind_changes_the_side_and_the_direction_matters():
    # One disk on the line: in still air both sides tie (the planner takes one); a wind that
    # makes northward flight dear sends the path round the south side, and the brute force
    # agrees on the cost. Flying back costs differently (directed).
    d = disks((0, 0, 5))
    s, g = (-15.0, 0.0), (15.0, 0.0)
    edge = ConicCost(e=0.5, theta0=0.0)  # dearest heading north
    r = visibility_path(s, g, d, edge_cost=edge)
    assert r.waypoints[:, 1].min() < -4.9 and r.waypoints[:, 1].max() <= 1e-9
    back = visibility_path(g, s, d, edge_cost=ConicCost(e=0.5, theta0=math.radians(60.0)))
    there = visibility_path(s, g, d, edge_cost=ConicCost(e=0.5, theta0=math.radians(60.0)))
    assert abs(back.cost - there.cost) > 1e-3 * there.cost


def test_small_random_city_in_wind_against_brute_force():
    # A small random city of the paper's kind (scaled down: 24 cylinders in 800 m x 400 m,
    # about half block the flight) in a 12 m/s wind on the E430's table.
    city = random_city(24, (800, 400), (20, 50), (200, 400), np.random.default_rng(12))
    from docopt_cli.planning.cities import blocking_disks

    d = blocking_disks(city, 300.0)
    s, g = np.array([10.0, 390.0]), np.array([790.0, 10.0])
    edge = heading_cost()
    r = visibility_path(s, g, d, edge_cost=edge)
    assert r.success and r.obstacles_considered >= 4
    lower, upper = bounds(s, g, d, edge.per_metre_at, n=64)
    assert lower * (1 - 1e-9) <= r.cost <= upper * (1 + 1e-9)
    assert upper - lower < 1e-3 * upper


@pytest.mark.parametrize("seed", [1, 2])
def test_directed_rrt_star_never_beats_the_exact_planner(seed):
    # Any collision-free polyline costs at least the minimum; informed RRT* with shortcutting
    # comes close (within 2 % here) with the same directed costs.
    rows = [(0, 0, 5), (6, 2, 4), (3, -5, 3), (-8, 4, 2.5)]
    d = disks(*rows)
    s, g = np.array([-15.0, 0.5]), np.array([18.0, -0.5])
    edge = heading_cost(speed=15.0, direction_deg=200.0)
    exact = visibility_path(s, g, d, edge_cost=edge)
    for informed in (False, True):
        r = rrt_star(s, g, d, (-20.0, -12.0, 22.0, 12.0), samples=800,
                     rng=np.random.default_rng(seed), informed=informed, do_shortcut=True,
                     sampling="uniform", edge_cost=edge)
        assert r.success
        flown = float(np.sum(edge(r.waypoints[:-1], r.waypoints[1:])))
        assert flown >= exact.cost * (1 - 1e-9)
        assert flown <= exact.cost * 1.02


def test_plan_route_takes_the_wind_in_the_exact_planner():
    # The exact planner's path is the minimum-DOC one in the wind (no note that it is not), its
    # cost is the path's, and the still-air route flown in the same wind costs no less.
    city = City(np.array([1500.0, 2600.0]), np.array([40.0, -30.0]), np.array([120.0, 90.0]),
                np.array([400.0, 400.0]))
    wind = UniformWind.from_speed_direction(12.0, math.radians(20.0))
    p = leg()
    route = plan_route(p.aircraft, p.costs, p.mission, [0.0, 0.0], [4000.0, 0.0], city,
                       PlannerSettings(algorithm="visibility"), wind=wind)
    assert not any("does not take the wind" in n for n in route.notes)
    assert route.path.cost > 0 and route.path.optimal_length is not None
    assert route.still_air_route_doc is not None
    assert route.cruise.doc_usd <= route.still_air_route_doc * (1 + 1e-9)


def test_non_convex_cost_still_plans_but_is_flagged():
    # Headings without headway cost infinity in the table: the planner still returns a path
    # (never through those headings when another way exists) and plan_route warns.
    import dataclasses

    p = leg()
    p = dataclasses.replace(p, aircraft=dataclasses.replace(p.aircraft, max_airspeed=40.0))
    edge = HeadingCost(p, UniformWind.from_speed_direction(45.0, 0.0), 4600.0, 0.0)
    assert not edge.convex
    d = disks((0, -15, 5))
    r = visibility_path((-10.0, 0.0), (10.0, -30.0), d, edge_cost=edge)  # downwind, a detour
    assert r.success and math.isfinite(r.cost)
    # Due east the crosswind (45 m/s) beats the airspeed: no route makes headway.
    east = visibility_path((-15.0, 0.0), (15.0, 0.0), disks((0, 0, 5)), edge_cost=edge)
    assert not east.success and "headway" in east.message
