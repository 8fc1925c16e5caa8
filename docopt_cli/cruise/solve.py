"""Shooting on the initial costate, shadow prices of the battery reserve and the fuel floor,
and :func:`solve_cruise` (paper Theorem 1).

The costate obeys paper eq. (12) and ends at zero; a shooting method on ``J_W(0)`` finds it.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from ..checks import boolean, check_problem, integer, number
from ..model import CruiseProblem
from .costate import _rates
from .envelope import EnvelopeEmpty, FlightEnvelope, clip, constrained_optimum
from .integrate import NoHeadway, WeightExhausted, _first_crossing, _hermite, _integrate
from .optimality import (
    NoOptimum,
    _constants,
    ground_speed,
    min_airspeed_for_headway,
    optimal_airspeeds,
    quintic_terms,
    wind_conditions,
)
from .solution import CruiseSolution, _empty_solution, ah, km, status_message

#: Largest number of RK4 steps of the automatic step doubling.
MAX_STEPS = 4096
#: First number of RK4 steps of the automatic step doubling.
FIRST_STEPS = 16
#: The reserve and the fuel floor are met to this fraction of the battery's charge capacity and
#: of the initial weight.
RESERVE_RTOL = 1e-10
#: Airspeeds between which the first root's cold start is kept [m/s].
COLD_START_RANGE = (1.0, 1000.0)
#: RK4 steps of the most frugal profile (a feasibility check, not a result).
FRUGAL_STEPS = 64
#: A battery reserve counts as out of reach, before any search for its shadow price, when even
#: the most frugal profile misses it by more than this fraction of the charge it draws.
FRUGAL_MARGIN = 0.02
#: Relative gap at which the search for a shadow price stops short of the price beyond which
#: the optimum no longer exists.
FRONTIER_RTOL = 1e-6
#: Relative width at which the shooting bracket counts as closed.
BRACKET_RTOL = 1e-15


def _counted(exc: NoOptimum, iterations: int) -> NoOptimum:
    """``exc`` carrying the number of shooting iterations spent before it (for the report)."""
    exc.iterations = iterations  # type: ignore[attr-defined]
    return exc


def _shoot(terminal, upper_limit, tol, maxiter, guess=None, limit_defined=False):
    """Find ``x < upper_limit`` with ``terminal(x) = 0``: a secant method kept inside a shrinking
    bracket (bisection when a step leaves it, expansion while one side is open).

    ``terminal`` is increasing in ``x`` (a larger initial costate ends larger) and raises
    ``NoOptimum`` where ``x`` is too large for the quintic to have a root. Returns
    ``(x, iterations, |residual|)``; ``x`` is None when ``maxiter`` is reached, and
    ``NoOptimum`` is raised when the root would lie at or beyond ``upper_limit``.

    ``limit_defined``: ``terminal(upper_limit)`` can be evaluated (the pointwise optimum still
    exists at ``J_W = c_w`` when battery energy is priced). The first time a step would leave
    the bracket toward the upper limit, which nothing has evaluated yet, the limit is tried
    before any bisection: a terminal costate still negative there puts the root beyond it (no
    optimum, in one evaluation instead of the ~50 halvings that bisection toward the limit
    needs to close the bracket), a positive one closes the bracket on the limit, and a limit
    that cannot be flown (an empty envelope, the weight burnt, an overflow) leaves the
    bisection toward it as it was.
    """
    xp, fp = 0.0, terminal(0.0)
    iterations = 1
    if abs(fp) <= tol:
        return 0.0, iterations, abs(fp)
    if fp < 0:
        lo, hi = 0.0, upper_limit
        x = guess if guess is not None and 0 < guess < upper_limit else \
            min(-fp, 0.5 * upper_limit)
    else:  # a negative terminal costate (a fuel reserve) needs a negative start
        lo, hi = -math.inf, 0.0
        x = guess if guess is not None and guess < 0 else -fp
    # Whether the upper limit may still be tried (only while it bounds the bracket).
    probe = limit_defined and fp < 0 and math.isfinite(upper_limit) and upper_limit > 0
    while iterations < maxiter:
        try:
            fx = terminal(x)
        except NoOptimum:
            fx = None
        except (EnvelopeEmpty, WeightExhausted, NoHeadway, ArithmeticError):
            if x != upper_limit:
                raise
            fx = None  # the limit cannot be flown: bisect toward it as without the probe
        iterations += 1
        if fx is not None and abs(fx) <= tol:
            return x, iterations, abs(fx)
        if x == upper_limit:  # the limit itself was tried
            probe = False
            if fx is not None and fx < 0:
                raise _counted(NoOptimum(x), iterations)  # short even at the limit
        if fx is None or fx > 0:
            hi = x
        else:
            lo = x
        if math.isfinite(hi) and math.isfinite(lo) and \
                hi - lo <= BRACKET_RTOL * max(abs(hi), abs(lo)):
            if hi >= upper_limit * (1.0 - 1e-9):
                raise _counted(NoOptimum(hi), iterations)
            return x, iterations, abs(fx) if fx is not None else math.inf
        if fx is None:
            x_new = 0.5 * (lo + hi) if math.isfinite(lo) else hi - 2.0 * abs(hi)
        else:
            x_new = x - fx * (x - xp) / (fx - fp) if fx != fp else x
            xp, fp = x, fx
        if not lo < x_new < hi:
            if probe and hi == upper_limit and x_new >= hi:
                x_new = upper_limit
            elif math.isfinite(lo) and math.isfinite(hi):
                x_new = 0.5 * (lo + hi)
            elif math.isfinite(lo):
                x_new = 2.0 * max(x, lo) if max(x, lo) > 0 else lo + 1.0
            else:
                x_new = hi - 2.0 * max(abs(hi), abs(x))
        x = x_new
    return None, iterations, abs(fp)


def _solve_fixed(problem: CruiseProblem, steps, points, rtol, maxiter, shadow=0.0,
                 target=0.0, use_limits=True) -> CruiseSolution:
    """One minimum-DOC solve for a given battery shadow price [USD/J] and terminal costate
    ``J_W(r_f) = target`` [USD/N], within the flight envelope when ``use_limits``."""
    k = _constants(problem, shadow)
    m = problem.mission
    if k.a == 0.0 and (k.s == 0.0 or k.c_w == 0.0):
        return _empty_solution("free_energy", steps)
    if k.s > 0.0 and k.c_w == 0.0:
        return _empty_solution("free_fuel", steps)
    if k.time_cost == 0.0 and k.cd2 == 0.0:
        return _empty_solution("infinitely_slow", steps)
    limits = FlightEnvelope(problem, k) if use_limits else None
    if limits is not None and not limits.active:
        limits = None

    w0 = m.initial_weight
    # A cold start for the first root: the minimum-drag airspeed, kept within the range of
    # airspeeds an aircraft flies (it is 0 without induced drag, and near 0 with a tiny one).
    v_md = (k.induced * w0 * w0 / k.drag_area) ** 0.25
    v0 = min(max(v_md, COLD_START_RANGE[0]), COLD_START_RANGE[1])
    # J_W(0) must stay below the fuel price unless a minimum airspeed bounds the optimum past
    # it (otherwise the cost per metre falls without bound toward zero airspeed there).
    lam_max = k.c_w if k.s > 0.0 and not (limits is not None and limits.bounded_below) \
        else math.inf
    scale = None
    iterations = 0

    auto = steps is None
    steps = FIRST_STEPS if auto else steps
    guess = None
    while True:
        def terminal(lam0, n=steps):
            end = _integrate(k, w0, lam0, m.distance, n, v0, False, limits, m.wind)[0][1]
            return end - target

        # The scale of J_W: the fuel price per newton, or (all-electric) its decrease en route.
        try:
            if scale is None:
                scale = k.c_w if k.c_w > 0 else (abs(terminal(0.0)) or 1.0)
                scale = max(scale, abs(target))
            lam0, its, residual = _shoot(terminal, lam_max, rtol * scale, maxiter, guess,
                                         k.a > 0.0)
            iterations += its
            if lam0 is None:
                return _empty_solution("shooting_failed", steps, iterations, maxiter=maxiter,
                                       residual=residual / scale)
            (w_end, lam_end), stored = _integrate(k, w0, lam0, m.distance, steps, v0, True,
                                                  limits, m.wind)
            if not auto or steps >= MAX_STEPS:
                break
            # Step-doubling error estimate of RK4: compare with half the steps.
            (w_half, lam_half), _ = _integrate(k, w0, lam0, m.distance, steps // 2, v0, False,
                                               limits, m.wind)
            error = max(abs(w_end - w_half) / w0, abs(lam_end - lam_half) / scale) / 15.0
            if error <= rtol:
                break
            factor = max(2.0, 1.5 * (error / rtol) ** 0.25)
            steps = min(MAX_STEPS, 2 ** math.ceil(math.log2(steps * factor)))
            guess = lam0
        except EnvelopeEmpty as exc:
            return _empty_solution("envelope_empty", steps, iterations, at_km=km(exc.distance),
                                   weight=exc.weight)
        except WeightExhausted as exc:
            return _empty_solution("weight_exhausted", steps, iterations,
                                   at_km=km(exc.distance), length_km=km(m.distance))
        except NoOptimum as exc:
            iterations += getattr(exc, "iterations", 0)
            if auto and steps < MAX_STEPS and k.a > 0.0 and scale is not None and \
                    _short_within_error(terminal, lam_max, steps, rtol * scale):
                steps = min(MAX_STEPS, 2 * steps)  # too close to the frontier to tell: refine
                guess = None
                continue
            return _empty_solution("weight_dearer_than_fuel", steps, iterations)
        except NoHeadway as exc:
            return _empty_solution("no_headway", steps, iterations, at_km=km(exc.distance),
                                   airspeed=exc.airspeed, headwind=exc.headwind,
                                   crosswind=exc.crosswind)
        except ArithmeticError as exc:  # overflow or a root lost far outside plausible inputs
            return _empty_solution("numerical_failure", steps, iterations,
                                   detail=type(exc).__name__)

    with np.errstate(over="ignore", invalid="ignore", divide="ignore"):
        return _profile(problem, k, limits, stored, steps, points, iterations, lam0,
                        lam_end, target, scale, shadow)


def _short_within_error(terminal, limit, steps, tol) -> bool:
    """Whether the terminal costate from ``J_W(0) = limit`` (the fuel price) falls short of
    its target by no more than its RK4 error (step doubling) and ``tol``: then a no-optimum
    verdict at ``steps`` could be the integration's error, and more steps must decide it."""
    if not math.isfinite(limit):  # no frontier (all-electric)
        return False
    try:
        end, half = terminal(limit, steps), terminal(limit, steps // 2)
    except (NoOptimum, EnvelopeEmpty, WeightExhausted, NoHeadway, ArithmeticError):
        return False
    return bool(-end <= abs(end - half) / 15.0 + tol)


def _profile(problem, k, limits, stored, steps, points, iterations, lam0, lam_end, target,
             scale, shadow) -> CruiseSolution:
    """The dense profile, diagnostics and feasibility of a converged shooting."""
    m = problem.mission
    ys, dys, vs, nodes, dys_end = stored
    r = np.linspace(0.0, m.distance, points)
    w, lam, t, dq, ct_, ce_, cf_ = _hermite(nodes, ys, dys, r, dys_end).T
    w[0], lam[0] = ys[0, 0], ys[0, 1]
    calm = m.wind is None or m.wind.is_calm
    head, cross = (np.zeros(points), np.zeros(points)) if calm else \
        m.wind.at(r, t) if m.wind.timed else m.wind.at(r)
    guess = np.interp(r, nodes, vs)
    # Past the fuel price (a lower bound holds the optimum there) the quintic's root is not the
    # optimum: those points are solved one by one in the envelope.
    past = (k.c_w - lam) * k.s < 0.0
    v = guess.copy()
    ok = ~past
    if ok.any():
        v[ok] = optimal_airspeeds(k, w[ok], lam[ok], guess[ok], None if calm else head[ok],
                                  None if calm else cross[ok])
    active = np.full(points, "", dtype=object)
    if limits is not None:
        for i in range(points):
            if past[i]:
                vi, _, name = constrained_optimum(limits, k, w[i], lam[i], guess[i], head[i],
                                                  cross[i])
                if vi is None:
                    return _empty_solution("envelope_empty", steps, iterations,
                                           at_km=km(r[i]), weight=w[i])
                v[i], active[i] = vi, name or ""
                continue
            vi, _, name = clip(limits, w[i], v[i])
            if name is not None and vi is not None and vi != v[i]:
                v[i], active[i] = vi, name
    q = m.initial_charge + dq
    if not all(np.isfinite(x).all() for x in (v, w, lam, t, q, ct_, ce_, cf_)):
        return _empty_solution("numerical_failure", steps, iterations, detail="overflow")

    vg = v if calm else ground_speed(v, head, cross)

    # Diagnostics: terminal costate, the residual of the optimality condition (the quintic in
    # still air) where no limit binds, the Hamiltonian.
    free = active == ""
    if not free.any():
        quintic_residual = 0.0
    elif calm:
        p_v, magnitude = quintic_terms(k, w[free], lam[free], v[free])
        quintic_residual = float(np.max(np.abs(p_v) / magnitude))
    else:
        f_v = wind_conditions(k, w[free], lam[free], v[free], head[free], cross[free])[0]
        scale_f = wind_conditions(k, w[free], lam[free], 2.0 * v[free], head[free],
                                  cross[free])[0]
        quintic_residual = float(np.max(np.abs(f_v) / np.abs(scale_f)))
    _, current, f, _, rt, re, rf = _rates(k, v, w, lam)
    # Distance-domain Hamiltonian of the problem solved (with the battery's shadow price):
    # constant along the route, equal to -lambda_r; the time-domain H = v (H_r - H_r(r_f)).
    h_dist = (rt + re + rf + shadow * k.voltage * current - lam * f) / vg
    h_time = vg * (h_dist - h_dist[-1])
    # The Hamiltonian is conserved only where nothing depends on the distance explicitly: a
    # wind that changes along the route makes it jump, so it is no check there.
    varying = not calm and m.wind is not None and len(m.wind.distance) > 1
    h_max = math.nan if varying else float(np.max(np.abs(h_time)))
    mean_rate = float((ct_[-1] + ce_[-1] + cf_[-1]) / t[-1])

    common = dict(distance=r, time=t, airspeed=v, weight=w, charge=q, costate=lam,
                  doc_time=ct_, doc_electricity=ce_, doc_fuel=cf_, initial_costate=lam0,
                  costate_residual=abs(lam_end - target) / scale,
                  quintic_residual=quintic_residual, hamiltonian_max=h_max,
                  hamiltonian_relative=h_max / mean_rate, iterations=iterations, steps=steps,
                  active_limit=active, battery_shadow_price=shadow, fuel_shadow_price=0.0 - target,
                  gravity=m.gravity, ground_speed=vg, headwind=head, crosswind=cross,
                  current=current, terminal_voltage=np.full(points, k.voltage),
                  state_of_charge=q / problem.aircraft.battery_charge_capacity,
                  battery_loss=np.zeros(points), wave_drag=np.zeros(points))

    # Feasibility: the battery keeps its reserve, the weight stays above its floor.
    reserve = m.reserve_charge
    # Kept to within RESERVE_RTOL of the capacity, as the shadow-price search meets it.
    depleted = _first_crossing(r, q, reserve - reserve_tolerance(problem))
    if depleted is not None:
        what = "runs flat" if reserve == 0 else \
            f"falls below its reserve of {ah(reserve):.1f} Ah"
        status, message = status_message(
            "battery_depleted", what=what, at_km=km(depleted), length_km=km(m.distance),
            need_ah=ah(m.initial_charge - q[-1]), have_ah=ah(m.initial_charge))
        return CruiseSolution(status, message, infeasible_at=depleted, **common)
    floor, floor_text = _weight_floor(problem)
    if floor is not None and k.s > 0:
        empty = _first_crossing(r, w, floor - RESERVE_RTOL * m.initial_weight)
        if empty is not None:
            status, message = status_message("fuel_exhausted", at_km=km(empty),
                                             length_km=km(m.distance), floor=floor_text)
            return CruiseSolution(status, message, infeasible_at=empty, **common)
    return CruiseSolution(*status_message("optimal"), **common)


def _weight_floor(problem: CruiseProblem):
    """The lowest admissible weight [N] and its description, or (None, None)."""
    ac, m = problem.aircraft, problem.mission
    if ac.zero_fuel_mass is not None:
        mass = ac.zero_fuel_mass + m.fuel_reserve
        text = f"the zero-fuel mass of {ac.zero_fuel_mass:.0f} kg" + \
            (f" plus the fuel reserve of {m.fuel_reserve:.0f} kg" if m.fuel_reserve else "")
        return mass * m.gravity, text
    if ac.empty_mass is not None:
        mass = ac.empty_mass + m.fuel_reserve
        return mass * m.gravity, f"the empty mass of {ac.empty_mass:.0f} kg" + \
            (f" plus the fuel reserve of {m.fuel_reserve:.0f} kg" if m.fuel_reserve else "")
    return None, None


def _root_increasing(fn, scale, tol, max_evaluations=120, maxiter=100):
    """The ``x >= 0`` where the increasing ``fn`` crosses zero, or None when it does not.

    ``fn`` returns None where it cannot be evaluated (beyond some ``x`` the optimum ceases to
    exist); the bracket grows by 4x from ``scale`` but never past the smallest such ``x``
    seen, and bisects toward it, so that a crossing just below it is still found. None when
    ``fn`` stays below zero up to where it can no longer be evaluated (to a relative
    :data:`FRONTIER_RTOL`), or levels off below zero, or after ``max_evaluations``. Then
    Illinois regula falsi inside the bracket."""
    lo, flo = 0.0, fn(0.0)
    if flo is None:
        return None
    if flo >= 0:
        return 0.0
    hi, fail = scale, math.inf
    for _ in range(max_evaluations):
        fhi = fn(hi)
        if fhi is not None and fhi >= 0:
            break
        if fhi is None:  # cannot evaluate: the frontier lies below hi
            fail = hi
        elif abs(fhi - flo) <= 1e-9 * abs(fhi) and hi > 1e3 * scale:
            return None  # the asymptote (the most frugal flight) is still short
        else:
            lo, flo = hi, fhi
        if fail < math.inf and fail - lo <= FRONTIER_RTOL * fail:
            return None
        hi = 4.0 * lo if fail == math.inf else 0.5 * (lo + fail)
    else:
        return None
    side = 0
    for _ in range(maxiter):
        x = hi - fhi * (hi - lo) / (fhi - flo) if fhi != flo else 0.5 * (lo + hi)
        if not lo < x < hi:
            x = 0.5 * (lo + hi)
        fx = fn(x)
        if fx is None:
            hi, fhi = x, abs(flo)
            continue
        if abs(fx) <= tol or hi - lo <= BRACKET_RTOL * hi:
            return x
        if fx < 0:
            lo, flo = x, fx
            if side == -1:
                fhi *= 0.5
            side = -1
        else:
            hi, fhi = x, fx
            if side == 1:
                flo *= 0.5
            side = 1
    return 0.5 * (lo + hi)


def reserve_tolerance(problem: CruiseProblem) -> float:
    """The charge [C] within which a battery reserve counts as kept: :data:`RESERVE_RTOL` of
    the battery's charge capacity."""
    return RESERVE_RTOL * problem.aircraft.battery_charge_capacity


def frugal_margin(problem: CruiseProblem, drawn: float) -> float:
    """How far [C] the most frugal profile may miss the reserve before the mission counts as
    infeasible without a search: none for an all-electric aircraft (its weight is constant, so
    the minimum-drag profile is the least charge exactly), :data:`FRUGAL_MARGIN` of the charge
    drawn for a hybrid (whose falling weight a faster profile can exploit)."""
    if problem.aircraft.hybridization >= 1.0:
        return 0.0
    return FRUGAL_MARGIN * max(drawn, 0.0)


def frugal_final_charge(problem: CruiseProblem, limits: FlightEnvelope | None,
                        steps: int = FRUGAL_STEPS) -> float:
    """The charge left [C] after flying the route at the airspeed that draws the least battery
    energy per ground metre at each weight: in still air the minimum-drag airspeed
    ``(K W^2 / A)^(1/4)``; in wind the minimum of ``D v / V`` (found by golden-section search),
    clipped to the flight envelope (both are unimodal in the airspeed).

    For an all-electric aircraft (constant weight) this is the least charge any profile can
    use. For a hybrid, whose weight falls as it burns fuel, a profile exists that keeps up to
    about the fraction of weight burnt more; :data:`FRUGAL_MARGIN` allows for that.
    """
    k = _constants(problem)
    m = problem.mission
    calm = m.wind is None or m.wind.is_calm

    timed = not calm and m.wind is not None and m.wind.timed

    def frugal_airspeed(x, w, t):
        v_md = (k.induced * w * w / k.drag_area) ** 0.25
        if calm or m.wind is None:
            return v_md, 0.0, 0.0
        hw, cw = m.wind.scalar(x, t) if timed else m.wind.at(x)
        lo = min_airspeed_for_headway(hw, cw) * (1.0 + 1e-9) + 1e-9
        hi = max(3.0 * v_md, 3.0 * lo, 1.0)

        def per_metre(v):
            d = k.drag_area * v * v + k.induced * w * w / (v * v)
            return d * v / (math.sqrt(v * v - cw * cw) - hw)

        g = 0.5 * (math.sqrt(5.0) - 1.0)
        a, b = lo, hi
        c, d_ = b - g * (b - a), a + g * (b - a)
        for _ in range(60):
            if per_metre(c) < per_metre(d_):
                b, d_ = d_, c
                c = b - g * (b - a)
            else:
                a, c = c, d_
                d_ = a + g * (b - a)
        return 0.5 * (a + b), hw, cw

    def rates(x, w, t):
        v, hw, cw = frugal_airspeed(x, w, t)
        if limits is not None:
            v, _, _ = clip(limits, w, max(v, 1e-9))
            if v is None:
                return None
        if v <= min_airspeed_for_headway(hw, cw):
            return None
        vg = math.sqrt(v * v - cw * cw) - hw
        _, current, f, *_ = _rates(k, v, w, 0.0)
        return -f / vg, -current / vg, 1.0 / vg

    h = m.distance / steps
    w, q, t = m.initial_weight, m.initial_charge, 0.0
    for j in range(steps):  # RK4 on (W, Q, t) in distance
        x = j * h
        k1 = rates(x, w, t)
        k2 = None if k1 is None else rates(x + 0.5 * h, w + 0.5 * h * k1[0], t + 0.5 * h * k1[2])
        k3 = None if k2 is None else rates(x + 0.5 * h, w + 0.5 * h * k2[0], t + 0.5 * h * k2[2])
        k4 = None if k3 is None else rates(x + h, w + h * k3[0], t + h * k3[2])
        if k1 is None or k2 is None or k3 is None or k4 is None or w <= 0:
            return -math.inf
        w += h / 6.0 * (k1[0] + 2 * (k2[0] + k3[0]) + k4[0])
        q += h / 6.0 * (k1[1] + 2 * (k2[1] + k3[1]) + k4[1])
        t += h / 6.0 * (k1[2] + 2 * (k2[2] + k3[2]) + k4[2])
    return q


def solve_cruise(problem: CruiseProblem, *, steps: int | None = None, points: int = 301,
                 rtol: float = 1e-12, maxiter: int = 50, limits: bool = True) -> CruiseSolution:
    """Minimum-DOC airspeed profile over the mission's distance (paper Theorem 1).

    The weight costate ``J_W(0)`` is found by a safeguarded secant method so that ``J_W`` ends
    at its terminal value; each trial integrates the state and costate equations with a
    fixed-step RK4 in distance, solving the quintic at every stage by a Newton iteration
    warm-started at the previous airspeed.

    Limits (when the aircraft has any): the pointwise optimum is the unconstrained root clipped
    to the admissible airspeeds (stall with its margin, maximum airspeed or Mach, both roots of
    the power limit); where a weight-dependent bound binds, the costate equation gains the term
    ``-dH/dv dv_bound/dW``. A battery reserve that the optimum would breach adds a constant
    shadow price of battery energy to the electricity price, found so that the reserve is met
    exactly; a fuel floor (zero-fuel or empty mass plus the fuel reserve) sets the terminal
    costate to minus the fuel's shadow price, found so that the floor is met exactly.

    Parameters
    ----------
    problem : CruiseProblem
        Aircraft, costs and mission.
    steps : int, optional
        RK4 steps along the route. By default they are chosen by step doubling, from 16 up,
        until the estimated error in weight and costate is below ``rtol``.
    points : int
        Number of samples in the returned profile (cubic Hermite dense output).
    rtol : float
        Tolerance on the terminal costate, relative to the fuel price per newton, and on the
        integration error (automatic steps).
    maxiter : int
        Largest number of shooting iterations.
    limits : bool
        Respect the aircraft's airspeed and power limits (False: the paper's unconstrained
        optimum).

    Returns
    -------
    CruiseSolution
        Profile, totals, diagnostics; ``success`` is False for an infeasible mission.

    Raises
    ------
    TypeError, ValueError
        For an argument of the wrong type or out of bounds (naming it, e.g.
        ``problem.aircraft.wing_area``): :mod:`docopt_cli.checks`.
    """
    check_problem(problem)
    if steps is not None:
        integer(steps, "steps", ge=2)
    integer(points, "points", ge=2)
    number(rtol, "rtol", gt=0, lt=1)
    integer(maxiter, "maxiter", ge=1)
    boolean(limits, "limits")
    m, ac = problem.mission, problem.aircraft
    if not (ac.is_paper_model and problem.costs.is_paper_model):
        from .general import solve_general  # a battery model, wear or wave drag

        return solve_general(problem, steps=steps, points=points, rtol=rtol, maxiter=maxiter,
                             limits=limits)

    def run(shadow=0.0, target=0.0):
        return _solve_fixed(problem, steps, points, rtol, maxiter, shadow, target, limits)

    base = run()
    if not base.has_profile:
        return base
    floor, floor_text = _weight_floor(problem)
    s_fuel = ac.tsfc * (1.0 - ac.hybridization) > 0
    charge_tol = RESERVE_RTOL * ac.battery_charge_capacity
    weight_tol = RESERVE_RTOL * m.initial_weight
    c_w = _constants(problem).c_w

    def fuel_fix(shadow):
        """Solve at a battery shadow price, raising the fuel's shadow price if the weight
        floor needs it. None when the inner solve fails."""
        sol = base if shadow == 0.0 else run(shadow)  # run(0.0) is the base solve
        if not sol.has_profile:
            return None
        if floor is None or not s_fuel or sol.weight[-1] >= floor - weight_tol:
            return sol
        cache = {}

        def excess(mu):
            r = run(shadow, -mu)
            cache[mu] = r
            return r.weight[-1] - floor if r.has_profile else None

        mu = _root_increasing(excess, max(c_w, 1e-12), weight_tol)
        if mu is None:
            return None
        return cache.get(mu) or run(shadow, -mu)

    sol = fuel_fix(0.0)
    if sol is None:
        return _infeasible_reserve(base, problem, "fuel", floor_text)
    if sol.charge[-1] < m.reserve_charge - charge_tol and ac.hybridization > 0:
        envelope = FlightEnvelope(problem, _constants(problem)) if limits else None
        frugal = frugal_final_charge(problem, envelope if envelope and envelope.active
                                     else None)
        drawn = m.initial_charge - frugal
        if frugal < m.reserve_charge - frugal_margin(problem, drawn) - charge_tol:
            return _infeasible_reserve(base, problem, "battery", None, frugal)
        cache = {}

        def spare(nu):
            r = fuel_fix(nu)
            cache[nu] = r
            return None if r is None else r.charge[-1] - m.reserve_charge

        price = max(problem.costs.electricity, problem.costs.fuel, 1e-12)
        nu = _root_increasing(spare, price, charge_tol)
        if nu is None:  # the reserve is within reach, but no price of battery energy makes
            # the minimum-DOC profile keep it before the optimum ceases to exist
            return _infeasible_reserve(base, problem, "battery_no_optimum", None, frugal)
        sol = cache.get(nu) or fuel_fix(nu)
        if sol is None:
            return _infeasible_reserve(base, problem, "battery", None)
    return sol


def _infeasible_reserve(base: CruiseSolution, problem, which, floor_text, frugal=None):
    m = problem.mission
    keep = "the battery reserve" if m.reserve_charge > 0 else "any charge"
    if which == "battery_no_optimum":
        status, msg = status_message("reserve_no_optimum", base=base.message, keep=keep,
                                     frugal_ah=ah(frugal))
    elif which == "battery":
        left = "" if frugal is None else \
            f" (even at the minimum-drag airspeed it would end with {ah(frugal):.1f} Ah)"
        status, msg = status_message("reserve_unreachable", base=base.message, keep=keep,
                                     frugal=left)
    else:
        status, msg = status_message("floor_unreachable", floor=floor_text,
                                     end_kg=base.weight[-1] / m.gravity)
    return dataclasses.replace(base, status=status, message=msg)
