"""Sweeps under faults: resume takes only rows this sweep wrote and nobody edited, over the
same file contents; one sweep at a time in a folder."""

from __future__ import annotations

import json

from typer.testing import CliRunner

from docopt_cli.cli import app
from docopt_cli.sweep import load_sweep, run_sweep
from docopt_cli.sweep.checkpoint import CHECKPOINT_NAME, FolderLock

from .common import CONFIGS, write_sweep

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
    ghost["r"]["case"] = 99  # a case this sweep does not have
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
