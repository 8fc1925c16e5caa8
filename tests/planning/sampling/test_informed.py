"""Informed RRT*'s ellipse sampling (Gammell et al. 2014): uniform over the ellipse of points
that could lie on a shorter path, |x - s| + |x - g| <= c_best, clipped to the planning area."""

from __future__ import annotations

import math

import numpy as np
import pytest

from docopt_cli.planning.sampling.informed import ellipse_sample


def draws(start, goal, c_best, area, n=4000, seed=3):
    rng = np.random.default_rng(seed)
    pts = [ellipse_sample(np.asarray(start, float), np.asarray(goal, float), c_best, area, rng)
           for _ in range(n)]
    return np.array([p for p in pts if p is not None])


def test_samples_fill_the_informed_ellipse_uniformly():
    s, g = (100.0, 200.0), (900.0, 800.0)  # 1000 m apart, axis at 36.87 degrees
    c_best = 1250.0
    pts = draws(s, g, c_best, (-1e4, -1e4, 1e4, 1e4))
    focal = np.hypot(*(pts - s).T) + np.hypot(*(pts - g).T)
    assert np.all(focal <= c_best * (1 + 1e-12))  # never outside the ellipse
    # Semi-axes a = c_best / 2 = 625 m and b = sqrt(c_best^2 - c_min^2) / 2 = 375 m; for a
    # uniform ellipse the coordinates along its axes have variances a^2 / 4 and b^2 / 4, and
    # the fraction within the half-size ellipse is 1/4.
    centre = 0.5 * (np.array(s) + np.array(g))
    u = np.array([0.8, 0.6])
    n_ = np.array([-0.6, 0.8])
    along, across = (pts - centre) @ u, (pts - centre) @ n_
    assert np.mean(along) == pytest.approx(0.0, abs=15.0)
    assert np.mean(across) == pytest.approx(0.0, abs=10.0)
    assert np.std(along) == pytest.approx(625.0 / 2, rel=0.04)
    assert np.std(across) == pytest.approx(375.0 / 2, rel=0.04)
    inner = (along / 625.0) ** 2 + (across / 375.0) ** 2 <= 0.25
    assert inner.mean() == pytest.approx(0.25, abs=0.025)
    # Reaches the ellipse's ends and sides (not a shrunken copy of it).
    assert along.max() > 0.97 * 625.0 and along.min() < -0.97 * 625.0
    assert across.max() > 0.95 * 375.0 and across.min() < -0.95 * 375.0


def test_samples_stay_in_the_planning_area_or_give_up():
    s, g = (0.0, 0.0), (1000.0, 0.0)
    area = (0.0, 0.0, 1000.0, 1000.0)  # the ellipse's lower half lies outside
    pts = draws(s, g, 1200.0, area, n=1000)
    assert len(pts) > 900
    assert np.all((pts[:, 0] >= 0) & (pts[:, 0] <= 1000) & (pts[:, 1] >= 0))
    # An area that the ellipse does not meet: no sample, after a bounded number of tries.
    rng = np.random.default_rng(0)
    assert ellipse_sample(np.array(s), np.array(g), 1200.0, (5e3, 5e3, 6e3, 6e3), rng) is None


def test_a_tight_bound_collapses_the_ellipse_onto_the_segment():
    s, g = (0.0, 0.0), (1000.0, 0.0)
    pts = draws(s, g, 1000.0 * (1 + 1e-9), (-1e4, -1e4, 1e4, 1e4), n=500)
    assert np.abs(pts[:, 1]).max() < 0.05  # b = sqrt(c^2 - c_min^2) / 2 ~ 0.02 m
    assert math.isclose(pts[:, 0].min(), 0.0, abs_tol=60) and pts[:, 0].max() > 940
