"""Regression tests of bugs fixed in the command line: each failed before its fix."""

from __future__ import annotations

import json

import pytest
import yaml
from typer.testing import CliRunner

from docopt_cli.cli import app
from tests.problems import CONFIGS

runner = CliRunner()


def _city_with_aircraft(tmp_path, **limits):
    """configs/city.yaml with the E430 written inline, plus ``limits``."""
    cfg = yaml.safe_load((CONFIGS / "city.yaml").read_text())
    aircraft = yaml.safe_load((CONFIGS / "aircraft" / "e430.yaml").read_text())
    cfg["aircraft"] = {**aircraft, **limits}
    path = tmp_path / "city.yaml"
    path.write_text(yaml.safe_dump(cfg, sort_keys=False))
    return path


def test_plan_with_an_empty_flight_envelope_exits_3(tmp_path):
    # cl_max 0.2 at 1.2 kg/m^3: stall speed sqrt(2 * 4600 / (1.2 * 11.37 * 0.2)) = 58 m/s,
    # times the margin 1.2, far above the maximum airspeed of 20 m/s: no airspeed is allowed.
    cfg = _city_with_aircraft(tmp_path, cl_max=0.2, max_airspeed=20)
    out = tmp_path / "out"
    result = runner.invoke(app, ["plan", str(cfg), "--out", str(out)])
    assert result.exit_code == 3, (result.stdout, result.stderr)
    assert result.stderr.startswith("doc-aero: error: infeasible mission: no airspeed "
                                    "satisfies the aircraft's limits")
    assert len(result.stderr.splitlines()) == 1 and "Traceback" not in result.output
    assert not out.exists()
    result = runner.invoke(app, ["plan", str(cfg), "--out", str(out), "--json"])
    assert result.exit_code == 3
    summary = json.loads(result.stdout)
    assert summary["success"] is False and summary["status"] == "envelope_empty"
    assert not out.exists()


def _plan_config(tmp_path, csv_text=None):
    if csv_text is not None:
        (tmp_path / "obs.csv").write_text(csv_text)
    cfg = tmp_path / "c.yaml"
    cfg.write_text(
        f"aircraft: {CONFIGS / 'aircraft' / 'e430.yaml'}\n"
        "costs: {time: 1.8 USD/h, electricity: 0.06 USD/kWh, fuel: 0}\n"
        "mission: {start: [0, 0], goal: [1000, 0], altitude: 300 m, initial_weight: 4600 N,"
        " initial_charge: 360000 C}\n"
        "city: {obstacles_file: obs.csv}\nplanner: {algorithm: visibility}\n")
    return cfg


@pytest.mark.parametrize("csv_text, fragment", [
    (None, ""),
    ("x,y,radius,height\n500,0,100,400\n800,300,-5,100\n", "radius"),
    ("x,y,radius\n500,0,100\n", "height"),
], ids=["missing", "bad_row", "missing_column"])
def test_validate_reads_the_obstacles_file_as_plan_does(tmp_path, csv_text, fragment):
    # Before the fix, validate accepted these (the file was read only when planning).
    cfg = _plan_config(tmp_path, csv_text)
    messages = []
    for command in ("validate", "plan"):
        args = [command, str(cfg)] + (["--out", str(tmp_path / "out")] if command == "plan"
                                      else [])
        result = runner.invoke(app, args)
        assert result.exit_code == 2, (command, result.stdout, result.stderr)
        first = result.stderr.splitlines()[0]
        assert first.startswith(f"doc-aero: error: city.obstacles_file: {tmp_path / 'obs.csv'}")
        assert fragment in first and "Traceback" not in result.output
        messages.append(result.stderr)
    assert messages[0] == messages[1]
    assert not (tmp_path / "out").exists()
