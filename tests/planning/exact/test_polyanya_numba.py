"""The compiled scalar A* of Polyanya (docopt_cli/planning/_polyanya_numba.py) against the
numpy kernel (a different search order: waves, not a heap) and the all-vertex brute force
(tests/brute_polygons.py, GEOS predicates), on many random cities; its heuristic against a
direct 1-D minimisation. Skipped when numba is not installed."""

from __future__ import annotations

import math

import numpy as np
import pytest

shapely = pytest.importorskip("shapely")

from scipy.optimize import minimize_scalar  # noqa: E402

from docopt_cli.planning.exact import _polyanya_numba as compiled  # noqa: E402
from docopt_cli.planning.exact import polyanya  # noqa: E402
from docopt_cli.planning.exact.polyanya import NavMesh  # noqa: E402
from docopt_cli.planning.obstacles.polygons import Polygons  # noqa: E402
from tests.brute_polygons import (  # noqa: E402
    brute_force_polygon_length,
    path_penetration,
    random_polygons,
)

pytestmark = pytest.mark.skipif(not compiled.AVAILABLE, reason="numba is not installed")


def _polys(shapes):
    return Polygons.from_rings([np.asarray(p.exterior.coords) for p in shapes])


def _free(shapes, q):
    return not any(p.intersects(shapely.Point(q)) for p in shapes)


def _polyline(wp):
    return float(np.sum(np.hypot(*np.diff(wp, axis=0).T)))


def test_the_heuristic_is_the_shortest_way_through_the_segment():
    # min over p in [a, b] of |r - p| + |p - t|: a convex function of p's parameter, minimised
    # directly (bounded Brent); both kernels' closed form (the goal mirrored when on the
    # root's side) must agree with it, and with each other to rounding.
    rng = np.random.default_rng(5)
    for _ in range(300):
        r, a, b, t = rng.uniform(-10, 10, (4, 2))
        if rng.uniform() < 0.2:
            t = r + rng.uniform(0.1, 1.0) * (a - r) + rng.uniform(-0.5, 0.5, 2)  # near a
        h, bend = compiled._through(*r, *a, *b, *t)

        def length(w, a=a, b=b, r=r, t=t):
            p = a + w * (b - a)
            return math.hypot(*(p - r)) + math.hypot(*(t - p))

        best = minimize_scalar(length, bounds=(0.0, 1.0), method="bounded",
                               options={"xatol": 1e-12})
        ref = min(best.fun, length(0.0), length(1.0))
        assert h == pytest.approx(ref, rel=1e-9, abs=1e-9)
        if bend == 1:
            assert h == pytest.approx(length(0.0), rel=1e-12)
        elif bend == 2:
            assert h == pytest.approx(length(1.0), rel=1e-12)
        with np.errstate(divide="ignore", invalid="ignore"):
            hn = polyanya._through(*(np.array([c]) for c in (*r, *a, *b)), *t)
        assert hn[0] == pytest.approx(h, rel=1e-12)
    # A point interval: through the point, never nan.
    h, bend = compiled._through(0.0, 0.0, 3.0, 4.0, 3.0, 4.0, 6.0, 0.0)
    assert bend == 1 and h == pytest.approx(10.0, rel=1e-15)


@pytest.mark.parametrize("seed", range(10))
def test_random_cities_both_kernels_and_the_brute_force(seed):
    # Sparse to dense, convex to strongly concave; ends anywhere, some on a corner or an edge
    # of a building. The compiled search and the numpy one find the same length (to 1e-12),
    # that of the brute force (to 1e-9), and a polyline of that length out of every building.
    rng = np.random.default_rng(1300 + seed)
    shapes = random_polygons(rng, int(rng.integers(4, 18)), extent=600.0,
                             size=(15.0, 110.0), concave=float(rng.uniform(0.0, 0.7)))
    P = _polys(shapes)
    mesh = NavMesh(P, box=(-120, -120, 720, 720))
    checked = 0
    for k in range(20):
        if k % 3 == 2:
            ring = np.asarray(shapes[int(rng.integers(len(shapes)))].exterior.coords)
            i = int(rng.integers(len(ring) - 1))
            s = ring[i] if rng.uniform() < 0.5 else 0.5 * (ring[i] + ring[i + 1])
        else:
            s = rng.uniform(-100, 700, 2)
        g = rng.uniform(-100, 700, 2)
        if P.contains(np.array([s, g])).any() or not _free(shapes, g):
            continue
        if not _free(shapes, s) and shapely.Point(s).within(shapely.union_all(shapes)):
            continue  # rounded into a building
        ours = mesh.path(s, g, kernel="numba")
        theirs = mesh.path(s, g, kernel="numpy")
        ref = brute_force_polygon_length(s, g, shapes)
        if not np.isfinite(ref):
            assert not ours.success and not theirs.success
            continue
        assert ours.success, ours.message
        assert ours.length == pytest.approx(theirs.length, rel=1e-12)
        assert ours.length == pytest.approx(ref, rel=1e-9, abs=1e-9)
        assert np.array_equal(ours.waypoints[0], s) and np.array_equal(ours.waypoints[-1], g)
        assert _polyline(ours.waypoints) == pytest.approx(ours.length, rel=1e-12)
        assert path_penetration(ours.waypoints, shapes) < 1e-6
        checked += 1
        if checked == 3:
            break
    assert checked >= 2


def test_a_larger_city_both_kernels():
    # Too many vertices for the brute force: the two kernels against each other.
    rng = np.random.default_rng(88)
    shapes = random_polygons(rng, 250, extent=3000.0, size=(15.0, 90.0), concave=0.5)
    P = _polys(shapes)
    mesh = NavMesh(P)
    done = 0
    while done < 4:
        s, g = rng.uniform(0, 3000, (2, 2))
        if not (_free(shapes, s) and _free(shapes, g)):
            continue
        ours, theirs = mesh.path(s, g, kernel="numba"), mesh.path(s, g, kernel="numpy")
        assert ours.success and theirs.success
        assert ours.length == pytest.approx(theirs.length, rel=1e-12)
        assert path_penetration(ours.waypoints, shapes) < 1e-6
        done += 1


def test_growing_tables_and_slices_change_nothing():
    # A node table of 16 rows, doubled dozens of times, and slices of 7 expansions: the
    # answer of the default run, node for node (the same order: the heap is deterministic).
    rng = np.random.default_rng(9)
    shapes = random_polygons(rng, 200, extent=1500.0, size=(15.0, 90.0), concave=0.6)
    mesh = NavMesh(_polys(shapes))
    s, g = np.array([-40.0, 700.0]), np.array([1540.0, 800.0])
    runs = []
    for budget, capacity in ((20_000, 1 << 14), (7, 16)):
        st, gt = mesh.locate(s).tolist(), mesh.locate(g).tolist()
        prep = polyanya._Search(mesh, s, g, st, gt)
        runs.append(compiled.search(
            prep.TAB, prep.VX, prep.VY, prep.TV, prep.NB, prep.NE, prep.PX, prep.keep,
            prep.goal_mask, prep.best_root, s, g, prep.s_tris, eps=prep.eps,
            slack=polyanya.ROOT_SLACK, budget=budget, capacity=capacity))
    (wp0, e0, n0), (wp1, e1, n1) = runs
    assert e0 == e1 and n0 == n1 and e0 > 100
    assert np.array_equal(wp0, wp1)
    assert _polyline(wp0) == pytest.approx(mesh.path(s, g, kernel="numpy").length, rel=1e-12)


def test_a_walled_in_goal_and_the_time_limit():
    # A ring of four walls round the goal (touching at the corners): no way in.
    walls = [shapely.box(0, 0, 10, 1), shapely.box(9, 1, 10, 10), shapely.box(0, 9, 9, 10),
             shapely.box(0, 1, 1, 9)]
    mesh = NavMesh(_polys(walls), margin=10.0)
    for kernel in ("numba", "numpy"):
        found = mesh.path((-5.0, 5.0), (5.0, 5.0), kernel=kernel)
        assert not found.success and "cannot be reached" in found.message
    rng = np.random.default_rng(3)
    mesh = NavMesh(_polys(random_polygons(rng, 200, extent=2000.0, size=(15.0, 60.0))))
    found = mesh.path((-50.0, 1000.0), (2050.0, 900.0), time_limit=0.0, kernel="numba")
    assert not found.success and "gave up" in found.message and found.expanded == 0


def test_the_kernel_argument():
    mesh = NavMesh(_polys([shapely.box(-1, -1, 1, 1)]))
    with pytest.raises(ValueError, match="kernel"):
        mesh.path((-5.0, 0.0), (5.0, 0.0), kernel="fortran")
    a = mesh.path((-5.0, 0.0), (5.0, 0.5), kernel="numba")
    b = mesh.path((-5.0, 0.0), (5.0, 0.5), kernel="numpy")
    # Round the top corners: sqrt(4^2 + 1^2) + 2 + sqrt(4^2 + 0.5^2).
    expected = math.hypot(4.0, 1.0) + 2.0 + math.hypot(4.0, 0.5)
    assert a.length == pytest.approx(expected, rel=1e-12)
    assert b.length == pytest.approx(expected, rel=1e-12)


def test_auto_compiles_only_large_meshes(monkeypatch):
    # The two kernels expand different numbers of nodes (waves against a heap): "auto" takes
    # the numpy waves below COMPILED_MIN_TRIANGLES and the compiled heap from there on.
    rng = np.random.default_rng(12)
    mesh = NavMesh(_polys(random_polygons(rng, 60)))
    s, g = (-50.0, 480.0), (1050.0, 530.0)
    heap, waves = mesh.path(s, g, kernel="numba"), mesh.path(s, g, kernel="numpy")
    assert heap.expanded != waves.expanded and heap.length == pytest.approx(waves.length)
    assert len(mesh) < polyanya.COMPILED_MIN_TRIANGLES
    assert mesh.path(s, g, kernel="auto").expanded == waves.expanded
    monkeypatch.setattr(polyanya, "COMPILED_MIN_TRIANGLES", len(mesh))
    assert mesh.path(s, g, kernel="auto").expanded == heap.expanded


def test_loading_the_kernel_is_not_charged_to_the_time_limit():
    # In a fresh process the first compiled search loads the kernel (0.6-1 s; in a fresh
    # environment it compiles it, 8-15 s): a 0.3 s limit must still hold for the search
    # itself, which takes hundredths of a second here.
    import subprocess
    import sys

    code = (
        "import numpy as np, sys\n"
        "sys.path.insert(0, '.')\n"
        "from tests.brute_polygons import random_polygons\n"
        "from docopt_cli.planning.obstacles.polygons import Polygons\n"
        "from docopt_cli.planning.exact.polyanya import NavMesh\n"
        "shapes = random_polygons(np.random.default_rng(3), 200, extent=2000.0, "
        "size=(15.0, 60.0))\n"
        "mesh = NavMesh(Polygons.from_rings([np.asarray(p.exterior.coords) for p in shapes]))\n"
        "found = mesh.path((-50.0, 1000.0), (2050.0, 900.0), time_limit=0.3, kernel='numba')\n"
        "print(found.success, found.message)\n"
    )
    from pathlib import Path

    root = Path(__file__).resolve().parents[3]
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         cwd=root, check=True)
    assert out.stdout.startswith("True"), out.stdout + out.stderr


def test_the_background_load_uses_the_searches_argument_types(monkeypatch):
    # preload_kernel's thread runs one search on a tiny mesh so that a real search finds the
    # kernel loaded: it must have the argument types of every search, or the real search
    # would compile (8-15 s) a second specialisation.
    polyanya._load_kernel()
    rng = np.random.default_rng(5)
    mesh = NavMesh(_polys(random_polygons(rng, 40)), triangulator="geos")
    assert mesh.path((-50.0, 480.0), (1050.0, 530.0), kernel="numba").success
    assert len(compiled.run.signatures) == 1


def test_the_background_load_starts_once_and_only_for_large_meshes(monkeypatch):
    started = []

    class Thread:
        def __init__(self, target, name, daemon):
            assert target is polyanya._load_kernel and daemon
            started.append(name)

        def start(self):
            pass

    import threading

    monkeypatch.setattr(threading, "Thread", Thread)
    monkeypatch.setattr(polyanya, "_PRELOAD", [])
    polyanya.preload_kernel(polyanya.COMPILED_MIN_TRIANGLES // 4)  # a small mesh: no
    monkeypatch.setattr(polyanya, "KERNEL", "numpy")
    polyanya.preload_kernel(10 ** 6)  # the numpy waves asked for: no
    assert started == []
    monkeypatch.setattr(polyanya, "KERNEL", "auto")
    polyanya.preload_kernel(10 ** 6)
    polyanya.preload_kernel(10 ** 6)
    assert started == ["doc-aero-kernel-load"]
