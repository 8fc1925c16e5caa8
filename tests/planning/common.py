"""Shared helpers of the planning tests: disks from rows and the paper-like city. The
independent references (penetration depth, brute-force shortest length) are in
tests/brute_planning.py, which shares no code with the package."""

from __future__ import annotations

import numpy as np

from docopt_cli.planning.cities import blocking_disks, random_city
from docopt_cli.planning.obstacles.disks import Disks

START, GOAL = np.array([200.0, 4800.0]), np.array([9800.0, 100.0])


def disks(*rows):
    a = np.array(rows, dtype=float).reshape(-1, 3)
    return Disks(a[:, :2], a[:, 2], np.arange(len(a)))


def paper_city(seed):
    """The paper's random city: 500 cylinders in 10 km x 5 km, radius 20-80 m, height
    200-400 m, and its disks at the flight altitude of 300 m."""
    city = random_city(500, (10000, 5000), (20, 80), (200, 400), np.random.default_rng(seed))
    return city, blocking_disks(city, 300.0)
