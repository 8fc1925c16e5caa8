"""A path among disks of tangent segments and arcs, as waypoints: each arc replaced by a
circumscribed polyline (its edges tangent to the circle, so that it never enters the disk),
refined where it would enter a neighbouring disk. Both exact planners among disks
(:mod:`.disks`, :mod:`.tangent`) report their paths so."""

from __future__ import annotations

import math

import numpy as np

from ..obstacles.disks import Disks, segments_collide


def arc_points(center, radius, a0, delta, direction, step):
    """Vertices of the circumscribed polyline along an arc (its edges are tangent to the
    circle, so it never enters the disk), excluding both ends."""
    n = max(1, math.ceil(abs(delta) / step))
    d = delta / n
    k = np.arange(n)
    ang = a0 + direction * (k + 0.5) * d
    rad = radius / math.cos(d / 2)
    return center[None, :] + rad * np.column_stack([np.cos(ang), np.sin(ang)])


def waypoints(steps, nodes, city: Disks, step, refine: bool = True):
    """The path's polyline: arcs as circumscribed polylines, refined where one would enter a
    neighbouring disk (tested against the disks near the arc's circle only)."""
    path, xy, _ = nodes
    pts = [xy[path[0]]]
    for (a, b), how in zip(zip(path[:-1], path[1:]), steps):
        if how[0] == "arc":
            _, k, start, width, ccw = how
            a0, direction = (start, 1.0) if ccw else (start + width, -1.0)
            c, r = city.centers[k], city.radii[k]
            sub = step
            near = None
            for _ in range(8 if refine else 1):
                verts = arc_points(c, r, a0, width, direction, sub)
                if not refine:
                    break
                if near is None:
                    _, near = city.near_points(c, r / math.cos(step / 2) - r + 1e-6)
                    near = near[near != k]
                    if near.size == 0:
                        break
                line = np.concatenate([[xy[a]], verts, [xy[b]]])
                if not segments_collide(line[:-1], line[1:], city.centers[near],
                                        city.radii[near]).any():
                    break
                sub /= 4
            pts.extend(verts)
        pts.append(xy[b])
    return np.array(pts)
