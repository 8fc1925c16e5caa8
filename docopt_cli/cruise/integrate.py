"""RK4 in distance on weight and costate, with time, charge and DOC quadratures and cubic
Hermite dense output."""

from __future__ import annotations

import math

import numpy as np

from ..aerodynamics import drag
from ..model import Wind
from .costate import _costate_rate, _rates
from .envelope import EnvelopeEmpty, FlightEnvelope, constrained_optimum
from .optimality import _Constants, cost_slope, min_airspeed_for_headway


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


class NoHeadway(Exception):
    """The ground speed is not positive at the admissible airspeeds: a headwind (or crosswind)
    that the aircraft cannot beat inside its flight envelope.

    Attributes
    ----------
    distance : float
        Distance along the route [m].
    airspeed : float
        The fastest admissible airspeed there [m/s].
    headwind, crosswind : float
        The wind there [m/s].
    """

    def __init__(self, distance: float, airspeed: float, headwind: float, crosswind: float):
        super().__init__(f"no headway at {distance:g} m")
        self.distance = distance
        self.airspeed = airspeed
        self.headwind = headwind
        self.crosswind = crosswind


def _integrate(k: _Constants, w0: float, lam0: float, length: float, steps: int, v0: float,
               store: bool, limits: FlightEnvelope | None = None, wind: Wind | None = None):
    """RK4 in distance on (W, J_W); with ``store`` also the time, charge and DOC quadratures.

    At every stage the airspeed is the pointwise optimum within the flight envelope
    (:func:`~docopt_cli.cruise.envelope.constrained_optimum`), warm-started at the previous
    one.

    Returns the final ``(W, J_W)``, and with ``store`` the node values and derivatives (in
    distance) of ``[W, J_W, t, Q, doc_t, doc_e, doc_f]`` and the airspeed at the nodes.

    Raises
    ------
    NoOptimum, WeightExhausted, EnvelopeEmpty
        When the state leaves the region where the optimum exists.
    """
    # Nodes on the wind's breaks (jumps) or, for a profile linear between given distances, on
    # those distances (kinks): RK4 keeps its order on each smooth piece.
    calm = wind is None or wind.is_calm
    joints: tuple[float, ...] = () if calm or wind is None else wind.joints
    nodes = _nodes(length, steps, joints)
    v = v0
    # A wind that changes in time is read at the time the aircraft is there: the time is then
    # a state of the shooting too.
    timed = not calm and wind is not None and wind.timed
    at = (lambda x, t: (0.0, 0.0)) if wind is None or calm else \
        wind.scalar if timed else (lambda x, t: wind.at(x))
    # A wind with breaks is constant between them (a path's segments): read it in the middle of
    # the current interval, never across a break; other winds vary along the route.
    piecewise = wind is not None and bool(wind.breaks)
    lo = hi = 0.0

    def stage(x, w, lam, v, t=0.0):
        hw, cw = at(0.5 * (lo + hi) if piecewise else x, t)
        if w <= 0.0:
            raise WeightExhausted(x)
        v, slope, _ = constrained_optimum(limits, k, w, lam, v, hw, cw)
        if v is None:
            raise EnvelopeEmpty(x, w)
        # Where a bound that depends on W binds, dJ_W/dr gains -dg/dv dv_bound/dW.
        extra = -cost_slope(k, w, lam, v, hw, cw) * slope if slope else 0.0
        if calm:
            vg = v
        else:
            if v <= min_airspeed_for_headway(hw, cw):
                raise NoHeadway(x, v, hw, cw)
            vg = math.sqrt(v * v - cw * cw) - hw
        if not store:
            d = drag(v, w, k.rho, k.wing_area, k.cd0, k.cd2)
            if timed:
                return v, (-k.s * d / vg, _costate_rate(k, v, w, lam) / vg + extra, 1.0 / vg)
            return v, (-k.s * d / vg, _costate_rate(k, v, w, lam) / vg + extra)
        d, current, f, dlam, rt, re, rf = _rates(k, v, w, lam)
        iv = 1.0 / vg
        return v, (-f * iv, dlam * iv + extra, iv, -current * iv, rt * iv, re * iv, rf * iv)

    n = 7 if store else 3 if timed else 2
    y = [w0, lam0, 0.0, 0.0, 0.0, 0.0, 0.0][:n]
    # the time of a stage's predicted state (index 2, when it is integrated)
    tm = (lambda y0, h, kk: y0[2] + h * kk[2]) if timed else (lambda y0, h, kk: 0.0)
    count = len(nodes) - 1
    if store:
        ys = np.empty((count + 1, n))
        dys = np.empty((count + 1, n))  # slopes at the start of each interval
        dys_end = np.empty((count, n))  # slopes at its end, in the same interval's wind
        vs = np.empty(count + 1)
    for j in range(count):
        x, h = nodes[j], nodes[j + 1] - nodes[j]
        lo, hi = x, x + h
        t0 = y[2] if timed else 0.0
        v, k1 = stage(x, y[0], y[1], v, t0)
        if store:
            ys[j], dys[j], vs[j] = y, k1, v
        v2, k2 = stage(x + 0.5 * h, y[0] + 0.5 * h * k1[0], y[1] + 0.5 * h * k1[1], v,
                       tm(y, 0.5 * h, k1))
        v3, k3 = stage(x + 0.5 * h, y[0] + 0.5 * h * k2[0], y[1] + 0.5 * h * k2[1], v2,
                       tm(y, 0.5 * h, k2))
        _, k4 = stage(x + h, y[0] + h * k3[0], y[1] + h * k3[1], v3, tm(y, h, k3))
        y = [y[i] + h / 6.0 * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i]) for i in range(n)]
        if store:
            _, dys_end[j] = stage(x + h, y[0], y[1], v, y[2] if timed else 0.0)
    if not store:
        return (y[0], y[1]), None
    v, kn = stage(length, y[0], y[1], v, y[2] if timed else 0.0)
    ys[count], dys[count], vs[count] = y, kn, v
    return (y[0], y[1]), (ys, dys, vs, nodes, dys_end)


def _nodes(length: float, steps: int, breaks=()) -> np.ndarray:
    """RK4 nodes along the route: ``steps`` equal steps, or, where the wind jumps at
    ``breaks``, steps shared among the pieces between breaks in proportion to their length
    (at least one each), so that no step straddles a jump."""
    inner = sorted(b for b in breaks if 0.0 < b < length)
    if not inner:
        return np.linspace(0.0, length, steps + 1)
    edges = np.array([0.0, *inner, length])
    pieces = np.diff(edges)
    counts = np.maximum(1, np.round(steps * pieces / length).astype(int))
    parts = [np.linspace(a, b, c + 1)[:-1] for a, b, c in zip(edges[:-1], edges[1:], counts)]
    return np.concatenate([*parts, [length]])


def _hermite(x_nodes, y, dy, x, dy_end=None):
    """Cubic Hermite interpolation of node values ``y`` with slopes ``dy`` (columns) on the
    intervals between ``x_nodes``; ``dy_end[j]``, when given, is the slope at the end of
    interval ``j`` (where the slope jumps at a node)."""
    j = np.clip(np.searchsorted(x_nodes, x, side="right") - 1, 0, len(x_nodes) - 2)
    h = (x_nodes[j + 1] - x_nodes[j])[:, None]
    t = (x - x_nodes[j])[:, None] / h
    end = dy[j + 1] if dy_end is None else dy_end[j]
    h00 = (1 + 2 * t) * (1 - t) ** 2
    h10 = t * (1 - t) ** 2
    h01 = t * t * (3 - 2 * t)
    h11 = t * t * (t - 1)
    return h00 * y[j] + h10 * h * dy[j] + h01 * y[j + 1] + h11 * h * end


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


def fly_profile(problem, distance, airspeed, steps: int = 1024):
    """Fly a prescribed airspeed schedule over the mission's route (in its wind): the DOC and
    the state at the destination, by RK4 in distance with the airspeed interpolated linearly
    between the given distances.

    It answers "what would this profile cost here": for instance the still-air optimum flown in
    a wind it ignored.

    Parameters
    ----------
    problem : CruiseProblem
        Aircraft, costs and mission (its wind, if any, is flown through).
    distance, airspeed : array_like
        The schedule: distances along the route [m] and true airspeeds [m/s].
    steps : int
        RK4 steps.

    Returns
    -------
    dict or None
        ``doc_usd, flight_time, final_weight, final_charge`` (SI), or None where the schedule
        gives no ground speed somewhere (a headwind it cannot beat).
    """
    from .optimality import _constants

    if not (problem.aircraft.is_paper_model and problem.costs.is_paper_model):
        from .general import fly_general  # a battery model, wear or wave drag

        return fly_general(problem, distance, airspeed, steps)
    k = _constants(problem)
    m = problem.mission
    wind = m.wind
    calm = wind is None or wind.is_calm
    dist = np.asarray(distance, dtype=float)
    speed = np.asarray(airspeed, dtype=float)

    def rates(x, y):
        v = float(np.interp(x, dist, speed))
        hw, cw = (0.0, 0.0) if calm else wind.scalar(x, y[1]) if wind.timed else wind.at(x)
        if v <= min_airspeed_for_headway(hw, cw):
            return None
        vg = math.sqrt(v * v - cw * cw) - hw
        _, current, f, _, rt, re, rf = _rates(k, v, y[0], 0.0)
        return np.array([-f, 1.0, -current, rt + re + rf]) / vg

    y = rk4_route(rates, [m.initial_weight, 0.0, m.initial_charge, 0.0], m.distance, steps)
    if y is None:
        return None
    return {"doc_usd": float(y[3]), "flight_time": float(y[1]), "final_weight": float(y[0]),
            "final_charge": float(y[2])}


def rk4_route(rates, y0, length: float, steps: int):
    """Classical RK4 in distance of ``dy/dr = rates(r, y)`` over ``steps`` equal steps from
    ``y0``: the final ``y`` (an array), or None as soon as ``rates`` returns None (a state it
    cannot fly)."""
    h = length / steps
    y = np.array(y0, dtype=float)
    for j in range(steps):
        x = j * h
        k1 = rates(x, y)
        k2 = None if k1 is None else rates(x + 0.5 * h, y + 0.5 * h * k1)
        k3 = None if k2 is None else rates(x + 0.5 * h, y + 0.5 * h * k2)
        k4 = None if k3 is None else rates(x + h, y + h * k3)
        if k1 is None or k2 is None or k3 is None or k4 is None:
            return None
        y = y + h / 6.0 * (k1 + 2.0 * (k2 + k3) + k4)
    return y
