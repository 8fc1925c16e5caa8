"""The informed batch roadmap (planning/roadmap.py), informed RRT*'s first path: its samples
(uniform in the ellipse, inside the area), its paths (collision-free by independent
geometry, never shorter than the exact optimum and close to it), its any-angle rounds, the
incumbent it never loses, the widening of the first ellipse, its budgets, and its use by
informed RRT*."""

from __future__ import annotations

import math

import numpy as np
import pytest

from docopt_cli.planning.cities import planning_area
from docopt_cli.planning.exact import visibility_path
from docopt_cli.planning.obstacles.disks import Disks
from docopt_cli.planning.paths import path_length
from docopt_cli.planning.sampling import roadmap, rrt
from docopt_cli.planning.sampling.informed import ellipse_points
from docopt_cli.planning.sampling.roadmap import _unique_edges, roadmap_path
from docopt_cli.planning.sampling.rrt import rrt_star
from docopt_cli.planning.sampling.shortcut import shortcut
from tests.planning.common import GOAL, START, paper_city
from tests.planning.sampling.test_rrt_connect import assert_flyable, walled_goal


def shorten_for(obstacles):
    return lambda w, until: shortcut(w, obstacles, deadline=until)


# --- samples ---------------------------------------------------------------------------------


@pytest.mark.parametrize("c_over", [1.02, 1.5, 30.0])
def test_ellipse_points_are_uniform_in_the_ellipse_within_the_area(c_over):
    # A 5 km line at 0.6, 0.8; the ellipse |x - s| + |x - g| <= c: narrow (sampled directly),
    # wide, and far larger than the area (the area sampled, the ellipse's points kept).
    s, g = np.array([0.0, 0.0]), np.array([3000.0, 4000.0])
    c = 5000.0 * c_over
    area = (-1000.0, -1000.0, 4000.0, 5000.0)
    p = ellipse_points(s, g, c, area, 20000, np.random.default_rng(0))
    assert len(p) == 20000
    assert (np.hypot(*(p - s).T) + np.hypot(*(p - g).T) <= c * (1 + 1e-12)).all()
    assert ((p[:, 0] >= area[0]) & (p[:, 0] <= area[2]) & (p[:, 1] >= area[1])
            & (p[:, 1] <= area[3])).all()
    if c_over == 1.02:  # wholly inside the area: the moments of a uniform ellipse
        u = np.array([0.6, 0.8])
        along, across = (p - 0.5 * (s + g)) @ u, (p - 0.5 * (s + g)) @ np.array([-0.8, 0.6])
        a, b = c / 2, math.sqrt(c * c - 5000.0 ** 2) / 2
        assert abs(along.mean()) < 0.02 * a and abs(across.mean()) < 0.02 * b
        assert along.std() == pytest.approx(a / 2, rel=0.02)
        assert across.std() == pytest.approx(b / 2, rel=0.02)
    else:  # uniform over the part of the area inside: equal counts in equal boxes
        inside = np.hypot(*(p - s).T) + np.hypot(*(p - g).T) <= c
        assert inside.all()
        if c_over == 30.0:  # the ellipse holds the whole area
            counts, _, _ = np.histogram2d(p[:, 0], p[:, 1], bins=4,
                                          range=[[area[0], area[2]], [area[1], area[3]]])
            assert counts.min() > 0.9 * 20000 / 16 and counts.max() < 1.1 * 20000 / 16


def test_ellipse_points_clipped_by_the_area_stay_inside_it():
    # An ellipse smaller than the area (sampled directly) that sticks out of it on one side.
    s, g = np.array([0.0, 0.0]), np.array([5000.0, 0.0])
    area = (-500.0, -200.0, 5500.0, 3000.0)
    c = 5000.0 * 1.05
    p = ellipse_points(s, g, c, area, 5000, np.random.default_rng(1))
    assert len(p) == 5000
    assert (p[:, 1] >= -200.0).all() and p[:, 1].min() < -150.0
    assert (np.hypot(*(p - s).T) + np.hypot(*(p - g).T) <= c * (1 + 1e-12)).all()


def test_dedupe_drops_repeated_vertices_at_the_ends_too():
    way = np.array([[0.0, 0.0], [0.0, 0.0], [1.0, 1.0], [2.0, 2.0], [2.0, 2.0], [2.0, 2.0]])
    np.testing.assert_array_equal(roadmap._dedupe(way), [[0.0, 0.0], [1.0, 1.0], [2.0, 2.0]])


def test_unique_edges_drop_repeats_and_loops_in_either_direction():
    ea = np.array([0, 1, 2, 3, 3, 5])
    eb = np.array([1, 0, 2, 4, 4, 1])
    lo, hi = _unique_edges(ea, eb, 6)
    assert sorted(zip(lo.tolist(), hi.tolist(), strict=True)) == [(0, 1), (1, 5), (3, 4)]


# --- paths -----------------------------------------------------------------------------------


@pytest.mark.parametrize("seed", [1, 2, 3])
def test_roadmap_paths_are_free_and_close_to_the_optimum(seed):
    city, d = paper_city(seed)
    area = planning_area(city, START, GOAL)
    exact = visibility_path(START, GOAL, d).optimal_length
    r = roadmap_path(START, GOAL, d, area, rng=np.random.default_rng(seed), samples=24000,
                     shorten=shorten_for(d))
    assert r.success and r.planner == "roadmap"
    assert_flyable(r.waypoints, START, GOAL, d)
    assert r.length == pytest.approx(path_length(r.waypoints), rel=1e-12)
    # Never below the exact optimum (tests/brute_planning.py checks that planner); measured
    # 0.00003 %, 0.00017 % and 0.0018 % over it on seeds 1-3: bound at ten times the worst.
    assert exact * (1 - 1e-9) <= r.length <= exact * 1.0002
    assert r.samples == 24000 and len(r.history) == 2  # two batches
    assert r.history[-1, 1] == pytest.approx(r.length, rel=1e-12)


def test_any_angle_rounds_straighten_the_roadmap_path():
    # Without shortening, the roadmap's own path: the rounds make it far shorter than the
    # plain k-nearest path on the same samples (its zigzag: measured 1.2-1.7 % over the
    # optimum with 16 neighbours, 4.2-4.7 % with 8; 0.01-0.2 % after three rounds, on seeds
    # 1, 2 and 4), and it stays free.
    city, d = paper_city(4)
    area = planning_area(city, START, GOAL)
    exact = visibility_path(START, GOAL, d).optimal_length
    for neighbours in (8, 16):
        runs = {k: roadmap_path(START, GOAL, d, area, rng=np.random.default_rng(0),
                                samples=12000, rounds=k, neighbours=neighbours) for k in (0, 3)}
        for r in runs.values():
            assert r.success
            assert_flyable(r.waypoints, START, GOAL, d)
        plain, straight = runs[0].length / exact - 1, runs[3].length / exact - 1
        assert plain > 0.01  # a k-nearest roadmap path zigzags
        assert straight < 0.005 and straight < 0.2 * plain


def test_the_incumbent_is_kept_in_the_next_batch(monkeypatch):
    # Later batches of few samples cannot do better on their own; with the incumbent's
    # vertices and edges in their roadmaps their paths are never longer (without rounds or
    # shortening the incumbent is the roadmap's own path, one Dijkstra a batch).
    city, d = paper_city(6)
    area = planning_area(city, START, GOAL)
    lengths = []
    original = roadmap._dijkstra

    def spy(points, ea, eb, m):
        out = original(points, ea, eb, m)
        lengths.append(out[0][1])
        return out
    monkeypatch.setattr(roadmap, "_dijkstra", spy)
    r = roadmap_path(START, GOAL, d, area, rng=np.random.default_rng(1), samples=8000,
                     batch=1000, rounds=0)
    assert r.success and len(lengths) == 8
    found = [x for x in lengths if math.isfinite(x)]
    assert len(found) >= 4
    assert all(b <= a * (1 + 1e-12) for a, b in zip(found, found[1:], strict=False))
    assert found[-1] < found[0]  # and they do improve
    assert r.length == pytest.approx(found[-1], rel=1e-12)


def test_each_batch_after_a_path_samples_the_incumbents_ellipse(monkeypatch):
    # Informed sampling: once a path exists, the next batch's ellipse is that of the
    # incumbent, |x - s| + |x - g| <= its length (no wider: that would waste samples; no
    # narrower: that would exclude shorter paths).
    city, d = paper_city(2)
    area = planning_area(city, START, GOAL)
    sizes = []
    original = roadmap.ellipse_points

    def spy(s, g, c, area, m, rng):
        sizes.append(c)
        return original(s, g, c, area, m, rng)
    monkeypatch.setattr(roadmap, "ellipse_points", spy)
    r = roadmap_path(START, GOAL, d, area, rng=np.random.default_rng(4), samples=4000,
                     batch=1000, shorten=shorten_for(d))
    assert r.success and len(sizes) == len(r.history) == 4
    straight = math.hypot(*(GOAL - START))
    assert sizes[0] == pytest.approx(straight * (1 + roadmap.SLACK), rel=1e-12)
    for k in range(1, 4):
        best = r.history[k - 1, 1]
        if math.isfinite(best):
            assert sizes[k] == pytest.approx(best, rel=1e-12)
        else:  # still no path: the slack four times wider
            assert sizes[k] - straight == pytest.approx(
                roadmap.WIDEN * (sizes[k - 1] - straight), rel=1e-9)


def test_the_first_ellipse_widens_until_a_path_exists():
    # A wall across the line with its only gap 2 km off it: the first ellipses (1 %, 4 %, 16 %
    # over the straight 2 km) hold no path; a wider one does.
    ys = np.arange(-3000.0, 1800.0, 20.0)
    wall = np.column_stack([np.full(len(ys), 1000.0), ys])
    d = Disks(wall, np.full(len(ys), 15.0), np.arange(len(ys)))
    s, g = np.array([0.0, 0.0]), np.array([2000.0, 0.0])
    area = (-500.0, -3500.0, 2500.0, 3500.0)
    r = roadmap_path(s, g, d, area, rng=np.random.default_rng(0), samples=30000, batch=3000,
                     shorten=shorten_for(d))
    assert r.success
    assert_flyable(r.waypoints, s, g, d)
    # The way round the wall's end at y = 1800: at least 2 * hypot(1000, 1800).
    assert r.length >= 2 * math.hypot(1000.0, 1800.0 - 15.0) * (1 - 1e-9)
    failed = int(np.isinf(r.history[:, 1]).sum())
    assert failed >= 3


def test_no_path_is_reported_and_the_deadline_holds():
    import time

    d, s, g = walled_goal()
    t0 = time.perf_counter()
    r = roadmap_path(s, g, d, (0.0, 0.0, 1000.0, 1000.0), rng=np.random.default_rng(0),
                     deadline=t0 + 0.3)
    elapsed = time.perf_counter() - t0
    assert not r.success and "no path" in r.message
    # A batch is not interrupted; without the deadline (no sample budget) it would never end.
    # The bound is generous: a busy shared machine may stretch a batch several times over.
    assert r.samples > 0 and elapsed < 0.3 + 5.0
    with pytest.raises(ValueError, match="budget or a deadline"):
        roadmap_path(s, g, d, (0.0, 0.0, 1000.0, 1000.0), rng=np.random.default_rng(0))


class SlowObstacles:
    """Disks whose segment test takes (on a fake clock) 10 us a segment."""

    def __init__(self, disks, clock):
        self.disks, self.clock = disks, clock

    def contains(self, points):
        return self.disks.contains(points)

    def segments_blocked(self, a, b):
        self.clock.now += 1e-5 * len(a)
        return self.disks.segments_blocked(a, b)


def test_slow_edge_tests_keep_to_the_deadline(monkeypatch):
    # A batch's 12,000 samples make about 100,000 edges: 1 s of testing on this clock. They
    # are tested in chunks with the deadline checked between them: the roadmap stops within a
    # chunk of its 0.3 s deadline (the untested edges count as blocked, so any path it
    # returns is still free).
    from tests.planning.test_scale import FakeClock

    clock = FakeClock(1e-6)
    monkeypatch.setattr(roadmap, "time", clock)
    city, d = paper_city(1)
    area = planning_area(city, START, GOAL)
    r = roadmap_path(START, GOAL, SlowObstacles(d, clock), area, rng=np.random.default_rng(0),
                     deadline=0.3)
    assert clock.now <= 0.3 + 1e-5 * roadmap.EDGE_CHUNK + 0.01
    if r.success:
        assert_flyable(r.waypoints, START, GOAL, d)


def test_memory_limit_shrinks_the_roadmap():
    city, d = paper_city(1)
    area = planning_area(city, START, GOAL)
    limit = 2000 * roadmap.NODE_BYTES * roadmap.NEIGHBOURS
    r = roadmap_path(START, GOAL, d, area, rng=np.random.default_rng(0), samples=20000,
                     memory_limit=limit)
    assert r.tree_size <= 2000 + 2
    assert r.samples < 20000


def test_roadmap_avoids_polygons():
    shapely = pytest.importorskip("shapely")
    from docopt_cli.planning.obstacles.polygons import Polygons
    from tests.brute_polygons import random_polygons

    rng = np.random.default_rng(5)
    shapes = random_polygons(rng, 60, extent=1000.0, size=(20.0, 90.0))
    s, g = np.array([-40.0, 520.0]), np.array([1040.0, 480.0])
    polys = Polygons.from_rings([np.asarray(p.exterior.coords) for p in shapes])
    r = roadmap_path(s, g, polys, (-100.0, -100.0, 1100.0, 1100.0),
                     rng=np.random.default_rng(1), samples=6000, batch=3000,
                     shorten=shorten_for(polys))
    assert r.success
    np.testing.assert_array_equal(r.waypoints[0], s)
    np.testing.assert_array_equal(r.waypoints[-1], g)
    line = shapely.LineString(r.waypoints)
    for p in shapes:  # the planner's polygons are open but for 1e-6 m
        assert not line.relate_pattern(p.buffer(-1e-4, join_style="mitre"), "T********")


# --- in informed RRT* ------------------------------------------------------------------------


@pytest.fixture
def seen(monkeypatch):
    """The roadmap runs of informed RRT*, recorded."""
    runs = []
    original = rrt.roadmap_path

    def spy(*args, **kwargs):
        out = original(*args, **kwargs)
        runs.append(out)
        return out
    monkeypatch.setattr(rrt, "roadmap_path", spy)
    return runs


def test_informed_rrt_star_starts_from_the_roadmap_and_is_never_worse(seen):
    city, d = paper_city(2)
    area = planning_area(city, START, GOAL)
    r = rrt_star(START, GOAL, d, area, samples=2000, informed=True, do_shortcut=True,
                 rng=np.random.default_rng(3))
    assert r.success and "first path by the informed roadmap" in r.message
    assert len(seen) == 1 and seen[0].success
    # Without a time budget the roadmap draws 40 % of the samples, on top of the tree's.
    assert seen[0].samples == 800 and r.samples == 2000 + 800
    assert r.length <= seen[0].length * (1 + 1e-12)
    assert_flyable(r.waypoints, START, GOAL, d)


def test_in_wind_and_on_request_rrt_connect_finds_the_first_path(monkeypatch):
    from tests.planning.sampling.test_rrt_connect import CrossCost

    city, d = paper_city(2)
    area = planning_area(city, START, GOAL)
    monkeypatch.setattr(rrt, "roadmap_path", None)  # must not be called
    for kwargs in (dict(edge_cost=CrossCost()), dict(first_path="connect")):
        r = rrt_star(START, GOAL, d, area, samples=300, informed=True, do_shortcut=True,
                     rng=np.random.default_rng(2), **kwargs)
        assert r.success and "first path by RRT-Connect" in r.message
    with pytest.raises(ValueError, match="first_path"):
        rrt_star(START, GOAL, d, area, samples=300, informed=True, first_path="prm")


def test_informed_rrt_star_without_a_roadmap_path_keeps_to_its_budget():
    # The walled-in goal: the roadmap finds nothing in its share of the time, the tree
    # nothing in the rest; the planner says so, within its budget (a generous bound).
    d, s, g = walled_goal()
    r = rrt_star(s, g, d, (0.0, 0.0, 1000.0, 1000.0), samples=10 ** 8, time_limit=0.5,
                 informed=True, do_shortcut=True, rng=np.random.default_rng(0))
    assert not r.success and "the informed roadmap found no first path" in r.message
    # Without the limit, 10^8 samples would take hours: any bound of seconds shows it holds;
    # a busy shared machine may stretch the last batch several times over.
    assert r.planning_time < 0.5 + 5.0


def test_the_roadmap_keeps_to_the_sample_budget_with_a_time_budget_too(seen):
    city, d = paper_city(1)
    area = planning_area(city, START, GOAL)
    r = rrt_star(START, GOAL, d, area, samples=250, time_limit=30.0, informed=True,
                 do_shortcut=True, rng=np.random.default_rng(0))
    assert seen and seen[0].samples <= 100
    assert r.samples <= 250 + 100
