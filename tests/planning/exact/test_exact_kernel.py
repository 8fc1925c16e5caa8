"""The exact planner among disks dispatches to the compiled lazy tangent-graph A*
(docopt_cli/planning/_tangent_numba.py) on large cities: against the relaxation (an
independent algorithm on the same graph) on random cities, paths checked against every disk
by tests/brute_planning.py (which shares no code with the package), and the dispatch rules.
Skipped when numba is not installed."""

from __future__ import annotations

import math

import numpy as np
import pytest

from docopt_cli.planning import exact
from docopt_cli.planning.cities import blocking_disks, random_city
from docopt_cli.planning.exact import _tangent_numba, tangent, visibility_path
from docopt_cli.planning.obstacles.disks import Disks
from docopt_cli.planning.result import WALLED_IN
from tests.brute_planning import path_penetration

pytestmark = pytest.mark.skipif(not _tangent_numba.AVAILABLE, reason="numba is not installed")


def _plan(kernel, monkeypatch, *args, **kwargs):
    monkeypatch.setattr(exact, "EXACT_KERNEL", kernel)
    return visibility_path(*args, **kwargs)


def _city(seed, n, extent, radius=(20.0, 80.0)):
    city = random_city(n, extent, radius, (200.0, 400.0), np.random.default_rng(seed))
    return blocking_disks(city, 300.0)


def _free_ends(d, extent, rng):
    w, h = extent
    while True:
        s, g = rng.uniform((0, 0), (w, h)), rng.uniform((0, 0), (w, h))
        if all(np.hypot(*(d.centers - p).T).min() > d.radii.max() + 1.0 for p in (s, g)):
            return s, g


@pytest.mark.parametrize("seed", range(8))
def test_the_compiled_planner_matches_the_relaxation(seed, monkeypatch):
    # Cities from sparse to dense (overlapping disks, closed passages), random ends: the same
    # exact length as the relaxation, a path that enters no disk, the same walled-in verdict.
    n = (60, 200, 600, 1200)[seed % 4]
    extent = (3000.0, 1500.0)
    d = _city(seed, n, extent)
    rng = np.random.default_rng(100 + seed)
    for _ in range(3):
        s, g = _free_ends(d, extent, rng)
        ref = _plan("relaxation", monkeypatch, s, g, d)
        got = _plan("compiled", monkeypatch, s, g, d)
        assert got.success == ref.success, (ref.message, got.message)
        assert got.planner == "visibility"
        if not ref.success:
            assert got.message == WALLED_IN
            continue
        assert got.optimal_length == pytest.approx(ref.optimal_length, rel=1e-9)
        assert got.cost == pytest.approx(ref.cost, rel=1e-9)
        assert np.array_equal(got.waypoints[0], s) and np.array_equal(got.waypoints[-1], g)
        assert path_penetration(got.waypoints, d.centers, d.radii) <= 1e-6
        assert got.optimal_length <= got.length <= got.optimal_length * (1 + 1e-3)


def test_ends_on_circles_and_a_closed_passage(monkeypatch):
    # Start and goal on circles (nodes of them), and two disks 1e-7 m apart whose gap no path
    # may take: both planners go round, to the same length.
    d = Disks(np.array([[0.0, 0.0], [100.0 + 1e-7, 0.0], [300.0, 40.0], [450.0, -30.0]]),
              np.array([50.0, 50.0, 60.0, 40.0]), np.arange(4))
    s = np.array([-50.0, 0.0])  # on the first circle
    g = np.array([490.0, -30.0])  # on the last
    ref = _plan("relaxation", monkeypatch, s, g, d)
    got = _plan("compiled", monkeypatch, s, g, d)
    assert ref.success and got.success
    assert got.optimal_length == pytest.approx(ref.optimal_length, rel=1e-12)
    assert path_penetration(got.waypoints, d.centers, d.radii) <= 1e-6
    # The gap between the first two disks is closed: the path cannot run along y = 0 there.
    near_gap = np.abs(got.waypoints[:, 0] - 50.0) < 1.0
    assert not np.any(near_gap & (np.abs(got.waypoints[:, 1]) < 1.0))


def test_a_single_disk_in_closed_form(monkeypatch):
    got = _plan("compiled", monkeypatch, [-10.0, 0.0], [10.0, 0.0],
                Disks(np.zeros((1, 2)), np.array([5.0]), np.arange(1)))
    assert got.optimal_length == pytest.approx(
        2 * math.sqrt(75) + 5 * (math.pi - 2 * math.acos(0.5)), rel=1e-12)


def test_auto_takes_the_compiled_planner_only_on_large_cities(monkeypatch):
    d = _city(3, 600, (3000.0, 1500.0))
    s, g = np.array([30.0, 1470.0]), np.array([2970.0, 30.0])
    monkeypatch.setattr(exact, "EXACT_KERNEL", "auto")
    small = visibility_path(s, g, d)
    assert "relaxation rounds" in small.message
    monkeypatch.setattr(exact, "KERNEL_MIN_DISKS", len(d))
    large = visibility_path(s, g, d)
    assert "nodes expanded" in large.message
    assert large.optimal_length == pytest.approx(small.optimal_length, rel=1e-9)
    monkeypatch.setattr(exact, "EXACT_KERNEL", "no such")
    with pytest.raises(ValueError, match="EXACT_KERNEL"):
        visibility_path(s, g, d)


def test_a_heading_cost_always_takes_the_relaxation(monkeypatch):
    from tests.planning.exact.test_directed import ConicCost

    d = _city(3, 600, (3000.0, 1500.0))
    s, g = np.array([30.0, 1470.0]), np.array([2970.0, 30.0])
    got = _plan("compiled", monkeypatch, s, g, d, edge_cost=ConicCost())
    assert got.success and "relaxation rounds" in got.message


def test_the_time_limit_leaves_out_the_compiled_codes_load(monkeypatch):
    # With a time limit the kernel is loaded by a one-disk query first (in a new environment
    # its compile takes 25-35 s): the limit is then the search's (the kernel's own test,
    # test_tangent_numba.py, checks that it gives up past it).
    d = _city(3, 600, (3000.0, 1500.0))
    s, g = np.array([30.0, 1470.0]), np.array([2970.0, 30.0])
    calls = []
    search = tangent.tangent_search

    def spy(*args, **kwargs):
        calls.append(kwargs.get("time_limit"))
        return search(*args, **kwargs)

    monkeypatch.setattr(tangent, "tangent_search", spy)
    ok = _plan("compiled", monkeypatch, s, g, d, time_limit=60.0)
    assert ok.success
    assert calls[0] is None and 0 < calls[1] <= 60.0  # the load first, without a limit
    assert ok.optimal_length == pytest.approx(
        _plan("relaxation", monkeypatch, s, g, d).optimal_length, rel=1e-9)
