"""The report files' formats: the profile and path CSV, the summary JSON and the route's
GeoJSON, as text (JSON-safe numbers: NaN and infinities become null)."""

from __future__ import annotations

import io
import json
import math

import numpy as np

PROFILE_COLUMNS = ("distance_m", "time_s", "airspeed_mps", "weight_n", "charge_c",
                   "costate_jw", "doc_usd", "doc_time_usd", "doc_electricity_usd",
                   "doc_fuel_usd", "ground_speed_mps", "headwind_mps", "crosswind_mps",
                   "voltage_v", "current_a", "state_of_charge", "battery_loss_w",
                   "wave_drag_n", "doc_battery_wear_usd")


def json_safe(x):
    """JSON-safe floats: NaN and infinities become None."""
    if isinstance(x, dict):
        return {k: json_safe(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [json_safe(v) for v in x]
    if isinstance(x, (float, np.floating)):
        x = float(x)
        return x if math.isfinite(x) else None
    if isinstance(x, np.integer):
        return int(x)
    return x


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
        "type": "Feature", "properties": json_safe(props),
        "geometry": {"type": "LineString",
                     "coordinates": [[round(float(a), 9), round(float(b), 9)]
                                     for a, b in zip(lon, lat)]}}]}
    return json.dumps(doc, indent=1, allow_nan=False) + "\n"
