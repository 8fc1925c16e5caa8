"""Likely mistakes that are valid input say so: a bare number for a price, read in SI units
(USD/s, USD/J) where USD/h or USD/kWh is usual, is a warning naming the unit assumed."""

from __future__ import annotations

import json

import pytest
from typer.testing import CliRunner

from docopt_cli.cli import app
from tests.problems import CONFIGS

runner = CliRunner()


def config(tmp_path, time="1800 USD/h", electricity="0.06 USD/kWh"):
    path = tmp_path / "c.yaml"
    path.write_text(f"""aircraft: {CONFIGS / 'aircraft' / 'efanx.yaml'}
costs:
  time: {time}
  electricity: {electricity}
  fuel: 0.115 USD/kWh
mission:
  distance: 450 km
  altitude: 10 km
  initial_weight: 430000 N
  initial_charge: 1516000 C
""")
    return path


def test_a_bare_time_cost_warns_naming_the_unit_assumed(tmp_path):
    path = config(tmp_path, time="1800")
    result = runner.invoke(app, ["validate", str(path)])
    assert result.exit_code == 0
    assert ("doc-aero: warning: costs.time: the bare number 1800 is read in SI units, 1800 "
            "USD/s (6,480,000.00 USD/h); write the unit to mean otherwise (e.g. '1800 "
            "USD/h')") in result.stderr
    # The run that follows fails on the battery: the error line first, then the warning
    # that explains it.
    result = runner.invoke(app, ["solve", str(path), "--out", str(tmp_path / "o")])
    assert result.exit_code == 3
    lines = result.stderr.strip().splitlines()
    assert lines[0].startswith("doc-aero: error: infeasible mission")
    assert lines[1].startswith("doc-aero: warning: costs.time: the bare number 1800")


def test_a_bare_price_that_runs_is_in_the_summary(tmp_path):
    path = config(tmp_path, electricity="1.6666666666666667e-08")  # 0.06 USD/kWh, in SI
    out = tmp_path / "o"
    result = runner.invoke(app, ["solve", str(path), "--out", str(out), "--json"])
    assert result.exit_code == 0, result.output
    warnings = json.loads((out / "summary.json").read_text())["warnings"]
    assert any(w.startswith("costs.electricity: the bare number 1.66667e-08 is read in SI "
                            "units, 1.66667e-08 USD/J (0.06 USD/kWh)") for w in warnings)


def test_units_written_out_give_no_warning(tmp_path):
    result = runner.invoke(app, ["validate", str(config(tmp_path))])
    assert result.exit_code == 0 and "warning" not in result.stderr
    result = runner.invoke(app, ["validate", str(CONFIGS / "efanx.yaml")])
    assert "warning" not in result.stderr


def test_tiles_that_do_nothing_say_so(tmp_path):
    tiles = "https://tile.example/{z}/{x}/{y}.png"
    result = runner.invoke(app, ["plan", str(CONFIGS / "city.yaml"), "--tiles", tiles,
                                 "--out", str(tmp_path / "a")])
    assert result.exit_code == 0, result.output
    assert "doc-aero: warning: --tiles does nothing without --map" in result.stderr
    assert not (tmp_path / "a" / "map.html").exists()
    result = runner.invoke(app, ["plan", str(CONFIGS / "city.yaml"), "--map", "--tiles", tiles,
                                 "--out", str(tmp_path / "b")])
    assert result.exit_code == 0, result.output
    assert "the map is drawn without tiles" in result.stderr
    assert "tile.example" not in (tmp_path / "b" / "map.html").read_text()


def test_the_exact_planner_shows_what_it_is_doing_on_a_terminal(monkeypatch):
    """On a terminal the exact planner runs under a spinner that says it may be compiling
    (rich's status, on standard error); the sampling planners under a progress bar."""
    import importlib
    import types

    import rich.console

    app_module = importlib.import_module("docopt_cli.cli.app")

    said = []

    class Status:
        def __init__(self, text):
            said.append(text)

        def __enter__(self):
            return self

        def __exit__(self, *exc):
            return False

    monkeypatch.setattr(rich.console.Console, "status", lambda self, text: Status(text))
    cfg = types.SimpleNamespace(planner=types.SimpleNamespace(algorithm="visibility",
                                                              samples=10))
    assert app_module._plan(cfg, True, lambda c, **kw: "route") == "route"
    assert said and "compiles the planner" in said[0]
    assert app_module._plan(cfg, False, lambda c, **kw: "quiet") == "quiet"
    assert len(said) == 1  # not off a terminal
    cfg.planner.algorithm = "rrt_star"
    calls = []
    assert app_module._plan(cfg, True, lambda c, progress=None: calls.append(progress)
                            or "sampled") == "sampled"
    assert calls and callable(calls[0])


def test_swapped_longitude_and_latitude_are_suspected(tmp_path):
    text = (CONFIGS / "helsinki.yaml").read_text()
    swapped = text.replace("goal: {lon: 24.9525, lat: 60.1775}",
                           "goal: {lon: 60.1775, lat: 24.9525}")
    assert swapped != text
    path = tmp_path / "h.yaml"
    path.write_text(swapped.replace("helsinki-", f"{CONFIGS}/helsinki-").replace(
        "aircraft: aircraft/", f"aircraft: {CONFIGS}/aircraft/"))
    result = runner.invoke(app, ["validate", str(path)])
    assert result.exit_code == 0, result.output
    import re

    from pyproj import Geod

    found = re.search(r"doc-aero: warning: mission\.goal lies ([0-9,]+) km from the city's "
                      r"footprints and zones \(which span [0-9.]+ km\): are its longitude "
                      r"and latitude swapped\?", result.stderr)
    assert found, result.stderr
    # Independently: the geodesic from the data (around the start, 1.9 km across) to the
    # swapped goal, by pyproj's Geod (the tool measures in its local frame).
    _, _, metres = Geod(ellps="WGS84").inv(24.9360, 60.1655, 60.1775, 24.9525)
    assert float(found.group(1).replace(",", "")) == pytest.approx(metres / 1000, rel=0.01)
    result = runner.invoke(app, ["plan", str(path), "--out", str(tmp_path / "o"), "-q"])
    assert result.exit_code == 3
    lines = result.stderr.strip().splitlines()
    assert lines[0].startswith("doc-aero: error: ") and "swapped" in lines[1]
    assert "warning" not in runner.invoke(app, ["validate", str(CONFIGS / "helsinki.yaml")]
                                          ).stderr


def test_the_map_legend_lists_only_the_layers_it_has(tmp_path):
    """The paper's city has cylinders only: no buildings and no no-fly zone in its legend."""
    from docopt_cli.cli.map import map_data
    from docopt_cli.config import load_config
    from docopt_cli.runs import run_plan

    route = run_plan(load_config(CONFIGS / "city.yaml"))
    labels = [label for _, label in map_data(route, {"doc_usd": 1.0})["legend"]]
    assert "blocking obstacle" in labels and "lower obstacle" in labels
    assert not any("zone" in label or "building" in label for label in labels)
    assert labels[-3:] == ["route", "start", "goal"]


def test_a_huge_bare_price_is_refused_not_a_crash(tmp_path):
    """The property test's case: an integer too large for a float (10**400) as a bare price
    is the field's own error (exit 2), not an OverflowError in the bare-number warning."""
    path = config(tmp_path, electricity="1" + "0" * 400)
    result = runner.invoke(app, ["validate", str(path)])
    assert result.exit_code == 2, result.output
    assert result.stderr.startswith("doc-aero: error: costs.electricity")
