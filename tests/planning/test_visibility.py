"""The exact planner against closed forms and brute force (tests/brute_planning.py, which
shares no code with the package); dense cities; walled-in goals."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
import yaml
from hypothesis import given, settings
from hypothesis import strategies as st

from docopt_cli.planning.city import blocking_disks, containing_disk, random_city
from docopt_cli.planning.visibility import visibility_path
from tests.brute_planning import brute_force_shortest_length, path_penetration
from tests.planning.common import GOAL, START, disks


def penetration(waypoints, d):
    return path_penetration(waypoints, d.centers, d.radii)


def brute_force_length(start, goal, d, n=720):
    return brute_force_shortest_length(start, goal, d.centers, d.radii, n=n)


def test_single_disk_closed_form():
    # Tangent, arc, tangent: 2 sqrt(d^2 - r^2) + r (pi - 2 acos(r/d)) with d = 10, r = 5.
    r = visibility_path([-10, 0], [10, 0], disks((0, 0, 5)))
    assert r.success
    assert r.optimal_length == pytest.approx(2 * math.sqrt(75) + 5 * (math.pi - 2 * math.acos(0.5)),
                                             rel=1e-12)
    assert penetration(r.waypoints, disks((0, 0, 5))) <= 1e-9
    assert r.length == pytest.approx(r.optimal_length, rel=1e-4)


def test_free_straight_line():
    r = visibility_path([0, 0], [10, 0], disks((5, 5, 1)))
    assert r.optimal_length == 10 and len(r.waypoints) == 2


@pytest.mark.parametrize("rows", [
    [(0, 0, 5), (12, 1, 4)],                      # two separate disks
    [(0, 0, 5), (6, 2, 4)],                       # overlapping pair
    [(0, 0, 5), (6, 2, 4), (3, -5, 3)],           # three overlapping
    [(0, 3, 4), (0, -3, 4), (8, 0, 2), (-7, 6, 3)],  # a gap too narrow to pass
])
def test_exact_planner_matches_brute_force(rows):
    d = disks(*rows)
    s, g = (-15.0, 0.5), (18.0, -0.5)
    r = visibility_path(s, g, d)
    brute = brute_force_length(s, g, d)
    assert r.optimal_length <= brute * (1 + 1e-12)
    assert r.optimal_length == pytest.approx(brute, rel=2e-5)
    assert penetration(r.waypoints, d) <= 1e-6
    np.testing.assert_allclose(r.waypoints[0], s)
    np.testing.assert_allclose(r.waypoints[-1], g)


def test_walled_in_goal_is_reported():
    ring = [(5 * math.cos(a), 5 * math.sin(a), 1.5) for a in np.linspace(0, 2 * math.pi, 13)[:-1]]
    r = visibility_path([20, 0], [0, 0], disks(*ring))
    assert not r.success and "cannot be reached" in r.message


@settings(max_examples=25, deadline=None)
@given(st.lists(st.tuples(st.floats(-8, 8), st.floats(-6, 6), st.floats(0.5, 4)),
                min_size=1, max_size=5))
def test_exact_planner_property(rows):
    d = disks(*rows)
    s, g = np.array([-15.0, 0.3]), np.array([15.0, -0.2])
    r = visibility_path(s, g, d)
    assert r.success
    assert r.optimal_length >= math.hypot(*(g - s)) - 1e-9
    assert penetration(r.waypoints, d) <= 1e-6
    assert r.optimal_length <= brute_force_length(s, g, d, n=180) * (1 + 1e-12)


@settings(max_examples=40, deadline=None)
@given(st.lists(st.tuples(st.floats(-6, 6), st.floats(-6, 6), st.floats(1.0, 3.5)),
                min_size=3, max_size=9))
def test_separation_agrees_with_the_exact_planner(rows):
    from docopt_cli.planning.visibility import _graph, separated

    d = disks(*rows)
    s, g = np.array([0.0, 0.0]), np.array([20.0, 0.5])
    if (np.hypot(*(d.centers - s).T) <= d.radii * (1 + 1e-9)).any():
        return  # the start inside a disk is rejected before planning; on a circle, see below
    # Reference: the complete tangent graph over all disks, no pruning.
    assert separated(s, g, d) == (_graph(s, g, d, math.inf) is None)


def dense_city(seed):
    return random_city(2000, (10000, 5000), (20, 80), (200, 400), np.random.default_rng(seed))


DENSE_SEED = yaml.safe_load((Path(__file__).parents[2] / "configs" / "city-dense.yaml")
                            .read_text())["city"]["random"]["seed"]


@pytest.mark.parametrize("seed", [DENSE_SEED, 4])
def test_exact_paths_through_dense_cities_are_collision_free(seed):
    # About 980 blocking disks: the collision tests go through the grid broad phase (a broad
    # phase that loses candidates let this path into a building by 27 m). Checked exactly,
    # against every cylinder that reaches the flight altitude.
    city = dense_city(seed)
    d = blocking_disks(city, 300.0)
    assert containing_disk(d, START) is None and containing_disk(d, GOAL) is None
    r = visibility_path(START, GOAL, d)
    assert r.success
    tall = city.height >= 300.0
    centers = np.column_stack([city.x[tall], city.y[tall]])
    assert path_penetration(r.waypoints, centers, city.radius[tall]) <= 1e-6
    assert math.hypot(*(GOAL - START)) < r.optimal_length <= r.length


@pytest.mark.xfail(strict=True, reason="known limitation: a start (or goal) exactly on a circle "
                   "has no tangent points, so the tangent graph has no edge from it")
def test_start_on_a_circle_with_the_goal_behind_it():
    # Start on the circle of the disk (0, 1, 1), goal (20, 0.5) beyond it: the shortest path
    # follows the circle to the tangent from the goal. plan_route accepts such a start (it is
    # not strictly inside), but the exact planner reports the goal walled in. (Found by
    # hypothesis in test_separation_agrees_with_the_exact_planner, with the start on two
    # coincident disks.)
    r = visibility_path([0.0, 0.0], [20.0, 0.5], disks((0, 1, 1)))
    assert r.success and r.optimal_length > math.hypot(20.0, 0.5)
