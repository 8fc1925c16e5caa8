"""Gaps in the tests of the command line's exit codes and error lines found before the fifth
audit, against docs/errors.md's table (0 success, 2 invalid input or unusable output, 3 an
infeasible mission, no route or a city too large for planner.memory_limit, 1 a bug, 130
interrupted, 143 terminated) and docs/guarantees.md (one line, no traceback)."""

from __future__ import annotations

import pytest
from typer.testing import CliRunner

import docopt_cli.runs as runs
from docopt_cli.cli import app
from docopt_cli.cli.app import step
from tests.problems import CONFIGS

runner = CliRunner()
E430 = CONFIGS / "e430.yaml"
CITY = CONFIGS / "city.yaml"


def _run(*args):
    return runner.invoke(app, [str(a) for a in args])


def _raising(exc):
    def body(*args, **kwargs):
        raise exc
    return body


def _error_lines(result):
    return [line for line in result.stderr.splitlines() if line.startswith("doc-aero: error:")]


@pytest.mark.parametrize(("exc", "code", "line"), [
    (KeyboardInterrupt(), 130, "doc-aero: error: interrupted"),
    (RuntimeError("boom"), 1, "doc-aero: error: internal error (RuntimeError: boom); this is a "
     "bug in doc-aero, rerun with --debug for the traceback"),
])
def test_each_kind_of_end_has_its_exit_code_and_line(monkeypatch, tmp_path, exc, code, line):
    monkeypatch.setattr(runs, "run_solve", _raising(exc))
    result = _run("solve", E430, "--out", tmp_path / "o")
    assert result.exit_code == code
    assert _error_lines(result) == [line]
    assert "Traceback" not in result.stderr
    assert not (tmp_path / "o").exists()


def test_sigterm_is_exit_143(monkeypatch, tmp_path):
    from docopt_cli.cli.app import Terminated

    monkeypatch.setattr(runs, "run_solve", _raising(Terminated()))
    result = _run("solve", E430, "--out", tmp_path / "o")
    assert result.exit_code == 143 and _error_lines(result) == ["doc-aero: error: terminated"]


def test_a_city_too_large_for_the_memory_limit_is_exit_3_with_its_line(monkeypatch, tmp_path):
    from docopt_cli.geo.memory import MemoryLimitError

    text = "city: reading and merging its files would need about 0.47 GB (...)"
    monkeypatch.setattr(runs, "run_solve", _raising(MemoryLimitError(text)))
    result = _run("solve", E430, "--out", tmp_path / "o")
    assert result.exit_code == 3 and _error_lines(result) == [f"doc-aero: error: {text}"]


def test_out_of_memory_is_exit_3_naming_the_innermost_step(monkeypatch, tmp_path):
    def solve(cfg):
        with step("building the wind table", "fewer points"):
            with step("allocating the rows"):
                raise MemoryError
    monkeypatch.setattr(runs, "run_solve", solve)
    result = _run("solve", E430, "--out", tmp_path / "o")
    assert result.exit_code == 3
    assert _error_lines(result) == ["doc-aero: error: out of memory while allocating the rows: "
                                    "the problem is too large for this machine"]

    def outer(cfg):
        with step("building the wind table", "fewer points"):
            raise MemoryError
    monkeypatch.setattr(runs, "run_solve", outer)
    result = _run("solve", E430, "--out", tmp_path / "o")
    assert _error_lines(result) == ["doc-aero: error: out of memory while building the wind "
                                    "table: the problem is too large for this machine (fewer "
                                    "points)"]


def test_an_output_path_that_is_a_file_is_unusable_output_exit_2(tmp_path):
    out = tmp_path / "taken"
    out.write_text("not a folder")
    result = _run("solve", E430, "--out", out)
    assert result.exit_code == 2
    lines = _error_lines(result)
    assert len(lines) == 1 and str(out) in lines[0], result.stderr
    assert out.read_text() == "not a folder"


@pytest.mark.parametrize(("status", "what"), [("no_path", "no route"),
                                              ("envelope_empty", "infeasible mission")])
def test_a_plan_that_fails_says_no_route_or_infeasible_by_its_status(monkeypatch, tmp_path,
                                                                     status, what):
    from docopt_cli.planning.plan import PlanningError

    monkeypatch.setattr(runs, "run_plan", _raising(PlanningError("the reason", status)))
    result = _run("plan", CITY, "--out", tmp_path / "o")
    assert result.exit_code == 3
    assert _error_lines(result) == [f"doc-aero: error: {what}: the reason"]

