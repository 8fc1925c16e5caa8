"""The summaries of ``summary.json``: a solve's totals, DOC breakdown, airspeed range, warnings
and diagnostics, and a plan's path and planner, built from core results.

Nothing here computes physics beyond unit changes for display (C -> Ah, N -> kg, m/s -> Mach);
totals come from the solution object.
"""

from __future__ import annotations

import numpy as np

from .. import __version__
from ..aerodynamics import KORN_OFFSET
from ..units import AMPERE_HOUR, HOUR, KILOMETRE, KILOWATT_HOUR
from .formats import json_safe, route_frame


def mach_numbers(airspeed, altitude, sound=None):
    """Mach number of each airspeed at the altitude (ISA; one or one per airspeed), or None
    outside the ISA range; with ``sound`` [m/s] (a weather file's), against that."""
    if sound is not None:
        return np.asarray(airspeed) / sound
    if altitude is None:
        return None
    from ..atmosphere import MAX_ALTITUDE, MIN_ALTITUDE, speed_of_sound

    if np.size(altitude) == 0 or not np.all((MIN_ALTITUDE <= np.asarray(altitude)) &
                                            (np.asarray(altitude) <= MAX_ALTITUDE)):
        return None
    return np.asarray(airspeed) / speed_of_sound(altitude)


def flight_samples(solution, problem):
    """``(airspeed, weight, air density, altitude)`` of the samples in flight: the cruise's
    (its density and altitude), or a whole flight's outside its hover phases (ISA density at
    each sample's altitude)."""
    m = problem.mission
    altitude = getattr(solution, "altitude", None)
    if altitude is None or altitude.size == 0:
        return solution.airspeed, solution.weight, m.air_density, m.altitude
    from ..atmosphere import air_density

    flying = solution.airspeed > 0
    h = altitude[flying]
    return solution.airspeed[flying], solution.weight[flying], air_density(h), h


def solver_diagnostics(solution) -> dict:
    """The solver block of ``summary.json``."""
    return {
        "success": solution.success,
        "status": solution.status.value,
        "message": solution.message,
        "initial_costate_usd_per_n": solution.initial_costate,
        "costate_residual": solution.costate_residual,
        "quintic_residual": solution.quintic_residual,
        "hamiltonian_max_usd_per_s": solution.hamiltonian_max,
        "hamiltonian_relative": solution.hamiltonian_relative,
        "iterations": solution.iterations,
        "steps": solution.steps,
        "infeasible_at_m": solution.infeasible_at,
    }


def warnings_for(solution, problem) -> list[str]:
    """Plain-language warnings about the validity of the model along the solution."""
    out: list[str] = []
    if not solution.has_profile:
        return out
    airspeed, weight, density, altitude = flight_samples(solution, problem)
    mach = mach_numbers(airspeed, altitude, problem.mission.speed_of_sound)
    rise = max_mach_drag_rise(solution, problem)
    if rise is not None and rise > KORN_OFFSET:
        out.append(f"the optimum flies {rise:.3f} past the critical Mach number: beyond drag "
                   f"divergence (Mcrit + {KORN_OFFSET:.3f}), where the Korn equation's "
                   "quartic drag rise is an extrapolation")
    if problem.aircraft.wave_drag is None and mach is not None and mach.max() > 0.8 and \
            problem.aircraft.max_mach is None:
        at = float(np.atleast_1d(altitude)[int(np.argmax(mach))] if np.ndim(altitude) else
                   altitude)
        out.append(f"the optimum reaches Mach {mach.max():.2f} at {at:.0f} "
                   "m: past the drag-divergence Mach of most airframes, where the paper's "
                   "parabolic drag polar no longer holds")
    if solution.battery_shadow_price > 0:
        which = "the battery reserve binds" if problem.mission.reserve_charge > 0 else \
            "the battery's charge binds (without it the optimum would run the battery flat)"
        out.append(f"{which}: the optimum flies slower than it otherwise "
                   f"would, as if battery energy cost "
                   f"{solution.battery_shadow_price * KILOWATT_HOUR:.4f} USD/kWh more")
    if solution.fuel_shadow_price > 0:
        per_kg = solution.fuel_shadow_price * problem.mission.gravity
        out.append(f"the fuel on board binds: the optimum saves fuel as if each kg left at the "
                   f"destination were worth {per_kg:.3f} USD")
    for run in limits_active(solution):
        out.append(f"the {run['limit']} limit binds from {run['from_m'] / KILOMETRE:.1f} km to "
                   f"{run['to_m'] / KILOMETRE:.1f} km")
    table = getattr(solution, "altitudes", ())
    unsettled = [a["altitude_m"] for a in table if a["status"] == "shooting_failed"]
    if unsettled:
        out.append("no verdict at the cruise altitudes " + ", ".join(f"{h:.0f}" for h in
                                                                       unsettled)
                   + " m (the solver did not settle there): the cheapest of the others is "
                   "flown, and one of those might have been cheaper")
    from ..flight.whole import ABOVE_CEILING

    feasible = [a["altitude_m"] for a in table if a["doc_usd"] is not None]
    capped = any(a["status"] == ABOVE_CEILING for a in table)
    if len(feasible) > 1 and capped and solution.cruise_altitude == max(feasible):
        out.append(f"the cheapest cruise altitude is the highest candidate under the "
                   f"aircraft's ceiling ({solution.cruise_altitude:.0f} m)")
    elif len(feasible) > 1 and solution.cruise_altitude in (min(feasible), max(feasible)):
        edge = "highest" if solution.cruise_altitude == max(feasible) else "lowest"
        out.append(f"the cheapest cruise altitude is the {edge} feasible candidate "
                   f"({solution.cruise_altitude:.0f} m): the optimum may lie beyond the range")
    ac = problem.aircraft
    from ..aerodynamics import lift_coefficient

    cl = lift_coefficient(airspeed, weight, density, ac.wing_area)
    if cl.size and cl.max() > 1.4:
        out.append(f"the optimum needs a lift coefficient of {cl.max():.2f}: near or past stall "
                   "for most wings")
    return out


def battery_summary(solution, problem) -> dict:
    """The battery's and the wave drag's totals of ``summary.json`` (issue 22)."""
    soc = solution.state_of_charge
    current, volts = solution.current, solution.terminal_voltage
    return {
        "battery_loss_kwh": solution.battery_loss_energy / KILOWATT_HOUR,
        "final_state_of_charge": float(soc[-1]) if soc.size else
        float(solution.charge[-1]) / problem.aircraft.battery_charge_capacity,
        "min_voltage_v": float(volts.min()) if volts.size else None,
        "max_current_a": float(current.max()) if current.size else None,
        "max_mach_drag_rise": max_mach_drag_rise(solution, problem),
    }


def max_mach_drag_rise(solution, problem) -> float | None:
    """How far past its critical Mach number the optimum flies at most, ``max(M - Mcrit)``
    (negative below it), with wave drag; None without."""
    wd = problem.aircraft.wave_drag
    airspeed, weight, density, altitude = flight_samples(solution, problem)
    mach = mach_numbers(airspeed, altitude, problem.mission.speed_of_sound)
    if wd is None or mach is None:
        return None
    from ..aerodynamics import critical_mach, lift_coefficient

    cl = lift_coefficient(airspeed, weight, density, problem.aircraft.wing_area)
    return float(np.max(mach - critical_mach(cl, wd.sweep, wd.thickness_ratio,
                                             wd.airfoil_factor)))


def limits_active(solution) -> list[dict]:
    """Where each limit binds: ``[{"limit", "from_m", "to_m"}]`` over runs of samples."""
    out: list[dict] = []
    names = solution.active_limit
    if names.size == 0 or not any(names):  # no limit binds anywhere: skip the Python loop
        return out
    r = solution.distance
    start = None
    for i, name in enumerate(list(names) + [""]):
        prev = names[i - 1] if i > 0 else ""
        if name != prev:
            if prev:
                out.append({"limit": prev, "from_m": float(r[start]), "to_m": float(r[i - 1])})
            start = i
    return out


def solve_summary(solution, problem, *, config_path=None, unconstrained=None,
                  run_id: str | None = None, still_air=None,
                  wind_unaware_doc: float | None = None,
                  wind_unaware_note: str | None = None, wind_comparison: bool = True,
                  wear_unaware_doc: float | None = None) -> dict:
    """The ``summary.json`` of a solve: totals, DOC breakdown, airspeed range, diagnostics;
    with ``unconstrained`` (the paper's optimum without limits and reserves), what they
    cost."""
    m = problem.mission
    summary = {
        "tool": f"doc-aero {__version__}",
        "run_id": run_id,
        "config": str(config_path) if config_path is not None else None,
        "aircraft": problem.aircraft.name,
        "success": solution.success,
        "status": solution.status.value,
        "message": solution.message,
    }
    if solution.has_profile:
        flight_time = solution.flight_time
        doc = solution.total_doc
        airspeed, _, _, altitude = flight_samples(solution, problem)
        mach = mach_numbers(airspeed, altitude, problem.mission.speed_of_sound)
        summary.update({
            "distance_m": float(solution.distance[-1]),
            "flight_time_s": flight_time,
            "fuel_mass_kg": solution.fuel_mass,
            "charge_used_ah": solution.charge_used / AMPERE_HOUR,
            "final_charge_ah": float(solution.charge[-1]) / AMPERE_HOUR,
            "initial_weight_n": float(solution.weight[0]),
            "final_weight_n": float(solution.weight[-1]),
            "doc_usd": doc,
            "doc_time_usd": float(solution.doc_time[-1]),
            "doc_electricity_usd": float(solution.doc_electricity[-1]),
            "doc_fuel_usd": float(solution.doc_fuel[-1]),
            "doc_battery_wear_usd": float(solution.doc_battery_wear[-1])
            if solution.doc_battery_wear.size else 0.0,
            "doc_per_hour_usd": doc / flight_time * HOUR,
            "initial_airspeed_mps": float(solution.airspeed[0]),
            "final_airspeed_mps": float(solution.airspeed[-1]),
            "min_airspeed_mps": float(airspeed.min()),
            "max_airspeed_mps": float(solution.airspeed.max()),
            "max_mach": float(mach.max()) if mach is not None else None,
            "air_density_kg_m3": m.air_density,
            "altitude_m": m.altitude,
        })
        summary.update(battery_summary(solution, problem))
        summary.update(flight_summary(solution))
        if not problem.costs.is_paper_model:
            summary["wear_unaware_doc_usd"] = wear_unaware_doc
        summary["limits_active"] = limits_active(solution)
        summary["battery_shadow_price_usd_per_kwh"] = solution.battery_shadow_price * KILOWATT_HOUR
        summary["fuel_shadow_price_usd_per_kg"] = solution.fuel_shadow_price * m.gravity
        in_wind = problem.mission.wind is not None and not problem.mission.wind.is_calm
        summary["mean_ground_speed_mps"] = float(solution.distance[-1]) / flight_time
        if wind_comparison:
            summary["still_air_doc_usd"] = (still_air.doc_usd if still_air is not None and
                                            still_air.has_profile else None) if in_wind else doc
            summary["wind_unaware_doc_usd"] = wind_unaware_doc if in_wind else doc
        if unconstrained is not None and unconstrained.has_profile:
            summary["unconstrained_doc_usd"] = unconstrained.total_doc
            summary["limits_cost_usd"] = solution.total_doc - unconstrained.total_doc
    summary["warnings"] = warnings_for(solution, problem)
    if summary.get("wind_unaware_doc_usd", 0.0) is None and bool(getattr(solution, "phases", None)):
        summary["warnings"].append(f"wind_unaware_doc_usd is null: {wind_unaware_note}")
    elif summary.get("wind_unaware_doc_usd", 0.0) is None and solution.has_profile:
        summary["warnings"].append(f"the still-air optimum's airspeed profile cannot be flown "
                                   f"in this wind ({wind_unaware_note or 'see the profile'}): "
                                   "wind_unaware_doc_usd is null")
    summary["solver"] = solver_diagnostics(solution)
    return json_safe(summary)


def flight_summary(solution) -> dict:
    """What a whole flight adds to ``summary.json``: its phases, the cruise altitude (and the
    DOC of each candidate), the reserve and the arrival's time price."""
    if not getattr(solution, "phases", ()):
        return {}
    out = {"altitude_m": solution.cruise_altitude, "cruise_altitude_m": solution.cruise_altitude,
           "phases": [dict(p) for p in solution.phases], "fixed_point_rounds": solution.rounds}
    if solution.altitudes:
        out["altitudes"] = [dict(a) for a in solution.altitudes]
    if getattr(solution, "reserve", None):
        out["reserve"] = dict(solution.reserve)
    if getattr(solution, "arrival", None):
        out.update(solution.arrival)
    return out


def plan_summary(route, *, config_path=None, run_id: str | None = None) -> dict:
    """The ``summary.json`` of a plan: the solve summary plus the path and the planner."""
    summary = solve_summary(route.cruise, route.problem, config_path=config_path,
                            run_id=run_id, wind_comparison=False)
    p = route.path
    summary.update({
        "path_length_m": p.length,
        "straight_line_m": route.straight_line,
        "planner": p.planner,
        "samples": p.samples,
        "tree_size": p.tree_size,
        "planning_time_s": p.planning_time,
        "planner_message": p.message,
        "waypoints": len(p.waypoints),
        "blocking_obstacles": len(route.disks),
        "doc_per_km_usd": route.doc_per_metre * KILOMETRE,
    })
    if route.wind is not None:
        if hasattr(route.wind, "at"):  # a wind field
            summary["wind_field_max_speed_mps"] = route.wind.speed_max
            summary["wind_field_grid"] = [len(route.wind.x), len(route.wind.y)]
        else:
            summary["wind_speed_mps"] = route.wind.speed
        summary["still_air_route_doc_usd"] = route.still_air_route_doc
        summary["warnings"] = list(summary.get("warnings", [])) + list(route.notes)
    elif route.notes:
        summary["warnings"] = list(summary.get("warnings", [])) + list(route.notes)
    frame = route_frame(route)
    if frame is not None:
        wp = p.waypoints
        lon, lat = frame.to_lonlat(wp[[0, -1], 0], wp[[0, -1], 1])
        summary["origin"] = {"lon": frame.lon, "lat": frame.lat}
        summary["start_lonlat"] = [float(lon[0]), float(lat[0])]
        summary["goal_lonlat"] = [float(lon[1]), float(lat[1])]
    if route.reference is not None and route.reference.success:
        opt = route.reference.optimal_length
        summary["optimal_length_m"] = opt
        summary["suboptimality"] = p.length / opt - 1.0
    return json_safe(summary)
