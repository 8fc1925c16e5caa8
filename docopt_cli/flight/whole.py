"""The whole flight (issue 23): hover, climb, cruise, descent, hover, at the minimum DOC.

The cruise is :func:`~docopt_cli.cruise.solve_cruise`'s, unchanged, over what the climb and
descent leave of the route, from the state the climb ends in, keeping on board what the
descent, the landing hover and the reserve need (through the cruise's battery-reserve and
fuel-floor machinery, with their shadow prices). The climb and descent are
:func:`~docopt_cli.flight.vertical.vertical_phase`'s, priced at the cruise's costates where they
meet it. The two are iterated to a fixed point: the climb's and descent's ground distances and
end states, and the cruise's costates, stop changing within a few rounds (each a cruise solve).

With the departure and destination at the cruise altitude and no hover, the flight is the
cruise, bit for bit.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from ..atmosphere import air_density
from ..cruise import CruiseSolution, Status, solve_cruise
from ..cruise.solution import km, status_message
from ..model import CruiseProblem, TimedWind, Wind
from .roots import illinois
from .vertical import (
    MIN_VERTICAL_RATE,
    Phase,
    PhaseInfeasible,
    Prices,
    _drag,
    battery_of,
    cost_rate,
    hover_phase,
    vertical_phase,
)

#: Rounds of the climb/descent-cruise fixed point, and its tolerance on the phases' ground
#: distances relative to the route.
ROUNDS, ROUND_RTOL = 30, 1e-7


@dataclass(frozen=True)
class Hover:
    """Vertical phases of a VTOL aircraft.

    Attributes
    ----------
    takeoff, landing : float
        Hover time at take-off (rising to ``height``) and at landing [s].
    height : float
        Height of the hover above the pad, where the climb starts and the descent ends [m].
    """

    takeoff: float
    landing: float
    height: float


@dataclass(frozen=True)
class FlightPlan:
    """What makes a cruise mission a whole flight.

    Attributes
    ----------
    departure_elevation, destination_elevation : float
        Elevations of the two ends [m].
    hover : Hover or None
        Hover phases (the aircraft needs ``vtol``).
    min_vertical_rate : float
        Least vertical speed of the climb and the descent [m/s].
    """

    departure_elevation: float = 0.0
    destination_elevation: float = 0.0
    hover: Hover | None = None
    min_vertical_rate: float = MIN_VERTICAL_RATE


@dataclass(frozen=True)
class FlightSolution(CruiseSolution):
    """A whole flight: :class:`~docopt_cli.cruise.CruiseSolution`'s arrays over all phases
    (distance repeats where the aircraft hovers) and what the phases add.

    Attributes
    ----------
    altitude, vertical_speed : ndarray
        At each sample [m], [m/s].
    phase : ndarray of str
        The phase of each sample.
    phases : tuple of dict
        ``{name, time_s, distance_m, energy_kwh, fuel_kg, doc_usd}`` per phase, in order.
    cruise_altitude : float
        [m].
    cruise : CruiseSolution or None
        The cruise phase as solved.
    altitudes : tuple of dict
        With an altitude choice, ``{altitude_m, doc_usd, status}`` per candidate.
    rounds : int
        Rounds of the climb/descent-cruise fixed point.
    reserve : dict or None
        The reserve by rule as flown: ``{rule, minutes, alternate_m, ...}``.
    arrival : dict or None
        With an arrival time: the time met and the implied time price.
    """

    altitude: np.ndarray = field(default_factory=lambda: np.empty(0), repr=False)
    vertical_speed: np.ndarray = field(default_factory=lambda: np.empty(0), repr=False)
    phase: np.ndarray = field(default_factory=lambda: np.empty(0, dtype=object), repr=False)
    phases: tuple = ()
    cruise_altitude: float = math.nan
    cruise: CruiseSolution | None = field(default=None, repr=False)
    altitudes: tuple = ()
    rounds: int = 0
    reserve: dict | None = None
    arrival: dict | None = None


def _prices(problem: CruiseProblem, sol: CruiseSolution, end: bool) -> Prices:
    """The cruise's costates and its Hamiltonian per ground metre at its start or end."""
    ac, costs, m = problem.aircraft, problem.costs, problem.mission
    k = -1 if end else 0
    jw = float(sol.costate[k])
    if sol.charge_costate.size:
        jq = float(sol.charge_costate[k])
    else:  # the paper's battery: the reserve's shadow price per joule, at the constant voltage
        jq = -sol.battery_shadow_price * ac.battery_voltage
    battery = battery_of(problem)
    v, w, q = float(sol.airspeed[k]), float(sol.weight[k]), float(sol.charge[k])
    voc, _, r, _ = battery.state(q)
    from ..aerodynamics import korn_constants
    from ..atmosphere import speed_of_sound
    from ..cost import fuel_weight_price
    from ..propulsion import fuel_weight_rate

    korn = None if ac.wave_drag is None else korn_constants(
        ac.wave_drag.sweep, ac.wave_drag.thickness_ratio, ac.wave_drag.airfoil_factor)
    sound = speed_of_sound(m.altitude) if m.altitude is not None else math.nan
    d = float(_drag(ac, korn, v, w, m.air_density, sound))
    s = fuel_weight_rate(1.0, ac.tsfc, ac.hybridization, m.gravity)
    c_w = fuel_weight_price(costs.fuel, ac.fuel_heating_value, m.gravity)
    mu = (costs.electricity + costs.battery_wear) * voc - jq
    n = float(cost_rate(costs.time, mu, (c_w - jw) * s,
                        ac.hybridization / ac.electrical_efficiency, voc, r, d, v)[0])
    return Prices(jw, jq, n / float(sol.ground_speed[k]))


@dataclass(frozen=True)
class FlightAir:
    """The air a whole flight flies through, by altitude, instead of the ISA in the mission's
    constant wind (weather from a forecast file, say).

    Attributes
    ----------
    departure, destination : callable
        ``f(altitudes)`` -> ``(density, speed_of_sound, headwind, crosswind)`` [kg/m^3, m/s,
        m/s, m/s] over the departure (the take-off hover and the climb) and the destination
        (the descent and the landing hover), for an array of altitudes [m].
    cruise : callable
        ``f(problem, altitude)`` -> the problem cruising at ``altitude`` [m] in this air (its
        mission's density, speed of sound and wind along the route); :func:`isa_mission` is
        the ISA's.
    """

    departure: Callable
    destination: Callable
    cruise: Callable


def _density(air: Callable | None, elevation: float) -> float | None:
    return None if air is None else float(np.ravel(air(np.array([elevation]))[0])[0])


def _astuple(p: Prices) -> tuple[float, float, float]:
    return (p.weight, p.charge, p.metre)


def _shifted(wind: Wind | None, offset: float, later: float = 0.0) -> Wind | None:
    """The wind of a route that starts ``offset`` [m] further on (and, for a wind that changes
    in time, ``later`` [s] after the flight's start)."""
    if wind is not None and wind.timed:
        assert isinstance(wind, TimedWind)
        return wind.shifted(offset, later) if offset or later else wind
    if wind is None or len(wind.distance) == 1 or offset == 0.0:
        return wind
    return Wind(wind.distance - offset, wind.headwind, wind.crosswind,
                tuple(b - offset for b in wind.breaks if b > offset))


def _wind_at(wind: Wind | None, x: float, t: float = 0.0):
    """``(headwind, crosswind)`` at ``x`` [m] (and ``t`` [s] after the start, for a wind that
    changes in time)."""
    return (0.0, 0.0) if wind is None else wind.scalar(x, t)


def solve_flight(problem: CruiseProblem, plan: FlightPlan, *, guess=None,
                 air: FlightAir | None = None, **options) -> FlightSolution:
    """The minimum-DOC whole flight of ``problem`` (its mission's distance is the ground
    distance and its altitude the cruise altitude; its reserves are what must remain at
    landing) with the ends and hover of ``plan``.

    ``options`` go to :func:`~docopt_cli.cruise.solve_cruise`; ``guess``, the ground
    distances ``(climb, descent)`` [m] of a similar flight, starts the fixed point there;
    ``air``, the air by altitude over the departure and destination (the cruise's is
    ``problem``'s mission: see :attr:`FlightAir.cruise`). Infeasible flights are results
    (``success`` False, with a message), not exceptions.
    """
    ac, m = problem.aircraft, problem.mission
    hc = m.altitude
    if hc is None:
        raise ValueError("a whole flight needs the cruise altitude")
    hover = plan.hover if ac.vtol is not None else None
    rise = hover.height if hover is not None else 0.0
    h_a, h_b = plan.departure_elevation + rise, plan.destination_elevation + rise
    up, down = (None, None) if air is None else (air.departure, air.destination)
    if hc < max(h_a, h_b):
        raise ValueError(f"the cruise altitude ({hc:g} m) is below the departure or "
                         "destination (with the hover height)")
    if ac.ceiling is not None and hc > ac.ceiling:
        raise ValueError(f"the cruise altitude ({hc:g} m) is above the aircraft's ceiling "
                         f"({ac.ceiling:g} m)")
    x_total = m.distance
    w0, q0 = m.initial_weight, m.initial_charge
    phases_before: list[Phase] = []
    try:
        if hover is not None:
            phases_before.append(hover_phase(
                problem, "hover_takeoff", plan.departure_elevation, hover.takeoff, rise, w0, q0,
                _density(up, plan.departure_elevation)))
    except PhaseInfeasible as exc:
        return _infeasible(exc)
    w1 = phases_before[-1].weight[-1] if phases_before else w0
    q1 = phases_before[-1].charge[-1] if phases_before else q0
    if q1 < m.reserve_charge:
        status, msg = status_message("hover_battery_short",
                                     drawn_ah=(q0 - q1) / 3600.0,
                                     left_ah=(q0 - m.reserve_charge) / 3600.0)
        return _empty_flight(status, msg, hc)

    def cruise_of(distance, w, q, reserve, fuel_reserve, offset, later):
        mission = dataclasses.replace(m, distance=distance, initial_weight=float(w),
                                      initial_charge=float(q), reserve_charge=reserve,
                                      fuel_reserve=fuel_reserve, depth_from=q0,
                                      wind=_shifted(m.wind, offset, later))
        return dataclasses.replace(problem, mission=mission)

    # the time the cruise starts, after the take-off hover and the climb [s]
    t_hover = sum(p.duration for p in phases_before)

    climb = descent = landing = None
    x1 = x3 = 0.0
    g1, g3 = guess if guess is not None else (0.0, 0.0)
    if not 0.0 <= g1 + g3 < 0.9 * x_total:
        g1 = g3 = 0.0
    cruise_problem = cruise_of(x_total - g1 - g3, w1, q1, m.reserve_charge, m.fuel_reserve, g1,
                               t_hover)
    sol = solve_cruise(cruise_problem, **options)

    def round_cruise(prob, last):
        """An intermediate round's cruise: only its ends are read (the phases' prices and
        states), so two profile points, at the last round's RK4 steps; a failure is solved
        again as the final round would, so that its verdict is the final one's."""
        quick = {**options, "points": 2}
        if options.get("steps") is None and last.steps:
            quick["steps"] = last.steps
        out = solve_cruise(prob, **quick)
        return out if out.has_profile else solve_cruise(prob, **options)
    rounds = 0
    used = None  # the prices the phases are flown at: relaxed toward the cruise's
    omega, last_step = 1.0, None
    drawn = (0.0, 0.0)
    moved = 0.0
    for rounds in range(1, ROUNDS + 1):
        if not sol.has_profile:
            break
        new = np.array([*_astuple(_prices(cruise_problem, sol, False)),
                        *_astuple(_prices(cruise_problem, sol, True))])
        if used is None:
            used = new
        else:
            # Aitken's dynamic relaxation: where a binding reserve couples the climb's charge
            # to the cruise's shadow price, the plain iteration oscillates (a factor of about
            # -0.6 a round); the relaxation converges in a few rounds
            step = new - used
            if last_step is not None:
                diff = step - last_step
                denom = float(diff @ diff)
                if denom > 0.0:
                    omega = min(max(-omega * float(last_step @ diff) / denom, 0.05), 1.5)
            last_step = step
            used = used + omega * step
        start, end = Prices(*used[:3]), Prices(*used[3:])
        try:
            climb = vertical_phase(problem, "climb", h_a, hc, w1, q1, start,
                                   plan.min_vertical_rate, _wind_at(m.wind, 0.5 * x1, t_hover),
                                   warm=climb, air=up, settle=False) \
                if hc > h_a else None
            # (the descent's wind at the time the last round's cruise ended)
            t_top = t_hover + (climb.duration if climb else 0.0)
            descent = vertical_phase(problem, "descent", hc, h_b, float(sol.weight[-1]),
                                     float(sol.charge[-1]), end, plan.min_vertical_rate,
                                     _wind_at(m.wind, x_total - 0.5 * x3,
                                              t_top + float(sol.time[-1])),
                                     warm=descent, air=down,
                                     settle=False) \
                if hc > h_b else None
            w_d = descent.weight[-1] if descent else sol.weight[-1]
            q_d = descent.charge[-1] if descent else sol.charge[-1]
            landing = hover_phase(
                problem, "hover_landing", plan.destination_elevation, hover.landing, 0.0,
                float(w_d), float(q_d), _density(down,
                                                 plan.destination_elevation)) \
                if hover is not None else None
        except PhaseInfeasible as exc:
            return _infeasible(exc)
        new_x1 = climb.ground_distance if climb else 0.0
        new_x3 = descent.ground_distance if descent else 0.0
        after = [p for p in (descent, landing) if p is not None]
        need_q = sum(p.charge_drawn for p in after)
        need_fuel = sum(p.fuel_weight for p in after) / m.gravity
        length = x_total - new_x1 - new_x3
        if length <= 0.0:  # no room to cruise: the climb and descent meet at the top
            return _without_cruise(problem, plan, phases_before, (h_a, hc, h_b), (w1, q1),
                                   start, end, hover, rounds, air)
        w2 = climb.weight[-1] if climb else w1
        q2 = climb.charge[-1] if climb else q1
        reserve = m.reserve_charge + need_q
        if reserve > q2:
            status, msg = status_message(
                "flight_battery_short", need_ah=(reserve - q2) / 3600.0, altitude=hc)
            return _empty_flight(status, msg, hc)
        # converged when the phases' distances, charges and fuel stop changing
        now = (q1 - q2 + need_q, w1 - w2 + need_fuel * m.gravity)
        moved = abs(new_x1 - x1) + abs(new_x3 - x3)
        converged = moved <= ROUND_RTOL * x_total and \
            abs(now[0] - drawn[0]) <= ROUND_RTOL * q0 + 1e-9 and \
            abs(now[1] - drawn[1]) <= ROUND_RTOL * w0
        x1, x3, drawn = new_x1, new_x3, now
        cruise_problem = cruise_of(length, w2, q2, reserve, m.fuel_reserve + need_fuel, x1,
                                   t_top)
        # the round after the phases settle is the last: its cruise is the one reported
        sol = solve_cruise(cruise_problem, **options) if converged else \
            round_cruise(cruise_problem, sol)
        if converged:
            break
    else:  # never settled: no verdict rather than a wrong one
        if sol.has_profile:
            status, msg = status_message("phases_unsettled", rounds=ROUNDS, altitude=hc,
                                         moved=abs(moved))
            return _empty_flight(status, msg, hc)
    if not sol.has_profile:
        return _from_cruise_failure(sol, hc)
    phases = [p for p in (*phases_before, climb) if p is not None], \
        [p for p in (descent, landing) if p is not None]
    return _compose(problem, sol, phases, x1, hc, rounds)


def _without_cruise(problem: CruiseProblem, plan: FlightPlan, before: list, heights, state,
                    start: Prices, end: Prices, hover, rounds: int,
                    air: FlightAir | None = None) -> FlightSolution:
    """The flight whose climb and descent meet at the cruise altitude with no cruise between:
    the price of a ground metre is no longer the cruise's but what makes the two phases cover
    the route exactly (the multiplier of the distance constraint); the ground they cover rises
    with it, so Illinois finds it. The weight and charge prices are the last cruise's."""
    m = problem.mission
    h_a, hc, h_b = heights
    w1, q1 = state
    up, down = (None, None) if air is None else (air.departure, air.destination)
    x_total = m.distance
    cache: dict[float, tuple] = {}
    t_hover = sum(p.duration for p in before)  # when the climb starts [s]

    def phases_at(metre: float):
        if metre not in cache:
            # the phases at the nearest price flown so far start the searches (a warm start
            # that falls back on the whole grid where the optimum moved too far)
            near = cache[min(cache, key=lambda g: abs(g - metre))] if cache else (0.0, None, None)
            climb = vertical_phase(problem, "climb", h_a, hc, w1, q1,
                                   Prices(start.weight, start.charge, metre),
                                   plan.min_vertical_rate, _wind_at(m.wind, 0.0, t_hover),
                                   warm=near[1], air=up) \
                if hc > h_a else None
            w2 = float(climb.weight[-1]) if climb else w1
            q2 = float(climb.charge[-1]) if climb else q1
            descent = vertical_phase(problem, "descent", hc, h_b, w2, q2,
                                     Prices(end.weight, end.charge, metre),
                                     plan.min_vertical_rate,
                                     _wind_at(m.wind, x_total,
                                              t_hover + (climb.duration if climb else 0.0)),
                                     warm=near[2], air=down) \
                if hc > h_b else None
            covered = sum(p.ground_distance for p in (climb, descent) if p is not None)
            cache[metre] = (covered - x_total, climb, descent)
        return cache[metre]

    try:
        b = start.metre
        fb = phases_at(b)[0]
        a, fa = b, fb
        step = max(abs(b), 1e-12)
        for _ in range(40):  # a price low enough to make the phases fit
            a = a - step
            step *= 2.0
            last, fa = fa, phases_at(a)[0]
            if fa <= 0.0 or abs(last - fa) <= ROUND_RTOL * x_total:
                break  # they fit, or they are as steep as the limits allow
        if fa > 0.0:
            covered = fa + x_total
            status, msg = status_message("flight_too_short", climb_km=km(covered),
                                         descent_km=0.0, route_km=km(x_total), altitude=hc)
            return _empty_flight(status, msg.replace("(0.0 km)", "(with it)"), hc)
        found = illinois(lambda g: phases_at(g)[0], a, fa, b, fb, ROUND_RTOL * x_total, 0.0)
        assert found is not None  # phases_at never fails but by raising
        _, climb, descent = phases_at(found[0])
        top = climb if climb is not None else None
        w_d = float(descent.weight[-1]) if descent else float(top.weight[-1]) if top else w1
        q_d = float(descent.charge[-1]) if descent else float(top.charge[-1]) if top else q1
        landing = hover_phase(problem, "hover_landing", plan.destination_elevation,
                              hover.landing, 0.0, w_d, q_d,
                              _density(down, plan.destination_elevation)) \
            if hover is not None else None
    except PhaseInfeasible as exc:
        return _infeasible(exc)
    q_land = float(landing.charge[-1]) if landing else q_d
    if q_land < m.reserve_charge - 1e-9 * battery_of(problem).charge_capacity:
        status, msg = status_message("flight_battery_short", altitude=hc,
                                     need_ah=(m.reserve_charge - q_land) / 3600.0)
        return _empty_flight(status, msg + " (with no room to cruise, the reserve is not "
                             "traded against the climb's airspeed)", hc)
    # a cruise of no length at the top, so that the flight composes as every other
    x_top = climb.ground_distance if climb else 0.0
    w_top = float(climb.weight[-1]) if climb else w1
    q_top = float(climb.charge[-1]) if climb else q1
    v_top = float(climb.airspeed[-1]) if climb else float(descent.airspeed[0])
    two = np.zeros(2)
    status, message = status_message("no_cruise", altitude=hc)
    pad = (lambda x: np.full(2, x))  # noqa: E731
    cruise = CruiseSolution(
        status, message, two.copy(), two.copy(), pad(v_top), pad(w_top), pad(q_top),
        pad(start.weight), two.copy(), two.copy(), two.copy(),
        active_limit=np.full(2, "", dtype=object), gravity=m.gravity,
        ground_speed=pad(v_top), headwind=two.copy(), crosswind=two.copy(),
        doc_battery_wear=_woehler_rows(problem, pad(q_top))
        if not problem.costs.is_paper_model else np.empty(0),
        charge_costate=pad(start.charge) if not problem.aircraft.is_paper_model or
        not problem.costs.is_paper_model else np.empty(0))
    after = [p for p in (descent, landing) if p is not None]
    return _compose(problem, cruise, ([p for p in (*before, climb) if p is not None], after),
                    x_top, hc, rounds)


def _infeasible(exc: PhaseInfeasible) -> FlightSolution:
    status, msg = status_message("phase_infeasible", phase=exc.phase.replace("_", " "),
                                 altitude=exc.altitude, why=exc.reason)
    return _empty_flight(status, msg, math.nan)


def _empty_flight(status: Status, message: str, altitude: float) -> FlightSolution:
    e = np.empty(0)
    return FlightSolution(status, message, e, e, e, e, e, e, e, e, e, cruise_altitude=altitude)


def _from_cruise_failure(sol: CruiseSolution, altitude: float) -> FlightSolution:
    fields = {f.name: getattr(sol, f.name) for f in dataclasses.fields(CruiseSolution)}
    return FlightSolution(**fields, cruise_altitude=altitude, cruise=sol)


def _summary(name: str, time, distance, energy, fuel_weight, doc, g) -> dict:
    return {"name": name, "time_s": float(time), "distance_m": float(distance),
            "energy_kwh": float(energy) / 3.6e6, "fuel_kg": float(fuel_weight) / g,
            "doc_usd": float(doc)}


def _compose(problem: CruiseProblem, cruise: CruiseSolution, phases, x1: float, hc: float,
             rounds: int) -> FlightSolution:
    """One solution over the phases before the cruise, the cruise and those after it."""
    before, after = phases
    g = problem.mission.gravity
    m = problem.mission
    battery = battery_of(problem)
    cap = battery.charge_capacity
    wear_priced = cruise.doc_battery_wear.size > 0
    has_battery = cruise.current.size > 0
    rows: dict[str, list] = {k: [] for k in (
        "distance", "time", "airspeed", "weight", "charge", "costate", "doc_time",
        "doc_electricity", "doc_fuel", "doc_wear", "limit", "ground", "head", "cross",
        "current", "voltage", "soc", "loss", "wave", "jq", "altitude", "vz", "phase")}
    summaries = []
    offset = dict(distance=0.0, time=0.0, doc_time=0.0, doc_electricity=0.0, doc_fuel=0.0,
                  doc_wear=0.0)

    def add_phase(p: Phase, price_w, price_q, wind):
        n = len(p.altitude)
        # controls at the edges: the layers' values, interpolated in altitude between the
        # layers' midpoints (held beyond them)
        if len(p.airspeed) > 1:
            mid = 0.5 * (p.altitude[1:] + p.altitude[:-1])
            order = np.argsort(mid)
            at = lambda x: np.interp(p.altitude, mid[order], x[order])  # noqa: E731
        else:
            at = lambda x: np.full(n, x[0])  # noqa: E731
        layer = np.minimum(np.arange(n), len(p.limit) - 1)
        hw, cw = (at(p.headwind), at(p.crosswind)) if p.headwind.size else wind
        v, vz = at(p.airspeed), at(p.vertical_speed)
        hover = p.name.startswith("hover")
        rows["distance"].append(offset["distance"] + p.distance)
        rows["time"].append(offset["time"] + p.time)
        rows["airspeed"].append(np.zeros(n) if hover else v)
        rows["weight"].append(p.weight)
        rows["charge"].append(p.charge)
        rows["costate"].append(np.full(n, price_w))
        rows["jq"].append(np.full(n, price_q))
        for k, arr in (("doc_time", p.doc_time), ("doc_electricity", p.doc_electricity),
                       ("doc_fuel", p.doc_fuel), ("doc_wear", p.doc_wear)):
            rows[k].append(offset[k] + arr)
        rows["limit"].append(np.array([p.limit[i] for i in layer], dtype=object))
        horizontal = np.sqrt(np.maximum(v * v - vz * vz, 0.0))
        ground = np.zeros(n) if hover else \
            np.sqrt(np.maximum(horizontal ** 2 - cw ** 2, 0.0)) - hw
        rows["ground"].append(ground)
        rows["head"].append(np.broadcast_to(hw, (n,)).astype(float))
        rows["cross"].append(np.broadcast_to(cw, (n,)).astype(float))
        # the current at each row between the layers'; the circuit at the row's own charge
        # (the layers' open-circuit voltage and resistance are at their middles' charges)
        cur = at(p.current)
        states = [battery.state(float(q)) for q in p.charge]
        voc = np.array([st[0] for st in states])
        r = np.array([st[2] for st in states])
        rows["current"].append(cur)
        rows["voltage"].append(voc - cur * r)
        rows["soc"].append(p.charge / cap)
        rows["loss"].append(cur * cur * r)
        rows["wave"].append(np.full(n, math.nan))
        rows["altitude"].append(p.altitude)
        rows["vz"].append(vz)
        rows["phase"].append(np.full(n, p.name, dtype=object))
        summaries.append(_summary(p.name, p.time[-1], p.distance[-1], p.energy[-1],
                                  p.weight[0] - p.weight[-1], p.doc[-1], g))
        for k in offset:
            offset[k] = rows[k][-1][-1] if k != "distance" else offset[k] + p.distance[-1]
            if k == "time":
                offset[k] = float(rows["time"][-1][-1])

    def wind_at(x, p: Phase):  # at the phase's middle in time
        return _wind_at(m.wind, x, offset["time"] + 0.5 * p.duration)

    start_w, start_q = float(cruise.costate[0]), _jq(cruise, problem, 0)
    for p in before:
        add_phase(p, start_w, start_q, wind_at(0.5 * x1, p))
    # the cruise
    n = cruise.distance.size
    rows["distance"].append(offset["distance"] + cruise.distance)
    rows["time"].append(offset["time"] + cruise.time)
    rows["airspeed"].append(cruise.airspeed)
    rows["weight"].append(cruise.weight)
    rows["charge"].append(cruise.charge)
    rows["costate"].append(cruise.costate)
    rows["jq"].append(cruise.charge_costate if cruise.charge_costate.size else
                      np.full(n, _jq(cruise, problem, 0)))
    wear = cruise.doc_battery_wear if wear_priced else np.zeros(n)
    # the cruise's wear is its throughput plus the Woehler wear of the depth since the
    # flight's first charge (depth_from): its throughput continues the phases'; the Woehler
    # wear of every row is added below
    throughput = wear - _woehler_rows(problem, cruise.charge) if wear_priced else wear
    wear_offset = offset["doc_wear"]
    for k, arr in (("doc_time", cruise.doc_time), ("doc_electricity", cruise.doc_electricity),
                   ("doc_fuel", cruise.doc_fuel)):
        rows[k].append(offset[k] + arr)
    rows["doc_wear"].append(wear_offset + throughput)
    rows["limit"].append(cruise.active_limit if cruise.active_limit.size else
                         np.full(n, "", dtype=object))
    rows["ground"].append(cruise.ground_speed)
    rows["head"].append(cruise.headwind)
    rows["cross"].append(cruise.crosswind)
    if has_battery:
        rows["current"].append(cruise.current)
        rows["voltage"].append(cruise.terminal_voltage)
        rows["soc"].append(cruise.state_of_charge)
        rows["loss"].append(cruise.battery_loss)
    else:
        for k in ("current", "voltage", "soc", "loss"):
            rows[k].append(np.full(n, math.nan))
    rows["wave"].append(cruise.wave_drag if cruise.wave_drag.size else np.full(n, math.nan))
    rows["altitude"].append(np.full(n, hc))
    rows["vz"].append(np.zeros(n))
    rows["phase"].append(np.full(n, "cruise", dtype=object))
    summaries.append(_summary("cruise", cruise.flight_time, cruise.distance[-1],
                              _energy(cruise, problem), cruise.weight[0] - cruise.weight[-1],
                              cruise.doc_usd - (float(wear[0]) if wear_priced else 0.0), g))
    if wear_priced:  # the cruise's summary: its throughput and its part of the Woehler wear
        summaries[-1]["doc_usd"] = float(cruise.doc_time[-1] + cruise.doc_electricity[-1] +
                                         cruise.doc_fuel[-1] + throughput[-1] - throughput[0]
                                         + _woehler_rows(problem, cruise.charge[[0, -1]]) @
                                         np.array([-1.0, 1.0]))
    offset["distance"] += float(cruise.distance[-1])
    for k in ("time", "doc_time", "doc_electricity", "doc_fuel", "doc_wear"):
        offset[k] = float(rows[k][-1][-1])
    end_w, end_q = float(cruise.costate[-1]), _jq(cruise, problem, -1)
    for p in after:
        add_phase(p, end_w, end_q, wind_at(m.distance - 0.5 * p.ground_distance, p))
    cat = {k: np.concatenate(v) for k, v in rows.items()}
    if wear_priced and problem.costs.woehler is not None:
        # the Woehler wear of the depth of discharge at every row, and each phase's part of it
        cat["doc_wear"] = cat["doc_wear"] + _woehler_rows(problem, cat["charge"])
        for summary, p in zip(summaries, [*before, None, *after]):
            if p is not None:
                summary["doc_usd"] += float(_woehler_rows(problem, p.charge[[0, -1]]) @
                                            np.array([-1.0, 1.0]))
    battery_cols = has_battery or not battery.is_ideal
    empty = np.empty(0)
    fields = {f.name: getattr(cruise, f.name) for f in dataclasses.fields(CruiseSolution)}
    fields.update(
        distance=cat["distance"], time=cat["time"], airspeed=cat["airspeed"],
        weight=cat["weight"], charge=cat["charge"], costate=cat["costate"],
        doc_time=cat["doc_time"], doc_electricity=cat["doc_electricity"],
        doc_fuel=cat["doc_fuel"],
        doc_battery_wear=cat["doc_wear"] if wear_priced else empty,
        active_limit=cat["limit"], ground_speed=cat["ground"], headwind=cat["head"],
        crosswind=cat["cross"],
        current=cat["current"] if battery_cols and has_battery else empty,
        terminal_voltage=cat["voltage"] if battery_cols and has_battery else empty,
        state_of_charge=cat["soc"] if battery_cols and has_battery else empty,
        battery_loss=cat["loss"] if battery_cols and has_battery else empty,
        wave_drag=cat["wave"] if cruise.wave_drag.size else empty,
        charge_costate=cat["jq"] if cruise.charge_costate.size else empty,
        battery_wear_cycle=_cycle(problem, float(cat["charge"][-1])),
        battery_loss_energy=cruise.battery_loss_energy + sum(
            float(np.sum(p.current * p.current * p.resistance * np.diff(p.time)))
            for p in (*before, *after)))
    return FlightSolution(**fields, altitude=cat["altitude"], vertical_speed=cat["vz"],
                          phase=cat["phase"], phases=tuple(summaries), cruise_altitude=hc,
                          cruise=cruise, rounds=rounds)


def _woehler_rows(problem: CruiseProblem, charge) -> np.ndarray:
    """The Woehler wear of the depth of discharge from the flight's first charge [USD]."""
    wo = problem.costs.woehler
    charge = np.atleast_1d(np.asarray(charge, dtype=float))
    if wo is None:
        return np.zeros(charge.shape)
    from ..cost import woehler_wear

    depth = (problem.mission.initial_charge - charge) / battery_of(problem).charge_capacity
    return np.array([woehler_wear(d, wo.pack_price, wo.cycle_life, wo.at_depth,
                                  wo.exponent)[0] for d in depth])


def _cycle(problem: CruiseProblem, final_charge: float) -> float:
    """The Woehler wear of the whole flight's depth of discharge [USD]."""
    return float(_woehler_rows(problem, final_charge)[0])


def _jq(sol: CruiseSolution, problem: CruiseProblem, k: int) -> float:
    if sol.charge_costate.size:
        return float(sol.charge_costate[k])
    return -sol.battery_shadow_price * problem.aircraft.battery_voltage


def _energy(sol: CruiseSolution, problem: CruiseProblem) -> float:
    """Chemical energy the cruise drew [J]."""
    if problem.costs.electricity > 0:
        return float(sol.doc_electricity[-1]) / problem.costs.electricity
    battery = battery_of(problem)
    if battery.open_circuit_voltage.is_constant:
        return battery.open_circuit_voltage.values[0] * sol.charge_used
    # the integral of V_oc over the charge drawn
    qs = np.linspace(float(sol.charge[-1]), float(sol.charge[0]), 65)
    return float(np.trapezoid([battery.state(q)[0] for q in qs], qs))


#: The status of a candidate cruise altitude above the aircraft's ceiling, in the table of
#: :func:`choose_altitude` (not flown, so not a solve's :class:`Status`).
ABOVE_CEILING = "above_ceiling"
#: The status of a candidate below the departure or the destination (with the hover height):
#: no climb reaches it from one end or no descent from it reaches the other; not flown.
BELOW_ENDS = "below_ends"
#: The candidates' statuses that mean "not flown".
NOT_FLOWN = (ABOVE_CEILING, BELOW_ENDS)


def isa_mission(problem: CruiseProblem, altitude: float) -> CruiseProblem:
    """``problem`` cruising at ``altitude`` [m] in the ISA."""
    mission = dataclasses.replace(problem.mission, altitude=altitude,
                                  air_density=float(air_density(altitude)))
    return dataclasses.replace(problem, mission=mission)


def choose_altitude(problem: CruiseProblem, plan: FlightPlan, candidates, *,
                    air: FlightAir | None = None, **options) -> FlightSolution:
    """The whole flight at each candidate cruise altitude [m], and the cheapest of them (with
    the table of all in ``altitudes``), in the ISA or in ``air``. None of them feasible: the
    lowest's failure, with the table."""
    table, best, first = [], None, None
    guess, last_h = None, None
    ceiling = problem.aircraft.ceiling
    hover = plan.hover if problem.aircraft.vtol is not None else None
    floor = max(plan.departure_elevation, plan.destination_elevation) + \
        (hover.height if hover is not None else 0.0)
    for h in candidates:
        if ceiling is not None and float(h) > ceiling:
            table.append({"altitude_m": float(h), "doc_usd": None, "status": ABOVE_CEILING,
                          "message": f"above the aircraft's ceiling ({ceiling:,.0f} m): not "
                                     "flown"})
            continue
        if float(h) < floor:
            table.append({"altitude_m": float(h), "doc_usd": None, "status": BELOW_ENDS,
                          "message": f"below the departure or destination ({floor:,.0f} m "
                                     "with the hover height): not flown"})
            continue
        if guess is not None and last_h:  # the last candidate's phases, scaled by the height
            rise = (float(h) - plan.departure_elevation) / max(last_h - plan.departure_elevation,
                                                              1.0)
            fall = (float(h) - plan.destination_elevation) / \
                max(last_h - plan.destination_elevation, 1.0)
            guess = (guess[0] * rise, guess[1] * fall)
        at = isa_mission if air is None else air.cruise
        sol = solve_flight(at(problem, float(h)), plan, guess=guess, air=air, **options)
        if sol.success and sol.phases:
            names = {p["name"]: p["distance_m"] for p in sol.phases}
            guess, last_h = (names.get("climb", 0.0), names.get("descent", 0.0)), float(h)
        first = first or sol
        table.append({"altitude_m": float(h),
                      "doc_usd": sol.doc_usd if sol.success else None,
                      "status": str(sol.status), "message": sol.message})
        if sol.success and (best is None or sol.doc_usd < best.doc_usd):
            best = sol
    chosen = best if best is not None else first
    if chosen is None:
        raise ValueError("every candidate cruise altitude is above the aircraft's ceiling or "
                         "below the departure or destination")
    return dataclasses.replace(chosen, altitudes=tuple(table))
