"""Round three mutation audit (docs/mutation-audit.md): the whole flight's reports where the
first pass left planted bugs alive. The expectations come from the docs (which end of the
range a warning names) and from the flight's own arrays, not from the reporting code."""

from __future__ import annotations

import dataclasses

import pytest

from docopt_cli.flight import FlightPlan, solve_flight
from docopt_cli.flight.whole import isa_mission
from docopt_cli.model import CruiseMission, CruiseProblem
from docopt_cli.reports.summary import warnings_for
from tests.problems import E430, E430_COSTS

E430_CLIMB = dataclasses.replace(E430, cl_max=1.5, max_power=40e3, max_climb_rate=4.0,
                                 max_descent_rate=5.0)


@pytest.fixture(scope="module")
def flight():
    problem = isa_mission(CruiseProblem(E430_CLIMB, E430_COSTS, CruiseMission(
        30e3, 1.0, 4600.0, 342000.0, gravity=9.8, altitude=900.0)), 900.0)
    sol = solve_flight(problem, FlightPlan())
    assert sol.success
    return problem, sol


def _row(h, doc, status="optimal"):
    return {"altitude_m": h, "doc_usd": doc, "status": status, "message": ""}


@pytest.mark.parametrize("others, edge", [
    ([300.0, 600.0], "highest"),     # the flown 900 m is the top of the feasible candidates
    ([1200.0, 1500.0], "lowest"),    # the flown 900 m is the bottom
])
def test_the_edge_warning_names_the_end_the_flown_altitude_is_at(flight, others, edge):
    # mutant 38 (the end named by comparing with the wrong extreme)
    problem, sol = flight
    table = [_row(h, sol.doc_usd + 1.0) for h in others] + [_row(900.0, sol.doc_usd)]
    table.append(_row(2000.0 if edge == "highest" else 100.0, None, "phase_infeasible"))
    warned = [w for w in warnings_for(dataclasses.replace(sol, altitudes=tuple(table)), problem)
              if "cheapest cruise altitude" in w]
    assert len(warned) == 1
    assert f"is the {edge} feasible candidate (900 m)" in warned[0]
    other = "lowest" if edge == "highest" else "highest"
    assert other not in warned[0]


def test_no_edge_warning_inside_the_range(flight):
    problem, sol = flight
    table = (_row(600.0, sol.doc_usd + 1.0), _row(900.0, sol.doc_usd),
             _row(1200.0, sol.doc_usd + 1.0))
    assert not [w for w in warnings_for(dataclasses.replace(sol, altitudes=table), problem)
                if "cheapest cruise altitude" in w]


def test_the_hover_samples_are_not_flight_samples(tmp_path):
    # mutant 41 (the hover's samples, at zero airspeed, counted as flying): the summary's least
    # airspeed is the least of the climb, cruise and descent rows of profile.csv, and no
    # lift-coefficient warning comes from a hover
    import csv
    import json

    import yaml
    from typer.testing import CliRunner

    from docopt_cli.cli import app
    from tests.problems import CONFIGS

    data = yaml.safe_load((CONFIGS / "air-taxi-whole.yaml").read_text())
    data["mission"]["altitude"] = "600 m"
    path = tmp_path / "taxi.yaml"
    path.write_text(yaml.safe_dump(data))
    result = CliRunner().invoke(app, ["solve", str(path), "--out", str(tmp_path / "out"),
                                      "--quiet"])
    assert result.exit_code == 0, result.stderr
    summary = json.loads((tmp_path / "out" / "summary.json").read_text())
    with open(tmp_path / "out" / "profile.csv") as f:
        rows = list(csv.DictReader(f))
    flying = [float(r["airspeed_mps"]) for r in rows if not r["phase"].startswith("hover")]
    assert {r["phase"] for r in rows} >= {"hover_takeoff", "hover_landing"}
    assert min(flying) > 30.0
    assert summary["min_airspeed_mps"] == pytest.approx(min(flying), rel=1e-9)
    assert not [w for w in summary["warnings"] if "lift coefficient" in w]
