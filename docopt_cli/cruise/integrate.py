"""RK4 in distance on weight and costate, with time, charge and DOC quadratures and cubic
Hermite dense output."""

from __future__ import annotations

import numpy as np

from ..aerodynamics import drag
from .costate import _costate_rate, _rates
from .envelope import _clip, _EnvelopeEmpty, _Limits
from .optimality import _Constants, _quartic_root, _root_scalar


class _NoOptimum(Exception):
    pass


class _WeightExhausted(Exception):
    """The integration burnt the whole weight (at distance ``args[0]``)."""


def _integrate(k: _Constants, w0: float, lam0: float, length: float, steps: int, v0: float,
               rtol: float, store: bool, limits: "_Limits | None" = None):
    """RK4 in distance on (W, J_W); with ``store`` also the time, charge and DOC quadratures.

    Returns the final ``(W, J_W)``, and with ``store`` the node values and derivatives (in
    distance) of ``[W, J_W, t, Q, doc_t, doc_e, doc_f]`` and the airspeed at the nodes.
    """
    h = length / steps
    c5 = 2.0 * k.a * k.drag_area
    ct = -k.time_cost
    a2 = 2.0 * k.a
    induced, s, c_w, area = k.induced, k.s, k.c_w, k.drag_area
    v = v0
    maxiter = 100
    quartic = k.beta == 1.0 and c5 > 0.0

    def stage(w, lam, v):
        jbar_s = (c_w - lam) * s
        if jbar_s < 0.0:
            raise _NoOptimum(lam)
        if w <= 0.0:
            raise _WeightExhausted(j * h)
        b = induced * w * w
        c4, c1, c0 = jbar_s * area, -a2 * b, -3.0 * jbar_s * b
        if quartic:  # all-electric: the closed form (paper Remark 1)
            v = float(_quartic_root(ct / c5, c1 / c5))
        else:
            v = _root_scalar(c5, c4, ct, c1, c0, v, rtol, maxiter)
        extra = 0.0
        if limits is not None:
            v, slope, _ = _clip(limits, w, v)
            if v is None:
                raise _EnvelopeEmpty(j * h, w)
            if slope:
                # The bound depends on W: dJ_W/dr gains -dH/dv dv_bound/dW, dH/dv = p(v)/v^4.
                hv = ((c5 * v + c4) * v ** 4 + ct * v * v + c1 * v + c0) / v ** 4
                extra = -hv * slope
        if not store:
            d = drag(v, w, k.rho, k.wing_area, k.cd0, k.cd2)
            return v, (-s * d / v, _costate_rate(k, v, w, lam) / v + extra)
        d, current, f, dlam, rt, re, rf = _rates(k, v, w, lam)
        iv = 1.0 / v
        return v, (-f * iv, dlam * iv + extra, iv, -current * iv, rt * iv, re * iv, rf * iv)

    n = 7 if store else 2
    y = [w0, lam0, 0.0, 0.0, 0.0, 0.0, 0.0][:n]
    if store:
        ys = np.empty((steps + 1, n))
        dys = np.empty((steps + 1, n))
        vs = np.empty(steps + 1)
    for j in range(steps):
        v, k1 = stage(y[0], y[1], v)
        if store:
            ys[j], dys[j], vs[j] = y, k1, v
        v2, k2 = stage(y[0] + 0.5 * h * k1[0], y[1] + 0.5 * h * k1[1], v)
        v3, k3 = stage(y[0] + 0.5 * h * k2[0], y[1] + 0.5 * h * k2[1], v2)
        _, k4 = stage(y[0] + h * k3[0], y[1] + h * k3[1], v3)
        y = [y[i] + h / 6.0 * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i]) for i in range(n)]
    if not store:
        return (y[0], y[1]), None
    v, kn = stage(y[0], y[1], v)
    ys[steps], dys[steps], vs[steps] = y, kn, v
    return (y[0], y[1]), (ys, dys, vs)


def _hermite(x_nodes, y, dy, x):
    """Cubic Hermite interpolation of node values ``y`` with slopes ``dy`` (columns)."""
    h = x_nodes[1] - x_nodes[0]
    j = np.clip(((x - x_nodes[0]) / h).astype(int), 0, len(x_nodes) - 2)
    t = ((x - x_nodes[j]) / h)[:, None]
    h00 = (1 + 2 * t) * (1 - t) ** 2
    h10 = t * (1 - t) ** 2
    h01 = t * t * (3 - 2 * t)
    h11 = t * t * (t - 1)
    return h00 * y[j] + h10 * h * dy[j] + h01 * y[j + 1] + h11 * h * dy[j + 1]


def _first_crossing(x, y, level):
    """First ``x`` where ``y`` falls below ``level`` (linear between samples), or None."""
    below = np.nonzero(y < level)[0]
    if below.size == 0:
        return None
    i = below[0]
    if i == 0:
        return float(x[0])
    frac = (y[i - 1] - level) / (y[i - 1] - y[i])
    return float(x[i - 1] + frac * (x[i] - x[i - 1]))
