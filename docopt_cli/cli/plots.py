"""Figures (matplotlib, an optional extra): the airspeed, weight and charge profile as in the
paper's Figs. 3 and 5, the path through the city seen from above, and the planner's
convergence. Each function returns PNG bytes, so that reports are written atomically."""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from ..reports.figures import png, pyplot
from ..units import AMPERE_HOUR, KILOMETRE, KILOMETRE_PER_HOUR


def _battery_panel(ax, r, solution, battery) -> None:
    """Terminal voltage (left axis) and current (right axis), the limits as dashed lines, and
    the stretches where a battery limit binds shaded."""
    ax.plot(r, solution.terminal_voltage, color="tab:blue", lw=1.8, label="terminal voltage")
    ax.set_ylabel("terminal voltage [V]", color="tab:blue")
    ax.grid(alpha=0.3)
    lines = [ax.lines[-1]]
    if battery.min_voltage is not None:
        lines.append(ax.axhline(battery.min_voltage, color="tab:blue", ls="--", lw=1,
                                label="min_battery_voltage"))
    right = ax.twinx()
    lines.append(right.plot(r, solution.current, color="tab:purple", lw=1.8,
                            label="current")[0])
    right.set_ylabel("current [A]", color="tab:purple")
    if battery.max_current is not None:
        lines.append(right.axhline(battery.max_current, color="tab:purple", ls="--", lw=1,
                                   label="max_battery_current"))
    binding = np.isin(solution.active_limit, ("max_battery_current", "min_battery_voltage",
                                              "battery_max_power"))
    if binding.any():
        ax.fill_between(r, 0, 1, where=binding, transform=ax.get_xaxis_transform(),
                        color="tab:orange", alpha=0.15, label="a battery limit binds")
        lines.append(ax.collections[-1])
    ax.legend(lines, [ln.get_label() for ln in lines], loc="best", fontsize=8)


def _least_span(ax, values) -> None:
    """Widen the y-axis about the data to :data:`MIN_SPAN` of their mean, saying so."""
    lo, hi = float(np.min(values)), float(np.max(values))
    mid = 0.5 * (lo + hi)
    need = MIN_SPAN * max(abs(mid), 1e-9)
    if hi - lo >= need:
        return
    pad = 0.5 * (need - (hi - lo))
    ax.set_ylim(lo - pad, hi + pad)
    ax.text(0.99, 0.03, f"axis widened to {MIN_SPAN:.0%} of the value", ha="right",
            va="bottom", transform=ax.transAxes, fontsize=7, color="0.4")


#: Least span of a profile panel's y-axis, relative to its mean value: a change of 1 % must
#: not fill the panel (926 to 935 km/h looked like a steep fall).
MIN_SPAN = 0.10


def profile_png(solution, title, waypoint_distances=None, battery=None,
                reserve_charge: float = 0.0) -> bytes:
    """Airspeed [km/h] (and the ground speed in wind), weight [N] and battery charge [Ah]
    against distance [km], each y-axis spanning at least :data:`MIN_SPAN` of its mean (said on
    the panel when widened); the battery reserve [C] as a line; with a ``battery`` model
    (:class:`~docopt_cli.battery.Battery`), a fourth panel of its terminal voltage and
    current, with its limits and where they bind."""
    plt = pyplot()
    altitude = getattr(solution, "altitude", np.empty(0))
    whole = altitude.size == solution.distance.size and altitude.size > 0
    panels = (3 if battery is None else 4) + whole
    fig, axes = plt.subplots(panels, 1, figsize=(7, 2.5 * panels), sharex=True)
    if whole:  # a whole flight: its altitude on a panel of its own, on top
        _altitude_panel(axes[0], solution)
        axes = axes[1:]
    r = solution.distance / KILOMETRE
    series = [(solution.airspeed / KILOMETRE_PER_HOUR, "airspeed [km/h]"),
              (solution.weight, "weight [N]"),
              (solution.charge / AMPERE_HOUR, "battery charge [Ah]")]
    ground = getattr(solution, "ground_speed", np.empty(0))
    for i, (ax, (y, label)) in enumerate(zip(axes, series)):
        ax.plot(r, y, color="tab:red", lw=1.8, label=label.split(" [")[0])
        shown = [y]
        if i == 0 and ground.size == r.size and not np.allclose(ground, solution.airspeed):
            g = ground / KILOMETRE_PER_HOUR
            ax.plot(r, g, color="tab:gray", lw=1.2, ls="--", label="ground speed")
            shown.append(g)
            ax.legend(loc="best", fontsize=8)
        if i == 2 and reserve_charge > 0:
            ax.axhline(reserve_charge / AMPERE_HOUR, color="tab:blue", ls="--", lw=1,
                       label="reserve")
            shown.append(np.array([reserve_charge / AMPERE_HOUR]))
            ax.legend(loc="best", fontsize=8)
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
        _least_span(ax, np.concatenate(shown))
        if waypoint_distances is not None:
            yw = np.interp(waypoint_distances / KILOMETRE, r, y)
            ax.plot(waypoint_distances / KILOMETRE, yw, "o", ms=4, mfc="none", color="tab:green",
                    label="waypoints")
    _limit_bands(axes[0], solution)
    if waypoint_distances is not None or getattr(solution, "active_limit", np.empty(0)).size:
        axes[0].legend(loc="best", fontsize=8)
    if battery is not None and solution.current.size == r.size:
        _battery_panel(axes[3], r, solution, battery)
    axes[-1].set_xlabel("distance travelled [km]")
    (fig.axes[0]).set_title(title)
    return png(fig)


#: Colours of the bands where a limit binds, by limit (others take the next of LIMIT_CYCLE).
LIMIT_COLOURS = {"stall": "tab:purple", "max_mach": "tab:orange", "max_airspeed": "tab:orange",
                 "max_power": "tab:brown", "max_climb_rate": "tab:olive",
                 "max_descent_rate": "tab:cyan", "min_vertical_rate": "tab:gray",
                 "idle_thrust": "tab:blue"}
LIMIT_CYCLE = ("tab:pink", "tab:green", "tab:olive", "tab:cyan")


def _limit_bands(ax, solution) -> None:
    """Faint bands over the distances where each limit binds (one legend entry a limit; a
    sample where two bind counts for both)."""
    from ..reports.summary import limits_active

    runs = limits_active(solution)
    if not runs:
        return
    seen: dict[str, str] = {}
    for run in runs:
        for name in run["limit"].split("+"):
            colour = seen.get(name) or LIMIT_COLOURS.get(name) or \
                LIMIT_CYCLE[len(seen) % len(LIMIT_CYCLE)]
            label = None if name in seen else f"{name.replace('_', ' ')} binds"
            seen[name] = colour
            lo, hi = run["from_m"] / KILOMETRE, run["to_m"] / KILOMETRE
            if hi <= lo:  # one sample: a thin band, so that it shows
                span = max(float(solution.distance[-1]) / KILOMETRE, 1e-9) * 2e-3
                lo, hi = lo - span, hi + span
            ax.axvspan(lo, hi, color=colour, alpha=0.12, lw=0, label=label)


#: Colours of a whole flight's phases.
PHASE_COLOURS = {"hover_takeoff": "tab:purple", "climb": "tab:orange", "cruise": "tab:red",
                 "descent": "tab:blue", "hover_landing": "tab:purple"}


def _altitude_panel(ax, solution) -> None:
    """A whole flight's altitude against distance, each phase in its colour."""
    r = solution.distance / KILOMETRE
    for name in dict.fromkeys(solution.phase):
        mask = solution.phase == name
        ax.plot(r[mask], solution.altitude[mask], color=PHASE_COLOURS.get(name, "black"),
                lw=1.8, label=name.replace("_", " "))
    ax.set_ylabel("altitude [m]")
    ax.grid(alpha=0.3)
    ax.legend(loc="best", fontsize=8)


def altitude_png(solution, title, ceiling: float | None = None) -> bytes:
    """The whole flight's DOC [USD] against the candidate cruise altitudes [m], the chosen one
    marked, the infeasible ones shown along the bottom and the candidates above the
    ``ceiling`` [m] shaded."""
    from ..flight.whole import ABOVE_CEILING, BELOW_ENDS, NOT_FLOWN

    plt = pyplot()
    fig, ax = plt.subplots(figsize=(7, 3.5))
    rows = solution.altitudes
    ok = [(a["altitude_m"], a["doc_usd"]) for a in rows if a["doc_usd"] is not None]
    bad = [a["altitude_m"] for a in rows if a["doc_usd"] is None and
           a["status"] not in NOT_FLOWN]
    high = [a["altitude_m"] for a in rows if a["status"] == ABOVE_CEILING]
    below = [a["altitude_m"] for a in rows if a["status"] == BELOW_ENDS]
    if ok:
        h, doc = np.array(ok).T
        ax.plot(h, doc, "o-", color="tab:red", lw=1.5, ms=4, label="DOC of the whole flight")
        ax.plot([solution.cruise_altitude], [solution.doc_usd], "*", color="black", ms=12,
                label=f"chosen: {solution.cruise_altitude:.0f} m")
        _least_span(ax, doc)
    if bad:
        low = ax.get_ylim()[0]
        ax.plot(bad, [low] * len(bad), "x", color="tab:gray", label="infeasible")
    if high:
        top = min(high) if ceiling is None else ceiling
        ax.axvspan(top, max(high), color="0.85", alpha=0.6, lw=0,
                   label=f"above the aircraft's ceiling ({top:,.0f} m): not flown")
    if below:
        ax.axvspan(min(below), max(below), color="0.7", alpha=0.4, lw=0,
                   label="below the departure or destination: not flown")
    ax.set_xlabel("cruise altitude [m]")
    ax.set_ylabel("DOC [USD]")
    ax.grid(alpha=0.3)
    ax.legend(loc="best", fontsize=8)
    ax.set_title(title)
    return png(fig)


def _draw_route(ax, waypoints, start, goal, tree, optimal, color, width) -> None:
    """The planner's tree (faint), the exact optimum (dashed), the path, start and goal."""
    from matplotlib.collections import LineCollection

    if tree is not None and len(tree):
        ax.add_collection(LineCollection(tree, colors="tab:blue", linewidths=0.4, alpha=0.25,
                                         label="planner's tree"))
    if optimal is not None:
        ax.plot(optimal[:, 0], optimal[:, 1], "--", color="tab:orange", lw=1.4,
                label="exact optimum")
    ax.plot(waypoints[:, 0], waypoints[:, 1], "-", color=color, lw=width, label="path")
    ax.plot(*start, "o", color=color, ms=8, label="start")
    ax.plot(*goal, "o", color="black", ms=8, label="goal")


#: Readable names of the planners, for titles.
PLANNER_NAMES = {"rrt_star": "RRT*", "informed_rrt_star": "informed RRT*",
                 "visibility": "exact planner", "polyanya": "exact planner (Polyanya)",
                 "roadmap": "roadmap", "rrt_connect": "RRT-Connect"}


def planner_name(name: str) -> str:
    """How a title names a planner (``rrt_star``: RRT*)."""
    return PLANNER_NAMES.get(name, name.replace("_", " "))


#: Wind-field arrows along each side of a path plot (about).
ARROWS = 12


def _draw_wind(ax, wind) -> None:
    """A uniform wind as one arrow where the air goes (upper left); a wind field as arrows on
    its grid points inside the plotted window (thinned to about :data:`ARROWS` along each
    side), scaled so the strongest spans the spacing between arrows. Call it once the axes'
    limits are set."""
    if wind is None:
        return
    if hasattr(wind, "at"):  # a WindField
        (x0, x1), (y0, y1) = sorted(ax.get_xlim()), sorted(ax.get_ylim())
        ix = np.nonzero((wind.x >= x0) & (wind.x <= x1))[0]
        iy = np.nonzero((wind.y >= y0) & (wind.y <= y1))[0]
        if ix.size == 0 or iy.size == 0:  # the window lies between grid lines or beyond
            xs, ys = np.linspace(x0, x1, ARROWS + 2)[1:-1], np.linspace(y0, y1, ARROWS + 2)[1:-1]
        else:
            xs = wind.x[ix[::max(1, math.ceil(ix.size / ARROWS))]]
            ys = wind.y[iy[::max(1, math.ceil(iy.size / ARROWS))]]
            if xs.size < 3:  # a coarse grid: arrows between its lines too
                xs = np.linspace(x0, x1, ARROWS + 2)[1:-1]
            if ys.size < 3:
                ys = np.linspace(y0, y1, ARROWS + 2)[1:-1]
        x, y = np.meshgrid(xs, ys)
        east, north = wind.at(np.stack([x, y], axis=-1))
        top = float(np.hypot(east, north).max())
        if top <= 0:
            return
        gaps = [float(np.diff(c).min()) for c in (xs, ys) if len(c) > 1]
        cell = min(gaps) if gaps else 1.0
        ax.quiver(x, y, east, north, color="tab:purple", alpha=0.8, angles="xy",
                  scale_units="xy", scale=top / (0.9 * cell), width=0.003,
                  label=f"wind (up to {top:.1f} m/s here)", zorder=3)
        return
    if wind.speed > 0:
        # In data coordinates (the axes are to scale): an arrow in axes fractions would turn
        # with the plot's width over height.
        (x0, x1), (y0, y1) = sorted(ax.get_xlim()), sorted(ax.get_ylim())
        half = 0.05 * min(x1 - x0, y1 - y0)
        cx, cy = x0 + 0.12 * (x1 - x0), y1 - 0.12 * (y1 - y0)
        ux, uy = wind.east / wind.speed, wind.north / wind.speed
        ax.annotate(f"wind {wind.speed:.1f} m/s", xy=(cx + half * ux, cy + half * uy),
                    xytext=(cx - half * ux, cy - half * uy), xycoords="data",
                    textcoords="data", arrowprops=dict(arrowstyle="->", color="tab:blue", lw=2),
                    color="tab:blue", zorder=4)


def path_png(city, altitude, clearance, waypoints, start, goal, tree=None, optimal=None,
             title="", wind=None) -> bytes:
    """Top view to scale: blocking cylinders filled, the others faint, the tree faint, the
    chosen path, start and goal, and the exact optimum when given."""
    if hasattr(city, "shapes"):  # footprints and zones
        return polygon_path_png(city, altitude, clearance, waypoints, start, goal, tree,
                                optimal, title, wind)
    plt = pyplot()
    from matplotlib.collections import PatchCollection
    from matplotlib.patches import Circle

    fig, ax = plt.subplots(figsize=(10, 5.6))
    blocking = city.height >= altitude
    low = [Circle((x, y), r) for x, y, r in zip(city.x[~blocking], city.y[~blocking],
                                                 city.radius[~blocking])]
    high = [Circle((x, y), r + clearance) for x, y, r in zip(city.x[blocking], city.y[blocking],
                                                              city.radius[blocking])]
    if low:
        ax.add_collection(PatchCollection(low, facecolor="0.85", edgecolor="none", alpha=0.6,
                                          label=f"lower than {altitude:g} m"))
    if high:
        ax.add_collection(PatchCollection(
            high, facecolor="0.35", edgecolor="none",
            label=f"blocking at {altitude:g} m"
                  + (f" (+ {clearance:g} m clearance)" if clearance else "")))
    _draw_route(ax, waypoints, start, goal, tree, optimal, "tab:red", 1.8)
    pts = np.concatenate([waypoints, [start, goal], np.column_stack([city.x, city.y])]) \
        if len(city) else np.concatenate([waypoints, [start, goal]])
    if city.extent is not None:
        ax.set_xlim(0, city.extent[0])
        ax.set_ylim(0, city.extent[1])
    else:
        pad = 0.03 * max(np.ptp(pts[:, 0]), np.ptp(pts[:, 1]), 1.0)
        ax.set_xlim(pts[:, 0].min() - pad, pts[:, 0].max() + pad)
        ax.set_ylim(pts[:, 1].min() - pad, pts[:, 1].max() + pad)
    _draw_wind(ax, wind)
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_title(title)
    ax.legend(loc="upper right", fontsize=8)
    return png(fig)


def polygon_path_png(city, altitude, clearance, waypoints, start, goal, tree=None, optimal=None,
                     title="", wind=None) -> bytes:
    """Top view to scale of a city of footprints and zones: blocking footprints dark, low ones
    faint, zones red, the blocking outline with its clearance dashed, cylinders as disks, the
    tree faint, the path, start and goal, and the data attribution."""
    plt = pyplot()
    from matplotlib.collections import LineCollection, PatchCollection
    from matplotlib.patches import Circle
    from matplotlib.patches import Polygon as Patch

    fig, ax = plt.subplots(figsize=(10, 7))
    blocks = city.blocks(altitude)
    zone = np.array([k == "zone" for k in city.kinds], dtype=bool)
    groups: list[tuple[np.ndarray, dict[str, Any]]] = [
              (~blocks & ~zone, dict(facecolor="0.86", edgecolor="0.75", linewidth=0.3)),
              (blocks & ~zone, dict(facecolor="0.3", edgecolor="0.2", linewidth=0.3)),
              (~blocks & zone, dict(facecolor="none", edgecolor="tab:red", linewidth=0.8,
                                    linestyle=":")),
              (blocks & zone, dict(facecolor="tab:red", edgecolor="tab:red", alpha=0.25,
                                   linewidth=1.0))]
    for mask, style in groups:
        patches = [Patch(np.asarray(g.exterior.coords), closed=True) for g in city.shapes[mask]]
        if patches:
            ax.add_collection(PatchCollection(patches, **style))
    c = city.cylinders
    if len(c):
        tall = c.height >= altitude
        ax.add_collection(PatchCollection([Circle((x, y), r) for x, y, r in zip(
            c.x[tall], c.y[tall], c.radius[tall])], facecolor="0.3", edgecolor="none"))
    outline = city.blocking(altitude, clearance)
    if len(outline):
        ax.add_collection(LineCollection([np.vstack([r, r[:1]]) for r in outline.rings()],
                                         colors="0.1", linewidths=0.6, linestyles="--",
                                         label=f"blocking at {altitude:g} m"
                                               + (f" + {clearance:g} m clearance"
                                                  if clearance else "")))
    _draw_route(ax, waypoints, start, goal, tree, optimal, "tab:blue", 2.0)
    xmin, ymin, xmax, ymax = city.area(start, goal)
    ax.set_xlim(xmin, xmax)
    ax.set_ylim(ymin, ymax)
    _draw_wind(ax, wind)
    ax.set_aspect("equal")
    ax.set_xlabel("x east [m]")
    ax.set_ylabel("y north [m]")
    ax.set_title(title)
    ax.legend(loc="upper left", fontsize=8)
    if city.attribution:
        ax.text(0.995, 0.005, city.attribution, transform=ax.transAxes, ha="right",
                va="bottom", fontsize=7, color="0.3")
    return png(fig)


def ensemble_png(ensemble: dict, title: str) -> bytes:
    """The DOC [USD] and flight time [min] of each ensemble member (``summary.json``'s
    ``ensemble``), with the mean and the 10th to 90th percentile band."""
    plt = pyplot()
    fig, axes = plt.subplots(1, 2, figsize=(9, 3.5))
    rows = [r for r in ensemble["members"] if r["success"]]
    for ax, key, scale, label in ((axes[0], "doc_usd", 1.0, "DOC [USD]"),
                                  (axes[1], "flight_time_s", 60.0, "flight time [min]")):
        if rows:
            m = [r["member"] for r in rows]
            y = np.array([r[key] for r in rows]) / scale
            stats = ensemble[key]
            ax.axhspan(stats["p10"] / scale, stats["p90"] / scale, color="tab:blue",
                       alpha=0.15, label="10th - 90th percentile")
            ax.axhline(stats["mean"] / scale, color="tab:blue", lw=1, label="mean")
            ax.plot(m, y, "o", color="tab:red", ms=5, label="member")
            ax.ticklabel_format(axis="y", useOffset=False)  # the spread is the point
        ax.set_xlabel("ensemble member")
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
    axes[0].legend(loc="best", fontsize=8)
    fig.suptitle(title)
    fig.tight_layout()
    return png(fig)


def convergence_png(history, optimal_cost=None, unit="USD", title="", samples=None) -> bytes:
    """Best path cost against samples drawn, held to the last sample (``samples``, the
    planner's total) rather than ending at the last improvement."""
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(7, 4))
    h = np.asarray(history)
    ok = np.isfinite(h[:, 1]) if len(h) else np.zeros(0, bool)
    if ok.any():
        x, y = h[ok, 0], h[ok, 1]
        if samples is not None and samples > x[-1]:
            x, y = np.append(x, float(samples)), np.append(y, y[-1])
        ax.step(x, y, where="post", color="tab:blue", label="best path")
    if optimal_cost is not None:
        ax.axhline(optimal_cost, color="tab:orange", ls="--", label="exact optimum")
    ax.set_xlabel("samples")
    ax.set_ylabel(f"path cost [{unit}]")
    ax.grid(alpha=0.3)
    ax.legend(loc="best")
    ax.set_title(title)
    return png(fig)
