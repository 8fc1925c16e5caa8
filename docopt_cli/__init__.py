"""doc-aero: minimum direct-operating-cost cruise airspeed and routes for electric and
hybrid-electric aircraft (after Li & Rodrigues), with flight-envelope limits and reserves.

The public API, imported lazily (PEP 562) so that ``doc-aero --help`` stays fast::

    import docopt_cli as d
    s = d.solve_cruise(d.load_problem("configs/efanx.yaml"))
    print(s.status, s.doc_usd, s.flight_time, s.fuel_mass, s.charge_used)

Layers: the core (``model``, ``atmosphere``, ``aerodynamics``, ``propulsion``, ``cost``,
``units``, ``cruise/``, ``planning/``) is plain functions and frozen dataclasses on SI floats;
``config/`` validates YAML into it; ``runs`` turns a validated config into a result; ``cli/``
renders and writes reports.
"""

from __future__ import annotations

from importlib import import_module
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:  # for type checkers and editors; at run time __getattr__ imports lazily
    from .config import ConfigError, load_config, load_problem
    from .cruise import CruiseSolution, Status, solve_cruise
    from .flight import Arrival, FlightPlan, FlightSolution, Hover, Reserve, fly, solve_flight
    from .model import Aircraft, Costs, CruiseMission, CruiseProblem
    from .planning.cities import City
    from .planning.plan import PlannerSettings, PlanningError, RoutePlan, plan_route
    from .runs import SolveRun, run_plan, run_solve

#: Public name -> the module that defines it.
_EXPORTS = {
    "Aircraft": "docopt_cli.model",
    "Costs": "docopt_cli.model",
    "CruiseMission": "docopt_cli.model",
    "CruiseProblem": "docopt_cli.model",
    "CruiseSolution": "docopt_cli.cruise",
    "Status": "docopt_cli.cruise",
    "solve_cruise": "docopt_cli.cruise",
    "Arrival": "docopt_cli.flight.mission",
    "FlightPlan": "docopt_cli.flight.whole",
    "FlightSolution": "docopt_cli.flight.whole",
    "Hover": "docopt_cli.flight.whole",
    "Reserve": "docopt_cli.flight.reserve",
    "fly": "docopt_cli.flight.mission",
    "solve_flight": "docopt_cli.flight.whole",
    "City": "docopt_cli.planning.cities",
    "PlannerSettings": "docopt_cli.planning.plan",
    "PlanningError": "docopt_cli.planning.plan",
    "RoutePlan": "docopt_cli.planning.plan",
    "plan_route": "docopt_cli.planning.plan",
    "ConfigError": "docopt_cli.config",
    "load_config": "docopt_cli.config",
    "load_problem": "docopt_cli.config",
    "SolveRun": "docopt_cli.runs",
    "run_solve": "docopt_cli.runs",
    "run_plan": "docopt_cli.runs",
}

__all__ = [
    "Aircraft",
    "Arrival",
    "City",
    "ConfigError",
    "Costs",
    "CruiseMission",
    "CruiseProblem",
    "CruiseSolution",
    "FlightPlan",
    "FlightSolution",
    "Hover",
    "PlannerSettings",
    "PlanningError",
    "Reserve",
    "RoutePlan",
    "SolveRun",
    "Status",
    "__version__",
    "fly",
    "load_config",
    "load_problem",
    "plan_route",
    "run_plan",
    "run_solve",
    "solve_cruise",
    "solve_flight",
]


def _version() -> str:
    # Written once in _version.py (pyproject.toml reads it there at build time), so that the
    # commands need not search the installed distributions' metadata to name themselves in
    # reports.
    from ._version import __version__

    return __version__


def __getattr__(name: str) -> Any:
    if name == "__version__":
        value = _version()
    elif name in _EXPORTS:
        value = getattr(import_module(_EXPORTS[name]), name)
    else:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(__all__))
