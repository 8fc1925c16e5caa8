"""A sweep killed mid-run and resumed gives the table of an uninterrupted run, with no case
run twice; --resume refuses a changed sweep."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time

import pytest
from typer.testing import CliRunner

from docopt_cli.cli import app
from docopt_cli.sweep import load_sweep, run_sweep
from docopt_cli.sweep.checkpoint import CHECKPOINT_NAME

from .common import CONFIGS, ROOT, start_interruptible, write_sweep

# Limits and a reserve: every case goes through the scalar solver (tens of ms each), so that
# the sweep is still running when it is killed.
SLOW = f"""
base: {CONFIGS / 'efanx-limits.yaml'}
vary:
  mission.distance: {{start: "200 km", stop: "500 km", num: 60}}
  costs.time: ["1200 USD/h", "1800 USD/h"]
"""


def checkpoint_lines(folder):
    path = folder / CHECKPOINT_NAME
    return path.read_text().splitlines()[1:] if path.exists() else []


def test_killed_sweep_resumes_to_the_uninterrupted_table(tmp_path):
    path = write_sweep(tmp_path, SLOW)
    out = tmp_path / "out"
    proc = subprocess.Popen(
        [sys.executable, "-m", "docopt_cli", "sweep", str(path), "--out", str(out), "-q",
         "--workers", "1", "--cases-per-task", "2"],
        cwd=ROOT, start_new_session=True, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    try:
        deadline = time.monotonic() + 120
        while len(checkpoint_lines(out)) < 10:
            assert proc.poll() is None, "the sweep finished before it could be killed"
            assert time.monotonic() < deadline
            time.sleep(0.02)
    finally:
        os.killpg(proc.pid, signal.SIGKILL)  # the sweep and its worker, at once
        proc.wait()
    assert proc.returncode == -signal.SIGKILL
    assert not (out / "results.csv").exists()  # nothing half-written
    before = checkpoint_lines(out)
    assert 10 <= len(before) < 120
    with open(out / CHECKPOINT_NAME, "a") as fh:  # a write torn by the crash
        fh.write('{"case": 119, "exit_cl')

    result = CliRunner().invoke(app, ["sweep", str(path), "--out", str(out), "--resume",
                                      "--json", "-w", "2"])
    assert result.exit_code == 0, result.output
    summary = json.loads(result.stdout)
    assert summary["from_checkpoint"] == len(before)
    assert summary["ran"] == 120 - len(before)
    cases = [json.loads(line)["r"]["case"] for line in checkpoint_lines(out)]
    assert sorted(cases) == list(range(120))  # each case once: none run twice

    whole = run_sweep(load_sweep(path), tmp_path / "whole", workers=0)
    assert (out / "results.csv").read_bytes() == (whole.folder / "results.csv").read_bytes()


def test_resume_refuses_changed_inputs(tmp_path):
    path = write_sweep(tmp_path, f"base: {CONFIGS / 'efanx.yaml'}\nvary:\n"
                                 "  mission.distance: [100000, 200000]\n")
    out = tmp_path / "out"
    run_sweep(load_sweep(path), out, workers=0)
    again = run_sweep(load_sweep(path), out, workers=0, resume=True)
    assert again.summary["from_checkpoint"] == 2 and again.summary["ran"] == 0
    write_sweep(tmp_path, f"base: {CONFIGS / 'efanx.yaml'}\nvary:\n"
                          "  mission.distance: [100000, 300000]\n")
    result = CliRunner().invoke(app, ["sweep", str(path), "--out", str(out), "--resume"])
    assert result.exit_code == 2
    assert "inputs (the sweep file, its base config or the files they name) changed" \
        in result.stderr


def test_resume_without_checkpoint_is_an_error(tmp_path):
    path = write_sweep(tmp_path, f"base: {CONFIGS / 'efanx.yaml'}\nvary:\n"
                                 "  mission.distance: [100000]\n")
    result = CliRunner().invoke(app, ["sweep", str(path), "--out", str(tmp_path / "none"),
                                      "--resume"])
    assert result.exit_code == 2 and "no checkpoint" in result.stderr


@pytest.mark.slow
def test_hundred_thousand_cases_finish_resume_and_plot(tmp_path):
    path = write_sweep(tmp_path, f"""
base: {CONFIGS / 'efanx.yaml'}
vary:
  aircraft.hybridization: {{start: 0, stop: 0.3, num: 100}}
  mission.distance: {{start: "50 km", stop: "450 km", num: 1000}}
""")
    out = tmp_path / "out"
    result = CliRunner().invoke(app, ["sweep", str(path), "--out", str(out), "--json",
                                      "--plot"])
    assert result.exit_code == 0, result.output
    assert json.loads(result.stdout)["cases"] == 100_000
    again = CliRunner().invoke(app, ["sweep", str(path), "--out", str(out), "--json",
                                     "--resume", "--plot"])
    assert again.exit_code == 0
    assert json.loads(again.stdout)["from_checkpoint"] == 100_000


def test_ctrl_c_stops_with_130_and_resume_finishes(tmp_path):
    # 400 cases: long enough that the interrupt, sent once four rows are in, finds the sweep
    # running even when this process is starved on a busy machine (120 were once all done
    # before it arrived)
    path = write_sweep(tmp_path, SLOW.replace("num: 60", "num: 200"))
    out = tmp_path / "out"
    proc = start_interruptible(
        [sys.executable, "-m", "docopt_cli", "sweep", str(path), "--out", str(out), "-q",
         "--workers", "2", "--cases-per-task", "2"],
        cwd=ROOT, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    deadline = time.monotonic() + 120
    while len(checkpoint_lines(out)) < 4 and proc.poll() is None:
        assert time.monotonic() < deadline
        time.sleep(0.02)
    proc.send_signal(signal.SIGINT)
    _, stderr = proc.communicate(timeout=60)
    assert proc.returncode == 130, stderr
    assert stderr.strip().splitlines()[-1] == "doc-aero: error: interrupted"
    assert not (out / "results.csv").exists()
    result = CliRunner().invoke(app, ["sweep", str(path), "--out", str(out), "--resume",
                                      "--json", "-w", "2"])
    assert result.exit_code == 0
    summary = json.loads(result.stdout)
    assert summary["from_checkpoint"] + summary["ran"] == 400
    assert summary["from_checkpoint"] >= 4
    assert summary["statuses"]["optimal"] + summary["statuses"].get("battery_depleted", 0) \
        == 400
