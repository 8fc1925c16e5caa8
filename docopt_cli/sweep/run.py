"""Running a sweep: validate every case, run the missing ones in tasks through an executor,
checkpoint the rows as tasks finish, then write the table and ``sweep.json`` as one run."""

from __future__ import annotations

import math
import time
from concurrent.futures import Executor, Future
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from ..config.errors import ConfigError
from .cases import si_base
from .checkpoint import CHECKPOINT_NAME, Checkpoint, FolderLock, decode_rows, encode_rows
from .execute import MAX_ATTEMPTS, Pool, check_workers, run_tasks, scheduler_address
from .spec import Sweep
from .table import columns, to_csv, to_parquet
from .worker import (
    ERROR,
    INFEASIBLE,
    INVALID,
    OK,
    Context,
    error_row,
    invalid_row,
    run_task,
    validate_cases,
)

#: Files a sweep writes (and removes when an earlier run wrote them and this one does not).
SWEEP_FILES = ("results.csv", "results.parquet", "sweep.json", "sweep.png", "doc-matrix.png")
#: Largest number of cases a solve task holds.
MAX_SOLVE_TASK = 1024
#: Cases validated in the parent below this count (else in the workers).
LOCAL_VALIDATION = 5000
#: Validation tasks per worker slot for large sweeps (enough for the progress to move).
VALIDATION_TASKS = 16
#: Lines of invalid cases shown before the rest are counted.
MAX_PROBLEMS_SHOWN = 10


@dataclass
class SweepResult:
    """A finished sweep: its rows (by case), ``sweep.json`` and the files written."""

    sweep: Sweep
    folder: Path
    rows: list[dict[str, Any]]
    summary: dict[str, Any]
    files: list[Path]

    @property
    def counts(self) -> dict[str, int]:
        """Cases by exit class."""
        return self.summary["counts"]


class InlineExecutor(Executor):
    """Runs each task in this process when it is submitted (``workers=0``: debugging and
    small sweeps)."""

    def submit(self, fn, /, *args, **kwargs):
        future: Future = Future()
        try:
            future.set_result(fn(*args, **kwargs))
        except BaseException as exc:
            future.set_exception(exc)
        return future


class _InlinePool(Pool):
    def __init__(self):
        self.scheduler = None
        self.client = None
        self.slots = 1
        self.executor = InlineExecutor()

    def renew(self) -> None:
        pass


def default_folder(sweep: Sweep) -> Path:
    """``outputs/<sweep name>/``."""
    return Path("outputs") / sweep.name


def task_size(cases: int, slots: int, kind: str, requested: int | None = None) -> int:
    """Cases per task: large enough that the overhead per case is small against a solve,
    small enough that every worker gets several tasks."""
    if requested:
        return requested
    if kind == "plan":
        return max(1, min(8, math.ceil(cases / (8 * slots))))
    return max(1, min(MAX_SOLVE_TASK, math.ceil(cases / (4 * slots))))


def _chunks(items: list, size: int) -> list[list]:
    return [items[i:i + size] for i in range(0, len(items), size)]


#: Cases in each of the first tasks of a sweep (one per worker slot, twice over), so that the
#: progress bar and its ETA start within a second or so instead of after a whole large task.
FIRST_TASK = 32


def _ramped(items: list, size: int, slots: int) -> list[list]:
    """:func:`_chunks` whose first ``2 * slots`` tasks hold at most :data:`FIRST_TASK` cases,
    the tasks after them twice as many each round of ``slots`` tasks up to ``size`` (the
    progress bar moves from the first seconds, in steps that grow smoothly; the results do
    not depend on the tasks)."""
    small = min(size, FIRST_TASK)
    if small >= size:
        return _chunks(items, size)
    tasks: list[list] = []
    at, n, rounds = 0, small, 0
    while at < len(items):
        take = size if n >= size else n
        tasks.append(items[at:at + take])
        at += take
        if len(tasks) % slots == 0:
            rounds += 1
            if rounds >= 2:
                n = min(size, 2 * n)
    return tasks


def run_sweep(sweep: Sweep, out=None, *, workers: int | None = None,
              scheduler: str | None = None, resume: bool = False, skip_invalid: bool = False,
              cases_per_task: int | None = None, plot: bool = False,
              progress=None, validating=None) -> SweepResult:
    """Run a loaded sweep and write its results.

    Parameters
    ----------
    sweep : Sweep
        From :func:`~docopt_cli.sweep.load_sweep`.
    out : path, optional
        Folder of the results (default ``outputs/<sweep name>/``).
    workers : int, optional
        Local worker processes (default one per core; 0 runs every task in this process).
    scheduler : str, optional
        Address or scheduler file of a Dask cluster, instead of local processes.
    resume : bool
        Run only the cases missing from the folder's checkpoint.
    skip_invalid : bool
        Record invalid cases as rows instead of stopping.
    cases_per_task : int, optional
        Cases in each task (default from the number of cases and workers).
    plot : bool
        Also write the figures (needs matplotlib).
    progress : callable, optional
        ``progress(cases_done, cases)``, called in this process.
    validating : callable, optional
        ``validating(cases_checked, cases)`` while the cases are validated, before the first
        is run (called in this process: at the start and as each batch of cases is checked).

    Raises
    ------
    ConfigError
        For an invalid case (without ``skip_invalid``), a checkpoint of other inputs, an
        unreachable scheduler; nothing is run or written then.
    """
    from ..checks import boolean, instance, integer

    instance(sweep, "sweep", Sweep)
    check_workers(workers)
    if scheduler is not None:
        scheduler_address(scheduler)
    for flag in ("resume", "skip_invalid", "plot"):
        boolean(locals()[flag], flag)
    if cases_per_task is not None:
        integer(cases_per_task, "cases_per_task", ge=1, le=100_000)
    start = time.perf_counter()
    cpu_start = _cpu_times()
    folder = Path(out) if out is not None else default_folder(sweep)
    inputs_hash = sweep.inputs_hash
    ctx = Context(kind=sweep.kind, base=si_base(sweep.kind, sweep.base_data, sweep.base_dirs),
                  base_dirs=sweep.base_dirs, files=dict(sweep.digests.get("files", {})),
                  routes=sweep.spec.routes is not None, inputs_hash=inputs_hash)
    done: dict[int, dict[str, Any]] = {}
    checkpoint = None
    # The folder's lock from before the checkpoint is read or started (a fresh sweep
    # validates its cases first, and creates nothing when one is invalid).
    lock: FolderLock | None = None
    dropped = 0
    if resume:
        if folder.is_dir():
            lock = FolderLock(folder, str(sweep.path))
        try:
            checkpoint, done, dropped = Checkpoint.resume(folder, inputs_hash,
                                                          len(sweep.cases))
        except BaseException:
            if lock is not None:
                lock.release()
            raise
    from_checkpoint = len(done)
    remaining = [c for c in sweep.cases if c.index not in done]
    stats: dict[str, int] = {}
    pool: Pool | None = None
    size = cases_per_task or sweep.spec.cases_per_task
    failed = True
    finished = [from_checkpoint]  # cases with a row, for the progress
    try:
        if remaining:
            pool = _InlinePool() if workers == 0 and scheduler is None else \
                Pool(workers, scheduler)
        problems: dict[int, list[str]] = {}
        if remaining:
            assert pool is not None
            problems = _validate(pool, ctx, remaining, validating)
        if problems and not skip_invalid:
            lines = [line for i in sorted(problems)[:MAX_PROBLEMS_SHOWN] for line in problems[i]]
            if len(problems) > MAX_PROBLEMS_SHOWN:
                lines.append(f"... and {len(problems) - MAX_PROBLEMS_SHOWN} more invalid cases "
                             f"of {len(sweep.cases)} (--skip-invalid records them as rows)")
            raise ConfigError(lines)
        if checkpoint is None:
            lock = FolderLock(folder, str(sweep.path))
            checkpoint = Checkpoint.start(folder, inputs_hash, len(sweep.cases))
        cp = checkpoint
        skipped = encode_rows([invalid_row(ctx, c, problems[c.index])
                               for c in remaining if c.index in problems], inputs_hash)
        cp.append_lines(skipped)
        skipped_rows = decode_rows(skipped)
        done.update((row["case"], row) for row in skipped_rows)
        todo = [c for c in remaining if c.index not in problems]
        total = len(sweep.cases)
        if progress is not None:
            progress(len(done), total)

        finished[0] = len(done)
        chunks: list[bytes] = []

        def on_done(task, result):
            lines, task_stats = result
            cp.append_lines(lines)
            chunks.append(lines)  # decoded at the end, as rows from the checkpoint are
            finished[0] += len(task)
            for key, n in task_stats.items():
                stats[key] = stats.get(key, 0) + n
            if progress is not None:
                progress(finished[0], total)

        def on_failed(task, exc):
            why = RuntimeError(f"the worker running this case failed {MAX_ATTEMPTS} times: "
                               f"{type(exc).__name__}: {exc}")
            on_done(task, (encode_rows([error_row(ctx, case, None, {}, why)
                                        for case in task], inputs_hash), {}))

        if todo:
            assert pool is not None
            per_task = task_size(len(todo), pool.slots, sweep.kind, size)
            run_tasks(pool, run_task, ctx, _ramped(todo, per_task, pool.slots), on_done,
                      on_failed)
        for row in decode_rows(b"".join(chunks)):
            done[row["case"]] = row
        failed = False
    except BaseException as exc:  # for the message of Ctrl-C or SIGTERM: what was kept
        exc.sweep_kept = (checkpoint.rows_on_disk() if checkpoint is not None else 0,  # type: ignore
                          len(sweep.cases), folder)
        raise
    finally:
        if pool is not None:
            pool.close(cancel=failed)
        if checkpoint is not None:
            checkpoint.close()
        if failed and lock is not None:
            lock.release()
    try:
        return _finish(sweep, folder, done, inputs_hash, start, cpu_start, from_checkpoint,
                       dropped, pool, stats, remaining, size, plot)
    finally:
        if lock is not None:
            lock.release()


def _finish(sweep, folder, done, inputs_hash, start, cpu_start, from_checkpoint, dropped,
            pool, stats, remaining, size, plot) -> SweepResult:
    """The table and ``sweep.json`` of a sweep whose every case has a row."""
    rows = [done[c.index] for c in sweep.cases]
    wall = time.perf_counter() - start
    cpu_end = _cpu_times()
    ran = len(remaining)
    summary = _summary(sweep, rows, inputs_hash, wall, ran, from_checkpoint, pool, stats,
                       task_size(max(len(remaining), 1), pool.slots if pool else 1, sweep.kind,
                                 size))
    summary["checkpoint_rows_dropped"] = dropped
    local = pool is None or pool.client is None
    summary["cpu_time_s"] = {"sweep": cpu_end[0] - cpu_start[0],
                             "workers": cpu_end[1] - cpu_start[1] if local else None}
    files = write_results(folder, sweep, rows, summary, plot)
    return SweepResult(sweep, folder, rows, summary, files)


def _cpu_times() -> tuple[float, float]:
    """CPU seconds of this process and of its finished child processes (the local workers,
    once the pool has stopped)."""
    try:
        import resource
    except ImportError:  # not on Unix
        return time.process_time(), 0.0
    me = resource.getrusage(resource.RUSAGE_SELF)
    children = resource.getrusage(resource.RUSAGE_CHILDREN)
    return me.ru_utime + me.ru_stime, children.ru_utime + children.ru_stime


def _validate(pool: Pool, ctx: Context, cases, validating=None) -> dict[int, list[str]]:
    """Problems of the invalid cases, by case (in the workers for large sweeps), reporting
    ``validating(checked, cases)`` as batches are checked."""
    problems: dict[int, list[str]] = {}
    total = len(cases)
    if validating is not None:
        validating(0, total)
    if total <= LOCAL_VALIDATION or pool.slots == 1:
        results = []
        size = max(LOCAL_VALIDATION // 10, 1)
        for batch in _chunks(cases, size):
            results.extend(validate_cases(ctx, batch))
            if validating is not None:
                validating(len(results), total)
    else:
        results = []

        def on_done(task, result):
            results.extend(result)
            if validating is not None:
                validating(len(results), total)

        def on_failed(task, exc):
            raise exc

        size = math.ceil(total / (VALIDATION_TASKS * pool.slots))
        run_tasks(pool, validate_cases, ctx, _chunks(cases, size), on_done, on_failed)
    for index, lines in results:
        if lines:
            problems[index] = lines
    return problems


def _summary(sweep, rows, inputs_hash, wall, ran, from_checkpoint, pool, stats, per_task):
    from .. import __version__
    from ..reports.folder import new_run_id

    counts = {OK: 0, INFEASIBLE: 0, INVALID: 0, ERROR: 0}
    statuses: dict[str, int] = {}
    for row in rows:
        counts[row["exit_class"]] += 1
        status = str(row.get("status"))
        statuses[status] = statuses.get(status, 0) + 1
    return {
        "tool": f"doc-aero {__version__}",
        "run_id": new_run_id(),
        "sweep": str(sweep.path),
        "name": sweep.name,
        "kind": sweep.kind,
        "base": str(sweep.base_path),
        "base_hash": sweep.base_hash,
        "inputs_hash": inputs_hash,
        "varied": sweep.varied,
        "cases": len(rows),
        "counts": counts,
        "statuses": dict(sorted(statuses.items())),
        "from_checkpoint": from_checkpoint,
        "ran": ran,
        "wall_time_s": wall,
        "throughput_cases_per_s": ran / wall if wall > 0 else None,
        "workers": pool.slots if pool is not None else 0,
        "scheduler": pool.scheduler if pool is not None else None,
        "cases_per_task": per_task,
        "solves": {"batched": stats.get("batched", 0), "scalar": stats.get("scalar", 0)},
    }


def write_results(folder: Path, sweep: Sweep, rows, summary, plot: bool) -> list[Path]:
    """Write ``results.csv`` (and ``.parquet``), ``sweep.json`` and the figures as one run:
    all rendered first, then renamed into place together."""
    from ..reports.folder import ReportWriter
    from ..reports.formats import summary_json

    names = columns(rows)
    summary["columns"] = names
    files: dict[str, str | bytes] = {"results.csv": to_csv(rows, names)}
    parquet = to_parquet(rows, names)
    if parquet is not None:
        files["results.parquet"] = parquet
    if plot:
        from .plots import figures

        files.update(figures(sweep, rows))
    files["sweep.json"] = summary_json(_jsonable(summary))
    with ReportWriter(folder) as writer:
        writer.stage(files)
        written = writer.commit()
    for name in SWEEP_FILES:  # an earlier run's files that this one did not write
        if name not in files:
            (folder / name).unlink(missing_ok=True)
    return written


def _jsonable(summary):
    from ..reports.formats import json_safe

    return json_safe(summary)


__all__ = ["CHECKPOINT_NAME", "SweepResult", "default_folder", "run_sweep", "write_results"]
