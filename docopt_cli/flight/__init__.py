"""The whole flight (issue 23): hover, climb, cruise at the best altitude, descent, hover;
arrival on time and reserves by rule."""

from .mission import Arrival, fly
from .reserve import RULES, Reserve, fly_reserve
from .vertical import Phase, PhaseInfeasible, Prices, hover_power, vertical_phase
from .whole import FlightAir, FlightPlan, FlightSolution, Hover, choose_altitude, solve_flight

__all__ = ["RULES", "Arrival", "FlightAir", "FlightPlan", "FlightSolution", "Hover", "Phase",
           "PhaseInfeasible", "Prices", "Reserve", "choose_altitude", "fly", "fly_reserve",
           "hover_power", "solve_flight", "vertical_phase"]
