"""Cities of cylindrical restricted airspace, and the disks they make at a flight altitude."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .geometry import Disks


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
    ``clearance`` [m]. Disks inside another disk are dropped (they change nothing). The
    planners see them through the :class:`~.geometry.Obstacles` interface."""
    mask = city.height >= altitude
    centers = np.column_stack([city.x[mask], city.y[mask]]).astype(float)
    radii = city.radius[mask].astype(float) + clearance
    index = np.nonzero(mask)[0]
    if len(radii) > 1:
        from scipy.spatial import cKDTree

        tree = cKDTree(centers)
        keep = np.ones(len(radii), dtype=bool)
        rmax = radii.max()
        for i in np.argsort(radii):  # a disk is redundant when a larger one contains it
            for j in tree.query_ball_point(centers[i], rmax):
                if j != i and keep[j] and radii[j] >= radii[i] and \
                        np.hypot(*(centers[j] - centers[i])) + radii[i] <= radii[j] and \
                        (radii[j] > radii[i] or j < i):
                    keep[i] = False
                    break
        centers, radii, index = centers[keep], radii[keep], index[keep]
    return Disks(centers, radii, index)


def planning_area(city: City, start, goal):
    """``(xmin, ymin, xmax, ymax)``: the city's extent from the origin when given, else the
    bounding box of the cylinders, the start and the goal."""
    if city.extent is not None:
        return (0.0, 0.0, float(city.extent[0]), float(city.extent[1]))
    xs = np.concatenate([city.x - city.radius, city.x + city.radius, [start[0], goal[0]]])
    ys = np.concatenate([city.y - city.radius, city.y + city.radius, [start[1], goal[1]]])
    return (float(xs.min()), float(ys.min()), float(xs.max()), float(ys.max()))


def containing_disk(disks: Disks, point):
    """Index (into the city) of a blocking disk that contains ``point``, or None.

    Stricter than :meth:`Disks.contains` (no graze tolerance): a start or goal closer to a
    centre than the radius by any margin is refused, with the disk named in the message.
    """
    d = np.hypot(disks.centers[:, 0] - point[0], disks.centers[:, 1] - point[1])
    inside = np.nonzero(d < disks.radii)[0]
    return int(disks.index[inside[0]]) if inside.size else None
