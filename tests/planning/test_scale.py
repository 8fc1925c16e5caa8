"""Metropolitan scale (issue 11) and the planners' limits (issue 10, items 2, 3 and 12): the
exact planner against brute force on a small city, work that follows the route and not the
city, memory limits, time budgets (on a fake clock: no timed assertions), the padded default
area."""

from __future__ import annotations

import math

import numpy as np
import pytest

from docopt_cli.planning.cities import City, blocking_disks, planning_area, random_city
from docopt_cli.planning.exact import visibility_path
from docopt_cli.planning.exact.disks import separated
from docopt_cli.planning.obstacles.disks import Disks
from docopt_cli.planning.plan import PlannerSettings, PlanningError, plan_route
from docopt_cli.planning.sampling.rrt import rrt_star
from tests.brute_planning import brute_force_shortest_length, path_penetration
from tests.problems import E430, E430_COSTS, e430_problem


def test_exact_path_equals_brute_force_on_a_small_city():
    # A city small enough for CI (30 cylinders in 1.2 km x 0.6 km, radius 20-60 m; about 15
    # block the flight), corner to corner. Reference (tests/brute_planning.py, independent):
    # polygons circumscribing the disks give an upper bound, inscribed ones a lower bound;
    # with 128 sides they are about 1e-4 apart, and the exact length lies between them.
    city = random_city(30, (1200, 600), (20, 60), (200, 400), np.random.default_rng(5))
    d = blocking_disks(city, 300.0)
    s, g = np.array([5.0, 5.0]), np.array([1195.0, 595.0])
    r = visibility_path(s, g, d)
    n = 128
    upper = brute_force_shortest_length(s, g, d.centers, d.radii, n=n)
    lower = brute_force_shortest_length(s, g, d.centers, d.radii * math.cos(math.pi / n), n=n)
    assert r.success and r.obstacles_considered >= 3  # the straight line is well blocked
    assert lower * (1 - 1e-12) <= r.optimal_length <= upper * (1 + 1e-12)
    assert upper - lower < 2e-4 * upper
    assert path_penetration(r.waypoints, d.centers, d.radii) <= 1e-6


def _corridor_city(rng, n, half_width, length):
    """Cylinders that all block the flight, uniform in a band along the x axis."""
    x = rng.uniform(0.0, length, n)
    y = rng.uniform(-half_width, half_width, n)
    return x, y, rng.uniform(20.0, 60.0, n)


def test_work_follows_the_route_not_the_city():
    # A fixed route through a 4 km band of 400 cylinders; then ten times as many cylinders
    # (4,000) far from it (more than 2 km off the band). The exact planner must find the same
    # path, and take the same number of disks into account (the relaxation only adds disks
    # its paths enter or pass close to), with the same graph: its work follows the route.
    rng = np.random.default_rng(7)
    x, y, r = _corridor_city(rng, 400, 400.0, 4000.0)
    s, g = np.array([-100.0, 0.0]), np.array([4100.0, 0.0])
    base = Disks(np.column_stack([x, y]), r, np.arange(len(r)))
    far_x = rng.uniform(-4000.0, 8000.0, 4000)
    far_y = rng.choice([-1.0, 1.0], 4000) * rng.uniform(2500.0, 8000.0, 4000)
    big = Disks(np.concatenate([base.centers, np.column_stack([far_x, far_y])]),
                np.concatenate([r, rng.uniform(20.0, 60.0, 4000)]), np.arange(4400))
    a = visibility_path(s, g, base)
    b = visibility_path(s, g, big)
    assert a.success and b.success
    assert b.optimal_length == pytest.approx(a.optimal_length, rel=1e-12)
    assert a.obstacles_considered > 20
    assert b.obstacles_considered == a.obstacles_considered
    assert b.tree_size == a.tree_size
    assert not separated(s, g, big)


def test_exact_planner_refuses_beyond_its_memory_limit():
    # Issue 10 item 12: a limit too small for the graph stops the planner with a message that
    # says what was too big, never a MemoryError; plan_route makes it a PlanningError (exit 3).
    city = random_city(2000, (10000, 5000), (20, 80), (200, 400), np.random.default_rng(2))
    d = blocking_disks(city, 300.0)
    s, g = np.array([200.0, 4800.0]), np.array([9800.0, 100.0])
    from docopt_cli.planning.exact import disks as v

    # Room for the city's index, the working memory and a chunk of candidates, and for 200
    # segments of the graph (this route needs over a thousand): refused while building it.
    room = v.WORK_BYTES + v.DISK_BYTES * len(d) + 2000 * v.CANDIDATE_BYTES + \
        200 * v.SEGMENT_BYTES
    r = visibility_path(s, g, d, memory_limit=room)
    assert not r.success and "planner.memory_limit" in r.message and "segments" in r.message
    assert visibility_path(s, g, d, memory_limit=50e6).success
    with pytest.raises(PlanningError, match="memory_limit"):
        plan_route(E430, E430_COSTS, e430_problem().mission, s, g, city,
                   PlannerSettings(algorithm="visibility", memory_limit=1e6))
    with pytest.raises(PlanningError, match="memory_limit"):
        plan_route(E430, E430_COSTS, e430_problem().mission, s, g, city,
                   PlannerSettings(algorithm="rrt_star", samples=10_000_000,
                                   memory_limit=1e8))


def test_rrt_star_with_a_time_budget_stops_where_memory_runs_out():
    city = random_city(500, (10000, 5000), (20, 80), (200, 400), np.random.default_rng(1))
    d = blocking_disks(city, 300.0)
    r = rrt_star((200.0, 4800.0), (9800.0, 100.0), d, planning_area(city, 0, 0),
                 samples=10_000_000, time_limit=30.0, memory_limit=300 * 160,
                 rng=np.random.default_rng(0))
    assert r.tree_size <= 300
    if not r.success:
        assert "memory_limit" in r.message


class FakeClock:
    """``time.perf_counter`` that advances a fixed step at every call (deterministic)."""

    def __init__(self, step):
        self.now, self.step = 0.0, step

    def perf_counter(self):
        self.now += self.step
        return self.now


@pytest.mark.parametrize("informed", [False, True])
def test_time_budget_holds_for_search_and_shortcut(informed, monkeypatch):
    # Issue 11: a time budget bounds sampling and shortcutting together. On a clock that
    # ticks 1 ms at each reading the planner must stop within the budget plus a few ticks,
    # having spent most of it sampling (informed RRT* spends its budget on samples first).
    from docopt_cli.planning.sampling import roadmap, rrt

    clock = FakeClock(1e-3)
    monkeypatch.setattr(rrt, "time", clock)
    monkeypatch.setattr(roadmap, "time", clock)  # informed: its first path, on the same clock
    city = random_city(500, (10000, 5000), (20, 80), (200, 400), np.random.default_rng(3))
    d = blocking_disks(city, 300.0)
    budget = 1.0
    r = rrt_star((200.0, 4800.0), (9800.0, 100.0), d, planning_area(city, 0, 0),
                 samples=10_000_000, time_limit=budget, informed=informed, do_shortcut=True,
                 rng=np.random.default_rng(3))
    assert r.success
    assert r.planning_time <= budget * 1.05
    sampled = r.history[-1, 2]  # elapsed (fake) time at the end of sampling
    assert 0.8 * budget <= sampled <= 0.9 * budget


def test_default_area_leaves_room_round_a_building_between_start_and_goal():
    # Issue 10 item 3: one building between start and goal and no extent: the bounding box of
    # the city, start and goal is exactly the building's height, so a sampling planner could
    # not pass it; padded, RRT* finds a path, no shorter than the exact one.
    city = City(np.array([500.0]), np.array([0.0]), np.array([50.0]), np.array([400.0]))
    d = blocking_disks(city, 300.0)
    area = planning_area(city, (0.0, 0.0), (1000.0, 0.0), d)
    assert area[1] <= -100.0 and area[3] >= 100.0
    route = plan_route(E430, E430_COSTS, e430_problem().mission, [0.0, 0.0], [1000.0, 0.0],
                       city, PlannerSettings(algorithm="rrt_star", samples=600, seed=0))
    exact = visibility_path([0.0, 0.0], [1000.0, 0.0], d).optimal_length
    assert route.path.length >= exact * (1 - 1e-12)


def test_a_million_buildings_build_and_index():
    # city.random accepts a million buildings (config) and the city and its disks build; the
    # redundant-disk removal agrees with its definition on a sample (no disk kept inside
    # another).
    from docopt_cli.config.plan import RandomCityConfig

    cfg = RandomCityConfig(buildings=1_000_000, extent=[100_000, 100_000], radius=[20, 80],
                           height=[200, 400], seed=1)
    city = random_city(cfg.buildings, cfg.extent, cfg.radius, cfg.height,
                       np.random.default_rng(cfg.seed))
    d = blocking_disks(city, 300.0)
    assert 400_000 < len(d) < 600_000
    pairs = d.tree.query_pairs(60.0, output_type="ndarray")
    dist = np.hypot(*(d.centers[pairs[:, 0]] - d.centers[pairs[:, 1]]).T)
    inside = (dist + np.minimum(d.radii[pairs[:, 0]], d.radii[pairs[:, 1]])
              <= np.maximum(d.radii[pairs[:, 0]], d.radii[pairs[:, 1]]))
    assert not inside.any()


def test_near_optimal_segments_change_the_rounds_never_the_path():
    # Testing the round's near-optimal segments against the city only adds disks to the
    # relaxation sooner: the same exact length, in no more rounds (on these dense cities,
    # fewer on at least one), and always the brute force's bounds.
    fewer = False
    for seed in range(4):
        city = random_city(300, (3000, 1500), (20, 80), (200, 400), np.random.default_rng(seed))
        d = blocking_disks(city, 300.0)
        s, g = np.array([30.0, 1470.0]), np.array([2970.0, 30.0])
        if any(np.hypot(*(d.centers - p).T).min() < d.radii.max() + 1 for p in (s, g)):
            continue
        path_only = visibility_path(s, g, d, near_slack=0.0)
        near = visibility_path(s, g, d, near_slack=1e-3)
        assert path_only.success and near.success
        assert near.optimal_length == pytest.approx(path_only.optimal_length, rel=1e-12)
        rounds = [int(r.message.split("(")[1].split()[0]) for r in (path_only, near)]
        assert rounds[1] <= rounds[0]
        fewer |= rounds[1] < rounds[0]
        assert path_penetration(near.waypoints, d.centers, d.radii) <= 1e-6
    assert fewer


def test_near_optimal_segments_include_the_rounds_own_path():
    # The selection of segments on paths at most (1 + slack) times the round's optimum, from
    # the costs to and from every node: the round's own path is on such a path (slack 0), so
    # each of its free segments is marked verified and the disks its segments enter are
    # exactly those the path check finds on its segments.
    from docopt_cli.planning.costs import GraphCosts
    from docopt_cli.planning.exact import disks as v

    city = random_city(300, (3000, 1500), (20, 80), (200, 400), np.random.default_rng(1))
    d = blocking_disks(city, 300.0)
    s, g = np.array([30.0, 1470.0]), np.array([2970.0, 30.0])
    relax = v._Relaxation(s, g, d, GraphCosts(None), None, 0)
    relax.add(d.entered(s[None], g[None]))
    relax.rebuild(1.01 * math.hypot(*(g - s)))
    checked = 0
    for _ in range(6):
        found = relax.solve()
        assert found is not None
        cost, _length, steps, nodes = found
        path, xy, _ = nodes
        ends = [(xy[a], xy[b]) for (a, b), how in zip(zip(path[:-1], path[1:]), steps)
                if how[0] == "segment"]
        on_path = []
        for p, q in ends:
            same = (np.all(relax.P == p, axis=1) & np.all(relax.Q == q, axis=1)) | \
                (np.all(relax.P == q, axis=1) & np.all(relax.Q == p, axis=1))
            on_path.append(np.flatnonzero(same))
        hit = relax.near_optimal_entered(cost, 0.0)
        # ... and little else: most segments of the graph are on no optimal path.
        assert relax.verified.sum() < 0.2 * len(relax.length)
        seg_hits = d.entered(np.array([p for p, _ in ends]), np.array([q for _, q in ends]))
        seg_hits = seg_hits[~relax.in_s[seg_hits]]
        assert set(seg_hits.tolist()) <= set(hit.tolist())
        for k, (p, q) in zip(on_path, ends):
            free = d.entered(p[None], q[None]).size == 0
            assert relax.verified[k].all() == free
            checked += 1
        whole = relax.entered(steps, nodes)
        if whole.size == 0:
            break
        relax.add(np.union1d(whole, hit))
    assert checked >= 10
