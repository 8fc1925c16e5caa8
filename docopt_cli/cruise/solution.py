"""The result of a cruise solve, its status, and the one table of messages."""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from enum import Enum

import numpy as np

from ..units import AMPERE_HOUR, KILOMETRE, readable


class Status(str, Enum):
    """How a solve ended. The values are the strings of ``summary.json``."""

    #: The optimum was found and the mission is feasible.
    OPTIMAL = "optimal"
    #: The battery runs flat (or below its reserve) before the destination.
    BATTERY_DEPLETED = "battery_depleted"
    #: The weight falls below the empty or zero-fuel mass (plus fuel reserve).
    BELOW_EMPTY_WEIGHT = "below_empty_weight"
    #: The DOC has no minimum (free energy, free fuel burnt, weight dearer than fuel).
    NO_OPTIMUM = "no_optimum"
    #: The shooting method did not converge.
    SHOOTING_FAILED = "shooting_failed"
    #: No airspeed satisfies the aircraft's limits somewhere on the route.
    ENVELOPE_EMPTY = "envelope_empty"
    #: A climb, descent or hover of a whole flight cannot be flown, or they leave no cruise.
    PHASE_INFEASIBLE = "phase_infeasible"
    #: No profile meets the arrival time asked for.
    ARRIVAL_INFEASIBLE = "arrival_infeasible"

    def __str__(self) -> str:
        return self.value

    @property
    def has_profile(self) -> bool:
        """Whether a solve with this status carries an airspeed profile (the optimum was found,
        even if the mission turns out infeasible)."""
        return self in (Status.OPTIMAL, Status.BATTERY_DEPLETED, Status.BELOW_EMPTY_WEIGHT)


#: Every message a solve can end with, by reason; fields in braces are filled in by
#: :func:`status_message`. Distances are shown in km, charges in Ah, weights in N, masses in kg.
MESSAGES = {
    "optimal": (Status.OPTIMAL, "optimal airspeed profile found"),
    "free_energy": (Status.NO_OPTIMUM,
                    "the energy this aircraft uses is free (no price for electricity at "
                    "hybridization 1, or for fuel at hybridization 0): the cheapest flight is "
                    "infinitely fast"),
    "free_fuel": (Status.NO_OPTIMUM,
                  "fuel is free but the aircraft burns it (hybridization < 1): burning fuel then "
                  "only lightens the aircraft and the DOC has no minimum; set costs.fuel above "
                  "zero"),
    "infinitely_slow": (Status.NO_OPTIMUM,
                        "with no time cost and no induced drag the cheapest flight is "
                        "infinitely slow"),
    "weight_dearer_than_fuel": (Status.NO_OPTIMUM,
                                "carrying weight costs more than the fuel that could be burnt "
                                "to shed it (the weight costate reaches the fuel price) and "
                                "nothing bounds the airspeed from below: the DOC has no minimum "
                                "on this route (the stall speed, from aircraft.cl_max, bounds "
                                "it)"),
    "shooting_failed": (Status.SHOOTING_FAILED,
                        "shooting did not converge in {maxiter} iterations (terminal costate "
                        "residual {residual:.2e} relative)"),
    "numerical_failure": (Status.SHOOTING_FAILED,
                          "the solver lost precision ({detail}): the inputs are far outside "
                          "the range of real aircraft and prices"),
    "no_headway": (Status.ENVELOPE_EMPTY,
                   "at {at_km:.1f} km the headwind of {headwind:.1f} m/s (crosswind "
                   "{crosswind:.1f} m/s) leaves no ground speed at the fastest airspeed the "
                   "aircraft may fly there ({airspeed:.1f} m/s)"),
    "envelope_empty": (Status.ENVELOPE_EMPTY,
                       "no airspeed satisfies the aircraft's limits at {at_km:.1f} km (weight "
                       "{weight:.0f} N): the minimum airspeed (stall or power) exceeds the "
                       "maximum"),
    "weight_exhausted": (Status.BELOW_EMPTY_WEIGHT,
                         "the fuel burnt would exceed the aircraft's whole weight by about "
                         "{at_km:.1f} km of {length_km:.1f} km"),
    "battery_depleted": (Status.BATTERY_DEPLETED,
                         "the battery {what} at {at_km:.3f} km of {length_km:.3f} km (it would "
                         "need {need_ah:.1f} Ah, {have_ah:.1f} Ah on board)"),
    "fuel_exhausted": (Status.BELOW_EMPTY_WEIGHT,
                       "the fuel runs out at {at_km:.3f} km of {length_km:.3f} km (the weight "
                       "falls below {floor})"),
    "reserve_unreachable": (Status.BATTERY_DEPLETED,
                            "at the minimum-DOC airspeed {base}; no airspeed profile keeps "
                            "{keep} to the destination{frugal}"),
    "reserve_no_optimum": (Status.BATTERY_DEPLETED,
                           "at the minimum-DOC airspeed {base}; flying the minimum-drag airspeed "
                           "would keep {frugal_ah:.1f} Ah, but no minimum-DOC profile keeps "
                           "{keep}: before the battery's shadow price is high enough, carrying "
                           "weight costs more than the fuel that could be burnt to shed it, "
                           "and nothing bounds the airspeed from below (the stall speed, from "
                           "aircraft.cl_max, bounds the optimum)"),
    "charge_pays_off": (Status.NO_OPTIMUM,
                        "the charge is worth more kept than its energy and wear cost (the "
                        "charge costate exceeds their price), and nothing bounds the airspeed "
                        "from above: the DOC has no minimum on this route"),
    "battery_short": (Status.ENVELOPE_EMPTY,
                      "at {at_km:.1f} km (charge {charge_ah:.1f} Ah) the battery can deliver at "
                      "most {limit_kw:.1f} kW at its terminals ({limit}), less than the "
                      "{need_kw:.1f} kW of the least-power admissible airspeed"),
    "phase_infeasible": (Status.PHASE_INFEASIBLE,
                         "the {phase} cannot be flown at {altitude:.0f} m: {why}"),
    "no_cruise": (Status.OPTIMAL,
                  "optimal profile found: the climb and descent meet at {altitude:.0f} m with "
                  "no cruise between (the route is too short to cruise there)"),
    "flight_too_short": (Status.PHASE_INFEASIBLE,
                         "the climb to {altitude:.0f} m ({climb_km:.1f} km) and the descent "
                         "({descent_km:.1f} km) need more than the route's {route_km:.1f} km: "
                         "cruise lower"),
    "weather_unsettled": (Status.SHOOTING_FAILED,
                          "the {what} through the weather file did not settle in {rounds} "
                          "rounds (they still moved by {moved:.3g} s in the last one): no "
                          "verdict"),
    "arrival_unsettled": (Status.SHOOTING_FAILED,
                          "the arrival time's search flew {flights} flights without meeting "
                          "it (the flight time is not monotone in the time price here: a "
                          "binding reserve or the climb and descent leaving no room to "
                          "cruise): no verdict"),
    "phases_unsettled": (Status.SHOOTING_FAILED,
                         "the climb, the cruise at {altitude:.0f} m and the descent did not "
                         "settle in {rounds} rounds (the phases' ground distances still moved "
                         "by {moved:.3g} m): no verdict for this altitude"),
    "hover_battery_short": (Status.BATTERY_DEPLETED,
                            "the take-off hover alone draws {drawn_ah:.1f} Ah, more than the "
                            "{left_ah:.1f} Ah on board above the reserve"),
    "flight_battery_short": (Status.BATTERY_DEPLETED,
                             "the climb to {altitude:.0f} m, the descent, the landing and the "
                             "reserve need {need_ah:.1f} Ah more than the battery holds after "
                             "the climb"),
    "arrival_infeasible": (Status.ARRIVAL_INFEASIBLE,
                           "no flight meets a flight time of {target}: the fastest feasible "
                           "flight {earliest} and the slowest sensible one (no time cost) "
                           "{latest}"),
    "floor_unreachable": (Status.BELOW_EMPTY_WEIGHT,
                          "no airspeed profile keeps the weight above {floor}: the minimum-DOC "
                          "profile would end at {end_kg:.0f} kg"),
}


class _Short(float):
    """A number that formats as :func:`~docopt_cli.units.readable` whatever the format spec,
    so that a message never holds hundreds of digits."""

    def __format__(self, spec: str) -> str:
        return readable(float(self), 1)


def status_message(reason: str, **fields) -> tuple[Status, str]:
    """The status and the message of ``reason`` (a key of :data:`MESSAGES`) with its fields."""
    status, template = MESSAGES[reason]
    for name, value in fields.items():
        if isinstance(value, float) and value != 0 and not 1e-3 <= abs(value) < 1e9:
            fields[name] = _Short(value)
    return status, template.format(**fields)


def km(metres: float) -> float:
    """Metres as kilometres, for messages."""
    return metres / KILOMETRE


def ah(coulombs: float) -> float:
    """Coulombs as ampere-hours, for messages."""
    return coulombs / AMPERE_HOUR


@dataclass(frozen=True)
class CruiseSolution:
    """The minimum-DOC cruise and how it was found (in the manner of scipy's OptimizeResult).

    Arrays are sampled at ``distance``, ``points`` values from 0 to the route length.

    Attributes
    ----------
    status : Status
        How the solve ended; ``success`` is ``status == Status.OPTIMAL``.
    message : str
        A sentence for the user.
    distance, time, airspeed, weight, charge, costate : ndarray
        [m], [s], [m/s], [N], [C], [USD/N].
    doc_time, doc_electricity, doc_fuel : ndarray
        Cumulative DOC terms [USD].
    initial_costate : float
        ``J_W(0)`` found by shooting [USD/N].
    costate_residual : float
        ``|J_W(r_f)|`` relative to the fuel price per newton (or to ``J_W(0)``) [-].
    quintic_residual : float
        Largest ``|p(v)|`` over the sum of the magnitudes of its terms along the route [-].
    hamiltonian_max : float
        Largest ``|H|`` of the time-domain Hamiltonian along the route [USD/s].
    hamiltonian_relative : float
        ``hamiltonian_max`` over the mean DOC rate [-].
    iterations : int
        Shooting iterations (integrations of the route).
    steps : int
        RK4 steps along the route.
    infeasible_at : float or None
        Distance at which the battery or the fuel runs out [m].
    active_limit : ndarray of str
        At each sample, the limit that binds (``"stall"``, ``"max_mach"``, ``"max_airspeed"``,
        ``"max_power"``) or ``""``.
    battery_shadow_price : float
        Shadow price of battery energy that keeps the reserve [USD/J] (0 when it is slack).
    fuel_shadow_price : float
        Shadow price of fuel weight at the destination, ``-J_W(r_f)`` [USD/N].
    gravity : float
        Gravitational acceleration of the mission [m/s^2] (for the fuel mass).
    ground_speed, headwind, crosswind : ndarray
        Ground speed along the track and the wind components at each sample [m/s] (the
        airspeed and zeros in still air).
    doc_battery_wear : ndarray
        Cumulative battery wear [USD]: throughput wear plus the Woehler wear of the depth of
        discharge so far (empty when wear is not priced).
    battery_wear_cycle : float
        The Woehler wear of the whole flight [USD] (in ``doc_battery_wear[-1]``).
    current, terminal_voltage, state_of_charge, battery_loss : ndarray
        Battery current [A], terminal voltage ``V_oc - I R`` [V], state of charge [-] and the
        power lost in the pack's resistance [W] at each sample (empty where not computed).
    battery_loss_energy : float
        Energy lost in the pack's resistance over the flight [J].
    wave_drag : ndarray
        The Korn wave drag at each sample [N] (empty without wave drag).
    charge_costate : ndarray
        The charge costate ``J_Q`` [USD/C] (empty where the paper's model has none).
    initial_charge_costate : float
        ``J_Q(0) = dDOC/dQ0`` [USD/C].
    """

    status: Status
    message: str
    distance: np.ndarray = field(repr=False)
    time: np.ndarray = field(repr=False)
    airspeed: np.ndarray = field(repr=False)
    weight: np.ndarray = field(repr=False)
    charge: np.ndarray = field(repr=False)
    costate: np.ndarray = field(repr=False)
    doc_time: np.ndarray = field(repr=False)
    doc_electricity: np.ndarray = field(repr=False)
    doc_fuel: np.ndarray = field(repr=False)
    initial_costate: float = math.nan
    costate_residual: float = math.nan
    quintic_residual: float = math.nan
    hamiltonian_max: float = math.nan
    hamiltonian_relative: float = math.nan
    iterations: int = 0
    steps: int = 0
    infeasible_at: float | None = None
    active_limit: np.ndarray = field(default_factory=lambda: np.empty(0, dtype=object),
                                     repr=False)
    battery_shadow_price: float = 0.0
    fuel_shadow_price: float = 0.0
    gravity: float = 9.80665
    ground_speed: np.ndarray = field(default_factory=lambda: np.empty(0), repr=False)
    headwind: np.ndarray = field(default_factory=lambda: np.empty(0), repr=False)
    crosswind: np.ndarray = field(default_factory=lambda: np.empty(0), repr=False)
    doc_battery_wear: np.ndarray = field(default_factory=lambda: np.empty(0), repr=False)
    battery_wear_cycle: float = 0.0
    current: np.ndarray = field(default_factory=lambda: np.empty(0), repr=False)
    terminal_voltage: np.ndarray = field(default_factory=lambda: np.empty(0), repr=False)
    state_of_charge: np.ndarray = field(default_factory=lambda: np.empty(0), repr=False)
    battery_loss: np.ndarray = field(default_factory=lambda: np.empty(0), repr=False)
    battery_loss_energy: float = 0.0
    wave_drag: np.ndarray = field(default_factory=lambda: np.empty(0), repr=False)
    charge_costate: np.ndarray = field(default_factory=lambda: np.empty(0), repr=False)
    initial_charge_costate: float = 0.0

    @property
    def success(self) -> bool:
        """True when the optimum was found and the mission is feasible."""
        return self.status == Status.OPTIMAL

    @property
    def has_profile(self) -> bool:
        """True when the solution carries an airspeed profile (see :attr:`Status.has_profile`)."""
        return self.airspeed.size > 0

    @property
    def doc(self) -> np.ndarray:
        """Cumulative DOC [USD]."""
        doc = self.doc_time + self.doc_electricity + self.doc_fuel
        if self.doc_battery_wear.size:
            return doc + self.doc_battery_wear
        return doc

    @property
    def doc_usd(self) -> float:
        """DOC of the whole flight [USD] (NaN without a profile)."""
        return float(self.doc[-1]) if self.has_profile else math.nan

    @property
    def total_doc(self) -> float:
        """DOC of the whole flight [USD]; the same as :attr:`doc_usd`."""
        return self.doc_usd

    @property
    def flight_time(self) -> float:
        """Flight time [s]."""
        return float(self.time[-1]) if self.has_profile else math.nan

    @property
    def charge_used(self) -> float:
        """Battery charge drawn [C]."""
        return float(self.charge[0] - self.charge[-1]) if self.has_profile else math.nan

    @property
    def fuel_mass(self) -> float:
        """Fuel burnt [kg]."""
        if not self.has_profile:
            return math.nan
        return float(self.weight[0] - self.weight[-1]) / self.gravity


def _empty_solution(reason: str, steps: int, iterations: int = 0, **fields) -> CruiseSolution:
    """A solution without a profile, for ``reason`` (a key of :data:`MESSAGES`)."""
    status, message = status_message(reason, **fields)
    empty = np.empty(0)
    return CruiseSolution(status, message, empty, empty, empty, empty, empty, empty,
                          empty, empty, empty, iterations=iterations, steps=steps)
