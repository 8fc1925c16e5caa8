"""RRT-Connect (Kuffner & LaValle 2000) and informed RRT*'s first-path phase built on it: paths
checked against independent geometry (plain numpy for disks, shapely for polygons), the phase
against RRT* alone on a dense city, and the incumbent it hands to RRT*."""

from __future__ import annotations

import math
import time

import numpy as np
import pytest

from docopt_cli.planning.cities import blocking_disks, planning_area, random_city
from docopt_cli.planning.costs import EdgeCost
from docopt_cli.planning.obstacles.disks import Disks
from docopt_cli.planning.paths import path_length
from docopt_cli.planning.sampling import rrt
from docopt_cli.planning.sampling.rrt import rrt_connect, rrt_star
from docopt_cli.planning.sampling.shortcut import shortcut
from tests.planning.common import GOAL, START, paper_city


def disk_clearance(waypoints, centers, radii):
    """Smallest (distance from a disk's centre to a path segment) - (its radius) [m], over all
    segments and disks: the closest point of each segment, by projection, in plain numpy."""
    w = np.asarray(waypoints, dtype=float)
    a, b = w[:-1, None, :], w[1:, None, :]
    c = np.asarray(centers, dtype=float)[None, :, :]
    ab = b - a
    den = (ab * ab).sum(-1)
    t = np.clip(np.where(den > 0, ((c - a) * ab).sum(-1) / np.where(den > 0, den, 1), 0), 0, 1)
    dist = np.sqrt(((a + t[..., None] * ab - c) ** 2).sum(-1))
    return float((dist - np.asarray(radii)[None, :]).min())


def assert_flyable(path, s, g, d):
    np.testing.assert_array_equal(path[0], s)
    np.testing.assert_array_equal(path[-1], g)
    # The planner's disks are closed but for a graze tolerance of 1e-9 of the radius.
    assert disk_clearance(path, d.centers, d.radii) >= -1e-6


def dense_city(seed, buildings=16_000, extent=(20_000.0, 20_000.0)):
    """The benchmark's dense 20 km x 20 km city (4x the paper's density), with ends 400 m in
    from two opposite corners, moved along the diagonal clear of every disk by 5 m."""
    city = random_city(buildings, extent, (20.0, 80.0), (200.0, 400.0),
                       np.random.default_rng(seed))
    d = blocking_disks(city, 300.0)
    ends = []
    for p, q in (((400.0, extent[1] - 400.0), (extent[0] - 400.0, 400.0)),
                 ((extent[0] - 400.0, 400.0), (400.0, extent[1] - 400.0))):
        p, u = np.array(p), np.array(q) - np.array(p)
        u /= math.hypot(*u)
        while (np.hypot(*(d.centers - p).T) < d.radii + 5.0).any():
            p = p + 5.0 * u
        ends.append(p)
    return city, d, ends[0], ends[1]


@pytest.fixture(scope="module")
def dense():
    return dense_city(1)


# --- the RRT-Connect path ---------------------------------------------------------------------


@pytest.mark.parametrize("seed", [1, 2, 3])
@pytest.mark.parametrize("sampling", ["gaussian", "uniform"])
def test_rrt_connect_path_is_free_and_joins_the_ends(seed, sampling):
    city, d = paper_city(seed)
    r = rrt_connect(START, GOAL, d, planning_area(city, START, GOAL), samples=2000,
                    rng=np.random.default_rng(seed), sampling=sampling, steer=150.0)
    assert r.success and r.planner == "rrt_connect"
    assert_flyable(r.waypoints, START, GOAL, d)
    # Steps of at most 150 m (a path made of the trees' edges, not one long jump).
    assert np.hypot(*np.diff(r.waypoints, axis=0).T).max() <= 150.0 * (1 + 1e-12)
    assert r.length == pytest.approx(path_length(r.waypoints), rel=1e-12)


def test_rrt_connect_path_is_free_in_the_dense_city(dense):
    city, d, s, g = dense
    r = rrt_connect(s, g, d, planning_area(city, s, g, d), samples=4000,
                    rng=np.random.default_rng(0))
    assert r.success
    assert_flyable(r.waypoints, s, g, d)


def test_rrt_connect_path_avoids_polygons():
    shapely = pytest.importorskip("shapely")
    from docopt_cli.planning.obstacles.polygons import Polygons
    from tests.brute_polygons import random_polygons

    rng = np.random.default_rng(5)
    shapes = random_polygons(rng, 60, extent=1000.0, size=(20.0, 90.0))
    s, g = np.array([-40.0, 520.0]), np.array([1040.0, 480.0])
    assert not any(p.distance(shapely.Point(q)) < 1.0 for p in shapes for q in (s, g))
    polys = Polygons.from_rings([np.asarray(p.exterior.coords) for p in shapes])
    r = rrt_connect(s, g, polys, (-100.0, -100.0, 1100.0, 1100.0), samples=3000,
                    rng=np.random.default_rng(1), sampling="uniform")
    assert r.success
    np.testing.assert_array_equal(r.waypoints[0], s)
    np.testing.assert_array_equal(r.waypoints[-1], g)
    line = shapely.LineString(r.waypoints)
    # The planner's polygons are open but for 1e-6 m: test against them shrunk by 1e-4 m.
    for p in shapes:
        assert not line.relate_pattern(p.buffer(-1e-4, join_style="mitre"), "T********")
    short = shortcut(r.waypoints, polys)
    line = shapely.LineString(short)
    assert not any(line.relate_pattern(p.buffer(-1e-4, join_style="mitre"), "T********")
                   for p in shapes)
    assert path_length(short) <= r.length * (1 + 1e-12)


def test_rrt_connect_finds_what_rrt_star_does_not_on_the_dense_city(dense):
    # Measured (seed 0): on the dense 20 km city, 1,500 samples are enough for RRT-Connect
    # (two trees, each extension followed by a greedy connect of the other; connected after
    # about 1,200 samples, for seeds 0-2) while RRT* with the same budget, and with twice it,
    # has no path (its one tree grows from the start only).
    city, d, s, g = dense
    area = planning_area(city, s, g, d)
    steer = rrt.default_steer(d, area) / 4
    single = rrt_star(s, g, d, area, samples=1500, rng=np.random.default_rng(0))
    assert not single.success and "no path" in single.message
    both = rrt_connect(s, g, d, area, samples=1500, rng=np.random.default_rng(0), steer=steer)
    assert both.success and both.samples <= 1500
    assert_flyable(both.waypoints, s, g, d)


def test_rrt_connect_is_reproducible(dense):
    city, d, s, g = dense
    area = planning_area(city, s, g, d)
    runs = [rrt_connect(s, g, d, area, samples=3000, rng=np.random.default_rng(7))
            for _ in range(2)]
    assert runs[0].success
    np.testing.assert_array_equal(runs[0].waypoints, runs[1].waypoints)
    assert runs[0].samples == runs[1].samples and runs[0].tree_size == runs[1].tree_size
    other = rrt_connect(s, g, d, area, samples=3000, rng=np.random.default_rng(8))
    assert not np.array_equal(other.waypoints, runs[0].waypoints)  # the seed matters


def walled_goal():
    """A goal inside a closed ring of overlapping disks: no path exists."""
    ang = np.linspace(0.0, 2 * np.pi, 60, endpoint=False)
    ring = np.column_stack([800.0 + 100.0 * np.cos(ang), 500.0 + 100.0 * np.sin(ang)])
    return Disks(ring, np.full(60, 12.0), np.arange(60)), np.array([100.0, 500.0]), \
        np.array([800.0, 500.0])


def test_rrt_connect_stops_at_its_time_limit():
    d, s, g = walled_goal()
    t0 = time.perf_counter()
    r = rrt_connect(s, g, d, (0.0, 0.0, 1000.0, 1000.0), samples=200_000, time_limit=0.3,
                    rng=np.random.default_rng(0))
    elapsed = time.perf_counter() - t0
    assert not r.success and "no path" in r.message
    assert r.samples > 0 and elapsed < 0.3 + 5.0  # generous: shared machines


def test_the_phase_keeps_to_the_time_budget():
    # Informed RRT* on the walled-in goal: the phase takes its share, the tree the rest, and
    # the call returns about at its time limit (a generous bound: shared machines).
    d, s, g = walled_goal()
    t0 = time.perf_counter()
    r = rrt_star(s, g, d, (0.0, 0.0, 1000.0, 1000.0), samples=10 ** 8, time_limit=0.5,
                 informed=True, do_shortcut=True, rng=np.random.default_rng(0),
                 first_path="connect")
    elapsed = time.perf_counter() - t0
    assert not r.success and "RRT-Connect found no first path" in r.message
    assert elapsed < 0.5 + 5.0  # 10^8 samples unbounded would take hours


# --- the phase in informed RRT* ---------------------------------------------------------------


class Spy:
    """Records the RRT-Connect runs of the phase."""

    def __init__(self, monkeypatch):
        self.runs = []
        original = rrt.rrt_connect

        def spy(*args, **kwargs):
            out = original(*args, **kwargs)
            self.runs.append(out)
            return out
        monkeypatch.setattr(rrt, "rrt_connect", spy)

    def kept(self):
        found = [r for r in self.runs if r.success]
        return min(found, key=lambda r: r.length)


@pytest.mark.parametrize("seed", [1, 4])
def test_informed_rrt_star_is_never_worse_than_the_phase_path(seed, monkeypatch):
    # The phase's path, shortened here independently of the planner (shortcut is
    # deterministic without a deadline), bounds the result from above; without
    # shortcutting in the planner too, where the incumbent is kept as it is.
    spy = Spy(monkeypatch)
    city, d = paper_city(seed)
    area = planning_area(city, START, GOAL)
    for do_shortcut in (True, False):
        spy.runs.clear()
        r = rrt_star(START, GOAL, d, area, samples=300, informed=True, do_shortcut=do_shortcut,
                     rng=np.random.default_rng(seed), first_path="connect")
        assert r.success and "first path by RRT-Connect" in r.message
        assert len(spy.runs) >= 1
        bound = path_length(shortcut(spy.kept().waypoints, d))
        assert bound <= spy.kept().length * (1 + 1e-12)
        assert r.length <= bound * (1 + 1e-12)
        assert_flyable(r.waypoints, START, GOAL, d)


class CrossCost(EdgeCost):
    """A directed edge cost: metres times 1 + 2 (dy / length)^2 (north-south legs dear), at
    least 1 per metre (the informed ellipse's bound); not the length, so that shortening for
    it differs from shortening for the length."""

    per_metre = 1.0

    def __call__(self, a, b):
        diff = np.asarray(b, dtype=float) - np.asarray(a, dtype=float)
        length = np.sqrt((diff * diff).sum(axis=-1))
        with np.errstate(invalid="ignore", divide="ignore"):
            north = np.where(length > 0, diff[..., 1] / np.where(length > 0, length, 1), 0)
        return length * (1.0 + 2.0 * north * north)


@pytest.mark.parametrize("do_shortcut", [True, False])
def test_the_phase_path_is_shortened_for_the_cost(do_shortcut, monkeypatch):
    # With a cost that is not the length, the phase shortens its path for that cost (here
    # again, independently), and the result costs no more than that path (costed here from
    # its waypoints); without the final shortening the result is that path or a cheaper tree
    # path.
    spy = Spy(monkeypatch)
    city, d = paper_city(2)
    cost = CrossCost()
    r = rrt_star(START, GOAL, d, planning_area(city, START, GOAL), samples=300, informed=True,
                 do_shortcut=do_shortcut, edge_cost=cost, rng=np.random.default_rng(2),
                 first_path="connect")
    assert r.success and "first path by RRT-Connect" in r.message
    phase = shortcut(spy.kept().waypoints, d, edge_cost=cost)
    flown = float(np.sum(cost(r.waypoints[:-1], r.waypoints[1:])))
    assert r.cost == pytest.approx(flown, rel=1e-12)
    assert flown <= float(np.sum(cost(phase[:-1], phase[1:]))) * (1 + 1e-12)
    assert_flyable(r.waypoints, START, GOAL, d)


def test_the_phase_samples_are_counted_and_reproducible():
    city, d = paper_city(3)
    area = planning_area(city, START, GOAL)
    runs = [rrt_star(START, GOAL, d, area, samples=400, informed=True, do_shortcut=True,
                     rng=np.random.default_rng(5), first_path="connect") for _ in range(2)]
    a, b = runs
    assert a.success and a.message == b.message
    np.testing.assert_array_equal(a.waypoints, b.waypoints)
    # The phase draws at most 40 % of the budget on top of the tree's 400 samples.
    found = int(a.message.split("RRT-Connect after ")[1].split(" ")[0])
    assert 400 < a.samples <= 400 + 160 and found <= a.samples - 400
    assert a.history[0, 0] == a.samples - 400  # the phase's row comes first
    # Without informed sampling (or with an initial path) there is no phase.
    plain = rrt_star(START, GOAL, d, area, samples=400, do_shortcut=True,
                     rng=np.random.default_rng(5))
    assert plain.samples == 400 and "RRT-Connect" not in plain.message
    seeded = rrt_star(START, GOAL, d, area, samples=400, informed=True, do_shortcut=True,
                      rng=np.random.default_rng(5), initial_path=a.waypoints,
                      first_path="connect")
    assert seeded.samples == 400 and "RRT-Connect" not in seeded.message
    assert seeded.length <= a.length * (1 + 1e-12)


def test_batch_gaussian_samples_follow_the_line():
    # Uniform along the start-goal line over [-0.05, 1.05] of it (mean 0.5, standard deviation
    # 1.1 / sqrt(12) = 0.3175 of the length), normal across it with sigma, clipped to the area.
    s, g = np.array([0.0, 0.0]), np.array([3000.0, 4000.0])  # 5 km, axis (0.6, 0.8)
    draw = rrt._batch_sampler("gaussian", s, g, (-1e5, -1e5, 1e5, 1e5),
                              np.random.default_rng(0), 300.0)
    p = draw(40_000)
    along = p @ np.array([0.6, 0.8]) / 5000.0
    across = p @ np.array([-0.8, 0.6])
    assert along.min() >= -0.05 and along.max() <= 1.05
    assert along.mean() == pytest.approx(0.5, abs=0.01)
    assert along.std() == pytest.approx(1.1 / math.sqrt(12), rel=0.02)
    assert across.mean() == pytest.approx(0.0, abs=5.0)
    assert across.std() == pytest.approx(300.0, rel=0.02)
    box = rrt._batch_sampler("gaussian", s, g, (0.0, 0.0, 3000.0, 4000.0),
                             np.random.default_rng(0), 300.0)(5000)
    assert (box >= 0).all() and (box[:, 0] <= 3000).all() and (box[:, 1] <= 4000).all()
