"""Minimum direct-operating-cost cruise airspeed (paper Section III, Theorem 1).

``optimality`` holds the pointwise optimum (the quintic, its root, the all-electric closed
form), ``costate`` the costate equation and the Hamiltonian, ``envelope`` the flight envelope,
``integrate`` the RK4 integration in distance, ``solve`` the shooting method, the shadow prices
and :func:`solve_cruise`, ``solution`` its result.
"""

from .costate import costate_rate, hamiltonian
from .optimality import electric_optimal_airspeed, positive_root, quintic_coefficients
from .solution import CruiseSolution, Status
from .solve import solve_cruise

__all__ = ["CruiseSolution", "Status", "costate_rate", "electric_optimal_airspeed", "hamiltonian",
           "positive_root", "quintic_coefficients", "solve_cruise"]
