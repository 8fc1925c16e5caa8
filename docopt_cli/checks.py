"""Checks of the public API's arguments: a wrong type is a ``TypeError`` and a wrong value a
``ValueError``, each naming the argument (``aircraft.wing_area``, ``settings.time_limit``),
before any work. The CLI validates its files with the config models; these guard the Python
API, and accept everything those models accept."""

from __future__ import annotations

import math
import numbers
from typing import Any

import numpy as np


def number(value: Any, name: str, *, gt: float | None = None, ge: float | None = None,
           le: float | None = None, lt: float | None = None) -> float:
    """``value`` as a finite float within the bounds.

    Raises
    ------
    TypeError
        For something that is not a real number (a bool, a string, None).
    ValueError
        For NaN, an infinity or a value out of bounds.
    """
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise TypeError(f"{name} must be a number, not {type(value).__name__}")
    x = float(value)
    if not math.isfinite(x):
        raise ValueError(f"{name} must be finite, not {x}")
    for bound, ok, word in ((gt, lambda b: x > b, ">"), (ge, lambda b: x >= b, ">="),
                            (le, lambda b: x <= b, "<="), (lt, lambda b: x < b, "<")):
        if bound is not None and not ok(bound):
            raise ValueError(f"{name} must be {word} {bound:g}, not {x:g}")
    return x


def optional_number(value: Any, name: str, **bounds) -> float | None:
    """:func:`number`, or None."""
    return None if value is None else number(value, name, **bounds)


def integer(value: Any, name: str, *, ge: int | None = None, le: int | None = None) -> int:
    """``value`` as an int within the bounds (a bool or a float is a TypeError)."""
    if isinstance(value, bool) or not isinstance(value, numbers.Integral):
        raise TypeError(f"{name} must be a whole number, not {type(value).__name__}")
    n = int(value)
    if ge is not None and n < ge:
        raise ValueError(f"{name} must be >= {ge}, not {n}")
    if le is not None and n > le:
        raise ValueError(f"{name} must be <= {le}, not {n}")
    return n


def boolean(value: Any, name: str) -> bool:
    """``value`` if it is a bool (numpy's too)."""
    if not isinstance(value, (bool, np.bool_)):
        raise TypeError(f"{name} must be True or False, not {type(value).__name__}")
    return bool(value)


def choice(value: Any, name: str, options: tuple[str, ...]) -> str:
    """``value`` if it is one of ``options``."""
    if not isinstance(value, str):
        raise TypeError(f"{name} must be a string, not {type(value).__name__}")
    if value not in options:
        raise ValueError(f"{name} must be one of {', '.join(options)}, not {value!r}")
    return value


def instance(value: Any, name: str, kind: type | tuple[type, ...]) -> Any:
    """``value`` if it is an instance of ``kind``."""
    if not isinstance(value, kind):
        names = " or ".join(k.__name__ for k in (kind if isinstance(kind, tuple) else (kind,)))
        raise TypeError(f"{name} must be a {names}, not {type(value).__name__}")
    return value


def point(value: Any, name: str) -> np.ndarray:
    """``value`` as a finite point ``[x, y]`` [m]."""
    try:
        p = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise TypeError(f"{name} must be a point [x, y] of numbers") from None
    if p.shape != (2,):
        raise ValueError(f"{name} must be a point [x, y], not an array of shape {p.shape}")
    if not np.all(np.isfinite(p)):
        raise ValueError(f"{name} must be finite, not {p.tolist()}")
    return p


def check_aircraft(aircraft, name: str = "aircraft") -> None:
    """The fields of an :class:`~docopt_cli.model.Aircraft` (bounds of the config's)."""
    from .model import Aircraft

    instance(aircraft, name, Aircraft)
    a = aircraft
    number(a.wing_area, f"{name}.wing_area", gt=0)
    number(a.cd0, f"{name}.cd0", gt=0)
    number(a.cd2, f"{name}.cd2", ge=0)
    number(a.tsfc, f"{name}.tsfc", ge=0)
    number(a.battery_voltage, f"{name}.battery_voltage", gt=0)
    number(a.battery_capacity, f"{name}.battery_capacity", gt=0)
    number(a.electrical_efficiency, f"{name}.electrical_efficiency", gt=0, le=1)
    number(a.hybridization, f"{name}.hybridization", ge=0, le=1)
    number(a.fuel_heating_value, f"{name}.fuel_heating_value", gt=0)
    number(a.stall_margin, f"{name}.stall_margin", ge=1)
    for field in ("empty_mass", "max_takeoff_mass", "cl_max", "max_mach", "max_airspeed",
                  "max_power", "zero_fuel_mass", "ceiling"):
        optional_number(getattr(a, field), f"{name}.{field}", gt=0)
    for field in ("max_climb_rate", "max_descent_rate"):  # the config's bounds [m/s]
        optional_number(getattr(a, field), f"{name}.{field}", gt=0, le=100)
    if a.vtol is not None:
        from .model import Vtol

        instance(a.vtol, f"{name}.vtol", Vtol)
        number(a.vtol.disk_area, f"{name}.vtol.disk_area", gt=0, le=1e4)
        number(a.vtol.figure_of_merit, f"{name}.vtol.figure_of_merit", gt=0, le=1)


def check_costs(costs, name: str = "costs") -> None:
    """The fields of :class:`~docopt_cli.model.Costs`."""
    from .model import Costs

    instance(costs, name, Costs)
    for field in ("time", "electricity", "fuel", "battery_wear"):
        number(getattr(costs, field), f"{name}.{field}", ge=0)


def check_mission(mission, name: str = "mission", distance: bool = True) -> None:
    """The fields of :class:`~docopt_cli.model.CruiseMission` (``distance``: also its
    distance, which a planned route replaces)."""
    from .model import CruiseMission, Wind

    instance(mission, name, CruiseMission)
    m = mission
    if distance:
        number(m.distance, f"{name}.distance", gt=0, le=40_075_000)  # the config's bound
    number(m.air_density, f"{name}.air_density", gt=0)
    number(m.initial_weight, f"{name}.initial_weight", gt=0)
    number(m.initial_charge, f"{name}.initial_charge", ge=0)
    number(m.gravity, f"{name}.gravity", gt=0)
    optional_number(m.altitude, f"{name}.altitude")
    number(m.reserve_charge, f"{name}.reserve_charge", ge=0)
    number(m.fuel_reserve, f"{name}.fuel_reserve", ge=0)
    if m.wind is not None:
        instance(m.wind, f"{name}.wind", Wind)


def check_problem(problem, name: str = "problem") -> None:
    """A :class:`~docopt_cli.model.CruiseProblem` and its parts."""
    from .model import CruiseProblem

    instance(problem, name, CruiseProblem)
    check_aircraft(problem.aircraft, f"{name}.aircraft")
    check_costs(problem.costs, f"{name}.costs")
    check_mission(problem.mission, f"{name}.mission")


def check_city(city, name: str = "city") -> None:
    """A city of cylinders (finite centres, radii > 0, heights >= 0, of one length) or of
    footprints and zones."""
    from .planning.cities import City, PolygonCity

    instance(city, name, (City, PolygonCity))
    if isinstance(city, City):
        arrays = {}
        for field in ("x", "y", "radius", "height"):
            try:
                arrays[field] = np.asarray(getattr(city, field), dtype=float)
            except (TypeError, ValueError):
                raise TypeError(f"{name}.{field} must be an array of numbers") from None
            if arrays[field].ndim != 1 or not np.all(np.isfinite(arrays[field])):
                raise ValueError(f"{name}.{field} must be a 1-d array of finite numbers")
        if len({len(a) for a in arrays.values()}) != 1:
            raise ValueError(f"{name}: x, y, radius and height must have one length")
        if np.any(arrays["radius"] <= 0):
            raise ValueError(f"{name}.radius must be > 0")
        if np.any(arrays["height"] < 0):
            raise ValueError(f"{name}.height must be >= 0")
