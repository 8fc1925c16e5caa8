"""The flight envelope: admissible airspeeds (stall, maximum airspeed or Mach, power) and the
clip of the pointwise optimum to them."""

from __future__ import annotations

import math

from ..aerodynamics import stall_speed
from ..model import CruiseProblem
from .optimality import NoOptimum, _Constants, bounded_airspeed, optimal_airspeed

#: Relative step at which the Newton iteration for the power-limit airspeeds stops.
POWER_ROOT_RTOL = 1e-14


class FlightEnvelope:
    """Admissible airspeeds at a weight: stall (weight-dependent), a fixed cap (maximum
    airspeed, maximum Mach), and the power limit (both roots of ``D v = P``)."""

    def __init__(self, problem: CruiseProblem, k: _Constants):
        ac, m = problem.aircraft, problem.mission
        rho, area = m.air_density, ac.wing_area
        # v_min = stall_margin * stall_speed(W) = c sqrt(W)
        self.stall = None if ac.cl_max is None else \
            ac.stall_margin * stall_speed(1.0, rho, area, ac.cl_max)
        cap, cap_name = math.inf, None
        if ac.max_airspeed is not None:
            cap, cap_name = ac.max_airspeed, "max_airspeed"
        if ac.max_mach is not None:
            sound = m.sound_speed
            if sound is None:
                raise ValueError("max_mach needs the mission altitude (speed of sound)")
            v_mach = ac.max_mach * sound
            if v_mach < cap:
                cap, cap_name = v_mach, "max_mach"
        self.cap, self.cap_name = cap, cap_name
        self.power = ac.max_power
        self.drag_area, self.induced = k.drag_area, k.induced
        self.active = self.stall is not None or cap < math.inf or self.power is not None
        #: Whether a positive minimum airspeed exists at every weight (stall, or the power
        #: limit's low root): then the weight costate may pass the fuel price.
        self.bounded_below = self.stall is not None or self.power is not None

    def _power_roots(self, w):
        """Low and high airspeed at which ``D v`` equals the power limit, with their
        derivatives in weight; None when even the minimum power exceeds the limit."""
        a, b, p = self.drag_area, self.induced * w * w, self.power
        assert p is not None
        v_mp = (b / (3.0 * a)) ** 0.25  # minimum-power airspeed
        if a * v_mp ** 3 + b / v_mp >= p:
            return None

        def newton(v):  # f(v) = a v^4 - p v + b, convex: monotone from either side
            for _ in range(100):
                f = (a * v ** 3 - p) * v + b
                dv = f / (4.0 * a * v ** 3 - p)
                v -= dv
                if abs(dv) <= POWER_ROOT_RTOL * v:
                    break
            return v

        lo = newton(b / p)
        hi = newton((p / a) ** (1.0 / 3.0))

        def dvdw(v):  # implicit derivative of a v^3 + K W^2 / v = P
            k_w = self.induced * w
            return -(2.0 * k_w / v) / (3.0 * a * v * v - k_w * w / (v * v))

        return lo, dvdw(lo), hi, dvdw(hi)

    def inside(self, w, v) -> bool:
        """Whether airspeed ``v`` lies strictly within the envelope at weight ``w``, with a
        margin of a few roundings (then :meth:`bounds` would leave it alone), without the
        power limit's roots: the power ``a v^3 + b/v`` is convex in ``v``, so ``v`` lies
        between its two roots exactly where the power at ``v`` is below the limit."""
        margin = 1.0 + 1e-12
        if self.stall is not None and not v > self.stall * math.sqrt(w) * margin:
            return False
        if not v * margin < self.cap:
            return False
        if self.power is not None:
            b = self.induced * w * w
            return (self.drag_area * v ** 3 + b / v) * margin < self.power
        return True

    def bounds(self, w):
        """``(lo, dlo/dW, lo name, hi, dhi/dW, hi name)`` at weight ``w``; lo > hi when no
        airspeed is admissible."""
        lo, dlo, lo_name = 0.0, 0.0, None
        hi, dhi, hi_name = self.cap, 0.0, self.cap_name
        if self.stall is not None:
            lo, dlo, lo_name = self.stall * math.sqrt(w), 0.5 * self.stall / math.sqrt(w), \
                "stall"
        if self.power is not None:
            roots = self._power_roots(w)
            if roots is None:
                return math.inf, 0.0, "max_power", 0.0, 0.0, "max_power"
            plo, dplo, phi, dphi = roots
            if plo > lo:
                lo, dlo, lo_name = plo, dplo, "max_power"
            if phi < hi:
                hi, dhi, hi_name = phi, dphi, "max_power"
        return lo, dlo, lo_name, hi, dhi, hi_name


class EnvelopeEmpty(Exception):
    """No airspeed satisfies the limits.

    Attributes
    ----------
    distance : float
        Distance along the route where it happens [m].
    weight : float
        Weight there [N].
    """

    def __init__(self, distance: float, weight: float):
        super().__init__(f"empty envelope at {distance:g} m, {weight:g} N")
        self.distance = distance
        self.weight = weight


def clip(limits: FlightEnvelope, w: float, v: float):
    """Clip a pointwise optimum to the envelope: (v, dv/dW of the active bound, name)."""
    if limits.inside(w, v):
        return v, 0.0, None
    lo, dlo, lo_name, hi, dhi, hi_name = limits.bounds(w)
    if lo > hi:
        return None, 0.0, lo_name or hi_name
    if v < lo:
        return lo, dlo, lo_name
    if v > hi:
        return hi, dhi, hi_name
    return v, 0.0, None


def constrained_optimum(limits: FlightEnvelope | None, k: _Constants, w: float, lam: float,
                        guess: float, headwind: float = 0.0, crosswind: float = 0.0):
    """The pointwise optimum within the envelope: ``(v, dv/dW of the active bound, name)``,
    ``v`` None where no airspeed is admissible.

    Below the fuel price (``J_W < c_w``) the cost per metre has one minimum, and the optimum
    is it clipped to the envelope. Past the fuel price it has none unless the airspeed is
    bounded below; then it is the least of the bound and the interior local minimum
    (:func:`~docopt_cli.cruise.optimality.bounded_airspeed`).

    Raises
    ------
    NoOptimum
        Past the fuel price with nothing that bounds the airspeed from below.
    """
    try:
        v = optimal_airspeed(k, w, lam, guess, headwind, crosswind)
    except NoOptimum:
        if limits is None:
            raise
        lo, dlo, lo_name, hi, dhi, hi_name = limits.bounds(w)
        if lo > hi:
            return None, 0.0, lo_name or hi_name
        if not lo > 0.0:
            raise
        v = bounded_airspeed(k, w, lam, lo, hi, headwind, crosswind)
        if v <= lo:
            return lo, dlo, lo_name
        if v >= hi:
            return hi, dhi, hi_name
        return v, 0.0, None
    if limits is None:
        return v, 0.0, None
    return clip(limits, w, v)
