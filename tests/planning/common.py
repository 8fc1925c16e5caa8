"""Shared helpers of the planning tests: disks from rows, the paper-like city, an independent
penetration check and a brute-force shortest length."""

from __future__ import annotations

import math

import numpy as np
from scipy.sparse.csgraph import dijkstra

from docopt_cli.planning.city import blocking_disks, random_city
from docopt_cli.planning.geometry import Disks, segments_collide

START, GOAL = np.array([200.0, 4800.0]), np.array([9800.0, 100.0])


def disks(*rows):
    a = np.array(rows, dtype=float).reshape(-1, 3)
    return Disks(a[:, :2], a[:, 2], np.arange(len(a)))


def penetration(waypoints, d: Disks, spacing=0.25):
    """Independent check: sample the path every ``spacing`` metres and return the deepest
    intrusion into any disk [m] (<= 0 means collision-free)."""
    w = np.asarray(waypoints)
    worst = -np.inf
    for a, b in zip(w[:-1], w[1:]):
        n = max(2, int(math.hypot(*(b - a)) / spacing) + 2)
        pts = a + np.linspace(0, 1, n)[:, None] * (b - a)
        dist = np.hypot(pts[:, None, 0] - d.centers[None, :, 0],
                        pts[:, None, 1] - d.centers[None, :, 1])
        worst = max(worst, float((d.radii[None, :] - dist).max()))
    return worst


def brute_force_length(start, goal, d: Disks, n=720):
    """Shortest path on a fine visibility graph: each circle replaced by the vertices of a
    circumscribed regular n-gon (outside the disk), plus start and goal; an edge joins two
    vertices when the segment misses every disk. Its length is at least the true optimum and
    converges to it as O(1/n^2)."""
    ang = 2 * math.pi * np.arange(n) / n
    pts = [np.asarray(start, float)[None], np.asarray(goal, float)[None]]
    for c, r in zip(d.centers, d.radii):
        pts.append(c + (r / math.cos(math.pi / n)) * np.column_stack([np.cos(ang), np.sin(ang)]))
    pts = np.concatenate(pts)
    dist_c = np.hypot(pts[:, None, 0] - d.centers[None, :, 0], pts[:, None, 1] - d.centers[None, :, 1])
    ok = ~(dist_c < d.radii[None, :]).any(axis=1)
    pts = pts[ok]
    i, j = np.triu_indices(len(pts), 1)
    free = ~segments_collide(pts[i], pts[j], d.centers, d.radii)
    i, j = i[free], j[free]
    w = np.hypot(*(pts[i] - pts[j]).T)
    from scipy.sparse import coo_matrix

    g = coo_matrix((w, (i, j)), shape=(len(pts), len(pts))).tocsr()
    return dijkstra(g, directed=False, indices=0)[1]


def paper_city(seed):
    city = random_city(500, (10000, 5000), (20, 80), (200, 400), np.random.default_rng(seed))
    return city, blocking_disks(city, 300.0)
