"""The package's whole flight for a parameter dict of tests/reference_whole.py."""

from __future__ import annotations

import math

from docopt_cli.flight import FlightPlan, Hover, solve_flight
from docopt_cli.flight.whole import isa_mission
from docopt_cli.model import Aircraft, Costs, CruiseMission, CruiseProblem, Vtol


def solve_dict(p: dict):
    """solve_flight on the problem the dict describes (battery large enough never to bind)."""
    vtol = p.get("vtol")
    ac = Aircraft("ref", p["wing_area"], p["cd0"], p["cd2"], p.get("tsfc", 0.0), 1000.0,
                  1e12, p["eta"], p["beta"], p.get("heating_value", 11.94 * 3.6e6),
                  cl_max=p.get("cl_max"), stall_margin=p.get("stall_margin", 1.2),
                  max_mach=p.get("max_mach"), max_airspeed=p.get("max_airspeed"),
                  max_power=p.get("max_power"), max_climb_rate=p.get("max_climb_rate"),
                  max_descent_rate=p.get("max_descent_rate"),
                  vtol=None if vtol is None else Vtol(vtol["disk_area"],
                                                      vtol["figure_of_merit"]))
    costs = Costs(p["time_cost"], p["electricity"], p.get("fuel", 0.0))
    g = p.get("gravity", 9.80665)
    h = p["cruise_altitude"]
    mission = CruiseMission(p["distance"], math.nan, p["initial_mass"] * g,
                            0.999e9, gravity=g, altitude=h)
    hover = p.get("hover")
    plan = FlightPlan(p.get("departure_elevation", 0.0), p.get("destination_elevation", 0.0),
                      None if hover is None else Hover(hover["takeoff_time"],
                                                       hover["landing_time"],
                                                       hover["height"]),
                      p.get("min_vertical_rate", 2.54))
    return solve_flight(isa_mission(CruiseProblem(ac, costs, mission), h), plan)
