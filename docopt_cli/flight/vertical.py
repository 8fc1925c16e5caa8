"""Climb and descent at the minimum DOC, layer by layer in altitude, and hover (issue 23).

Pontryagin's principle in the time domain, with altitude ``h``, ground distance ``x``, weight
``W`` and charge ``Q`` as states and the final time free, keeps the Hamiltonian at zero. Where
the aircraft climbs or descends, dividing it by the vertical speed makes the altitude the
independent variable: at each altitude the airspeed ``v`` and the vertical speed ``v_z``
minimize, per metre of altitude,

    Phi(v, v_z) = (N(v, T) - G* V_g) / |v_z|,

with ``N = C_t + mu I + (c_w - J_W) s T`` the cost rate of the general cruise
(:mod:`docopt_cli.cruise.general`) at the thrust ``T = D(v, W cos g) + W sin g``
(``sin g = v_z / v``; lift ``W cos g``; never below 0: a descent steeper than the glide
regenerates nothing), ``I`` the battery current of the electric share ``beta T v / eta``,
``V_g`` the ground speed and ``G* = -J_x`` the price of a ground metre: the cruise's
Hamiltonian per metre where the phase meets it (each metre the climb covers is a metre the
cruise does not fly). The weight and charge prices ``J_W`` and ``J_Q`` (``mu = (C_e + C_wear)
V_oc - J_Q``) are the cruise's costates at the junction, held over the phase: they change
little over a climb or descent; the test against a direct transcription of the whole flight
(``tests/reference_whole.py``) bounds what holding them costs.

The vertical speed is searched as a fraction ``u`` of its admissible range at each airspeed,
from ``min_vertical_rate`` to the most the power, the battery, ``max_climb_rate`` (climb) or
``max_descent_rate`` (descent; the idle glide without one) allow, so that the bounds, where the
optimum usually lies, are grid lines (in a descent the idle glide, where the thrust's floor
puts a kink in the cost, is the line ``u = 1/2``: a kink across the grid would trap the
zoom). All layers are searched at once (numpy), on a grid that is zoomed around each layer's
best point until the airspeed is known to about 1e-8 of its range.

Hover (momentum theory): ``P = W^1.5 / (FM sqrt(2 rho A))``, plus ``W h / t`` for the rise to
the hover height at take-off, drawn through the battery's circuit at the charge of each moment
(:data:`HOVER_STEPS` RK4 steps in time).
"""

from __future__ import annotations

import importlib.util
import math
from dataclasses import dataclass, field

import numpy as np

from ..aerodynamics import korn_constants
from ..atmosphere import air_density, speed_of_sound
from ..battery import Battery, discharge_current, power_limit
from ..cost import fuel_weight_price
from ..model import CruiseProblem
from ..propulsion import fuel_weight_rate

#: Largest altitude step of a climb or descent [m]; at least MIN_LAYERS layers.
MAX_LAYER = 200.0
MIN_LAYERS = 8
#: The first grid in (airspeed, fraction of the vertical-speed range), the zoomed grids' points
#: per axis, and the number of zooms (each a quarter of the last spacing).
GRID_V, GRID_U, ZOOM_POINTS, ZOOMS = 48, 25, 13, 11
#: A warm start's first window (a fraction of the ranges) and its zooms: to the same spacing.
WARM_SPAN, WARM_ZOOMS = 4e-3, 10
#: 500 ft/min, the least vertical speed of a climb or descent unless the mission says otherwise
#: (the rate air traffic control expects; AIM 4-4-10).
MIN_VERTICAL_RATE = 500 * 0.3048 / 60
#: The most passes of a phase's search; those that meet an inadmissible layer move the state
#: the layers above it start from up to it (three more passes refine a feasible phase; one,
#: from a warm start on the same layers, in the whole flight's rounds, which repeat the phase
#: from the states it left until they settle).
INFEASIBLE_PASSES = 40
#: The steepest flight path the search allows, as sin(gamma) (the quasi-steady model's reach).
MAX_SIN_GAMMA = 0.5


@dataclass(frozen=True)
class Prices:
    """The cruise's costates where a climb or descent meets it.

    Attributes
    ----------
    weight : float
        ``J_W`` [USD/N].
    charge : float
        ``J_Q`` [USD/C].
    metre : float
        ``G* = -J_x``, the cruise's Hamiltonian per ground metre [USD/m].
    """

    weight: float
    charge: float
    metre: float


class PhaseInfeasible(Exception):
    """No admissible airspeed and vertical speed at some altitude of a climb or descent, or a
    hover the battery cannot power.

    Attributes
    ----------
    phase : str
    altitude : float
        Where [m].
    reason : str
        What is short, as a clause for a sentence.
    """

    def __init__(self, phase: str, altitude: float, reason: str):
        super().__init__(f"{phase} at {altitude:.0f} m: {reason}")
        self.phase, self.altitude, self.reason = phase, altitude, reason


@dataclass(frozen=True)
class Phase:
    """A flight phase, sampled at its layers' edges (hover: its start and end).

    Attributes
    ----------
    name : str
        ``hover_takeoff``, ``climb``, ``descent`` or ``hover_landing``.
    altitude, distance, time, weight, charge, energy : ndarray
        At the edges: [m], ground distance from the phase's start [m], time from its start [s],
        [N], [C], chemical battery energy drawn since its start [J].
    doc_time, doc_electricity, doc_fuel, doc_wear : ndarray
        Cumulative DOC terms from the phase's start [USD].
    airspeed, vertical_speed, thrust, current, voltage, resistance : ndarray
        In each layer: [m/s], [m/s] (negative down), [N], [A], open-circuit [V], [ohm].
    limit : tuple of str
        In each layer, the bounds the optimum lies on (``""`` for none).
    fraction : ndarray
        In each layer, the vertical speed's fraction of its admissible range (the search's
        coordinate; a warm start of the next search).
    headwind, crosswind : ndarray
        In each layer [m/s], when the phase flew the air by altitude (empty: the constant wind
        it was given).
    """

    name: str
    altitude: np.ndarray
    distance: np.ndarray
    time: np.ndarray
    weight: np.ndarray
    charge: np.ndarray
    energy: np.ndarray
    doc_time: np.ndarray
    doc_electricity: np.ndarray
    doc_fuel: np.ndarray
    doc_wear: np.ndarray
    airspeed: np.ndarray
    vertical_speed: np.ndarray
    thrust: np.ndarray
    current: np.ndarray
    voltage: np.ndarray
    resistance: np.ndarray
    limit: tuple[str, ...]
    fraction: np.ndarray = field(default_factory=lambda: np.empty(0), repr=False)
    headwind: np.ndarray = field(default_factory=lambda: np.empty(0), repr=False)
    crosswind: np.ndarray = field(default_factory=lambda: np.empty(0), repr=False)

    @property
    def doc(self) -> np.ndarray:
        """Cumulative DOC from the phase's start [USD]."""
        return self.doc_time + self.doc_electricity + self.doc_fuel + self.doc_wear

    @property
    def duration(self) -> float:
        """[s]."""
        return float(self.time[-1])

    @property
    def ground_distance(self) -> float:
        """[m]."""
        return float(self.distance[-1])

    @property
    def fuel_weight(self) -> float:
        """Fuel burnt, as weight [N]."""
        return float(self.weight[0] - self.weight[-1])

    @property
    def charge_drawn(self) -> float:
        """[C]."""
        return float(self.charge[0] - self.charge[-1])


def battery_of(problem: CruiseProblem) -> Battery:
    """The aircraft's pack, or the paper's constant-voltage battery."""
    from ..cruise.general import ideal_battery

    ac = problem.aircraft
    return ac.battery if ac.battery is not None else ideal_battery(problem)


def hover_power(weight, air_density, disk_area, figure_of_merit):
    """Shaft power to hover by momentum theory, ``W^1.5 / (FM sqrt(2 rho A))`` [W].

    Parameters
    ----------
    weight : float or ndarray
        [N].
    air_density : float or ndarray
        [kg/m^3].
    disk_area : float
        Total rotor disk area [m^2].
    figure_of_merit : float
        [-].
    """
    return weight ** 1.5 / (figure_of_merit * np.sqrt(2.0 * air_density * disk_area))


#: RK4 steps in time of a hover's charge and energy (the circuit at each stage's charge).
HOVER_STEPS = 8


def hover_phase(problem: CruiseProblem, name: str, elevation: float, duration: float,
                rise: float, weight: float, charge: float,
                density: float | None = None) -> Phase:
    """A hover of ``duration`` [s] at ``elevation`` [m], rising ``rise`` [m] (take-off), from
    ``weight`` and ``charge``: the power of :func:`hover_power` plus ``W rise / duration``,
    shared between battery and fuel as in flight (thrust ``W`` for the fuel flow), in the air
    of ``density`` [kg/m^3] (the ISA's at the elevation by default)."""
    ac, costs, g = problem.aircraft, problem.costs, problem.mission.gravity
    assert ac.vtol is not None
    battery = battery_of(problem)
    rho = air_density(elevation) if density is None else density
    power = float(hover_power(weight, rho, ac.vtol.disk_area, ac.vtol.figure_of_merit))
    if duration > 0:
        power += weight * rise / duration
    voc, _, r, _ = battery.state(charge)
    p_e = ac.hybridization * power / ac.electrical_efficiency

    def draw(q):
        """The current and the chemical power at charge ``q`` (the circuit there)."""
        v_q, _, r_q, _ = battery.state(q)
        p_lim, _, lim_name = power_limit(battery, v_q, r_q)
        if p_e > p_lim:
            raise PhaseInfeasible(name, elevation, f"the hover needs {p_e / 1e3:.4g} kW from "
                                  f"the battery, which delivers at most {p_lim / 1e3:.4g} kW "
                                  f"({lim_name.replace('_', ' ')})" +
                                  ("" if q == charge else " by the end of the hover"))
        i_q = discharge_current(p_e, v_q, r_q) if p_e > 0 else 0.0
        return i_q, v_q * i_q

    # The charge and the chemical energy over the hover at its constant power: RK4 in time,
    # the circuit (open-circuit voltage and resistance) at the charge of each stage, so that
    # the current rises as the voltage falls (and the pack's limit is checked as it goes).
    q_end, energy = charge, 0.0
    draw(charge)
    if p_e > 0 and duration > 0:
        h = duration / HOVER_STEPS
        for _ in range(HOVER_STEPS):
            i1, e1 = draw(q_end)
            i2, e2 = draw(q_end - 0.5 * h * i1)
            i3, e3 = draw(q_end - 0.5 * h * i2)
            i4, e4 = draw(q_end - h * i3)
            q_end -= h / 6.0 * (i1 + 2.0 * (i2 + i3) + i4)
            energy += h / 6.0 * (e1 + 2.0 * (e2 + e3) + e4)
        draw(q_end)
    current = (charge - q_end) / duration if duration > 0 else 0.0  # the mean
    s = fuel_weight_rate(1.0, ac.tsfc, ac.hybridization, g)
    fuel = s * weight * duration
    c_w = fuel_weight_price(costs.fuel, ac.fuel_heating_value, g)
    two = np.array
    return Phase(
        name, two([elevation, elevation + rise]), two([0.0, 0.0]), two([0.0, duration]),
        two([weight, weight - fuel]), two([charge, q_end]),
        two([0.0, energy]), two([0.0, costs.time * duration]),
        two([0.0, costs.electricity * energy]), two([0.0, c_w * fuel]),
        two([0.0, costs.battery_wear * energy]), two([0.0]), two([rise / duration if duration
                                                                  else 0.0]),
        two([weight]), two([current]), two([voc]), two([r]), ("",))


def cost_rate(time_cost, mu, jbar_s, share, voltage, resistance, thrust, airspeed):
    """``(N, I, disc)``: the cost rate ``N = C_t + mu I + (c_w - J_W) s T`` [USD/s] of the
    general cruise (``mu`` the price of a coulomb, ``jbar_s = (c_w - J_W) s``) at ``thrust``
    and ``airspeed``, the battery current ``I`` that delivers the electric ``share`` of the
    power ``T v`` (the smaller root, as :func:`~docopt_cli.battery.discharge_current`), and
    the root's discriminant (negative past the pack's maximum power). Floats or arrays."""
    pe = share * thrust * airspeed
    disc = voltage * voltage - 4.0 * resistance * pe
    current = 2.0 * pe / (voltage + np.sqrt(np.maximum(disc, 0.0)))
    return time_cost + mu * current + jbar_s * thrust, current, disc


def _drag(ac, korn, v, lift, rho, sound):
    """Drag [N] at airspeed ``v`` and lift ``lift`` (arrays), with the Korn rise if any."""
    qs = 0.5 * rho * ac.wing_area * v * v
    cl = lift / qs
    d = qs * (ac.cd0 + ac.cd2 * cl * cl)
    if korn is not None:
        x = np.maximum(v / sound - korn[0] + cl / korn[1], 0.0)
        # (x*x)*(x*x) as the compiled search: numpy's x**4 differs from it, and from libm's
        # pow, in the last bit
        d = d + qs * 20.0 * ((x * x) * (x * x))
    return d


class _Layers:
    """The constants of every layer of a phase, shaped ``(L, 1, 1)`` to broadcast over a grid
    of airspeeds and vertical-speed fractions."""

    def __init__(self, problem, climb, altitude, weight, charge, prices, min_rate, wind,
                 air=None):
        ac, costs, g = problem.aircraft, problem.costs, problem.mission.gravity
        self.ac, self.climb, self.min_rate = ac, climb, min_rate
        self.korn = None if ac.wave_drag is None else korn_constants(
            ac.wave_drag.sweep, ac.wave_drag.thickness_ratio, ac.wave_drag.airfoil_factor)
        col = lambda x: np.asarray(x, dtype=float).reshape(-1, 1, 1)  # noqa: E731
        if air is None:  # the ISA, in a constant wind
            rho, sound = air_density(altitude), speed_of_sound(altitude)
            hw, cw = wind
        else:  # the air at each layer's altitude
            rho, sound, hw, cw = (np.broadcast_to(np.asarray(a, dtype=float),
                                                  np.shape(altitude)) for a in air(altitude))
        self.rho = col(rho)
        self.sound = col(sound)
        self.w = col(weight)
        battery = battery_of(problem)
        states = [battery.state(q) for q in np.atleast_1d(charge)]
        self.voc = col([s[0] for s in states])
        self.r = col([s[2] for s in states])
        limits = [power_limit(battery, s[0], s[2]) for s in states]
        p_lim = np.array([p[0] for p in limits])
        self.p_lim = col(p_lim)
        # The propulsive power bound: max_power and what the battery delivers.
        pb = np.full(len(states), math.inf)
        names = np.full(len(states), "", dtype=object)
        if ac.hybridization > 0:
            pb = ac.electrical_efficiency * p_lim / ac.hybridization
            names[:] = [p[2] or "" for p in limits]
        if ac.max_power is not None:
            names = np.where(ac.max_power < pb, "max_power", names)
            pb = np.minimum(pb, ac.max_power)
        self.pb, self.pb_name = col(pb), names
        self.s = fuel_weight_rate(1.0, ac.tsfc, ac.hybridization, g)
        self.c_w = fuel_weight_price(costs.fuel, ac.fuel_heating_value, g)
        self.time_cost = costs.time
        self.mu = (costs.electricity + costs.battery_wear) * self.voc - prices.charge
        self.jbar_s = (self.c_w - prices.weight) * self.s
        self.metre = prices.metre
        if air is None:
            self.hw, self.cw = wind
        else:
            self.hw, self.cw = col(hw), col(cw)
        # Airspeed range: the stall (with its margin) to the cap; without them, wide brackets
        # of the minimum-drag airspeed (the cost per metre rises steeply on both sides).
        v_md = (2.0 * self.w / (self.rho * ac.wing_area)) ** 0.5 * \
            (ac.cd2 / ac.cd0) ** 0.25 if ac.cd2 > 0 else np.full_like(self.w, 30.0)
        self.v_lo = 0.25 * v_md if ac.cl_max is None else \
            ac.stall_margin * (2.0 * self.w / (self.rho * ac.wing_area * ac.cl_max)) ** 0.5
        self.lo_name = "" if ac.cl_max is None else "stall"
        cap = np.full_like(self.w, math.inf)
        cap_name = np.full(cap.shape, "", dtype=object)
        if ac.max_airspeed is not None:
            cap = np.minimum(cap, ac.max_airspeed)
            cap_name[:] = "max_airspeed"
        if ac.max_mach is not None:
            mach_cap = ac.max_mach * self.sound
            cap_name = np.where(mach_cap < cap, "max_mach", cap_name)
            cap = np.minimum(cap, mach_cap)
        self.cap_name = cap_name.ravel()
        self.v_hi = np.where(np.isfinite(cap), cap, 5.0 * v_md)
        self.hi_artificial = ~np.isfinite(cap.ravel())

    def drag(self, v, lift):
        return _drag(self.ac, self.korn, v, lift, self.rho, self.sound)

    def rate_range(self, v):
        """``(lo, hi, which)``: the vertical-speed magnitudes admitted at airspeed ``v`` and which
        bound sets ``hi`` (0: the aircraft's rate limit, 1: power or glide, 2: the angle).

        With lift ``W cos g`` the polar's drag is ``q S C_D0 + k cos^2 g``, ``k = C_D2 W^2 /
        (q S)``: the power bound ``(D + W sin g) v = P`` and the glide ``D = W sin g`` are
        quadratics in ``sin g`` (solved in the form without cancellation); the Korn rise, which
        depends on the lift too, is added by a short fixed point."""
        ac, w = self.ac, self.w
        qs = 0.5 * self.rho * ac.wing_area * v * v
        k = ac.cd2 * w * w / qs
        d0 = qs * ac.cd0
        angle = MAX_SIN_GAMMA * v
        if self.climb:
            rate_cap = ac.max_climb_rate if ac.max_climb_rate is not None else math.inf
            if np.isfinite(self.pb).any():
                sin = np.zeros_like(v * w)
                wave = 0.0
                for _ in range(3 if self.korn is not None else 1):
                    c = self.pb / v - d0 - k - wave
                    disc = w * w - 4.0 * k * c
                    sin = np.where(disc >= 0.0, 2.0 * c / (w + np.sqrt(np.maximum(disc, 0.0))),
                                   MAX_SIN_GAMMA)
                    if self.korn is not None:
                        m = np.minimum(np.maximum(sin, 0.0), MAX_SIN_GAMMA)
                        cos = np.sqrt(1.0 - m * m)
                        wave = self.drag(v, w * cos) - d0 - k * cos * cos
                power = sin * v
            else:
                power = np.full_like(v * w, math.inf)
        else:
            rate_cap = ac.max_descent_rate if ac.max_descent_rate is not None else math.inf
            wave = 0.0
            for _ in range(3 if self.korn is not None else 1):  # the idle glide
                c = d0 + k + wave
                sin = 2.0 * c / (w + np.sqrt(w * w + 4.0 * k * c))
                if self.korn is not None:
                    m = np.minimum(sin, MAX_SIN_GAMMA)
                    cos = np.sqrt(1.0 - m * m)
                    wave = self.drag(v, w * cos) - d0 - k * cos * cos
            glide = sin * v
            self.glide = glide
            power = glide if ac.max_descent_rate is None else np.full_like(v * w, math.inf)
        hi = np.minimum(np.minimum(power, rate_cap), angle)
        which = np.where(hi == angle, 2, np.where(hi == rate_cap, 0, 1))
        return self.min_rate, hi, which

    def cost(self, v, u, detail=False):
        """``Phi`` per metre of altitude at airspeeds ``v`` and fractions ``u`` of the
        vertical-speed range (inf where inadmissible), or with ``detail`` the quantities of
        the flight there."""
        ac = self.ac
        lo, hi, which = self.rate_range(v)
        ok = hi >= lo
        if self.climb:
            vz = lo + u * np.maximum(hi - lo, 0.0)
        else:  # the idle glide, where the thrust's floor puts a kink, on the grid line u = 1/2
            knee = np.minimum(np.maximum(self.glide, lo), np.maximum(hi, lo))
            vz = np.where(u <= 0.5, lo + 2.0 * u * (knee - lo),
                          knee + (2.0 * u - 1.0) * np.maximum(hi - knee, 0.0))
        ok = ok & (vz <= MAX_SIN_GAMMA * v)  # a least rate steeper than the model's reach
        sin = np.minimum(vz / v, MAX_SIN_GAMMA)
        cos = np.sqrt(1.0 - sin * sin)
        d = self.drag(v, self.w * cos)
        t = d + self.w * sin if self.climb else np.maximum(d - self.w * sin, 0.0)
        n, current, disc = cost_rate(self.time_cost, self.mu, self.jbar_s,
                                     ac.hybridization / ac.electrical_efficiency, self.voc,
                                     self.r, t, v)
        ok = ok & (disc >= 0.0)
        if not self.climb:  # the climb's range keeps within the power bound by construction
            ok = ok & (t * v <= self.pb * (1 + 1e-12))
        horizontal = v * cos
        if np.any(self.cw):
            ok = ok & (horizontal > np.abs(self.cw))
            # squares as products, as the compiled search (a float's ** 2 is libm's pow)
            vg = np.sqrt(np.maximum(horizontal * horizontal - self.cw * self.cw, 0.0)) - self.hw
        else:
            vg = horizontal - self.hw
        ok = ok & (vg > 0.0)
        phi = np.where(ok, (n - self.metre * vg) / vz, math.inf)
        if not detail:
            return phi
        return dict(phi=phi, vz=vz, thrust=t, current=current, ground=vg, which=which, ok=ok,
                    span=np.maximum(hi - lo, 0.0) * np.ones_like(vz))


#: The phase search: "auto" (compiled once :func:`load_phase_kernel` has loaded it, from then
#: on in that process: a sweep's workers for tasks of two whole flights or more, the
#: benchmark), "compiled" (wherever numba is installed; a numba that fails to
#: compile then raises) or "numpy". The results are the same, float for float.
PHASE_KERNEL = "auto"
#: The compiled search's module, once :func:`load_phase_kernel` has loaded it.
_LOADED: list = []


def phase_kernel():
    """The compiled phase search's module, or None where the numpy search runs."""
    if PHASE_KERNEL == "numpy":
        return None
    if PHASE_KERNEL not in ("auto", "compiled"):
        raise ValueError(f"unknown PHASE_KERNEL {PHASE_KERNEL!r}")
    if _LOADED:
        return _LOADED[0]
    if PHASE_KERNEL == "auto" or importlib.util.find_spec("numba") is None:
        return None
    from . import _phase_numba

    return _phase_numba if _phase_numba.AVAILABLE else None


def load_phase_kernel() -> bool:
    """Import numba and load the compiled phase search (compiling it in a fresh environment,
    a few seconds), for a process that will fly many phases; whether it is loaded (False
    without numba, with :data:`PHASE_KERNEL` "numpy", or where numba fails to import or to
    compile it: the numpy search then runs, with the same results)."""
    if PHASE_KERNEL == "numpy" or importlib.util.find_spec("numba") is None:
        return False
    if _LOADED:
        return True
    try:
        from . import _phase_numba

        if _phase_numba.AVAILABLE:
            _warm_up(_phase_numba)
    except Exception:  # an accelerator only: never the reason a flight fails
        return False
    if not _phase_numba.AVAILABLE:  # pragma: no cover - numba found but not importable
        return False
    _LOADED[:] = [_phase_numba]
    return True


def _warm_up(kernel) -> None:
    """One tiny search, so that the kernel is compiled (or loaded from numba's cache) for the
    argument types of every call (a climb's and a descent's are the same types)."""
    one = np.ones(1)
    layers = kernel.Layers(
        True, 1.0, 0.02, 0.04, 0.9, 10.0, False, math.inf, True, True, 0.0, 1.0, 0.0,
        0.0, 1.0, False, MAX_SIN_GAMMA, *(one * 1e4, one, one * 340.0, one * 400.0,
                                          one * 0.0, one * 1e5, one * 0.0, one * 0.0,
                                          one * 0.0, one * 20.0, one * 80.0))
    grid = np.linspace(0.0, 1.0, 3)
    kernel._search(layers, one * 50.0, one * 0.5, True, grid, grid, grid, 1, 0.1)


def _kernel_layers(kernel, layers: _Layers):
    """``layers`` as the compiled search takes them (:data:`._phase_numba.Layers`)."""
    ac = layers.ac
    n = layers.w.size
    per = lambda x: np.ascontiguousarray(np.broadcast_to(  # noqa: E731
        np.asarray(x, dtype=float).reshape(-1), (n,)))
    korn = layers.korn if layers.korn is not None else (0.0, 1.0)
    cap = ac.max_climb_rate if layers.climb else ac.max_descent_rate
    return kernel.Layers(
        bool(layers.climb), float(ac.wing_area), float(ac.cd0), float(ac.cd2),
        float(korn[0]), float(korn[1]), layers.korn is not None,
        float(cap) if cap is not None else math.inf, bool(np.isfinite(layers.pb).any()),
        ac.max_descent_rate is None, float(ac.hybridization / ac.electrical_efficiency),
        float(layers.time_cost), float(layers.jbar_s), float(layers.metre),
        float(layers.min_rate), bool(np.any(layers.cw)), MAX_SIN_GAMMA,
        per(layers.w), per(layers.rho), per(layers.sound), per(layers.voc), per(layers.r),
        per(layers.pb), per(layers.mu), per(layers.hw), per(layers.cw), per(layers.v_lo),
        per(layers.v_hi))


def _search_compiled(kernel, layers: _Layers, warm=None):
    """:func:`_search` in compiled code."""
    k = _kernel_layers(kernel, layers)
    if warm is not None and not (np.size(warm[0]) == np.size(warm[1]) == k.w.size):
        raise ValueError("a warm start needs one airspeed and one fraction a layer")
    offsets = np.linspace(-1.5, 1.5, ZOOM_POINTS)
    grid_v, grid_u = np.linspace(0.0, 1.0, GRID_V), np.linspace(0.0, 1.0, GRID_U)
    if warm is not None:
        v, u, best, fell = kernel._search(
            k, np.ascontiguousarray(warm[0], dtype=float),
            np.ascontiguousarray(warm[1], dtype=float), True, grid_v, grid_u, offsets,
            WARM_ZOOMS, WARM_SPAN)
        if not fell:
            return v, u, best
    empty = np.empty(k.w.size)
    v, u, best, _ = kernel._search(k, empty, empty, False, grid_v, grid_u, offsets, ZOOMS,
                                   WARM_SPAN)
    return v, u, best


def _search(layers: _Layers, warm=None):
    """The minimizing ``(v, u)`` of each layer: a grid, zoomed around each layer's best.

    ``warm``: ``(v, u)`` of each layer from a search at nearby prices; the zoom starts there
    at WARM_SPAN of the ranges, and falls back to the whole grid where a layer's best leaves
    that first window (the optimum moved further than a warm start may assume). In compiled
    code where :func:`phase_kernel` has it (the same floats)."""
    kernel = phase_kernel()
    if kernel is not None:
        return _search_compiled(kernel, layers, warm)
    lo, hi = layers.v_lo.reshape(-1, 1), layers.v_hi.reshape(-1, 1)
    n = lo.shape[0]
    rows = np.arange(n)
    offsets = np.linspace(-1.5, 1.5, ZOOM_POINTS)
    if warm is not None:
        dv = (hi - lo).ravel() * WARM_SPAN
        du = np.full(n, WARM_SPAN)
        v = np.clip(warm[0][:, None] + dv[:, None] * offsets, lo, hi)
        u = np.clip(warm[1][:, None] + du[:, None] * offsets, 0.0, 1.0)
        zooms = WARM_ZOOMS
    else:
        v = lo + (hi - lo) * np.linspace(0.0, 1.0, GRID_V)
        u = np.broadcast_to(np.linspace(0.0, 1.0, GRID_U), (n, GRID_U))
        dv, du = (hi - lo).ravel() / (GRID_V - 1), np.full(n, 1.0 / (GRID_U - 1))
        zooms = ZOOMS
    for zoom in range(zooms + 1):
        phi = layers.cost(v[:, :, None], u[:, None, :])
        flat = phi.reshape(n, -1).argmin(axis=1)
        i, j = np.unravel_index(flat, phi.shape[1:])
        best = phi[rows, i, j]
        vb, ub = v[rows, i], u[rows, j]
        if zoom == 0 and warm is not None:
            edge = ((i == 0) & (vb > lo.ravel())) | ((i == ZOOM_POINTS - 1) & (vb < hi.ravel())) \
                | ((j == 0) & (ub > 0.0)) | ((j == ZOOM_POINTS - 1) & (ub < 1.0))
            if edge.any() or not np.isfinite(best).all():
                return _search(layers)
        if zoom == zooms:
            break
        v = np.clip(vb[:, None] + dv[:, None] * offsets, lo, hi)
        u = np.clip(ub[:, None] + du[:, None] * offsets, 0.0, 1.0)
        dv, du = dv * 0.25, du * 0.25
    return vb, ub, best


def vertical_phase(problem: CruiseProblem, name: str, start: float, end: float,
                   weight: float, charge: float, prices: Prices,
                   min_rate: float = MIN_VERTICAL_RATE, wind=(0.0, 0.0),
                   warm: Phase | None = None, air=None, settle: bool = True) -> Phase:
    """The minimum-DOC climb (``end > start``) or descent from altitude ``start`` to ``end``
    [m], from ``weight`` [N] and ``charge`` [C], at the cruise's ``prices``, in a constant
    ``wind`` ``(headwind, crosswind)`` [m/s] and the ISA; ``warm``, the same phase at nearby
    prices (a warm start); ``settle`` False: from a warm start on the same layers, one pass of
    the search at the states ``warm`` left (for a caller that repeats the phase until its
    states settle, as the whole flight's rounds do). ``air``, when given, replaces both:
    ``air(altitudes)`` returns
    ``(density, speed_of_sound, headwind, crosswind)`` [kg/m^3, m/s, m/s, m/s] at an array of
    altitudes [m] (each layer flies the air at its middle altitude).

    Raises
    ------
    PhaseInfeasible
        Where no airspeed admits a vertical speed of at least ``min_rate`` within the power,
        battery and rate limits (the aircraft's ceiling at that rate, in a climb).
    """
    climb = end > start
    span = abs(end - start)
    count = max(MIN_LAYERS, math.ceil(span / MAX_LAYER))
    edges = np.linspace(start, end, count + 1)
    mid = 0.5 * (edges[1:] + edges[:-1])
    dh = span / count
    w_mid, q_mid = np.full(count, weight), np.full(count, charge)
    start_at = None
    if warm is not None and len(warm.airspeed) == count and warm.fraction.size == count and \
            warm.altitude[0] == start and warm.altitude[-1] == end:
        w_mid = weight - (warm.weight[0] - 0.5 * (warm.weight[1:] + warm.weight[:-1]))
        q_mid = charge - (warm.charge[0] - 0.5 * (warm.charge[1:] + warm.charge[:-1]))
        start_at = (warm.airspeed, warm.fraction)
    passes, blocked = 0, -1
    once = start_at is not None and not settle  # one pass: the caller repeats the phase
    for _ in range(INFEASIBLE_PASSES):  # the layers' weight and charge from the last pass
        layers = _Layers(problem, climb, mid, w_mid, q_mid, prices, min_rate, wind, air)
        v, u, best = _search(layers, start_at)
        bad = np.flatnonzero(~np.isfinite(best))
        k = int(bad[0]) if bad.size else count  # the first layer with no admissible point
        out = layers.cost(v.reshape(-1, 1, 1), u.reshape(-1, 1, 1), detail=True)
        below = np.arange(count) < k
        with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
            vz = out["vz"].ravel()
            dt = np.where(below, dh / vz, 0.0)
            dq = np.where(below, out["current"].ravel() * dt, 0.0)
            dw = np.where(below, layers.s * out["thrust"].ravel() * dt, 0.0)
        # the midpoint rule; the layers from the blocked one on, at the state it starts in
        w_new = weight - np.where(below, np.cumsum(dw) - 0.5 * dw, np.sum(dw))
        q_new = charge - np.where(below, np.cumsum(dq) - 0.5 * dq, np.sum(dq))
        same = np.allclose(w_new, w_mid, rtol=1e-11, atol=0) and \
            np.allclose(q_new, q_mid, rtol=1e-11, atol=1e-9)
        if bad.size and (same or k == blocked):
            # blocked at the weight and charge the layers below it leave: the verdict, at the
            # state the aircraft really reaches that layer in, not the take-off one
            raise PhaseInfeasible(name, float(edges[k]), _why(layers, climb, k))
        w_mid, q_mid, blocked = w_new, q_new, k
        start_at = None if bad.size else (v, u)
        if not bad.size:
            passes += 1
            if same or passes == (1 if once else 3):
                break
    costs = problem.costs
    voc = layers.voc.ravel()
    energy = voc * dq
    zero = np.zeros(1)
    cum = lambda x: np.concatenate([zero, np.cumsum(x)])  # noqa: E731
    # a layer whose vertical-speed range has shrunk to its least rate (to a micrometre a
    # second in a metre a second) sits on both bounds
    collapsed = out["span"].ravel() <= 1e-6 * max(min_rate, 1e-3)
    limits = _limits(layers, v, u, out["which"].ravel(), collapsed)
    return Phase(
        name, edges, cum(out["ground"].ravel() * dt), cum(dt), weight - cum(dw),
        charge - cum(dq), cum(energy), cum(costs.time * dt), cum(costs.electricity * energy),
        cum(layers.c_w * dw), cum(costs.battery_wear * energy), v,
        vz if climb else -vz, out["thrust"].ravel(), out["current"].ravel(), voc,
        layers.r.ravel(), limits, u,
        *((np.ravel(layers.hw), np.ravel(layers.cw)) if air is not None else ()))


def _limits(layers: _Layers, v, u, which, collapsed=None) -> tuple[str, ...]:
    """The bounds each layer's optimum lies on; ``collapsed``, where a layer's vertical-speed
    range has shrunk to its least rate (then the fraction ``u`` is arbitrary, and both the
    upper bound and the least rate bind)."""
    out = []
    ac = layers.ac
    lo, hi = layers.v_lo.ravel(), layers.v_hi.ravel()
    for k in range(len(v)):
        names = []
        if v[k] <= lo[k] * (1 + 1e-9) and layers.lo_name:
            names.append(layers.lo_name)
        if v[k] >= hi[k] * (1 - 1e-9) and not layers.hi_artificial[k]:
            names.append(str(layers.cap_name[k]))
        point = collapsed is not None and bool(collapsed[k])
        if point or u[k] >= 1.0 - 1e-9 or (not layers.climb and ac.max_descent_rate is None
                                            and u[k] >= 0.5 - 1e-9):
            if which[k] == 2:
                names.append("max_flight_path_angle")
            elif layers.climb:
                names.append("max_climb_rate" if which[k] == 0 else
                             str(layers.pb_name[k]) or "max_power")
            else:
                names.append("max_descent_rate" if ac.max_descent_rate is not None else
                             "idle_thrust")
            if point:
                names.append("min_vertical_rate")
        elif not layers.climb and abs(u[k] - 0.5) <= 1e-9:
            names.append("idle_thrust")  # the thrust's floor: no regeneration
        elif u[k] <= 1e-9:
            names.append("min_vertical_rate")
        out.append("+".join(names))
    return tuple(out)


def _why(layers: _Layers, climb: bool, k: int) -> str:
    """Why layer ``k`` admits no airspeed."""
    rate = f"{layers.min_rate:.3g} m/s"
    if climb:
        limit = str(layers.pb_name[k]).replace("_", " ") or "max power"
        return (f"the aircraft cannot climb at the least vertical speed of {rate} within its "
                f"airspeed range ({limit} at {float(layers.pb.ravel()[k]) / 1e3:.4g} kW)")
    return f"no airspeed descends at {rate} or more within the aircraft's limits"
