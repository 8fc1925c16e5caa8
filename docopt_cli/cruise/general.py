"""The minimum-DOC cruise of a truthful aircraft (issue 22): a battery whose open-circuit
voltage and resistance depend on its charge, with current and voltage limits; battery wear
(per kWh of throughput and by a Woehler curve on the depth of discharge); and the Korn wave
drag. Pontryagin's principle as in the paper, with the charge as a second state.

In the distance domain, with the weight costate ``J_W`` [USD/N] and the charge costate
``J_Q`` [USD/C], the pointwise optimum minimizes the Hamiltonian per ground metre

    G(v) = (C_t + mu I(v) + (c_w - J_W) s D(v)) / V(v),   mu = (C_e + C_wear) V_oc - J_Q

where ``I`` is the smaller root of ``beta D v / eta = (V_oc - I R) I`` (the current that
delivers the terminal power), ``V_oc I`` the chemical power that electricity and throughput
wear are priced on, ``s = g S_fc (1 - beta)`` and ``V`` the ground speed. ``mu`` is the price
of a coulomb drawn: its energy and wear, less the charge's value ``J_Q`` (negative where the
charge is worth keeping: a Woehler cost on the final charge, or a reserve). The costates
obey ``dJ_W/dr = -dG/dW`` and ``dJ_Q/dr = -dG/dQ`` (plus ``-G'(v_b) dv_b/dx`` where a bound
``v_b`` that depends on the state binds) and end at ``J_W = -mu_fuel`` (0, or the fuel floor's
shadow price) and ``J_Q = dPhi/dQ_f - nu`` (``Phi`` the Woehler cost, ``nu`` the reserve's
shadow price). Shooting on ``J_W(0)`` (inner) and ``J_Q(0)`` (outer) meets both.

With the paper's aircraft and costs this is the paper's problem (``V_oc`` constant, ``R = 0``:
``J_Q`` is constant, zero without a reserve, and ``G`` is the quintic's cost per metre);
:func:`~docopt_cli.cruise.solve_cruise` keeps the quintic for those and sends every other
problem here. The pointwise optimum is found numerically (the cost per metre is unimodal in
the airspeed: a posynomial in ``v`` plus the quartic wave-drag rise, below the fuel price and
for a positive ``mu``); past those it is scanned, as
:func:`~docopt_cli.cruise.optimality.bounded_airspeed` does in wind.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field

import numpy as np

from ..aerodynamics import korn_constants, korn_drag_partials, stall_speed
from ..battery import Battery, Table, current_partials, discharge_current, power_limit
from ..cost import fuel_weight_price, woehler_wear
from ..model import CruiseProblem, WaveDrag
from ..propulsion import fuel_weight_rate
from .envelope import EnvelopeEmpty
from .integrate import NoHeadway, WeightExhausted, _first_crossing, _hermite, _nodes, rk4_route
from .optimality import NoOptimum, min_airspeed_for_headway
from .solution import CruiseSolution, Status, _empty_solution, ah, km, status_message

#: Relative tolerance of the pointwise optimum and of the power-limit airspeeds.
POINT_RTOL = 1e-13
#: Largest number of iterations of a pointwise root search.
POINT_MAXITER = 200
#: Points of the scan for the pointwise optimum where the cost per metre may have several
#: local minima (past the fuel price, or a charge worth more than its energy).
SCAN_POINTS = 48
#: Relative first step of the bracket search around the warm start of the pointwise optimum
#: (squared at each further step, or the secant's if nearer): the warm starts of the RK4
#: stages and the profile's samples are within about 1e-5 of the optimum.
UNIMODAL_FIRST_STEP = 2e-5
#: Secant steps of the pointwise search before it keeps to the bracket (Illinois).
SECANT_TRIES = 8
#: A free-charge optimum that ends this fraction of the capacity below the reserve (or empty)
#: is not refined by step doubling: the mission will need the reserve's search or is
#: infeasible, and the profile only says where the battery runs out (trials that overdraw the
#: battery are slow to converge past empty, where the voltage table is extrapolated).
CLEARLY_SHORT = 0.02
#: First and largest number of RK4 steps of the automatic step doubling.
FIRST_STEPS, MAX_STEPS = 16, 1024
#: The step doubling's error target is the solver's ``rtol`` but no tighter than this: where a
#: battery limit starts to bind part-way the airspeed has a kink, RK4 falls to second order,
#: and a 1e-12 target would take thousands of steps for digits far below the model's own
#: (the DOC at 16 steps is within 6e-11 of its limit on the E430 with a current limit).
STEP_RTOL_FLOOR = 1e-10


class ChargePaysOff(Exception):
    """The charge costate exceeds the price of a coulomb's energy and wear: drawing current
    earns money, and without a maximum airspeed the cost per metre has no minimum."""


class BatteryShort(Exception):
    """The battery cannot deliver the power that the slowest admissible airspeed needs.

    Attributes
    ----------
    distance, charge, limit_power, need_power : float
        Where [m], the charge there [C], the terminal power the battery may deliver [W] and
        the least terminal power the envelope's airspeeds need [W].
    limit : str
        The battery limit that binds.
    """

    def __init__(self, distance, charge, limit_power, need_power, limit):
        super().__init__(f"battery short at {distance:g} m")
        self.distance, self.charge = distance, charge
        self.limit_power, self.need_power, self.limit = limit_power, need_power, limit


@dataclass(frozen=True)
class Model:
    """The constants of the general problem, in SI and USD (built by :func:`model_of`)."""

    rho: float
    wing_area: float
    cd0: float
    cd2: float
    drag_area: float  # A = C_D0 rho S / 2 [kg/m]
    induced: float  # K = 2 C_D2 / (rho S) [m/kg]
    sound: float  # speed of sound [m/s] (nan without wave drag or altitude)
    wave: WaveDrag | None
    beta: float
    eta: float
    s: float  # g S_fc (1 - beta) [1/s]
    c_w: float  # C_f e / g [USD/N]
    time_cost: float
    electricity: float  # [USD/J of chemical energy]
    wear: float  # [USD/J of chemical energy]
    battery: Battery
    stall: float | None  # v_min = stall * sqrt(W)
    cap: float
    cap_name: str | None
    max_power: float | None  # propulsive, D v [W]
    korn: tuple[float, float] | None = None  # korn_constants of the wave drag
    #: The last weight's :meth:`powers` (an all-electric aircraft keeps its weight).
    _powers: list = field(default_factory=lambda: [None], init=False, compare=False,
                          repr=False)

    @property
    def charge_price(self) -> float:
        """Price of one joule of chemical energy, electricity and wear [USD/J]."""
        return self.electricity + self.wear

    def powers(self, w: float):
        """``(v_mp, D v at v_mp, at the cap, at the stall speed)`` at weight ``w``: the
        minimum-power airspeed and the propulsive powers [W] the power bounds are compared
        with (inf without a cap, 0 without a stall speed)."""
        last = self._powers[0]
        if last is not None and last[0] == w:
            return last[1]
        v_mp = _minimum_power_airspeed(self, w)
        p_mp = self.drag(v_mp, w)[0] * v_mp
        p_cap = self.drag(self.cap, w)[0] * self.cap if math.isfinite(self.cap) else math.inf
        lo = self.stall * math.sqrt(w) if self.stall is not None else 0.0
        p_lo = self.drag(lo, w)[0] * lo if lo > 0.0 else 0.0
        out = (v_mp, p_mp, p_cap, p_lo)
        self._powers[0] = (w, out)
        return out

    def drag(self, v: float, w: float):
        """``(D, dD/dv, dD/dW, wave drag)`` at airspeed ``v`` and weight ``w``."""
        if self.wave is None:
            par, ind = self.drag_area * v * v, self.induced * w * w / (v * v)
            return par + ind, 2.0 * (par - ind) / v, 2.0 * ind / w, 0.0
        mcrit0, c3 = self.korn if self.korn is not None else korn_constants(
            self.wave.sweep, self.wave.thickness_ratio, self.wave.airfoil_factor)
        return korn_drag_partials(v, w, self.rho, self.wing_area, self.cd0, self.cd2,
                                  self.sound, mcrit0, c3)


def ideal_battery(problem: CruiseProblem) -> Battery:
    """The paper's battery as a :class:`~docopt_cli.battery.Battery`: constant voltage, no
    resistance, no limits."""
    ac = problem.aircraft
    return Battery(Table.constant(ac.battery_voltage), Table.constant(0.0),
                   ac.battery_charge_capacity)


def model_of(problem: CruiseProblem, use_limits: bool = True) -> Model:
    """The general model's constants for ``problem``."""
    ac, c, m = problem.aircraft, problem.costs, problem.mission
    rho, area = m.air_density, ac.wing_area
    sound = m.sound_speed if m.sound_speed is not None else math.nan
    if ac.wave_drag is not None and not math.isfinite(sound):
        raise ValueError("wave_drag needs the mission altitude (speed of sound)")
    battery = ac.battery if ac.battery is not None else ideal_battery(problem)
    stall, cap, cap_name, max_power = None, math.inf, None, None
    if use_limits:
        if ac.cl_max is not None:
            stall = ac.stall_margin * stall_speed(1.0, rho, area, ac.cl_max)
        if ac.max_airspeed is not None:
            cap, cap_name = ac.max_airspeed, "max_airspeed"
        if ac.max_mach is not None:
            if not math.isfinite(sound):
                raise ValueError("max_mach needs the mission altitude (speed of sound)")
            if ac.max_mach * sound < cap:
                cap, cap_name = ac.max_mach * sound, "max_mach"
        max_power = ac.max_power
    else:  # the paper's unconstrained optimum: no limits of the battery either
        battery = dataclasses.replace(battery, max_current=None, min_voltage=None)
    return Model(
        rho=rho, wing_area=area, cd0=ac.cd0, cd2=ac.cd2,
        drag_area=0.5 * ac.cd0 * rho * area, induced=2.0 * ac.cd2 / (rho * area),
        sound=sound, wave=ac.wave_drag,
        korn=None if ac.wave_drag is None else korn_constants(
            ac.wave_drag.sweep, ac.wave_drag.thickness_ratio, ac.wave_drag.airfoil_factor),
        beta=ac.hybridization, eta=ac.electrical_efficiency,
        s=fuel_weight_rate(1.0, ac.tsfc, ac.hybridization, m.gravity),
        c_w=fuel_weight_price(c.fuel, ac.fuel_heating_value, m.gravity),
        time_cost=c.time, electricity=c.electricity, wear=c.battery_wear, battery=battery,
        stall=stall, cap=cap, cap_name=cap_name, max_power=max_power)


# ------------------------------------------------------------------ the pointwise optimum


class _Point:
    """The battery and the bounds at one charge and weight, and the cost per ground metre as
    a function of the airspeed."""

    __slots__ = (
        "calm",
        "cw",
        "dpb",
        "dr",
        "dvoc",
        "hw",
        "jbar_s",
        "jq",
        "jw",
        "m",
        "mu",
        "pb",
        "pb_name",
        "r",
        "voc",
        "w",
    )

    def __init__(self, m: Model, w, q, jw, jq, hw, cw, piece=None):
        self.m, self.w, self.jw, self.jq, self.hw, self.cw = m, w, jw, jq, hw, cw
        self.calm = not (hw or cw)
        self.voc, self.dvoc, self.r, self.dr = m.battery.state(q, piece)
        self.mu = m.charge_price * self.voc - jq
        self.jbar_s = (m.c_w - jw) * m.s
        # The propulsive power bound D v <= pb: the aircraft's max_power and what the battery
        # may deliver at this charge (terminal power eta / beta of the propulsive power).
        pb, dpb, name = math.inf, 0.0, None
        if m.beta > 0.0:
            p_lim, dp_lim, lim_name = power_limit(m.battery, self.voc, self.r, self.dvoc,
                                                  self.dr)
            if math.isfinite(p_lim):
                pb, dpb, name = m.eta * p_lim / m.beta, m.eta * dp_lim / m.beta, lim_name
        if m.max_power is not None and m.max_power < pb:
            pb, dpb, name = m.max_power, 0.0, "max_power"
        self.pb, self.dpb, self.pb_name = pb, dpb, name

    def ground(self, v):
        """``(V, dV/dv)``."""
        if self.calm:
            return v, 1.0
        r = math.sqrt(v * v - self.cw * self.cw)
        return r - self.hw, v / r

    def terms(self, v, drag=None):
        """``(N, dN/dv, D, dD/dv, dD/dW, I, dI/dP, wave)`` at airspeed ``v``: ``N`` the cost
        rate [USD/s] whose ratio to the ground speed is ``G`` (``drag``: ``m.drag(v, w)`` if
        known)."""
        m = self.m
        d, d_v, d_w, wave = m.drag(v, self.w) if drag is None else drag
        p = m.beta * d * v / m.eta
        i = discharge_current(p, self.voc, self.r) if p > 0.0 else 0.0
        den = self.voc - 2.0 * self.r * i
        i_p = 1.0 / den if den > 0.0 else math.inf  # at the matched load dI/dP is unbounded
        n = m.time_cost + self.mu * i + self.jbar_s * d
        n_v = self.mu * i_p * m.beta / m.eta * (d + v * d_v) + self.jbar_s * d_v
        return n, n_v, d, d_v, d_w, i, i_p, wave

    def cost(self, v):
        """``G(v)`` [USD/m]."""
        return self.terms(v)[0] / self.ground(v)[0]

    def slope(self, v):
        """``F(v) = N' V - N V'``, of the sign of ``dG/dv`` (``dG/dv = F / V^2``); +inf past
        the battery's maximum power (beyond the optimum, which the bound then holds)."""
        m = self.m
        drag = m.drag(v, self.w)
        if self.r > 0.0 and m.beta > 0.0:
            if 4.0 * self.r * m.beta * drag[0] * v / m.eta > self.voc * self.voc:
                return math.inf
        n, n_v = self.terms(v, drag)[:2]
        vg, vg_v = self.ground(v)
        return n_v * vg - n * vg_v

    def power_root(self, high: bool, guess: float) -> float:
        """The airspeed where ``D v`` equals the bound ``pb``, above (``high``) or below the
        minimum-power airspeed: Newton's method on ``D v - pb``, kept in a bracket."""
        m, w, pb = self.m, self.w, self.pb

        def f(v):
            d, d_v = m.drag(v, w)[:2]
            return d * v - pb, d + v * d_v

        # Bracket: the minimum-power airspeed (where d(Dv)/dv = 0) splits the two roots.
        lo, hi = _minimum_power_airspeed(m, w), math.inf
        if not high:
            lo, hi = 0.0, lo
        v = min(max(guess, lo * (1 + 1e-9)), hi * (1 - 1e-9)) if math.isfinite(hi) else \
            max(guess, 1.5 * lo)
        for _ in range(POINT_MAXITER):
            fv, dfv = f(v)
            # f rises with v above the minimum-power airspeed, falls below it
            if (fv > 0.0) == high:
                hi = v
            else:
                lo = v
            vn = v - fv / dfv if dfv != 0.0 else math.nan
            if abs(vn - v) <= POINT_RTOL * v:
                return vn
            if not lo < vn < hi:
                vn = 0.5 * (lo + hi) if math.isfinite(hi) else 2.0 * v
            v = vn
        return v


def _minimum_power_airspeed(m: Model, w: float) -> float:
    """The airspeed of least propulsive power ``D v`` at weight ``w`` (``(K W^2 / 3A)^(1/4)``
    for the parabolic polar; the root of ``D + v dD/dv`` with wave drag)."""
    v = (m.induced * w * w / (3.0 * m.drag_area)) ** 0.25
    if m.wave is None or m.drag(v, w)[3] == 0.0:  # below the critical Mach: the polar's
        return v
    lo, hi = 0.0, math.inf
    for _ in range(POINT_MAXITER):
        d, d_v = m.drag(v, w)[:2]
        g = d + v * d_v
        if g > 0.0:
            hi = v
        else:
            lo = v
        if math.isfinite(hi) and hi - lo <= POINT_RTOL * hi:
            break
        v = 0.5 * (lo + hi) if math.isfinite(hi) else 2.0 * v
    return v


class Optimum:
    """The pointwise optimum at one point: the airspeed, the bound that binds (if any) and its
    derivatives in weight and charge, and what the rates need."""

    __slots__ = ("db_q", "db_w", "name", "point", "terms", "v", "vg")

    def __init__(self, v, name, db_w, db_q, point, terms, vg):
        self.v, self.name, self.db_w, self.db_q = v, name, db_w, db_q
        self.point, self.terms, self.vg = point, terms, vg


def pointwise(m: Model, w, q, jw, jq, guess, hw=0.0, cw=0.0, where=0.0,
              piece=None) -> Optimum:
    """The airspeed that minimizes ``G`` within the envelope at weight ``w``, charge ``q`` and
    costates ``jw``, ``jq``, warm-started at ``guess`` [m/s], in the wind ``hw``, ``cw``.

    ``piece`` [C]: a charge whose pieces of the battery's tables are used (the rates on one
    side of a corner; :meth:`~docopt_cli.battery.Battery.state`).

    Raises
    ------
    EnvelopeEmpty, BatteryShort
        When no airspeed is admissible (``where`` is the distance, for the message).
    NoOptimum, ChargePaysOff
        When the cost per metre has no minimum.
    """
    pt = _Point(m, w, q, jw, jq, hw, cw, piece)
    lo_name: str | None
    lo, lo_name, lo_dw, lo_dq = 0.0, None, 0.0, 0.0
    if m.stall is not None:
        lo, lo_name, lo_dw = m.stall * math.sqrt(w), "stall", 0.5 * m.stall / math.sqrt(w)
    hi, hi_name, hi_dw, hi_dq = m.cap, m.cap_name, 0.0, 0.0
    if math.isfinite(pt.pb):
        v_mp, p_mp, p_cap, p_lo = m.powers(w)
        if p_mp >= pt.pb:
            if pt.pb_name == "max_power":
                raise EnvelopeEmpty(where, w)
            raise BatteryShort(where, q, pt.pb * m.beta / m.eta, p_mp * m.beta / m.eta,
                               pt.pb_name)
        # Each power root only where it may bind: beyond a cap or a stall speed that the power
        # allows, D v (monotone on either side of v_mp) keeps below the bound. The high root
        # is found only if the optimum without it lies beyond it (G is unimodal).
        high_bound = not (math.isfinite(hi) and p_cap <= pt.pb)
        if lo < v_mp and (lo <= 0.0 or p_lo > pt.pb):
            vl = pt.power_root(False, min(guess, v_mp))
            if vl > lo:
                d, d_v, d_w = m.drag(vl, w)[:3]
                den = d + vl * d_v
                lo, lo_name, lo_dw, lo_dq = vl, pt.pb_name, -vl * d_w / den, pt.dpb / den
        elif lo >= v_mp and p_lo > pt.pb:
            # The minimum airspeed (stall) lies past the power the bound allows: D v only
            # rises from there, so no admissible airspeed has the power.
            if pt.pb_name == "max_power":
                raise EnvelopeEmpty(where, w)
            raise BatteryShort(where, q, pt.pb * m.beta / m.eta, p_lo * m.beta / m.eta,
                               pt.pb_name)
    if not pt.calm:
        headway = min_airspeed_for_headway(hw, cw)
        if lo <= headway:
            lo, lo_name, lo_dw, lo_dq = headway * (1.0 + 1e-12), None, 0.0, 0.0
            if hi <= lo:
                raise NoHeadway(where, hi, hw, cw)
    if lo > hi:
        raise EnvelopeEmpty(where, w)
    if math.isfinite(pt.pb) and high_bound and not (pt.jbar_s >= 0.0 and pt.mu >= 0.0):
        hi, hi_name, hi_dw, hi_dq = _high_power_bound(pt, w, guess, v_mp, hi, hi_name)
        high_bound = False
    if pt.jbar_s >= 0.0 and pt.mu >= 0.0:
        v = _unimodal(pt, lo, hi, guess)
        if math.isfinite(pt.pb) and high_bound and m.drag(v, w)[0] * v > pt.pb:
            hi, hi_name, hi_dw, hi_dq = _high_power_bound(pt, w, v, v_mp, hi, hi_name)
            v = hi
    else:
        v = _scanned(pt, lo, hi, lo_name is not None)
    name: str | None
    if v <= lo and lo_name is not None:
        v, name, db_w, db_q = lo, lo_name, lo_dw, lo_dq
    elif v >= hi:
        v, name, db_w, db_q = hi, hi_name, hi_dw, hi_dq
        if name == "battery_max_power":
            # At the matched load dI/dP is unbounded: an optimum there draws current for its
            # own sake (a charge worth less than nothing), a trial the shooting must leave.
            raise ChargePaysOff()
    else:
        name, db_w, db_q = None, 0.0, 0.0
    return Optimum(v, name, db_w, db_q, pt, pt.terms(v), pt.ground(v)[0])


def _high_power_bound(pt: _Point, w: float, guess: float, v_mp: float, hi: float,
                      hi_name: str | None):
    """The upper bound ``(v, name, dv/dW, dv/dQ)`` with the power limit's high root."""
    m = pt.m
    vh = pt.power_root(True, max(guess, v_mp))
    if vh >= hi:
        return hi, hi_name, 0.0, 0.0
    d, d_v, d_w = m.drag(vh, w)[:3]
    den = d + vh * d_v
    return vh, pt.pb_name, -vh * d_w / den, pt.dpb / den


def _unimodal(pt: _Point, lo: float, hi: float, guess: float) -> float:
    """The root of ``F`` (the minimum of ``G``) in ``[lo, hi]``, or the end where ``G`` rises
    (lo) or falls (hi) throughout: a bracket grown from ``guess``, then the Illinois method."""
    v = min(max(guess, lo), hi) if math.isfinite(hi) else max(guess, lo)
    if v <= 0.0:
        v = 1.0
    f = pt.slope(v)
    if f == 0.0:
        return v
    step = 1.0 + UNIMODAL_FIRST_STEP
    a, fa = v, f
    prev: tuple[float, float] | None = None
    for _ in range(POINT_MAXITER):
        b = a / step if f > 0.0 else a * step
        if prev is not None and fa != prev[1]:
            # The secant through the last two points, a fifth past its root, if that is
            # nearer than the geometric step (and on the way to the root).
            x = a + 1.2 * fa * (prev[0] - a) / (fa - prev[1])
            if (x - a) * (b - a) > 0.0 and abs(x - a) < abs(b - a):
                b = x
        if f > 0.0 and b <= lo:
            if lo <= 0.0:
                b = 0.5 * a
            else:
                fb = pt.slope(lo)
                if fb >= 0.0:
                    return lo
                b = lo
                break
        if f < 0.0 and b >= hi:
            fb = pt.slope(hi)
            if fb <= 0.0:
                return hi
            b = hi
            break
        fb = pt.slope(b)
        if (fb > 0.0) != (f > 0.0):
            break
        prev = (a, fa)
        a, fa = b, fb
        step *= step
    else:
        raise ArithmeticError("the pointwise optimum has no bracket")
    if fb == 0.0:
        return b
    # On [x0, x1] with f(x0) < 0 < f(x1): the secant through the two points of least |f| so
    # far while it falls inside the bracket (superlinear even when one end of the bracket
    # stays far from the root), else the Illinois step on the bracket's ends.
    (x0, f0), (x1, f1) = sorted(((a, fa), (b, fb)), key=lambda t: t[1])
    near = sorted(((a, fa), (b, fb)), key=lambda t: abs(t[1]))
    side = 0
    previous = math.inf
    for k in range(POINT_MAXITER):
        (p, fp), (r, fr) = near
        x = p - fp * (p - r) / (fp - fr) if k < SECANT_TRIES and math.isfinite(fr) and \
            fp != fr else math.nan
        if not x0 < x < x1:
            x = x1 - f1 * (x1 - x0) / (f1 - f0) if math.isfinite(f1) else 0.5 * (x0 + x1)
        if abs(x1 - x0) <= POINT_RTOL * abs(x) or abs(x - previous) <= POINT_RTOL * abs(x):
            return x
        previous = x
        fx = pt.slope(x)
        if fx == 0.0:
            return x
        near = sorted((*near, (x, fx)), key=lambda t: abs(t[1]))[:2]
        if fx < 0.0:
            x0, f0 = x, fx
            if side == -1:
                f1 *= 0.5
            side = -1
        else:
            x1, f1 = x, fx
            if side == 1:
                f0 *= 0.5
            side = 1
    return 0.5 * (x0 + x1)


def _scanned(pt: _Point, lo: float, hi: float, bounded_below: bool) -> float:
    """The least ``G`` on ``[lo, hi]`` where it may have several local minima (past the fuel
    price, or a charge worth more than its energy): a geometric scan for the best region, the
    root of ``F`` there (Illinois) where it is interior, then the least of it and the ends."""
    if not bounded_below and pt.jbar_s < 0.0:
        raise NoOptimum(pt.jw)  # burning fuel at vanishing airspeed pays without bound
    if not math.isfinite(hi):
        if pt.mu < 0.0:
            raise ChargePaysOff()
        top = 4.0 * max(lo, 1.0)
        for _ in range(200):
            if pt.cost(2.0 * top) > pt.cost(top):
                break
            top *= 2.0
        top *= 2.0
    else:
        top = hi
    grid = lo * (top / lo) ** np.linspace(0.0, 1.0, SCAN_POINTS) if lo > 0.0 else \
        np.linspace(top / SCAN_POINTS, top, SCAN_POINTS)
    values = [pt.cost(float(v)) for v in grid]
    i = int(np.argmin(values))
    candidates = [float(grid[i])]
    if lo > 0.0:
        candidates.append(lo)
    if math.isfinite(hi):
        candidates.append(hi)
    # The local minimum near the best grid point lies in the interval on either side of it
    # (the best point may be an end of the grid, with the minimum just inside).
    for a, b in ((i - 1, i), (i, i + 1)):
        if a >= 0 and b < len(grid):
            x0, x1 = float(grid[a]), float(grid[b])
            if pt.slope(x0) < 0.0 < pt.slope(x1):
                candidates.append(_unimodal(pt, x0, x1, 0.5 * (x0 + x1)))
    return min(candidates, key=pt.cost)


def rates(opt: Optimum, store: bool):
    """Distance derivatives at a pointwise optimum: ``(dW, dQ, dJ_W, dJ_Q)`` and, with
    ``store``, ``(dt, d doc_time, d doc_electricity, d doc_wear, d doc_fuel, d loss)``."""
    pt, m = opt.point, opt.point.m
    n, n_v, d, _, d_w, i, i_p, _ = opt.terms
    vg, v = opt.vg, opt.v
    # dG/dW and dG/dQ at fixed airspeed (the ground speed depends on neither)
    _, i_v, i_r = current_partials(i, pt.voc, pt.r)
    p_w = m.beta * v * d_w / m.eta
    n_w = pt.mu * i_p * p_w + pt.jbar_s * d_w
    i_q = i_v * pt.dvoc + i_r * pt.dr
    n_q = m.charge_price * (pt.dvoc * i + pt.voc * i_q) - pt.jq * i_q
    djw, djq = -n_w / vg, -n_q / vg
    if opt.name is not None:  # on a bound v_b(W, Q): the chain rule through it
        vgv = pt.ground(v)[1]
        g_v = (n_v * vg - n * vgv) / (vg * vg)
        djw -= g_v * opt.db_w
        djq -= g_v * opt.db_q
    iv = 1.0 / vg
    out = (-m.s * d * iv, -i * iv, djw, djq)
    if not store:
        return out
    chem = pt.voc * i
    return out + (iv, m.time_cost * iv, m.electricity * chem * iv, m.wear * chem * iv,
                  m.c_w * m.s * d * iv, pt.r * i * i * iv)


# --------------------------------------------------------------------------- integration


def _crossed(breaks, q0: float, q1: float):
    """The breakpoint charge [C] between ``q0`` and ``q1`` (the first from ``q0``), or None."""
    if not breaks or q0 == q1:
        return None
    lo, hi = min(q0, q1), max(q0, q1)
    inside = [b for b in breaks if lo < b < hi]
    if not inside:
        return None
    return max(inside) if q1 < q0 else min(inside)


def integrate(m: Model, y0, length: float, steps: int, v0: float, store: bool, wind=None):
    """RK4 in distance on ``(W, Q, J_W, J_Q)``, with the quadratures when ``store``.

    Returns the final state and, with ``store``, ``(ys, dys, vs, nodes, dys_end)`` as
    :func:`~docopt_cli.cruise.integrate._integrate` does (columns ``W, Q, J_W, J_Q, t,
    doc_time, doc_electricity, doc_wear, doc_fuel, loss``)."""
    calm = wind is None or wind.is_calm
    joints: tuple[float, ...] = () if calm or wind is None else wind.joints
    nodes = _nodes(length, steps, joints)
    # A wind that changes in time is read at the time the aircraft is there: the time (index
    # 4) is then a state of the shooting too.
    timed = not calm and wind is not None and wind.timed
    at = (lambda x, t: (0.0, 0.0)) if calm or wind is None else \
        wind.scalar if timed else (lambda x, t: wind.at(x))
    piecewise = wind is not None and bool(wind.breaks)
    ns = 5 if timed else 4  # the states a stage's prediction carries
    lo = hi = 0.0
    breaks = m.battery.breakpoints

    nudge = 1e-9 * m.battery.charge_capacity
    corner = 0.0  # the breakpoint being crossed

    def stage(x, y, v, side=0):
        """The optimum and the rates at ``x``; at a breakpoint crossing, ``side`` (+1 above,
        -1 below) says which piece of the tables to use. The piece is named, not found from
        the charge: a stage's predicted charge at the end of the step to the corner may lie
        a little past it (by much more than a rounding nudge), and the other piece's slope
        there makes the step first order."""
        w, q, jw, jq = y[0], y[1], y[2], y[3]
        if w <= 0.0:
            raise WeightExhausted(x)
        hw, cw = at(0.5 * (lo + hi) if piecewise else x, y[4] if timed else 0.0)
        piece = corner + side * nudge if side else None
        opt = pointwise(m, w, q, jw, jq, v, hw, cw, x, piece=piece)
        out = rates(opt, store)
        return opt.v, (out + (1.0 / opt.vg,) if timed and not store else out)

    n = 10 if store else ns
    y = [*y0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0][:n]
    count = len(nodes) - 1
    # Stored node values, slopes at the start and at the end of each interval, airspeeds, and
    # the nodes themselves (a breakpoint crossing adds one).
    ys: list = []
    dys: list = []
    dys_end: list = []
    vs: list = []
    xs: list = []
    v = v0

    def rk4(x, h, y, v, k1=None, first=0, last=0):
        if k1 is None:
            v, k1 = stage(x, y, v, first)
        v2, k2 = stage(x + 0.5 * h, [y[i] + 0.5 * h * k1[i] for i in range(ns)], v)
        v3, k3 = stage(x + 0.5 * h, [y[i] + 0.5 * h * k2[i] for i in range(ns)], v2)
        _, k4 = stage(x + h, [y[i] + h * k3[i] for i in range(ns)], v3, last)
        return [y[i] + h / 6.0 * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i]) for i in range(n)]

    for j in range(count):
        x, h = nodes[j], nodes[j + 1] - nodes[j]
        lo, hi = x, x + h
        v, k1 = stage(x, y, v)
        if store:
            ys.append(y)
            dys.append(k1)
            vs.append(v)
            xs.append(x)
        y_new = rk4(x, h, y, v, k1)
        crossed = _crossed(breaks, y[1], y_new[1])
        if crossed is not None:
            corner = crossed
            # A breakpoint of the battery's tables: the rates have a kink there, which a step
            # across it integrates to second order only. Step to the crossing (placed by the
            # secant on the charge, twice) and on from it.
            theta = (y[1] - crossed) / (y[1] - y_new[1])
            for _ in range(2):
                q_theta = rk4(x, theta * h, y, v, k1, last=1)[1]
                slope = (q_theta - y[1]) / theta
                if slope >= 0.0:
                    break
                theta = min(max((crossed - y[1]) / slope, 1e-9), 1.0 - 1e-9)
            y_mid = rk4(x, theta * h, y, v, k1, last=1)
            if store:  # the crossing as a node of the dense output: slopes on either side
                dys_end.append(stage(x + theta * h, y_mid, v, 1)[1])
                v_mid, k_mid = stage(x + theta * h, y_mid, v, -1)
                ys.append(y_mid)
                dys.append(k_mid)
                vs.append(v_mid)
                xs.append(x + theta * h)
            y_new = rk4(x + theta * h, (1.0 - theta) * h, y_mid, v, first=-1)
        y = y_new
        if store:
            dys_end.append(stage(x + h, y, v)[1])
    if not store:
        return y, None
    v, kn = stage(length, y, v)
    ys.append(y)
    dys.append(kn)
    vs.append(v)
    xs.append(length)
    return y, (np.array(ys), np.array(dys), np.array(vs), np.array(xs), np.array(dys_end))


# ------------------------------------------------------------------------------ shooting


def _woehler(problem: CruiseProblem, final_charge: float):
    """``(Phi, dPhi/dQ_f)``: the Woehler wear of the flight [USD] and its slope in the final
    charge [USD/C] (0 without a Woehler cost)."""
    wo = problem.costs.woehler
    if wo is None:
        return 0.0, 0.0
    cap = problem.aircraft.battery_charge_capacity
    depth = (problem.mission.depth_origin - final_charge) / cap
    wear, slope = woehler_wear(depth, wo.pack_price, wo.cycle_life, wo.at_depth, wo.exponent)
    return wear, -slope / cap


class _Failed(Exception):
    """A trial costate the route cannot be flown with; ``side`` says which way the root lies
    (+1: larger, -1: smaller, 0: unknown)."""

    def __init__(self, side: int, cause: Exception):
        super().__init__(str(cause))
        self.side, self.cause = side, cause


def _bracket(fn, x0: float, scale: float, tol: float, maxiter: int, limit=None):
    """The root of the increasing ``fn`` near ``x0``: a bracket grown by doubling steps of
    ``scale`` (failures, :class:`_Failed`, count as the side they name), then the Illinois
    method, bisecting toward failed ends. Returns ``(x, value)`` or raises the last failure
    when no root is bracketed.

    ``limit``: where failures "too large" begin, if known (the fuel price for the weight
    costate). The first such failure tries just below it: a value still negative there puts
    the root beyond it (the failure is raised at once, instead of after the ~50 halvings that
    bisection toward the limit needs)."""
    evaluations = 0
    probed = limit is None

    def ev(x):
        nonlocal evaluations, probed
        evaluations += 1
        try:
            return fn(x), None
        except _Failed as exc:
            if exc.side < 0 and not probed:
                probed = True
                x_limit = limit * (1.0 - 1e-9) if limit > 0 else limit - 1e-9 * abs(limit)
                if x_limit < x:
                    try:
                        f_limit = fn(x_limit)
                    except _Failed:
                        return None, exc
                    evaluations += 1
                    if f_limit < 0:
                        raise exc.cause from None  # short even at the limit: no root
            return None, exc

    # (x, f) with f < 0 at lo, f > 0 at hi; f None for a failure
    lo: tuple[float, float | None] | None = None
    hi: tuple[float, float | None] | None = None
    def placed(x, f, err):
        """Which end ``x`` replaces: -1 the lower (f < 0, or a failure below the root), +1
        the upper. A failure that names no side, with one end known, is taken to lie beyond
        the root from it (the region that cannot be flown starts past the root); with no end
        known it is raised."""
        if f is not None:
            return -1 if f < 0 else 1
        if err.side == 0:
            if (lo is None) == (hi is None):
                raise err.cause
            return 1 if lo is not None else -1
        return -1 if err.side > 0 else 1

    f, err = ev(x0)
    if f is not None and abs(f) <= tol:
        return x0, f
    if placed(x0, f, err) < 0:
        lo = (x0, f)
    else:
        hi = (x0, f)
    # A terminal costate moves about one for one with its initial value (its equation is
    # nearly a shift): the first step is the residual itself, a little more so that it
    # brackets; the doubling steps of ``scale`` after it.
    step = 1.05 * abs(f) if f is not None and f != 0.0 else scale
    last_err = err
    while (lo is None or hi is None) and evaluations < maxiter:
        x = (hi[0] - step) if lo is None and hi is not None else \
            (lo[0] + step if lo is not None else x0)
        step *= 2.0
        f, err = ev(x)
        if f is not None and abs(f) <= tol:
            return x, f
        last_err = err if f is None else last_err
        if placed(x, f, err) < 0:
            lo = (x, f)
        else:
            hi = (x, f)
    if lo is None or hi is None:
        raise (last_err.cause if last_err is not None else ArithmeticError("no bracket"))
    side = 0
    while evaluations < maxiter:
        assert lo is not None and hi is not None
        (a, fa), (b, fb) = lo, hi
        if fa is not None and fb is not None and fb != fa:
            x = b - fb * (b - a) / (fb - fa)
            if not a < x < b:
                x = 0.5 * (a + b)
        else:
            x = 0.5 * (a + b)
        if abs(b - a) <= 1e-15 * max(abs(a), abs(b), scale):
            if fa is None or fb is None:
                raise last_err.cause if last_err is not None else ArithmeticError("no root")
            return x, min(fa, fb, key=abs)
        f, err = ev(x)
        if f is not None and abs(f) <= tol:
            return x, f
        if f is None:
            last_err = err
            if placed(x, f, err) < 0:
                lo = (x, None)
            else:
                hi = (x, None)
            side = 0
            continue
        if f < 0:
            lo = (x, f)
            if side == -1 and hi[1] is not None:
                hi = (hi[0], 0.5 * hi[1])
            side = -1
        else:
            hi = (x, f)
            if side == 1 and lo[1] is not None:
                lo = (lo[0], 0.5 * lo[1])
            side = 1
    raise ArithmeticError("the shooting did not converge")


@dataclass
class _Shot:
    """A converged shooting: the initial costates, the final state and the iterations."""

    jw0: float
    jq0: float
    end: list
    iterations: int


def _shoot_both(problem: CruiseProblem, m: Model, steps: int, v0: float, target_w: float,
                reserve: float | None, rtol: float, maxiter: int,
                guess: _Shot | None) -> _Shot:
    """``J_W(0)`` and ``J_Q(0)`` such that ``J_W(r_f) = target_w`` and either ``J_Q(r_f) =
    dPhi/dQ_f`` (``reserve`` None: the final charge is free) or ``Q(r_f) = reserve`` (a
    binding reserve, whose shadow price is then ``dPhi/dQ_f - J_Q(r_f)``).

    From a converged ``guess`` (the previous step count's), Newton's method on both at once;
    otherwise, or when Newton stalls, the weight costate by an inner search for each trial
    charge costate (robust: each search is a bracketed root of an increasing function)."""
    mission = problem.mission
    y_w, y_q = mission.initial_weight, mission.initial_charge
    scale_w = m.c_w if m.c_w > 0 else 1.0
    scale_q = max(m.charge_price * m.battery.state(y_q)[0], 1e-12)
    cap_q = problem.aircraft.battery_charge_capacity
    count = [0]

    def run(jw0, jq0):
        count[0] += 1
        try:
            return integrate(m, (y_w, y_q, jw0, jq0), mission.distance, steps, v0, False,
                             mission.wind)[0]
        except ChargePaysOff as exc:
            raise _Failed(-1, exc) from None
        except NoOptimum as exc:  # J_W past the fuel price, nothing bounds the airspeed below
            raise _Failed(-1, exc) from None

    def charge_residual(end):
        """Increasing in J_Q(0), scaled like J_Q."""
        if reserve is None:
            return end[3] - _woehler(problem, end[1])[1]
        return (reserve - end[1]) / cap_q * scale_q

    if guess is not None:
        shot = _newton(run, charge_residual, guess, target_w, scale_w, scale_q, rtol, m.s)
        if shot is not None:
            return _Shot(shot[0], shot[1], shot[2], count[0])

    def run_shift(end, shift):
        out = list(end)
        out[2] += shift
        return out

    def inner(jq0, jw_guess):
        """The J_W(0) that ends J_W at its target, for this J_Q(0)."""
        if m.s == 0.0:  # no fuel: J_W does not act on the optimum and shifts as a constant
            end = run(0.0, jq0)
            return target_w - end[2], run_shift(end, target_w - end[2])

        def terminal(jw0):
            try:
                return run(jw0, jq0)[2] - target_w
            except _Failed as exc:  # J_W(0) too large, or (side 0) the charge pays off
                raise _Failed(-1 if isinstance(exc.cause, NoOptimum) else 0,
                              exc.cause) from None

        jw0, _ = _bracket(terminal, jw_guess, 0.5 * scale_w, rtol * scale_w, maxiter,
                          limit=m.c_w)
        return jw0, run(jw0, jq0)

    state: dict = {}

    def outer(jq0):
        jw_guess = state.get("jw0", guess.jw0 if guess is not None else 0.0)
        try:
            jw0, end = inner(jq0, jw_guess)
        except NoOptimum as exc:  # J_W reached the fuel price: the charge is too dear, and
            raise _Failed(1, exc) from None  # the root lies at a larger J_Q(0)
        except (ChargePaysOff, BatteryShort) as exc:  # the charge too cheap: a smaller one
            raise _Failed(-1, exc) from None
        except _Failed as exc:
            raise _Failed(-1 if isinstance(exc.cause, ChargePaysOff) else 1, exc.cause) \
                from None
        state.update(jq0=jq0, jw0=jw0, end=end)
        return charge_residual(end)

    jq_guess = guess.jq0 if guess is not None else 0.0
    jq0, _ = _bracket(outer, jq_guess, 0.25 * scale_q, rtol * scale_q, 4 * maxiter)
    if state.get("jq0") == jq0:
        jw0, end = state["jw0"], state["end"]
    else:
        jw0, end = inner(jq0, state.get("jw0", 0.0))
    return _Shot(jw0, jq0, end, count[0])


#: Newton iterations of the two-costate shooting from a converged guess before it gives way to
#: the nested searches.
NEWTON_MAXITER = 8


def _newton(run, charge_residual, guess: _Shot, target_w, scale_w, scale_q, rtol, s):
    """Newton's method on ``(J_W(0), J_Q(0))`` from ``guess``, with a forward-difference
    Jacobian and halving steps; ``(jw0, jq0, end)`` or None when it does not converge. Without
    fuel (``s`` 0) J_W does not act on the optimum: a secant on J_Q(0) alone, J_W shifted."""
    scales = np.array([scale_w, scale_q])

    def residual(x):
        try:
            end = run(float(x[0]), float(x[1]))
        except (_Failed, EnvelopeEmpty, BatteryShort, WeightExhausted, NoHeadway,
                ArithmeticError, ValueError):
            return None, None
        if s == 0.0:
            end = list(end)
            end[2] = target_w  # shifted: J_W(0) becomes target_w - (J_W(r_f) - J_W(0))
        return np.array([end[2] - target_w, charge_residual(end)]) / scales, end

    x = np.array([guess.jw0, guess.jq0])
    r, end = residual(x)
    if r is None:
        return None
    for _ in range(NEWTON_MAXITER):
        if np.all(np.abs(r) <= rtol):
            break
        jac = np.empty((2, 2))
        for k in range(2):
            h = 1e-7 * scales[k] if s > 0.0 or k == 1 else 0.0
            if h == 0.0:
                jac[:, k] = (1.0, 0.0)
                continue
            xk = x.copy()
            xk[k] += h
            rk, _ = residual(xk)
            if rk is None:
                return None
            jac[:, k] = (rk - r) / h
        try:
            dx = np.linalg.solve(jac, -r)
        except np.linalg.LinAlgError:
            return None
        t = 1.0
        for _ in range(6):
            rn, end_n = residual(x + t * dx)
            if rn is not None and np.linalg.norm(rn) < np.linalg.norm(r):
                break
            t *= 0.5
        else:
            return None
        x, r, end = x + t * dx, rn, end_n
    else:
        if not np.all(np.abs(r) <= rtol):
            return None
    jw0 = float(x[0])
    if s == 0.0:  # the J_W that ends at its target: shift by the run's own J_W(r_f)
        raw = run(jw0, float(x[1]))
        jw0 += target_w - raw[2]
        end = list(raw)
        end[2] = target_w
    return jw0, float(x[1]), end


def solve_general(problem: CruiseProblem, *, steps: int | None = None, points: int = 301,
                  rtol: float = 1e-12, maxiter: int = 50, limits: bool = True
                  ) -> CruiseSolution:
    """The minimum-DOC cruise with the general model (the arguments of
    :func:`~docopt_cli.cruise.solve_cruise`): the fuel floor's shadow price is searched as
    there; a binding reserve holds the final charge (its shadow price read off the charge
    costate). Floating-point overflow in a trial (absurd inputs) is a failed trial, not a
    warning: the results are checked for finite values."""
    with np.errstate(over="ignore", invalid="ignore", divide="ignore"):
        return _solve_general(problem, steps, points, rtol, maxiter, limits)


def _solve_general(problem: CruiseProblem, steps, points, rtol, maxiter, limits
                   ) -> CruiseSolution:
    from .solve import _root_increasing, _weight_floor

    m = model_of(problem, limits)
    mission, ac = problem.mission, problem.aircraft
    if m.charge_price == 0.0 and m.beta > 0.0 and (m.s == 0.0 or m.c_w == 0.0):
        return _empty_solution("free_energy", steps or 0)
    if m.s > 0.0 and m.c_w == 0.0:
        return _empty_solution("free_fuel", steps or 0)
    if m.time_cost == 0.0 and m.cd2 == 0.0:
        return _empty_solution("infinitely_slow", steps or 0)
    w0 = mission.initial_weight
    v0 = min(max((m.induced * w0 * w0 / m.drag_area) ** 0.25, 1.0), 1000.0)
    floor, floor_text = _weight_floor(problem)
    cap_q = ac.battery_charge_capacity
    charge_tol = 1e-10 * cap_q
    weight_tol = 1e-10 * w0
    failures: dict = {}

    def fixed(reserve, target_w):
        """One solve with the final charge free (``reserve`` None) or held at ``reserve``, and
        the terminal weight costate ``target_w``; the solution, or None (the reason kept in
        ``failures``)."""
        try:
            return _solve_fixed(problem, m, steps, points, rtol, maxiter, v0, target_w,
                                reserve)
        except _Infeasible as exc:
            failures["last"] = exc.solution
            return None

    def with_floor(reserve):
        sol = fixed(reserve, 0.0)
        if sol is None or floor is None or m.s == 0.0 or sol.weight[-1] >= floor - weight_tol:
            return sol
        cache = {}

        def excess(mu):
            r = sol if mu == 0.0 else fixed(reserve, -mu)
            cache[mu] = r
            return None if r is None else r.weight[-1] - floor

        mu = _root_increasing(excess, max(m.c_w, 1e-12), weight_tol)
        if mu is None:
            failures["floor"] = sol
            return None
        return cache.get(mu) or fixed(reserve, -mu)

    base = with_floor(None)
    if base is None and m.beta > 0.0 and "floor" not in failures and \
            failures["last"].status in (Status.NO_OPTIMUM, Status.SHOOTING_FAILED):
        # No optimum with the final charge free: if even the most frugal flight cannot keep
        # the reserve (or any charge), that is the verdict (the search failed in trials that
        # overdraw the battery far past empty).
        frugal = frugal_final_charge(problem, m, v0)
        if frugal < mission.reserve_charge - charge_tol:
            keep = "the battery reserve" if mission.reserve_charge > 0 else "any charge"
            left = "" if not math.isfinite(frugal) else \
                f" (even at the airspeed of least current per metre it would end with " \
                f"{ah(frugal):.1f} Ah)"
            status, msg = status_message("reserve_unreachable", base="the battery does not "
                                         "last", keep=keep, frugal=left)
            return dataclasses.replace(failures["last"], status=status, message=msg)
    if base is None:
        if "floor" in failures:
            sol = failures["floor"]
            status, msg = status_message("floor_unreachable", floor=floor_text,
                                         end_kg=sol.weight[-1] / mission.gravity)
            return dataclasses.replace(sol, status=status, message=msg)
        return failures["last"]
    if base.charge[-1] >= mission.reserve_charge - charge_tol or m.beta == 0.0:
        return base
    # The reserve binds: its shadow price is the gap it leaves in the charge costate's end.
    keep = "the battery reserve" if mission.reserve_charge > 0 else "any charge"
    frugal = frugal_final_charge(problem, m, v0)
    drawn = mission.initial_charge - frugal
    margin = 0.0 if m.s == 0.0 else FRUGAL_MARGIN * max(drawn, 0.0)
    if frugal < mission.reserve_charge - margin - charge_tol:
        # Even the airspeed that draws the least charge per ground metre at each point misses
        # it (exactly the least charge for an all-electric aircraft, whose weight is constant).
        left = "" if not math.isfinite(frugal) else \
            f" (even at the airspeed of least current per metre it would end with " \
            f"{ah(frugal):.1f} Ah)"
        status, msg = status_message("reserve_unreachable", base=base.message, keep=keep,
                                     frugal=left)
        return dataclasses.replace(base, status=status, message=msg)
    failures.pop("last", None)
    sol = with_floor(mission.reserve_charge)
    if sol is None or sol.battery_shadow_price < 0.0:
        cause = failures.get("last")
        detail = "" if cause is None else f" ({cause.message})"
        status, msg = status_message("reserve_unreachable", base=base.message, keep=keep,
                                     frugal=detail)
        return dataclasses.replace(base, status=status, message=msg)
    return sol


#: A hybrid's most frugal profile (the least current per metre at each point) is not the least
#: charge a profile can keep (a faster one sheds weight sooner); a reserve that it misses by
#: less than this fraction of the charge it draws is left to the search.
FRUGAL_MARGIN = 0.02


def frugal_final_charge(problem: CruiseProblem, m: Model, v0: float, steps: int = 64) -> float:
    """The charge left [C] after flying, at each point, the admissible airspeed of least
    current per ground metre (the pointwise optimum of a model whose only price is the
    current); -inf where that profile cannot be flown."""
    thrifty = dataclasses.replace(m, time_cost=0.0, electricity=0.0, wear=0.0, c_w=0.0)
    mission = problem.mission
    guess = [v0]

    wind = mission.wind
    timed = wind is not None and wind.timed

    def rates(x, y):
        hw, cw = (0.0, 0.0) if wind is None or wind.is_calm else \
            wind.scalar(x, y[2]) if timed else wind.at(x)
        try:  # mu = 0 V - J_Q = 1: the cost rate is the current
            opt = pointwise(thrifty, y[0], y[1], 0.0, -1.0, guess[0], hw, cw, x)
        except (EnvelopeEmpty, BatteryShort, NoOptimum, ChargePaysOff, NoHeadway,
                ArithmeticError, ValueError):
            return None
        guess[0] = opt.v
        d, i = opt.terms[2], opt.terms[5]
        return np.array([-m.s * d, -i, 1.0][:3 if timed else 2]) / opt.vg

    y = rk4_route(rates, [mission.initial_weight, mission.initial_charge, 0.0][:3 if timed
                                                                                 else 2],
                  mission.distance, steps)
    return -math.inf if y is None else float(y[1])


class _Infeasible(Exception):
    def __init__(self, solution: CruiseSolution):
        super().__init__(solution.message)
        self.solution = solution


def _solve_fixed(problem, m: Model, steps, points, rtol, maxiter, v0, target_w, reserve):
    """Shooting with step doubling for one terminal weight costate, the final charge free
    (``reserve`` None) or held at ``reserve``."""
    mission = problem.mission
    auto = steps is None
    n = FIRST_STEPS if auto else steps
    guess = None
    iterations = 0
    scale_w = m.c_w if m.c_w > 0 else 1.0
    scale_q = max(m.charge_price * m.battery.state(mission.initial_charge)[0], 1e-12)
    y0 = (mission.initial_weight, mission.initial_charge)
    try:
        while True:
            shot = _shoot_both(problem, m, n, v0, target_w, reserve, rtol, maxiter, guess)
            iterations += shot.iterations
            if not auto or n >= MAX_STEPS:
                break
            if reserve is None and shot.end[1] < mission.reserve_charge - \
                    CLEARLY_SHORT * problem.aircraft.battery_charge_capacity:
                break  # far short of the reserve: this profile only tells where it runs out
            half, _ = integrate(m, (*y0, shot.jw0, shot.jq0), mission.distance, n // 2, v0,
                                False, mission.wind)
            end = shot.end
            error = max(abs(end[0] - half[0]) / y0[0],
                        abs(end[1] - half[1]) / problem.aircraft.battery_charge_capacity,
                        abs(end[2] - half[2]) / scale_w, abs(end[3] - half[3]) / scale_q) / 15
            target = max(rtol, STEP_RTOL_FLOOR)
            if error <= target:
                break
            factor = max(2.0, 1.5 * (error / target) ** 0.25)
            n = min(MAX_STEPS, 2 ** math.ceil(math.log2(n * factor)))
            guess = shot
        _, stored = integrate(m, (*y0, shot.jw0, shot.jq0), mission.distance, n, v0, True,
                              mission.wind)
    except _Failed as exc:
        raise _Infeasible(_failure(exc.cause, n, iterations, mission.distance)) from None
    except (NoOptimum, ChargePaysOff, EnvelopeEmpty, BatteryShort, WeightExhausted,
            NoHeadway, ArithmeticError, ValueError) as exc:
        raise _Infeasible(_failure(exc, n, iterations, mission.distance)) from None
    with np.errstate(over="ignore", invalid="ignore", divide="ignore"):
        return _profile(problem, m, stored, n, points, iterations, shot, target_w, reserve,
                        scale_w, scale_q)


def _failure(exc: Exception, steps: int, iterations: int, length: float) -> CruiseSolution:
    """The solution without a profile that ``exc`` means."""
    if isinstance(exc, NoOptimum):
        return _empty_solution("weight_dearer_than_fuel", steps, iterations)
    if isinstance(exc, ChargePaysOff):
        return _empty_solution("charge_pays_off", steps, iterations)
    if isinstance(exc, BatteryShort):
        return _empty_solution("battery_short", steps, iterations, at_km=km(exc.distance),
                               charge_ah=ah(exc.charge), limit=exc.limit,
                               limit_kw=exc.limit_power / 1e3, need_kw=exc.need_power / 1e3)
    if isinstance(exc, EnvelopeEmpty):
        return _empty_solution("envelope_empty", steps, iterations, at_km=km(exc.distance),
                               weight=exc.weight)
    if isinstance(exc, WeightExhausted):
        return _empty_solution("weight_exhausted", steps, iterations, at_km=km(exc.distance),
                               length_km=km(length))
    if isinstance(exc, NoHeadway):
        return _empty_solution("no_headway", steps, iterations, at_km=km(exc.distance),
                               airspeed=exc.airspeed, headwind=exc.headwind,
                               crosswind=exc.crosswind)
    return _empty_solution("numerical_failure", steps, iterations, detail=type(exc).__name__)


def _profile(problem, m: Model, stored, steps, points, iterations, shot: _Shot, target_w,
             reserve, scale_w, scale_q) -> CruiseSolution:
    """The dense profile of a converged shooting, with the battery's and the drag's detail."""
    from .solve import _weight_floor, reserve_tolerance

    mission = problem.mission
    ys, dys, vs, nodes, dys_end = stored
    r = np.linspace(0.0, mission.distance, points)
    cols = _hermite(nodes, ys, dys, r, dys_end).T
    w, q, jw, jq, t, ct_, ce_, cwear_, cf_, loss_ = cols
    w[0], q[0], jw[0], jq[0] = ys[0, 0], ys[0, 1], ys[0, 2], ys[0, 3]
    calm = mission.wind is None or mission.wind.is_calm
    head, cross = (np.zeros(points), np.zeros(points)) if calm else \
        mission.wind.at(r, t) if mission.wind.timed else mission.wind.at(r)
    guess = np.interp(r, nodes, vs)
    v, vg = np.empty(points), np.empty(points)
    current, terminal, wave, loss_rate = (np.empty(points) for _ in range(4))
    active = np.full(points, "", dtype=object)
    residual = 0.0
    h_dist = np.empty(points)
    for i in range(points):
        try:
            opt = pointwise(m, w[i], q[i], jw[i], jq[i], guess[i], head[i], cross[i], r[i])
        except (EnvelopeEmpty, BatteryShort, NoOptimum, ChargePaysOff, NoHeadway,
                ArithmeticError, ValueError) as exc:
            return _failure(exc, steps, iterations, mission.distance)
        pt = opt.point
        n_, n_v, _, _, _, cur, _, wv = opt.terms
        v[i], vg[i], active[i] = opt.v, opt.vg, opt.name or ""
        current[i], wave[i] = cur, wv
        terminal[i] = pt.voc - pt.r * cur
        loss_rate[i] = pt.r * cur * cur
        # The distance-domain Hamiltonian: constant along a still-air optimum.
        h_dist[i] = n_ / opt.vg
        if opt.name is None:
            vgv = pt.ground(opt.v)[1]
            f = n_v * opt.vg - n_ * vgv
            residual = max(residual, abs(f) / (abs(n_v * opt.vg) + abs(n_ * vgv)))
    woehler_cost, _ = _woehler(problem, q[-1])
    cap_q = problem.aircraft.battery_charge_capacity
    depth = (mission.depth_origin - q) / cap_q
    wo = problem.costs.woehler
    cycle = np.zeros(points) if wo is None else np.array(
        [woehler_wear(d, wo.pack_price, wo.cycle_life, wo.at_depth, wo.exponent)[0]
         for d in depth])
    if not all(np.isfinite(x).all() for x in (v, w, q, jw, jq, t, ct_, ce_, cf_, cwear_)):
        return _empty_solution("numerical_failure", steps, iterations, detail="overflow")
    varying = not calm and mission.wind is not None and len(mission.wind.distance) > 1
    h_time = vg * (h_dist - h_dist[-1])
    h_max = math.nan if varying else float(np.max(np.abs(h_time)))
    mean_rate = float((ct_[-1] + ce_[-1] + cf_[-1] + cwear_[-1]) / t[-1])
    end_w, end_q = shot.end[2], shot.end[3]
    slope_q = _woehler(problem, shot.end[1])[1]
    # The reserve's shadow price [USD/C]: what the charge costate's end falls short of the
    # Woehler slope by (0 with the final charge free).
    nu = 0.0 if reserve is None else slope_q - end_q
    charge_residual = abs(end_q - slope_q) / scale_q if reserve is None else \
        abs(shot.end[1] - reserve) / problem.aircraft.battery_charge_capacity
    common = dict(
        distance=r, time=t, airspeed=v, weight=w, charge=q, costate=jw, doc_time=ct_,
        doc_electricity=ce_, doc_fuel=cf_, initial_costate=shot.jw0,
        costate_residual=max(abs(end_w - target_w) / scale_w, charge_residual),
        quintic_residual=residual, hamiltonian_max=h_max,
        hamiltonian_relative=h_max / mean_rate, iterations=iterations, steps=steps,
        active_limit=active, battery_shadow_price=nu / m.battery.state(mission.initial_charge)[0],
        fuel_shadow_price=0.0 - target_w, gravity=mission.gravity, ground_speed=vg,
        headwind=head, crosswind=cross, doc_battery_wear=cwear_ + cycle,
        battery_wear_cycle=woehler_cost, current=current, terminal_voltage=terminal,
        state_of_charge=q / cap_q, battery_loss=loss_rate, battery_loss_energy=float(loss_[-1]),
        wave_drag=wave, charge_costate=jq, initial_charge_costate=shot.jq0)
    depleted = _first_crossing(r, q, mission.reserve_charge - reserve_tolerance(problem))
    if depleted is not None:
        reserve = mission.reserve_charge
        what = "runs flat" if reserve == 0 else \
            f"falls below its reserve of {ah(reserve):.1f} Ah"
        status, message = status_message(
            "battery_depleted", what=what, at_km=km(depleted), length_km=km(mission.distance),
            need_ah=ah(mission.initial_charge - q[-1]), have_ah=ah(mission.initial_charge))
        return CruiseSolution(status, message, infeasible_at=depleted, **common)
    floor, floor_text = _weight_floor(problem)
    if floor is not None and m.s > 0:
        empty = _first_crossing(r, w, floor - 1e-10 * mission.initial_weight)
        if empty is not None:
            status, message = status_message("fuel_exhausted", at_km=km(empty),
                                             length_km=km(mission.distance), floor=floor_text)
            return CruiseSolution(status, message, infeasible_at=empty, **common)
    return CruiseSolution(*status_message("optimal"), **common)


def fly_general(problem: CruiseProblem, distance, airspeed, steps: int = 1024):
    """:func:`~docopt_cli.cruise.integrate.fly_profile` with the general model: a prescribed
    airspeed schedule flown over the route (in its wind) with the battery's voltage and
    losses, wear and wave drag; the DOC includes the wear (the Woehler cost of the depth
    reached). None where the schedule gives no ground speed or the battery cannot deliver
    its power."""
    m = model_of(problem, use_limits=False)
    mission = problem.mission
    wind = mission.wind
    calm = wind is None or wind.is_calm
    dist = np.asarray(distance, dtype=float)
    speed = np.asarray(airspeed, dtype=float)

    def rates(x, y):
        v = float(np.interp(x, dist, speed))
        hw, cw = (0.0, 0.0) if calm or wind is None else \
            wind.scalar(x, y[2]) if wind.timed else wind.at(x)
        if v <= min_airspeed_for_headway(hw, cw):
            return None
        pt = _Point(m, y[0], y[1], m.c_w, 0.0, hw, cw)
        try:
            _, _, d, _, _, i, _, _ = pt.terms(v)
        except ValueError:  # past the battery's maximum power
            return None
        vg = pt.ground(v)[0]
        cost = m.time_cost + m.charge_price * pt.voc * i + m.c_w * m.s * d
        return np.array([-m.s * d, -i, 1.0, cost]) / vg

    y = rk4_route(rates, [mission.initial_weight, mission.initial_charge, 0.0, 0.0],
                  mission.distance, steps)
    if y is None:
        return None
    return {"doc_usd": float(y[3] + _woehler(problem, y[1])[0]), "flight_time": float(y[2]),
            "final_weight": float(y[0]), "final_charge": float(y[1])}
