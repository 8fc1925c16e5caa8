"""Whether segments enter disks, through the disks' uniform grid, one segment at a time in
compiled code (numba, when installed): the test :func:`.disks.walk_blocked` makes with numpy,
for the calls with many segments (a roadmap's edges, a shortcut's candidate moves).

The candidates are those of :meth:`.base.UniformGrid.candidates`: each segment clipped to the
grid's box (Liang and Barsky), sampled every ``h/2`` (``ceil(length / (h/2)) + 1`` samples),
and every disk registered in a sampled cell (a superset of the disks it enters: each point of
the segment is within ``h/4`` of a sample, and a disk is registered in every cell within
``h/4`` of its box). Each candidate is tested exactly, with the arithmetic of
:func:`.disks.pair_distance_sq` on the whole segment, against the squared limit
``max(lim, 0)^2``; a segment stops at its first hit. The result is the numpy walk's.

The first call in a fresh environment compiles the kernel (a few seconds); the code is cached
on disk next to the module, and :func:`.disks.load_segment_kernel` imports numba and loads it
(the start-up of a planner with a time budget, before its clock starts). The module imports only
the package's jit options: the grid comes in as its arrays.
"""

from __future__ import annotations

import math

import numpy as np

from .._jit import AVAILABLE as AVAILABLE  # whether the kernel is compiled
from .._jit import jit as _jit


def _clip(ax, ay, dx, dy, ox, oy, tx, ty):
    """The parameter range of ``a + t d`` inside the box ``[ox, tx] x [oy, ty]`` (as
    :meth:`.base.UniformGrid.clip`); ``t0 > t1`` where it misses."""
    t0, t1 = 0.0, 1.0
    for k in range(2):
        a = ax if k == 0 else ay
        d = dx if k == 0 else dy
        lo = ox if k == 0 else oy
        hi = tx if k == 0 else ty
        if d == 0.0:
            if not (lo <= a <= hi):
                t0 = 2.0
        else:
            ta = (lo - a) / d
            tb = (hi - a) / d
            t0 = max(t0, min(ta, tb))
            t1 = min(t1, max(ta, tb))
    return t0, t1


_clip = _jit(_clip, inline="always")


def _blocked(a, b, centers, lim_sq, keys, ids, origin, h, ncol, nrow, top, out):
    """``out[k]``: whether segment ``a[k] -> b[k]`` enters a registered disk."""
    ox, oy = origin[0], origin[1]
    tx, ty = top[0], top[1]
    half = h / 2.0
    for k in range(a.shape[0]):
        out[k] = False
        ax, ay, bx, by = a[k, 0], a[k, 1], b[k, 0], b[k, 1]
        abx, aby = bx - ax, by - ay
        len2 = abx * abx + aby * aby
        t0, t1 = _clip(ax, ay, abx, aby, ox, oy, tx, ty)
        if t0 > t1:
            continue
        px, py = ax + t0 * abx, ay + t0 * aby
        qx, qy = ax + t1 * abx, ay + t1 * aby
        length = math.sqrt((qx - px) * (qx - px) + (qy - py) * (qy - py))
        n = int(math.ceil(length / half)) + 1
        last = -1
        for i in range(n):
            t = i / max(n - 1, 1)
            sx = px + t * (qx - px)
            sy = py + t * (qy - py)
            col = int(math.floor((sx - ox) / h))
            row = int(math.floor((sy - oy) / h))
            if col < 0 or col >= ncol or row < 0 or row >= nrow:
                continue
            key = row * ncol + col
            if key == last:
                continue
            last = key
            lo = np.searchsorted(keys, key, side="left")
            hi = np.searchsorted(keys, key, side="right")
            for j in range(lo, hi):
                d = ids[j]
                cx, cy = centers[d, 0], centers[d, 1]
                if len2 > 0:
                    u = ((cx - ax) * abx + (cy - ay) * aby) / len2
                else:
                    u = 0.0
                u = min(max(u, 0.0), 1.0)
                ex = cx - (ax + u * abx)
                ey = cy - (ay + u * aby)
                if ex * ex + ey * ey < lim_sq[d]:
                    out[k] = True
                    break
            if out[k]:
                break


_blocked = _jit(_blocked)


def segments_blocked(grid, a, b, centers, lim) -> np.ndarray:
    """Whether each segment ``a[k] -> b[k]`` enters a disk of ``grid`` (a
    :class:`.base.UniformGrid` of the disks' boxes, :func:`.disks.disk_grid`), ``lim`` the
    disks' limits (see :func:`.disks.collision_limit`)."""
    a, b, centers = (_writable(x) for x in (a, b, centers))
    a, b = a.reshape(-1, 2), b.reshape(-1, 2)
    out = np.zeros(len(a), dtype=np.bool_)
    if grid.n == 0 or len(a) == 0:
        return out
    lim_sq = np.maximum(np.asarray(lim, dtype=float), 0.0) ** 2
    _blocked(a, b, centers, lim_sq,
             grid.keys.astype(np.int64, copy=False), grid.ids.astype(np.int64, copy=False),
             np.asarray(grid.origin, dtype=float), float(grid.h), int(grid.ncol),
             int(grid.nrow), np.asarray(grid.top, dtype=float), out)
    return out


def _writable(x):
    """A C-contiguous float array numba types as the loaded kernel's (a read-only one, such
    as a view of ``np.broadcast_to``, would compile another version)."""
    x = np.ascontiguousarray(x, dtype=float)
    return x if x.flags.writeable else x.copy()

