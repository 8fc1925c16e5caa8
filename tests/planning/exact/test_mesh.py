"""Polyanya on a mesh of the route's ellipse (docopt_cli/planning/route_mesh.py) against
independent code: the all-vertex brute force of tests/brute_polygons.py (shapely), shapely's
own difference for the free space of a box that cuts polygons, and plain trigonometry for
the route's frame."""

from __future__ import annotations

import math

import numpy as np
import pytest

shapely = pytest.importorskip("shapely")

from docopt_cli.planning.exact import mesh as route_mesh  # noqa: E402
from docopt_cli.planning.exact import polyanya  # noqa: E402
from docopt_cli.planning.exact.mesh import route_box, route_frame, route_mesh_path  # noqa: E402
from tests.brute_polygons import (  # noqa: E402
    brute_force_polygon_length,
    path_penetration,
    random_polygons,
)
from tests.planning.obstacles.test_polygons import _outside, _polys  # noqa: E402


def test_route_frame_puts_the_route_on_the_x_axis():
    rng = np.random.default_rng(1)
    for _ in range(50):
        s, g = rng.uniform(-5e3, 5e3, 2), rng.uniform(-5e3, 5e3, 2)
        origin, rot = route_frame(s, g)
        theta = math.atan2(g[1] - s[1], g[0] - s[0])
        # A turn by -theta: the textbook matrix, written out.
        ref = np.array([[math.cos(theta), math.sin(theta)], [-math.sin(theta), math.cos(theta)]])
        assert np.allclose(rot, ref, atol=1e-15)
        assert np.allclose((np.array([s, g]) - origin) @ rot.T,
                           [[0, 0], [math.hypot(*(g - s)), 0]], atol=1e-9)
        p = rng.uniform(-5e3, 5e3, (20, 2))
        assert np.allclose(((p - origin) @ rot.T) @ rot + origin, p, atol=1e-9)


def test_route_box_holds_the_ellipse():
    for length in (10.0, 2236.0, 12945.8):
        for slack in (1e-4, 5e-3, 0.1):
            box = route_box(length, slack)
            major = length * (1 + slack)
            # Points of the ellipse with foci (0, 0) and (length, 0) and that major axis.
            t = np.linspace(0, 2 * np.pi, 721)
            a, b = 0.5 * major, 0.5 * math.sqrt(major ** 2 - length ** 2)
            x, y = 0.5 * length + a * np.cos(t), b * np.sin(t)
            assert (x > box[0]).all() and (x < box[2]).all()
            assert (y > box[1]).all() and (y < box[3]).all()


@pytest.mark.parametrize("seed", range(4))
def test_free_space_of_a_box_cutting_polygons_is_shapelys_difference(seed):
    # The box minus the polygons, built from the few it cuts plus the rest as holes, is the
    # plain difference of the box and all of them (to the area of a hair).
    rng = np.random.default_rng(40 + seed)
    shapes = random_polygons(rng, 60)
    P = _polys(shapes)
    box = np.array([rng.uniform(0, 300), rng.uniform(0, 300), rng.uniform(600, 1000),
                    rng.uniform(600, 1000)])
    unions = []
    real_union = shapely.union_all

    def spy(geoms, *args, **kwargs):
        unions.append(len(geoms))
        return real_union(geoms, *args, **kwargs)

    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(shapely, "union_all", spy)
        free = polyanya._free_space(P, box, np.empty(0))
    ref = shapely.difference(shapely.box(*box), shapely.union_all(shapes))
    assert shapely.is_valid(free)
    cut = [p for p in shapes if p.intersects(shapely.box(*box).exterior)]
    assert cut and len(cut) < len(shapes)  # the case under test: some cut, some inside
    assert shapely.symmetric_difference(free, ref).area < 1e-6 * ref.area
    # The fast way: one union, of the polygons whose boxes the box's sides cut (not all).
    b = shapely.bounds(np.array(shapes, dtype=object))
    meets = (b[:, 2] >= box[0]) & (b[:, 0] <= box[2]) & (b[:, 3] >= box[1]) & (b[:, 1] <= box[3])
    inside = (b[:, 0] > box[0]) & (b[:, 1] > box[1]) & (b[:, 2] < box[2]) & (b[:, 3] < box[3])
    assert unions == [int((meets & ~inside).sum())] and len(cut) <= unions[0] < meets.sum()


KERNELS = ["numpy"] + (["numba"] if polyanya.numba_available() else [])


@pytest.mark.parametrize("kernel", KERNELS)
@pytest.mark.parametrize("seed", range(10))
def test_route_mesh_path_matches_the_brute_force(seed, kernel, monkeypatch):
    # Routes in every direction across random cities, with each search kernel; the path
    # turns at the polygons' own vertices (their coordinates exactly) and enters none.
    monkeypatch.setattr(polyanya, "KERNEL", kernel)
    rng = np.random.default_rng(700 + seed)
    shapes = random_polygons(rng, int(rng.integers(30, 70)), concave=0.6)
    angle = rng.uniform(0, 2 * np.pi)
    c = np.array([500.0, 500.0])
    u = np.array([math.cos(angle), math.sin(angle)])
    s, g = c - 560.0 * u, c + 560.0 * u
    if not _outside(shapes, s, g):
        pytest.skip("start or goal inside a polygon")
    P = _polys(shapes)
    result = route_mesh_path(s, g, P)
    ref = brute_force_polygon_length(s, g, shapes)
    assert result.success, result.message
    assert result.length == pytest.approx(ref, rel=1e-9)
    corners = {tuple(v) for v in P.vertices}
    assert all(tuple(p) in corners for p in result.waypoints[1:-1])
    assert path_penetration(result.waypoints, shapes) < 1e-6


def test_a_detour_wider_than_the_first_box_is_still_found():
    # A 600 m wall across the route, 100 m from the start: the first box (0.5 % of slack) is
    # about 40 m wide, the way round is not in it; the box is widened to the path's ellipse.
    wall = shapely.Polygon([(100, -300), (110, -300), (110, 300), (100, 300)])
    s, g = np.array([0.0, 0.0]), np.array([1000.0, 0.0])
    result = route_mesh_path(s, g, _polys([wall]))
    ref = math.hypot(100, 300) + 10 + math.hypot(890, 300)
    assert result.success and result.length == pytest.approx(ref, rel=1e-12)
    assert "2 meshes built" in result.message or "3 meshes built" in result.message


def test_a_start_walled_in_within_the_box_only():
    # A U open away from the goal holds the start: inside the thin first box the start is
    # walled in, in the plane it is not (the box grows to hold every polygon).
    u = shapely.Polygon([(-200, -100), (300, -100), (300, 100), (-200, 100), (-200, 80),
                         (280, 80), (280, -80), (-200, -80)])
    s, g = np.array([100.0, 0.0]), np.array([1000.0, 0.0])
    result = route_mesh_path(s, g, _polys([u]))
    ref = brute_force_polygon_length(s, g, [u])
    assert result.success, result.message
    assert result.length == pytest.approx(ref, rel=1e-9)


def test_a_whole_city_mesh_kept_with_the_polygons_is_used():
    rng = np.random.default_rng(9)
    shapes = random_polygons(rng, 40)
    P = _polys(shapes)
    s, g = np.array([-50.0, 420.0]), np.array([1050.0, 610.0])
    if not _outside(shapes, s, g):
        pytest.skip("start or goal inside a polygon")
    along = route_mesh_path(s, g, P)
    P.navigation_mesh = polyanya.NavMesh(P)
    whole = route_mesh_path(s, g, P)
    assert "of the route" in along.message and "of the route" not in whole.message
    assert "built" not in whole.message
    assert whole.length == pytest.approx(along.length, rel=1e-12)


def test_two_routes_among_the_same_polygons():
    # Each route has its own frame and mesh: the second is not planned on the first's.
    rng = np.random.default_rng(21)
    shapes = random_polygons(rng, 50)
    P = _polys(shapes)
    routes = [(np.array([-50.0, 300.0]), np.array([1050.0, 700.0])),
              (np.array([500.0, -50.0]), np.array([480.0, 1050.0])),
              (np.array([-50.0, 300.0]), np.array([1050.0, 700.0]))]
    for s, g in routes:
        if not _outside(shapes, s, g):
            pytest.skip("start or goal inside a polygon")
        found = route_mesh_path(s, g, P)
        assert found.success, found.message
        assert found.length == pytest.approx(brute_force_polygon_length(s, g, shapes),
                                             rel=1e-9)
        assert np.array_equal(found.waypoints[0], s) and np.array_equal(found.waypoints[-1], g)


def test_polygons_cannot_change_under_their_meshes():
    ring = np.array([[0.0, 0.0], [10.0, 0.0], [10.0, 10.0], [0.0, 10.0]])
    P = _polys([shapely.Polygon(ring)])
    with pytest.raises(ValueError, match="read-only"):
        P.vertices[0] = (5.0, 5.0)
    ring[0] = (-5.0, -5.0)  # the caller's array is copied, not shared
    Q = polyanya.Polygons(ring, np.array([0, 4]))
    ring[1] = (99.0, 99.0)
    assert np.array_equal(Q.vertices[1], [10.0, 0.0])


def test_ends_on_a_boundary_inside_a_polygon_and_at_the_same_point():
    box = shapely.box(100.0, -50.0, 200.0, 50.0)
    P = _polys([box])
    on = route_mesh_path((100.0, 0.0), (400.0, 0.0), P)  # the start on the west face
    assert on.success
    assert on.length == pytest.approx(50.0 + 100.0 + math.hypot(200.0, 50.0), rel=1e-12)
    inside = route_mesh_path((150.0, 0.0), (400.0, 0.0), P)
    assert not inside.success and "start lies inside" in inside.message
    same = route_mesh_path((0.0, 0.0), (0.0, 0.0), P)
    assert same.success and same.length == 0.0


def test_a_whole_city_mesh_after_a_few_routes(monkeypatch):
    # A vertiport network: from the WHOLE_CITY_AFTER-th different route on (routes, not
    # starts: the first two share theirs), one mesh of the whole city serves (its build
    # counted in that route's time); every length is exact.

    monkeypatch.setattr(route_mesh, "WHOLE_CITY_AFTER", 3)
    rng = np.random.default_rng(33)
    shapes = random_polygons(rng, 40)
    P = _polys(shapes)
    ends = [((-50.0, 200.0), (1050.0, 800.0)), ((-50.0, 200.0), (1050.0, 200.0)),
            ((500.0, -50.0), (520.0, 1050.0)), ((-50.0, 500.0), (1050.0, 450.0))]
    messages = []
    for k, (s, g) in enumerate(ends):
        s, g = np.array(s), np.array(g)
        if not _outside(shapes, s, g):
            pytest.skip("start or goal inside a polygon")
        found = route_mesh_path(s, g, P)
        assert found.success, found.message
        assert found.length == pytest.approx(brute_force_polygon_length(s, g, shapes), rel=1e-9)
        messages.append(found.message)
        assert (P.navigation_mesh is None) == (k < 2)
    assert all("of the route" in m for m in messages[:2])
    assert "whole city's mesh built" in messages[2] and "of the route" not in messages[2]
    assert "of the route" not in messages[3] and "built" not in messages[3]
