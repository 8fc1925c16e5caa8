"""Rich rendering of summaries for the terminal (the CLI's presentation layer).

Every text that comes from the user (names, paths, messages that quote them) is escaped, so
that rich never reads it as markup: ``"E430 [v2]"`` shows as written.
"""

from __future__ import annotations

import io
import sys

from rich.console import Console
from rich.markup import escape
from rich.table import Table

from ..units import KILOMETRE, KILOMETRE_PER_HOUR


def _usd(x: float) -> str:
    """Money for the tables: cents from 100 USD up, else four significant digits (a drone's
    0.0004 USD of electricity is not 0.00, and two planners' 0.2356 and 0.2349 USD differ)."""
    return f"{x:,.2f}" if abs(x) >= 100 or x == 0 else f"{x:.4g}"

def _row(table, label, value, unit=""):
    table.add_row(label, value, unit)


def to_text(printer, summary: dict, written) -> str:
    """What ``printer(summary, written)`` shows, as text (with colours on a terminal), so that
    rendering can fail before any report is written."""
    buf = io.StringIO()
    tty = sys.stdout.isatty()
    console = Console(file=buf, force_terminal=tty, no_color=not tty,
                      width=Console().width if tty else 100)
    printer(summary, written, console)
    return buf.getvalue()


def print_solve_summary(summary: dict, written, console: Console | None = None):
    """Print the totals, the DOC breakdown, the airspeed range and the warnings."""
    console = console or Console()
    phases = summary.get("phases") or []
    what = "flight" if phases else "cruise"
    table = Table(title=f"Minimum-DOC {what}: {escape(str(summary['aircraft']))}",
                  title_justify="left",
                  show_header=True, header_style="bold")
    table.add_column("quantity")
    table.add_column("value", justify="right")
    table.add_column("unit")
    t = summary["flight_time_s"]
    _row(table, "distance", f"{summary['distance_m'] / KILOMETRE:,.3f}", "km")
    _row(table, "flight time", f"{t:,.1f} ({t / 60:.1f} min)", "s")
    vmin, vmax = summary["min_airspeed_mps"], summary["max_airspeed_mps"]
    if phases:
        _row(table, "cruise altitude", f"{summary['cruise_altitude_m']:,.0f}", "m")
    else:
        _row(table, "airspeed (start -> end)",
             f"{summary['initial_airspeed_mps'] / KILOMETRE_PER_HOUR:,.1f} -> "
             f"{summary['final_airspeed_mps'] / KILOMETRE_PER_HOUR:,.1f}", "km/h")
    _row(table, "airspeed range",
         f"{vmin / KILOMETRE_PER_HOUR:,.1f} - {vmax / KILOMETRE_PER_HOUR:,.1f}", "km/h")
    if summary.get("max_mach") is not None:
        ratio = summary["max_mach"] / vmax
        _row(table, "Mach range", f"{vmin * ratio:.3f} - {summary['max_mach']:.3f}", "")
    _row(table, "fuel burnt", f"{summary['fuel_mass_kg']:,.1f}", "kg")
    _row(table, "charge used", f"{summary['charge_used_ah']:,.2f}", "Ah")
    _row(table, "charge left", f"{summary['final_charge_ah']:,.2f}", "Ah")
    table.add_section()
    _row(table, "DOC: time", _usd(summary['doc_time_usd']), "USD")
    _row(table, "DOC: electricity", _usd(summary['doc_electricity_usd']), "USD")
    _row(table, "DOC: fuel", _usd(summary['doc_fuel_usd']), "USD")
    _row(table, "DOC total", f"[bold]{_usd(summary['doc_usd'])}[/bold]", "USD")
    _row(table, "DOC per hour", f"{summary['doc_per_hour_usd']:,.2f}", "USD/h")
    if phases:
        table.add_section()
        for ph in phases:
            _row(table, ph["name"].replace("_", " "),
                 f"{ph['time_s']:,.0f} s, {ph['distance_m'] / KILOMETRE:,.1f} km, "
                 f"{_usd(ph['doc_usd'])}", "USD")
    reserve = summary.get("reserve")
    if reserve:
        table.add_section()
        alternate = f" + {reserve['alternate_m'] / KILOMETRE:,.0f} km" \
            if reserve["alternate_m"] else ""
        _row(table, f"reserve ({escape(reserve['rule'])})",
             f"{reserve['minutes']:g} min{alternate}, {reserve['energy_kwh']:,.2f} kWh, "
             f"{reserve['fuel_kg']:,.1f} kg", "")
    if "implied_time_cost_usd_per_h" in summary:
        table.add_section()
        _row(table, "time price that arrives on time",
             f"{summary['implied_time_cost_usd_per_h']:,.2f}", "USD/h")
        _row(table, "what arriving on time costs", _usd(summary["arrival_cost_usd"]), "USD")
    if "still_air_doc_usd" in summary and summary["still_air_doc_usd"] != summary["doc_usd"]:
        table.add_section()
        _row(table, "mean ground speed",
             f"{summary['mean_ground_speed_mps'] / KILOMETRE_PER_HOUR:,.1f}", "km/h")
        still = summary.get("still_air_doc_usd")
        _row(table, "DOC in still air", "-" if still is None else _usd(still), "USD")
        unaware = summary.get("wind_unaware_doc_usd")
        if unaware is not None or not summary.get("phases"):  # a whole flight has none
            _row(table, "DOC flying the still-air profile",
                 "cannot be flown" if unaware is None else _usd(unaware), "USD")
    weather = summary.get("weather")
    if weather:
        table.add_section()
        n, plural = weather["rounds"], "" if weather["rounds"] == 1 else "s"
        # a whole flight: rounds of flights through the times; a level cruise: one solve
        # flies through the times, more only for the temperature's one density
        how = f"{n} round{plural} of the times" if summary.get("phases") else \
            f"the wind as it changes, {n} solve{plural}"
        _row(table, "weather", f"member {weather['member']}, {how}", "")
    ensemble = summary.get("ensemble")
    if ensemble:
        table.add_section()
        for r in ensemble["members"]:
            _row(table, f"member {r['member']}", "cannot be flown" if not r["success"] else
                 f"{_usd(r['doc_usd'])}, {r['flight_time_s']:,.1f} s", "USD")
        d = ensemble["doc_usd"]
        if d["mean"] is not None:
            _row(table, "DOC over the members", f"{_usd(d['mean'])} +- {d['std']:.3g}", "USD")
            _row(table, "DOC 10th - 90th percentile", f"{_usd(d['p10'])} - {_usd(d['p90'])}",
                 "USD")
    if "unconstrained_doc_usd" in summary:
        table.add_section()
        _row(table, "DOC without limits/reserves", _usd(summary['unconstrained_doc_usd']),
             "USD")
        _row(table, "what the limits cost", _usd(summary['limits_cost_usd']), "USD")
        if summary.get("battery_shadow_price_usd_per_kwh"):
            _row(table, "battery shadow price",
                 f"{summary['battery_shadow_price_usd_per_kwh']:,.4f}", "USD/kWh")
        if summary.get("fuel_shadow_price_usd_per_kg"):
            _row(table, "fuel shadow price", f"{summary['fuel_shadow_price_usd_per_kg']:,.4f}",
                 "USD/kg")
    console.print(table)
    sv = summary["solver"]
    rounds = f"{summary['fixed_point_rounds']} rounds of the phases, the cruise's " \
        if phases else ""
    console.print(f"solver: {sv['status']}, {rounds}{sv['iterations']} shooting iterations, "
                  f"{sv['steps']} RK4 steps, costate residual {sv['costate_residual']:.1e}, "
                  f"quintic residual {sv['quintic_residual']:.1e}, "
                  + ("|H| n/a (the wind varies along the route)"
                     if sv["hamiltonian_relative"] is None
                     else f"|H| {sv['hamiltonian_relative']:.1e} of the mean DOC rate"))
    for w in summary.get("warnings", []):
        console.print(f"[yellow]warning: {escape(w)}[/yellow]", soft_wrap=True)
    console.print("wrote " + escape(", ".join(str(p) for p in written)), soft_wrap=True)


def print_plan_summary(summary: dict, written, console: Console | None = None):
    """The planner's figures, then the cruise summary along the path."""
    console = console or Console()
    table = Table(title="Planned route", title_justify="left", header_style="bold")
    table.add_column("quantity")
    table.add_column("value", justify="right")
    table.add_column("unit")
    _row(table, "planner", escape(str(summary["planner"])), "")
    _row(table, "path length", f"{summary['path_length_m'] / KILOMETRE:,.4f}", "km")
    _row(table, "straight line", f"{summary['straight_line_m'] / KILOMETRE:,.4f}", "km")
    if "optimal_length_m" in summary:
        _row(table, "exact optimum", f"{summary['optimal_length_m'] / KILOMETRE:,.4f}", "km")
        _row(table, "suboptimality", f"{summary['suboptimality'] * 100:.3f}", "%")
    _row(table, "samples / tree nodes", f"{summary['samples']} / {summary['tree_size']}", "")
    _row(table, "planning time", f"{summary['planning_time_s']:.3f}", "s")
    _row(table, "blocking obstacles", f"{summary['blocking_obstacles']}", "")
    if summary.get("wind_speed_mps") or "wind_field_max_speed_mps" in summary:
        if "wind_field_max_speed_mps" in summary:
            nx, ny = summary["wind_field_grid"]
            _row(table, f"wind field ({nx} x {ny} grid), strongest",
                 f"{summary['wind_field_max_speed_mps']:.1f}", "m/s")
        else:
            _row(table, "wind speed", f"{summary['wind_speed_mps']:.1f}", "m/s")
        still = summary.get("still_air_route_doc_usd")
        _row(table, "DOC of the still-air route in this wind",
             "-" if still is None else f"{still:,.4f}", "USD")
    console.print(table)
    print_solve_summary(summary, written, console)
