"""Shooting on the initial costate, shadow prices of the battery reserve and the fuel floor,
and :func:`solve_cruise` (paper Theorem 1).

The costate obeys paper eq. (12) and ends at zero; a shooting method on ``J_W(0)`` finds it.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from ..model import CruiseProblem
from .costate import _rates
from .envelope import _clip, _EnvelopeEmpty, _Limits
from .integrate import _first_crossing, _hermite, _integrate, _NoOptimum, _WeightExhausted
from .optimality import _coefficients, _constants, _quartic_root, positive_root
from .solution import CruiseSolution, _empty_solution


_MAX_STEPS = 4096


def _shoot(terminal, upper_limit, tol, maxiter, guess=None):
    """Find ``x < upper_limit`` with ``terminal(x) = 0``: a secant method kept inside a shrinking
    bracket (bisection when a step leaves it, expansion while one side is open).

    ``terminal`` is increasing in ``x`` (a larger initial costate ends larger) and raises
    ``_NoOptimum`` where ``x`` is too large for the quintic to have a root. Returns
    ``(x, iterations, |residual|)``; ``x`` is None when ``maxiter`` is reached, and
    ``_NoOptimum`` is raised when the root would lie at or beyond ``upper_limit``.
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
    while iterations < maxiter:
        try:
            fx = terminal(x)
        except _NoOptimum:
            fx = None
        iterations += 1
        if fx is not None and abs(fx) <= tol:
            return x, iterations, abs(fx)
        if fx is None or fx > 0:
            hi = x
        else:
            lo = x
        if math.isfinite(hi) and math.isfinite(lo) and hi - lo <= 1e-15 * max(abs(hi), abs(lo)):
            if hi >= upper_limit * (1.0 - 1e-9):
                raise _NoOptimum(hi)
            return x, iterations, abs(fx) if fx is not None else math.inf
        if fx is None:
            x_new = 0.5 * (lo + hi) if math.isfinite(lo) else hi - 2.0 * abs(hi)
        else:
            x_new = x - fx * (x - xp) / (fx - fp) if fx != fp else x
            xp, fp = x, fx
        if not lo < x_new < hi:
            if math.isfinite(lo) and math.isfinite(hi):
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
        return _empty_solution(
            "no_optimum",
            "the energy this aircraft uses is free (no price for electricity at hybridization 1, "
            "or for fuel at hybridization 0): the cheapest flight is infinitely fast",
            steps)
    if k.s > 0.0 and k.c_w == 0.0:
        return _empty_solution(
            "no_optimum",
            "fuel is free but the aircraft burns it (hybridization < 1): burning fuel then only "
            "lightens the aircraft and the DOC has no minimum; set costs.fuel above zero",
            steps)
    if k.time_cost == 0.0 and k.cd2 == 0.0:
        return _empty_solution("no_optimum",
                               "with no time cost and no induced drag the cheapest flight is "
                               "infinitely slow", steps)
    limits = _Limits(problem, k) if use_limits else None
    if limits is not None and not limits.active:
        limits = None

    w0 = m.initial_weight
    # A cold start for the first root: the minimum-drag airspeed.
    v0 = (k.induced * w0 * w0 / k.drag_area) ** 0.25 if k.cd0 > 0 else 100.0
    lam_max = k.c_w if k.s > 0.0 else math.inf  # J_W(0) must stay below the fuel price
    scale = None
    iterations = 0

    auto = steps is None
    steps = 16 if auto else steps
    guess = None
    while True:
        def terminal(lam0, n=steps):
            end = _integrate(k, w0, lam0, m.distance, n, v0, 1e-14, False, limits)[0][1]
            return end - target

        # The scale of J_W: the fuel price per newton, or (all-electric) its decrease en route.
        try:
            if scale is None:
                scale = k.c_w if k.c_w > 0 else (abs(terminal(0.0)) or 1.0)
                scale = max(scale, abs(target))
            lam0, its, residual = _shoot(terminal, lam_max, rtol * scale, maxiter, guess)
            iterations += its
            if lam0 is None:
                return _empty_solution(
                    "shooting_failed",
                    f"shooting did not converge in {maxiter} iterations (terminal costate "
                    f"residual {residual / scale:.2e} relative)", steps, iterations)
            (w_end, lam_end), (ys, dys, vs) = _integrate(k, w0, lam0, m.distance, steps, v0,
                                                         1e-14, True, limits)
            if not auto or steps >= _MAX_STEPS:
                break
            # Step-doubling error estimate of RK4: compare with half the steps.
            (w_half, lam_half), _ = _integrate(k, w0, lam0, m.distance, steps // 2, v0, 1e-14,
                                               False, limits)
            error = max(abs(w_end - w_half) / w0, abs(lam_end - lam_half) / scale) / 15.0
            if error <= rtol:
                break
            factor = max(2.0, 1.5 * (error / rtol) ** 0.25)
            steps = min(_MAX_STEPS, 2 ** math.ceil(math.log2(steps * factor)))
            guess = lam0
        except _EnvelopeEmpty as exc:
            return _empty_solution(
                "envelope_empty",
                f"no airspeed satisfies the aircraft's limits at {exc.args[0] / 1000:.1f} km "
                f"(weight {exc.args[1]:.0f} N): the minimum airspeed (stall or power) exceeds "
                "the maximum", steps, iterations)
        except _WeightExhausted as exc:
            return _empty_solution(
                "below_empty_weight",
                f"the fuel burnt would exceed the aircraft's whole weight by about "
                f"{exc.args[0] / 1000:.1f} km of {m.distance / 1000:.1f} km", steps, iterations)
        except _NoOptimum:
            return _empty_solution(
                "no_optimum",
                "carrying weight costs more than the fuel that could be burnt to shed it (the "
                "weight costate reaches the fuel price): the DOC has no minimum on this route",
                steps, iterations)

    nodes = np.linspace(0.0, m.distance, steps + 1)
    r = np.linspace(0.0, m.distance, points)
    w, lam, t, dq, ct_, ce_, cf_ = _hermite(nodes, ys, dys, r).T
    w[0], lam[0] = ys[0, 0], ys[0, 1]
    coeffs = _coefficients(k, w, lam)
    if k.beta == 1.0 and k.a > 0.0:
        v = _quartic_root(-k.time_cost / (2.0 * k.a * k.drag_area),
                          -k.induced * w * w / k.drag_area)
    else:
        v = positive_root(coeffs, np.interp(r, nodes, vs))
    active = np.full(points, "", dtype=object)
    if limits is not None:
        for i in range(points):
            vi, _, name = _clip(limits, w[i], v[i])
            if name is not None and vi is not None and vi != v[i]:
                v[i], active[i] = vi, name
    q = m.initial_charge + dq

    # Diagnostics: terminal costate, quintic residual (where no limit binds), Hamiltonian.
    free = active == ""
    if free.any():
        powers = v[None, free] ** np.arange(5, -1, -1)[:, None]
        terms = coeffs[:, free] * powers
        quintic_residual = float(np.max(np.abs(terms.sum(axis=0)) / np.abs(terms).sum(axis=0)))
    else:
        quintic_residual = 0.0
    _, current, f, _, rt, re, rf = _rates(k, v, w, lam)
    # Distance-domain Hamiltonian of the problem solved (with the battery's shadow price):
    # constant along the route, equal to -lambda_r; the time-domain H = v (H_r - H_r(r_f)).
    h_dist = (rt + re + rf + shadow * k.voltage * current - lam * f) / v
    h_time = v * (h_dist - h_dist[-1])
    h_max = float(np.max(np.abs(h_time)))
    mean_rate = float((ct_[-1] + ce_[-1] + cf_[-1]) / t[-1])

    common = dict(distance=r, time=t, airspeed=v, weight=w, charge=q, costate=lam,
                  doc_time=ct_, doc_electricity=ce_, doc_fuel=cf_, initial_costate=lam0,
                  costate_residual=abs(lam_end - target) / scale,
                  quintic_residual=quintic_residual, hamiltonian_max=h_max,
                  hamiltonian_relative=h_max / mean_rate, iterations=iterations, steps=steps,
                  active_limit=active, battery_shadow_price=shadow, fuel_shadow_price=-target)

    # Feasibility: the battery keeps its reserve, the weight stays above its floor.
    reserve = m.reserve_charge
    depleted = _first_crossing(r, q, reserve)
    if depleted is not None:
        what = "runs flat" if reserve == 0 else \
            f"falls below its reserve of {reserve / 3600:.1f} Ah"
        return CruiseSolution(
            False, "battery_depleted",
            f"the battery {what} at {depleted / 1000:.3f} km of {m.distance / 1000:.3f} km "
            f"(it would need {(m.initial_charge - q[-1]) / 3600:.1f} Ah, "
            f"{m.initial_charge / 3600:.1f} Ah on board)", infeasible_at=depleted, **common)
    floor, floor_text = _weight_floor(problem)
    if floor is not None and k.s > 0:
        empty = _first_crossing(r, w, floor)
        if empty is not None:
            return CruiseSolution(
                False, "below_empty_weight",
                f"the fuel runs out at {empty / 1000:.3f} km of {m.distance / 1000:.3f} km "
                f"(the weight falls below {floor_text})", infeasible_at=empty, **common)
    return CruiseSolution(True, "optimal", "optimal airspeed profile found", **common)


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


def _root_increasing(fn, scale, tol, max_doublings=40, maxiter=100):
    """The ``x >= 0`` where the increasing ``fn`` crosses zero, or None when it stays below
    zero up to ``scale * 4**max_doublings`` or levels off below zero. ``fn`` returns None where it cannot be evaluated
    (treated as "too far"). Bracket by doubling from ``scale``, then Illinois regula falsi."""
    lo, flo = 0.0, fn(0.0)
    if flo is None:
        return None
    if flo >= 0:
        return 0.0
    hi = scale
    for _ in range(max_doublings):
        fhi = fn(hi)
        if fhi is not None and fhi >= 0:
            break
        if fhi is None:  # cannot evaluate: shrink toward lo
            hi = 0.5 * (lo + hi)
            continue
        if abs(fhi - flo) <= 1e-9 * abs(fhi) and hi > 1e3 * scale:
            return None  # the asymptote (the most frugal flight) is still short
        lo, flo, hi = hi, fhi, 4.0 * hi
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
        if abs(fx) <= tol or hi - lo <= 1e-15 * hi:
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
    """
    if steps is not None and steps < 2:
        raise ValueError("steps must be at least 2")
    if points < 2:
        raise ValueError("points must be at least 2")
    if not rtol > 0:
        raise ValueError("rtol must be positive")
    m, ac = problem.mission, problem.aircraft
    if m.distance <= 0:
        raise ValueError("mission.distance must be positive")

    def run(shadow=0.0, target=0.0):
        return _solve_fixed(problem, steps, points, rtol, maxiter, shadow, target, limits)

    base = run()
    if base.status not in ("optimal", "battery_depleted", "below_empty_weight") or \
            base.airspeed.size == 0:
        return base
    floor, floor_text = _weight_floor(problem)
    s_fuel = ac.tsfc * (1.0 - ac.hybridization) > 0
    charge_tol = 1e-10 * ac.battery_charge_capacity
    weight_tol = 1e-10 * m.initial_weight

    def fuel_fix(shadow):
        """Solve at a battery shadow price, raising the fuel's shadow price if the weight
        floor needs it. None when the inner solve fails."""
        sol = run(shadow)
        if sol.airspeed.size == 0:
            return None
        if floor is None or not s_fuel or sol.weight[-1] >= floor - weight_tol:
            return sol
        c_w = problem.costs.fuel * ac.fuel_heating_value / m.gravity
        cache = {}

        def excess(mu):
            r = run(shadow, -mu)
            cache[mu] = r
            return None if r.airspeed.size == 0 else r.weight[-1] - floor

        mu = _root_increasing(excess, max(c_w, 1e-12), weight_tol)
        if mu is None:
            return None
        return cache.get(mu) or run(shadow, -mu)

    sol = fuel_fix(0.0)
    if sol is None:
        return _infeasible_reserve(base, problem, "fuel", floor_text)
    if sol.charge[-1] < m.reserve_charge - charge_tol and ac.hybridization > 0:
        cache = {}

        def spare(nu):
            r = fuel_fix(nu)
            cache[nu] = r
            return None if r is None else r.charge[-1] - m.reserve_charge

        price = max(problem.costs.electricity, problem.costs.fuel, 1e-12)
        nu = _root_increasing(spare, price, charge_tol)
        if nu is None:
            frugal = max((r.charge[-1] for r in cache.values() if r is not None),
                         default=base.charge[-1])
            return _infeasible_reserve(base, problem, "battery", None, frugal)
        sol = cache.get(nu) or fuel_fix(nu)
        if sol is None:
            return _infeasible_reserve(base, problem, "battery", None)
    return sol


def _infeasible_reserve(base: CruiseSolution, problem, which, floor_text, frugal=None):
    m = problem.mission
    if which == "battery":
        keep = "the battery reserve" if m.reserve_charge > 0 else "any charge"
        left = "" if frugal is None else \
            f" (the most frugal profile would end with {frugal / 3600:.1f} Ah)"
        msg = (f"at the minimum-DOC airspeed {base.message}; no airspeed profile keeps "
               f"{keep} to the destination{left}")
        status = "battery_depleted"
    else:
        msg = (f"no airspeed profile keeps the weight above {floor_text}: the minimum-DOC "
               f"profile would end at {base.weight[-1] / m.gravity:.0f} kg")
        status = "below_empty_weight"
    return dataclasses.replace(base, success=False, status=status, message=msg)
