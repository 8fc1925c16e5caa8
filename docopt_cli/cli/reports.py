"""Reports: the profile CSV and the summary JSON, built from core results and written atomically.

Nothing here computes physics beyond unit changes for display (C -> Ah, N -> kg, m/s -> Mach);
totals come from the solution object.
"""

from __future__ import annotations

import io
import json
import math
import os
import tempfile
from pathlib import Path

import numpy as np

from .. import __version__
from ..units import AMPERE_HOUR, HOUR, KILOMETRE, KILOWATT_HOUR

PROFILE_COLUMNS = ("distance_m", "time_s", "airspeed_mps", "weight_n", "charge_c",
                   "costate_jw", "doc_usd", "doc_time_usd", "doc_electricity_usd",
                   "doc_fuel_usd")


class ReportError(Exception):
    """The reports could not be written."""


def _clean(x):
    """JSON-safe floats: NaN and infinities become None."""
    if isinstance(x, dict):
        return {k: _clean(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [_clean(v) for v in x]
    if isinstance(x, (float, np.floating)):
        x = float(x)
        return x if math.isfinite(x) else None
    if isinstance(x, np.integer):
        return int(x)
    return x


def mach_numbers(airspeed, altitude):
    """Mach number of each airspeed at the altitude (ISA), or None outside the ISA range."""
    if altitude is None:
        return None
    from ..atmosphere import MAX_ALTITUDE, MIN_ALTITUDE, speed_of_sound

    if not MIN_ALTITUDE <= altitude <= MAX_ALTITUDE:
        return None
    return np.asarray(airspeed) / speed_of_sound(altitude)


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
    mach = mach_numbers(solution.airspeed, problem.mission.altitude)
    if mach is not None and mach.max() > 0.8 and problem.aircraft.max_mach is None:
        out.append(f"the optimum reaches Mach {mach.max():.2f} at {problem.mission.altitude:.0f} "
                   "m: past the drag-divergence Mach of most airframes, where the paper's "
                   "parabolic drag polar no longer holds")
    if solution.battery_shadow_price > 0:
        which = "the battery reserve binds" if problem.mission.reserve_charge > 0 else \
            "the battery's charge binds (it would run flat at the unconstrained optimum)"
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
    ac, m = problem.aircraft, problem.mission
    from ..aerodynamics import lift_coefficient

    cl = lift_coefficient(solution.airspeed, solution.weight, m.air_density, ac.wing_area)
    if cl.max() > 1.4:
        out.append(f"the optimum needs a lift coefficient of {cl.max():.2f}: near or past stall "
                   "for most wings")
    return out


def limits_active(solution) -> list[dict]:
    """Where each limit binds: ``[{"limit", "from_m", "to_m"}]`` over runs of samples."""
    out: list[dict] = []
    names = solution.active_limit
    if names.size == 0:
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


def solve_summary(solution, problem, *, config_path=None, unconstrained=None) -> dict:
    """The ``summary.json`` of a solve: totals, DOC breakdown, airspeed range, diagnostics;
    with ``unconstrained`` (the paper's optimum without limits and reserves), what they
    cost."""
    m = problem.mission
    summary = {
        "tool": f"doc-aero {__version__}",
        "config": str(config_path) if config_path is not None else None,
        "aircraft": problem.aircraft.name,
        "success": solution.success,
        "status": solution.status.value,
        "message": solution.message,
    }
    if solution.has_profile:
        flight_time = solution.flight_time
        doc = solution.total_doc
        mach = mach_numbers(solution.airspeed, m.altitude)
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
            "doc_per_hour_usd": doc / flight_time * HOUR,
            "initial_airspeed_mps": float(solution.airspeed[0]),
            "final_airspeed_mps": float(solution.airspeed[-1]),
            "min_airspeed_mps": float(solution.airspeed.min()),
            "max_airspeed_mps": float(solution.airspeed.max()),
            "max_mach": float(mach.max()) if mach is not None else None,
            "air_density_kg_m3": m.air_density,
            "altitude_m": m.altitude,
        })
        summary["limits_active"] = limits_active(solution)
        summary["battery_shadow_price_usd_per_kwh"] = solution.battery_shadow_price * KILOWATT_HOUR
        summary["fuel_shadow_price_usd_per_kg"] = solution.fuel_shadow_price * m.gravity
        if unconstrained is not None and unconstrained.has_profile:
            summary["unconstrained_doc_usd"] = unconstrained.total_doc
            summary["limits_cost_usd"] = solution.total_doc - unconstrained.total_doc
    summary["warnings"] = warnings_for(solution, problem)
    summary["solver"] = solver_diagnostics(solution)
    return _clean(summary)


def profile_csv(solution, extra_columns=None) -> str:
    """The profile as CSV text, one row per sample along the route."""
    columns = dict(zip(PROFILE_COLUMNS, (
        solution.distance, solution.time, solution.airspeed, solution.weight, solution.charge,
        solution.costate, solution.doc, solution.doc_time, solution.doc_electricity,
        solution.doc_fuel)))
    if extra_columns:
        columns.update(extra_columns)
    data = np.column_stack(list(columns.values()))
    buf = io.StringIO()
    buf.write(",".join(columns) + "\n")
    np.savetxt(buf, data, delimiter=",", fmt="%.12g")
    return buf.getvalue()


def summary_json(summary: dict) -> str:
    """The summary as indented JSON text."""
    return json.dumps(summary, indent=2, allow_nan=False) + "\n"


def write_reports(folder, files: dict[str, str | bytes]) -> list[Path]:
    """Write text (or PNG bytes) into ``folder`` atomically: all to temporary files, then
    rename.

    The folder is created when missing. On failure no file of ``files`` is left half-written
    and the temporary files are removed.

    Raises
    ------
    ReportError
        When the folder cannot be created or written.
    """
    folder = Path(folder)
    try:
        folder.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise ReportError(f"cannot create output folder {folder}: {exc.strerror}") from None
    if not folder.is_dir():
        raise ReportError(f"output path {folder} exists and is not a folder")
    temps: list[tuple[Path, Path]] = []
    try:
        for name, text in files.items():
            fd, tmp_name = tempfile.mkstemp(prefix=f".{name}.", suffix=".tmp", dir=folder)
            temps.append((Path(tmp_name), folder / name))
            if isinstance(text, bytes):
                with os.fdopen(fd, "wb") as fh:
                    fh.write(text)
            else:
                with os.fdopen(fd, "w", encoding="utf-8", newline="") as fh:
                    fh.write(text)
        mask = os.umask(0)
        os.umask(mask)
        for tmp, final in temps:
            os.chmod(tmp, 0o666 & ~mask)  # mkstemp makes 0600; reports are ordinary files
            os.replace(tmp, final)
    except OSError as exc:
        for tmp, _ in temps:
            tmp.unlink(missing_ok=True)
        raise ReportError(f"cannot write reports to {folder}: {exc.strerror or exc}") from None
    return [final for _, final in temps]


def plan_summary(route, *, config_path=None) -> dict:
    """The ``summary.json`` of a plan: the solve summary plus the path and the planner."""
    summary = solve_summary(route.cruise, route.problem, config_path=config_path)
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
    if route.reference is not None and route.reference.success:
        opt = route.reference.optimal_length
        summary["optimal_length_m"] = opt
        summary["suboptimality"] = p.length / opt - 1.0
    return _clean(summary)


def path_csv(waypoints) -> str:
    """Waypoints as CSV text (``x_m, y_m``)."""
    buf = io.StringIO()
    buf.write("x_m,y_m\n")
    np.savetxt(buf, np.asarray(waypoints), delimiter=",", fmt="%.12g")
    return buf.getvalue()
