"""A sweep over weather.member (through the sweep machinery) gives each member's solve, the
same as members: all; cases with weather are not batched as still-air cruises."""

from __future__ import annotations

import csv
import json
from pathlib import Path

import pytest
import yaml
from typer.testing import CliRunner

from docopt_cli.cli import app

ROOT = Path(__file__).resolve().parents[2]


def test_sweep_over_members_equals_members_all(tmp_path):
    data = yaml.safe_load((ROOT / "configs" / "efanx-weather-ensemble.yaml").read_text())
    data["aircraft"] = str(ROOT / "configs" / "aircraft" / "efanx.yaml")
    data["weather"]["file"] = str(ROOT / "tests" / "data" / "weather" /
                                  "era5-levels-members.grib")
    ensemble = tmp_path / "ensemble.yaml"
    ensemble.write_text(yaml.safe_dump(data))
    one = dict(data, weather={k: v for k, v in data["weather"].items() if k != "members"})
    (tmp_path / "one.yaml").write_text(yaml.safe_dump(one))
    (tmp_path / "sweep.yaml").write_text(yaml.safe_dump(
        {"base": "one.yaml", "vary": {"weather.member": [0, 3, 9]}}))
    runner = CliRunner()
    result = runner.invoke(app, ["sweep", str(tmp_path / "sweep.yaml"), "--out",
                                 str(tmp_path / "sweep"), "--workers", "1", "-q"])
    assert result.exit_code == 0, result.output
    with open(tmp_path / "sweep" / "results.csv") as f:
        rows = {int(r["input.weather.member"]): float(r["doc_usd"]) for r in csv.DictReader(f)}
    result = runner.invoke(app, ["solve", str(ensemble), "--out", str(tmp_path / "all"), "-q"])
    assert result.exit_code == 0, result.output
    members = json.loads((tmp_path / "all" / "summary.json").read_text())["ensemble"]["members"]
    for member in (0, 3, 9):
        assert rows[member] == pytest.approx(members[member]["doc_usd"], rel=1e-12)
    assert len(set(rows.values())) == 3


def test_sweep_over_departure_times_gives_each_departures_solve(tmp_path):
    # a sweep over weather.departure (a datetime once validated) was an internal error in
    # every case (its input column could not be written): each row is now the solve of its
    # departure, the same as the config solved alone
    base = yaml.safe_load((ROOT / "configs" / "efanx-weather.yaml").read_text())
    base["aircraft"] = str(ROOT / "configs" / "aircraft" / "efanx.yaml")
    base["weather"]["file"] = str(ROOT / "tests" / "data" / "weather" /
                                  "uv_on_different_levels.grib")
    (tmp_path / "one.yaml").write_text(yaml.safe_dump(base))
    departures = ["2017-10-18T18:00Z", "2017-10-18T21:00Z"]
    (tmp_path / "sweep.yaml").write_text(yaml.safe_dump(
        {"base": "one.yaml", "vary": {"weather.departure": departures}}))
    runner = CliRunner()
    result = runner.invoke(app, ["sweep", str(tmp_path / "sweep.yaml"), "--out",
                                 str(tmp_path / "sweep"), "--workers", "0", "-q"])
    assert result.exit_code == 0, result.output
    with open(tmp_path / "sweep" / "results.csv") as f:
        rows = {r["input.weather.departure"]: r for r in csv.DictReader(f)}
    assert sorted(rows) == ["2017-10-18T18:00:00Z", "2017-10-18T21:00:00Z"]
    assert len({float(r["doc_usd"]) for r in rows.values()}) == 2  # the wind changed
    for when in departures:
        alone = dict(base, weather=dict(base["weather"], departure=when))
        path = tmp_path / f"{when[11:13]}.yaml"
        path.write_text(yaml.safe_dump(alone))
        result = runner.invoke(app, ["solve", str(path), "--out", str(tmp_path / when[11:13]),
                                     "-q"])
        assert result.exit_code == 0, result.output
        doc = json.loads((tmp_path / when[11:13] / "summary.json").read_text())["doc_usd"]
        row = rows[when.replace("Z", ":00Z")]
        assert row["status"] == "optimal"
        assert float(row["doc_usd"]) == pytest.approx(doc, rel=1e-12)
