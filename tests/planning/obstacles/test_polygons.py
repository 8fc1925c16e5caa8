"""Polygon obstacles and the exact planner among them, against independent code: shapely
(GEOS) for every geometric predicate, and a brute-force visibility graph over all vertices
(tests/brute_polygons.py, which shares nothing with the package)."""

from __future__ import annotations

import numpy as np
import pytest

shapely = pytest.importorskip("shapely")

from docopt_cli.planning.exact.polygons_wind import polygon_visibility_path  # noqa: E402
from docopt_cli.planning.obstacles.polygons import Polygons, circumscribed_polygon  # noqa: E402
from docopt_cli.planning.sampling.rrt import rrt_star  # noqa: E402
from tests.brute_polygons import (  # noqa: E402
    brute_force_polygon_cost,
    brute_force_polygon_length,
    path_penetration,
    random_polygons,
)


def _polys(shapes):
    return Polygons.from_rings([np.asarray(p.exterior.coords) for p in shapes])


def _outside(shapes, *points):
    return not any(p.contains(shapely.Point(q)) or p.boundary.distance(shapely.Point(q)) < 1e-3
                   for p in shapes for q in points)


def _west_east_case(seed, count):
    """A random city of ``count`` (a range) polygons and ends west and east of it, with the
    generator for further draws; skips the case when an end falls inside a polygon."""
    rng = np.random.default_rng(seed)
    shapes = random_polygons(rng, int(rng.integers(*count)))
    s = np.array([-50.0, rng.uniform(0, 1000)])
    g = np.array([1050.0, rng.uniform(0, 1000)])
    if not _outside(shapes, s, g):
        pytest.skip("start or goal inside a polygon")
    return shapes, s, g, rng


def test_from_rings_drops_repeats_and_orients_counter_clockwise():
    # Rings of either orientation, closed or not, with repeated vertices (also across the
    # closing edge): each comes out counter-clockwise (shapely's is_ccw) with the distinct
    # vertices in cyclic order, starting where the input did.
    rng = np.random.default_rng(3)
    rings, expected = [], []
    for _ in range(200):
        k = int(rng.integers(3, 12))
        ang = np.sort(rng.uniform(0, 2 * np.pi, k))
        ring = rng.uniform(-1e4, 1e4, 2) + np.column_stack([np.cos(ang), np.sin(ang)]) * \
            rng.uniform(5, 50, (k, 1))
        if not shapely.Polygon(ring).is_valid:
            continue
        ring = ring if shapely.LinearRing(ring).is_ccw else ring[::-1]
        ccw = ring if rng.random() < 0.5 else ring[::-1]
        expected.append(ring)
        noisy = np.repeat(ccw, rng.integers(1, 3, len(ccw)), axis=0)  # repeats
        if rng.random() < 0.5:
            noisy = np.vstack([noisy, noisy[:1]])  # closed
        if rng.random() < 0.3:
            noisy = np.vstack([noisy, noisy[:1], noisy[:1]])  # closed twice over
        rings.append(noisy)
    P = Polygons.from_rings(rings)
    assert len(P) == len(rings)
    for i, ring in enumerate(expected):
        got = P.ring(i)
        assert shapely.LinearRing(got).is_ccw
        # The same cycle as the counter-clockwise input, from the same first vertex (or its
        # mirror image when the input was clockwise).
        assert len(got) == len(ring)
        j = int(np.nonzero(np.all(got == ring[0], axis=1))[0][0])
        assert np.array_equal(np.roll(got, -j, axis=0), ring)
    with pytest.raises(ValueError, match="three distinct"):
        Polygons.from_rings([np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 0.0], [0.0, 0.0]])])
    with pytest.raises(ValueError, match="three distinct"):
        Polygons.from_rings([np.array([[2.0, 2.0]] * 4)])
    assert len(Polygons.from_rings([])) == 0


def test_segments_against_shapely():
    # Random segments (many touching vertices: ends on vertices, through vertices) against
    # random polygons; shapely's DE-9IM says whether the segment meets an interior.
    rng = np.random.default_rng(3)
    shapes = random_polygons(rng, 30, extent=500.0, size=(10, 60))
    P = _polys(shapes)
    verts = np.concatenate([np.asarray(s.exterior.coords)[:-1] for s in shapes])
    a = np.concatenate([rng.uniform(-50, 550, (3000, 2)), verts[rng.integers(0, len(verts),
                                                                             2000)]])
    b = np.concatenate([rng.uniform(-50, 550, (2000, 2)), verts[rng.integers(0, len(verts),
                                                                             3000)]])
    short = rng.uniform(0, 1, len(a)) < 0.5  # short segments, many leaving a vertex
    b[short] = a[short] + rng.normal(0, 15, (int(short.sum()), 2))
    ours = P.segments_blocked(a, b)
    lines = shapely.linestrings(np.stack([a, b], axis=1))
    theirs = np.zeros(len(a), dtype=bool)
    for poly in shapes:
        # Enters the interior by more than a micrometre: the shrunk polygon meets the line.
        theirs |= shapely.intersects(lines, poly.buffer(-1e-5, join_style="mitre"))
    # Borderline cases within the tolerance band may differ; anything deeper may not.
    deep = np.zeros(len(a), dtype=bool)
    for poly in shapes:
        deep |= shapely.intersects(lines, poly.buffer(-1e-3, join_style="mitre"))
    assert np.all(ours[deep])
    assert not np.any(ours & ~theirs)
    assert ours.sum() > 1000 and (~ours).sum() > 1500  # both kinds well represented


def test_contains_against_shapely():
    rng = np.random.default_rng(4)
    shapes = random_polygons(rng, 25, extent=400.0)
    P = _polys(shapes)
    pts = rng.uniform(-20, 420, (5000, 2))
    theirs = np.zeros(len(pts), dtype=bool)
    for poly in shapes:
        theirs |= shapely.contains_xy(poly, pts[:, 0], pts[:, 1])
    assert np.array_equal(P.contains(pts), theirs)


@pytest.mark.parametrize("seed", range(12))
def test_exact_path_matches_brute_force(seed):
    shapes, s, g, _ = _west_east_case(100 + seed, (5, 30))
    result = polygon_visibility_path(s, g, _polys(shapes))
    # Independent optimum: all-vertex visibility graph with GEOS predicates.
    ref = brute_force_polygon_length(s, g, shapes)
    assert result.success
    assert result.length == pytest.approx(ref, rel=1e-9)
    assert path_penetration(result.waypoints, shapes) < 1e-6


@pytest.mark.parametrize("seed", range(4))
def test_plan_exact_planner_in_still_air_is_polyanya_at_the_optimum(seed):
    # What plan runs among polygons for a cost per metre: Polyanya on a mesh of the route's
    # ellipse (no relaxation rounds), the brute force's length, the cost per metre times it,
    # turning only at the polygons' own vertices; a second query along the route reuses the
    # mesh, and no mesh of the whole city is built.
    from docopt_cli.planning.costs import LengthCost
    from docopt_cli.planning.exact import exact_path

    shapes, s, g, _ = _west_east_case(500 + seed, (40, 70))
    assert any(shapely.LineString([s, g]).crosses(p) for p in shapes)  # a search is needed
    P = _polys(shapes)
    result = exact_path(s, g, P, edge_cost=LengthCost(0.0425))
    ref = brute_force_polygon_length(s, g, shapes)
    assert result.success and "Polyanya" in result.message and "built" in result.message
    assert result.length == pytest.approx(ref, rel=1e-9)
    assert result.cost == pytest.approx(0.0425 * ref, rel=1e-9)
    wp = result.waypoints
    assert np.array_equal(wp[0], s) and np.array_equal(wp[-1], g)
    corners = {tuple(v) for v in P.vertices}
    assert all(tuple(p) in corners for p in wp[1:-1])
    assert result.length == pytest.approx(float(np.sum(np.hypot(*np.diff(wp, axis=0).T))),
                                          rel=1e-14)
    assert path_penetration(wp, shapes) < 1e-6
    again = exact_path(s, g, P)
    assert "built" not in again.message and np.array_equal(again.waypoints, wp)
    assert P.navigation_mesh is None


@pytest.mark.parametrize("seed", range(8))
def test_exact_path_in_a_uniform_wind_matches_a_directed_brute_force(seed):
    # In a uniform wind the cost per metre depends on the heading (convex in the
    # displacement): the directed search over convex vertices against a directed all-vertex
    # graph with the same heading costs.
    import math

    from docopt_cli.model import UniformWind
    from docopt_cli.planning.exact import exact_path
    from docopt_cli.planning.wind import HeadingCost
    from tests.planning.test_wind_field import leg

    shapes, s, g, rng = _west_east_case(300 + seed, (5, 30))
    wind = UniformWind.from_speed_direction(float(rng.uniform(8, 20)),
                                            math.radians(float(rng.uniform(0, 360))))
    cost = HeadingCost(leg(), wind, 4600.0, 0.0)
    assert cost.convex
    result = exact_path(s, g, _polys(shapes), edge_cost=cost)
    ref = brute_force_polygon_cost(s, g, shapes, cost.per_metre_at)
    assert result.success
    assert result.cost == pytest.approx(ref, rel=1e-9)
    wp = result.waypoints
    assert result.cost == pytest.approx(float(np.sum(cost(wp[:-1], wp[1:]))), rel=1e-12)
    assert path_penetration(wp, shapes) < 1e-6
    # It is the minimum cost, not the minimum length: never cheaper than it, and the
    # still-air shortest path costs at least as much in this wind.
    calm = polygon_visibility_path(s, g, _polys(shapes))
    assert float(np.sum(cost(calm.waypoints[:-1], calm.waypoints[1:]))) >= result.cost * (
        1 - 1e-12)


def test_concave_pocket_and_narrow_gap():
    # A U-shaped building whose pocket holds the start: the path leaves through the opening
    # (non-hull vertices), and two buildings 1 m apart leave a street the path may use.
    u = shapely.Polygon([(0, 0), (100, 0), (100, 100), (80, 100), (80, 20), (20, 20), (20, 100),
                         (0, 100)])
    a = shapely.Polygon([(150, -50), (200, -50), (200, 60), (150, 60)])
    b = shapely.Polygon([(150, 61), (200, 61), (200, 200), (150, 200)])
    shapes = [u, a, b]
    s, g = np.array([50.0, 30.0]), np.array([300.0, 60.5])
    result = polygon_visibility_path(s, g, _polys(shapes))
    assert result.length == pytest.approx(brute_force_polygon_length(s, g, shapes), rel=1e-9)
    assert path_penetration(result.waypoints, shapes) < 1e-6
    assert np.any(np.isclose(result.waypoints[:, 1], 60.0) | np.isclose(result.waypoints[:, 1],
                                                                        61.0))


def test_relaxation_uses_a_fraction_of_a_large_city():
    # 400 random buildings; the relaxation loop plans among those near the route only.
    rng = np.random.default_rng(7)
    shapes = random_polygons(rng, 400, extent=4000.0, size=(15, 60))
    s, g = np.array([-100.0, 2000.0]), np.array([4100.0, 2100.0])
    result = polygon_visibility_path(s, g, _polys(shapes))
    used = int(result.message.split(" of ")[0].split(", ")[-1])
    assert used < len(shapes) / 4
    assert path_penetration(result.waypoints, shapes) < 1e-6
    near = [p for p in shapes if p.distance(shapely.LineString([s, g])) < 400]
    assert result.length == pytest.approx(brute_force_polygon_length(s, g, near), rel=1e-9)


@pytest.mark.parametrize("informed", [False, True])
def test_sampling_planners_avoid_polygons(informed):
    rng = np.random.default_rng(11)
    shapes = random_polygons(rng, 25)
    s, g = np.array([-50.0, 500.0]), np.array([1050.0, 480.0])
    if not _outside(shapes, s, g):
        pytest.skip("start or goal inside a polygon")
    P = _polys(shapes)
    result = rrt_star(s, g, P, (-100, -100, 1100, 1100), samples=1500,
                      rng=np.random.default_rng(0), sampling="uniform", informed=informed,
                      do_shortcut=True)
    assert result.success
    assert path_penetration(result.waypoints, shapes) < 1e-6
    exact = polygon_visibility_path(s, g, P).length
    assert exact <= result.length * (1 + 1e-9)
    assert result.length < exact * 1.05  # shortcutting pulls it tight


def test_circumscribed_polygon_contains_the_disk():
    ring = circumscribed_polygon((3.0, -2.0), 10.0, 32)
    poly = shapely.Polygon(ring)
    assert poly.contains(shapely.Point(3, -2).buffer(10.0 - 1e-9, quad_segs=256))
    # Edges touch the circle: the inscribed radius is the disk's.
    assert poly.exterior.distance(shapely.Point(3, -2)) == pytest.approx(10.0, rel=1e-12)
