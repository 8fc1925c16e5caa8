"""Polyanya on a navigation mesh against independent code: the all-vertex visibility graph with
GEOS predicates (tests/brute_polygons.py, which shares nothing with the package), shapely for
collisions and areas, closed forms for hand-built cases, and the visibility-graph planner."""

from __future__ import annotations

import math

import numpy as np
import pytest

shapely = pytest.importorskip("shapely")

from hypothesis import HealthCheck, given, settings  # noqa: E402
from hypothesis import strategies as st  # noqa: E402

from docopt_cli.planning.exact import _polyanya_numba, polyanya  # noqa: E402
from docopt_cli.planning.exact.polyanya import (  # noqa: E402
    NavMesh,
    _adjacency,
    _flip_slivers,
    polyanya_path,
)
from docopt_cli.planning.exact.polygons_wind import polygon_visibility_path  # noqa: E402
from docopt_cli.planning.obstacles.polygons import Polygons  # noqa: E402
from docopt_cli.planning.paths import ellipse_box  # noqa: E402
from tests.brute_polygons import (  # noqa: E402
    brute_force_polygon_length as _brute_force_polygon_length,
)
from tests.brute_polygons import (  # noqa: E402
    path_penetration,
    random_polygons,
)

_BRUTE: dict = {}


def brute_force_polygon_length(s, g, shapes):
    """The brute force's length, computed once for both kernels' runs of a test."""
    key = (np.asarray(s, dtype=float).tobytes(), np.asarray(g, dtype=float).tobytes(),
           tuple(p.wkb for p in shapes))
    if key not in _BRUTE:
        _BRUTE[key] = _brute_force_polygon_length(s, g, shapes)
    return _BRUTE[key]


#: Both implementations of the search when numba is installed, the numpy one always.
KERNELS = ["numpy"] + (["numba"] if _polyanya_numba.AVAILABLE else [])
#: Both triangulations of the free space when pythoncdt is installed, GEOS's always.
TRIANGULATORS = ["geos"] + (["cdt"] if polyanya._cdt_module("auto") is not None else [])
#: (kernel, triangulator) pairs: each kernel and each triangulation runs every test, the
#: numpy waves on GEOS's strips, the compiled kernel on CDT's one piece.
SETUPS = [(KERNELS[k % len(KERNELS)], TRIANGULATORS[k % len(TRIANGULATORS)])
          for k in range(max(len(KERNELS), len(TRIANGULATORS)))]


@pytest.fixture(autouse=True, params=SETUPS, ids=["-".join(p) for p in SETUPS])
def kernel(request, monkeypatch):
    """Every test runs with each kernel as the default of NavMesh.path (and so of
    polyanya_path), and each triangulation as NavMesh's default."""
    kernel, triangulator = request.param
    monkeypatch.setattr(polyanya, "KERNEL", kernel)
    monkeypatch.setattr(polyanya, "TRIANGULATOR", triangulator)
    return kernel


def _polys(shapes):
    return Polygons.from_rings([np.asarray(p.exterior.coords) for p in shapes])


def _outside(shapes, *points, clearance=1e-3):
    return not any(p.contains(shapely.Point(q)) or p.boundary.distance(shapely.Point(q))
                   < clearance for p in shapes for q in points)


def _check(found, s, g, shapes, expected, rel=1e-9):
    """The path found: from s to g, of the expected length (to ``rel``), its reported length
    that of its polyline, out of every polygon."""
    assert found.success, found.message
    wp = found.waypoints
    assert np.array_equal(wp[0], s) and np.array_equal(wp[-1], g)
    polyline = float(np.sum(np.hypot(*np.diff(wp, axis=0).T)))
    assert found.length == pytest.approx(polyline, rel=1e-12, abs=1e-12)
    assert found.length == pytest.approx(expected, rel=rel, abs=1e-9)
    assert path_penetration(wp, shapes) < 1e-6


def _check_against_brute_force(mesh, s, g, shapes):
    """The mesh's path from s to g against the all-vertex brute force: the same length, or
    no path where the brute force has none."""
    ref = brute_force_polygon_length(s, g, shapes)
    found = mesh.path(s, g)
    if np.isfinite(ref):
        _check(found, s, g, shapes, ref)
    else:
        assert not found.success


def _on_boundary(shape, a, b, w):
    """The point ``(1 - w) a + w b`` of the edge ``a -> b`` of ``shape``, moved off it by
    1e-9 m where rounding put it inside (GEOS's exact predicates would see it inside; the
    planner takes anything within its tolerance as on the boundary)."""
    q = (1.0 - w) * a + w * b
    if w in (0.0, 1.0) or not shape.contains(shapely.Point(q)):
        return q
    n = np.array([b[1] - a[1], a[0] - b[0]]) / math.hypot(*(b - a))
    for side in (n, -n):
        out = q + 1e-9 * side
        if not shape.contains(shapely.Point(out)):
            return out
    return q


def _grid_city(rng):
    """Axis-aligned blocks and L-shapes on integer coordinates, merged: collinear edges, ends
    on the blocks' lines, paths along edges and through corners."""
    shapes = []
    for i in range(5):
        for j in range(5):
            if rng.uniform() < 0.3:
                continue
            x0, y0 = 10 * i + int(rng.integers(0, 3)), 10 * j + int(rng.integers(0, 3))
            w, h = int(rng.integers(3, 8)), int(rng.integers(3, 8))
            p = shapely.box(x0, y0, x0 + w, y0 + h)
            if rng.uniform() < 0.3:
                p = p.difference(shapely.box(x0 + 1, y0 + 1, x0 + w, y0 + h - 1))
            if p.geom_type == "Polygon":
                shapes.append(shapely.Polygon(p.exterior))
    merged = shapely.unary_union(shapes)
    return [shapely.Polygon(q.exterior) for q in getattr(merged, "geoms", [merged])]


# -- random cities against the brute force ----------------------------------------------------


@pytest.mark.parametrize("seed", range(10))
def test_random_cities_match_the_brute_force(seed):
    # Sparse to dense, convex to strongly concave; ends anywhere (some round the city, some
    # between the buildings, some on a building's corner or edge).
    rng = np.random.default_rng(900 + seed)
    n = int(rng.integers(5, 25))
    shapes = random_polygons(rng, n, extent=1000.0 if seed % 2 else 500.0,
                             size=(20.0, 120.0), concave=float(rng.uniform(0.0, 0.7)))
    P = _polys(shapes)
    mesh = NavMesh(P, box=(-150, -150, 1150, 1150))
    checked = 0
    for k in range(8):
        if k % 3 == 2:  # on a corner, or in the middle of an edge
            shape = shapes[int(rng.integers(len(shapes)))]
            ring = np.asarray(shape.exterior.coords)
            i = int(rng.integers(len(ring) - 1))
            s = _on_boundary(shape, ring[i], ring[i + 1], 0.0 if rng.uniform() < 0.5 else 0.5)
        else:
            s = rng.uniform(-100, 1100, 2)
        g = rng.uniform(-100, 1100, 2)
        if P.contains(np.array([s, g])).any() or not _outside(shapes, g):
            continue
        ref = brute_force_polygon_length(s, g, shapes)
        found = mesh.path(s, g)
        if not np.isfinite(ref):
            assert not found.success
            continue
        _check(found, s, g, shapes, ref)
        checked += 1
        if checked == 3:
            break
    assert checked >= 1


@pytest.mark.parametrize("seed", range(3))
def test_axis_aligned_blocks_with_collinear_ends_match_the_brute_force(seed):
    # Integer blocks: rays through corners, ends on a block's edge line or corner, paths
    # along edges; every orientation test meets exact zeros here.
    rng = np.random.default_rng(40 + seed)
    shapes = _grid_city(rng)
    P = _polys(shapes)
    mesh = NavMesh(P, box=(-10, -10, 60, 60))
    corners = np.concatenate([np.asarray(p.exterior.coords)[:-1] for p in shapes])
    done = 0
    for _ in range(12):
        kind = int(rng.integers(3))

        def pick():
            if kind == 0:
                return rng.integers(-5, 56, 2).astype(float)
            if kind == 1:
                return corners[rng.integers(len(corners))].copy()
            return corners[rng.integers(len(corners))] + 0.5 * rng.integers(-1, 2, 2)

        s, g = pick(), pick()
        if P.contains(np.array([s, g])).any():
            continue
        _check_against_brute_force(mesh, s, g, shapes)
        done += 1
        if done == 3:
            break
    assert done == 3


@pytest.mark.parametrize("seed", range(3))
def test_rotated_blocks_with_collinear_ends_match_the_brute_force(seed):
    # The same blocks scaled up, rotated and moved: the collinearities are still there but
    # only up to rounding, so the orientation tests see tiny values of either sign.
    rng = np.random.default_rng(60 + seed)
    angle, scale, shift = 0.3 + 0.25 * seed, 20.0, np.array([1234.5, -987.25])
    rot = np.array([[math.cos(angle), -math.sin(angle)], [math.sin(angle), math.cos(angle)]])

    def place(q):
        return scale * np.asarray(q, dtype=float) @ rot.T + shift

    blocks = _grid_city(rng)
    shapes = [shapely.Polygon(place(np.asarray(p.exterior.coords))) for p in blocks]
    P = _polys(shapes)
    mesh = NavMesh(P, margin=300.0)
    corners = np.concatenate([np.asarray(p.exterior.coords)[:-1] for p in blocks])
    done = 0
    for _ in range(12):
        kind = int(rng.integers(3))
        ends = [rng.integers(-5, 56, 2) if kind == 0 else
                corners[rng.integers(len(corners))] + (0.5 * rng.integers(-1, 2, 2)
                                                       if kind == 2 else 0.0)
                for _ in range(2)]
        s, g = place(ends[0]), place(ends[1])
        if P.contains(np.array([s, g])).any() or any(
                p.contains(shapely.Point(q)) for p in shapes for q in (s, g)):
            continue  # inside, or on an edge but rounded inside (which GEOS would see)
        _check_against_brute_force(mesh, s, g, shapes)
        done += 1
        if done == 3:
            break
    assert done == 3


def test_a_dense_concave_district_matches_the_brute_force():
    rng = np.random.default_rng(77)
    shapes = random_polygons(rng, 32, extent=300.0, size=(10.0, 45.0), concave=0.6)
    P = _polys(shapes)
    s, g = np.array([-30.0, 15.0]), np.array([330.0, 290.0])
    assert _outside(shapes, s, g)
    found = polyanya_path(s, g, P)
    assert found.planner == "visibility" and found.optimal_length == found.length
    _check(found, s, g, shapes, brute_force_polygon_length(s, g, shapes))


@pytest.mark.parametrize("seed", range(4))
def test_same_as_the_visibility_planner_on_larger_cities(seed):
    # Too many vertices for the brute force: the visibility-graph planner (a different
    # algorithm, its own segment tests) is the reference; both are exact.
    rng = np.random.default_rng(500 + seed)
    shapes = random_polygons(rng, 150, extent=2500.0, size=(15.0, 80.0), concave=0.4)
    P = _polys(shapes)
    mesh = NavMesh(P)
    for _ in range(2):
        s, g = rng.uniform(0, 2500, 2), rng.uniform(0, 2500, 2)
        if not _outside(shapes, s, g):
            continue
        ours = polyanya_path(s, g, P, mesh=mesh)
        theirs = polygon_visibility_path(s, g, P)
        assert theirs.success and ours.success
        assert ours.length == pytest.approx(theirs.length, rel=1e-9)
        assert path_penetration(ours.waypoints, shapes) < 1e-6


# -- hand-built cases with known answers ------------------------------------------------------


SQUARE = shapely.box(-10.0, -10.0, 10.0, 10.0)


@pytest.mark.parametrize("s, g, expected", [
    # Ends symmetric about the square: two shortest paths of equal length (a tie the root
    # pruning must keep): 2 sqrt(20^2 + 10^2) + 20.
    ((-30.0, 0.0), (30.0, 0.0), 2 * math.hypot(20.0, 10.0) + 20.0),
    # Off the axis: round the nearer side, sqrt(20^2 + 7^2) + 20 + sqrt(20^2 + 7^2).
    ((-30.0, 3.0), (30.0, 3.0), 2 * math.hypot(20.0, 7.0) + 20.0),
    # Both ends on edges (the midpoints of opposite sides): 10 + 20 + 10.
    ((-10.0, 0.0), (10.0, 0.0), 40.0),
    # On opposite corners: two sides, either way.
    ((-10.0, -10.0), (10.0, 10.0), 40.0),
    # Along a side, from corner to corner: the side itself.
    ((-10.0, 10.0), (10.0, 10.0), 20.0),
    # From a corner up a side, then on to a point beyond the next corner: 20 + sqrt(20^2 +
    # 10^2) (the other way, 20 + 30, is longer).
    ((-10.0, -10.0), (10.0, 20.0), 20.0 + math.hypot(20.0, 10.0)),
    # The start is the goal.
    ((-20.0, 5.0), (-20.0, 5.0), 0.0),
])
def test_a_square_in_closed_form(s, g, expected):
    s, g = np.asarray(s), np.asarray(g)
    mesh = NavMesh(_polys([SQUARE]))
    _check(mesh.path(s, g), s, g, [SQUARE], expected, rel=1e-12)
    assert mesh.path(g, s).length == pytest.approx(expected, rel=1e-12)


def test_a_line_grazing_corners_and_running_along_edges_stays_straight():
    # A row of blocks whose tops lie on y = 5, and a diamond whose corner touches that line
    # between two blocks:
    # the straight segment is free (touching is allowed), so it is the answer.
    shapes = [shapely.box(10.0 * k, 0.0, 10.0 * k + 6.0, 5.0) for k in range(5)]
    shapes.append(shapely.Polygon([(28.0, 5.0), (31.0, 8.0), (28.0, 11.0), (25.0, 8.0)]))
    P = _polys(shapes)
    mesh = NavMesh(P, margin=20.0)
    for s, g in (((-5.0, 5.0), (60.0, 5.0)), ((0.0, 5.0), (46.0, 5.0)),
                 ((-5.0, 2.0), (55.0, 8.0))):
        s, g = np.asarray(s), np.asarray(g)
        ref = brute_force_polygon_length(s, g, shapes)
        _check(mesh.path(s, g), s, g, shapes, ref)
    # The first two are straight: closed form.
    assert mesh.path((-5.0, 5.0), (60.0, 5.0)).length == pytest.approx(65.0, rel=1e-12)


U_SHAPE = shapely.Polygon([(0, 0), (10, 0), (10, 10), (8, 10), (8, 2), (2, 2), (2, 10),
                           (0, 10)])


def test_a_goal_in_a_courtyard_like_pocket():
    # The pocket opens at the top: from below, up one side to the top corner, over the arm's
    # end to the opening's corner, then down to the goal:
    # sqrt(5^2 + 5^2) + 10 + 2 + sqrt(3^2 + 7^2).
    expected = math.hypot(5.0, 5.0) + 10.0 + 2.0 + math.hypot(3.0, 7.0)
    s, g = np.array([5.0, -5.0]), np.array([5.0, 3.0])
    mesh = NavMesh(_polys([U_SHAPE]), margin=10.0)
    assert (mesh.pocket_exit >= 0).any()  # the pocket's triangles hang by one edge
    _check(mesh.path(s, g), s, g, [U_SHAPE], expected, rel=1e-12)
    _check(mesh.path(g, s), g, s, [U_SHAPE], expected, rel=1e-12)  # out of the pocket
    # From one pocket's bottom corner to a point above the opening, and between two
    # points in the pocket.
    for a, b in (((2.0, 2.0), (5.0, 14.0)), ((3.0, 3.0), (7.5, 9.5))):
        a, b = np.asarray(a), np.asarray(b)
        _check(mesh.path(a, b), a, b, [U_SHAPE], brute_force_polygon_length(a, b, [U_SHAPE]))


def test_collinear_vertices_slivers_and_a_near_touch():
    # Blocks with extra vertices along straight sides (free angle exactly pi), a block whose
    # corner stops 1 mm short of another's side (a thin triangle between them), and ends
    # lined up with the sides.
    a = shapely.Polygon([(0, 0), (5, 0), (10, 0), (10, 5), (10, 10), (5, 10), (0, 10), (0, 5)])
    b = shapely.Polygon([(10.001, 4.0), (20.0, -3.0), (20.0, 14.0)])
    c = shapely.Polygon([(-8, 12), (-2, 12), (-2, 12.5), (-5, 12.5), (-8, 12.5)])
    shapes = [a, b, c]
    P = _polys(shapes)
    mesh = NavMesh(P, margin=15.0)
    tri = mesh.vertices[mesh.triangles]
    e1, e2 = tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0]
    assert np.all(e1[:, 0] * e2[:, 1] - e1[:, 1] * e2[:, 0] > 0)  # no flat, no flipped
    for s, g in (((-5.0, 0.0), (25.0, 10.0)), ((-5.0, 10.0), (30.0, 10.0)),
                 ((5.0, -2.0), (5.0, 20.0)), ((10.0005, 4.0), (-10.0, 12.25)),
                 ((0.0, 5.0), (20.0, 5.5))):
        s, g = np.asarray(s), np.asarray(g)
        _check(mesh.path(s, g), s, g, shapes, brute_force_polygon_length(s, g, shapes))


@pytest.mark.parametrize("half_width", [1e-12, 0.0])
def test_a_cone_thinner_than_the_tolerance_passes_its_far_vertex_on(half_width):
    # A cone from r through an interval of 2e-12 m (or a single point) aimed exactly at the
    # far vertex p: both rays pass within the geometric tolerance of p, so neither far edge
    # gets a piece of positive length; p itself must still be handed on, as a point, across
    # both far edges (else a path through p along that ray is lost).
    from docopt_cli.planning.exact import polyanya as pa

    mesh = NavMesh(_polys([SQUARE]), margin=20.0)
    tri, nbr, v = mesh.triangles, mesh.neighbours, mesh.vertices
    t, j = next((t, j) for t in range(len(mesh)) for j in range(3)
                if nbr[t, (j + 1) % 3] >= 0 and nbr[t, (j + 2) % 3] >= 0)
    x, y, p = v[tri[t, j]], v[tri[t, (j + 1) % 3]], v[tri[t, (j + 2) % 3]]
    mid = 0.5 * (x + y)
    r = mid + 0.5 * (mid - p)  # across the edge x -> y, on the line through p and mid
    e = (y - x) / np.hypot(*(y - x))
    search = pa._Search(mesh, r, np.array([1e4, 1e4]), [], [])
    node = np.zeros((pa._ROWS, 1))
    node[[pa._AX, pa._AY], 0] = mid - half_width * e
    node[[pa._BX, pa._BY], 0] = mid + half_width * e
    node[pa._T, 0], node[pa._J, 0] = t, j
    succ, _ = search.step(node)
    at_p = np.all(np.isclose(succ[[pa._AX, pa._AY]].T, p, rtol=0, atol=1e-12)
                  & np.isclose(succ[[pa._BX, pa._BY]].T, p, rtol=0, atol=1e-12), axis=1)
    assert set(succ[pa._T, at_p].astype(int)) == {nbr[t, (j + 1) % 3], nbr[t, (j + 2) % 3]}


def test_a_zero_area_triangle_is_flipped_away():
    # Two triangles over the quad (0,0), (1,-1), (2,0), (1,0): (0,0)-(2,0)-(1,0) has no area;
    # flipping the shared edge gives (0,0)-(1,-1)-(1,0) and (1,-1)-(2,0)-(1,0).
    vertices = np.array([[0.0, 0.0], [2.0, 0.0], [1.0, 0.0], [1.0, -1.0]])
    tri = np.array([[0, 1, 2], [1, 0, 3]])
    nbr, nbr_edge = _adjacency(tri, 4)
    assert _flip_slivers(vertices, tri, nbr, nbr_edge) == 1
    p = vertices[tri]
    area2 = (p[:, 1, 0] - p[:, 0, 0]) * (p[:, 2, 1] - p[:, 0, 1]) - \
        (p[:, 1, 1] - p[:, 0, 1]) * (p[:, 2, 0] - p[:, 0, 0])
    assert np.allclose(area2, [1.0, 1.0])
    n2, e2 = _adjacency(tri, 4)
    assert np.array_equal(nbr, n2) and np.array_equal(nbr_edge, e2)  # kept consistent


# -- the box, failures -------------------------------------------------------------------------


def test_a_box_cut_by_a_wall_and_the_widening_that_fixes_it():
    # A wall across the whole box: inside it the goal cannot be reached; polyanya_path
    # searches again in a box holding every polygon and goes round the wall's end.
    wall = shapely.box(40.0, -20.0, 60.0, 120.0)
    P = _polys([wall])
    s, g = np.array([10.0, 50.0]), np.array([90.0, 50.0])
    inside = NavMesh(P, box=(0.0, 0.0, 100.0, 100.0)).path(s, g)
    assert not inside.success and "cannot be reached" in inside.message
    found = polyanya_path(s, g, P, box=(0.0, 0.0, 100.0, 100.0))
    # Round the top: sqrt(30^2 + 70^2) + 20 + sqrt(30^2 + 70^2).
    _check(found, s, g, [wall], 2 * math.hypot(30.0, 70.0) + 20.0, rel=1e-12)


def test_a_path_that_must_leave_a_small_box_is_flagged_then_found():
    # A building crossing the box's top side: inside the box the way is underneath it, but
    # the shortest way passes over its top, outside the box. The first is flagged (its
    # ellipse leaves the box); widening finds the second.
    shapes = [shapely.box(40.0, 20.0, 60.0, 103.0)]
    P = _polys(shapes)
    s, g = np.array([10.0, 90.0]), np.array([90.0, 90.0])
    boxed = NavMesh(P, box=(0.0, 0.0, 100.0, 100.0)).path(s, g)
    assert boxed.success and not boxed.exact
    assert boxed.length == pytest.approx(2 * math.hypot(30.0, 70.0) + 20.0, rel=1e-12)
    found = polyanya_path(s, g, P, box=(0.0, 0.0, 100.0, 100.0))
    _check(found, s, g, shapes, 2 * math.hypot(30.0, 13.0) + 20.0, rel=1e-12)


def test_an_exactness_flag_when_the_ellipse_leaves_the_box():
    # A building between the ends wide enough that the way round passes close to a tight
    # box's side: the found path is the best inside the box, flagged not exact unless the
    # ellipse of its length fits.
    shapes = [shapely.box(40.0, 5.0, 60.0, 95.0)]
    P = _polys(shapes)
    s, g = np.array([10.0, 50.0]), np.array([90.0, 50.0])
    found = NavMesh(P, box=(0.0, 0.0, 100.0, 100.0)).path(s, g)
    assert found.success and not found.exact  # the ellipse reaches past y = 100 and y = 0
    wide = polyanya_path(s, g, P, box=(0.0, 0.0, 100.0, 100.0))
    _check(wide, s, g, shapes, 2 * math.hypot(30.0, 45.0) + 20.0, rel=1e-12)


def test_the_ellipse_box_bounds_every_path_that_short():
    # Dense points of the ellipse |p - s| + |p - g| = L (checked) lie in the box and touch
    # its four sides.
    s, g, length = np.array([3.0, -2.0]), np.array([40.0, 25.0]), 60.0
    c, f = 0.5 * (s + g), 0.5 * np.hypot(*(g - s))
    a, b = 0.5 * length, math.sqrt((0.5 * length) ** 2 - f * f)
    u = (g - s) / (2 * f)
    n = np.array([-u[1], u[0]])
    phi = np.linspace(0.0, 2 * math.pi, 200_001)
    pts = c + a * np.cos(phi)[:, None] * u + b * np.sin(phi)[:, None] * n
    assert np.allclose(np.hypot(*(pts - s).T) + np.hypot(*(pts - g).T), length, rtol=1e-12)
    box = ellipse_box(s, g, length)
    assert np.allclose(box, [*pts.min(axis=0), *pts.max(axis=0)], rtol=0, atol=1e-6)


def test_failures_say_why():
    P = _polys([SQUARE])
    mesh = NavMesh(P)
    inside = mesh.path((0.0, 0.0), (30.0, 0.0))
    assert not inside.success and "start lies inside polygon 0" in inside.message
    out = mesh.path((-30.0, 0.0), (1e6, 0.0))
    assert not out.success and "outside" in out.message
    res = polyanya_path((-30.0, 0.0), (5.0, 5.0), P)
    assert not res.success and "goal lies inside" in res.message
    with pytest.raises(ValueError, match="box"):
        NavMesh(P, box=(0.0, 0.0, -1.0, 1.0))


def test_time_limit():
    rng = np.random.default_rng(3)
    shapes = random_polygons(rng, 300, extent=3000.0, size=(15.0, 60.0))
    P = _polys(shapes)
    mesh = NavMesh(P)
    found = mesh.path((-50.0, 1500.0), (3050.0, 1400.0), time_limit=0.0)
    assert not found.success and "gave up" in found.message


# -- the mesh ------------------------------------------------------------------------------------


def test_the_mesh_is_the_free_space_and_its_strips_meet_edge_to_edge():
    rng = np.random.default_rng(21)
    shapes = random_polygons(rng, 60, extent=800.0, size=(15.0, 70.0), concave=0.5)
    P = _polys(shapes)
    box = (-50.0, -50.0, 850.0, 850.0)
    one = NavMesh(P, box=box, strip_vertices=10**9)
    many = NavMesh(P, box=box, strip_vertices=100)  # a dozen strips, cut through buildings
    assert many.stitched
    free = shapely.box(*box).difference(shapely.union_all(shapes))
    for mesh in (one, many):
        p = mesh.vertices[mesh.triangles]
        area2 = (p[:, 1, 0] - p[:, 0, 0]) * (p[:, 2, 1] - p[:, 0, 1]) - \
            (p[:, 1, 1] - p[:, 0, 1]) * (p[:, 2, 0] - p[:, 0, 0])
        assert np.all(area2 > 0)
        assert 0.5 * area2.sum() == pytest.approx(free.area, rel=1e-9)
        # Adjacency is symmetric and the shared edges are the same two vertices.
        t, k = np.nonzero(mesh.neighbours >= 0)
        n, m = mesh.neighbours[t, k], mesh.neighbour_edge[t, k]
        assert np.array_equal(mesh.neighbours[n, m], t)
        tri = mesh.triangles
        assert np.array_equal(tri[t, k], tri[n, (m + 1) % 3])
        # Walls lie on a building's ring or on the box.
        t, k = np.nonzero(mesh.neighbours < 0)
        mid = 0.5 * (mesh.vertices[tri[t, k]] + mesh.vertices[tri[t, (k + 1) % 3]])
        on_ring = shapely.distance(shapely.points(mid), free.boundary) < 1e-9
        assert on_ring.all()
    for _ in range(3):
        s, g = rng.uniform(-40, 840, 2), rng.uniform(-40, 840, 2)
        if not _outside(shapes, s, g):
            continue
        assert one.path(s, g).length == pytest.approx(many.path(s, g).length, rel=1e-12)


@settings(max_examples=12, deadline=None,
          suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture])
@given(st.data())
def test_property_ends_on_boundaries_and_anywhere(data):
    # Ends drawn anywhere in the box or on a building's boundary (corner or edge point):
    # always the brute force's length, never through a building.
    shapes = _PROPERTY_CITY

    def end():
        if data.draw(st.booleans()):
            shape = shapes[data.draw(st.integers(0, len(shapes) - 1))]
            ring = np.asarray(shape.exterior.coords)
            i = data.draw(st.integers(0, len(ring) - 2))
            return _on_boundary(shape, ring[i], ring[i + 1],
                                data.draw(st.sampled_from([0.0, 0.5, 0.25])))
        return np.array([data.draw(st.floats(-40.0, 440.0)), data.draw(st.floats(-40.0, 440.0))])

    s, g = end(), end()
    if _PROPERTY_POLYS.contains(np.array([s, g])).any():
        return
    _check_against_brute_force(_PROPERTY_MESH, s, g, shapes)


_PROPERTY_CITY = random_polygons(np.random.default_rng(12), 14, extent=400.0, size=(20.0, 70.0),
                                 concave=0.5)
_PROPERTY_POLYS = _polys(_PROPERTY_CITY)
_PROPERTY_MESH = NavMesh(_PROPERTY_POLYS, box=(-60.0, -60.0, 460.0, 460.0))


def test_strips_triangulated_on_several_threads_give_the_same_mesh(monkeypatch):
    # The strips are triangulated in threads (GEOS releases the GIL); the mesh must be the
    # one triangulated strip after strip, array for array.
    rng = np.random.default_rng(31)
    P = _polys(random_polygons(rng, 80, extent=900.0, size=(15.0, 70.0), concave=0.4))
    meshes = []
    for threads in (1, 3):
        monkeypatch.setattr(polyanya, "MESH_THREADS", threads)
        meshes.append(NavMesh(P, strip_vertices=100, triangulator="geos"))
    a, b = meshes
    assert len(a) > 500
    for name in ("vertices", "triangles", "neighbours", "neighbour_edge", "pocket_exit"):
        assert np.array_equal(getattr(a, name), getattr(b, name)), name


def _triangle_areas(vertices, tri):
    p = vertices[tri]
    return 0.5 * ((p[:, 1, 0] - p[:, 0, 0]) * (p[:, 2, 1] - p[:, 0, 1])
                  - (p[:, 1, 1] - p[:, 0, 1]) * (p[:, 2, 0] - p[:, 0, 0]))


@pytest.mark.skipif("cdt" not in TRIANGULATORS, reason="needs pythoncdt (the geo extra)")
def test_cdt_keeps_nested_parts_and_rings_touching_at_a_point():
    # The free space as shapely gives it: a part with a courtyard-like hole, a second part
    # inside that hole with a hole of its own (depth 3: kept), and two holes of the first part
    # touching at a corner (one vertex in the triangulation). The triangles tile exactly it.
    outer = shapely.Polygon([(0, 0), (100, 0), (100, 100), (0, 100)],
                            [[(20, 20), (80, 20), (80, 80), (20, 80)],
                             [(5, 5), (15, 5), (15, 15), (5, 15)],
                             [(15, 15), (19, 15), (19, 19), (15, 19)]])
    inner = shapely.Polygon([(30, 30), (70, 30), (70, 70), (30, 70)],
                            [[(45, 45), (55, 45), (55, 55), (45, 55)]])
    free = shapely.MultiPolygon([outer, inner])
    assert free.is_valid
    vertices, tri = polyanya._cdt_triangles(polyanya._cdt_module("cdt"), free)
    area = _triangle_areas(vertices, tri)
    assert np.all(np.abs(area) > 0)
    assert np.abs(area).sum() == pytest.approx(free.area, rel=1e-12)
    centroids = shapely.points(vertices[tri].mean(axis=1))
    assert shapely.contains(free, centroids).all()
    assert len(vertices) == 4 + 4 + 4 + 4 + 4 + 4 - 1  # the touching corner once


@pytest.mark.skipif("cdt" not in TRIANGULATORS, reason="needs pythoncdt (the geo extra)")
def test_cdt_and_geos_meshes_tile_the_same_free_space_with_the_same_paths():
    rng = np.random.default_rng(44)
    shapes = random_polygons(rng, 70, extent=900.0, size=(15.0, 70.0), concave=0.5)
    P = _polys(shapes)
    box = (-60.0, 100.0, 960.0, 700.0)  # cuts through buildings on two sides
    cdt = NavMesh(P, box=box, triangulator="cdt")
    geos = NavMesh(P, box=box, triangulator="geos", strip_vertices=150)
    assert (cdt.triangulator, geos.triangulator) == ("cdt", "geos")
    free = shapely.box(*box).difference(shapely.union_all(shapes))
    for mesh in (cdt, geos):
        area = _triangle_areas(mesh.vertices, mesh.triangles)
        assert np.all(area > 0)  # counter-clockwise, none degenerate
        assert area.sum() == pytest.approx(free.area, rel=1e-9)
    for _ in range(6):
        s, g = rng.uniform((-50, 110), (950, 690)), rng.uniform((-50, 110), (950, 690))
        if not _outside(shapes, s, g):
            continue
        a, b = cdt.path(s, g), geos.path(s, g)
        assert a.success == b.success
        if a.success:
            assert a.length == pytest.approx(b.length, rel=1e-12)


def test_a_free_space_cdt_refuses_goes_to_geos_under_auto(monkeypatch):
    def refuse(cdt, free):
        raise ValueError("the free space could not be triangulated (CDT: test)")

    monkeypatch.setattr(polyanya, "_cdt_module", lambda choice: object())
    monkeypatch.setattr(polyanya, "_cdt_triangles", refuse)
    P = _polys([shapely.box(0, 0, 10, 10)])
    mesh = NavMesh(P, box=(-20.0, -20.0, 30.0, 30.0), triangulator="auto")
    assert mesh.triangulator == "geos"
    assert mesh.path((-10.0, 5.0), (20.0, 5.0)).length == pytest.approx(
        2 * math.hypot(10.0, 5.0) + 10.0, rel=1e-12)
    with pytest.raises(ValueError, match="CDT: test"):
        NavMesh(P, box=(-20.0, -20.0, 30.0, 30.0), triangulator="cdt")


def test_an_unknown_triangulator_is_refused():
    with pytest.raises(ValueError, match="triangulator"):
        NavMesh(_polys([shapely.box(0, 0, 1, 1)]), triangulator="earcut")
