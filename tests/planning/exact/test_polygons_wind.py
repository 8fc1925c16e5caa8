"""The pieces of the exact polygon planner's search, each against independent code (shapely
for the geometry, tests/brute_polygons.py for the optimum): the occlusion filter never calls
a free segment blocked, the taut test prunes only turns away from the polygon, the segment
cache answers as a fresh test would, and the batched search with all three stays exact on
cities denser than tests/planning/test_polygons.py uses."""

from __future__ import annotations

import numpy as np
import pytest

shapely = pytest.importorskip("shapely")

import docopt_cli.planning.exact.polygons_wind as pv  # noqa: E402
from docopt_cli.planning.obstacles.polygons import Polygons  # noqa: E402
from tests.brute_polygons import (  # noqa: E402
    brute_force_polygon_length,
    path_penetration,
    random_polygons,
)
from tests.planning.obstacles.test_polygons import _outside, _polys  # noqa: E402


def _enters(shapes, a, b):
    """shapely: whether each open segment a -> b shares a point with a polygon's interior."""
    tree = shapely.STRtree(shapes)
    lines = shapely.linestrings(np.stack([a, b], axis=1))
    out = np.zeros(len(a), dtype=bool)
    for li, pi in tree.query(lines).T:
        if not out[li] and shapely.relate_pattern(lines[li], shapes[pi], "T********"):
            out[li] = True
    return out


@pytest.mark.parametrize("seed", range(3))
def test_occlusion_filter_never_blocks_a_free_segment(seed):
    rng = np.random.default_rng(70 + seed)
    shapes = random_polygons(rng, 120, size=(10.0, 60.0), concave=0.6)
    P = _polys(shapes)
    nodes = P.vertices[np.nonzero(P.convex)[0]]
    src = nodes[rng.choice(len(nodes), 40, replace=False)]
    # From each source, to every other convex vertex and to random points.
    targets = np.concatenate([nodes, rng.uniform(-50, 1050, (400, 2))])
    rows = np.repeat(np.arange(len(src)), len(targets))
    ends = np.tile(targets, (len(src), 1))
    keep = np.hypot(*(ends - src[rows]).T) > 1e-6
    rows, ends = rows[keep], ends[keep]
    hidden = pv._Occluders(P).blocked(src, rows, ends)
    truth = _enters(shapes, src[rows], ends)
    assert not (hidden & ~truth).any(), "a free segment was called blocked"
    # And it is worth having: most long blocked segments are caught without a walk.
    far = truth & (np.hypot(*(ends - src[rows]).T) > 300.0)
    assert hidden[far].mean() > 0.5


def test_occlusion_filter_keeps_grazing_and_short_segments():
    # A square; a segment that runs along its top edge, one that grazes its corner, and one
    # that ends before it are free; one through its middle is caught.
    square = shapely.Polygon([(10, -5), (20, -5), (20, 5), (10, 5)])
    P = _polys([square])
    src = np.array([[0.0, 0.0], [0.0, 5.0]])
    rows = np.array([0, 0, 0, 1, 1])
    ends = np.array([[30.0, 0.0],     # through the middle: blocked
                     [30.0, 15.0],    # passes the corner (10, 5) above: free
                     [8.0, 0.0],      # stops short: free
                     [30.0, 5.0],     # along the top edge: free
                     [40.0, 5.0 + 1e-9]])  # a hair above the top edge: free
    hidden = pv._Occluders(P).blocked(src, rows, ends)
    assert hidden.tolist() == [True, False, False, False, False]
    assert _enters([square], src[rows], ends).tolist() == [True, False, False, False, False]


def test_taut_prunes_only_turns_away_from_the_polygon():
    # Node 2 is the top-left corner (0, 10) of the square (0, 0)-(10, 10), counter-clockwise:
    # its neighbours are (10, 10) before it and (0, 0) after it. Arriving from (-10, 0)
    # heading up and right, the square lies to the right of the path.
    pts = np.array([[-10.0, 0.0], [99.0, 99.0], [0.0, 10.0]])
    prev = np.array([[-10.0, 0.0], [99.0, 99.0], [10.0, 10.0]])
    nxt = np.array([[-10.0, 0.0], [99.0, 99.0], [0.0, 0.0]])
    parent = np.array([-1, -1, 0])
    turns = pv._turns(pts, prev, nxt, parent, np.array([2]))
    assert turns[3][0] == -1.0  # the polygon is on the right
    out = np.array([[1.0, 0.0],     # right, along the top edge: taut (wraps the square)
                    [1.0, 0.5],     # right a little: taut
                    [1.0, 1.0],     # straight on: taut
                    [0.0, 1.0],     # left, away from the square: not taut
                    [1.0, -0.5]])   # right into the square: not tangent
    ok = pv._taut(turns, np.zeros(len(out), dtype=np.int64), out, np.hypot(*out.T))
    assert ok.tolist() == [True, True, True, False, False]
    # The start has no parent: nothing is pruned there.
    free = pv._turns(pts, prev, nxt, parent, np.array([0]))
    assert free[3][0] == 0.0


def test_segment_cache_answers_as_a_fresh_test_would(monkeypatch):
    rng = np.random.default_rng(5)
    shapes = random_polygons(rng, 30)
    P = _polys(shapes)
    first = np.arange(0, len(P), 2)
    later = np.arange(1, len(P), 2)
    cache = pv._SegmentCache(P)
    cache.new_round(first)
    sub = P.subset(np.isin(np.arange(len(P)), first))
    a = rng.uniform(0, 1000, (300, 2))
    b = rng.uniform(0, 1000, (300, 2))
    keys = np.arange(300, dtype=np.int64) * 7 + 3
    got = cache.blocked(a, b, keys, sub)
    assert np.array_equal(got, sub.segments_blocked(a, b, ends_free=True))
    cache.merge()
    # The same keys again: answered from the store, with no test at all.
    calls = []
    monkeypatch.setattr(Polygons, "segments_blocked",
                        lambda self, *x, **k: calls.append(len(x[0])) or np.zeros(len(x[0]),
                                                                                  bool))
    again = cache.blocked(a, b, keys, sub)
    assert np.array_equal(again, got) and not calls
    monkeypatch.undo()
    # A new round: free segments are tested against the added polygons only, and the
    # answers match a fresh test against everything.
    cache.new_round(later)
    everything = P.subset(np.ones(len(P), dtype=bool))
    now = cache.blocked(a, b, keys, everything)
    assert np.array_equal(now, everything.segments_blocked(a, b, ends_free=True))
    assert (now | ~got).all()  # blocked stays blocked


def test_long_segments_walked_in_growing_pieces_match_shapely():
    rng = np.random.default_rng(11)
    shapes = random_polygons(rng, 60, size=(5.0, 30.0))
    P = _polys(shapes)
    a = rng.uniform(-100, 1100, (500, 2))
    b = rng.uniform(-100, 1100, (500, 2))
    ours = P.segments_blocked(a, b, window=1.0)  # pieces of 1, 2, 4, ... m
    assert np.array_equal(ours, P.segments_blocked(a, b))
    inside = P.contains(a) | P.contains(b)
    assert np.array_equal(ours[~inside], _enters(shapes, a, b)[~inside])


@pytest.mark.parametrize("seed", range(6))
def test_batched_search_is_exact_on_dense_cities(seed):
    rng = np.random.default_rng(900 + seed)
    shapes = random_polygons(rng, int(rng.integers(40, 70)), size=(10.0, 90.0),
                             concave=float(rng.uniform(0.3, 0.7)))
    s = np.array([rng.uniform(-50, 100), rng.uniform(0, 1000)])
    g = np.array([rng.uniform(900, 1050), rng.uniform(0, 1000)])
    if not _outside(shapes, s, g):
        pytest.skip("start or goal inside a polygon")
    result = pv.polygon_visibility_path(s, g, _polys(shapes))
    ref = brute_force_polygon_length(s, g, shapes)
    assert result.success
    assert result.length == pytest.approx(ref, rel=1e-9)
    assert path_penetration(result.waypoints, shapes) < 1e-6


def test_long_wall_between_close_ends_is_not_called_walled_in():
    # Round a 200 m wall between ends 2 m apart: 201.0025 m, longer than the ends' distance
    # to any corner of the wall's box summed (200.0125 m), which the planner once took for
    # the longest possible path and then gave up ("walled in").
    wall = [np.array([[-100.0, -0.5], [100.0, -0.5], [100.0, 0.5], [-100.0, 0.5]])]
    result = pv.polygon_visibility_path((0.0, -1.0), (0.0, 1.0), Polygons.from_rings(wall))
    assert result.success, result.message
    assert result.length == pytest.approx(2 * np.hypot(100.0, 0.5) + 1.0, rel=1e-12)


def test_multi_corner_detour_found_where_the_old_bound_gave_up():
    # A random city where the shortest path turns at many corners: the brute force (and
    # Polyanya) find 1139.85 m; the planner's old give-up bound reported it walled in.
    rng = np.random.default_rng(5)
    for n in (10, 25, 60):
        shapes = random_polygons(rng, n)
    s, g = np.array([-50.0, 500.0]), np.array([1050.0, 480.0])
    assert _outside(shapes, s, g)
    result = pv.polygon_visibility_path(s, g, _polys(shapes))
    assert result.success, result.message
    ref = brute_force_polygon_length(s, g, shapes)
    assert ref == pytest.approx(1139.8475, abs=1e-4)
    assert result.length == pytest.approx(ref, rel=1e-9)
    assert path_penetration(result.waypoints, shapes) < 1e-6
