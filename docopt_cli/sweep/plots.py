"""Figures of a sweep (matplotlib): DOC and flight time against the first varied field, one
line per value of the second (a heatmap when it has many), and for a vertiport network the
DOC matrix between every pair. Each function returns PNG bytes."""

from __future__ import annotations

import math
from typing import Any

from ..units import HOUR, KILOMETRE, KILOWATT_HOUR
from .spec import Sweep

#: Display unit of a field by its last name: (factor from SI, label).
DISPLAY = {
    "distance": (KILOMETRE, "km"),
    "time": (1.0 / HOUR, "USD/h"),
    "electricity": (1.0 / KILOWATT_HOUR, "USD/kWh"),
    "fuel": (1.0 / KILOWATT_HOUR, "USD/kWh"),
    "battery_capacity": (KILOWATT_HOUR, "kWh"),
    "altitude": (1.0, "m"),
    "initial_mass": (1.0, "kg"),
    "hybridization": (1.0, "-"),
    "initial_soc": (1.0, "-"),
}
#: Most lines in one panel; beyond, a heatmap.
MAX_LINES = 10


def figures(sweep: Sweep, rows: list[dict[str, Any]]) -> dict[str, bytes]:
    """The figures of a sweep, by file name."""
    if sweep.spec.routes is not None:
        return {"doc-matrix.png": doc_matrix_png(sweep, rows)}
    return {"sweep.png": sweep_png(sweep, rows)}


def _number(value):
    if isinstance(value, bool) or value is None:
        return None
    if isinstance(value, (int, float)):
        return float(value)
    return None


def _axis(path: str):
    factor, unit = DISPLAY.get(path.split(".")[-1], (1.0, "SI"))
    return (lambda x: x / factor if isinstance(x, float) else x), f"{path} [{unit}]"


def sweep_png(sweep: Sweep, rows: list[dict[str, Any]]) -> bytes:
    """DOC [USD] and flight time [min] against the first varied field."""
    from ..reports.figures import png, pyplot

    plt = pyplot()
    varied = [p for p in sweep.varied if f"input.{p}" in rows[0]] if rows else []
    ok = [r for r in rows if r.get("exit_class") == "ok"]
    if not varied:
        fig, ax = plt.subplots(figsize=(6, 3))
        ax.text(0.5, 0.5, f"{len(ok)} of {len(rows)} cases feasible; nothing varied to plot",
                ha="center", va="center")
        ax.set_axis_off()
        return png(fig)
    first = varied[0]
    fx, xlabel = _axis(first)
    second = varied[1] if len(varied) > 1 else None
    groups: dict[Any, list] = {}
    for r in ok:
        key = r.get(f"input.{second}") if second else None
        groups.setdefault(key, []).append(r)
    n_infeasible = len(rows) - len(ok)
    title = f"{sweep.name}: {len(ok)} feasible of {len(rows)} cases" + \
        (f" ({n_infeasible} infeasible or invalid, not shown)" if n_infeasible else "")
    xs_all = sorted({fx(r[f"input.{first}"]) for r in rows
                     if _number(r.get(f"input.{first}")) is not None})
    if second is not None and len(groups) > MAX_LINES and xs_all:
        return _heatmap(plt, png, sweep, rows, first, second, title)
    fig, axes = plt.subplots(2, 1, figsize=(7.5, 7), sharex=True)
    fs, slabel = _axis(second) if second else (None, "")
    for key in sorted(groups, key=lambda k: (k is None, _number(k) if _number(k) is not None
                                             else str(k))):
        pts = sorted((fx(r[f"input.{first}"]), r.get("doc_usd"), r.get("flight_time_s"))
                     for r in groups[key] if _number(r.get(f"input.{first}")) is not None)
        if not pts:
            continue
        label = None if second is None else \
            f"{second.split('.')[-1]} = {fs(key) if fs else key:g}" \
            if isinstance(key, float) else f"{second.split('.')[-1]} = {key}"
        x = [p[0] for p in pts]
        axes[0].plot(x, [p[1] for p in pts], "o-", ms=3, lw=1.5, label=label)
        axes[1].plot(x, [p[2] / 60.0 if p[2] is not None else math.nan for p in pts], "o-",
                     ms=3, lw=1.5, label=label)
    axes[0].set_ylabel("DOC [USD]")
    axes[1].set_ylabel("flight time [min]")
    axes[1].set_xlabel(xlabel)
    for ax in axes:
        ax.grid(alpha=0.3)
    if second is not None:
        axes[0].legend(fontsize=8, title=slabel, title_fontsize=8)
    axes[0].set_title(title, fontsize=10)
    return png(fig)


def _heatmap(plt, png, sweep, rows, first, second, title) -> bytes:
    import numpy as np

    fx, xlabel = _axis(first)
    fy, ylabel = _axis(second)
    xs = sorted({r[f"input.{first}"] for r in rows})
    ys = sorted({r[f"input.{second}"] for r in rows})
    grid = np.full((len(ys), len(xs)), np.nan)
    xi = {x: i for i, x in enumerate(xs)}
    yi = {y: i for i, y in enumerate(ys)}
    for r in rows:
        if r.get("exit_class") == "ok" and r.get("doc_usd") is not None:
            grid[yi[r[f"input.{second}"]], xi[r[f"input.{first}"]]] = r["doc_usd"]
    fig, ax = plt.subplots(figsize=(7.5, 5.5))
    extent = [fx(xs[0]), fx(xs[-1]), fy(ys[0]), fy(ys[-1])]
    im = ax.imshow(grid, origin="lower", aspect="auto", extent=extent, cmap="viridis")
    fig.colorbar(im, ax=ax, label="DOC [USD] (blank: infeasible)")
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.set_title(title, fontsize=10)
    return png(fig)


def doc_matrix_png(sweep: Sweep, rows: list[dict[str, Any]]) -> bytes:
    """The DOC [USD] of every ordered pair of vertiports (origin rows, destination columns);
    with other fields varied too, the first case of each pair."""
    import numpy as np

    from ..reports.figures import png, pyplot

    plt = pyplot()
    names: list[str] = []
    for r in rows:
        for n in (r.get("origin"), r.get("destination")):
            if n is not None and n not in names:
                names.append(n)
    index = {n: i for i, n in enumerate(names)}
    grid = np.full((len(names), len(names)), np.nan)
    seen = set()
    for r in rows:
        a, b = r.get("origin"), r.get("destination")
        if (a, b) in seen or a is None or b is None:
            continue
        seen.add((a, b))
        if r.get("exit_class") == "ok" and r.get("doc_usd") is not None:
            grid[index[a], index[b]] = r["doc_usd"]
    fig, ax = plt.subplots(figsize=(1.0 + 0.75 * len(names), 0.6 + 0.65 * len(names)))
    im = ax.imshow(grid, cmap="viridis")
    fig.colorbar(im, ax=ax, label="DOC [USD]")
    ax.set_xticks(range(len(names)), names, rotation=45, ha="right")
    ax.set_yticks(range(len(names)), names)
    ax.set_xlabel("destination")
    ax.set_ylabel("origin")
    if len(names) <= 12:
        finite = grid[np.isfinite(grid)]
        mid = float(np.median(finite)) if finite.size else 0.0
        for i in range(len(names)):
            for j in range(len(names)):
                if i == j:
                    continue
                text = "n/a" if not np.isfinite(grid[i, j]) else f"{grid[i, j]:.3f}"
                ax.text(j, i, text, ha="center", va="center", fontsize=7,
                        color="white" if np.isfinite(grid[i, j]) and grid[i, j] < mid
                        else "black")
    ax.set_title(f"{sweep.name}: DOC between vertiports [USD]", fontsize=10)
    return png(fig)
