"""The climb and descent search of :func:`.vertical._search` in compiled code (numba, when
installed): each layer's grid in (airspeed, fraction of the vertical-speed range), zoomed around
its best point, one point at a time instead of numpy arrays of every layer's grid.

The arithmetic is :class:`.vertical._Layers`'s, operation for operation and in the same order
(``rate_range``, ``cost``, the polar's drag with the Korn rise, the battery current), so that
the compiled search picks the same points and returns the same floats as the numpy one: the
tests compare them for equality on the shipped aircraft and on random ones. The best point of a
grid is numpy's ``argmin``'s: the first least value in row-major order, a NaN before any number.

The first call in a fresh environment compiles the kernel (a few seconds); the code is cached on
disk next to the module (numba's ``cache=True``), and :func:`.vertical.load_phase_kernel` loads
it. The module imports no other module of the package: the layers come in as their arrays.
"""

from __future__ import annotations

import math
from collections import namedtuple

import numpy as np

try:
    import numba
except ImportError:  # pragma: no cover - exercised when numba is absent
    numba = None  # type: ignore[assignment]

#: Whether the kernel is compiled (numba is installed).
AVAILABLE = numba is not None

#: A phase's layers as the kernel takes them (:func:`.vertical._kernel_layers` builds it): the
#: aircraft's and the search's scalars, then one float array per layer constant.
Layers = namedtuple("Layers", [
    "climb", "s", "cd0", "cd2", "korn0", "korn1", "has_korn", "rate_cap", "any_pb_finite",
    "glide_bounds", "share", "time_cost", "jbar_s", "metre", "min_rate", "any_cw", "max_sin",
    "w", "rho", "sound", "voc", "r", "pb", "mu", "hw", "cw", "v_lo", "v_hi"])


def _jit(function=None, **options):
    """``numba.njit`` with the options of the package's other kernels (planning/_jit.py):
    cached on disk, numpy's error model, the GIL released (and ``options``); the function
    itself without numba."""
    if function is None:
        return lambda f: _jit(f, **options)
    if numba is None:  # pragma: no cover
        return function
    return numba.njit(cache=True, error_model="numpy", nogil=True, **options)(function)


@_jit(inline="always")
def _mn(a, b):
    """``np.minimum``: NaN if either is."""
    if a != a:
        return a
    return a if a <= b else b


@_jit(inline="always")
def _mx(a, b):
    """``np.maximum``: NaN if either is."""
    if a != a:
        return a
    return a if a >= b else b


@_jit(inline="always")
def _drag(s, cd0, cd2, korn0, korn1, has_korn, v, lift, rho, sound):
    """:func:`.vertical._drag` at one point."""
    qs = 0.5 * rho * s * v * v
    cl = lift / qs
    d = qs * (cd0 + cd2 * cl * cl)
    if has_korn:
        x = _mx(v / sound - korn0 + cl / korn1, 0.0)
        d = d + qs * 20.0 * ((x * x) * (x * x))
    return d


@_jit(inline="always")
def _rate_range(a, k, v):
    """:meth:`.vertical._Layers.rate_range` of layer ``k`` at airspeed ``v``: ``(hi, which,
    glide)``. ``a`` holds the aircraft's and the search's scalars (see :func:`search`)."""
    s, cd0, cd2, korn0, korn1 = a.s, a.cd0, a.cd2, a.korn0, a.korn1
    w, rho, sound = a.w[k], a.rho[k], a.sound[k]
    qs = 0.5 * rho * s * v * v
    kk = cd2 * w * w / qs
    d0 = qs * cd0
    angle = a.max_sin * v
    glide = 0.0
    rounds = 3 if a.has_korn else 1
    if a.climb:
        rate_cap = a.rate_cap
        if a.any_pb_finite:
            sin = 0.0
            wave = 0.0
            for _ in range(rounds):
                c = a.pb[k] / v - d0 - kk - wave
                disc = w * w - 4.0 * kk * c
                if disc >= 0.0:
                    sin = 2.0 * c / (w + math.sqrt(_mx(disc, 0.0)))
                else:
                    sin = a.max_sin
                if a.has_korn:
                    m = _mn(_mx(sin, 0.0), a.max_sin)
                    cos = math.sqrt(1.0 - m * m)
                    wave = _drag(s, cd0, cd2, korn0, korn1, True, v, w * cos, rho, sound) \
                        - d0 - kk * cos * cos
            power = sin * v
        else:
            power = math.inf
    else:
        rate_cap = a.rate_cap
        wave = 0.0
        sin = 0.0
        for _ in range(rounds):
            c = d0 + kk + wave
            sin = 2.0 * c / (w + math.sqrt(w * w + 4.0 * kk * c))
            if a.has_korn:
                m = _mn(sin, a.max_sin)
                cos = math.sqrt(1.0 - m * m)
                wave = _drag(s, cd0, cd2, korn0, korn1, True, v, w * cos, rho, sound) \
                    - d0 - kk * cos * cos
        glide = sin * v
        power = glide if a.glide_bounds else math.inf
    hi = _mn(_mn(power, rate_cap), angle)
    which = 2 if hi == angle else (0 if hi == rate_cap else 1)
    return hi, which, glide


@_jit(inline="always")
def _cost(a, k, v, hi, glide, u):
    """:meth:`.vertical._Layers.cost` of layer ``k`` at ``(v, u)``, given ``_rate_range``'s
    ``hi`` and ``glide`` at ``v``."""
    lo = a.min_rate
    ok = hi >= lo
    if a.climb:
        vz = lo + u * _mx(hi - lo, 0.0)
    else:
        knee = _mn(_mx(glide, lo), _mx(hi, lo))
        if u <= 0.5:
            vz = lo + 2.0 * u * (knee - lo)
        else:
            vz = knee + (2.0 * u - 1.0) * _mx(hi - knee, 0.0)
    ok = ok and vz <= a.max_sin * v
    sin = _mn(vz / v, a.max_sin)
    cos = math.sqrt(1.0 - sin * sin)
    w = a.w[k]
    d = _drag(a.s, a.cd0, a.cd2, a.korn0, a.korn1, a.has_korn, v, w * cos, a.rho[k], a.sound[k])
    if a.climb:
        t = d + w * sin
    else:
        t = _mx(d - w * sin, 0.0)
    pe = a.share * t * v
    voc, r = a.voc[k], a.r[k]
    disc = voc * voc - 4.0 * r * pe
    current = 2.0 * pe / (voc + math.sqrt(_mx(disc, 0.0)))
    n = a.time_cost + a.mu[k] * current + a.jbar_s * t
    ok = ok and disc >= 0.0
    if not a.climb:
        ok = ok and t * v <= a.pb[k] * (1 + 1e-12)
    horizontal = v * cos
    cw, hw = a.cw[k], a.hw[k]
    if a.any_cw:
        ok = ok and horizontal > abs(cw)
        vg = math.sqrt(_mx(horizontal * horizontal - cw * cw, 0.0)) - hw
    else:
        vg = horizontal - hw
    ok = ok and vg > 0.0
    if not ok:
        return math.inf
    return (n - a.metre * vg) / vz


@_jit
def _best(a, k, vs, us):
    """The ``argmin`` of numpy over the grid ``vs x us`` of layer ``k`` (row-major; the first NaN,
    else the first least value): ``(i, j, phi)``."""
    bi, bj, best = 0, 0, 0.0
    first = True
    for i in range(vs.size):
        hi, _, glide = _rate_range(a, k, vs[i])
        for j in range(us.size):
            phi = _cost(a, k, vs[i], hi, glide, us[j])
            if first:
                bi, bj, best, first = i, j, phi, False
            elif best == best and (phi < best or phi != phi):
                bi, bj, best = i, j, phi
    return bi, bj, best


@_jit(inline="always")
def _clipped(centre, step, offsets, lo, hi):
    """``np.clip(centre + step * offsets, lo, hi)``."""
    out = np.empty(offsets.size)
    for m in range(offsets.size):
        out[m] = _mn(_mx(centre + step * offsets[m], lo), hi)
    return out


@_jit
def _search(a, warm_v, warm_u, warm, grid_v, grid_u, offsets, zooms, warm_span):
    """:func:`.vertical._search` of every layer: ``(v, u, phi, fell)``, ``fell`` True where a
    warm start's first window did not hold every layer's best (the caller searches cold)."""
    n = a.w.size
    vb, ub, best = np.empty(n), np.empty(n), np.empty(n)
    dv, du = np.empty(n), np.empty(n)
    # the first grid of every layer, and its best point
    for k in range(n):
        lo, hi = a.v_lo[k], a.v_hi[k]
        if warm:
            dv[k] = (hi - lo) * warm_span
            du[k] = warm_span
            vs = _clipped(warm_v[k], dv[k], offsets, lo, hi)
            us = _clipped(warm_u[k], du[k], offsets, 0.0, 1.0)
        else:
            vs = lo + (hi - lo) * grid_v
            us = grid_u.copy()
            dv[k] = (hi - lo) / (grid_v.size - 1)
            du[k] = 1.0 / (grid_u.size - 1)
        i, j, b = _best(a, k, vs, us)
        vb[k], ub[k], best[k] = vs[i], us[j], b
        if warm:
            last = offsets.size - 1
            if (i == 0 and vb[k] > lo) or (i == last and vb[k] < hi) or \
                    (j == 0 and ub[k] > 0.0) or (j == last and ub[k] < 1.0) or \
                    not math.isfinite(b):
                return vb, ub, best, True
    # the zooms, layer by layer
    for k in range(n):
        lo, hi = a.v_lo[k], a.v_hi[k]
        step_v, step_u = dv[k], du[k]
        for _ in range(zooms):
            vs = _clipped(vb[k], step_v, offsets, lo, hi)
            us = _clipped(ub[k], step_u, offsets, 0.0, 1.0)
            i, j, b = _best(a, k, vs, us)
            vb[k], ub[k], best[k] = vs[i], us[j], b
            step_v, step_u = step_v * 0.25, step_u * 0.25
    return vb, ub, best, False
