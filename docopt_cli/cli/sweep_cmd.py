"""``doc-aero sweep``: many solve or plan runs from one sweep file, into one table.

Only typer is imported here at module level, so that ``doc-aero --help`` stays fast.
"""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Any, Optional

import typer

from .app import EXIT_BUG, Terminated, _fail, emit, run_guarded, step

SweepArg = typer.Argument(..., help="Sweep file (YAML): base, vary, zip, cases, routes.",
                          show_default=False)
SweepOutOpt = typer.Option(None, "--out", "-o", help="Results folder [default: "
                                                     "outputs/<sweep name>/].")
WorkersOpt = typer.Option(None, "--workers", "-w", min=0, help="Local worker processes "
                          "[default: one per core; 0: in this process].")
SchedulerOpt = typer.Option(None, "--scheduler", help="Dask scheduler address "
                            "(tcp://host:8786) or scheduler file, instead of local workers "
                            "(pip install 'doc-aero[dask]').")
ResumeOpt = typer.Option(False, "--resume", help="Run only the cases missing from the "
                         "folder's checkpoint (refused when the inputs changed).")
SkipOpt = typer.Option(False, "--skip-invalid", help="Record invalid cases as rows instead "
                       "of stopping.")
JsonOpt = typer.Option(False, "--json", help="Print only sweep.json on stdout.")
QuietOpt = typer.Option(False, "--quiet", "-q", help="Print nothing but errors.")
PlotOpt = typer.Option(False, "--plot", help="Also write figures (needs matplotlib: pip install "
                                             "'doc-aero[plot]').")
DebugOpt = typer.Option(False, "--debug", help="Show tracebacks of internal errors.")
TaskOpt = typer.Option(None, "--cases-per-task", min=1, max=100_000,
                       help="Cases in each task [default: from the number of cases].")


def sweep(config: Path = SweepArg, out: Optional[Path] = SweepOutOpt,
          workers: Optional[int] = WorkersOpt, scheduler: Optional[str] = SchedulerOpt,
          resume: bool = ResumeOpt, skip_invalid: bool = SkipOpt,
          cases_per_task: Optional[int] = TaskOpt, json_out: bool = JsonOpt,
          quiet: bool = QuietOpt, plot: bool = PlotOpt, debug: bool = DebugOpt):
    """Run many cases of a solve or plan config (a trade study, a vertiport network) into
    results.csv: exit 0 when every case ran, infeasible ones included."""

    def body():
        from ..sweep import default_folder, load_sweep, run_sweep

        if plot:
            from ..reports.figures import pyplot

            pyplot()  # fail early when matplotlib is missing
        with step(f"reading {config}"):
            spec = load_sweep(config)
        folder = out if out is not None else default_folder(spec)
        kwargs: dict[str, Any] = dict(workers=workers, scheduler=scheduler, resume=resume,
                                      skip_invalid=skip_invalid,
                                      cases_per_task=cases_per_task, plot=plot)
        try:
            with step("running the sweep", "fewer --workers or --cases-per-task, or see "
                      "planner.memory_limit for plan cases"):
                if not (json_out or quiet) and sys.stdout.isatty():
                    result = _with_progress(run_sweep, spec, folder, kwargs)
                else:
                    result = run_sweep(spec, folder, **kwargs)
        except (KeyboardInterrupt, Terminated) as exc:
            kept, total, where = getattr(exc, "sweep_kept", (0, len(spec.cases), folder))
            if kept:
                typer.echo(f"doc-aero: {kept} of {total} cases are in the checkpoint in {where}: "
                           "rerun with --resume to run only the others", err=True)
            else:
                typer.echo("doc-aero: stopped before any case finished: nothing to resume",
                           err=True)
            raise
        if json_out:
            from ..reports.formats import summary_json

            emit(summary_json(result.summary))
        elif not quiet:
            emit(_render(result))
        errors = result.counts.get("error", 0)
        if errors:
            _fail(f"{errors} of {len(result.rows)} cases failed with an internal error (rows "
                  f"with exit_class error in {result.folder / 'results.csv'}); this is a bug "
                  "in doc-aero", EXIT_BUG)

    run_guarded(body, debug)


def _with_progress(run, spec, folder, kwargs):
    import time

    from rich.progress import (
        BarColumn,
        MofNCompleteColumn,
        Progress,
        TextColumn,
        TimeRemainingColumn,
    )

    started = [time.perf_counter()]
    first: list[int] = []
    # No refresh thread (auto_refresh=False): the local pool forks its workers, and a fork
    # must not copy a thread that may hold the console's lock. The bar redraws as tasks end.
    with Progress(TextColumn("{task.description}"), BarColumn(), MofNCompleteColumn(),
                  TextColumn("{task.fields[rate]}"), TimeRemainingColumn(),
                  transient=True, auto_refresh=False) as bar:
        task = bar.add_task("validating", total=len(spec.cases), rate="")

        def validating(done, total):
            bar.update(task, completed=done, total=total, rate="cases checked")
            bar.refresh()

        def progress(done, total):
            if not first:
                # The run starts: a fresh bar (its speed and ETA from the run's cases only;
                # cases from the checkpoint do not count in the rate).
                first.append(done)
                started[0] = time.perf_counter()
                bar.reset(task, total=total, completed=done, description="sweep", rate="")
            elapsed = time.perf_counter() - started[0]
            rate = (done - first[0]) / elapsed if elapsed > 0 else 0.0
            bar.update(task, completed=done, total=total, rate=f"{rate:,.0f} cases/s")
            bar.refresh()

        bar.refresh()
        return run(spec, folder, progress=progress, validating=validating, **kwargs)


def _render(result) -> str:
    import io

    from rich.console import Console
    from rich.markup import escape
    from rich.table import Table

    s = result.summary
    buf = io.StringIO()
    tty = sys.stdout.isatty()
    console = Console(file=buf, force_terminal=tty, no_color=not tty, width=100)
    table = Table(title=f"Sweep: {escape(str(s['name']))} ({s['kind']})", title_justify="left",
                  header_style="bold")
    table.add_column("quantity")
    table.add_column("value", justify="right")
    counts = s["counts"]
    table.add_row("cases", f"{s['cases']:,}")
    for name in ("ok", "infeasible", "invalid", "error"):
        if counts.get(name) or name in ("ok", "infeasible"):
            style = {"infeasible": "yellow", "invalid": "yellow", "error": "red"}.get(name, "")
            table.add_row(f"  {name}", f"[{style}]{counts[name]:,}[/]" if style else
                          f"{counts[name]:,}")
    if s["from_checkpoint"]:
        table.add_row("from the checkpoint", f"{s['from_checkpoint']:,}")
    table.add_row("run now", f"{s['ran']:,}")
    table.add_row("wall time", f"{s['wall_time_s']:,.2f} s")
    if s["throughput_cases_per_s"]:
        table.add_row("throughput", f"{s['throughput_cases_per_s']:,.0f} cases/s")
    where = escape(str(s["scheduler"])) if s["scheduler"] else f"{s['workers']} local"
    table.add_row("workers", where)
    console.print(table)
    for path in result.files:
        console.print(f"wrote {escape(str(path))}")
    return buf.getvalue()
