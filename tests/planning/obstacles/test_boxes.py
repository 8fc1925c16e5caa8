"""A third obstacle type, written here: axis-aligned boxes, which implement the five abstract
methods of the Obstacles interface and nothing else. Every planner that claims to take any
obstacles plans among them unchanged (nothing in the package knows the class): RRT*, informed
RRT* with its two first-path phases, RRT-Connect, the informed batch roadmap, shortcutting,
and run_planner as plan_route calls it; the exact planners, which are specific to their
obstacles, refuse them by name.

Every path is checked by code that shares nothing with the package or with Boxes: shapely
(GEOS) for the penetration of the path into the boxes (tests/brute_polygons.py), and the
brute-force visibility graph over all corners of tests/brute_polygons.py for the optimum the
lengths are compared with.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

shapely = pytest.importorskip("shapely")

from docopt_cli.planning.costs import LengthCost  # noqa: E402
from docopt_cli.planning.exact import exact_path, walled_in  # noqa: E402
from docopt_cli.planning.obstacles.base import Obstacles  # noqa: E402
from docopt_cli.planning.plan import PlannerSettings, run_planner  # noqa: E402
from docopt_cli.planning.sampling.roadmap import roadmap_path  # noqa: E402
from docopt_cli.planning.sampling.rrt import rrt_connect, rrt_star  # noqa: E402
from docopt_cli.planning.sampling.shortcut import shortcut  # noqa: E402
from tests.brute_polygons import brute_force_polygon_length, path_penetration  # noqa: E402

#: A boundary within this of a point or segment is free [m] (as the package's tolerances).
TOL = 1e-6


class Boxes(Obstacles):
    """Axis-aligned boxes: their boundaries are free (within :data:`TOL`)."""

    def __init__(self, lo, hi, index=None):
        self.lo = np.asarray(lo, dtype=float).reshape(-1, 2)
        self.hi = np.asarray(hi, dtype=float).reshape(-1, 2)
        self.index = np.arange(len(self.lo)) if index is None else np.asarray(index)

    def __len__(self):
        return len(self.lo)

    def contains(self, points):
        p = np.atleast_2d(np.asarray(points, dtype=float))[:, None, :]
        return ((p > self.lo + TOL) & (p < self.hi - TOL)).all(axis=2).any(axis=1)

    def segments_blocked(self, a, b):
        # Liang-Barsky against each box shrunk by TOL: a segment enters the box when its
        # parameter range inside the shrunk box is not empty.
        a, b = np.broadcast_arrays(np.atleast_2d(np.asarray(a, dtype=float)),
                                   np.atleast_2d(np.asarray(b, dtype=float)))
        out = np.zeros(len(a), dtype=bool)
        lo, hi = self.lo + TOL, self.hi - TOL
        for k in range(0, len(a), 4096):
            p, d = a[k:k + 4096, None, :], (b - a)[k:k + 4096, None, :]
            with np.errstate(divide="ignore", invalid="ignore"):
                t1, t2 = (lo - p) / d, (hi - p) / d
            inside = (p > lo) & (p < hi)
            enter = np.where(d != 0, np.minimum(t1, t2), np.where(inside, -np.inf, np.inf))
            leave = np.where(d != 0, np.maximum(t1, t2), np.where(inside, np.inf, -np.inf))
            t0 = np.maximum(enter.max(axis=2), 0.0)
            t1 = np.minimum(leave.min(axis=2), 1.0)
            out[k:k + 4096] = (t0 < t1).any(axis=1)
        return out

    def subset(self, mask):
        return Boxes(self.lo[mask], self.hi[mask], self.index[mask])

    def bounds(self):
        return np.concatenate([self.lo, self.hi], axis=1)


def city(seed, n=30, extent=(2000.0, 1000.0), gap=30.0):
    """``n`` boxes 60-200 m on a side, at least ``gap`` apart, the ends free, the straight
    line blocked; and the same boxes as shapely polygons."""
    rng = np.random.default_rng(seed)
    lo, hi = [], []
    while len(lo) < n:
        size = rng.uniform(60.0, 200.0, 2)
        corner = rng.uniform([150.0, 0.0], [extent[0] - 150.0 - size[0], extent[1] - size[1]])
        far = all((corner[0] > h[0] + gap or corner[0] + size[0] < l_[0] - gap
                   or corner[1] > h[1] + gap or corner[1] + size[1] < l_[1] - gap)
                  for l_, h in zip(lo, hi))
        if far:
            lo.append(corner)
            hi.append(corner + size)
    boxes = Boxes(lo, hi)
    polys = [shapely.box(*l_, *h) for l_, h in zip(lo, hi)]
    s, g = np.array([20.0, 0.4 * extent[1]]), np.array([extent[0] - 20.0, 0.6 * extent[1]])
    area = (0.0, -200.0, extent[0], extent[1] + 200.0)
    return boxes, polys, s, g, area


def check(wp, s, g, polys, optimum, rel=None):
    """The path runs from s to g, stays out of every box (GEOS), is no shorter than the
    brute-force optimum and, with ``rel``, within that fraction of it."""
    wp = np.asarray(wp)
    assert np.array_equal(wp[0], s) and np.array_equal(wp[-1], g)
    assert path_penetration(wp, polys) <= 1e-6
    length = float(np.hypot(*np.diff(wp, axis=0).T).sum())
    assert length >= optimum * (1 - 1e-9)
    if rel is not None:
        assert length <= optimum * (1 + rel), (length, optimum)
    return length


@pytest.fixture(scope="module", params=[0, 1, 2])
def scene(request):
    boxes, polys, s, g, area = city(request.param)
    assert boxes.segments_blocked(s, g)[0], "the straight line must be blocked"
    optimum = brute_force_polygon_length(s, g, polys)
    assert math.isfinite(optimum) and optimum > 1.005 * math.hypot(*(g - s))  # a detour
    return boxes, polys, s, g, area, optimum


def test_boxes_agree_with_shapely():
    # The type itself, against GEOS: points strictly inside, segments through the interior
    # (along an edge or through a corner is free).
    boxes, polys, _, _, _ = city(5)
    rng = np.random.default_rng(3)
    p = rng.uniform([-100, -100], [2100, 1100], (400, 2))
    want = np.array([any(b.contains(shapely.Point(q)) for b in polys) for q in p])
    np.testing.assert_array_equal(boxes.contains(p), want)
    a, b = p[:200], p[200:]
    corners = np.concatenate([boxes.lo, boxes.hi, np.column_stack([boxes.lo[:, 0],
                                                                   boxes.hi[:, 1]])])
    a = np.concatenate([a, corners[:-1], boxes.lo])
    b = np.concatenate([b, corners[1:], np.column_stack([boxes.hi[:, 0], boxes.lo[:, 1]])])
    want = np.array([any(poly.relate_pattern(shapely.LineString([u, v]), "T********")
                         for poly in polys) for u, v in zip(a, b)])
    np.testing.assert_array_equal(boxes.segments_blocked(a, b), want)


@pytest.mark.parametrize("sampling", ["uniform", "gaussian"])
def test_rrt_star_plans_among_boxes(scene, sampling):
    boxes, polys, s, g, area, optimum = scene
    r = rrt_star(s, g, boxes, area, samples=3000, rng=np.random.default_rng(1),
                 sampling=sampling, do_shortcut=True)
    assert r.success, r.message
    check(r.waypoints, s, g, polys, optimum, rel=0.02)


@pytest.mark.parametrize("first_path", ["roadmap", "connect"])
def test_informed_rrt_star_plans_among_boxes(scene, first_path):
    boxes, polys, s, g, area, optimum = scene
    r = rrt_star(s, g, boxes, area, samples=2000, rng=np.random.default_rng(2), informed=True,
                 do_shortcut=True, first_path=first_path)
    assert r.success, r.message
    assert ("first path by the informed roadmap" if first_path == "roadmap"
            else "first path by RRT-Connect") in r.message
    check(r.waypoints, s, g, polys, optimum, rel=0.005)


def test_rrt_connect_and_the_roadmap_plan_among_boxes(scene):
    boxes, polys, s, g, area, optimum = scene
    r = rrt_connect(s, g, boxes, area, samples=5000, rng=np.random.default_rng(3))
    assert r.success, r.message
    check(r.waypoints, s, g, polys, optimum)
    road = roadmap_path(s, g, boxes, area, rng=np.random.default_rng(4), samples=6000,
                        shorten=lambda w, until: shortcut(w, boxes, deadline=until))
    assert road.success, road.message
    check(road.waypoints, s, g, polys, optimum, rel=0.005)


def test_shortcut_shortens_among_boxes(scene):
    # From RRT-Connect's path (no claim to be short): shorter, still free, near the optimum's
    # length or in another homotopy class, never shorter than the optimum.
    boxes, polys, s, g, area, optimum = scene
    r = rrt_connect(s, g, boxes, area, samples=5000, rng=np.random.default_rng(5))
    before = check(r.waypoints, s, g, polys, optimum)
    after = check(shortcut(r.waypoints, boxes), s, g, polys, optimum)
    assert after <= before * (1 + 1e-12)


@pytest.mark.parametrize("algorithm", ["rrt_star", "informed_rrt_star"])
def test_run_planner_plans_among_boxes_with_a_doc_cost(scene, algorithm):
    # As plan_route runs the planners: the settings, an edge cost in USD per metre.
    boxes, polys, s, g, area, optimum = scene
    settings = PlannerSettings(algorithm=algorithm, samples=2000, shortcut=True, seed=7)
    r = run_planner(s, g, boxes, area, settings, LengthCost(0.02))
    assert r.success, r.message
    length = check(r.waypoints, s, g, polys, optimum, rel=0.02)
    assert r.cost == pytest.approx(0.02 * length, rel=1e-12)


def test_the_exact_planners_refuse_boxes_by_name():
    boxes, _, s, g, _ = city(0)
    with pytest.raises(TypeError, match="no exact planner for Boxes"):
        exact_path(s, g, boxes)
    assert walled_in(s, g, boxes) is None  # no up-front test: the sampling planners run
