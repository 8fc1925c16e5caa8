"""plan_route: the cruise along the path, messages for impossible routes, clearance."""

from __future__ import annotations

import numpy as np
import pytest

from docopt_cli.cruise import solve_cruise
from docopt_cli.planning.cities import City, blocking_disks, random_city
from docopt_cli.planning.plan import PlannerSettings, PlanningError, plan_route
from tests.planning.common import GOAL, START, paper_city
from tests.problems import E430, E430_COSTS, e430_problem


def test_route_doc_equals_straight_leg_of_path_length():
    city, _ = paper_city(2)
    mission = e430_problem().mission
    route = plan_route(E430, E430_COSTS, mission, START, GOAL, city,
                       PlannerSettings(algorithm="rrt_star", samples=250, seed=1, reference=True))
    straight = solve_cruise(e430_problem(distance=route.path.length))
    assert route.cruise.total_doc == pytest.approx(straight.total_doc, rel=1e-12)
    assert route.reference.optimal_length <= route.path.length
    xy = route.xy
    np.testing.assert_allclose(xy[0], START)
    np.testing.assert_allclose(xy[-1], GOAL, atol=1e-6)


def test_start_inside_obstacle_names_it():
    city = City(np.array([200.0]), np.array([4800.0]), np.array([50.0]), np.array([350.0]))
    with pytest.raises(PlanningError, match=r"mission.start .* obstacle 0 \(x=200.0 m"):
        plan_route(E430, E430_COSTS, e430_problem().mission, START, GOAL, city,
                   PlannerSettings())


def test_low_cylinders_do_not_block_and_clearance_widens():
    city = City(np.array([5000.0, 5000.0]), np.array([2450.0, 2450.0]), np.array([100.0, 100.0]),
                np.array([250.0, 350.0]))
    assert len(blocking_disks(city, 300.0)) == 1
    assert blocking_disks(city, 300.0, clearance=20.0).radii[0] == 120.0


def test_walled_in_goal_inside_a_dense_city():
    # A ring of 12 overlapping disks around the goal, among 2,000 random buildings: reported
    # from the ring's component alone (Janiszewski), not by searching the whole city.
    from docopt_cli.planning.exact.disks import separated

    base = random_city(2000, (10000, 5000), (20, 80), (200, 400), np.random.default_rng(2))
    ang = 2 * np.pi * np.arange(12) / 12
    city = City(np.concatenate([base.x, 9000 + 200 * np.cos(ang)]),
                np.concatenate([base.y, 1000 + 200 * np.sin(ang)]),
                np.concatenate([base.radius, np.full(12, 70.0)]),
                np.concatenate([base.height, np.full(12, 400.0)]), base.extent)
    d = blocking_disks(city, 300.0)
    assert separated(START, (9000, 1000), d)
    assert not separated(START, GOAL, d)
    with pytest.raises(PlanningError, match="walls it in"):
        plan_route(E430, E430_COSTS, e430_problem().mission, START, (9000, 1000), city,
                   PlannerSettings(algorithm="rrt_star", samples=100))
