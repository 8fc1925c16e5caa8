"""Polyanya on a navigation mesh that follows the route, not the city.

A mesh of the whole city costs what the city holds (about 4 s for Monaco's 12,580 blocking
polygons); one query needs only the free space near its route. The shortest path from ``s``
to ``g`` of length at most ``L`` lies in the ellipse with foci ``s``, ``g`` and major axis
``L``, whose bounding box is thin only in a frame aligned with the route. So the polygons are
turned into that frame (``x`` along ``s -> g``, ``y`` across, origin at ``s``), the mesh is
built on the box of the ellipse for ``L = (1 + slack) |g - s|`` (the polygons it cuts are cut
at its walls), and :func:`~.polyanya.polyanya_path` searches it; that function checks that its
answer fits the ellipse of its own length inside the box, and builds a wider box until it
does, so the answer is exact in the plane whatever ``slack`` is (a smaller one only risks a
second build). The waypoints are turned back, and the turning points (always corners of the
polygons) are given their coordinates in the city exactly.

On Monaco, corner to corner along the coast (SW -> NE), the route's mesh has 97,000 of the
city's 160,000 triangles and the search expands fewer nodes (the box's walls end the
visibility fans that leave the ellipse).
"""

from __future__ import annotations

import dataclasses
import math
import time
import weakref

import numpy as np

from ..obstacles.polygons import Polygons
from ..paths import ellipse_axes, ellipse_box, path_length
from ..result import PlanResult

#: The first box holds the ellipse of paths up to this fraction longer than the straight line.
ROUTE_SLACK = 5e-3

#: After this many different routes among the same polygons in one process (a sweep's
#: vertiport network), a mesh of the whole city is built once and kept with them: every later
#: route is a search only (Monaco: 1.5 s once, then 0.01-0.33 s a route, against 0.2-1.3 s a
#: route with its own mesh).
WHOLE_CITY_AFTER = 3

#: Routes planned so far among each set of polygons (their ends' bytes).
_ROUTES: weakref.WeakKeyDictionary = weakref.WeakKeyDictionary()

#: The route's frame (:class:`_Frame`: the polygons turned into it, with their mesh on
#: ``navigation_mesh``) of the last route planned among each set of blocking polygons: a
#: second query along the same route (the still-air route of a wind run, a reference) reuses
#: the mesh.
_FRAMES: weakref.WeakKeyDictionary = weakref.WeakKeyDictionary()


def route_frame(start, goal):
    """``(origin, rotation)``: a point ``p`` of the city is ``(p - origin) @ rotation.T`` in the
    route's frame (``x`` from ``start`` towards ``goal``, ``y`` to its left), and back
    ``q @ rotation + origin``."""
    s = np.asarray(start, dtype=float).reshape(2)
    d = np.asarray(goal, dtype=float).reshape(2) - s
    length = math.hypot(*d)
    ux, uy = (d / length) if length > 0 else (1.0, 0.0)
    return s, np.array([[ux, uy], [-uy, ux]])


@dataclasses.dataclass
class _Frame:
    """A route's frame: its ends' bytes, the polygons turned into it, the turn, and the tree
    of the turned vertices (made on the first path that turns)."""

    key: bytes
    turned: Polygons
    origin: np.ndarray
    rotation: np.ndarray
    tree: object = None

    def vertex_tree(self):
        if self.tree is None:
            from scipy.spatial import cKDTree

            self.tree = cKDTree(self.turned.vertices)
        return self.tree


def _frame(polygons: Polygons, start, goal) -> _Frame:
    """The route's frame among these polygons (kept for the last route planned)."""
    key = np.asarray(start, dtype=float).tobytes() + np.asarray(goal, dtype=float).tobytes()
    cached = _FRAMES.get(polygons)
    if cached is not None and cached.key == key:
        return cached
    origin, rot = route_frame(start, goal)
    # A rotation keeps every ring counter-clockwise and every polygon disjoint from the rest.
    turned = Polygons((polygons.vertices - origin) @ rot.T, polygons.offsets,
                      polygons.index, polygons.names)
    frame = _FRAMES[polygons] = _Frame(key, turned, origin, rot)
    return frame


def route_polygons(polygons: Polygons, start, goal) -> Polygons:
    """The polygons turned into the route's frame (:func:`route_frame`), kept with them for
    the last route planned: their ``navigation_mesh`` is the mesh :func:`route_mesh_path`
    searches (a benchmark times its build so)."""
    return _frame(polygons, start, goal).turned


def forget_frames() -> None:
    """Drop the kept routes' frames and meshes (a benchmark's fresh start)."""
    _FRAMES.clear()


def route_box(length: float, slack: float = ROUTE_SLACK) -> np.ndarray:
    """The first mesh box in the route's frame, for ends ``(0, 0)`` and ``(length, 0)``: the
    bounding box of the ellipse of paths up to ``1 + slack`` times the straight line, widened
    by 5 % of its half-width plus 50 m."""
    major = length * (1.0 + slack)
    _, _, _, half = ellipse_axes(np.zeros(2), np.array([length, 0.0]), major)
    over = 0.5 * (major - length)
    pad = 0.05 * half + 50.0
    return np.array([-over - pad, -half - pad, length + over + pad, half + pad])


def route_mesh_path(start, goal, polygons: Polygons, *, time_limit: float | None = None,
                    slack: float = ROUTE_SLACK, memory_limit: float | None = None
                    ) -> PlanResult:
    """Exact shortest path from ``start`` to ``goal`` among disjoint simple polygons, by
    Polyanya on a mesh of the route's ellipse (see the module's notes); the contract of
    :func:`~.polyanya.polyanya_path`.

    A mesh of the whole city already kept with the polygons (``polygons.navigation_mesh``,
    for instance built once for many queries) is used as it is when it holds the first box;
    the :data:`WHOLE_CITY_AFTER`-th different route among the same polygons builds one (when
    it fits ``memory_limit`` [bytes]; every mesh build is estimated first, and one that would
    need more is not started: ``success`` False, with the estimate in the message).
    """
    from .polyanya import NavMesh, default_box, mesh_too_big, polyanya_path, preload_kernel

    s = np.asarray(start, dtype=float).reshape(2)
    g = np.asarray(goal, dtype=float).reshape(2)
    length = math.hypot(*(g - s))
    preload_kernel(len(polygons.vertices))  # overlaps the mesh's build
    seen = _ROUTES.setdefault(polygons, set())
    seen.add(s.tobytes() + g.tobytes())
    built = 0.0
    if polygons.navigation_mesh is None and len(seen) >= WHOLE_CITY_AFTER and len(polygons) \
            and not mesh_too_big(polygons, default_box(polygons, s, g), memory_limit):
        t0 = time.perf_counter()
        polygons.navigation_mesh = NavMesh(polygons, default_box(polygons, s, g))
        built = time.perf_counter() - t0
    whole = polygons.navigation_mesh
    if length == 0 or len(polygons) == 0 or (
            whole is not None and whole.contains_box(ellipse_box(s, g, length * (1 + slack)))):
        found = polyanya_path(s, g, polygons, time_limit=time_limit, memory_limit=memory_limit)
        if built:  # this route's planning built the whole city's mesh: its time counts
            found = dataclasses.replace(found, planning_time=found.planning_time + built,
                                        message=found.message + "; the whole city's mesh "
                                        f"built ({len(polygons.navigation_mesh)} triangles)")
        return found
    frame = _frame(polygons, s, g)
    found = polyanya_path(np.zeros(2), np.array([length, 0.0]), frame.turned,
                          box=route_box(length, slack), time_limit=time_limit,
                          memory_limit=memory_limit)
    if not found.success or len(found.waypoints) == 0:
        return found
    wp = found.waypoints @ frame.rotation + frame.origin
    wp[0], wp[-1] = s, g
    if len(wp) > 2:  # turning points are corners: their coordinates in the city, exactly
        dist, at = frame.vertex_tree().query(found.waypoints[1:-1])
        exact = np.asarray(dist) <= 1e-9 * max(length, 1.0)
        inner = wp[1:-1]
        inner[exact] = polygons.vertices[np.asarray(at)[exact]]
        wp[1:-1] = inner
    true_length = path_length(wp)
    message = found.message.replace("navigation mesh", "navigation mesh of the route", 1)
    return dataclasses.replace(found, message=message, waypoints=wp, length=true_length,
                               cost=true_length, optimal_length=true_length)
