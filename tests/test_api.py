"""The public API of ``import docopt_cli`` (lazy, PEP 562): the names it promises, and the
same answers as the command line."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest
from typer.testing import CliRunner

import docopt_cli as d
from tests.problems import CONFIGS, ROOT

HEAVY = ("numpy", "scipy", "pydantic", "typer", "rich", "pint")

# The example of docs/api.md, run from the repository root as a user would, after checking what a
# bare ``import docopt_cli`` loaded.
SCRIPT = f"""
import json, sys
import docopt_cli as d
heavy = sorted(m for m in {HEAVY!r} if m in sys.modules)
s = d.solve_cruise(d.load_problem('configs/efanx.yaml'))
print(s.status, s.doc_usd)
print(json.dumps(heavy))
"""


@pytest.fixture(scope="module")
def readme_example():
    result = subprocess.run([sys.executable, "-c", SCRIPT], capture_output=True, text=True,
                            cwd=ROOT, timeout=120)
    assert result.returncode == 0, result.stderr
    return result.stdout.splitlines()


def test_readme_example_from_the_repository_root(readme_example):
    status, doc = readme_example[0].split()
    assert status == "optimal"
    # docs/paper.md, Reproducing the paper: 2,509.27 USD with the printed density (checked against
    # the direct transcription in tests/cruise).
    assert float(doc) == pytest.approx(2509.27, abs=0.005)


def test_import_alone_loads_no_heavy_dependency(readme_example):
    assert json.loads(readme_example[1]) == []


def test_every_public_name_resolves():
    for name in d.__all__:
        assert getattr(d, name) is not None, name
    assert set(d.__all__) <= set(dir(d))
    assert isinstance(d.__version__, str) and d.__version__
    with pytest.raises(AttributeError, match="no attribute 'solve_cruze'"):
        d.solve_cruze  # noqa: B018


def test_public_names_are_the_defining_objects():
    from docopt_cli.config import load_config
    from docopt_cli.cruise import solve_cruise
    from docopt_cli.runs import run_plan, run_solve

    assert (d.load_config, d.solve_cruise, d.run_solve, d.run_plan) == (
        load_config, solve_cruise, run_solve, run_plan)
    assert issubclass(d.ConfigError, Exception) and issubclass(d.PlanningError, Exception)


def test_run_solve_equals_the_command_line(tmp_path):
    path = CONFIGS / "efanx-limits.yaml"
    run = d.run_solve(d.load_config(path))
    assert run.success and run.unconstrained is not None
    from docopt_cli.cli import app

    result = CliRunner().invoke(app, ["solve", str(path), "--out", str(tmp_path), "--json"])
    assert result.exit_code == 0, result.stderr
    summary = json.loads((tmp_path / "summary.json").read_text())
    assert run.solution.doc_usd == summary["doc_usd"]
    assert run.unconstrained.doc_usd == summary["unconstrained_doc_usd"]


def test_run_plan_on_the_shipped_city():
    # load_config picks PlanConfig from the file's city section (it once defaulted to
    # SolveConfig, so that this failed with "city: unknown key").
    route = d.run_plan(d.load_config(CONFIGS / "city.yaml"))
    assert isinstance(route, d.RoutePlan) and route.cruise.success
    # The start and goal of configs/city.yaml; the path is at least the straight line.
    assert route.path.waypoints[0].tolist() == [200.0, 4800.0]
    assert route.path.waypoints[-1].tolist() == [9800.0, 100.0]
    assert route.path.length >= route.straight_line
    assert route.cruise.distance[-1] == pytest.approx(route.path.length, rel=1e-12)


def test_load_problem_on_a_plan_config_is_a_config_error():
    with pytest.raises(d.ConfigError, match="a plan config"):
        d.load_problem(CONFIGS / "city.yaml")


def test_load_problem_on_an_invalid_config_is_a_config_error(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("aircraft: {}\n")
    with pytest.raises(d.ConfigError) as info:
        d.load_problem(bad)
    assert any(p.startswith("aircraft.wing_area: required field is missing")
               for p in info.value.problems)
