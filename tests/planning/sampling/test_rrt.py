"""RRT*, informed RRT* and shortcutting: collision-free paths close to the exact optimum."""

from __future__ import annotations

import math

import numpy as np
import pytest

from docopt_cli.planning.cities import City, blocking_disks, planning_area
from docopt_cli.planning.costs import LengthCost
from docopt_cli.planning.exact import visibility_path
from docopt_cli.planning.paths import path_length
from docopt_cli.planning.sampling.rrt import rrt_star
from docopt_cli.planning.sampling.shortcut import shortcut
from tests.brute_planning import path_penetration, segment_penetration
from tests.planning.common import GOAL, START, disks, paper_city


def penetration(waypoints, d):
    return path_penetration(waypoints, d.centers, d.radii)


@pytest.mark.parametrize("seed", [1, 2])
@pytest.mark.parametrize("algorithm", ["rrt_star", "informed_rrt_star"])
def test_rrt_paths_are_collision_free(seed, algorithm):
    city, d = paper_city(seed)
    r = rrt_star(START, GOAL, d, planning_area(city, START, GOAL), samples=400,
                 rng=np.random.default_rng(seed), informed=algorithm == "informed_rrt_star")
    assert r.success
    np.testing.assert_allclose(r.waypoints[0], START)
    np.testing.assert_allclose(r.waypoints[-1], GOAL)
    assert penetration(r.waypoints, d) <= 1e-6
    assert r.tree.shape[1:] == (2, 2)


@pytest.mark.parametrize("seed", [2, 4, 6])
def test_rrt_star_with_shortcut_within_one_percent(seed):
    # Issue 3: a few thousand samples plus shortcutting come within 1 % of the exact optimum
    # (2,000 here: 0.001-0.07 % on these cities; docs/performance.md quotes 3,000).
    city, d = paper_city(seed)
    exact = visibility_path(START, GOAL, d)
    r = rrt_star(START, GOAL, d, planning_area(city, START, GOAL), samples=2000,
                 rng=np.random.default_rng(seed), do_shortcut=True)
    assert r.success
    assert exact.optimal_length <= r.length * (1 + 1e-9)
    assert r.length <= exact.optimal_length * 1.01
    assert penetration(r.waypoints, d) <= 1e-6


def test_more_samples_never_worse():
    # Same seed: the first samples are the same, and rewiring only lowers costs.
    city, d = paper_city(2)
    r = rrt_star(START, GOAL, d, planning_area(city, START, GOAL), samples=1500,
                 rng=np.random.default_rng(3), batch=10)
    best = r.history[:, 1]
    found = np.isfinite(best)
    assert found[-1] and np.all(found[np.argmax(found):])  # once found, a path stays
    assert np.all(np.diff(best[found]) <= 1e-9)


def test_shortcut_keeps_path_free_and_never_longer():
    city, d = paper_city(1)
    r = rrt_star(START, GOAL, d, planning_area(city, START, GOAL), samples=300,
                 rng=np.random.default_rng(0))
    short = shortcut(r.waypoints, d)
    assert penetration(short, d) <= 1e-6
    assert np.hypot(*np.diff(short, axis=0).T).sum() <= r.length + 1e-9


def test_no_path_within_budget():
    wall = City(np.full(40, 5000.0), np.linspace(0, 5000, 40), np.full(40, 80.0),
                np.full(40, 400.0), (10000, 5000))
    d = blocking_disks(wall, 300.0)
    r = rrt_star(START, GOAL, d, planning_area(wall, START, GOAL), samples=50,
                 rng=np.random.default_rng(0))
    assert not r.success and "no path" in r.message


# --- the tree itself -------------------------------------------------------------------------


def tree_path_sums(nodes, parent, per_metre):
    """Cost of each node recomputed from scratch: the edge costs summed along its chain of
    parents to the root (which also fails on a cycle)."""
    edge = per_metre * np.hypot(*(nodes[1:] - nodes[parent[1:]]).T)
    total = np.zeros(len(nodes))
    for i in range(1, len(nodes)):
        k, steps = i, 0
        while k != 0:
            total[i] += edge[k - 1]
            k = int(parent[k])
            steps += 1
            assert steps < len(nodes), "cycle in the tree"
    return total


@pytest.mark.parametrize(("seed", "per_metre"), [(1, 1.0), (2, 2.3e-5), (3, 1.0)])
def test_every_node_costs_its_parent_plus_the_edge(seed, per_metre):
    # RRT* invariants, recomputed from the returned tree: cost(node) = cost(parent) + edge and
    # = the sum of the edges to the root (a rewire that does not carry its cost change to the
    # subtree breaks both); every edge is collision-free.
    city, d = paper_city(seed)
    r = rrt_star(START, GOAL, d, planning_area(city, START, GOAL), samples=400,
                 rng=np.random.default_rng(seed), edge_cost=LengthCost(per_metre))
    nodes, parent, cost = r.tree_nodes, r.tree_parent, r.tree_cost
    assert len(nodes) == len(parent) == len(cost) == r.tree_size > 100
    np.testing.assert_array_equal(nodes[0], START)
    assert parent[0] == -1 and cost[0] == 0
    assert np.all((parent[1:] >= 0) & (parent[1:] < len(nodes)))
    edge = per_metre * np.hypot(*(nodes[1:] - nodes[parent[1:]]).T)
    np.testing.assert_allclose(cost[1:], cost[parent[1:]] + edge, rtol=1e-9)
    np.testing.assert_allclose(cost, tree_path_sums(nodes, parent, per_metre), rtol=1e-9)
    for a, b in zip(nodes[1:], nodes[parent[1:]]):
        assert segment_penetration(a, b, d.centers, d.radii) <= 1e-6


class ScriptedRng:
    """Stands in for numpy's Generator: uniform samples come from a script of points, keyed by
    the bounds asked for (x or y of the area), so that a test chooses the tree's nodes."""

    def __init__(self, points, area):
        self.x = [p[0] for p in points]
        self.y = [p[1] for p in points]
        self.area = area

    def uniform(self, low=0.0, high=1.0):
        xmin, ymin, xmax, ymax = self.area
        if (low, high) == (xmin, xmax):
            return self.x.pop(0)
        if (low, high) == (ymin, ymax):
            return self.y.pop(0)
        assert (low, high) == (0.0, 1.0)
        return 0.5  # the goal-bias draw (goal_bias=0: never the goal)


def test_rewiring_moves_every_neighbour_it_improves():
    # A disk at (50, 0), r = 10, hides (100, -3) and (100, 3) from the start; they first hang
    # off (50, 20). The last node, (50, -15), sees the start and both of them, and is the
    # shorter way to each: |S N4| + |N4 N2| = 52.20 + 51.42 < 108.89 via (50, 20), and
    # 52.20 + 53.14 < 106.66. Rewiring must move both (the steering and rewiring radii exceed
    # the area, so every node is a neighbour).
    area = (-20.0, -60.0, 220.0, 60.0)
    pts = [(50.0, 20.0), (100.0, -3.0), (100.0, 3.0), (50.0, -15.0)]
    r = rrt_star((0.0, 0.0), (200.0, 0.0), disks((50, 0, 10)), area, samples=len(pts),
                 rng=ScriptedRng(pts, area), sampling="uniform", goal_bias=0.0, steer=1000.0,
                 rewire_factor=100.0)
    np.testing.assert_array_equal(r.tree_nodes, [(0, 0)] + pts)
    n4 = np.array(pts[3])
    np.testing.assert_array_equal(r.tree_parent, [-1, 0, 4, 4, 0])
    for k in (2, 3):
        want = math.hypot(*n4) + math.hypot(*(np.array(pts[k - 1]) - n4))
        assert r.tree_cost[k] == pytest.approx(want, rel=1e-12)


@pytest.mark.parametrize("seed", [1, 2, 3])
def test_paper_setting_is_near_the_exact_optimum(seed):
    # The paper's setting (250 Gaussian samples) on its city: about 2 % over the exact
    # shortest path (docs/plan.md); a broken rewiring or parent choice costs much more.
    city, d = paper_city(seed)
    exact = visibility_path(START, GOAL, d).optimal_length
    r = rrt_star(START, GOAL, d, planning_area(city, START, GOAL), samples=250,
                 rng=np.random.default_rng(seed))
    assert r.success
    assert exact * (1 - 1e-12) <= r.length < 1.05 * exact


# --- informed RRT* with shortcutting keeps its best ------------------------------------------


@pytest.mark.parametrize(("seed", "samples"), [(6, 1000)])
def test_informed_shortcut_returns_the_best_path_it_has_seen(seed, samples, monkeypatch):
    # Every path that the planner shortens, during the run (each new best tree path) and at
    # the end (the candidates), is recorded; none may be shorter than the one returned, and
    # the best cost reported after each sample never rises.
    from docopt_cli.planning.sampling import rrt

    seen = []

    def recording(waypoints, obstacles, **kw):
        out = shortcut(waypoints, obstacles, **kw)
        seen.append(path_length(out))
        return out

    monkeypatch.setattr(rrt, "shortcut", recording)
    city, d = paper_city(seed)
    r = rrt_star(START, GOAL, d, planning_area(city, START, GOAL), samples=samples,
                 rng=np.random.default_rng(seed), informed=True, do_shortcut=True, batch=1)
    assert r.success and len(seen) > 5
    assert r.length <= min(seen) * (1 + 1e-12)
    best = r.history[:, 1]
    found = np.isfinite(best)
    assert np.all(np.diff(best[found]) <= 1e-9 * best[found][1:])
    assert r.cost <= best[-1] * (1 + 1e-9)
