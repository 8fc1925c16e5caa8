"""Hostile input, interrupts and concurrent runs (issue "no wrong answer, no crash, nothing
half-written"): the cases that the bad-config corpus cannot express as one file."""

from __future__ import annotations

import csv
import json
import os
import signal
import subprocess
import sys
import time

import pytest
import yaml
from typer.testing import CliRunner

from docopt_cli.cli import app
from docopt_cli.reports import folder as reports_folder
from tests.problems import CONFIGS, ROOT

runner = CliRunner()


def _config(tmp_path, name="c.yaml", **changes):
    """configs/efanx.yaml with the aircraft inlined and some fields changed (dotted keys)."""
    data = yaml.safe_load((CONFIGS / "efanx.yaml").read_text())
    data["aircraft"] = yaml.safe_load((CONFIGS / "aircraft" / "efanx.yaml").read_text())
    for dotted, value in changes.items():
        section, key = dotted.split(".")
        data[section][key] = value
    path = tmp_path / name
    path.write_text(yaml.safe_dump(data))
    return path


def _leftovers(folder):
    return sorted(p.name for p in folder.iterdir()) if folder.exists() else []


# --------------------------------------------------------------------------- physics edge cases


@pytest.mark.parametrize("cd2", [0, 1e-300])
def test_no_induced_drag_is_solved(tmp_path, cd2):
    # Without induced drag the minimum-drag airspeed is 0: the cold start must not divide by it.
    path = _config(tmp_path, **{"aircraft.cd2": cd2})
    result = runner.invoke(app, ["solve", str(path), "--out", str(tmp_path / "o"), "--json"])
    assert result.exit_code == 0, result.stderr
    summary = json.loads(result.stdout)
    # With cd2 = 0 the quintic is v^2 (2 a A v^3 + Jbar s A v^2 - C_t) = 0: the root is positive
    # and finite, and the DOC is below the induced-drag case's.
    assert summary["success"] and 0 < summary["min_airspeed_mps"] < 1000


def test_extreme_time_cost_says_what_is_true(tmp_path):
    # 3e5 USD/h: feasible with the battery binding. 1e6 and 1e7 USD/h: the minimum-drag profile
    # keeps charge (so "no profile keeps any charge" would be false), but the optimum ceases to
    # exist before the battery's shadow price is high enough; the figure quoted for the frugal
    # profile does not depend on the time cost.
    ok = runner.invoke(app, ["solve", str(_config(tmp_path, **{"costs.time": "3e5 USD/h"})),
                             "--out", str(tmp_path / "a"), "--json"])
    assert ok.exit_code == 0, ok.stderr
    assert json.loads(ok.stdout)["battery_shadow_price_usd_per_kwh"] > 0
    messages = []
    for cost in ("1e6 USD/h", "1e7 USD/h"):
        r = runner.invoke(app, ["solve", str(_config(tmp_path, **{"costs.time": cost})),
                                "--out", str(tmp_path / "b")])
        assert r.exit_code == 3, r.stderr
        assert "flying the minimum-drag airspeed would keep" in r.stderr
        assert "no airspeed profile keeps any charge" not in r.stderr
        messages.append(r.stderr.split("would keep ")[1].split(" Ah")[0])
    assert messages[0] == messages[1]


def test_infeasible_reserve_is_known_quickly_and_names_the_frugal_charge(tmp_path):
    # The battery cannot last 2,000 km even at the minimum-drag airspeed: exit 3 at once.
    r = runner.invoke(app, ["solve", str(ROOT / "tests/data/bad/battery_depleted.yaml")])
    assert r.exit_code == 3
    assert "even at the minimum-drag airspeed it would end with -" in r.stderr


def test_plan_on_a_solve_config_says_to_use_solve():
    r = runner.invoke(app, ["plan", str(CONFIGS / "efanx.yaml")])
    assert r.exit_code == 2
    assert r.stderr.count("\n") == 1 and "this is a solve config" in r.stderr
    r = runner.invoke(app, ["solve", str(CONFIGS / "city.yaml")])
    assert r.exit_code == 2 and "this is a plan config" in r.stderr


def test_charge_binds_warning_without_a_reserve(tmp_path):
    r = runner.invoke(app, ["solve", str(_config(tmp_path, **{"costs.time": "3e5 USD/h"})),
                            "--out", str(tmp_path / "a"), "--json"])
    warnings = json.loads(r.stdout)["warnings"]
    assert any("the battery's charge binds" in w for w in warnings)
    assert not any("reserve binds" in w for w in warnings)


# --------------------------------------------------------------------------- files


def test_fifo_and_symlink_loop_are_refused_at_once(tmp_path):
    fifo = tmp_path / "fifo.yaml"
    os.mkfifo(fifo)
    loop = tmp_path / "loop.yaml"
    loop.symlink_to(loop)
    for target in (fifo, loop):
        path = _config(tmp_path)
        text = path.read_text()
        data = yaml.safe_load(text)
        data["aircraft"] = target.name
        path.write_text(yaml.safe_dump(data))
        start = time.monotonic()
        r = runner.invoke(app, ["solve", str(path), "--out", str(tmp_path / "o")])
        assert time.monotonic() - start < 30  # a FIFO once blocked for ever (not a timing test)
        assert r.exit_code == 2, r.stderr
        assert "Traceback" not in r.output
    r = runner.invoke(app, ["validate", str(fifo)])
    assert r.exit_code == 2 and "is not a regular file" in r.stderr


def test_obstacles_file_with_bom_and_spaced_header_is_read(tmp_path):
    # Excel writes a UTF-8 byte-order mark; people write "x, y, radius, height".
    (tmp_path / "obs.csv").write_bytes("\ufeffx, y, radius, height\n500,0,50,400\n".encode())
    city = yaml.safe_load((CONFIGS / "city.yaml").read_text())
    city["aircraft"] = str(CONFIGS / "aircraft" / "e430.yaml")
    city["mission"]["start"], city["mission"]["goal"] = [0, 0], [1000, 0]
    city["city"] = {"obstacles_file": "obs.csv"}
    city["planner"] = {"algorithm": "visibility"}
    path = tmp_path / "p.yaml"
    path.write_text(yaml.safe_dump(city))
    r = runner.invoke(app, ["plan", str(path), "--out", str(tmp_path / "o"), "--json"])
    assert r.exit_code == 0, r.stderr
    # One disk of radius 50 centred on the line: tangents and an arc, longer than 1000 m.
    assert json.loads(r.stdout)["path_length_m"] > 1000.0


def test_unreadable_obstacles_file_is_a_config_error(tmp_path, monkeypatch):
    (tmp_path / "obs.csv").mkdir()  # a folder where the file should be
    city = yaml.safe_load((CONFIGS / "city.yaml").read_text())
    city["aircraft"] = str(CONFIGS / "aircraft" / "e430.yaml")
    city["city"] = {"obstacles_file": "obs.csv"}
    path = tmp_path / "p.yaml"
    path.write_text(yaml.safe_dump(city))
    r = runner.invoke(app, ["validate", str(path)])
    assert r.exit_code == 2 and "city.obstacles_file" in r.stderr

    import docopt_cli.config.files as files

    def denied(*args, **kwargs):
        raise PermissionError(13, "Permission denied")

    (tmp_path / "obs.csv").rmdir()
    (tmp_path / "obs.csv").write_text("x,y,radius,height\n")
    monkeypatch.setattr(files.os, "open", denied)
    r = runner.invoke(app, ["validate", str(path)])
    assert r.exit_code == 2, r.output
    assert "Permission denied" in r.stderr


# --------------------------------------------------------------------------- output


def test_markup_in_names_and_paths_is_shown_as_written(tmp_path):
    path = _config(tmp_path, **{"aircraft.name": "Yuneec E430 [v2] [/b]"})
    out = tmp_path / "run[/]"
    r = runner.invoke(app, ["solve", str(path), "--out", str(out)])
    assert r.exit_code == 0, r.stderr
    assert "Yuneec E430 [v2] [/b]" in r.stdout
    assert f"{out}/profile.csv" in r.stdout.replace("\n", "")
    assert (out / "summary.json").is_file()


def test_full_stdout_is_a_one_line_error(tmp_path):
    path = _config(tmp_path)
    with open("/dev/full", "w") as full:
        r = subprocess.run([sys.executable, "-m", "docopt_cli", "solve", str(path), "--out",
                            str(tmp_path / "o"), "--json"], stdout=full, stderr=subprocess.PIPE,
                           text=True, timeout=120)
    assert r.returncode == 2, r.stderr
    assert r.stderr.strip().splitlines() == [
        "doc-aero: error: cannot write to standard output (No space left on device)"]


def test_rendering_fails_before_anything_is_written(tmp_path, monkeypatch):
    from docopt_cli.cli import render

    def broken(*args, **kwargs):
        raise KeyError("misspelt")

    monkeypatch.setattr(render, "print_solve_summary", broken)
    out = tmp_path / "o"
    r = runner.invoke(app, ["solve", str(_config(tmp_path)), "--out", str(out)])
    assert r.exit_code == 1 and "this is a bug" in r.stderr
    assert not out.exists()


# --------------------------------------------------------------------------- interrupts


@pytest.mark.parametrize("how, code", [("sigint", 130), ("sigterm", 143)])
def test_interrupt_during_the_write_leaves_the_folder_as_it_was(tmp_path, monkeypatch, how,
                                                               code):
    out = tmp_path / "o"
    first = runner.invoke(app, ["solve", str(_config(tmp_path)), "--out", str(out)])
    assert first.exit_code == 0
    before = {p.name: p.read_bytes() for p in out.iterdir()}
    real_fdopen = os.fdopen
    calls = []

    def interrupting_fdopen(fd, *args, **kwargs):
        calls.append(fd)
        if len(calls) == 2:  # the second report: the first temporary file already exists
            if how == "sigint":
                raise KeyboardInterrupt
            os.kill(os.getpid(), signal.SIGTERM)
        return real_fdopen(fd, *args, **kwargs)

    monkeypatch.setattr(reports_folder.os, "fdopen", interrupting_fdopen)
    second = runner.invoke(app, ["solve", str(_config(tmp_path, **{"costs.time": "900 USD/h"})),
                                 "--out", str(out)])
    assert second.exit_code == code, second.output
    assert second.stderr.strip() == ("doc-aero: error: interrupted" if how == "sigint"
                                     else "doc-aero: error: terminated")
    assert {p.name: p.read_bytes() for p in out.iterdir()} == before


def _run_id_of(folder):
    summary = json.loads((folder / "summary.json").read_text())
    with open(folder / "profile.csv", newline="") as fh:
        ids = {row["run_id"] for row in csv.DictReader(fh)}
    return summary["run_id"], ids, summary["aircraft"]


def test_two_processes_writing_one_folder_leave_one_run(tmp_path):
    out = tmp_path / "shared"
    configs = [_config(tmp_path, "a.yaml"),
               _config(tmp_path, "b.yaml", **{"aircraft.name": "other"})]
    for _ in range(4):
        procs = [subprocess.Popen([sys.executable, "-m", "docopt_cli", "solve", str(c),
                                   "--out", str(out), "-q"]) for c in configs]
        assert [p.wait(timeout=120) for p in procs] == [0, 0]
        run_id, csv_ids, _ = _run_id_of(out)
        assert csv_ids == {run_id}
        assert not [p for p in _leftovers(out) if p.endswith(".tmp")]


def test_a_later_run_removes_reports_it_does_not_write(tmp_path):
    # A plan writes path.csv; a solve into the same folder must not leave that stale file.
    out = tmp_path / "o"
    plan = runner.invoke(app, ["plan", str(CONFIGS / "city.yaml"), "--out", str(out), "-q"])
    assert plan.exit_code == 0 and (out / "path.csv").exists()
    (out / "mine.txt").write_text("the user's own file")
    solve = runner.invoke(app, ["solve", str(CONFIGS / "e430.yaml"), "--out", str(out), "-q"])
    assert solve.exit_code == 0
    assert _leftovers(out) == ["mine.txt", "profile.csv", "summary.json"]
