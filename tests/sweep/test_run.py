"""Sweeps end to end: every row equals the single run of its case, through local processes and
a Dask cluster; invalid cases; routes between vertiports; workers that fail."""

from __future__ import annotations

import csv
import json

import pytest
from typer.testing import CliRunner

from docopt_cli.cli import app
from docopt_cli.sweep import load_sweep, run_sweep
from docopt_cli.sweep.execute import MAX_ATTEMPTS, run_tasks

from .common import CONFIGS, assert_row_matches, single_run, write_sweep

SMALL = f"""
base: {CONFIGS / 'efanx.yaml'}
vary:
  aircraft.hybridization: [0, 0.25, 1]
  mission.distance: ["60 km", "450 km", "700 km"]
  costs.time: ["900 USD/h", "1800 USD/h"]
"""


def read_csv(path):
    with open(path, newline="") as fh:
        return list(csv.reader(fh))


@pytest.fixture(scope="module")
def small(tmp_path_factory):
    """The small sweep through two local worker processes, and each case's single run."""
    folder = tmp_path_factory.mktemp("small")
    sweep = load_sweep(write_sweep(folder, SMALL))
    result = run_sweep(sweep, folder / "local", workers=2, cases_per_task=4)
    singles = [single_run(sweep, case, folder) for case in sweep.cases]
    return sweep, result, singles, folder


def test_local_rows_equal_single_solves(small):
    _, result, singles, _ = small
    assert len(result.rows) == 18
    classes = {row["exit_class"] for row in result.rows}
    assert classes == {"ok", "infeasible"}  # all-electric over 450 km runs the battery flat
    for row, single in zip(result.rows, singles):
        assert_row_matches(row, single)
        assert row["exit_class"] == ("ok" if single["success"] else "infeasible")
    assert result.summary["counts"]["ok"] + result.summary["counts"]["infeasible"] == 18


def test_inputs_in_si_and_case_ids(small):
    _, result, _, _ = small
    row = result.rows[2]  # the last field varies fastest
    assert row["input.mission.distance"] == 450e3
    assert row["input.costs.time"] == pytest.approx(0.25)  # 900 USD/h
    ids = [r["case_id"] for r in result.rows]
    assert len(set(ids)) == len(ids) and all(len(i) == 16 for i in ids)


def test_results_do_not_depend_on_workers_or_batching(small, tmp_path):
    sweep, result, _, _ = small
    other = run_sweep(sweep, tmp_path / "one", workers=0, cases_per_task=1)
    assert (tmp_path / "one" / "results.csv").read_bytes() == \
        (result.folder / "results.csv").read_bytes()
    assert other.rows == result.rows


def test_dask_local_cluster_gives_the_same_rows(small, tmp_path):
    distributed = pytest.importorskip("distributed")
    sweep, result, _, _ = small
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=False,
                                  dashboard_address=None) as cluster:
        dask_result = run_sweep(sweep, tmp_path / "dask", scheduler=cluster.scheduler_address,
                                cases_per_task=3)
    assert dask_result.summary["scheduler"] == cluster.scheduler_address
    assert (tmp_path / "dask" / "results.csv").read_bytes() == \
        (result.folder / "results.csv").read_bytes()


def test_outputs(small):
    _, result, _, _ = small
    folder = result.folder
    summary = json.loads((folder / "sweep.json").read_text())
    assert summary["cases"] == 18 and summary["ran"] == 18 and summary["from_checkpoint"] == 0
    assert len(summary["inputs_hash"]) == 64 and len(summary["base_hash"]) == 64
    rows = read_csv(folder / "results.csv")
    header = rows[0]
    assert header[:5] == ["case", "case_id", "input.aircraft.hybridization",
                          "input.mission.distance", "input.costs.time"]
    assert "solver.status" in header and "exit_class" in header and len(rows) == 19
    pq = pytest.importorskip("pyarrow.parquet")
    table = pq.read_table(folder / "results.parquet")
    assert table.num_rows == 18 and table.column_names == header


def test_cli_json_and_exit_zero_with_infeasible_cases(small, tmp_path):
    sweep, _, _, _ = small
    out = tmp_path / "cli"
    result = CliRunner().invoke(app, ["sweep", str(sweep.path), "--out", str(out), "--json",
                                      "--workers", "0"])
    assert result.exit_code == 0, result.output
    summary = json.loads(result.stdout)
    assert summary["counts"]["infeasible"] > 0 and summary["cases"] == 18


INVALID = f"""
base: {CONFIGS / 'efanx.yaml'}
vary:
  aircraft.hybridization: [0.25, 1.5]
  mission.distance: ["100 km", "-5 km"]
"""


def test_invalid_case_exits_2_naming_case_and_field(tmp_path):
    path = write_sweep(tmp_path, INVALID)
    out = tmp_path / "out"
    result = CliRunner().invoke(app, ["sweep", str(path), "--out", str(out), "-w", "0"])
    assert result.exit_code == 2
    lines = result.stderr.strip().splitlines()
    assert lines[0] == ("doc-aero: error: case 1 (aircraft.hybridization=0.25, "
                        "mission.distance=-5 km): mission.distance: Input should be greater "
                        "than 0")
    assert any(line.startswith("doc-aero: error: case 2 (aircraft.hybridization=1.5, "
                               "mission.distance=100 km): aircraft.hybridization:")
               for line in lines)
    assert "Traceback" not in result.output
    assert not out.exists()  # nothing ran, nothing written


def test_skip_invalid_records_rows(tmp_path):
    path = write_sweep(tmp_path, INVALID)
    out = tmp_path / "out"
    result = CliRunner().invoke(app, ["sweep", str(path), "--out", str(out), "-w", "0",
                                      "--skip-invalid", "--json"])
    assert result.exit_code == 0, result.output
    assert json.loads(result.stdout)["counts"] == {"ok": 1, "infeasible": 0, "invalid": 3,
                                                  "error": 0}
    rows = {int(r["case"]): r for r in csv.DictReader(open(out / "results.csv"))}
    assert rows[0]["exit_class"] == "ok"
    assert rows[3]["exit_class"] == "invalid" and rows[3]["case_id"] == ""
    assert "mission.distance: Input should be greater than 0" in rows[3]["message"]


CITY = """
aircraft: {path}/aircraft/e430.yaml
costs: {{time: 1.8 USD/h, electricity: 0.06 USD/kWh, fuel: 0}}
mission:
  start: [0, 0]
  goal: [1, 1]
  altitude: 300 m
  air_density: 1.2 kg/m^3
  initial_weight: 4600 N
  initial_charge: 360000 C
  gravity: 9.8
city:
  obstacles:
    - {{x: 1000, y: 1000, radius: 300, height: 400}}
    - {{x: 2500, y: 400, radius: 200, height: 400}}
planner: {{algorithm: visibility}}
"""


def test_routes_all_ordered_pairs_on_a_tiny_city(tmp_path):
    (tmp_path / "city.yaml").write_text(CITY.format(path=CONFIGS))
    (tmp_path / "ports.csv").write_text("name,x,y\nA,0,0\nB,2000,2000\nC,3500,0\n")
    path = write_sweep(tmp_path, "base: city.yaml\nroutes: {points: ports.csv, pairs: all}\n")
    sweep = load_sweep(path)
    result = run_sweep(sweep, tmp_path / "out", workers=0, plot=True)
    assert [(r["origin"], r["destination"]) for r in result.rows] == [
        ("A", "B"), ("A", "C"), ("B", "A"), ("B", "C"), ("C", "A"), ("C", "B")]
    for case, row in zip(sweep.cases, result.rows):
        assert row["exit_class"] == "ok"
        assert_row_matches(row, single_run(sweep, case, tmp_path))
    ab = result.rows[0]
    ba = result.rows[2]
    # A to B passes the disk at (1000, 1000) of radius 300: longer than the straight line,
    # the same length both ways.
    assert ab["path_length_m"] > ab["straight_line_m"] == pytest.approx(2000 * 2 ** 0.5)
    assert ab["path_length_m"] == pytest.approx(ba["path_length_m"], rel=1e-9)
    assert (tmp_path / "out" / "doc-matrix.png").read_bytes()[:4] == b"\x89PNG"


def test_routes_from_a_pairs_file(tmp_path):
    (tmp_path / "city.yaml").write_text(CITY.format(path=CONFIGS))
    (tmp_path / "ports.csv").write_text("name,x,y\nA,0,0\nB,2 km,2 km\n")
    (tmp_path / "pairs.csv").write_text("origin,destination\nB,A\n")
    sweep = load_sweep(write_sweep(tmp_path, "base: city.yaml\nroutes: {points: ports.csv, "
                                   "pairs: pairs.csv}\nvary:\n  planner.algorithm: "
                                   "[visibility, rrt_star]\n"))
    assert [(c.origin, c.destination, c.values["planner.algorithm"]) for c in sweep.cases] == \
        [("B", "A", "visibility"), ("B", "A", "rrt_star")]
    assert sweep.cases[0].values["mission.start"] == [2000.0, 2000.0]


class FlakyPool:
    """A pool whose executor fails each task's first submission, and always fails tasks that
    hold the case numbered 5."""

    slots = 2

    def __init__(self):
        from concurrent.futures import ThreadPoolExecutor

        self.executor = ThreadPoolExecutor(2)
        self.seen = set()

    def renew(self):
        pass


def test_failed_tasks_are_retried_and_a_bad_case_fails_alone():
    pool = FlakyPool()

    def task(ctx, cases):
        if 5 in cases:
            raise RuntimeError("worker died")
        key = tuple(cases)
        if key not in pool.seen:
            pool.seen.add(key)
            raise RuntimeError("lost")
        return [c * 10 for c in cases]

    done, failed = {}, []
    run_tasks(pool, task, None, [[0, 1, 2], [3, 4, 5], [6]],
              lambda t, result: done.update(zip(t, result)),
              lambda t, exc: failed.append((t, str(exc))))
    pool.executor.shutdown()
    assert done == {0: 0, 1: 10, 2: 20, 3: 30, 4: 40, 6: 60}
    assert failed == [([5], "worker died")]
    assert MAX_ATTEMPTS == 3


def test_registering_sweep_keeps_help_light():
    import subprocess
    import sys

    code = ("import sys, docopt_cli.cli.app; "
            "print(sorted(m for m in ('numpy', 'pydantic', 'docopt_cli.sweep') "
            "if m in sys.modules))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True).stdout
    assert out.strip() == "[]"


def test_a_case_whose_city_is_over_the_memory_limit_is_an_infeasible_row(tmp_path):
    # planner.memory_limit bounds the reading of the city (issue 25): a case whose files would
    # need more is a row of its own (infeasible, status memory_limit, the one-line message),
    # not a crash of the task nor an invalid case; the next case reads the city.
    pytest.importorskip("shapely")
    import sys

    sys.path.insert(0, str(CONFIGS.parent / "bench"))
    try:
        from bench_city_memory import write_config, write_geojson
    finally:
        sys.path.remove(str(CONFIGS.parent / "bench"))
    write_geojson(tmp_path / "city.geojson", 1000)
    write_config(tmp_path, {"buildings": "city.geojson"}, None, buildings=1000)
    sweep = load_sweep(write_sweep(tmp_path, "base: city.yaml\nvary:\n  planner.memory_limit: "
                                   "[\"12 MB\", \"200 MB\"]\n"))
    result = run_sweep(sweep, tmp_path / "out", workers=0)
    refused, read = result.rows
    assert refused["exit_class"] == "infeasible" and refused["status"] == "memory_limit"
    assert refused["message"].startswith("city: reading and merging its files would need")
    assert "more than planner.memory_limit (12 MB)" in refused["message"]
    assert read["exit_class"] == "ok", read.get("message")
