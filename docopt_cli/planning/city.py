"""Cities of cylindrical restricted airspace, and the disks they make at a flight altitude."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .geometry import Disks, bridge_gaps


@dataclass(frozen=True)
class City:
    """Vertical cylinders standing on the ground.

    Attributes
    ----------
    x, y : ndarray
        Centres [m].
    radius : ndarray
        Radii [m].
    height : ndarray
        Heights of the restricted airspace above the ground [m].
    extent : tuple of float or None
        ``(width, depth)`` of the planning area from the origin [m], if given.
    """

    x: np.ndarray
    y: np.ndarray
    radius: np.ndarray
    height: np.ndarray
    extent: tuple[float, float] | None = None

    def __len__(self):
        return len(self.x)


def random_city(buildings, extent, radius, height, rng: np.random.Generator) -> City:
    """The paper's random city: uniform placement, uniform radius and height.

    Parameters
    ----------
    buildings : int
        Number of cylinders.
    extent : (float, float)
        Width and depth of the city from the origin [m].
    radius, height : (float, float)
        Ranges of the uniform radius and height [m].
    rng : numpy.random.Generator
        Source of randomness.
    """
    n = int(buildings)
    return City(x=rng.uniform(0.0, extent[0], n), y=rng.uniform(0.0, extent[1], n),
                radius=rng.uniform(radius[0], radius[1], n),
                height=rng.uniform(height[0], height[1], n), extent=tuple(extent))


def blocking_disks(city: City, altitude: float, clearance: float = 0.0) -> Disks:
    """The disks that block a flight at ``altitude``: cylinders at least that tall, widened by
    ``clearance`` [m]. Disks inside another disk are dropped (they change nothing; of identical
    disks the first is kept), and disks that touch are bridged (:func:`~.geometry.bridge_gaps`:
    the passage between them is closed). The planners see them through the
    :class:`~.geometry.Obstacles` interface.

    A disk can only lie inside a larger one whose centre is closer than the difference of the
    radii, so the candidates are the pairs of a k-d tree closer than the spread of the radii:
    O(n log n) for a city of n cylinders.
    """
    mask = city.height >= altitude
    centers = np.column_stack([city.x[mask], city.y[mask]]).astype(float)
    radii = city.radius[mask].astype(float) + clearance
    index = np.nonzero(mask)[0]
    if len(radii) > 1:
        from scipy.spatial import cKDTree

        # Pairs closer than the spread of the radii (identical disks at distance 0 too).
        spread = float(radii.max() - radii.min())
        pairs = cKDTree(centers).query_pairs(spread, output_type="ndarray")
        pairs = pairs.reshape(-1, 2).astype(np.int64)
        keep = np.ones(len(radii), dtype=bool)
        if len(pairs):
            # Each pair both ways: i is dropped when j contains it, and j is larger (or equal
            # with a lower position, so that one of identical disks stays).
            i = np.concatenate([pairs[:, 0], pairs[:, 1]])
            j = np.concatenate([pairs[:, 1], pairs[:, 0]])
            dist = np.hypot(*(centers[j] - centers[i]).T)
            inside = (dist + radii[i] <= radii[j]) & ((radii[j] > radii[i]) | (j < i))
            keep[i[inside]] = False
        centers, radii, index = centers[keep], radii[keep], index[keep]
    return bridge_gaps(Disks(centers, radii, index))


def planning_area(city: City, start, goal, disks: Disks | None = None):
    """``(xmin, ymin, xmax, ymax)``: the city's extent from the origin when given, else the
    bounding box of the cylinders, the start and the goal, padded on every side by the largest
    blocking radius (of ``disks``; of every cylinder without them) plus a margin of a twentieth
    of the box's diagonal (at least that radius again), so that a path around a building at
    the edge of the box, or between the start and the goal, has room.
    """
    if city.extent is not None:
        return (0.0, 0.0, float(city.extent[0]), float(city.extent[1]))
    xs = np.concatenate([city.x - city.radius, city.x + city.radius, [start[0], goal[0]]])
    ys = np.concatenate([city.y - city.radius, city.y + city.radius, [start[1], goal[1]]])
    lo_x, lo_y, hi_x, hi_y = float(xs.min()), float(ys.min()), float(xs.max()), float(ys.max())
    radii = disks.radii if disks is not None else city.radius
    rmax = float(radii.max()) if len(radii) else 0.0
    margin = max(rmax, 0.05 * math.hypot(hi_x - lo_x, hi_y - lo_y))
    pad = rmax + margin
    return (lo_x - pad, lo_y - pad, hi_x + pad, hi_y + pad)


def containing_disk(disks: Disks, point):
    """Index (into the city) of a blocking disk that contains ``point``, or None.

    Stricter than :meth:`Disks.contains` (no graze tolerance): a start or goal closer to a
    centre than the radius by any margin is refused, with the disk named in the message.
    """
    d = np.hypot(disks.centers[:, 0] - point[0], disks.centers[:, 1] - point[1])
    inside = np.nonzero(d < disks.radii)[0]
    return int(disks.index[inside[0]]) if inside.size else None
