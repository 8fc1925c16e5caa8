"""Polylines in the plane, whichever planner made them."""

from __future__ import annotations

import numpy as np


def path_length(waypoints) -> float:
    """Length of a polyline [m]."""
    w = np.asarray(waypoints, dtype=float)
    return float(np.sqrt((np.diff(w, axis=0) ** 2).sum(axis=1)).sum())
