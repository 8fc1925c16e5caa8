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
from ..aerodynamics import KORN_OFFSET
from ..units import AMPERE_HOUR, HOUR, KILOMETRE, KILOWATT_HOUR

PROFILE_COLUMNS = ("distance_m", "time_s", "airspeed_mps", "weight_n", "charge_c",
                   "costate_jw", "doc_usd", "doc_time_usd", "doc_electricity_usd",
                   "doc_fuel_usd", "ground_speed_mps", "headwind_mps", "crosswind_mps",
                   "voltage_v", "current_a", "state_of_charge", "battery_loss_w",
                   "wave_drag_n", "doc_battery_wear_usd")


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
    feasible = [a["altitude_m"] for a in table if a["doc_usd"] is not None]
    capped = any(a["status"] == "above_ceiling" for a in table)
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
    if summary.get("wind_unaware_doc_usd", 0.0) is None and solution.has_profile:
        summary["warnings"].append(f"the still-air optimum's airspeed profile cannot be flown "
                                   f"in this wind ({wind_unaware_note or 'see the profile'}): "
                                   "wind_unaware_doc_usd is null")
    summary["solver"] = solver_diagnostics(solution)
    return _clean(summary)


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


def _with_run_id(text: str, run_id: str | None) -> str:
    """CSV text with a last column ``run_id`` (the same value in every row)."""
    if run_id is None:
        return text
    lines = text.splitlines()
    out = [lines[0] + ",run_id"] + [f"{line},{run_id}" for line in lines[1:]]
    return "\n".join(out) + "\n"


def profile_csv(solution, extra_columns=None, run_id: str | None = None) -> str:
    """The profile as CSV text, one row per sample along the route (with ``run_id``, a last
    column naming the run)."""
    n = solution.distance.size

    def column(values):  # the battery's columns are empty for a solution made elsewhere
        return values if values.size == n else np.full(n, np.nan)

    wear = solution.doc_battery_wear if solution.doc_battery_wear.size else np.zeros(n)
    columns = dict(zip(PROFILE_COLUMNS, (
        solution.distance, solution.time, solution.airspeed, solution.weight, solution.charge,
        solution.costate, solution.doc, solution.doc_time, solution.doc_electricity,
        solution.doc_fuel, solution.ground_speed, solution.headwind, solution.crosswind,
        column(solution.terminal_voltage), column(solution.current),
        column(solution.state_of_charge), column(solution.battery_loss),
        column(solution.wave_drag), wear)))
    phase = getattr(solution, "phase", None)
    whole = phase is not None and phase.size == n
    if whole:
        columns["altitude_m"] = solution.altitude
        columns["vertical_speed_mps"] = solution.vertical_speed
    if extra_columns:
        columns.update(extra_columns)
    data = np.column_stack(list(columns.values()))
    buf = io.StringIO()
    np.savetxt(buf, data, delimiter=",", fmt="%.12g")
    rows = buf.getvalue().splitlines()
    header = ",".join(columns)
    if whole:  # the phase names, a text column
        assert phase is not None
        header += ",phase"
        rows = [f"{row},{name}" for row, name in zip(rows, phase)]
    return _with_run_id("\n".join([header, *rows]) + "\n", run_id)


def summary_json(summary: dict) -> str:
    """The summary as indented JSON text."""
    return json.dumps(summary, indent=2, allow_nan=False) + "\n"


#: The report files doc-aero writes. A run removes those of an earlier run that it does not
#: write itself (a plan's path.csv, figures without --plot), so that a folder never mixes runs;
#: other files in the folder are never touched.
REPORT_NAMES = ("summary.json", "profile.csv", "path.csv", "profile.png", "path.png",
                "convergence.png", "path.geojson", "map.html", "altitude.png", "ensemble.png")


def new_run_id() -> str:
    """A short random identifier shared by every file of one run."""
    import uuid

    return uuid.uuid4().hex[:12]


class ReportWriter:
    """Writes one run's reports into a folder, all or nothing.

    :meth:`stage` writes every file to a temporary file in the folder (creating the folder if
    needed); :meth:`commit` then takes an exclusive lock on the folder, removes the reports of
    an earlier run that this run does not write, and renames each temporary file into place,
    with SIGINT and SIGTERM held back until it is done. Leaving the ``with`` block without a
    commit (an error, Ctrl-C, SIGTERM) removes the temporary files and any folder that
    :meth:`stage` created, so a failed run leaves the folder as it was.
    """

    def __init__(self, folder):
        self.folder = Path(folder)
        self._temps: list[tuple[Path, Path]] = []
        self._created: list[Path] = []
        self._committed = False

    def __enter__(self) -> ReportWriter:
        return self

    def __exit__(self, *exc) -> None:
        if not self._committed:
            self.abort()

    def _make_folder(self) -> None:
        missing = []
        p = self.folder
        while not p.exists() and p != p.parent:
            missing.append(p)
            p = p.parent
        try:
            self.folder.mkdir(parents=True, exist_ok=True)
        except OSError as exc:
            raise ReportError(f"cannot create output folder {self.folder}: "
                              f"{exc.strerror or exc}") from None
        self._created = missing  # deepest first
        if not self.folder.is_dir():
            raise ReportError(f"output path {self.folder} exists and is not a folder")

    def stage(self, files: dict[str, str | bytes]) -> None:
        """Write every file to a temporary file in the folder."""
        self._make_folder()
        mask = os.umask(0)
        os.umask(mask)
        try:
            for name, content in files.items():
                fd, tmp_name = tempfile.mkstemp(prefix=f".{name}.", suffix=".tmp",
                                                dir=self.folder)
                self._temps.append((Path(tmp_name), self.folder / name))
                with os.fdopen(fd, "wb") as fh:
                    fh.write(content if isinstance(content, bytes) else content.encode("utf-8"))
                os.chmod(tmp_name, 0o666 & ~mask)  # mkstemp makes 0600; reports are ordinary
        except OSError as exc:
            self.abort()
            raise ReportError(f"cannot write reports to {self.folder}: "
                              f"{exc.strerror or exc}") from None

    def commit(self) -> list[Path]:
        """Rename the staged files into place under the folder's lock; returns their paths."""
        import signal

        held = {signal.SIGINT, signal.SIGTERM}
        old_mask = signal.pthread_sigmask(signal.SIG_BLOCK, held)
        lock = None
        backups: list[tuple[Path, Path]] = []  # (hard link of an earlier report, its name)
        try:
            lock = _lock_folder(self.folder)
            # Keep the earlier run's reports as hard links, so that a failure part-way through
            # the renames can put the folder back as it was.
            for name in REPORT_NAMES:
                final = self.folder / name
                if final.exists():
                    backup = self.folder / f".{name}.{os.getpid()}.bak"
                    os.link(final, backup)
                    backups.append((backup, final))
            written = {final.name for _, final in self._temps}
            for name in REPORT_NAMES:  # reports of an earlier run that this one does not write
                if name not in written:
                    (self.folder / name).unlink(missing_ok=True)
            # summary.json last: once it is there, every file it describes is too.
            order = sorted(self._temps, key=lambda pair: pair[1].name == "summary.json")
            for tmp, final in order:
                os.replace(tmp, final)
            self._committed = True
        except OSError as exc:
            _restore(backups, [final for _, final in self._temps])
            backups = []
            raise ReportError(f"cannot write reports to {self.folder}: "
                              f"{exc.strerror or exc}") from None
        finally:
            for backup, _ in backups:
                backup.unlink(missing_ok=True)
            if lock is not None:
                os.close(lock)  # releases the lock
            if not self._committed:
                self.abort()
            signal.pthread_sigmask(signal.SIG_SETMASK, old_mask)
        return [final for _, final in self._temps]

    def abort(self) -> None:
        """Remove the temporary files, and the folders that :meth:`stage` created if empty."""
        for tmp, _ in self._temps:
            try:
                tmp.unlink(missing_ok=True)
            except OSError:
                pass
        self._temps = [] if not self._committed else self._temps
        for folder in self._created:
            try:
                folder.rmdir()
            except OSError:
                break
        self._created = []


def _restore(backups: list[tuple[Path, Path]], new_names: list[Path]) -> None:
    """Put the earlier run's reports back after a failed commit: remove what this run renamed
    into place, then move each hard-linked earlier report back to its name."""
    kept = {final for _, final in backups}
    for final in new_names:
        if final not in kept:
            try:
                final.unlink(missing_ok=True)
            except OSError:
                pass
    for backup, final in backups:
        try:
            if final.exists() and os.path.samefile(backup, final):
                backup.unlink()  # never replaced: rename() between two links does nothing
            else:
                os.replace(backup, final)
        except OSError:
            pass


def _lock_folder(folder: Path) -> int:
    """An exclusive lock on the folder itself (never a lock file in it), as an open fd."""
    fd = os.open(folder, os.O_RDONLY)
    try:
        import fcntl

        fcntl.flock(fd, fcntl.LOCK_EX)
    except ImportError:  # no flock on this platform: renames are still atomic one by one
        pass
    except OSError:
        os.close(fd)
        raise
    return fd


def write_reports(folder, files: dict[str, str | bytes]) -> list[Path]:
    """Write text (or PNG bytes) into ``folder`` as one run's reports, all or nothing (see
    :class:`ReportWriter`).

    Raises
    ------
    ReportError
        When the folder cannot be created or written.
    """
    with ReportWriter(folder) as writer:
        writer.stage(files)
        return writer.commit()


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
    return _clean(summary)


def path_csv(waypoints, run_id: str | None = None, frame=None) -> str:
    """Waypoints as CSV text (``x_m, y_m``, with a local frame also ``lon, lat`` in degrees,
    and ``run_id``)."""
    buf = io.StringIO()
    w = np.asarray(waypoints, dtype=float)
    if frame is None:
        buf.write("x_m,y_m\n")
        np.savetxt(buf, w, delimiter=",", fmt="%.12g")
    else:
        lon, lat = frame.to_lonlat(w[:, 0], w[:, 1])
        buf.write("x_m,y_m,lon,lat\n")
        np.savetxt(buf, np.column_stack([w, lon, lat]), delimiter=",",
                   fmt=["%.12g", "%.12g", "%.9f", "%.9f"])
    return _with_run_id(buf.getvalue(), run_id)


def route_frame(route):
    """The local frame of a route's city (longitude/latitude in reports), or None."""
    return getattr(route.city, "frame", None)


def lonlat_columns(route, xy) -> dict:
    """``{"lon": ..., "lat": ...}`` of points of the route [deg], or {} without a frame."""
    frame = route_frame(route)
    if frame is None:
        return {}
    lon, lat = frame.to_lonlat(xy[:, 0], xy[:, 1])
    return {"lon": lon, "lat": lat}


def path_geojson(route, summary: dict) -> str:
    """The route as a GeoJSON Feature (a LineString in longitude/latitude, RFC 7946) with its
    length, DOC and planner as properties; needs a local frame."""
    frame = route_frame(route)
    wp = route.path.waypoints
    lon, lat = frame.to_lonlat(wp[:, 0], wp[:, 1])
    props = {"length_m": route.path.length, "doc_usd": summary.get("doc_usd"),
             "planner": route.path.planner, "flight_time_s": summary.get("flight_time_s"),
             "altitude_m": summary.get("altitude_m"), "run_id": summary.get("run_id"),
             "tool": summary.get("tool")}
    attribution = getattr(route.city, "attribution", None)
    if attribution:
        props["data_attribution"] = attribution
    doc = {"type": "FeatureCollection", "features": [{
        "type": "Feature", "properties": _clean(props),
        "geometry": {"type": "LineString",
                     "coordinates": [[round(float(a), 9), round(float(b), 9)]
                                     for a, b in zip(lon, lat)]}}]}
    return json.dumps(doc, indent=1, allow_nan=False) + "\n"
