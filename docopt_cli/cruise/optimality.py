"""The pointwise optimum: the optimality quintic (paper eq. 10), its positive root, and the
closed-form quartic of an all-electric aircraft (paper Remark 1).

The problem is solved in the distance domain: the route length is fixed, the flight time is
free. With the weight costate ``J_W`` (USD per newton) the cost per metre to minimize at each
point is

    g(v) = C_t / v + a D(v, W) + (c_w - J_W) s D(v, W) / v

with ``a = C_i beta / eta`` (battery energy per metre of drag, priced), ``s = g S_fc (1 - beta)``
(weight burnt per newton of drag per second) and ``c_w = C_f e / g`` (the price of a newton of
fuel). ``dg/dv = 0`` times ``v^4`` is the quintic of paper eq. (10), scaled by ``C_mu / (rho S)``
and with the two corrections of docs/paper-notes.md (``C_I = C_t / C_mu`` and
``S_fc -> g S_fc``).

Prices here are in USD and SI units, not normalized by ``C_mu``: that is the same optimum
(normalizing scales the whole integrand) and stays defined when one of the prices is zero.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from ..aerodynamics import drag_factors
from ..cost import fuel_weight_price
from ..model import CruiseProblem
from ..propulsion import fuel_weight_rate

#: Relative step at which the Newton iteration for the root stops.
ROOT_RTOL = 1e-14
#: Largest number of Newton steps per root.
ROOT_MAXITER = 100


class NoOptimum(Exception):
    """The weight costate reached the fuel price: the cost per metre has no minimum.

    Attributes
    ----------
    costate : float
        The costate ``J_W`` at which it happened [USD/N].
    """

    def __init__(self, costate: float):
        super().__init__(f"no optimum at J_W = {costate:g} USD/N")
        self.costate = costate


class _Constants(NamedTuple):
    rho: float
    wing_area: float
    cd0: float
    cd2: float
    beta: float
    eta: float
    voltage: float
    tsfc: float
    gravity: float
    heating_value: float
    time_cost: float
    electricity_price: float
    fuel_price: float
    a: float  # (C_i + shadow) beta / eta [USD/J]: priced battery energy per joule of drag work
    s: float  # g S_fc (1 - beta) [1/s]: weight burnt per newton of drag per second
    c_w: float  # C_f e / g [USD/N]: the price of one newton of fuel
    drag_area: float  # A = C_D0 rho S / 2, so that parasite drag is A v^2 [kg/m]
    induced: float  # K = 2 C_D2 / (rho S), so that induced drag is K W^2 / v^2 [m/kg]


def _constants(problem: CruiseProblem, battery_shadow_price: float = 0.0) -> _Constants:
    ac, c, m = problem.aircraft, problem.costs, problem.mission
    rho, area = m.air_density, ac.wing_area
    drag_area, induced = drag_factors(rho, area, ac.cd0, ac.cd2)
    return _Constants(
        rho=rho,
        wing_area=area,
        cd0=ac.cd0,
        cd2=ac.cd2,
        beta=ac.hybridization,
        eta=ac.electrical_efficiency,
        voltage=ac.battery_voltage,
        tsfc=ac.tsfc,
        gravity=m.gravity,
        heating_value=ac.fuel_heating_value,
        time_cost=c.time,
        electricity_price=c.electricity,
        fuel_price=c.fuel,
        a=(c.electricity + battery_shadow_price) * ac.hybridization / ac.electrical_efficiency,
        s=fuel_weight_rate(1.0, ac.tsfc, ac.hybridization, m.gravity),
        c_w=fuel_weight_price(c.fuel, ac.fuel_heating_value, m.gravity),
        drag_area=drag_area,
        induced=induced,
    )


# --------------------------------------------------------------------------- the quintic


def quintic_coefficients(weight, costate, problem: CruiseProblem) -> np.ndarray:
    """Coefficients of the optimality quintic (paper eq. 10), highest power first.

    ``p(v) = 2 a A v^5 + Jbar s A v^4 + 0 v^3 - C_t v^2 - 2 a B v - 3 Jbar s B`` with
    ``A = C_D0 rho S / 2``, ``B = 2 C_D2 W^2 / (rho S)`` and ``Jbar = C_f e / g - J_W``
    (paper eq. 11). It is ``v^4 dg/dv`` of the cost per metre ``g`` and equals the paper's
    quintic times ``C_mu / (rho S)``.

    Parameters
    ----------
    weight : float or array_like
        Aircraft weight [N].
    costate : float or array_like
        Weight costate ``J_W`` [USD/N].
    problem : CruiseProblem
        Aircraft, costs and mission.

    Returns
    -------
    ndarray
        Shape ``(6,) + broadcast shape``: coefficients of ``v^5 ... v^0`` [USD s^k / m^(k+1)].
    """
    weight = np.asarray(weight, dtype=float)
    costate = np.asarray(costate, dtype=float)
    weight, costate = np.broadcast_arrays(weight, costate)
    return _coefficient_array(_constants(problem), weight, costate)


def _h_terms(c5, c4, c2, c1, c0, v):
    """``h(v) = p(v) / v^2`` and ``h'(v)``; ``h`` is increasing for v > 0 when c5, c4 >= 0 and
    c2, c1, c0 <= 0, which is why the positive root is unique."""
    iv = 1.0 / v
    h = (c5 * v + c4) * v * v + c2 + (c1 + c0 * iv) * iv
    dh = (3.0 * c5 * v + 2.0 * c4) * v - (c1 + 2.0 * c0 * iv) * iv * iv
    return h, dh


def _root_scalar(c5, c4, c2, c1, c0, v, rtol, maxiter):
    """Safeguarded Newton iteration on ``h = p / v^2`` for the positive root, warm-started at
    ``v`` (scalars, for the integrator's inner loop)."""
    lo, hi = 0.0, math.inf
    for _ in range(maxiter):
        h, dh = _h_terms(c5, c4, c2, c1, c0, v)
        if h > 0.0:
            hi = v
        elif h < 0.0:
            lo = v
        else:
            return v
        vn = v - h / dh
        if abs(vn - v) <= rtol * vn:  # converged (test before the bracket: vn may equal v)
            return vn
        if not lo < vn < hi:
            vn = 0.5 * (lo + hi) if hi < math.inf else 2.0 * v
        v = vn
    raise ArithmeticError("the optimality quintic has no positive root")


def positive_root(coefficients, guess=None, *, rtol=1e-14, maxiter=200):
    """The positive real root of ``c5 v^5 + c4 v^4 + c2 v^2 + c1 v + c0`` (no cube term).

    With ``c5, c4 >= 0``, ``c2, c1, c0 <= 0`` and not all of either group zero, ``p(v)/v^2`` is
    strictly increasing on ``v > 0``, so there is exactly one positive root (Descartes' rule
    says the same). It is found by Newton's method on ``p(v)/v^2``, safeguarded by bisection.

    Parameters
    ----------
    coefficients : array_like
        Shape ``(6, ...)``: the coefficients of ``v^5 ... v^0``, as from
        :func:`quintic_coefficients`; the ``v^3`` coefficient must be zero.
    guess : float or array_like, optional
        Starting airspeed [m/s]; 100 m/s when omitted.
    rtol : float
        Relative step size at which the iteration stops.
    maxiter : int
        Largest number of iterations.

    Returns
    -------
    float or ndarray
        The root [m/s].

    Raises
    ------
    ValueError
        If the coefficients do not have the signs that make the root unique, or the
        iteration does not converge.
    """
    c = np.asarray(coefficients, dtype=float)
    if c.shape[0] != 6:
        raise ValueError("coefficients must have 6 rows (powers 5 to 0)")
    c5, c4, c3, c2, c1, c0 = c
    if np.any(c3 != 0.0):
        raise ValueError("coefficients: the v^3 coefficient must be zero")
    if np.any(c5 < 0) or np.any(c4 < 0) or np.any(c2 > 0) or np.any(c1 > 0) or np.any(c0 > 0):
        raise ValueError("coefficients: signs must be (+, +, 0, -, -, -) for a unique root")
    if np.any((c5 == 0) & (c4 == 0)) or np.any((c2 == 0) & (c1 == 0) & (c0 == 0)):
        raise ValueError("coefficients: the quintic has no positive root")
    shape = np.broadcast(c5, c4, c2, c1, c0).shape
    v = np.broadcast_to(np.asarray(100.0 if guess is None else guess, dtype=float), shape).copy()
    lo = np.zeros(shape)
    hi = np.full(shape, np.inf)
    active = np.ones(shape, dtype=bool)
    for _ in range(maxiter):
        h, dh = _h_terms(c5, c4, c2, c1, c0, v)
        hi = np.where(h > 0, v, hi)
        lo = np.where(h < 0, v, lo)
        vn = v - h / dh
        done = (np.abs(vn - v) <= rtol * np.abs(vn)) | (h == 0)
        out = ~((vn > lo) & (vn < hi)) & ~done
        vn = np.where(out, np.where(np.isfinite(hi), 0.5 * (lo + hi), 2.0 * v), vn)
        v = np.where(active, np.where(h == 0, v, vn), v)
        active &= ~done
        if not active.any():
            return float(v) if v.ndim == 0 else v
    raise ValueError("the quintic root iteration did not converge")


def electric_optimal_airspeed(weight, problem: CruiseProblem):
    """Closed-form optimal airspeed of an all-electric aircraft (``beta = 1``).

    With no fuel the quintic divided by ``v`` is the depressed quartic
    ``v^4 + p v + q = 0`` with ``p = -C_t / (2 a A)`` and ``q = -B / A`` (paper Remark 1).
    Ferrari's method: the resolvent cubic ``m^3 - q m - p^2/8 = 0`` has one real root
    ``m > 0`` (Cardano; ``m = 0`` and ``v = (-q)^(1/4)`` without a time cost); then
    ``(v^2 + m)^2 = (sqrt(2m) v - p / (2 sqrt(2m)))^2`` and the
    positive root is ``v = (sqrt(2m) + sqrt(-2m - 2p / sqrt(2m))) / 2``.

    Parameters
    ----------
    weight : float or array_like
        Aircraft weight [N].
    problem : CruiseProblem
        Aircraft, costs and mission; the hybridization must be 1 and the electricity price
        positive.

    Returns
    -------
    float or ndarray
        Optimal airspeed [m/s].
    """
    k = _constants(problem)
    if not _closed_form(k):
        raise ValueError("the closed form needs hybridization 1 and a positive electricity price")
    v = _electric_root(k, np.asarray(weight, dtype=float))
    return float(v) if np.ndim(v) == 0 else v


def _quartic_root(p, q):
    """Positive root of ``v^4 + p v + q = 0`` with ``p <= 0``, ``q < 0`` (Ferrari, Cardano)."""
    q = np.asarray(q, dtype=float)
    if p == 0.0:  # no time cost: m = 0 and the quartic is v^4 = -q
        return (-q) ** 0.25
    # Cardano for m^3 + P m + Q = 0 with P = -q > 0, Q = -p^2 / 8 < 0: one real root m > 0.
    big_p, big_q = -q, -p * p / 8.0
    disc = np.sqrt((big_q / 2.0) ** 2 + (big_p / 3.0) ** 3)
    m = np.cbrt(-big_q / 2.0 + disc) + np.cbrt(-big_q / 2.0 - disc)
    # Cardano's sum cancels when P^3 dwarfs Q^2 (a small time cost); two Newton steps on the
    # monotone cubic restore full precision.
    for _ in range(2):
        m = m - (m * (m * m + big_p) + big_q) / (3.0 * m * m + big_p)
    # A time cost so small that p^2 / 8 underflows leaves m = 0: then v^4 = -q to within
    # |p| / (-q)^(3/4) relative, far below the iteration's own precision.
    with np.errstate(invalid="ignore", divide="ignore"):
        r = np.sqrt(2.0 * m)
        v = 0.5 * (r + np.sqrt(-2.0 * m - 2.0 * p / r))
    return np.where(m > 0.0, v, (-q) ** 0.25)



def _coefficients(k: _Constants, w, lam):
    """The quintic's coefficients ``(c5, c4, c2, c1, c0)`` (no cube term) at weight ``w`` and
    costate ``lam``, floats or arrays alike (see :func:`quintic_coefficients`). The one place
    where they are built."""
    b = k.induced * w * w
    jbar_s = (k.c_w - lam) * k.s
    return (2.0 * k.a * k.drag_area, jbar_s * k.drag_area, -k.time_cost, -2.0 * k.a * b,
            -3.0 * jbar_s * b)


def _coefficient_array(k: _Constants, w, lam) -> np.ndarray:
    """:func:`_coefficients` as an array of shape ``(6,) + shape of w``, highest power first."""
    c5, c4, c2, c1, c0 = _coefficients(k, w, lam)
    zero = np.zeros(np.shape(w))
    return np.array([c5 + zero, c4 + zero, zero, c2 + zero, c1 + zero, c0 + zero])


def _electric_root(k: _Constants, w):
    """The closed-form optimum of an all-electric aircraft at weight ``w`` (see
    :func:`electric_optimal_airspeed`)."""
    c5, _, c2, c1, _ = _coefficients(k, w, 0.0)
    return _quartic_root(c2 / c5, c1 / c5)


def _closed_form(k: _Constants) -> bool:
    """Whether the optimum has the closed form: all-electric with priced electricity."""
    return k.beta == 1.0 and k.a > 0.0


def quintic_terms(k: _Constants, w, lam, v):
    """``(p(v), sum of |terms|)``: the quintic at ``v`` and the magnitude of its terms, for a
    relative residual."""
    c5, c4, c2, c1, c0 = _coefficients(k, w, lam)
    terms = (c5 * v ** 5, c4 * v ** 4, c2 * v * v, c1 * v, c0 + 0.0 * v)
    return sum(terms), sum(abs(x) for x in terms)


def cost_slope(k: _Constants, w, lam, v, headwind=0.0, crosswind=0.0):
    """``dg/dv`` of the cost per ground metre at airspeed ``v`` [USD/m per m/s]: ``p(v) / v^4``
    in still air, ``F(v) / V^2`` in wind (see :func:`_wind_condition`).

    Where a bound that depends on the weight clips the optimum, the costate equation gains
    ``-dg/dv dv_bound/dW``.
    """
    if headwind or crosswind:
        f, _ = _wind_condition(k, w, lam, v, headwind, crosswind)
        vg = math.sqrt(v * v - crosswind * crosswind) - headwind
        return f / (vg * vg)
    c5, c4, c2, c1, c0 = _coefficients(k, w, lam)
    h, _ = _h_terms(c5, c4, c2, c1, c0, v)
    return h / (v * v)


def ground_speed(airspeed, headwind=0.0, crosswind=0.0):
    """Ground speed along the track, ``sqrt(v^2 - w_c^2) - w_h`` [m/s]: the aircraft crabs
    into the crosswind to hold its track (NaN where the airspeed cannot beat the crosswind)."""
    with np.errstate(invalid="ignore"):
        return np.sqrt(airspeed * airspeed - crosswind * crosswind) - headwind


def min_airspeed_for_headway(headwind: float, crosswind: float) -> float:
    """The airspeed below which the ground speed is not positive: ``sqrt(w_h^2 + w_c^2)``
    against a headwind, ``|w_c|`` otherwise [m/s]."""
    if headwind > 0.0:
        return math.hypot(headwind, crosswind)
    return abs(crosswind)


def _wind_condition(k: _Constants, w, lam, v, headwind, crosswind, sqrt=math.sqrt):
    """``F(v) = N'(v) V(v) - N(v) V'(v)`` and ``F'(v)``: the numerator of ``dg/dv`` for the
    cost per ground metre ``g = N / V`` with ``N = C_t + a D v + Jbar s D`` (USD/s) and the
    ground speed ``V``. In still air ``F`` is exactly ``p(v) / v^2`` of the quintic. (Floats;
    arrays with ``sqrt=np.sqrt``: :func:`wind_conditions`.)"""
    b = k.induced * w * w
    jbar_s = (k.c_w - lam) * k.s
    a, area = k.a, k.drag_area
    iv2 = 1.0 / (v * v)
    d = area * v * v + b * iv2
    d1 = 2.0 * area * v - 2.0 * b * iv2 / v
    d2 = 2.0 * area + 6.0 * b * iv2 * iv2
    n = k.time_cost + a * d * v + jbar_s * d
    n1 = a * (d + v * d1) + jbar_s * d1
    n2 = a * (2.0 * d1 + v * d2) + jbar_s * d2
    r = sqrt(v * v - crosswind * crosswind)
    vg = r - headwind
    vg1 = v / r
    vg2 = -crosswind * crosswind / (r * r * r)
    return n1 * vg - n * vg1, n2 * vg - n * vg2


def _root_wind(k: _Constants, w: float, lam: float, guess: float, headwind: float,
               crosswind: float) -> float:
    """The airspeed where ``F`` of :func:`_wind_condition` changes sign from - to +: Newton's
    method kept inside a bracket that starts at the least airspeed with headway (where ``F``
    is negative: the ground speed vanishes there while the cost rate does not).

    The integrators' inner loop: :func:`_wind_condition` is written out here, with what does
    not depend on the airspeed computed once (the same operations, so the same roots)."""
    lo = min_airspeed_for_headway(headwind, crosswind) * (1.0 + 1e-12)
    hi = math.inf
    v = max(guess, 1.01 * lo + 1e-6)
    b = k.induced * w * w
    jbar_s = (k.c_w - lam) * k.s
    a, area, ct = k.a, k.drag_area, k.time_cost
    cw2 = crosswind * crosswind
    sqrt = math.sqrt
    for _ in range(4 * ROOT_MAXITER):
        iv2 = 1.0 / (v * v)
        d = area * v * v + b * iv2
        d1 = 2.0 * area * v - 2.0 * b * iv2 / v
        d2 = 2.0 * area + 6.0 * b * iv2 * iv2
        n = ct + a * d * v + jbar_s * d
        n1 = a * (d + v * d1) + jbar_s * d1
        n2 = a * (2.0 * d1 + v * d2) + jbar_s * d2
        r = sqrt(v * v - cw2)
        vg = r - headwind
        f = n1 * vg - n * (v / r)
        df = n2 * vg - n * (-cw2 / (r * r * r))
        if f > 0.0:
            hi = v
        elif f < 0.0:
            lo = v
        else:
            return v
        vn = v - f / df if df > 0.0 else math.nan
        if abs(vn - v) <= ROOT_RTOL * vn and lo <= vn <= hi:
            return vn
        if not lo < vn < hi:
            vn = 0.5 * (lo + hi) if hi < math.inf else 2.0 * v
        v = vn
        if hi < math.inf and hi - lo <= ROOT_RTOL * hi:
            return 0.5 * (lo + hi)
    raise ArithmeticError("the optimality condition in wind has no root")


def wind_conditions(k: _Constants, w, lam, v, headwind, crosswind):
    """:func:`_wind_condition` on arrays: ``(F, F')`` (NaN where the airspeed does not beat
    the crosswind)."""
    w, lam, v, headwind, crosswind = np.broadcast_arrays(
        *(np.asarray(x, dtype=float) for x in (w, lam, v, headwind, crosswind)))
    with np.errstate(invalid="ignore"):
        return _wind_condition(k, w, lam, v, headwind, crosswind, sqrt=np.sqrt)


def _roots_wind(k: _Constants, w, lam, guess, headwind, crosswind) -> np.ndarray:
    """:func:`_root_wind` on arrays: the same iteration, element by element, run on all the
    elements still iterating at once."""
    w, lam, guess, headwind, crosswind = (np.array(x, dtype=float) for x in np.broadcast_arrays(
        w, lam, guess, headwind, crosswind))
    lo = np.where(headwind > 0.0, np.hypot(headwind, crosswind), np.abs(crosswind)) * \
        (1.0 + 1e-12)
    hi = np.full(w.shape, math.inf)
    v = np.maximum(guess, 1.01 * lo + 1e-6)
    out = np.full(w.shape, math.nan)
    todo = np.arange(w.size)
    flat = [x.reshape(-1) for x in (w, lam, headwind, crosswind, lo, hi, v)]
    w_, lam_, hw_, cw_, lo_, hi_, v_ = flat
    res = out.reshape(-1)
    for _ in range(4 * ROOT_MAXITER):
        if todo.size == 0:
            return out
        f, df = wind_conditions(k, w_[todo], lam_[todo], v_[todo], hw_[todo], cw_[todo])
        vv, lo_t, hi_t = v_[todo], lo_[todo], hi_[todo]
        hi_t = np.where(f > 0.0, vv, hi_t)
        lo_t = np.where(f < 0.0, vv, lo_t)
        zero = f == 0.0
        with np.errstate(invalid="ignore", divide="ignore"):
            vn = np.where(df > 0.0, vv - f / df, math.nan)
        conv = ~zero & (np.abs(vn - vv) <= ROOT_RTOL * vn) & (lo_t <= vn) & (vn <= hi_t)
        res[todo[zero]] = vv[zero]
        res[todo[conv]] = vn[conv]
        outside = ~(lo_t < vn) | ~(vn < hi_t)
        vn = np.where(outside, np.where(hi_t < math.inf, 0.5 * (lo_t + hi_t), 2.0 * vv), vn)
        tight = ~zero & ~conv & (hi_t < math.inf) & (hi_t - lo_t <= ROOT_RTOL * hi_t)
        res[todo[tight]] = 0.5 * (lo_t + hi_t)[tight]
        lo_[todo], hi_[todo], v_[todo] = lo_t, hi_t, vn
        todo = todo[~(zero | conv | tight)]
    if todo.size:
        raise ArithmeticError("the optimality condition in wind has no root")
    return out


def optimal_airspeed(k: _Constants, w: float, lam: float, guess: float,
                     headwind: float = 0.0, crosswind: float = 0.0) -> float:
    """The pointwise optimum: the airspeed that minimizes the cost per ground metre at weight
    ``w`` [N] and costate ``lam`` [USD/N] (scalars), warm-started at ``guess`` [m/s], in a
    ``headwind`` and ``crosswind`` [m/s] (still air: the quintic, or the closed form).

    This is the one function the integrator asks for the optimal airspeed; a different cost
    per metre (wind, another drag model) changes this function and its helpers only.

    Raises
    ------
    NoOptimum
        When the costate has reached the fuel price (the quintic has no positive root).
    """
    c5, c4, c2, c1, c0 = _coefficients(k, w, lam)
    if c4 < 0.0:  # (c_w - J_W) s < 0
        raise NoOptimum(lam)
    if headwind or crosswind:  # the cost per ground metre: no longer a polynomial
        return _root_wind(k, w, lam, guess, headwind, crosswind)
    if _closed_form(k):  # all-electric: the closed form (paper Remark 1)
        return float(_quartic_root(c2 / c5, c1 / c5))
    return _root_scalar(c5, c4, c2, c1, c0, guess, ROOT_RTOL, ROOT_MAXITER)


def optimal_airspeeds(k: _Constants, w, lam, guess, headwind=None, crosswind=None):
    """:func:`optimal_airspeed` for arrays of weights and costates [m/s] (and of winds)."""
    if headwind is not None and (np.any(headwind) or np.any(crosswind)):
        shape = np.shape(w)
        hw = np.broadcast_to(headwind, shape)
        cw = np.broadcast_to(crosswind, shape)
        c4 = (k.c_w - np.asarray(lam, dtype=float)) * k.s * k.drag_area  # the quintic's
        if np.any(c4 < 0.0):
            raise NoOptimum(float(np.asarray(lam)[c4 < 0.0][0]))
        v = np.asarray(guess, dtype=float) * np.ones(shape)
        windy = (hw != 0.0) | (cw != 0.0)
        if np.any(windy):
            v[windy] = _roots_wind(k, np.asarray(w)[windy], np.asarray(lam)[windy],
                                   v[windy], hw[windy], cw[windy])
        for i in np.nonzero(~windy)[0]:  # calm points of a wind: the quintic's root
            v[i] = optimal_airspeed(k, float(w[i]), float(lam[i]), float(v[i]))
        return v
    if _closed_form(k):
        return _electric_root(k, np.asarray(w, dtype=float))
    return positive_root(_coefficient_array(k, w, lam), guess)


# ------------------------------------------------ past the fuel price, with a lower bound


def cost_per_metre(k: _Constants, w, lam, v, headwind=0.0, crosswind=0.0):
    """The cost per ground metre ``g(v)`` [USD/m] that the pointwise optimum minimizes:
    ``(C_t + a D v + (c_w - J_W) s D) / V`` with the ground speed ``V`` (the airspeed in still
    air)."""
    d = k.drag_area * v * v + k.induced * w * w / (v * v)
    vg = v if not (headwind or crosswind) else math.sqrt(v * v - crosswind * crosswind) - headwind
    return (k.time_cost + k.a * d * v + (k.c_w - lam) * k.s * d) / vg


def _bracketed_root(f, df, lo, hi=math.inf, rtol=ROOT_RTOL, maxiter=4 * ROOT_MAXITER):
    """The root of ``f`` above ``lo`` > 0 where ``f(lo) < 0`` and ``f`` changes sign once on
    ``(lo, hi)`` (``hi`` inf: doubled from ``lo`` until ``f`` is positive): Newton's method with
    derivative ``df``, kept inside the bracket (a geometric bisection when a step leaves it)."""
    if math.isinf(hi):
        hi = 2.0 * lo
        for _ in range(2000):
            if f(hi) > 0.0:
                break
            lo, hi = hi, 2.0 * hi
        else:
            raise ArithmeticError("no sign change found")
    v = hi
    for _ in range(maxiter):
        fv = f(v)
        if fv > 0.0:
            hi = v
        elif fv < 0.0:
            lo = v
        else:
            return v
        d = df(v)
        vn = v - fv / d if d != 0.0 else math.nan
        if abs(vn - v) <= rtol * vn:  # converged (before the bracket: vn may equal v)
            return vn
        if not lo < vn < hi:
            vn = math.sqrt(lo * hi)
        if hi - lo <= rtol * hi:
            return vn
        v = vn
    return 0.5 * (lo + hi)


def _interior_minimum(k: _Constants, w: float, lam: float, lo: float):
    """Past the fuel price (``c_w - J_W < 0``) in still air: the airspeed of the local minimum
    of the cost per metre above ``lo`` (> 0), or None when the cost per metre rises all the way
    from ``lo`` (or, without a price of battery energy, falls without bound).

    ``p(v) = v^4 dg/dv`` has the signs (+, -, 0, -, -, +): ``p'`` has exactly one positive root
    ``v*`` (Descartes), so ``p`` falls, then rises, and has no positive root (``g`` increasing)
    or two, ``v1 < v* < v2``, a local maximum of ``g`` and its one local minimum ``v2``."""
    c5, c4, c2, c1, c0 = _coefficients(k, w, lam)
    if c5 <= 0.0:
        return None

    def p(v):
        return (((c5 * v + c4) * v * v + c2) * v + c1) * v + c0

    def dp(v):
        return ((5.0 * c5 * v + 4.0 * c4) * v * v + 2.0 * c2) * v + c1

    def ddp(v):
        return (20.0 * c5 * v + 12.0 * c4) * v * v + 2.0 * c2

    start = lo
    if p(lo) >= 0.0:
        if dp(lo) >= 0.0:  # lo is past v*: p rises from a non-negative value
            return None
        start = _bracketed_root(dp, ddp, lo)  # v*, the minimum of p
        if p(start) >= 0.0:
            return None
    return _bracketed_root(p, dp, start)


#: Points of the scan for the local minima of the cost per ground metre in wind, past the fuel
#: price.
WIND_SCAN_POINTS = 96


def bounded_airspeed(k: _Constants, w: float, lam: float, lo: float, hi: float,
                     headwind: float = 0.0, crosswind: float = 0.0) -> float:
    """The pointwise optimum past the fuel price (``J_W > c_w``), where the airspeed is bounded
    below by ``lo`` > 0 (stall, or the power limit's low root) and above by ``hi`` (may be inf).

    Past the fuel price, burning fuel to shed weight pays more than it costs, and the cost per
    metre ``g`` falls without bound toward zero airspeed; a lower bound closes that escape, and
    the optimum is the least of ``g`` at the bound, at its interior local minimum, and at the
    upper bound. In still air the local minimum is the larger positive root of the quintic
    (:func:`_interior_minimum`); in wind ``g`` is scanned on a geometric grid and the best
    point refined by golden-section search.

    Raises
    ------
    NoOptimum
        When ``g`` still has no minimum: nothing bounds it above (no price of battery energy
        and no upper bound), or in wind, the lower bound does not keep the ground speed
        positive.
    """
    windy = bool(headwind or crosswind)
    if windy and lo <= min_airspeed_for_headway(headwind, crosswind):
        raise NoOptimum(lam)
    candidates = [lo]
    if math.isfinite(hi):
        candidates.append(hi)
    elif k.a <= 0.0:  # without a priced battery g falls without bound at high airspeed too
        raise NoOptimum(lam)
    if not windy:
        v2 = _interior_minimum(k, w, lam, lo)
        if v2 is not None and v2 < hi:
            candidates.append(v2)
    else:
        candidates.append(_scan_minimum(k, w, lam, lo, hi, headwind, crosswind))
    best = min(candidates, key=lambda v: cost_per_metre(k, w, lam, v, headwind, crosswind))
    return min(max(best, lo), hi)


def _scan_minimum(k, w, lam, lo, hi, headwind, crosswind):
    """The lowest cost per ground metre on ``[lo, hi]`` in wind: a geometric scan, refined by
    golden-section search between the best point's neighbours."""
    top = hi
    if not math.isfinite(top):  # g grows as a A v^2 / V at high airspeed: find where it rises
        top = 4.0 * max(lo, abs(headwind) + abs(crosswind))
        for _ in range(200):
            if cost_per_metre(k, w, lam, 2.0 * top, headwind, crosswind) > \
                    cost_per_metre(k, w, lam, top, headwind, crosswind):
                break
            top *= 2.0
        top *= 2.0
    grid = lo * (top / lo) ** np.linspace(0.0, 1.0, WIND_SCAN_POINTS)
    values = [cost_per_metre(k, w, lam, float(v), headwind, crosswind) for v in grid]
    i = int(np.argmin(values))
    a, b = float(grid[max(i - 1, 0)]), float(grid[min(i + 1, len(grid) - 1)])
    ratio = 0.5 * (math.sqrt(5.0) - 1.0)
    c, d = b - ratio * (b - a), a + ratio * (b - a)
    fc = cost_per_metre(k, w, lam, c, headwind, crosswind)
    fd = cost_per_metre(k, w, lam, d, headwind, crosswind)
    while b - a > ROOT_RTOL * b * 1e3:
        if fc < fd:
            b, d, fd = d, c, fc
            c = b - ratio * (b - a)
            fc = cost_per_metre(k, w, lam, c, headwind, crosswind)
        else:
            a, c, fc = c, d, fd
            d = a + ratio * (b - a)
            fd = cost_per_metre(k, w, lam, d, headwind, crosswind)
    return 0.5 * (a + b)
