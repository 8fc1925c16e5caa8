"""A whole flight as a dispatcher asks for it (issue 23): at the cheapest of the candidate
cruise altitudes, keeping a reserve by rule on board, and arriving on time.

Each layer wraps the one below it:

- :func:`~docopt_cli.flight.whole.choose_altitude` flies every candidate altitude;
- the reserve by rule is a fixed point on the charge and fuel that must remain at landing:
  they are what the reserve flight (:func:`~docopt_cli.flight.reserve.fly_reserve`) from the
  landing weight takes, plus the contingency share of the trip, which the flight in turn
  depends on; two to four rounds;
- the arrival time is met by the time price: the flight time falls as the price of time rises,
  so the price that gives the flight time asked for is found by bracketing and the Illinois
  method (an airline's flight-management system flies a required time of arrival the same way,
  through its cost index). The DOC reported is then priced at the config's own time cost; the
  implied price is reported beside it.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np

from ..cruise.solution import status_message
from ..model import CruiseProblem
from ..units import HOUR, KILOWATT_HOUR
from .reserve import RULES, Reserve, fly_reserve
from .roots import illinois
from .whole import (
    FlightAir,
    FlightPlan,
    FlightSolution,
    choose_altitude,
    isa_mission,
    solve_flight,
)

#: Rounds of the reserve's fixed point and its tolerance relative to the charge capacity.
RESERVE_ROUNDS, RESERVE_RTOL = 8, 1e-10
#: Halvings of the landing charge's bracket where the battery cannot keep its top (to about
#: 1e-9 of it; Illinois refines the root from there).
BRACKET_HALVINGS = 30
#: The arrival time is met to this many seconds.
ARRIVAL_TOL = 0.01
#: The largest time price tried when looking for the earliest arrival [USD/s] (1e7 USD/h).
MAX_TIME_PRICE = 1e7 / HOUR
#: Halvings of the logarithm of the time price that look for the fastest feasible flight when
#: the fastest price's flight is not (about 1 % in the price from 1e3 times it).
FASTEST_HALVINGS = 10
#: The most flights an arrival's search flies before it gives up and says so.
MAX_ARRIVAL_FLIGHTS = 24


class _SearchSpent(Exception):
    """The arrival's search flew MAX_ARRIVAL_FLIGHTS flights without meeting the time."""


@dataclass(frozen=True)
class Arrival:
    """The flight time to meet: ``flight_time``, or a window ``[after, before]`` [s]."""

    flight_time: float | None = None
    after: float | None = None
    before: float | None = None


def _hms(seconds: float) -> str:
    s = round(seconds)
    return f"{s // 3600} h {s % 3600 // 60:02d} min {s % 60:02d} s ({seconds:.1f} s)"


def fly(problem: CruiseProblem, plan: FlightPlan, candidates, *, arrival: Arrival | None = None,
        reserve: Reserve | None = None, air: FlightAir | None = None,
        **options) -> FlightSolution:
    """The minimum-DOC whole flight of ``problem`` at the cheapest of the ``candidates`` cruise
    altitudes [m], with ``reserve`` on board at landing, meeting ``arrival``.

    ``problem.mission.reserve_charge`` and ``fuel_reserve`` are floors the reserve flight ends
    at (the battery's own reserve, a fuel floor); ``air``, the air by altitude (the ISA and
    the mission's wind by default). ``options`` go to :func:`~docopt_cli.cruise.solve_cruise`.
    """
    candidates = tuple(float(h) for h in candidates)

    def at_altitude(prob: CruiseProblem) -> FlightSolution:
        if len(candidates) == 1:
            at = isa_mission if air is None else air.cruise
            return solve_flight(at(prob, candidates[0]), plan, air=air, **options)
        return choose_altitude(prob, plan, candidates, air=air, **options)

    def with_reserve(prob: CruiseProblem) -> FlightSolution:
        if reserve is None:
            return at_altitude(prob)
        return _with_reserve(prob, plan, reserve, at_altitude)

    if arrival is None:
        return with_reserve(problem)
    try:
        return _arrive(problem, arrival, with_reserve)
    except _SearchSpent:
        status, msg = status_message("arrival_unsettled", flights=MAX_ARRIVAL_FLIGHTS)
        e = np.empty(0)
        return FlightSolution(status, msg, e, e, e, e, e, e, e, e, e)


def _with_reserve(problem: CruiseProblem, plan: FlightPlan, reserve: Reserve,
                  at_altitude) -> FlightSolution:
    """The flight that lands with what ``reserve`` needs, found as a root on the landing
    charge ``R``: ``g(R) = need(flight(R)) - R``, where ``flight(R)`` is the minimum-DOC flight
    that lands with ``R`` and ``need`` what the reserve flown from its landing weight (at its
    final cruise airspeed, for the cruise-speed rules) and the contingency of its trip take.

    The plain iteration ``R <- need(flight(R))`` can oscillate for ever: a cruise-speed reserve
    shrinks as the flight slows down to keep it, by more than the flight saves. ``g`` falls
    from positive (at the free flight's landing charge) to negative, and Illinois finds its
    root. The fuel a reserve burns is updated along (it moves the landing weight little)."""
    m = problem.mission
    g = m.gravity
    floor, fuel_floor = m.reserve_charge, m.fuel_reserve
    cap = problem.aircraft.battery_charge_capacity
    tol = RESERVE_RTOL * cap

    def needs(sol: FlightSolution):
        assert sol.cruise is not None
        flight = fly_reserve(problem, reserve, float(sol.weight[-1]), floor,
                             float(sol.cruise.airspeed[-1]), sol.cruise_altitude,
                             plan.destination_elevation)
        trip_q = float(sol.charge[0] - sol.charge[-1])
        trip_w = float(sol.weight[0] - sol.weight[-1])
        return (flight.start_charge + reserve.contingency * trip_q,
                fuel_floor + (flight.fuel_weight + reserve.contingency * trip_w) / g, flight)

    free = at_altitude(problem)
    if not free.has_profile or free.cruise is None:
        return free
    need_q, need_fuel, flight = needs(free)
    sol = free
    # a reserve the flight without it keeps anyway does not change its optimum
    kept = free.success and float(free.charge[-1]) >= need_q - tol and \
        _fuel_left(problem, free) >= need_fuel
    if not kept:
        fuel = [need_fuel]
        cache: dict[float, tuple] = {}

        def gap(r: float):
            if r not in cache:
                trial = at_altitude(dataclasses.replace(problem, mission=dataclasses.replace(
                    m, reserve_charge=r, fuel_reserve=fuel[0])))
                if trial.success:
                    q, f, fl = needs(trial)
                    fuel[0] = f
                    cache[r] = (q - r, trial, fl)
                else:
                    cache[r] = (None, trial, None)
            return cache[r]

        lo = max(floor, float(free.charge[-1]))  # g(lo) = need_q - lo > 0
        g_lo = need_q - lo
        hi = need_q
        g_hi, trial, fl = gap(hi)
        grow = 0
        while g_hi is not None and g_hi > 0 and grow < RESERVE_ROUNDS:  # needs even more
            lo, g_lo = hi, g_hi
            hi = hi + 2.0 * g_hi
            g_hi, trial, fl = gap(hi)
            grow += 1
        if g_hi is None:  # the battery cannot keep hi: is the root below it?
            mid = 0.5 * (lo + hi)
            for _ in range(BRACKET_HALVINGS):
                g_mid, t_mid, f_mid = gap(mid)
                if g_mid is None:
                    hi = mid
                elif g_mid > 0:
                    lo, g_lo = mid, g_mid
                else:
                    hi, g_hi, trial, fl = mid, g_mid, t_mid, f_mid
                    break
                if hi - lo <= tol:
                    break
                mid = 0.5 * (lo + hi)
        if g_hi is None or g_hi > 0:
            sol, flight = trial, fl or flight
        else:
            sol, flight = trial, fl
            found = illinois(lambda r: gap(r)[0], lo, g_lo, hi, g_hi, tol, tol)
            if found is not None and found[0] in cache:  # the root's flight
                _, sol, flight = cache[found[0]]
    _, _, source = RULES.get(reserve.rule, (0, "", "custom"))
    details = {
        "rule": reserve.rule, "source": source, "minutes": reserve.minutes / 60.0,
        "speed": reserve.speed, "alternate_m": reserve.alternate,
        "altitude_m": flight.altitude, "airspeed_mps": flight.airspeed,
        "duration_s": flight.duration,
        "energy_kwh": flight.energy / KILOWATT_HOUR, "charge_ah": flight.charge / 3600.0,
        "fuel_kg": flight.fuel_weight / g, "contingency": reserve.contingency,
    }
    if sol.success:
        q, f, _ = needs(sol)
        details.update(landing_charge_needed_ah=q / 3600.0, landing_fuel_needed_kg=f)
    else:
        what = f"{reserve.minutes / 60:g} min" + (f" after a {reserve.alternate / 1e3:g} km "
                                                  "alternate" if reserve.alternate else "")
        sol = dataclasses.replace(sol, message=f"with the {reserve.rule} reserve ({what}, "
                                  f"{flight.charge / 3600:.1f} Ah and {flight.fuel_weight / g:.1f}"
                                  f" kg of fuel at landing): {sol.message}")
    return dataclasses.replace(sol, reserve=details)


def _fuel_left(problem: CruiseProblem, sol: FlightSolution) -> float:
    """Fuel left at landing above the weight floor (zero-fuel or empty mass) [kg]; inf without
    a floor."""
    ac, g = problem.aircraft, problem.mission.gravity
    floor = ac.zero_fuel_mass if ac.zero_fuel_mass is not None else ac.empty_mass
    if floor is None:
        return math.inf
    return float(sol.weight[-1]) / g - floor


def _repriced(sol: FlightSolution, price: float, time_cost: float) -> FlightSolution:
    """``sol``, flown at the time price ``price``, with its DOC at the config's ``time_cost``."""
    doc_time = time_cost * sol.time
    phases = tuple(dict(p, doc_usd=p["doc_usd"] + (time_cost - price) * p["time_s"])
                   for p in sol.phases)
    return dataclasses.replace(sol, doc_time=doc_time, phases=phases)


def _arrive(problem: CruiseProblem, arrival: Arrival, fly_at) -> FlightSolution:
    """The minimum-DOC flight that meets ``arrival``, by the time price."""
    user = problem.costs.time
    cache: dict[float, FlightSolution] = {}

    def at(price: float) -> FlightSolution:
        if price not in cache and len(cache) >= MAX_ARRIVAL_FLIGHTS:
            raise _SearchSpent
        if price not in cache:
            costs = dataclasses.replace(problem.costs, time=price)
            cache[price] = fly_at(dataclasses.replace(problem, costs=costs))
        return cache[price]

    free = at(user)
    if not free.success:
        return free
    t_free = free.flight_time
    if arrival.flight_time is not None:
        target = arrival.flight_time
        asked = _hms(target)
    else:
        lo = arrival.after if arrival.after is not None else -math.inf
        hi = arrival.before if arrival.before is not None else math.inf
        asked = f"between {_hms(lo) if math.isfinite(lo) else 'any'} and " \
                f"{_hms(hi) if math.isfinite(hi) else 'any'}"
        if lo <= t_free <= hi:
            return dataclasses.replace(free, arrival=_arrival_block(free, free, user, user))
        target = lo if t_free < lo else hi

    # The fastest flight: at a time price that dwarfs every other cost (a thousand times the
    # free flight's mean DOC rate), the flight time is within a fraction of a percent of its
    # least; the slowest sensible flight has no time cost at all.
    top = min(max(1e3 * free.doc_usd / t_free, 1e3 * user), MAX_TIME_PRICE)

    def fastest() -> float:
        """The highest time price whose flight is feasible, up to ``top``: a fast flight may
        not be (a long shallow climb and descent that leave no room to cruise can run the
        battery short), so the price is halved in its logarithm from ``top`` toward the
        config's, whose flight is feasible."""
        if at(top).success:
            return top
        lo, hi = math.log(max(user, 1e-6 / HOUR)), math.log(top)
        if not at(math.exp(lo)).success:
            return user
        for _ in range(FASTEST_HALVINGS):
            mid = 0.5 * (lo + hi)
            lo, hi = (mid, hi) if at(math.exp(mid)).success else (lo, mid)
        return math.exp(lo)

    def infeasible():
        fast, slow = at(fastest()), at(0.0)
        status, msg = status_message(
            "arrival_infeasible", target=asked,
            earliest=f"takes {_hms(fast.flight_time)}" if fast.success else
            "cannot be found",
            latest=f"takes {_hms(slow.flight_time)}" if slow.success else "cannot be found")
        e = np.empty(0)
        return FlightSolution(status, msg, e, e, e, e, e, e, e, e, e,
                              cruise_altitude=free.cruise_altitude)

    # bracket the price: the flight time falls as the price rises
    if target > t_free:
        a, b = 0.0, user
        sa = at(a)
        if not sa.success or sa.flight_time < target - ARRIVAL_TOL:
            return infeasible()
    else:
        a, b = user, fastest()
        sb = at(b)
        if not sb.success or sb.flight_time > target + ARRIVAL_TOL:
            return infeasible()
    # Illinois on the logarithm of the price (the flight time is smooth and monotone in it);
    # on the price itself where the bracket starts at zero
    def x_of(price):
        return math.log(price) if a > 0.0 else price

    def price_of(x):
        return math.exp(x) if a > 0.0 else x

    def late(x):  # how much later than the target the flight at price_of(x) lands [s]
        trial = at(price_of(x))
        return trial.flight_time - target if trial.success else None

    xa, xb = x_of(a), x_of(b)
    found = illinois(late, xa, at(a).flight_time - target, xb, at(b).flight_time - target,
                     ARRIVAL_TOL, 1e-14 * max(abs(xa), abs(xb), 1e-300))
    if found is None:
        return infeasible()
    best = price_of(found[0])
    sol = at(best)
    if abs(sol.flight_time - target) > max(ARRIVAL_TOL, 1.0):
        return infeasible()
    return dataclasses.replace(_repriced(sol, best, user),
                               arrival=_arrival_block(sol, free, best, user, target))


def _arrival_block(sol: FlightSolution, free: FlightSolution, price: float, user: float,
                   target: float | None = None) -> dict:
    repriced = _repriced(sol, price, user)
    return {
        "target_flight_time_s": target if target is not None else sol.flight_time,
        "implied_time_cost_usd_per_h": price * HOUR,
        "free_doc_usd": free.doc_usd, "free_flight_time_s": free.flight_time,
        "arrival_cost_usd": repriced.doc_usd - free.doc_usd,
    }
