"""RK4 in distance on weight and costate, with time, charge and DOC quadratures and cubic
Hermite dense output."""

from __future__ import annotations

import numpy as np

from ..aerodynamics import drag
from .costate import _costate_rate, _rates
from .envelope import EnvelopeEmpty, FlightEnvelope, clip
from .optimality import _Constants, cost_slope, optimal_airspeed


class WeightExhausted(Exception):
    """The integration burnt the whole weight.

    Attributes
    ----------
    distance : float
        Distance along the route where the weight reached zero [m].
    """

    def __init__(self, distance: float):
        super().__init__(f"the weight reaches zero at {distance:g} m")
        self.distance = distance


def _integrate(k: _Constants, w0: float, lam0: float, length: float, steps: int, v0: float,
               store: bool, limits: FlightEnvelope | None = None):
    """RK4 in distance on (W, J_W); with ``store`` also the time, charge and DOC quadratures.

    At every stage the airspeed is the pointwise optimum (:func:`optimal_airspeed`),
    warm-started at the previous one and clipped to the flight envelope.

    Returns the final ``(W, J_W)``, and with ``store`` the node values and derivatives (in
    distance) of ``[W, J_W, t, Q, doc_t, doc_e, doc_f]`` and the airspeed at the nodes.

    Raises
    ------
    NoOptimum, WeightExhausted, EnvelopeEmpty
        When the state leaves the region where the optimum exists.
    """
    h = length / steps
    v = v0

    def stage(w, lam, v):
        v = optimal_airspeed(k, w, lam, v)
        if w <= 0.0:
            raise WeightExhausted(j * h)
        extra = 0.0
        if limits is not None:
            v, slope, _ = clip(limits, w, v)
            if v is None:
                raise EnvelopeEmpty(j * h, w)
            if slope:
                # The bound depends on W: dJ_W/dr gains -dg/dv dv_bound/dW.
                extra = -cost_slope(k, w, lam, v) * slope
        if not store:
            d = drag(v, w, k.rho, k.wing_area, k.cd0, k.cd2)
            return v, (-k.s * d / v, _costate_rate(k, v, w, lam) / v + extra)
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
