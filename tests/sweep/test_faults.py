"""Sweeps under faults: resume takes only rows this sweep wrote and nobody edited, over the
same file contents; one sweep at a time in a folder."""

from __future__ import annotations

import csv
import json
import os
import signal
import socket
import subprocess
import sys
import threading
import time

import psutil
import pytest
from typer.testing import CliRunner

from docopt_cli.cli import app
from docopt_cli.config import ConfigError
from docopt_cli.sweep import execute, load_sweep, run_sweep
from docopt_cli.sweep.checkpoint import CHECKPOINT_NAME, FolderLock

from .common import CONFIGS, ROOT, start_interruptible, write_sweep

WIND = "distance_km,headwind\n0,{a}\n500,{b}\n"


def base_config(tmp_path, wind: str | None = None):
    """The E-Fan X config in ``tmp_path`` (the aircraft by absolute path), with a wind file."""
    text = (CONFIGS / "efanx.yaml").read_text().replace(
        "aircraft: aircraft/efanx.yaml", f"aircraft: {CONFIGS / 'aircraft' / 'efanx.yaml'}")
    if wind is not None:
        text = text.replace("mission:\n", f"mission:\n  wind_file: {wind}\n", 1)
    (tmp_path / "base.yaml").write_text(text)


def wind_sweep(tmp_path, a=10.0, b=20.0):
    (tmp_path / "wind.csv").write_text(WIND.format(a=a, b=b))
    base_config(tmp_path, "wind.csv")
    return write_sweep(tmp_path, "base: base.yaml\nvary:\n"
                                 "  mission.distance: [100000, 200000, 300000]\n")


def lines(folder):
    return (folder / CHECKPOINT_NAME).read_text().splitlines()


def test_resume_refuses_a_changed_wind_file(tmp_path):
    path = wind_sweep(tmp_path)
    out = tmp_path / "out"
    first = run_sweep(load_sweep(path), out, workers=0)
    (tmp_path / "wind.csv").write_text(WIND.format(a=10.0, b=25.0))  # same size, new content
    result = CliRunner().invoke(app, ["sweep", str(path), "--out", str(out), "--resume"])
    assert result.exit_code == 2, result.output
    assert "changed since the checkpoint" in result.stderr
    # Without --resume: a new table, whose cases have other ids (the file is an input).
    second = run_sweep(load_sweep(path), out, workers=0)
    assert [r["case_id"] for r in second.rows] != [r["case_id"] for r in first.rows]
    assert second.rows[2]["doc_usd"] != first.rows[2]["doc_usd"]


def test_case_ids_follow_the_content_of_a_file_each_case_names(tmp_path):
    (tmp_path / "a.csv").write_text(WIND.format(a=10.0, b=20.0))
    (tmp_path / "b.csv").write_text(WIND.format(a=10.0, b=20.0))
    base_config(tmp_path)
    path = write_sweep(tmp_path, "base: base.yaml\nvary:\n"
                                 "  mission.wind_file: [a.csv, b.csv]\n")
    sweep = load_sweep(path)
    assert len(sweep.digests["files"]) == 2
    before = sweep.inputs_hash
    (tmp_path / "b.csv").write_text(WIND.format(a=-10.0, b=20.0))
    assert load_sweep(path).inputs_hash != before


def test_edited_foreign_and_broken_rows_are_run_again(tmp_path):
    path = write_sweep(tmp_path, f"base: {CONFIGS / 'efanx.yaml'}\nvary:\n"
                                 "  mission.distance: [100000, 200000, 300000, 400000]\n")
    out = tmp_path / "out"
    clean = run_sweep(load_sweep(path), tmp_path / "clean", workers=0)
    run_sweep(load_sweep(path), out, workers=0)
    rows = lines(out)
    header, body = rows[0], rows[1:]
    edited = json.loads(body[1])
    edited["r"]["doc_usd"] = 1.0  # a hand edit: the hash no longer matches
    no_class = json.loads(body[2])
    del no_class["r"]["exit_class"]
    ghost = json.loads(body[3])
    ghost["r"]["case"] = 4  # one past the sweep's last case (0 to 3)
    (out / CHECKPOINT_NAME).write_text("\n".join(
        [header, body[0], json.dumps(edited), json.dumps(no_class), json.dumps(ghost),
         "not json", '{"h": "0", "r": {"case": 3, "exit_class": "ok"}}']) + "\n")
    again = run_sweep(load_sweep(path), out, workers=0, resume=True)
    s = again.summary
    assert s["from_checkpoint"] == 1 and s["ran"] == 3
    assert s["checkpoint_rows_dropped"] == 5
    assert (out / "results.csv").read_bytes() == (clean.folder / "results.csv").read_bytes()
    # The checkpoint now holds each case once, every row intact.
    cases = sorted(json.loads(line)["r"]["case"] for line in lines(out)[1:])
    assert cases == [0, 1, 2, 3]


def test_a_second_sweep_in_a_busy_folder_exits_2_naming_the_first(tmp_path):
    path = write_sweep(tmp_path, f"base: {CONFIGS / 'efanx.yaml'}\nvary:\n"
                                 "  mission.distance: [100000, 200000]\n")
    out = tmp_path / "out"
    run_sweep(load_sweep(path), out, workers=0)
    before = (out / CHECKPOINT_NAME).read_bytes()
    holder = FolderLock(out, "/somewhere/first.yaml")  # a sweep running in the folder
    try:
        for extra in ([], ["--resume"]):
            result = CliRunner().invoke(app, ["sweep", str(path), "--out", str(out), "-w",
                                              "0", *extra])
            assert result.exit_code == 2, result.output
            assert "another sweep is running in this folder" in result.stderr
            assert "/somewhere/first.yaml" in result.stderr
            assert (out / CHECKPOINT_NAME).read_bytes() == before  # untouched
    finally:
        holder.release()
    result = CliRunner().invoke(app, ["sweep", str(path), "--out", str(out), "-w", "0"])
    assert result.exit_code == 0, result.output


# ----------------------------------------------------------------- schedulers and workers


def _listener(reply: bytes | None):
    """A TCP listener on 127.0.0.1 that accepts and then says nothing (``reply`` None) or
    sends ``reply``; returns ``(address, close)``."""
    server = socket.socket()
    server.bind(("127.0.0.1", 0))
    server.listen(8)
    held = []

    def serve():
        while True:
            try:
                conn, _ = server.accept()
            except OSError:
                return
            held.append(conn)
            if reply is not None:
                try:
                    conn.sendall(reply)
                except OSError:
                    pass

    threading.Thread(target=serve, daemon=True).start()

    def close():
        server.close()
        for conn in held:
            conn.close()

    return f"tcp://127.0.0.1:{server.getsockname()[1]}", close


def test_bad_scheduler_values_exit_2_in_bounded_time(tmp_path, monkeypatch):
    pytest.importorskip("distributed")
    monkeypatch.setattr(execute, "SCHEDULER_TIMEOUT", 1.0)
    path = write_sweep(tmp_path, f"base: {CONFIGS / 'efanx.yaml'}\nvary:\n"
                                 "  mission.distance: [100000]\n")
    (tmp_path / "noaddr.json").write_text('{"id": "Scheduler-1"}')
    (tmp_path / "notjson.json").write_text("tcp://127.0.0.1:8786")
    fifo = tmp_path / "fifo"
    os.mkfifo(fifo)
    silent, close_silent = _listener(None)
    garbage, close_garbage = _listener(b"HTTP/1.1 200 OK\r\n\r\n" + bytes(range(256)) * 64)
    cases = {
        "tcp://127.0.0.1:abc": "the port 'abc' is not a number",
        "tcp://127.0.0.1:99999": "the port '99999' is not a number",
        "http://": "unknown protocol 'http'",
        "tcp://": "names no host",
        "tcp://:8786": "names no host",
        str(tmp_path / "noaddr.json"): "it has no address",
        str(tmp_path / "notjson.json"): "not JSON",
        "/dev/zero": "not a regular file",
        str(fifo): "not a regular file",
        str(tmp_path / "missing.json"): "neither an address",
        silent: "did not answer within 1 s",
        garbage: "as a Dask scheduler",
    }
    try:
        for value, expected in cases.items():
            started = time.monotonic()
            result = CliRunner().invoke(app, ["sweep", str(path), "--out",
                                              str(tmp_path / "out"), "--scheduler", value])
            assert result.exit_code == 2, (value, result.output)
            lines = result.stderr.strip().splitlines()
            assert len(lines) == 1 and expected in lines[0], (value, lines)
            assert time.monotonic() - started < 30, value  # a liveness bound: no hang
    finally:
        close_silent()
        close_garbage()


def test_workers_are_capped(tmp_path):
    path = write_sweep(tmp_path, f"base: {CONFIGS / 'efanx.yaml'}\nvary:\n"
                                 "  mission.distance: [100000]\n")
    result = CliRunner().invoke(app, ["sweep", str(path), "--out", str(tmp_path / "out"),
                                      "-w", str(execute.max_workers() + 1)])
    assert result.exit_code == 2
    assert f"more than the {execute.max_workers()} this machine runs usefully" in \
        result.stderr
    assert not (tmp_path / "out").exists()
    with pytest.raises(ConfigError, match="--workers"):
        run_sweep(load_sweep(path), tmp_path / "api", workers=-1)


SLOW = f"""
base: {CONFIGS / 'efanx-limits.yaml'}
vary:
  mission.distance: {{start: "200 km", stop: "500 km", num: 60}}
  costs.time: ["1200 USD/h", "1800 USD/h"]
"""


#: A sweep long enough that an interrupt sent once it is under way always finds it running,
#: even on a busy machine (the interrupt tests never wait for it to end).
LONG = SLOW.replace("num: 60", "num: 600")


def _start(tmp_path, workers=2, spec=SLOW):
    path = write_sweep(tmp_path, spec)
    out = tmp_path / "out"
    proc = start_interruptible(
        [sys.executable, "-m", "docopt_cli", "sweep", str(path), "--out", str(out), "-q",
         "--workers", str(workers), "--cases-per-task", "2"],
        cwd=ROOT, start_new_session=True, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
        text=True)
    deadline = time.monotonic() + 120
    while True:
        assert proc.poll() is None, "the sweep finished too soon"
        assert time.monotonic() < deadline
        kids = psutil.Process(proc.pid).children(recursive=True)
        if len(kids) >= workers and (out / CHECKPOINT_NAME).exists() and \
                len(lines(out)) > 3:
            return proc, kids, out
        time.sleep(0.05)


def _kill_group(proc):
    try:
        os.killpg(proc.pid, signal.SIGKILL)
    except ProcessLookupError:  # all gone already
        pass


def test_a_worker_killed_mid_sweep_is_replaced_and_the_sweep_ends(tmp_path):
    proc, kids, out = _start(tmp_path)
    try:
        kids[0].kill()  # as the OOM killer does
        _, stderr = proc.communicate(timeout=120)
    finally:
        _kill_group(proc)
    assert proc.returncode == 0, stderr
    rows = list(csv.DictReader(open(out / "results.csv")))
    assert len(rows) == 120 and all(r["exit_class"] == "ok" for r in rows)


def test_workers_die_with_a_killed_parent(tmp_path):
    proc, kids, _ = _start(tmp_path)
    try:
        os.kill(proc.pid, signal.SIGKILL)  # the parent only
        proc.wait(timeout=10)
        _, alive = psutil.wait_procs(kids, timeout=10)
        assert not alive, [p.pid for p in alive]
    finally:
        _kill_group(proc)


def test_ctrl_c_stops_within_seconds_and_says_what_was_kept(tmp_path):
    proc, _, out = _start(tmp_path, spec=LONG)
    started = time.monotonic()
    proc.send_signal(signal.SIGINT)
    try:
        _, stderr = proc.communicate(timeout=120)
    finally:
        _kill_group(proc)
    # it stops, and without finishing the sweep: a liveness bound, generous for a busy
    # machine (a few seconds when idle; 30.3 s once with four test processes on two cores),
    # not a timing target
    assert time.monotonic() - started < 60
    assert proc.returncode == 130
    kept = len(lines(out)) - 1
    assert 0 < kept < 1200
    assert f"{kept} of 1200 cases are in the checkpoint" in stderr, stderr


def test_an_interrupt_before_any_case_finished_keeps_nothing(tmp_path):
    path = write_sweep(tmp_path, f"base: {CONFIGS / 'efanx.yaml'}\nvary:\n"
                                 "  mission.distance: [100000, 200000]\n")

    def progress(done, total):
        raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt) as info:
        run_sweep(load_sweep(path), tmp_path / "out", workers=0, progress=progress)
    assert info.value.sweep_kept[0] == 0


def test_out_of_memory_names_the_step(tmp_path, monkeypatch):
    import docopt_cli.config as config
    import docopt_cli.runs as runs

    def boom(*args, **kwargs):
        raise MemoryError

    monkeypatch.setattr(config, "load_config", boom)
    result = CliRunner().invoke(app, ["validate", str(CONFIGS / "city.yaml")])
    assert result.exit_code == 3
    line = result.stderr.strip()
    assert line.startswith(f"doc-aero: error: out of memory while reading {CONFIGS}")
    assert "memory_limit" not in line
    monkeypatch.undo()
    monkeypatch.setattr(runs, "run_plan", boom)
    result = CliRunner().invoke(app, ["plan", str(CONFIGS / "city.yaml"), "--out",
                                      str(tmp_path / "o")])
    assert result.exit_code == 3
    assert "out of memory while planning the route" in result.stderr
    assert "see planner.memory_limit" in result.stderr
    monkeypatch.setattr(runs, "run_solve", boom)
    result = CliRunner().invoke(app, ["solve", str(CONFIGS / "efanx.yaml"), "--out",
                                      str(tmp_path / "s")])
    assert "out of memory while solving the cruise" in result.stderr
    assert "memory_limit" not in result.stderr


def test_a_sweep_name_is_a_plain_folder_name(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    for name in ("../../../somewhere", "a/b", "..", "/tmp/x", "a\\\\b"):
        path = write_sweep(tmp_path, f"name: '{name}'\nbase: {CONFIGS / 'efanx.yaml'}\n"
                                     "vary:\n  mission.distance: [100000]\n")
        result = CliRunner().invoke(app, ["sweep", str(path), "-w", "0"])
        assert result.exit_code == 2, (name, result.output)
        assert "is not a plain folder name" in result.stderr
    assert not (tmp_path / "outputs").exists() and not (tmp_path.parent / "somewhere").exists()


def test_deeply_nested_cells_are_one_line(tmp_path):
    for depth in (50_000, 100):
        (tmp_path / "cases.csv").write_text("mission.distance\n" + "[" * depth + "]" * depth
                                            + "\n")
        path = write_sweep(tmp_path, f"base: {CONFIGS / 'efanx.yaml'}\ncases: cases.csv\n")
        result = CliRunner().invoke(app, ["sweep", str(path), "-w", "0", "--out",
                                          str(tmp_path / "out")])
        assert result.exit_code == 2, result.output
        assert result.stderr.strip() == ("doc-aero: error: cases: cases.csv line 2, column "
                                         "mission.distance: lists nested too deeply")


def test_a_misspelt_varied_field_is_said_once(tmp_path):
    path = write_sweep(tmp_path, f"base: {CONFIGS / 'efanx.yaml'}\nvary:\n"
                                 "  aircraft.wing_aera: [70, 80, 90]\n"
                                 "  mission.distance: [100000, 200000]\n")
    result = CliRunner().invoke(app, ["sweep", str(path), "-w", "0", "--out",
                                      str(tmp_path / "out")])
    assert result.exit_code == 2
    assert result.stderr.strip().splitlines() == [
        f"doc-aero: error: {path}: aircraft.wing_aera: aircraft has no field 'wing_aera'; "
        "did you mean 'wing_area'?"]
    # Nested fields are checked as deep as the models go; a nested model's own fields pass.
    ok = write_sweep(tmp_path, f"base: {CONFIGS / 'efanx.yaml'}\nvary:\n"
                               "  mission.wind.headwind: [0, 10]\n", name="ok.yaml")
    assert len(load_sweep(ok).cases) == 2
    bad = write_sweep(tmp_path, f"base: {CONFIGS / 'efanx.yaml'}\nvary:\n"
                                "  mission.wind.hedwind: [0, 10]\n", name="bad.yaml")
    with pytest.raises(ConfigError, match=r"mission\.wind has no field 'hedwind'"):
        load_sweep(bad)


def test_the_first_tasks_are_small_so_progress_starts_early():
    from docopt_cli.sweep.run import FIRST_TASK, _ramped

    items = list(range(10_000))
    tasks = _ramped(items, 1024, 2)
    assert [c for t in tasks for c in t] == items  # every case once, in order
    assert [len(t) for t in tasks[:4]] == [FIRST_TASK] * 4
    assert max(len(t) for t in tasks) == 1024
    few = items[:10]
    assert _ramped(few, 8, 2) == [few[:8], few[8:]]  # small tasks: as they were


def test_the_tasks_after_the_first_grow_smoothly_to_their_size():
    from docopt_cli.sweep.run import FIRST_TASK, _ramped

    items = list(range(50_000))
    for slots in (1, 2, 3, 8):
        tasks = _ramped(items, 1024, slots)
        sizes = [len(t) for t in tasks]
        assert [c for t in tasks for c in t] == items
        assert sizes[:2 * slots] == [FIRST_TASK] * (2 * slots)
        # each task at most twice the one before it (the bar's steps grow smoothly), and the
        # full size reached after a few rounds
        assert all(b <= 2 * a for a, b in zip(sizes[:-2], sizes[1:-1]))
        assert sizes.index(1024) <= 2 * slots + 5 * slots


@pytest.mark.parametrize("in_workers", [False, True])
def test_validation_reports_its_progress_before_the_first_case_runs(tmp_path, monkeypatch,
                                                                      in_workers):
    import docopt_cli.sweep.run as run

    if in_workers:  # the large-sweep branch: the cases are validated by the workers
        monkeypatch.setattr(run, "LOCAL_VALIDATION", 2)
    path = write_sweep(tmp_path, f"base: {CONFIGS / 'efanx.yaml'}\nvary:\n"
                                 "  mission.distance: [100 km, 150 km, 200 km, 250 km, 300 km, "
                                 "350 km]\n")
    events: list[tuple] = []
    run_sweep(load_sweep(path), tmp_path / "out", workers=2 if in_workers else 0,
              progress=lambda d, t: events.append(("run", d, t)),
              validating=lambda d, t: events.append(("check", d, t)))
    checks = [e for e in events if e[0] == "check"]
    assert checks[0] == ("check", 0, 6) and checks[-1] == ("check", 6, 6)
    assert [e[1] for e in checks] == sorted(e[1] for e in checks)
    assert events.index(checks[-1]) < events.index(next(e for e in events if e[0] == "run"))
    if in_workers:
        assert len(checks) > 2  # batch by batch, not one jump


def test_the_sweep_bar_on_a_terminal_says_it_is_validating_then_running(tmp_path):
    import pty

    path = write_sweep(tmp_path, f"base: {CONFIGS / 'efanx.yaml'}\nvary:\n"
                                 "  mission.distance: [100 km, 200 km]\n")
    leader, follower = pty.openpty()
    proc = subprocess.Popen([sys.executable, "-m", "docopt_cli", "sweep", str(path), "--out",
                             str(tmp_path / "out"), "--workers", "0"], stdout=follower,
                            stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL)
    os.close(follower)
    chunks = []
    while True:
        try:
            data = os.read(leader, 65536)
        except OSError:
            break
        if not data:
            break
        chunks.append(data)
    assert proc.wait(timeout=120) == 0
    os.close(leader)
    text = b"".join(chunks).decode(errors="replace")
    assert "validating" in text and "sweep" in text
    assert text.index("validating") < text.rindex("cases/s")
