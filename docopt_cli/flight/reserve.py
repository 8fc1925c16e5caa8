"""Reserves by rule (issue 23): the reserve is flown, not guessed.

After landing the aircraft must still be able to fly the alternate leg (if any) and then the
rule's minutes, at the rule's speed: the flight's final cruise airspeed at its cruise altitude
("normal cruising speed", the FAA rules) or the best-endurance airspeed at a holding altitude
above the destination (EASA Part-NCO's final reserve). The charge this needs is found by
integrating the reserve flight (its weight forward from the landing weight, its charge backward
from the battery's floor), so that a pack whose voltage sags is charged for what it really
draws.

Sources (the minutes; see docs/whole-flight.md):

- 14 CFR 91.151(a): VFR aeroplanes, 30 minutes by day and 45 at night at normal cruising speed;
  91.151(b): VFR rotorcraft, 20 minutes.
- 14 CFR 91.167(a): IFR, to the destination, then to the alternate, then 45 minutes at normal
  cruising speed.
- Regulation (EU) No 965/2012, Annex VII (Part-NCO), as amended by Regulation (EU) 2021/1296:
  NCO.OP.125 (aeroplanes: final reserve of 30 minutes by day VFR, 45 minutes at night VFR and
  IFR) and NCO.OP.126 (helicopters: 20 minutes VFR, 30 minutes IFR at holding speed at 450 m
  (1,500 ft) above the destination).
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np

from ..aerodynamics import korn_constants
from ..atmosphere import air_density, speed_of_sound
from ..model import CruiseProblem
from ..propulsion import fuel_weight_rate
from .vertical import _drag, battery_of

#: rule -> (minutes, speed, source)
RULES = {
    "faa-vfr-day": (30.0, "cruise", "14 CFR 91.151(a)(1)"),
    "faa-vfr-night": (45.0, "cruise", "14 CFR 91.151(a)(2)"),
    "faa-vfr-helicopter": (20.0, "cruise", "14 CFR 91.151(b)"),
    "faa-ifr": (45.0, "cruise", "14 CFR 91.167(a)"),
    "easa-nco-aeroplane-day": (30.0, "holding", "EU 965/2012 NCO.OP.125"),
    "easa-nco-aeroplane-night": (45.0, "holding", "EU 965/2012 NCO.OP.125"),
    "easa-nco-helicopter": (20.0, "holding", "EU 965/2012 NCO.OP.126"),
    "easa-nco-helicopter-ifr": (30.0, "holding", "EU 965/2012 NCO.OP.126"),
}
#: RK4 steps of the reserve flight.
RESERVE_STEPS = 200


@dataclass(frozen=True)
class Reserve:
    """A reserve by rule.

    Attributes
    ----------
    rule : str
        A key of :data:`RULES` or ``custom``.
    minutes : float
        Time flown after the alternate leg [s].
    speed : str
        ``cruise`` (the flight's final cruise airspeed, at its cruise altitude) or
        ``holding`` (best endurance at ``holding_altitude`` above the destination).
    alternate : float
        Distance to the alternate, flown first at the same speed and altitude [m].
    contingency : float
        Extra charge and fuel as a fraction of the trip's [-].
    holding_altitude : float
        Height of a holding reserve above the destination [m].
    hybridization : float or None
        The electric share of the reserve's power (None: the aircraft's): a hybrid may fly
        its reserve on its engines alone (0).
    """

    rule: str
    minutes: float
    speed: str
    alternate: float = 0.0
    contingency: float = 0.0
    holding_altitude: float = 457.2
    hybridization: float | None = None

    @classmethod
    def by_rule(cls, rule: str, alternate=0.0, contingency=0.0, holding_altitude=457.2,
                minutes=None, speed=None, hybridization=None) -> Reserve:
        """The reserve of ``rule`` (``custom``: with ``minutes`` [s] and ``speed``)."""
        if rule == "custom":
            return cls(rule, float(minutes), str(speed), alternate, contingency,
                       holding_altitude, hybridization)
        mins, how, _ = RULES[rule]
        return cls(rule, mins * 60.0, how, alternate, contingency, holding_altitude,
                   hybridization)


@dataclass(frozen=True)
class ReserveFlight:
    """What flying a reserve takes.

    Attributes
    ----------
    altitude, airspeed : float
        Where and how fast it is flown (the airspeed at its start) [m], [m/s].
    duration : float
        The alternate leg and the rule's minutes [s].
    charge, energy, fuel_weight : float
        Charge [C], chemical energy [J] and fuel weight [N] it takes, from a start charge
        that ends at ``floor``.
    start_charge : float
        The charge it needs at its start [C].
    """

    altitude: float
    airspeed: float
    duration: float
    charge: float
    energy: float
    fuel_weight: float
    start_charge: float


def _power_rates(problem: CruiseProblem, altitude: float):
    """``(drag(v, w), electric power(v, w), fuel weight rate(v, w))`` in level flight at
    ``altitude``."""
    ac, g = problem.aircraft, problem.mission.gravity
    rho, sound = float(air_density(altitude)), float(speed_of_sound(altitude))
    korn = None if ac.wave_drag is None else korn_constants(
        ac.wave_drag.sweep, ac.wave_drag.thickness_ratio, ac.wave_drag.airfoil_factor)
    s = fuel_weight_rate(1.0, ac.tsfc, ac.hybridization, g)

    def drag(v, w):
        return _drag(ac, korn, v, w, rho, sound)

    def electric(v, w):
        return ac.hybridization * drag(v, w) * v / ac.electrical_efficiency

    def fuel(v, w):
        return s * drag(v, w)

    return rho, sound, drag, electric, fuel


def endurance_airspeed(problem: CruiseProblem, altitude: float, weight: float) -> float:
    """The best-endurance airspeed [m/s] at ``altitude`` and ``weight``: the least power drawn,
    electric and fuel together (minimum power for an electric aircraft, minimum drag for a
    thermal one), within the stall speed and the airspeed caps."""
    ac = problem.aircraft
    rho, sound, _, electric, fuel = _power_rates(problem, altitude)
    fuel_power = ac.fuel_heating_value / problem.mission.gravity  # J per N of fuel weight

    def power(v):
        return electric(v, weight) + fuel_power * fuel(v, weight)

    lo = ac.stall_margin * math.sqrt(2 * weight / (rho * ac.wing_area * ac.cl_max)) \
        if ac.cl_max is not None else 1.0
    hi = min(x for x in (ac.max_airspeed, None if ac.max_mach is None else
                         ac.max_mach * sound, 1000.0) if x is not None)
    grid = np.linspace(lo, hi, 400)
    k = int(np.argmin(power(grid)))
    a, b = grid[max(k - 1, 0)], grid[min(k + 1, len(grid) - 1)]
    invphi = (math.sqrt(5) - 1) / 2
    for _ in range(80):  # golden section in the bracket
        c, d = b - invphi * (b - a), a + invphi * (b - a)
        if power(c) < power(d):
            b = d
        else:
            a = c
    return 0.5 * (a + b)


def fly_reserve(problem: CruiseProblem, reserve: Reserve, landing_weight: float, floor: float,
                cruise_airspeed: float, cruise_altitude: float,
                destination_elevation: float) -> ReserveFlight:
    """The reserve flown from ``landing_weight`` [N], ending at the charge ``floor`` [C].

    ``cruise_airspeed`` and ``cruise_altitude`` are the flight's final cruise airspeed [m/s]
    and its cruise altitude [m] (normal cruise); ``destination_elevation`` [m] places a holding
    reserve."""
    if reserve.hybridization is not None:
        problem = dataclasses.replace(problem, aircraft=dataclasses.replace(
            problem.aircraft, hybridization=reserve.hybridization))
    holding = reserve.speed == "holding"
    altitude = destination_elevation + reserve.holding_altitude if holding else cruise_altitude
    _, _, _, electric, fuel = _power_rates(problem, altitude)

    v_land = endurance_airspeed(problem, altitude, landing_weight) if holding else \
        cruise_airspeed

    def airspeed(w):
        # the best-endurance airspeed scales with sqrt(W) as fuel burns (exactly for the
        # parabolic polar of an all-electric or all-thermal aircraft; a hybrid's holding burns
        # a few percent of its weight, and the power is flat at its minimum)
        return v_land * math.sqrt(w / landing_weight) if holding else cruise_airspeed

    v0 = v_land
    duration = reserve.minutes + reserve.alternate / v0
    n = RESERVE_STEPS
    h = duration / n
    # the weight forward in time (thrust depends on the weight only)
    w = np.empty(n + 1)
    w[0] = landing_weight
    for i in range(n):
        def dw(x):
            return -float(fuel(airspeed(x), x))
        k1 = dw(w[i])
        k2 = dw(w[i] + 0.5 * h * k1)
        k3 = dw(w[i] + 0.5 * h * k2)
        k4 = dw(w[i] + h * k3)
        w[i + 1] = w[i] + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    # the charge backward in time from the floor: dQ/dt = -I(P(W(t)), Q)
    battery = battery_of(problem)
    mid = 0.5 * (w[1:] + w[:-1])
    q = floor
    energy = 0.0

    def current(weight, charge):
        p = float(electric(airspeed(weight), weight))
        voc, _, r, _ = battery.state(charge)
        disc = max(voc * voc - 4.0 * r * p, 0.0)
        return (2.0 * p / (voc + math.sqrt(disc)) if p > 0 else 0.0), voc

    for i in range(n - 1, -1, -1):
        w_end, w_mid, w_start = w[i + 1], mid[i], w[i]
        k1, e1 = current(w_end, q)
        k2, e2 = current(w_mid, q + 0.5 * h * k1)
        k3, e3 = current(w_mid, q + 0.5 * h * k2)
        k4, e4 = current(w_start, q + h * k3)
        energy += h / 6 * (k1 * e1 + 2 * k2 * e2 + 2 * k3 * e3 + k4 * e4)
        q = q + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    return ReserveFlight(altitude, v0, duration, q - floor, energy,
                         float(landing_weight - w[-1]), q)
