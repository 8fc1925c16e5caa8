"""Cities: the restricted airspace on the ground, and what blocks a flight at an altitude.

:class:`City` holds vertical cylinders (the paper's city); :class:`PolygonCity` building
footprints and no-fly zones with vertical limits, possibly mixed with cylinders, in the local
metric frame.

Cylinders at an altitude are disks (:func:`blocking_disks`: those at least that tall, widened by
the clearance). In a city with polygons a footprint blocks where its height reaches the flight
altitude (as a cylinder does); a zone blocks where the altitude lies between its floor and
ceiling. Heights are above ground level. At an altitude, the blocking shapes are widened by the
clearance, merged where they overlap or touch, and their holes filled (a courtyard is not
flyable), so that the planners see disjoint simple polygons
(:class:`~.obstacles.polygons.Polygons`).

Clearance is a buffer with mitred corners (shapely, mitre limit 1: a corner is cut by a line
tangent to the clearance circle), which encloses the true clearance zone (the set of points
within the clearance of the shape) with two vertices per corner. Cylinders in a city with
polygons become regular 32-gons circumscribing their disks (radius plus clearance), which
enclose the disks and exceed them by at most 0.5 % of the radius: the exact planner is exact
for those polygons, a documented approximation of the disks.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from .obstacles.base import Obstacles
from .obstacles.disks import Disks, bridge_gaps
from .obstacles.polygons import Polygons, circumscribed_polygon


@dataclass(frozen=True)
class City:
    """Vertical cylinders standing on the ground.

    A city, of cylinders or of polygons (:class:`PolygonCity`), answers the planners through
    four methods: :meth:`blocking` (the obstacles at an altitude), :meth:`containing` (what
    holds an end point), :meth:`area` (the planning area) and :meth:`where` (a point as the
    messages name it), and gives :attr:`notes` for the reports.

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
    _cache: dict = field(default_factory=dict, init=False, repr=False, compare=False)

    def __len__(self):
        return len(self.x)

    @property
    def notes(self) -> tuple:
        """Facts about the input for the reports: none for cylinders."""
        return ()

    def blocking(self, altitude: float, clearance: float = 0.0) -> Disks:
        """The disks that block a flight at ``altitude`` [m], widened by ``clearance`` [m]
        (:func:`blocking_disks`; cached per altitude and clearance)."""
        key = (float(altitude), float(clearance))
        if key not in self._cache:
            self._cache[key] = blocking_disks(self, altitude, clearance)
        return self._cache[key]

    def containing(self, point, altitude: float, clearance: float = 0.0) -> str | None:
        """A description of the blocking cylinder (widened by the clearance) that holds
        ``point`` [m] (:func:`containing_disk`), or None."""
        inside = containing_disk(self.blocking(altitude, clearance), point)
        return None if inside is None else describe_cylinder(self, inside, clearance)

    def area(self, start, goal, blocking: Obstacles | None = None):
        """``(xmin, ymin, xmax, ymax)`` of the planning area [m] (:func:`planning_area`,
        padded by the largest radius of ``blocking``, the disks of :meth:`blocking`)."""
        return planning_area(self, start, goal, blocking)

    @staticmethod
    def where(point) -> str:
        """``point`` [m] as the messages give it."""
        return f"({point[0]:g}, {point[1]:g})"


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
    disks the first is kept), and disks that touch are bridged
    (:func:`~.obstacles.disks.bridge_gaps`:
    the passage between them is closed). The planners see them through the
    :class:`~.obstacles.base.Obstacles` interface.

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


def planning_area(city: City, start, goal, disks: Obstacles | None = None):
    """``(xmin, ymin, xmax, ymax)``: the city's extent from the origin when given, else the
    bounding box of the cylinders, the start and the goal, padded on every side by the largest
    blocking radius (half the largest width of ``disks``, the blocking disks; of every
    cylinder without them) plus a margin of a twentieth of the box's diagonal (at least that
    radius again), so that a path around a building at the edge of the box, or between the
    start and the goal, has room.
    """
    if city.extent is not None:
        return (0.0, 0.0, float(city.extent[0]), float(city.extent[1]))
    xs = np.concatenate([city.x - city.radius, city.x + city.radius, [start[0], goal[0]]])
    ys = np.concatenate([city.y - city.radius, city.y + city.radius, [start[1], goal[1]]])
    lo_x, lo_y, hi_x, hi_y = float(xs.min()), float(ys.min()), float(xs.max()), float(ys.max())
    radii = 0.5 * disks.widths() if disks is not None else city.radius
    rmax = float(radii.max()) if len(radii) else 0.0
    margin = max(rmax, 0.05 * math.hypot(hi_x - lo_x, hi_y - lo_y))
    pad = rmax + margin
    return (lo_x - pad, lo_y - pad, hi_x + pad, hi_y + pad)


def describe_cylinder(city: City, i: int, clearance: float = 0.0) -> str:
    """Cylinder ``i`` of the city, as the messages name it."""
    widened = f" + clearance {clearance:.1f} m" if clearance else ""
    return (f"obstacle {i} (x={city.x[i]:.1f} m, y={city.y[i]:.1f} m, radius "
            f"{city.radius[i]:.1f} m{widened}, height {city.height[i]:.1f} m)")


def containing_disk(disks: Disks, point):
    """Index (into the city) of a blocking disk that contains ``point``, or None.

    Stricter than :meth:`Disks.contains` (no graze tolerance): a start or goal closer to a
    centre than the radius by any margin is refused, with the disk named in the message.
    """
    d = np.hypot(disks.centers[:, 0] - point[0], disks.centers[:, 1] - point[1])
    inside = np.nonzero(d < disks.radii)[0]
    return int(disks.index[inside[0]]) if inside.size else None


#: Sides of the polygon that stands for a cylinder among footprints.
DISK_SIDES = 32
#: Shapes that touch at a point are fused through a buffer this wide [m].
FUSE_WIDTH = 1e-3


@dataclass(frozen=True, eq=False)
class PolygonCity:
    """Footprints and zones (shapely polygons without holes, metres in the local frame), and
    cylinders.

    Attributes
    ----------
    shapes : ndarray of shapely.Polygon
        Footprints and zones [m].
    floor, ceiling : ndarray
        Vertical limits above ground of each shape [m] (a building: 0 and its height; a zone:
        0 and ``inf`` unless given).
    names : tuple of str
        For messages, e.g. ``"building way/123 (Stockmann, 30 m)"``.
    kinds : tuple of str
        ``"building"`` or ``"zone"``.
    cylinders : City
        Cylinders (possibly none).
    frame : object or None
        The local frame (:class:`docopt_cli.geo.projection.LocalFrame`) for longitude and
        latitude in reports, when the input was geographic.
    extent : tuple or None
        ``(xmin, ymin, xmax, ymax)`` of the planning area [m], if given.
    notes : tuple of str
        Facts about the input for the reports (default heights used, repaired polygons).
    attribution : str or None
        Data attribution to show on figures and maps.
    """

    shapes: np.ndarray
    floor: np.ndarray
    ceiling: np.ndarray
    names: tuple
    kinds: tuple
    cylinders: City
    frame: object = None
    extent: tuple | None = None
    notes: tuple = ()
    attribution: str | None = None
    _cache: dict = field(default_factory=dict, repr=False)

    def __len__(self):
        return len(self.shapes) + len(self.cylinders)

    @property
    def x(self):
        """Cylinder centres x (for code written for :class:`City`) [m]."""
        return self.cylinders.x

    def blocks(self, altitude: float) -> np.ndarray:
        """Whether each shape blocks a flight at ``altitude`` [m]."""
        return (self.ceiling >= altitude) & (self.floor <= altitude)

    def blocking(self, altitude: float, clearance: float = 0.0) -> Polygons:
        """The disjoint simple polygons that block a flight at ``altitude`` [m], widened by
        ``clearance`` [m], merged and without holes (cached per altitude and clearance)."""
        key = (float(altitude), float(clearance))
        if key not in self._cache:
            self._cache[key] = _blocking(self, altitude, clearance)
        return self._cache[key]

    def widened(self, altitude: float, clearance: float):
        """``(shapes, names)``: each blocking shape and cylinder widened by the clearance,
        before merging (for naming the one a point lies in)."""
        key = ("widened", float(altitude), float(clearance))
        if key not in self._cache:
            self._cache[key] = self._widened(altitude, clearance)
        shapes, names = self._cache[key]
        return list(shapes), list(names)

    def _widened(self, altitude: float, clearance: float):
        import shapely

        mask = self.blocks(altitude)
        shapes = list(self.shapes[mask])
        names = [n for n, m in zip(self.names, mask) if m]
        if clearance > 0 and shapes:
            shapes = list(shapely.buffer(np.array(shapes, dtype=object), clearance,
                                         join_style="mitre", mitre_limit=1.0))
        c = self.cylinders
        tall = np.nonzero(c.height >= altitude)[0] if len(c) else np.empty(0, int)
        for i in tall:
            ring = circumscribed_polygon((c.x[i], c.y[i]), c.radius[i] + clearance, DISK_SIDES)
            shapes.append(shapely.Polygon(ring))
            names.append(f"obstacle {i} (x={c.x[i]:.1f} m, y={c.y[i]:.1f} m, radius "
                         f"{c.radius[i]:.1f} m, height {c.height[i]:.1f} m)")
        return shapes, names

    def containing(self, point, altitude: float, clearance: float = 0.0) -> str | None:
        """The name of a blocking shape (widened by the clearance) or of a courtyard that
        holds ``point`` [m] strictly inside, or None."""
        import shapely

        p = shapely.Point(float(point[0]), float(point[1]))
        shapes, names = self.widened(altitude, clearance)
        widened = f" + clearance {clearance:g} m" if clearance else ""
        for s, n in zip(shapes, names):
            if s.contains(p) and s.exterior.distance(p) > 1e-6:
                return n + widened
        polys = self.blocking(altitude, clearance)
        if len(polys) and polys.contains(np.array([point], dtype=float))[0]:
            # Inside a merged shape but in none of its parts: a courtyard they enclose.
            inside = polys.subset(polys.containing(point))
            return (f"a courtyard enclosed by {inside.names[0]} (courtyards are not flyable)"
                    if len(inside) else "a courtyard (courtyards are not flyable)")
        return None

    def where(self, point) -> str:
        """``point`` [m] as the messages give it: longitude and latitude where the input was
        geographic."""
        if self.frame is not None:
            frame: Any = self.frame
            lon, lat = frame.to_lonlat(point[0], point[1])
            return f"(lon {float(lon):.6f}, lat {float(lat):.6f})"
        return f"({point[0]:.1f}, {point[1]:.1f}) m"

    def area(self, start, goal, blocking: Obstacles | None = None):
        """``(xmin, ymin, xmax, ymax)`` of the planning area [m]: the extent if given, else
        the bounding box of the shapes, cylinders, start and goal, padded by 5 % (the
        blocking polygons are not needed)."""
        if self.extent is not None:
            return tuple(float(v) for v in self.extent)
        import shapely

        pts = [np.asarray(start, float), np.asarray(goal, float)]
        if len(self.shapes):
            b = shapely.total_bounds(self.shapes)
            pts += [b[:2], b[2:]]
        c = self.cylinders
        if len(c):
            pts += [np.array([(c.x - c.radius).min(), (c.y - c.radius).min()]),
                    np.array([(c.x + c.radius).max(), (c.y + c.radius).max()])]
        p = np.array(pts)
        lo, hi = p.min(axis=0), p.max(axis=0)
        pad = 0.05 * max(float(np.max(hi - lo)), 1.0)
        return (float(lo[0] - pad), float(lo[1] - pad), float(hi[0] + pad), float(hi[1] + pad))


def _blocking(city: PolygonCity, altitude: float, clearance: float) -> Polygons:
    import shapely
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import connected_components

    shapes, names = city.widened(altitude, clearance)
    if not shapes:
        return Polygons(np.empty((0, 2)), np.zeros(1, dtype=np.int64))
    geoms = np.array(shapes, dtype=object)
    merged, groups = _merge(geoms)
    # Parts of a union that still touch (at points) are fused by a hair's-width buffer, so
    # that no path squeezes through a point where two buildings meet.
    for _ in range(3):
        tree = shapely.STRtree(merged)
        i, j = tree.query(merged, predicate="intersects")
        pair = i < j
        if not pair.any():
            break
        n = len(merged)
        _, label = connected_components(coo_matrix((np.ones(pair.sum()), (i[pair], j[pair])),
                                                   shape=(n, n)), directed=False)
        fused, fgroups = [], []
        for lab in np.unique(label):
            idx = np.nonzero(label == lab)[0]
            if len(idx) == 1:
                fused.append(merged[idx[0]])
                fgroups.append(groups[idx[0]])
                continue
            members = sorted({m for k in idx for m in groups[k]})
            u = shapely.union_all(shapely.buffer(merged[idx], FUSE_WIDTH, join_style="mitre",
                                                 mitre_limit=1.0))
            for part in _parts(u):
                fused.append(part)
                fgroups.append(members)
        merged, groups = np.array(fused, dtype=object), fgroups
    rings = [np.asarray(p.exterior.coords) for p in merged]
    labels = []
    for g in groups:
        first = names[g[0]]
        labels.append(first if len(g) == 1 else f"{first} and {len(g) - 1} touching")
    order = [int(g[0]) for g in groups]
    return Polygons.from_rings(rings, index=order, names=labels)


def _parts(geom):
    """The polygons of a (multi)polygon or collection, holes filled."""
    import shapely

    out = []
    for part in getattr(geom, "geoms", [geom]):
        if isinstance(part, shapely.Polygon) and part.area > 0:
            out.append(shapely.Polygon(part.exterior))
        elif hasattr(part, "geoms"):
            out.extend(_parts(part))
    return out


def _merge(geoms):
    """Union of overlapping or touching shapes, one connected group at a time (much faster
    than one union of everything), holes filled. Returns the polygons and, for each, the
    positions of the shapes it came from."""
    import shapely
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import connected_components

    n = len(geoms)
    tree = shapely.STRtree(geoms)
    i, j = tree.query(geoms, predicate="intersects")
    pair = i < j
    _, label = connected_components(coo_matrix((np.ones(pair.sum()), (i[pair], j[pair])),
                                               shape=(n, n)), directed=False)
    order = np.argsort(label, kind="stable")
    counts = np.bincount(label)
    starts = np.concatenate([[0], np.cumsum(counts)])
    out, groups = [], []
    # Lone polygons (most shapes) in bulk: their exterior, holes filled.
    lone = order[starts[:-1][counts == 1]]
    simple = lone[(shapely.get_type_id(geoms[lone]) == 3) & (shapely.area(geoms[lone]) > 0)]
    filled = np.empty(n, dtype=object)
    filled[simple] = shapely.polygons(shapely.get_exterior_ring(geoms[simple]))
    for c in range(len(counts)):
        idx = order[starts[c]:starts[c + 1]]
        if filled[idx[0]] is not None:
            out.append(filled[idx[0]])
            groups.append([int(idx[0])])
            continue
        geom = geoms[idx[0]] if len(idx) == 1 else shapely.union_all(geoms[idx])
        parts = _parts(geom)
        for p in parts:
            out.append(p)
            groups.append([int(k) for k in idx])
    return np.array(out, dtype=object), groups
