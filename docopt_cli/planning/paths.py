"""Polylines in the plane, whichever planner made them, and the ellipse of the paths no
longer than a bound (with foci at the ends: informed sampling draws from it, the exact
planners prune and mesh with its box)."""

from __future__ import annotations

import math

import numpy as np


def path_length(waypoints) -> float:
    """Length of a polyline [m]."""
    w = np.asarray(waypoints, dtype=float)
    return float(np.sqrt((np.diff(w, axis=0) ** 2).sum(axis=1)).sum())


def ellipse_axes(start, goal, c):
    """The ellipse ``|x - start| + |x - goal| <= c``: its centre, the unit vector of its
    major axis (start to goal) and its semi-axes ``a`` and ``b`` [m]."""
    c_min = math.hypot(*(goal - start))
    u = (goal - start) / c_min if c_min > 0 else np.array([1.0, 0.0])
    return 0.5 * (start + goal), u, c / 2.0, math.sqrt(max(c * c - c_min * c_min, 0.0)) / 2.0


def ellipse_box(start, goal, length: float) -> np.ndarray:
    """Bounding box ``(xmin, ymin, xmax, ymax)`` [m] of the ellipse with foci ``start``,
    ``goal`` and major axis ``length`` [m]: every path that long or shorter lies in it."""
    s, g = np.asarray(start, dtype=float), np.asarray(goal, dtype=float)
    c, (ux, uy), a, b = ellipse_axes(s, g, length)
    hx = math.sqrt((a * ux) ** 2 + (b * uy) ** 2)
    hy = math.sqrt((a * uy) ** 2 + (b * ux) ** 2)
    return np.array([c[0] - hx, c[1] - hy, c[0] + hx, c[1] + hy])
