"""The command line, through typer's CliRunner and through a real subprocess."""

from __future__ import annotations

import csv
import json
import os
import subprocess
import sys

import pytest
from typer.testing import CliRunner

from docopt_cli.cli import app
from tests.problems import CONFIGS, ROOT

runner = CliRunner()


def _run(*args):
    return runner.invoke(app, [str(a) for a in args])


def test_solve_writes_reports(tmp_path):
    out = tmp_path / "out"
    result = _run("solve", CONFIGS / "efanx-paper-results.yaml", "--out", out)
    assert result.exit_code == 0, result.output
    assert "Minimum-DOC cruise" in result.output
    summary = json.loads((out / "summary.json").read_text())
    # The table shows the summary's DOC, which is checked against the paper just below (the
    # exact figure, 2,363.10 USD, is a golden value in tests/cruise/test_golden.py).
    assert f"{summary['doc_usd']:,.2f}" in result.output
    # Paper Section V-A (docs/paper-notes.md: reproduced with rho = 0.3653 kg/m^3).
    assert summary["flight_time_s"] == pytest.approx(1638, rel=1e-3)
    assert summary["fuel_mass_kg"] == pytest.approx(1072, rel=1e-3)
    assert summary["charge_used_ah"] == pytest.approx(396, rel=1e-3)
    assert summary["doc_usd"] == pytest.approx(2362.16, rel=1e-3)
    for key in ("distance_m", "flight_time_s", "fuel_mass_kg", "charge_used_ah", "doc_usd",
                "doc_time_usd", "doc_electricity_usd", "doc_fuel_usd", "doc_per_hour_usd",
                "initial_airspeed_mps", "final_airspeed_mps", "solver"):
        assert key in summary
    assert summary["doc_usd"] == pytest.approx(
        summary["doc_time_usd"] + summary["doc_electricity_usd"] + summary["doc_fuel_usd"])
    assert summary["solver"]["success"] and summary["solver"]["costate_residual"] < 1e-10
    # docs/paper-notes.md section 4: this optimum lies near 275 m/s, Mach 0.92; the warning
    # names the summary's Mach number.
    assert summary["max_mach"] == pytest.approx(0.92, abs=0.005)
    assert summary["warnings"] and f"Mach {summary['max_mach']:.2f}" in summary["warnings"][0]
    with open(out / "profile.csv") as fh:
        rows = list(csv.DictReader(fh))
    assert len(rows) == 301
    for col in ("distance_m", "time_s", "airspeed_mps", "weight_n", "charge_c", "costate_jw",
                "doc_usd"):
        assert col in rows[0]
    assert float(rows[-1]["doc_usd"]) == pytest.approx(summary["doc_usd"], rel=1e-10)
    assert not [p for p in out.iterdir() if p.name.endswith(".tmp")]


def test_json_prints_only_json(tmp_path):
    result = _run("solve", CONFIGS / "e430.yaml", "--out", tmp_path, "--json")
    assert result.exit_code == 0
    summary = json.loads(result.stdout)
    # Paper Section V-B / docs/paper-notes.md: 130.1 km/h, 297 s, 10.7 Ah, 0.23 USD.
    assert summary["initial_airspeed_mps"] * 3.6 == pytest.approx(130.1, abs=0.05)
    assert summary["doc_usd"] == pytest.approx(0.23, abs=0.005)


def test_default_output_folder(tmp_cwd):
    result = _run("solve", CONFIGS / "e430.yaml", "-q")
    assert result.exit_code == 0 and result.stdout == ""
    assert (tmp_cwd / "outputs" / "e430" / "summary.json").exists()


def test_invalid_config_exits_2_without_reports(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text((CONFIGS / "e430.yaml").read_text().replace("distance: 10.73 km",
                                                               "distance: 10.73 kg"))
    (tmp_path / "aircraft").mkdir()
    (tmp_path / "aircraft" / "e430.yaml").write_text(
        (CONFIGS / "aircraft" / "e430.yaml").read_text())
    out = tmp_path / "out"
    result = _run("solve", bad, "--out", out)
    assert result.exit_code == 2
    assert "mission.distance" in result.stderr and "Traceback" not in result.output
    assert not out.exists()


def test_infeasible_mission_exits_3_without_reports(tmp_path):
    cfg = tmp_path / "far.yaml"
    cfg.write_text((CONFIGS / "e430.yaml").read_text()
                   .replace("distance: 10.73 km", "distance: 300 km")
                   .replace("aircraft/e430.yaml", str(CONFIGS / "aircraft" / "e430.yaml")))
    out = tmp_path / "out"
    result = _run("solve", cfg, "--out", out)
    assert result.exit_code == 3
    assert "battery runs flat at" in result.stderr
    assert not (out / "summary.json").exists() and not (out / "profile.csv").exists()
    result = _run("solve", cfg, "--out", out, "--json")
    assert result.exit_code == 3
    assert json.loads(result.stdout)["status"] == "battery_depleted"


def test_missing_file_and_usage_errors():
    result = _run("solve", "no-such.yaml")
    assert result.exit_code == 2 and "no such file" in result.stderr
    assert _run("solve").exit_code == 2
    assert _run("bogus").exit_code == 2


def test_version():
    result = _run("--version")
    assert result.exit_code == 0 and result.stdout.startswith("doc-aero ")


def test_unwritable_output_is_a_clear_error(tmp_path):
    blocker = tmp_path / "file"
    blocker.write_text("x")
    result = _run("solve", CONFIGS / "e430.yaml", "--out", blocker / "sub")
    assert result.exit_code == 2
    assert "cannot create output folder" in result.stderr


def test_real_subprocess(tmp_path):
    env = dict(os.environ)
    result = subprocess.run(
        [sys.executable, "-m", "docopt_cli", "solve", str(CONFIGS / "efanx.yaml"),
         "--out", str(tmp_path), "--json"],
        capture_output=True, text=True, cwd=ROOT, env=env, timeout=60)
    assert result.returncode == 0, result.stderr
    summary = json.loads(result.stdout)
    # docs/paper-notes.md: with the printed density, about 1,740 s and 1,142 kg.
    assert summary["flight_time_s"] == pytest.approx(1740, rel=2e-3)
    assert summary["fuel_mass_kg"] == pytest.approx(1142, rel=2e-3)


def test_plan_writes_reports(tmp_path):
    out = tmp_path / "plan"
    result = _run("plan", CONFIGS / "city.yaml", "--out", out, "--json")
    assert result.exit_code == 0, result.output
    summary = json.loads(result.stdout)
    for key in ("path_length_m", "straight_line_m", "planner", "samples", "planning_time_s",
                "optimal_length_m", "suboptimality", "doc_usd"):
        assert key in summary
    assert summary["planner"] == "rrt_star" and summary["samples"] == 250
    assert summary["optimal_length_m"] >= summary["straight_line_m"]
    assert summary["suboptimality"] >= 0
    # Paper Section V-B: constant 130 km/h along the planned path.
    assert summary["initial_airspeed_mps"] * 3.6 == pytest.approx(130.1, abs=0.05)
    with open(out / "path.csv") as fh:
        path = list(csv.DictReader(fh))
    assert (float(path[0]["x_m"]), float(path[0]["y_m"])) == (200.0, 4800.0)
    assert (float(path[-1]["x_m"]), float(path[-1]["y_m"])) == (9800.0, 100.0)
    with open(out / "profile.csv") as fh:
        profile = list(csv.DictReader(fh))
    assert "x_m" in profile[0] and "y_m" in profile[0]
    assert float(profile[-1]["distance_m"]) == pytest.approx(summary["path_length_m"])


def _city_config(tmp_path, city, planner="{algorithm: visibility}"):
    cfg = tmp_path / "c.yaml"
    cfg.write_text(
        f"aircraft: {CONFIGS / 'aircraft' / 'e430.yaml'}\n"
        "costs: {time: 1.8 USD/h, electricity: 0.06 USD/kWh, fuel: 0}\n"
        "mission: {start: [0, 0], goal: [1000, 0], altitude: 300 m, initial_weight: 4600 N,"
        " initial_charge: 360000 C}\n"
        f"city: {city}\nplanner: {planner}\n")
    return cfg


def test_plan_exact_planner_on_explicit_obstacles(tmp_path):
    # One disk of radius 100 on the line: tangent-arc-tangent, 2 sqrt(500^2 - 100^2) +
    # 100 (pi - 2 acos(100/500)).
    cfg = _city_config(tmp_path, "{obstacles: [{x: 500, y: 0, radius: 100, height: 400}]}")
    result = _run("plan", cfg, "--out", tmp_path / "o", "--json")
    assert result.exit_code == 0, result.output
    s = json.loads(result.stdout)
    import math
    exact = 2 * math.sqrt(500**2 - 100**2) + 100 * (math.pi - 2 * math.acos(0.2))
    assert s["optimal_length_m"] == pytest.approx(exact, rel=1e-12)
    assert s["path_length_m"] == pytest.approx(exact, rel=1e-4)


def test_plan_obstacles_file(tmp_path):
    (tmp_path / "obs.csv").write_text("x,y,radius,height\n500,0,100,400\n800,300,50,100\n")
    cfg = _city_config(tmp_path, "{obstacles_file: obs.csv}")
    result = _run("plan", cfg, "--out", tmp_path / "o", "--json")
    assert result.exit_code == 0, result.output
    assert json.loads(result.stdout)["blocking_obstacles"] == 1


def test_plan_goal_inside_obstacle_exits_3(tmp_path):
    cfg = _city_config(tmp_path, "{obstacles: [{x: 1000, y: 0, radius: 50, height: 400}]}")
    result = _run("plan", cfg, "--out", tmp_path / "o")
    assert result.exit_code == 3
    assert "mission.goal" in result.stderr and "obstacle 0" in result.stderr
    assert not (tmp_path / "o").exists()


def test_plan_walled_in_exits_3(tmp_path):
    import math
    ring = ", ".join(f"{{x: {1000 + 200 * math.cos(a):.3f}, y: {200 * math.sin(a):.3f}, "
                     f"radius: 70, height: 400}}"
                     for a in [2 * math.pi * k / 12 for k in range(12)])
    cfg = _city_config(tmp_path, f"{{obstacles: [{ring}]}}")
    result = _run("plan", cfg, "--out", tmp_path / "o")
    assert result.exit_code == 3 and "cannot be reached" in result.stderr


def test_plan_bad_city_is_exit_2(tmp_path):
    cfg = _city_config(tmp_path, "{obstacles: [], random: {buildings: 3, extent: [1, 1], "
                                 "radius: [1, 2], height: [1, 2]}}")
    result = _run("plan", cfg)
    assert result.exit_code == 2
    assert "city: give exactly one of obstacles, obstacles_file and random" in result.stderr


def test_limits_config_reports_what_the_limits_cost(tmp_path):
    result = _run("solve", CONFIGS / "efanx-limits.yaml", "--out", tmp_path, "--json")
    assert result.exit_code == 0, result.output
    s = json.loads(result.stdout)
    # The BAe 146 MMO of 0.73 binds over the whole route (docs/physics.md, Limits and reserves).
    assert s["max_mach"] == pytest.approx(0.73, rel=1e-9)
    assert s["limits_active"] == [{"limit": "max_mach", "from_m": 0.0, "to_m": 450000.0}]
    free = json.loads(_run("solve", CONFIGS / "efanx-paper-results.yaml", "--out",
                           tmp_path / "free", "--json").stdout)
    assert s["unconstrained_doc_usd"] == pytest.approx(free["doc_usd"], rel=1e-12)
    assert s["limits_cost_usd"] > 0
    assert s["battery_shadow_price_usd_per_kwh"] == 0.0


def test_soc_and_reserve_in_config(tmp_path):
    cfg = tmp_path / "r.yaml"
    cfg.write_text((CONFIGS / "efanx-limits.yaml").read_text()
                   .replace("initial_charge: 1516000 C", "initial_soc: 0.81")
                   .replace("reserve_soc: 0.05", "reserve_soc: 0.3"))
    result = _run("solve", cfg, "--out", tmp_path / "o", "--json")
    assert result.exit_code == 0, result.output
    s = json.loads(result.stdout)
    # 30 % of 520 Ah (1560 kWh at 3000 V) must remain: 156 Ah, met to 1e-9 of the capacity.
    assert s["final_charge_ah"] == pytest.approx(156.0, abs=520 * 1e-9)
    assert s["battery_shadow_price_usd_per_kwh"] > 0
    assert any("battery reserve binds" in w for w in s["warnings"])
