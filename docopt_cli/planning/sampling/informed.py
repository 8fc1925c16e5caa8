"""Informed sampling (Gammell et al. 2014): uniform samples of the ellipse of the points
that could lie on a path shorter than ``c``, ``|x - start| + |x - goal| <= c`` (its axes:
:func:`~..paths.ellipse_axes`), within the planning area; one at a time for informed RRT*,
in batches for the informed roadmap."""

from __future__ import annotations

import math

import numpy as np

from ..paths import ellipse_axes


def ellipse_sample(start, goal, c_best, area, rng):
    """A uniform sample of the ellipse ``|x - s| + |x - g| <= c_best`` within the area."""
    centre, u, a, b = ellipse_axes(start, goal, c_best)
    rot = np.array([[u[0], -u[1]], [u[1], u[0]]])
    xmin, ymin, xmax, ymax = area
    for _ in range(100):
        r = math.sqrt(rng.uniform())
        th = rng.uniform(0.0, 2.0 * math.pi)
        p = centre + rot @ np.array([a * r * math.cos(th), b * r * math.sin(th)])
        if xmin <= p[0] <= xmax and ymin <= p[1] <= ymax:
            return p
    return None


def ellipse_points(start, goal, c, area, m, rng):
    """Up to ``m`` uniform samples of the ellipse ``|x - start| + |x - goal| <= c`` within
    the planning area ``(xmin, ymin, xmax, ymax)`` (fewer only where the two barely meet).

    The ellipse is sampled directly (a uniform point of the unit disk, scaled and turned)
    when it is smaller than the area, else the area is sampled and points outside the
    ellipse dropped; points outside the area (or the ellipse) are drawn again, up to eight
    rounds.
    """
    s = np.asarray(start, dtype=float)
    g = np.asarray(goal, dtype=float)
    xmin, ymin, xmax, ymax = area
    centre, u, a, b = ellipse_axes(s, g, c)
    v = np.array([-u[1], u[0]])
    direct = math.pi * a * b <= (xmax - xmin) * (ymax - ymin)
    out = []
    need = m
    for _ in range(8):
        k = max(int(1.2 * need), 16)
        if direct:
            r = np.sqrt(rng.uniform(size=k))
            th = rng.uniform(0.0, 2.0 * math.pi, k)
            p = centre + (a * r * np.cos(th))[:, None] * u + (b * r * np.sin(th))[:, None] * v
            ok = (p[:, 0] >= xmin) & (p[:, 0] <= xmax) & (p[:, 1] >= ymin) & (p[:, 1] <= ymax)
        else:
            p = np.column_stack([rng.uniform(xmin, xmax, k), rng.uniform(ymin, ymax, k)])
            ok = np.hypot(*(p - s).T) + np.hypot(*(p - g).T) <= c
        p = p[ok][:need]
        out.append(p)
        need -= len(p)
        if need <= 0:
            break
    return np.concatenate(out)
