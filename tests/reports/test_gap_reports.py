"""Gaps of the report folders found by a mutation audit: ``summary.json`` is renamed into place
last, the folder's lock is exclusive (two writers at once leave the complete reports of one
run, in threads and in two processes), and a ``summary.json`` whose fuel shadow price is not
zero carries the right one.

References: the order of ``os.replace`` calls recorded by a spy; ``fcntl.flock`` taken by the
test itself (an independent holder of the lock); and, for the shadow price, a central finite
difference of the DOC over the fuel on board from two more runs of the real CLI (the shadow
price of a binding constraint is the derivative of the optimum with respect to it).
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest
from typer.testing import CliRunner

from docopt_cli.cli import app
from docopt_cli.reports.folder import ReportWriter, write_reports

fcntl = pytest.importorskip("fcntl")
CONFIGS = Path(__file__).resolve().parents[2] / "configs"
ROOT = Path(__file__).resolve().parents[2]


def _files(run):
    # summary.json first in the dict: the writer, not the caller's order, puts it last.
    return {"summary.json": json.dumps({"run_id": run}) + "\n",
            "profile.csv": f"distance_m,run_id\n0,{run}\n1,{run}\n",
            "path.csv": f"x_m,y_m,run_id\n0,0,{run}\n",
            "path.geojson": json.dumps({"run_id": run})}


def _runs_in(folder: Path):
    """The run id of each report in the folder (its last field)."""
    out = {}
    for name in _files("x"):
        text = (folder / name).read_text().strip()
        out[name] = json.loads(text)["run_id"] if name.endswith("json") else \
            text.rsplit(",", 1)[-1]
    return out


def test_summary_json_is_renamed_last(tmp_path, monkeypatch):
    order, seen = [], {}
    real = os.replace

    def spy(src, dst):
        real(src, dst)
        order.append(Path(dst).name)
        if Path(dst).name == "summary.json":  # every file it describes is already there
            seen.update({n: (tmp_path / n).read_text() for n in _files("a")})

    monkeypatch.setattr(os, "replace", spy)
    write_reports(tmp_path, _files("a"))
    assert sorted(order) == sorted(_files("a")) and order[-1] == "summary.json"
    assert seen == _files("a")
    # A second run: again last, and the earlier run's files all replaced.
    order.clear()
    write_reports(tmp_path, _files("b"))
    assert order[-1] == "summary.json"
    assert set(_runs_in(tmp_path).values()) == {"b"}


def test_two_writers_in_threads_leave_one_run(tmp_path, monkeypatch):
    real = os.replace
    started = threading.Event()

    def slow(src, dst):  # the first writer renames slowly, the second at once: without an
        started.set()    # exclusive lock the second would finish inside the first's commit
        if threading.current_thread().name == "a":
            time.sleep(0.1)
        real(src, dst)

    monkeypatch.setattr(os, "replace", slow)
    errors = []

    def writer(run):
        try:
            write_reports(tmp_path, _files(run))
        except Exception as exc:  # pragma: no cover - reported below
            errors.append(exc)

    a = threading.Thread(target=writer, args=("a",), name="a")
    a.start()
    assert started.wait(5)
    b = threading.Thread(target=writer, args=("b",), name="b")
    b.start()
    a.join(10)
    b.join(10)
    assert not errors
    runs = _runs_in(tmp_path)
    assert len(set(runs.values())) == 1, runs
    assert set(runs.values()) == {"b"}  # the second waited for the first, then replaced it
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(".")]  # no temp or backup


def test_a_writer_waits_for_the_folder_lock(tmp_path):
    # The test holds the lock on the folder itself; a writer in a thread must rename nothing
    # until it is released, then write its whole run.
    write_reports(tmp_path, _files("old"))
    fd = os.open(tmp_path, os.O_RDONLY)
    fcntl.flock(fd, fcntl.LOCK_EX)
    done = threading.Event()

    def writer():
        w = ReportWriter(tmp_path)
        w.stage(_files("new"))
        w.commit()
        done.set()

    t = threading.Thread(target=writer)
    t.start()
    try:
        assert not done.wait(0.5)
        assert set(_runs_in(tmp_path).values()) == {"old"}
    finally:
        fcntl.flock(fd, fcntl.LOCK_UN)
        os.close(fd)
    t.join(10)
    assert done.is_set()
    assert set(_runs_in(tmp_path).values()) == {"new"}


def test_a_writer_in_another_process_waits_for_the_lock(tmp_path):
    # Here the test holds a shared lock (as a reader might): an exclusive lock must wait for
    # it too, where a shared one would not.
    write_reports(tmp_path, _files("old"))
    fd = os.open(tmp_path, os.O_RDONLY)
    fcntl.flock(fd, fcntl.LOCK_SH)
    code = ("import sys, json; from docopt_cli.reports.folder import write_reports; "
            "from tests.reports.test_gap_reports import _files; "
            "write_reports(sys.argv[1], _files('other')); print('done')")
    proc = subprocess.Popen([sys.executable, "-c", code, str(tmp_path)], cwd=ROOT,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        deadline = time.monotonic() + 20
        # Wait until the other process has staged its files (temporary files appear) ...
        while time.monotonic() < deadline and not any(
                p.name.startswith(".") and p.name.endswith(".tmp") for p in tmp_path.iterdir()):
            assert proc.poll() is None, proc.communicate()
            time.sleep(0.02)
        time.sleep(0.3)
        # ... and it has renamed nothing while the lock is held here.
        assert proc.poll() is None
        assert set(_runs_in(tmp_path).values()) == {"old"}
    finally:
        fcntl.flock(fd, fcntl.LOCK_UN)
        os.close(fd)
    _, err = proc.communicate(timeout=30)
    assert proc.returncode == 0, err
    assert set(_runs_in(tmp_path).values()) == {"other"}


# --------------------------------------------------------------------------- the fuel shadow price


def _solve(tmp_path, name, fuel_kg):
    cfg = tmp_path / f"{name}.yaml"
    cfg.write_text((CONFIGS / "efanx.yaml").read_text()
                   .replace("aircraft/efanx.yaml", str(CONFIGS / "aircraft" / "efanx.yaml"))
                   .replace("mission:\n", f"mission:\n  fuel_mass: {fuel_kg!r} kg\n"))
    out = tmp_path / name
    result = CliRunner().invoke(app, ["solve", str(cfg), "--out", str(out), "--quiet"])
    assert result.exit_code == 0, (result.stdout, result.stderr)
    return json.loads((out / "summary.json").read_text())


def test_summary_with_a_binding_fuel_floor_has_the_right_shadow_price(tmp_path):
    # The E-Fan X scenario burns 1,141.7 kg unconstrained (README); with 1,100 kg on board the
    # fuel floor binds: the flight burns exactly what it carries.
    fuel, step = 1100.0, 0.5
    s = _solve(tmp_path, "mid", fuel)
    assert s["success"]
    price = s["fuel_shadow_price_usd_per_kg"]
    assert price > 0
    assert s["fuel_mass_kg"] == pytest.approx(fuel, rel=1e-6)
    assert any("fuel" in str(limit).lower() for limit in s["limits_active"]) or \
        any("fuel on board binds" in w for w in s["warnings"])
    lo, hi = _solve(tmp_path, "lo", fuel - step), _solve(tmp_path, "hi", fuel + step)
    # One more kilogram of fuel on board lowers the optimum's DOC by the shadow price.
    slope = -(hi["doc_usd"] - lo["doc_usd"]) / (2 * step)
    assert price == pytest.approx(slope, rel=1e-3)
    # The DOC is still the sum of its parts.
    parts = sum(s[k] for k in ("doc_time_usd", "doc_electricity_usd", "doc_fuel_usd",
                               "doc_battery_wear_usd"))
    assert s["doc_usd"] == pytest.approx(parts, rel=1e-12)

