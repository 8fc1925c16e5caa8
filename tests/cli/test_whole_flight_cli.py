"""The whole flight through the command line (issue 23): the shipped configs, the reports'
new columns and keys, and hostile input on the new keys (one line, exit 2; an infeasible
flight exit 3 with what is possible)."""

from __future__ import annotations

import copy
import csv
import json

import pytest
import yaml
from typer.testing import CliRunner

from docopt_cli.cli import app
from tests.problems import CONFIGS

runner = CliRunner()
BASE = yaml.safe_load((CONFIGS / "air-taxi-whole.yaml").read_text())


def _solve(tmp_path, *extra, data=None, name="c.yaml"):
    path = tmp_path / name
    path.write_text(yaml.safe_dump(data if data is not None else BASE))
    return runner.invoke(app, ["solve", str(path), "--out", str(tmp_path / "out"), *extra])


def test_the_air_taxi_reports_phases_altitudes_and_its_reserve(tmp_path):
    result = _solve(tmp_path, "--quiet")
    assert result.exit_code == 0, result.stderr
    summary = json.loads((tmp_path / "out" / "summary.json").read_text())
    names = [p["name"] for p in summary["phases"]]
    assert names == ["hover_takeoff", "climb", "cruise", "descent", "hover_landing"]
    assert summary["doc_usd"] == pytest.approx(sum(p["doc_usd"] for p in summary["phases"]),
                                               rel=1e-12)
    assert summary["flight_time_s"] == pytest.approx(sum(p["time_s"] for p in
                                                         summary["phases"]), rel=1e-12)
    assert sum(p["distance_m"] for p in summary["phases"]) == pytest.approx(40e3, rel=1e-9)
    docs = [a["doc_usd"] for a in summary["altitudes"] if a["doc_usd"] is not None]
    assert summary["doc_usd"] == min(docs)
    assert summary["cruise_altitude_m"] in [a["altitude_m"] for a in summary["altitudes"]]
    assert summary["reserve"]["rule"] == "easa-nco-helicopter"
    assert summary["reserve"]["minutes"] == 20
    with open(tmp_path / "out" / "profile.csv") as f:
        rows = list(csv.DictReader(f))
    assert {"altitude_m", "vertical_speed_mps", "phase"} <= set(rows[0])
    assert rows[0]["phase"] == "hover_takeoff" and rows[-1]["phase"] == "hover_landing"
    assert max(float(r["altitude_m"]) for r in rows) == summary["cruise_altitude_m"]


def test_a_config_without_the_new_keys_shows_none_of_them(tmp_path):
    result = runner.invoke(app, ["validate", str(CONFIGS / "e430.yaml")])
    assert result.exit_code == 0
    for key in ("profile:", "hover:", "vtol:", "max_climb_rate:", "  reserve:", "arrival:"):
        assert key not in result.stdout


def _mutated(section, changes):
    data = copy.deepcopy(BASE)
    for key, value in changes.items():
        if value is None:
            data[section].pop(key, None)
        else:
            data[section][key] = value
    return data


BAD = [
    ("mission", {"profile": "cruise"}, "mission.hover: only with profile: whole"),
    ("mission", {"air_density": 1.2}, "mission.air_density: a whole flight takes the ISA's"),
    ("mission", {"altitude": "10 m"}, "mission.altitude: 10.0 m is below the departure or "
                                      "destination (15.0 m with the hover height)"),
    ("mission", {"altitude": {"choose": ["900 m", "300 m"], "step": "100 m"}},
     "mission.altitude.choose: the first altitude must be below the second"),
    ("mission", {"altitude": {"choose": ["300 m", "3000 m"], "step": "1 m"}},
     "mission.altitude.step: more than 200 candidate altitudes"),
    ("mission", {"altitude": ["FL10", "304.8 m"]}, "repeats one"),
    ("mission", {"altitude": "FL999"}, "30449.5 m is outside the ISA's"),
    ("mission", {"arrival": {"flight_time": "1 h", "before": "2 h"}},
     "mission.arrival: give flight_time, or a window of after and/or before"),
    ("mission", {"arrival": {"flight_time": "1 h 10 kg"}}, "expected time"),
    ("mission", {"reserve": {"rule": "faa-ifr"}}, "faa-ifr: give the alternate's distance"),
    ("mission", {"reserve": {"rule": "custom", "speed": "cruise"}},
     "custom: give minutes and speed"),
    ("mission", {"reserve": {"rule": "faa-vfr-day", "minutes": 10}},
     "minutes and speed are the rule's for faa-vfr-day"),
    ("mission", {"reserve": {"rule": "faa-vfr-day", "hybridization": 0}},
     "the aircraft has no engines"),
    ("aircraft", {"vtol": None}, "mission.hover: the aircraft has no rotors to hover on"),
    ("aircraft", {"max_power": None, "max_climb_rate": None},
     "a whole flight's climb needs a bound on its rate"),
    ("aircraft", {"vtol": {"disk_area": 8, "figure_of_merit": 1.5}},
     "aircraft.vtol.figure_of_merit"),
]


@pytest.mark.parametrize("section, changes, message", BAD, ids=[b[2][:40] for b in BAD])
def test_bad_whole_flight_keys_exit_2_with_one_line(tmp_path, section, changes, message):
    result = _solve(tmp_path, data=_mutated(section, changes))
    assert result.exit_code == 2, result.stderr
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and message in lines[0], lines
    assert not (tmp_path / "out").exists()


def test_an_arrival_too_early_exits_3_with_the_earliest_and_latest(tmp_path):
    data = _mutated("mission", {"arrival": {"flight_time": "2 min"}, "reserve": None,
                                "altitude": "600 m"})
    result = _solve(tmp_path, data=data)
    assert result.exit_code == 3
    line = result.stderr.strip().splitlines()[0]
    assert "no flight meets a flight time of 0 h 02 min 00 s" in line
    assert "the fastest feasible flight takes" in line and "no time cost" in line


def test_a_climb_the_power_cannot_fly_exits_3_naming_the_altitude(tmp_path):
    data = _mutated("aircraft", {"max_power": "20 kW"})
    result = _solve(tmp_path, data=data)
    assert result.exit_code == 3
    assert "cannot climb at the least vertical speed" in result.stderr or \
        "no airspeed satisfies" in result.stderr


def test_an_arrival_time_is_met_and_reported(tmp_path):
    data = _mutated("mission", {"arrival": {"flight_time": "9 min"}, "reserve": None,
                                "altitude": "600 m"})
    result = _solve(tmp_path, "--quiet", data=data)
    assert result.exit_code == 0, result.stderr
    summary = json.loads((tmp_path / "out" / "summary.json").read_text())
    assert abs(summary["flight_time_s"] - 540.0) <= 1.0
    assert summary["implied_time_cost_usd_per_h"] > 0
    assert summary["arrival_cost_usd"] >= 0


def _city_whole(tmp_path, **mission):
    data = yaml.safe_load((CONFIGS / "city.yaml").read_text())
    aircraft = yaml.safe_load((CONFIGS / "aircraft" / "e430.yaml").read_text())
    aircraft.update({"cl_max": 1.5, "max_power": "40 kW", "max_climb_rate": "800 ft/min",
                     "max_descent_rate": "1000 ft/min"})
    data["aircraft"] = aircraft
    data["mission"].pop("air_density")
    data["mission"].update({"profile": "whole", "min_vertical_rate": "300 ft/min", **mission})
    path = tmp_path / "city-whole.yaml"
    path.write_text(yaml.safe_dump(data))
    return path


def test_plan_flies_the_whole_flight_along_its_route(tmp_path):
    path = _city_whole(tmp_path)
    result = runner.invoke(app, ["plan", str(path), "--out", str(tmp_path / "out"), "--quiet"])
    assert result.exit_code == 0, result.stderr
    summary = json.loads((tmp_path / "out" / "summary.json").read_text())
    assert [p["name"] for p in summary["phases"]] == ["climb", "cruise", "descent"]
    # the phases cover the planned path
    assert sum(p["distance_m"] for p in summary["phases"]) == pytest.approx(
        summary["path_length_m"], rel=1e-9)
    assert any("buildings below them are not checked" in w for w in summary["warnings"])
    with open(tmp_path / "out" / "profile.csv") as f:
        rows = list(csv.DictReader(f))
    assert {"x_m", "y_m", "phase", "altitude_m"} <= set(rows[0])


def test_plan_refuses_a_whole_flight_in_wind(tmp_path):
    path = _city_whole(tmp_path, wind={"speed": "5 m/s", "direction": 90})
    result = runner.invoke(app, ["plan", str(path), "--out", str(tmp_path / "out")])
    assert result.exit_code == 2
    assert "a whole flight along a planned route is flown in still air" in result.stderr


def test_a_candidate_altitude_without_a_verdict_is_said_in_a_warning():
    from docopt_cli.config import SolveConfig, load_config
    from docopt_cli.reports.summary import warnings_for
    from docopt_cli.runs import run_solve

    run = run_solve(load_config(CONFIGS / "air-taxi-whole.yaml", SolveConfig))
    table = [dict(a) for a in run.solution.altitudes]
    table[-1].update(status="shooting_failed", doc_usd=None)
    import dataclasses

    flagged = dataclasses.replace(run.solution, altitudes=tuple(table))
    warnings = warnings_for(flagged, run.problem)
    assert any(w.startswith(f"no verdict at the cruise altitudes {table[-1]['altitude_m']:.0f}")
               for w in warnings)


def test_the_ceiling_caps_the_choice_and_the_warning_says_so(tmp_path):
    data = copy.deepcopy(BASE)
    candidates = data["mission"]["altitude"]
    data["aircraft"]["ceiling"] = "FL020"  # 609.6 m
    result = _solve(tmp_path, "--json", data=data)
    assert result.exit_code == 0, result.output
    summary = json.loads(result.stdout)
    high = [a for a in summary["altitudes"] if a["status"] == "above_ceiling"]
    assert high and all(a["altitude_m"] > 609.6 for a in high)
    assert all(a["altitude_m"] <= 609.6 for a in summary["altitudes"]
               if a["status"] != "above_ceiling")
    assert summary["cruise_altitude_m"] <= 609.6, candidates


def test_candidates_below_a_high_destination_are_listed_not_flown(tmp_path):
    # the air taxi landing at 800 m (815 m with its 15 m hover): the candidates from 300 m
    # to 750 m cannot be flown; once an internal error, now rows of their own
    data = copy.deepcopy(BASE)
    data["mission"]["destination_elevation"] = "800 m"
    result = _solve(tmp_path, "--json", data=data)
    assert result.exit_code == 0, result.output
    summary = json.loads(result.stdout)
    low = [a["altitude_m"] for a in summary["altitudes"] if a["status"] == "below_ends"]
    assert low == [300.0, 450.0, 600.0, 750.0]
    assert all(a["doc_usd"] is not None for a in summary["altitudes"]
               if a["status"] != "below_ends")
    assert summary["cruise_altitude_m"] >= 815.0
    # every candidate below: refused as the config's error, exit 2
    data["mission"]["altitude"] = {"choose": ["300 m", "750 m"], "step": "150 m"}
    result = _solve(tmp_path, data=data)
    assert result.exit_code == 2
    assert "every candidate is below the departure or destination (815.0 m" in result.stderr


@pytest.mark.parametrize("profile, altitude, says", [
    ("cruise", "2000 m", "the cruise altitude (2,000 m) is above aircraft.ceiling (1,500 m)"),
    ("whole", {"choose": ["1600 m", "3000 m"], "step": "200 m"},
     "every candidate cruise altitude is above aircraft.ceiling (1,500 m)")])
def test_an_altitude_above_the_ceiling_is_one_line_exit_2(tmp_path, profile, altitude, says):
    data = yaml.safe_load((CONFIGS / "e430-whole.yaml").read_text())
    data["aircraft"]["ceiling"] = "1500 m"
    data["mission"]["altitude"] = altitude
    if profile == "cruise":
        data["mission"] = {k: v for k, v in data["mission"].items()
                           if k in ("distance", "altitude", "initial_weight", "initial_mass",
                                    "initial_charge", "initial_soc", "gravity")}
    result = _solve(tmp_path, data=data)
    assert result.exit_code == 2, result.output
    assert says in result.output
    assert "Traceback" not in result.output


def test_a_whole_flight_in_wind_reports_the_same_flight_in_still_air(tmp_path):
    data = copy.deepcopy(BASE)
    data["mission"]["wind"] = {"headwind": "8 m/s", "crosswind": "3 m/s"}
    result = _solve(tmp_path, "--json", data=data)
    assert result.exit_code == 0, result.output
    windy = json.loads(result.stdout)
    calm = json.loads(_solve(tmp_path, "--json", name="calm.yaml").stdout)
    assert windy["still_air_doc_usd"] == pytest.approx(calm["doc_usd"], rel=1e-12)
    assert windy["doc_usd"] > calm["doc_usd"]  # a headwind costs
    assert windy["wind_unaware_doc_usd"] is None
    assert not any("cannot be flown" in w for w in windy["warnings"]), windy["warnings"]
    assert any(w.startswith("wind_unaware_doc_usd is null: a whole flight") for w in
               windy["warnings"])
    assert "still_air_doc_usd" not in calm or calm["still_air_doc_usd"] == calm["doc_usd"]
