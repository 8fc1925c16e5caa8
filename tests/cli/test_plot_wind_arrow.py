"""The uniform-wind arrow of path.png points where the air goes, as drawn on the page: read
back from the artist in display coordinates, on a plot twice as wide as it is tall."""

from __future__ import annotations

import math

import pytest

from docopt_cli.cli.plots import _draw_wind
from docopt_cli.model import UniformWind


@pytest.mark.parametrize("direction_deg", [0.0, 45.0, 100.0, 225.0, 300.0])
def test_wind_arrow_points_where_the_air_goes(direction_deg):
    plt = pytest.importorskip("matplotlib.pyplot")
    wind = UniformWind.from_speed_direction(8.0, math.radians(direction_deg))
    fig, ax = plt.subplots(figsize=(8, 5))
    try:
        ax.set_xlim(0, 10_000)
        ax.set_ylim(0, 5_000)  # 2:1, as the paper's city
        _draw_wind(ax, wind)
        ax.set_aspect("equal")
        fig.canvas.draw()
        (arrow,) = [a for a in ax.texts if a.get_text().startswith("wind")]
        frames = {"data": ax.transData, "axes fraction": ax.transAxes}
        head = frames[arrow.xycoords].transform(arrow.xy)
        tail = frames[arrow.anncoords].transform(arrow.xyann)
        dx, dy = head - tail
        drawn = math.degrees(math.atan2(dx, dy)) % 360.0  # clockwise from north (up)
        goes = (direction_deg + 180.0) % 360.0  # the air goes opposite to where it comes from
        assert abs((drawn - goes + 180.0) % 360.0 - 180.0) < 0.5
        x0, y0, x1, y1 = ax.get_window_extent().extents
        assert x0 <= head[0] <= x1 and y0 <= head[1] <= y1  # inside the plot
    finally:
        plt.close(fig)


def test_profile_panels_do_not_exaggerate_and_show_ground_speed_and_reserve(monkeypatch):
    """A 1 % change of airspeed does not fill its panel (each y-axis spans at least 10 % of
    its value, and says when it was widened); in wind the ground speed is drawn; the battery
    reserve is a line on the charge panel."""
    pytest.importorskip("matplotlib")
    import dataclasses

    import numpy as np

    from docopt_cli.cli import plots
    from docopt_cli.cruise import solve_cruise
    from docopt_cli.model import Wind
    from tests.problems import efanx_problem

    p = efanx_problem()
    p = dataclasses.replace(p, mission=dataclasses.replace(
        p.mission, wind=Wind.constant(30.0), reserve_charge=50 * 3600.0))
    s = solve_cruise(p)
    assert s.success
    seen = {}

    def keep(fig):
        seen["axes"] = fig.axes
        return b""

    monkeypatch.setattr(plots, "png", keep)
    plots.profile_png(s, "t", reserve_charge=p.mission.reserve_charge)
    speed, weight, charge = seen["axes"][:3]
    for ax, values in ((speed, s.airspeed * 3.6), (weight, s.weight)):
        lo, hi = ax.get_ylim()
        assert hi - lo >= 0.1 * np.mean(values) * (1 - 1e-9)
    assert any("widened" in t.get_text() for t in weight.texts)
    assert "ground speed" in [ln.get_label() for ln in speed.get_lines()]
    reserve = [ln for ln in charge.get_lines() if ln.get_label() == "reserve"]
    assert reserve and np.allclose(reserve[0].get_ydata(), 50.0)


def test_convergence_is_drawn_to_the_last_sample(monkeypatch):
    pytest.importorskip("matplotlib")
    import numpy as np

    from docopt_cli.cli import plots

    seen = {}
    monkeypatch.setattr(plots, "png", lambda fig: seen.setdefault("ax", fig.axes[0]) and b"")
    history = np.array([[10.0, 5.0, 0.1], [40.0, 4.0, 0.2], [90.0, 3.5, 0.3]])
    plots.convergence_png(history, 3.0, samples=250)
    (line,) = [ln for ln in seen["ax"].get_lines() if ln.get_label() == "best path"]
    assert line.get_xdata()[-1] == 250 and line.get_ydata()[-1] == 3.5


def test_binding_limits_are_bands_over_where_they_bind(monkeypatch):
    # efanx-limits: max_mach binds over part of the route; the band spans the distances
    # limits_active reports, with one legend entry per limit
    pytest.importorskip("matplotlib")
    from docopt_cli.cli import plots
    from docopt_cli.config import SolveConfig, load_config
    from docopt_cli.cruise import solve_cruise
    from docopt_cli.reports.summary import limits_active
    from tests.problems import CONFIGS

    s = solve_cruise(load_config(CONFIGS / "efanx-limits.yaml", SolveConfig).problem())
    runs = limits_active(s)
    assert runs
    seen = {}
    monkeypatch.setattr(plots, "png", lambda fig: seen.setdefault("axes", fig.axes) and b"")
    plots.profile_png(s, "t")
    speed = seen["axes"][0]
    bands = [p for p in speed.patches if p.get_label().endswith("binds")]
    assert sorted(p.get_label() for p in bands) == sorted(
        {f"{r['limit'].replace('_', ' ')} binds" for r in runs})
    band = bands[0]
    if hasattr(band, "get_width"):  # a Rectangle (matplotlib 3.9 on)
        x0, x1 = band.get_x(), band.get_x() + band.get_width()
    else:  # a Polygon
        xs = [v[0] for v in band.get_xy()]
        x0, x1 = min(xs), max(xs)
    assert (x0 * 1e3, x1 * 1e3) == pytest.approx((runs[0]["from_m"], runs[0]["to_m"]))
