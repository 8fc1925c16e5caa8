"""What a worker runs: a task is a list of cases, validated, solved (plain cruises batched) or
planned, and returned as rows. Nothing here writes files; every function is picklable by
reference, for a local process pool and a Dask cluster alike."""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from ..geo.memory import MemoryLimitError
from .cases import CaseInvalid, case_id, case_inputs, validate_case
from .spec import Case, files_of

#: Summary fields that describe a run, not a case: they are not columns of the table.
RUN_FIELDS = ("tool", "run_id", "config")
#: Exit classes of a case.
OK, INFEASIBLE, INVALID, ERROR = "ok", "infeasible", "invalid", "error"


@dataclass(frozen=True)
class Context:
    """What every task of a sweep shares: the kind of config, the base's data and the folders
    its files are relative to, the digests of the files the cases read (by path), and the
    sweep's inputs hash (the key of the checkpoint rows' hashes)."""

    kind: str
    base: dict
    base_dirs: dict
    files: dict = field(default_factory=dict)
    routes: bool = False
    inputs_hash: str = ""

    def file_hash(self, case: Case) -> str:
        """The digests of the files ``case`` reads, joined (part of its id)."""
        return "".join(self.files.get(path, "") for _, path in
                       files_of(self.base, self.base_dirs, case.values))

    def __post_init__(self):
        # Paths once, not per case.
        object.__setattr__(self, "base_dirs", {n: Path(d) for n, d in self.base_dirs.items()})


def flatten(summary: dict, prefix: str = "") -> dict[str, Any]:
    """Nested fields with dotted names (``solver.status``), lists as JSON text."""
    out: dict[str, Any] = {}
    for key, value in summary.items():
        if not prefix and key in RUN_FIELDS:
            continue
        name = f"{prefix}{key}"
        if isinstance(value, dict):
            out.update(flatten(value, name + "."))
        elif isinstance(value, (list, tuple)):
            out[name] = json.dumps(value, allow_nan=False)
        else:
            out[name] = value
    return out


def _head(ctx: Context, case: Case, cid, inputs) -> dict[str, Any]:
    row: dict[str, Any] = {"case": case.index, "case_id": cid}
    if ctx.routes:
        row["origin"], row["destination"] = case.origin, case.destination
    row.update(inputs)
    return row


def _raw_inputs(case: Case) -> dict[str, Any]:
    out = {}
    for path, value in case.values.items():
        if case.origin is not None and path in ("mission.start", "mission.goal"):
            continue
        out[f"input.{path}"] = json.dumps(value) if isinstance(value, (list, dict)) else value
    return out


def invalid_row(ctx: Context, case: Case, problems: list[str]) -> dict[str, Any]:
    """The row of a case that does not validate (with ``--skip-invalid``)."""
    row = _head(ctx, case, None, _raw_inputs(case))
    row.update({"exit_class": INVALID, "success": False, "status": "invalid",
                "message": "; ".join(problems)})
    return row


def validate_cases(ctx: Context, cases: list[Case]) -> list[tuple[int, list[str] | None]]:
    """``(case index, problems or None)`` for each case."""
    out: list[tuple[int, list[str] | None]] = []
    for case in cases:
        try:
            validate_case(ctx.kind, ctx.base, ctx.base_dirs, case)
            out.append((case.index, None))
        except CaseInvalid as exc:
            out.append((case.index, exc.problems))
        except MemoryLimitError:  # valid, but its city is too large: the run's row says so
            out.append((case.index, None))
    return out


def error_row(ctx, case, cid, inputs, exc: BaseException) -> dict[str, Any]:
    """The row of a case that failed with an internal error (a bug, or a worker that died)."""
    row = _head(ctx, case, cid, inputs)
    row.update({"exit_class": ERROR, "success": False, "status": "error",
                "message": f"internal error ({type(exc).__name__}: {exc}); this is a bug in "
                           "doc-aero"})
    return row


def run_task(ctx: Context, cases: list[Case]) -> tuple[bytes, dict]:
    """:func:`run_cases`, with the rows encoded as checkpoint lines (so that the process that
    writes the checkpoint does not encode them)."""
    from .checkpoint import encode_rows

    rows, stats = run_cases(ctx, cases)
    return encode_rows(rows, ctx.inputs_hash), stats


def run_cases(ctx: Context, cases: list[Case]) -> tuple[list[dict[str, Any]], dict]:
    """Solve or plan every case of a task; returns its rows (in the order of ``cases``) and
    counts of how the solves were done. A case that fails is a row with its class; the others
    go on."""
    rows: dict[int, dict[str, Any]] = {}
    stats: dict[str, int] = {}
    ready = []
    for case in cases:
        try:
            cfg = validate_case(ctx.kind, ctx.base, ctx.base_dirs, case)
        except CaseInvalid as exc:
            rows[case.index] = invalid_row(ctx, case, exc.problems)
            continue
        except MemoryLimitError as exc:
            row = _head(ctx, case, None, _raw_inputs(case))
            row.update({"exit_class": INFEASIBLE, "success": False, "status": exc.status,
                        "message": str(exc)})
            rows[case.index] = row
            continue
        try:
            ready.append((case, cfg, case_id(cfg, ctx.file_hash(case)),
                          case_inputs(cfg, case)))
        except Exception as exc:  # a bug: a row, not a crash of the task
            rows[case.index] = error_row(ctx, case, None, {}, exc)
    if ctx.kind == "plan":
        for item in ready:
            rows[item[0].index] = _plan_row(ctx, *item)
    else:
        rows.update(_solve_rows(ctx, ready, stats))
    return [rows[c.index] for c in cases], stats


def _plan_row(ctx, case, cfg, cid, inputs) -> dict[str, Any]:
    from ..planning.plan import PlanningError
    from ..reports.summary import plan_summary
    from ..runs import run_plan

    row = _head(ctx, case, cid, inputs)
    try:
        route = run_plan(cfg)
    except PlanningError as exc:
        row.update({"exit_class": INFEASIBLE, "success": False, "status": exc.status,
                    "message": str(exc)})
        return row
    except Exception as exc:
        return error_row(ctx, case, cid, inputs, exc)
    summary = plan_summary(route)
    row["exit_class"] = OK if route.cruise.success else INFEASIBLE
    row.update(flatten(summary))
    return row


def _solve_rows(ctx, ready, stats) -> dict[int, dict[str, Any]]:
    from ..cruise.batch import batchable, solve_batch
    from ..reports.summary import solve_summary
    from ..runs import run_solve, solver_options

    results: dict[int, tuple] = {}
    groups: dict[tuple, list] = {}
    problems = {}
    whole = 0
    for item in ready:
        cfg = item[1]
        try:
            problem = cfg.problem()
            # weather: the wind and air are found by run_solve's fixed point, not in problem()
            plain = not cfg.constrained and getattr(cfg, "weather", None) is None and \
                batchable(problem)
        except Exception:  # the scalar path reports it
            plain = False
        if plain:
            problems[item[0].index] = problem
            options = solver_options(cfg)
            groups.setdefault(tuple(sorted(options.items())), []).append(item)
        else:  # limits, reserves, wind: run_solve (and the optima it compares with)
            groups.setdefault(("scalar",), []).append(item)
            if getattr(cfg.mission, "profile", None) == "whole":
                whole += 1
    if whole > 1:  # the compiled phase search: loaded once a worker process, same results
        from ..flight.vertical import load_phase_kernel

        load_phase_kernel()
    for key, items in groups.items():
        if key != ("scalar",):
            try:
                batch = [problems[item[0].index] for item in items]
                solutions = solve_batch(batch, **dict(key), stats=stats)
                for item, problem, sol in zip(items, batch, solutions):
                    results[item[0].index] = (problem, sol, {})
                continue
            except Exception:  # a bug in the batch: each case on its own, failing alone
                pass
        for item in items:
            try:
                run = run_solve(item[1])
                results[item[0].index] = (run.problem, run.solution, _extras(run))
                stats["scalar"] = stats.get("scalar", 0) + 1
            except Exception as exc:
                results[item[0].index] = (None, exc, None)
    rows = {}
    for case, _, cid, inputs in ready:
        problem, sol, extras = results[case.index]
        if problem is None:
            rows[case.index] = error_row(ctx, case, cid, inputs, sol)
            continue
        try:
            summary = solve_summary(sol, problem, **extras)
        except Exception as exc:
            rows[case.index] = error_row(ctx, case, cid, inputs, exc)
            continue
        row = _head(ctx, case, cid, inputs)
        row["exit_class"] = OK if sol.success else INFEASIBLE
        row.update(flatten(summary))
        rows[case.index] = row
    return rows


def _extras(run) -> dict[str, Any]:
    """The keyword arguments of ``solve_summary`` that ``doc-aero solve`` takes from the run
    besides the solution (the unconstrained optimum; in wind, the still-air comparisons)."""
    names = ("unconstrained", "still_air", "wind_unaware_doc", "wind_unaware_note",
             "wear_unaware_doc")
    return {n: getattr(run, n) for n in names if hasattr(run, n)}
