"""Many cruise solves at once: the shooting method of :func:`~docopt_cli.cruise.solve_cruise`
with every mission of a batch advanced together in numpy.

Each case keeps its own shooting (the scalar :func:`~docopt_cli.cruise.solve._shoot`, fed the
terminal costates of the batch as they come), its own step doubling and its own convergence
test; what is shared is the work: one vectorized RK4 integrates every costate that the cases
ask for at a given number of steps, with the pointwise optimum of all of them found by one
vectorized Newton iteration (or the all-electric closed form) per stage. The arithmetic of a
case is that of the scalar solver, element by element, so a case's result does not depend on
the other cases of its batch and equals the scalar one to rounding.

Plain cases only: no flight-envelope limit, no battery or fuel reserve, no zero-fuel mass.
Anything else, and any case whose solve leaves the plain path (a weight floor or the battery's
charge that binds and needs a shadow price, no optimum, a numerical failure), is solved by
:func:`~docopt_cli.cruise.solve_cruise` itself, so that the statuses and messages are the
scalar solver's.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Generator, Sequence
from typing import Any

import numpy as np

from ..aerodynamics import drag
from ..model import CruiseProblem
from .costate import _costate_rate, _rates
from .integrate import _first_crossing
from .optimality import (
    ROOT_MAXITER,
    ROOT_RTOL,
    NoOptimum,
    _coefficient_array,
    _coefficients,
    _Constants,
    _constants,
    _h_terms,
    positive_root,
    quintic_terms,
)
from .solution import CruiseSolution, ah, km, status_message
from .solve import (
    COLD_START_RANGE,
    FIRST_STEPS,
    FRUGAL_STEPS,
    MAX_STEPS,
    RESERVE_RTOL,
    _infeasible_reserve,
    _shoot,
    _weight_floor,
    frugal_margin,
    reserve_tolerance,
    solve_cruise,
)

__all__ = ["batchable", "solve_batch"]

#: Status codes of one element of a vectorized integration.
_OK, _NO_OPTIMUM, _FAILED = 0, 1, 2
#: Whether solutions carry the ground speed and the wind components.
_STILL_AIR_FIELDS = "ground_speed" in {f.name for f in dataclasses.fields(CruiseSolution)}
#: Cases whose dense output is computed together.
DENSE_CHUNK = 32


def batchable(problem: CruiseProblem) -> bool:
    """Whether the batched solver handles ``problem`` itself (a plain cruise: no limits, no
    reserves, no zero-fuel mass, still air, the paper's battery, polar and costs); other
    problems go to :func:`solve_cruise`."""
    ac, m = problem.aircraft, problem.mission
    wind = getattr(m, "wind", None)
    return ((wind is None or wind.is_calm) and ac.cl_max is None and ac.max_mach is None
            and ac.max_airspeed is None and ac.max_power is None and ac.zero_fuel_mass is None
            and m.reserve_charge == 0 and m.fuel_reserve == 0 and ac.is_paper_model
            and problem.costs.is_paper_model)


def solve_batch(problems: Sequence[CruiseProblem], *, steps: int | None = None,
                points: int = 301, rtol: float = 1e-12, maxiter: int = 50,
                stats: dict | None = None) -> list[CruiseSolution]:
    """:func:`~docopt_cli.cruise.solve_cruise` of every problem, the plain ones batched.

    Parameters
    ----------
    problems : sequence of CruiseProblem
        The missions; they may differ in everything.
    steps, points, rtol, maxiter
        As for :func:`~docopt_cli.cruise.solve_cruise`, the same for every problem.
    stats : dict, optional
        Incremented with ``batched`` and ``scalar``: how many problems each solver finished.

    Returns
    -------
    list of CruiseSolution
        In the order of ``problems``, each equal to ``solve_cruise(problem, steps=steps,
        points=points, rtol=rtol, maxiter=maxiter)`` to rounding.
    """
    if steps is not None and steps < 2:
        raise ValueError("steps must be at least 2")
    if points < 2:
        raise ValueError("points must be at least 2")
    if not rtol > 0:
        raise ValueError("rtol must be positive")
    out: list[CruiseSolution | None] = [None] * len(problems)
    plain = []
    for i, p in enumerate(problems):
        if p.mission.distance <= 0:
            raise ValueError("mission.distance must be positive")
        if batchable(p) and _has_optimum(_constants(p)):
            plain.append(i)
    if plain:
        with np.errstate(all="ignore"):
            solved = _Batch([problems[i] for i in plain], steps, points, rtol, maxiter).run()
        for i, sol in zip(plain, solved):
            out[i] = sol
    n_scalar = 0
    for i, sol in enumerate(out):
        if sol is None:
            out[i] = solve_cruise(problems[i], steps=steps, points=points, rtol=rtol,
                                  maxiter=maxiter)
            n_scalar += 1
    if stats is not None:
        stats["scalar"] = stats.get("scalar", 0) + n_scalar
        stats["batched"] = stats.get("batched", 0) + len(problems) - n_scalar
    return out  # type: ignore[return-value]


def _has_optimum(k: _Constants) -> bool:
    """The checks that open ``_solve_fixed``: otherwise the scalar solver answers at once."""
    return not ((k.a == 0.0 and (k.s == 0.0 or k.c_w == 0.0)) or (k.s > 0.0 and k.c_w == 0.0)
                or (k.time_cost == 0.0 and k.cd2 == 0.0))


class _Fallback(Exception):
    """The case leaves the batched path: the scalar solver takes it."""


class _Need(Exception):
    """The replayed shooting asks for the terminal costate at ``x``."""

    def __init__(self, x: float):
        self.x = x


# A request of a case program: (kind, initial costate, steps); kind is "end" (final costate
# only), "store" (with the quadratures and node values) or "half" (final state only).
_Request = tuple[str, float, int]


def _fixed_program(k: _Constants, w0: float, distance: float, steps: int | None, rtol: float,
                   maxiter: int) -> Generator[_Request, Any, tuple]:
    """``_solve_fixed`` without limits, shadow price or terminal target, as a generator that
    yields the integrations it needs and receives their results."""
    target = 0.0
    v_md = (k.induced * w0 * w0 / k.drag_area) ** 0.25
    v0 = min(max(v_md, COLD_START_RANGE[0]), COLD_START_RANGE[1])
    lam_max = k.c_w if k.s > 0.0 else math.inf
    scale = None
    iterations = 0
    auto = steps is None
    n = FIRST_STEPS if auto else steps
    assert n is not None
    guess = None
    while True:
        memo: dict[float, float | None] = {}

        def terminal(lam0, memo=memo):
            if lam0 not in memo:
                raise _Need(lam0)
            end = memo[lam0]
            if end is None:
                raise NoOptimum(lam0)
            return end - target

        if scale is None:
            if k.c_w > 0:
                scale = k.c_w
            else:
                end = yield ("end", 0.0, n)
                if end is None:
                    raise _Fallback()
                memo[0.0] = end
                scale = abs(end - target) or 1.0
            scale = max(scale, abs(target))
        while True:  # the scalar shooting, replayed as the terminal costates arrive
            try:
                lam0, its, _ = _shoot(terminal, lam_max, rtol * scale, maxiter, guess,
                                      k.a > 0.0)
                break
            except _Need as need:
                memo[need.x] = yield ("end", need.x, n)
            except NoOptimum:
                raise _Fallback() from None
        iterations += its
        if lam0 is None:
            raise _Fallback()
        w_end, lam_end, stored = yield ("store", lam0, n)
        if not auto or n >= MAX_STEPS:
            break
        w_half, lam_half = yield ("half", lam0, n // 2)
        error = max(abs(w_end - w_half) / w0, abs(lam_end - lam_half) / scale) / 15.0
        if error <= rtol:
            break
        factor = max(2.0, 1.5 * (error / rtol) ** 0.25)
        n = min(MAX_STEPS, 2 ** math.ceil(math.log2(n * factor)))
        guess = lam0
    return lam0, iterations, n, scale, lam_end, stored, v0


def _take(k: _Constants, index) -> _Constants:
    """The constants of some cases (fields are arrays over the cases)."""
    return _Constants._make(np.asarray(f)[index] for f in k)


def _column(k: _Constants) -> _Constants:
    """Constants as columns, to broadcast against (cases, samples) arrays."""
    return _Constants._make(np.asarray(f)[:, None] for f in k)


def _newton(c5, c4, c2, c1, c0, v):
    """:func:`~docopt_cli.cruise.optimality._root_scalar` element by element: the same
    safeguarded Newton steps on ``p(v) / v^2`` from ``v``. Returns the roots and a mask of the
    elements that did not converge."""
    out = np.array(v, dtype=float)
    failed = np.zeros(v.shape, dtype=bool)
    idx = np.arange(v.size)
    lo = np.zeros(v.size)
    hi = np.full(v.size, math.inf)
    for _ in range(ROOT_MAXITER):
        h, dh = _h_terms(c5, c4, c2, c1, c0, v)
        hi = np.where(h > 0.0, v, hi)
        lo = np.where(h < 0.0, v, lo)
        vn = v - h / dh
        zero = h == 0.0
        conv = ~zero & (np.abs(vn - v) <= ROOT_RTOL * vn)
        out[idx[zero]] = v[zero]
        out[idx[conv]] = vn[conv]
        bad = ~((lo < vn) & (vn < hi))
        vn = np.where(bad, np.where(hi < math.inf, 0.5 * (lo + hi), 2.0 * v), vn)
        keep = ~(zero | conv)
        if not keep.any():
            return out, failed
        if not keep.all():
            idx, c5, c4, c2, c1, c0 = idx[keep], c5[keep], c4[keep], c2[keep], c1[keep], c0[keep]
            vn, lo, hi = vn[keep], lo[keep], hi[keep]
        v = vn
    failed[idx] = True
    return out, failed


def _quartic_roots(p, q):
    """:func:`~docopt_cli.cruise.optimality._quartic_root` for arrays of ``p`` as well as ``q``
    (positive root of ``v^4 + p v + q = 0``)."""
    p, q = np.broadcast_arrays(np.asarray(p, dtype=float), np.asarray(q, dtype=float))
    big_p, big_q = -q, -p * p / 8.0
    disc = np.sqrt((big_q / 2.0) ** 2 + (big_p / 3.0) ** 3)
    m = np.cbrt(-big_q / 2.0 + disc) + np.cbrt(-big_q / 2.0 - disc)
    for _ in range(2):
        m = m - (m * (m * m + big_p) + big_q) / (3.0 * m * m + big_p)
    r = np.sqrt(2.0 * m)
    v = 0.5 * (r + np.sqrt(-2.0 * m - 2.0 * p / r))
    # m = 0 without a time cost, or one so small that p^2 / 8 underflows: v^4 = -q.
    return np.where(m > 0.0, v, (-q) ** 0.25)


def _optimum(k: _Constants, closed, w, lam, v, status):
    """The pointwise optimum of every element still ``_OK`` (``optimal_airspeed``), marking
    in ``status`` those without one; returns the airspeeds."""
    c5, c4, c2, c1, c0 = _coefficients(k, w, lam)
    ok = status == _OK
    status[ok & (c4 < 0.0)] = _NO_OPTIMUM
    ok = status == _OK
    status[ok & (w <= 0.0)] = _FAILED  # the scalar solver raises WeightExhausted
    v = v.copy()
    elec = ok & closed
    if elec.any():
        v[elec] = _quartic_roots((c2 / c5)[elec], (c1 / c5)[elec])
    newton = ok & ~closed
    if newton.any():
        roots, failed = _newton(c5[newton], c4[newton], c2[newton], c1[newton], c0[newton],
                                v[newton])
        v[newton] = roots
        status[np.flatnonzero(newton)[failed]] = _FAILED
    return v


def _integrate_many(k: _Constants, closed, w0, lam0, length, steps: int, v0, store: bool):
    """``_integrate`` of several cases at once (no limits): RK4 in distance on (W, J_W), with
    ``store`` the quadratures and node values too. Returns the final W and J_W, a status per
    case and, with ``store``, ``(ys, dys, vs)`` of shapes (cases, steps + 1, 7) and
    (cases, steps + 1)."""
    n_cases = w0.size
    status = np.zeros(n_cases, dtype=np.int8)
    nodes = _linspace_rows(length, steps + 1)  # the scalar solver's nodes, and steps between
    v = v0

    def stage(w, lam, v):
        v = _optimum(k, closed, w, lam, v, status)
        if not store:
            d = drag(v, w, k.rho, k.wing_area, k.cd0, k.cd2)
            return v, (-k.s * d / v, _costate_rate(k, v, w, lam) / v + 0.0)
        d, current, f, dlam, rt, re, rf = _rates(k, v, w, lam)
        iv = 1.0 / v
        return v, (-f * iv, dlam * iv + 0.0, iv, -current * iv, rt * iv, re * iv, rf * iv)

    n = 7 if store else 2
    zero = np.zeros(n_cases)
    y = [w0, lam0, zero, zero, zero, zero, zero][:n]
    if store:
        ys = np.empty((steps + 1, n, n_cases))
        dys = np.empty((steps + 1, n, n_cases))
        vs = np.empty((steps + 1, n_cases))
    for j in range(steps):
        h = nodes[:, j + 1] - nodes[:, j]
        v, k1 = stage(y[0], y[1], v)
        if store:
            ys[j], dys[j], vs[j] = y, k1, v
        v2, k2 = stage(y[0] + 0.5 * h * k1[0], y[1] + 0.5 * h * k1[1], v)
        v3, k3 = stage(y[0] + 0.5 * h * k2[0], y[1] + 0.5 * h * k2[1], v2)
        _, k4 = stage(y[0] + h * k3[0], y[1] + h * k3[1], v3)
        y = [y[i] + h / 6.0 * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i]) for i in range(n)]
    finite = np.isfinite(y[0]) & np.isfinite(y[1])
    status[(status == _OK) & ~finite] = _FAILED
    if not store:
        return y[0], y[1], status, None
    v, kn = stage(y[0], y[1], v)
    ys[steps], dys[steps], vs[steps] = y, kn, v
    return y[0], y[1], status, (ys.transpose(2, 0, 1), dys.transpose(2, 0, 1), vs.T)


def _linspace_rows(stop, num: int):
    """``np.linspace(0, stop_i, num)`` for each row (the same arithmetic)."""
    step = stop / (num - 1)
    y = np.arange(num)[None, :] * step[:, None] + 0.0
    y[:, -1] = stop
    return y


def _interval(nodes, x):
    """Row by row, the interval of each ``x``: ``searchsorted(nodes, x, "right") - 1`` (the
    last node at or before it), for evenly spaced nodes."""
    n1 = nodes.shape[1]
    j = np.clip((x / (nodes[:, 1:2] - nodes[:, :1])).astype(int), 0, n1 - 1)
    j = np.where(np.take_along_axis(nodes, j, axis=1) > x, j - 1, j)
    nxt = np.minimum(j + 1, n1 - 1)
    j = np.where((j < n1 - 1) & (np.take_along_axis(nodes, nxt, axis=1) <= x), j + 1, j)
    return np.clip(j, 0, n1 - 1)


def _hermite_rows(nodes, y, dy, x):
    """``_hermite`` row by row: nodes (G, n + 1), y and dy (G, n + 1, c), x (G, P); returns
    shape (c, G, P)."""
    g, n1, c = y.shape
    j = np.clip(_interval(nodes, x), 0, n1 - 2)
    xj = np.take_along_axis(nodes, j, axis=1)
    h = np.take_along_axis(nodes, j + 1, axis=1) - xj
    t = (x - xj) / h
    h00 = (1 + 2 * t) * (1 - t) ** 2
    h10 = t * (1 - t) ** 2
    h01 = t * t * (3 - 2 * t)
    h11 = t * t * (t - 1)
    flat = np.arange(g)[:, None] * n1 + j
    yc = np.ascontiguousarray(y.reshape(g * n1, c).T)
    dyc = np.ascontiguousarray(dy.reshape(g * n1, c).T)
    return (h00 * yc[:, flat] + h10 * h * dyc[:, flat] + h01 * yc[:, flat + 1]
            + h11 * h * dyc[:, flat + 1])


def _interp_rows(x, nodes, values):
    """``np.interp(x, nodes, values)`` row by row, with its arithmetic (the warm start of the
    dense output's roots, so that they are the scalar solver's)."""
    n1 = nodes.shape[1]
    j = _interval(nodes, x)
    j1 = np.minimum(j + 1, n1 - 1)
    x0 = np.take_along_axis(nodes, j, axis=1)
    x1 = np.take_along_axis(nodes, j1, axis=1)
    f0 = np.take_along_axis(values, j, axis=1)
    f1 = np.take_along_axis(values, j1, axis=1)
    last = (j == n1 - 1) | (x0 == x)
    slope = (f1 - f0) / np.where(last, 1.0, x1 - x0)
    return np.where(last, f0, slope * (x - x0) + f0)


class _Batch:
    """One batch of plain problems solved together (see :func:`solve_batch`)."""

    def __init__(self, problems, steps, points, rtol, maxiter):
        self.problems = problems
        self.points = points
        self.ks = [_constants(p) for p in problems]
        self.k = _Constants._make(np.array(col, dtype=float) for col in zip(*self.ks))
        self.closed: np.ndarray = np.asarray((self.k.beta == 1.0) & (self.k.a > 0.0))
        self.w0 = np.array([p.mission.initial_weight for p in problems])
        self.length = np.array([p.mission.distance for p in problems])
        self.programs = [_fixed_program(k, p.mission.initial_weight, p.mission.distance,
                                        steps, rtol, maxiter)
                         for k, p in zip(self.ks, problems)]
        self.v0 = np.array([min(max((k.induced * w * w / k.drag_area) ** 0.25,
                                    COLD_START_RANGE[0]), COLD_START_RANGE[1])
                            for k, w in zip(self.ks, self.w0)])

    def run(self) -> list[CruiseSolution | None]:
        n = len(self.problems)
        done: list[tuple | None] = [None] * n
        requests: dict[int, _Request] = {}
        for i, prog in enumerate(self.programs):
            self._advance(i, prog, None, requests, done)
        while requests:
            groups: dict[tuple[str, int], list[int]] = {}
            for i, (kind, _, steps) in requests.items():
                groups.setdefault((kind, steps), []).append(i)
            answers: dict[int, Any] = {}
            for (kind, steps), idx in groups.items():
                self._evaluate(kind, steps, idx, requests, answers)
            requests = {}
            for i, answer in answers.items():
                if isinstance(answer, _Fallback):
                    continue  # done[i] stays None: the scalar solver takes the case
                self._advance(i, self.programs[i], answer, requests, done)
        return self._finish(done)

    def _advance(self, i, prog, answer, requests, done):
        try:
            requests[i] = prog.send(answer)
        except StopIteration as stop:
            done[i] = stop.value
        except _Fallback:
            pass

    def _evaluate(self, kind, steps, idx, requests, answers):
        index = np.array(idx)
        lam0 = np.array([requests[i][1] for i in idx])
        k = _take(self.k, index)
        w, lam, status, stored = _integrate_many(k, self.closed[index], self.w0[index], lam0,
                                                 self.length[index], steps, self.v0[index],
                                                 kind == "store")
        for j, i in enumerate(idx):
            st = status[j]
            if kind == "end":
                answers[i] = float(lam[j]) if st == _OK else \
                    (None if st == _NO_OPTIMUM else _Fallback())
            elif st != _OK:
                answers[i] = _Fallback()
            elif kind == "half":
                answers[i] = (float(w[j]), float(lam[j]))
            else:
                assert stored is not None
                ys, dys, vs = stored
                answers[i] = (float(w[j]), float(lam[j]), (ys[j], dys[j], vs[j]))

    def _finish(self, done) -> list[CruiseSolution | None]:
        """Dense output, diagnostics and feasibility of the converged cases, grouped by their
        number of steps."""
        out: list[CruiseSolution | None] = [None] * len(done)
        groups: dict[int, list[int]] = {}
        for i, d in enumerate(done):
            if d is not None:
                groups.setdefault(d[2], []).append(i)
        bases = {}
        for steps, idx in groups.items():
            for start in range(0, len(idx), DENSE_CHUNK):  # temporaries that fit in a cache
                bases.update(self._profiles(steps, idx[start:start + DENSE_CHUNK], done))
        frugal_needed = []
        for i, base in bases.items():
            if base is None:
                continue
            p = self.problems[i]
            ac, m = p.aircraft, p.mission
            floor, _ = _weight_floor(p)
            if floor is not None and ac.tsfc * (1.0 - ac.hybridization) > 0 and \
                    base.weight[-1] < floor - RESERVE_RTOL * m.initial_weight:
                continue  # the fuel floor binds: its shadow price is the scalar solver's
            if base.charge[-1] < m.reserve_charge - RESERVE_RTOL * ac.battery_charge_capacity \
                    and ac.hybridization > 0:
                frugal_needed.append(i)
                continue
            out[i] = base
        if frugal_needed:
            frugal = self._frugal(frugal_needed)
            for i, q_end in zip(frugal_needed, frugal):
                p = self.problems[i]
                m = p.mission
                drawn = m.initial_charge - q_end
                charge_tol = RESERVE_RTOL * p.aircraft.battery_charge_capacity
                if q_end < m.reserve_charge - frugal_margin(p, drawn) - charge_tol:
                    out[i] = _infeasible_reserve(bases[i], p, "battery", None, float(q_end))
                # else: the charge binds at a shadow price that the scalar solver searches
        return out

    def _profiles(self, steps, idx, done):
        """``_solve_fixed``'s dense output, diagnostics and feasibility, for cases that share
        the number of steps."""
        index = np.array(idx)
        k = _column(_take(self.k, index))
        closed = self.closed[index]
        points = self.points
        length = self.length[index]
        ys = np.stack([done[i][5][0] for i in idx])
        dys = np.stack([done[i][5][1] for i in idx])
        vs = np.stack([done[i][5][2] for i in idx])
        nodes = _linspace_rows(length, steps + 1)
        r = _linspace_rows(length, points)
        dense = _hermite_rows(nodes, ys, dys, r)
        w, lam, t, dq, ct_, ce_, cf_ = dense
        w[:, 0], lam[:, 0] = ys[:, 0, 0], ys[:, 0, 1]
        guess = _interp_rows(r, nodes, vs)
        v = np.empty_like(w)
        if closed.any():
            kc = _take(k, closed)
            c5, _, c2, c1, _ = _coefficients(kc, w[closed], 0.0)
            v[closed] = _quartic_roots(c2 / c5, c1 / c5)
        if (~closed).any():
            kn = _take(k, ~closed)
            try:
                v[~closed] = positive_root(_coefficient_array(kn, w[~closed], lam[~closed]),
                                           guess[~closed])
            except ValueError:  # a root the scalar solver would report on: let it
                return dict.fromkeys(idx)
        q0 = np.array([self.problems[i].mission.initial_charge for i in idx])[:, None]
        q = q0 + dq
        p_v, magnitude = quintic_terms(k, w, lam, v)
        quintic_residual = np.max(np.abs(p_v) / magnitude, axis=1)
        shadow = 0.0
        _, current, f, _, rt, re, rf = _rates(k, v, w, lam)
        h_dist = (rt + re + rf + shadow * k.voltage * current - lam * f) / v
        h_time = v * (h_dist - h_dist[:, -1:])
        h_max = np.max(np.abs(h_time), axis=1)
        mean_rate = (ct_[:, -1] + ce_[:, -1] + cf_[:, -1]) / t[:, -1]
        finite = np.ones(len(idx), dtype=bool)
        for a in (v, w, lam, t, q, ct_, ce_, cf_):
            finite &= np.isfinite(a).all(axis=1)
        result: dict[int, CruiseSolution | None] = {}
        for j, i in enumerate(idx):
            if not finite[j]:
                result[i] = None
                continue
            lam0, iterations, _, scale, lam_end, _, _ = done[i]
            p = self.problems[i]
            m = p.mission
            rj = r[j]
            common = dict(distance=rj, time=t[j], airspeed=v[j], weight=w[j], charge=q[j],
                          costate=lam[j], doc_time=ct_[j], doc_electricity=ce_[j],
                          doc_fuel=cf_[j], initial_costate=lam0,
                          costate_residual=abs(lam_end - 0.0) / scale,
                          quintic_residual=float(quintic_residual[j]),
                          hamiltonian_max=float(h_max[j]),
                          hamiltonian_relative=float(h_max[j] / mean_rate[j]),
                          iterations=iterations, steps=steps,
                          active_limit=np.full(points, "", dtype=object),
                          battery_shadow_price=shadow, fuel_shadow_price=0.0 - 0.0,
                          gravity=m.gravity)
            if _STILL_AIR_FIELDS:  # in still air the ground speed is the airspeed
                common.update(ground_speed=v[j], headwind=np.zeros(points),
                              crosswind=np.zeros(points))
            # The paper's battery, as solve_cruise reports it.
            volts = float(np.ravel(k.voltage)[j])
            common.update(current=current[j], terminal_voltage=np.full(points, volts),
                          state_of_charge=q[j] / p.aircraft.battery_charge_capacity,
                          battery_loss=np.zeros(points), wave_drag=np.zeros(points))
            reserve = m.reserve_charge
            depleted = _first_crossing(rj, q[j], reserve - reserve_tolerance(p))
            if depleted is not None:
                status, message = status_message(
                    "battery_depleted", what="runs flat", at_km=km(depleted),
                    length_km=km(m.distance), need_ah=ah(m.initial_charge - q[j, -1]),
                    have_ah=ah(m.initial_charge))
                result[i] = CruiseSolution(status, message, infeasible_at=depleted, **common)
                continue
            floor, floor_text = _weight_floor(p)
            if floor is not None and self.ks[i].s > 0:
                empty = _first_crossing(rj, w[j], floor - RESERVE_RTOL * m.initial_weight)
                if empty is not None:
                    status, message = status_message("fuel_exhausted", at_km=km(empty),
                                                     length_km=km(m.distance),
                                                     floor=floor_text)
                    result[i] = CruiseSolution(status, message, infeasible_at=empty, **common)
                    continue
            result[i] = CruiseSolution(*status_message("optimal"), **common)
        return result

    def _frugal(self, idx) -> np.ndarray:
        """``frugal_final_charge`` (no limits) of several cases at once [C]."""
        index = np.array(idx)
        k = _take(self.k, index)
        steps = FRUGAL_STEPS

        def rates(w):
            v = (k.induced * w * w / k.drag_area) ** 0.25
            _, current, f, *_ = _rates(k, v, w, 0.0)
            return -f / v, -current / v

        h = self.length[index] / steps
        w = self.w0[index].copy()
        q = np.array([self.problems[i].mission.initial_charge for i in idx])
        dead = np.zeros(len(idx), dtype=bool)
        for _ in range(steps):
            k1 = rates(w)
            k2 = rates(w + 0.5 * h * k1[0])
            k3 = rates(w + 0.5 * h * k2[0])
            k4 = rates(w + h * k3[0])
            dead |= w <= 0
            w = w + h / 6.0 * (k1[0] + 2 * (k2[0] + k3[0]) + k4[0])
            q = q + h / 6.0 * (k1[1] + 2 * (k2[1] + k3[1]) + k4[1])
        return np.where(dead, -math.inf, q)
