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
