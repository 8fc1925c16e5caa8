"""RRT*, informed RRT* and shortcutting: collision-free paths close to the exact optimum."""

from __future__ import annotations

import numpy as np
import pytest

from docopt_cli.planning.city import City, blocking_disks, planning_area
from docopt_cli.planning.rrt import rrt_star, shortcut
from docopt_cli.planning.visibility import visibility_path
from tests.planning.common import GOAL, START, paper_city, penetration


@pytest.mark.parametrize("seed", [1, 2])
@pytest.mark.parametrize("algorithm", ["rrt_star", "informed_rrt_star"])
def test_rrt_paths_are_collision_free(seed, algorithm):
    city, d = paper_city(seed)
    r = rrt_star(START, GOAL, d, planning_area(city, START, GOAL), samples=400,
                 rng=np.random.default_rng(seed), informed=algorithm == "informed_rrt_star")
    assert r.success
    np.testing.assert_allclose(r.waypoints[0], START)
    np.testing.assert_allclose(r.waypoints[-1], GOAL)
    assert penetration(r.waypoints, d, spacing=1.0) <= 1e-6
    assert r.tree.shape[1:] == (2, 2)


@pytest.mark.parametrize("seed", [2, 4, 6])
def test_rrt_star_with_shortcut_within_one_percent(seed):
    # Issue 3: a few thousand samples plus shortcutting come within 1 % of the exact optimum.
    city, d = paper_city(seed)
    exact = visibility_path(START, GOAL, d)
    r = rrt_star(START, GOAL, d, planning_area(city, START, GOAL), samples=3000,
                 rng=np.random.default_rng(seed), do_shortcut=True)
    assert r.success
    assert exact.optimal_length <= r.length * (1 + 1e-9)
    assert r.length <= exact.optimal_length * 1.01
    assert penetration(r.waypoints, d, spacing=1.0) <= 1e-6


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
    assert penetration(short, d, spacing=1.0) <= 1e-6
    assert np.hypot(*np.diff(short, axis=0).T).sum() <= r.length + 1e-9


def test_no_path_within_budget():
    wall = City(np.full(40, 5000.0), np.linspace(0, 5000, 40), np.full(40, 80.0),
                np.full(40, 400.0), (10000, 5000))
    d = blocking_disks(wall, 300.0)
    r = rrt_star(START, GOAL, d, planning_area(wall, START, GOAL), samples=50,
                 rng=np.random.default_rng(0))
    assert not r.success and "no path" in r.message
