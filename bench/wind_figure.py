"""The figure of the wind page (docs/wind.md): the minimum-DOC airspeed against a constant
headwind for the E-Fan X (configs/efanx.yaml) and the E430 (configs/e430.yaml), each solved
with solve_cruise at every headwind (negative: tailwind). Writes docs/wind-airspeed.png and
prints the table. Run by hand: python bench/wind_figure.py"""

from __future__ import annotations

import dataclasses
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

import docopt_cli as d
from docopt_cli.model import Wind

ROOT = Path(__file__).resolve().parent.parent


def sweep(config, headwinds):
    base = d.load_problem(ROOT / config)
    rows = []
    for hw in headwinds:
        p = dataclasses.replace(base, mission=dataclasses.replace(base.mission,
                                                                  wind=Wind.constant(hw)))
        s = d.solve_cruise(p)
        rows.append((hw, s.airspeed[0] if s.has_profile else np.nan,
                     s.doc_usd if s.has_profile else np.nan, str(s.status),
                     s.battery_shadow_price > 0))
    return rows


def main():
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2))
    cases = [("configs/efanx.yaml", "E-Fan X, 450 km at 10 km", np.linspace(-40, 40, 17)),
             ("configs/e430.yaml", "E430, 10.73 km at 300 m", np.linspace(-12, 12, 13))]
    for ax, (config, title, hws) in zip(axes, cases):
        rows = sweep(config, hws)
        h = np.array([r[0] for r in rows])
        v = np.array([r[1] for r in rows])
        binds = np.array([r[4] for r in rows])
        ax.plot(h, v * 3.6, "-", color="tab:red", lw=1.5)
        ax.plot(h[~binds], v[~binds] * 3.6, "o", color="tab:red", label="battery slack")
        if binds.any():
            ax.plot(h[binds], v[binds] * 3.6, "s", mfc="white", color="tab:red",
                    label="battery binds (its shadow price slows the optimum)")
        ax.legend(loc="lower left", fontsize=8)
        ax.set_xlabel("headwind [m/s] (negative: tailwind)")
        ax.set_ylabel("minimum-DOC airspeed at the start [km/h]")
        ax.set_title(title)
        ax.grid(alpha=0.3)
        print(f"\n{title}\n| headwind [m/s] | airspeed [km/h] | DOC [USD] | status |")
        print("|---|---|---|---|")
        for hw, vi, doc, status, bind in rows:
            print(f"| {hw:+.1f} | {vi * 3.6:.1f} | {doc:.4g} | {status}"
                  f"{', battery binds' if bind else ''} |")
    fig.tight_layout()
    out = ROOT / "docs" / "wind-airspeed.png"
    fig.savefig(out, dpi=110)
    print(f"\nwrote {out}")


if __name__ == "__main__":
    main()
