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

from docopt_cli.planning.cities import blocking_disks, containing_disk, random_city
from docopt_cli.planning.exact import visibility_path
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


@settings(max_examples=20, deadline=None)
@given(st.lists(st.tuples(st.floats(-6, 6), st.floats(-6, 6), st.floats(1.0, 3.5)),
                min_size=3, max_size=8))
def test_separation_agrees_with_brute_force(rows):
    from docopt_cli.planning.exact.disks import separated

    d = disks(*rows)
    s, g = np.array([0.0, 0.0]), np.array([20.0, 0.5])
    if (np.hypot(*(d.centers - s).T) <= d.radii * (1 + 1e-9)).any():
        return  # the start inside a disk is rejected before planning (on a circle: below)
    # Reference (tests/brute_planning.py, independent code): polygons circumscribing the disks,
    # which close gaps a little early, and inscribed in them, which open them a little late.
    # Where the two agree, whether the goal can be reached is settled.
    n = 64
    outer = brute_force_shortest_length(s, g, d.centers, d.radii, n=n)
    inner = brute_force_shortest_length(s, g, d.centers, d.radii * math.cos(math.pi / n), n=n)
    if math.isinf(outer) != math.isinf(inner):
        return
    assert separated(s, g, d) == math.isinf(outer)
    assert visibility_path(s, g, d).success == math.isfinite(outer)


def dense_city(seed):
    return random_city(2000, (10000, 5000), (20, 80), (200, 400), np.random.default_rng(seed))


DENSE_SEED = yaml.safe_load((Path(__file__).parents[3] / "configs" / "city-dense.yaml")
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


def test_start_on_a_circle_with_the_goal_behind_it():
    # Issue 10 item 2: a start exactly on a circle is outside; the shortest path follows the
    # circle to the tangent from the goal. (Found by hypothesis with the start on two
    # coincident disks; a strict xfail before the start became a node of its circle.)
    r = visibility_path([0.0, 0.0], [20.0, 0.5], disks((0, 1, 1)))
    assert r.success and r.optimal_length > math.hypot(20.0, 0.5)
    # Closed form: the goal's tangent to the unit circle about (0, 1), then the arc to the
    # start at its bottom (angle -90 deg): sqrt(|g - c|^2 - 1) + (turn from -90 deg).
    g, c = np.array([20.0, 0.5]), np.array([0.0, 1.0])
    dist = math.hypot(*(g - c))
    base = math.atan2(*(g - c)[::-1])
    tangent_angle = base - math.acos(1.0 / dist)  # the lower tangent point
    arc = tangent_angle - (-math.pi / 2)
    assert r.optimal_length == pytest.approx(math.sqrt(dist * dist - 1) + arc, rel=1e-12)
    assert penetration(r.waypoints, disks((0, 1, 1))) <= 1e-9


def test_goal_on_a_circle_issue_example():
    # Issue 10 item 2's example: one disk (500, 0, r 50), start (0, 0), goal (530, 40) on its
    # circle (|(30, 40)| = 50): reported walled in before. Closed form: the tangent from the
    # start, sqrt(500^2 - 50^2), then the arc from the upper tangent point (180 - acos(0.1)
    # degrees) down to the goal's angle atan2(40, 30).
    r = visibility_path([0.0, 0.0], [530.0, 40.0], disks((500, 0, 50)))
    arc = math.pi - math.acos(0.1) - math.atan2(40, 30)
    assert r.success
    assert r.optimal_length == pytest.approx(math.sqrt(500 ** 2 - 50 ** 2) + 50 * arc, rel=1e-12)
    np.testing.assert_allclose(r.waypoints[-1], [530.0, 40.0])


@pytest.mark.parametrize("gap", [0.0, 1e-8, -1e-8])
def test_touching_disks_close_the_passage(gap):
    # Issue 10 item 2: disks that touch (or nearly: a gap or an overlap below the tolerance)
    # close the passage between them, for every planner. Two unit disks about (0, +-(1 +
    # gap/2)) touch at the origin; the straight line from (-5, 0) to (5, 0) grazes both there.
    # Closed form around the top: two tangents of length sqrt(|s - c|^2 - 1) and the arc
    # between the upper tangent points (at 90 deg +- their angle from the top).
    from docopt_cli.planning.cities import City, blocking_disks
    from docopt_cli.planning.exact.disks import separated
    from docopt_cli.planning.sampling.rrt import rrt_star

    h = 1.0 + gap / 2
    city = City(np.array([0.0, 0.0]), np.array([h, -h]), np.array([1.0, 1.0]),
                np.array([400.0, 400.0]))
    d = blocking_disks(city, 300.0)
    s, g = np.array([-5.0, 0.0]), np.array([5.0, 0.0])
    r = visibility_path(s, g, d)
    c = np.array([0.0, h])
    dist = math.hypot(*(c - s))
    t_angle = (math.atan2(*(s - c)[::-1]) - math.acos(1.0 / dist)) % (2 * math.pi)
    arc = 2 * (t_angle - math.pi / 2)
    assert r.optimal_length == pytest.approx(2 * math.sqrt(dist * dist - 1) + arc, rel=1e-6)
    rr = rrt_star(s, g, d, (-8.0, -8.0, 8.0, 8.0), samples=300, rng=np.random.default_rng(0))
    assert rr.success and rr.length >= r.optimal_length * (1 - 1e-9)
    # A ring of twelve touching disks walls in its centre.
    k = np.arange(12) * (2 * math.pi / 12)
    radius = 1.5 / math.sin(math.pi / 12) + gap / (2 * math.sin(math.pi / 12))
    ring = City(radius * np.cos(k), radius * np.sin(k), np.full(12, 1.5), np.full(12, 400.0))
    dr = blocking_disks(ring, 300.0)
    assert separated([20.0, 0.0], [0.0, 0.0], dr)
    assert not visibility_path([20.0, 0.0], [0.0, 0.0], dr).success


@pytest.mark.parametrize("seed", [1, 3])
def test_start_on_a_building_in_a_city_is_never_beaten(seed):
    # Issue 10 item 2, in a city: a start exactly on the circle of a building gave a path 13.5 %
    # longer than informed RRT*'s (suboptimality -0.119). On the circle of the blocking disk
    # nearest the paper's start, at the point facing the goal's side, the exact path must be
    # no longer than any collision-free path RRT* finds, and free.
    from docopt_cli.planning.cities import planning_area
    from docopt_cli.planning.sampling.rrt import rrt_star
    from tests.planning.common import paper_city

    city, d = paper_city(seed)
    k = int(np.argmin(np.hypot(*(d.centers - START).T)))
    toward = (GOAL - d.centers[k]) / np.hypot(*(GOAL - d.centers[k]))
    s = d.centers[k] + d.radii[k] * toward
    assert containing_disk(d, s) is None  # not inside a neighbouring disk
    exact = visibility_path(s, GOAL, d)
    assert exact.success
    r = rrt_star(s, GOAL, d, planning_area(city, s, GOAL), samples=1500, informed=True,
                 do_shortcut=True, rng=np.random.default_rng(seed))
    assert r.success
    assert exact.optimal_length <= r.length * (1 + 1e-9)
    assert penetration(exact.waypoints, d) <= 1e-6
