"""The result of a cruise solve."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np


@dataclass(frozen=True)
class CruiseSolution:
    """The minimum-DOC cruise and how it was found (in the manner of scipy's OptimizeResult).

    Arrays are sampled at ``distance``, ``points`` values from 0 to the route length.

    Attributes
    ----------
    success : bool
        True when the optimum was found and the mission is feasible.
    status : str
        ``"optimal"``, ``"battery_depleted"``, ``"below_empty_weight"``, ``"no_optimum"`` or
        ``"shooting_failed"``.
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
    """

    success: bool
    status: str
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

    @property
    def doc(self) -> np.ndarray:
        """Cumulative DOC [USD]."""
        return self.doc_time + self.doc_electricity + self.doc_fuel

    @property
    def total_doc(self) -> float:
        """DOC of the whole flight [USD]."""
        return float(self.doc[-1])

    @property
    def flight_time(self) -> float:
        """Flight time [s]."""
        return float(self.time[-1])

    @property
    def charge_used(self) -> float:
        """Battery charge drawn [C]."""
        return float(self.charge[0] - self.charge[-1])

    def fuel_mass(self, gravity: float) -> float:
        """Fuel burnt [kg] for the mission's gravitational acceleration [m/s^2]."""
        return float(self.weight[0] - self.weight[-1]) / gravity


def _empty_solution(status, message, steps, iterations=0):
    empty = np.empty(0)
    return CruiseSolution(False, status, message, empty, empty, empty, empty, empty, empty,
                          empty, empty, empty, iterations=iterations, steps=steps)
