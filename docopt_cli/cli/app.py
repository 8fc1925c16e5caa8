"""The ``doc-aero`` command line: thin commands over validated configs.

Exit codes: 0 success; 2 invalid config or usage; 3 infeasible mission or no path; 1 a bug
(a short message; the traceback only with ``--debug``).
"""

from __future__ import annotations

import sys
from contextlib import contextmanager
from pathlib import Path
from typing import Optional

import typer

from .. import __version__

EXIT_OK, EXIT_BUG, EXIT_INVALID, EXIT_INFEASIBLE = 0, 1, 2, 3

HELP = (
    "Minimum direct-operating-cost cruise for electric and hybrid-electric aircraft.\n\n"
    "Exit codes: 0 success, 2 invalid config or usage, 3 infeasible mission or no path, "
    "1 internal error (a bug; rerun with --debug for the traceback)."
)

app = typer.Typer(add_completion=False, no_args_is_help=True, help=HELP,
                  pretty_exceptions_enable=False, rich_markup_mode=None)


def _version(value: bool):
    if value:
        typer.echo(f"doc-aero {__version__}")
        raise typer.Exit()


@app.callback()
def main(version: bool = typer.Option(False, "--version", callback=_version, is_eager=True,
                                      help="Print the version and exit.")):
    """Minimum-DOC cruise airspeed and paths for electric and hybrid-electric aircraft."""


EXIT_INTERRUPTED, EXIT_TERMINATED = 130, 143


class Terminated(Exception):
    """SIGTERM arrived (raised by the signal handler, so that cleanup runs)."""


class OutputError(Exception):
    """Standard output could not be written (closed pipe, full disk)."""


def _fail(message: str, code: int, warnings=()):
    """The error line (always the first on standard error), then ``warnings`` about the
    config that may explain it, then exit with ``code``."""
    typer.echo(f"doc-aero: error: {message}", err=True)
    _echo_warnings(warnings)
    raise typer.Exit(code)


def _on_sigterm(signum, frame):
    raise Terminated()


#: The innermost step a MemoryError left, ``(what, hint)``, for its message.
_OOM_STEP: list[tuple[str, str]] = []


@contextmanager
def step(what: str, hint: str = ""):
    """Name what the block does (``reading configs/x.yaml``), for an out-of-memory message."""
    try:
        yield
    except MemoryError:
        if not _OOM_STEP:  # the innermost step names it
            _OOM_STEP.append((what, hint))
        raise


def _out_of_memory() -> str:
    what, hint = _OOM_STEP.pop() if _OOM_STEP else ("running", "")
    _OOM_STEP.clear()
    return (f"out of memory while {what}: the problem is too large for this machine"
            + (f" ({hint})" if hint else ""))


def emit(text: str) -> None:
    """Write ``text`` to standard output, turning a closed or full stdout into OutputError."""
    try:
        sys.stdout.write(text)
        sys.stdout.flush()
    except OSError as exc:  # BrokenPipeError (| head), ENOSPC (> /dev/full), EBADF
        _silence_stdout()
        raise OutputError(exc.strerror or type(exc).__name__) from None


def _silence_stdout() -> None:
    """Point stdout at /dev/null so that the interpreter's final flush cannot fail again."""
    import os

    try:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
    except (OSError, ValueError, AttributeError):
        pass


def run_guarded(body, debug: bool):
    """Run a command body, mapping the tool's errors to one-line messages and exit codes."""
    import signal

    from ..config.errors import ConfigError
    from ..geo.memory import MemoryLimitError
    from ..reports.figures import PlotUnavailable
    from ..reports.folder import ReportError

    previous = signal.signal(signal.SIGTERM, _on_sigterm)
    try:
        return body()
    except typer.Exit:
        raise
    except ConfigError as exc:
        for line in exc.problems:
            typer.echo(f"doc-aero: error: {line}", err=True)
        raise typer.Exit(EXIT_INVALID) from None
    except (ReportError, PlotUnavailable) as exc:
        _fail(str(exc), EXIT_INVALID)
    except MemoryLimitError as exc:  # a city too large to read under planner.memory_limit
        _fail(str(exc), EXIT_INFEASIBLE)
    except OutputError as exc:
        _fail(f"cannot write to standard output ({exc})", EXIT_INVALID)
    except KeyboardInterrupt:
        _fail("interrupted", EXIT_INTERRUPTED)
    except Terminated:
        _fail("terminated", EXIT_TERMINATED)
    except MemoryError:
        _fail(_out_of_memory(), EXIT_INFEASIBLE)
    except Exception as exc:  # a bug: say so, briefly
        if debug:
            raise
        _fail(f"internal error ({type(exc).__name__}: {exc}); this is a bug in doc-aero, "
              "rerun with --debug for the traceback", EXIT_BUG)
    finally:
        signal.signal(signal.SIGTERM, previous)


def _echo_warnings(warnings) -> None:
    """Warnings about the config on standard error (where the summary table will not show
    them: a failed run, validate)."""
    for line in warnings:
        typer.echo(f"doc-aero: warning: {line}", err=True)


def _plan(cfg, show: bool, run_plan):
    """``run_plan(cfg)``, on a terminal with a progress bar of the sampling planners, or a
    spinner that says what the exact planner is doing (its first run on a machine compiles
    its kernels, which takes tens of seconds and would look like a hang)."""
    if not show:
        return run_plan(cfg)
    if cfg.planner.algorithm == "visibility":
        from rich.console import Console

        with Console(stderr=True).status("planning the exact route (the first run on this "
                                         "machine compiles the planner: about 30 s)"):
            return run_plan(cfg)
    from rich.progress import Progress

    with Progress(transient=True) as bar:
        task = bar.add_task("planning", total=cfg.planner.samples)
        return run_plan(cfg, progress=lambda done, total: bar.update(task, completed=done))


def _finish(folder, files, summary, json_out, quiet, printer):
    """Render the summary (JSON, a table, or nothing), write the reports as one run, then
    print: everything that can fail runs before anything is written."""
    from ..reports.folder import ReportWriter
    from ..reports.formats import summary_json

    folder = Path(folder)
    if json_out:
        text = summary_json(summary)
    elif quiet:
        text = ""
    else:
        from . import render

        text = render.to_text(getattr(render, printer), summary,
                              [folder / name for name in files])
    with ReportWriter(folder) as writer:
        writer.stage(files)
        writer.commit()
    if text:
        emit(text)


def _default_out(config: Path) -> Path:
    return Path("outputs") / config.stem


ConfigArg = typer.Argument(..., help="Mission config (YAML).", show_default=False)
OutOpt = typer.Option(None, "--out", "-o", help="Report folder [default: outputs/<config>/].")
JsonOpt = typer.Option(False, "--json", help="Print only the summary JSON on stdout.")
QuietOpt = typer.Option(False, "--quiet", "-q", help="Print nothing but errors.")
DebugOpt = typer.Option(False, "--debug", help="Show tracebacks of internal errors.")
PlotOpt = typer.Option(False, "--plot", help="Also write PNG figures (needs matplotlib: "
                                             "pip install 'doc-aero[plot]').")


@app.command()
def solve(config: Path = ConfigArg, out: Optional[Path] = OutOpt, json_out: bool = JsonOpt,
          quiet: bool = QuietOpt, plot: bool = PlotOpt, debug: bool = DebugOpt):
    """Minimum-DOC airspeed profile over a route of given length at constant altitude."""

    def body():
        from ..config import SolveConfig, load_config
        from ..reports.folder import new_run_id
        from ..reports.formats import profile_csv, summary_json
        from ..reports.summary import solve_summary
        from ..runs import run_solve

        if plot:
            from ..reports.figures import pyplot

            pyplot()  # fail early, before any work, when matplotlib is missing
        with step(f"reading {config}"):
            cfg = load_config(config, SolveConfig)
        ensemble = None
        with step("solving the whole flight" if getattr(cfg, "whole", False) else
                  "solving the cruise"):
            if cfg.weather is not None and cfg.weather.members == "all":
                from ..weather.ensemble import ensemble_block, run_members

                rows = run_members(cfg)  # the reports' profile: the first member's
                run, ensemble = rows[0][1], ensemble_block(rows)
            else:
                run = run_solve(cfg)
        solution, problem, unconstrained = run.solution, run.problem, run.unconstrained
        run_id = new_run_id()
        summary = solve_summary(solution, problem, config_path=config, run_id=run_id,
                                still_air=run.still_air, wind_unaware_doc=run.wind_unaware_doc,
                                wind_unaware_note=run.wind_unaware_note,
                                unconstrained=unconstrained,
                                wear_unaware_doc=run.wear_unaware_doc)
        summary["warnings"] = cfg.warnings + summary.get("warnings", [])
        if run.weather is not None:
            summary["weather"] = run.weather
        if ensemble is not None:
            summary["ensemble"] = ensemble
        if not solution.success:
            if json_out:
                emit(summary_json(summary))
            _fail(f"infeasible mission: {solution.message}", EXIT_INFEASIBLE, cfg.warnings)
        folder = out if out is not None else _default_out(config)
        extra = None
        if run.weather is not None:  # lon, lat and the weather met at each sample
            from ..weather.run import profile_columns

            extra = profile_columns(cfg, solution)
        files: dict[str, str | bytes] = {"profile.csv": profile_csv(solution, extra,
                                                                    run_id=run_id),
                                         "summary.json": summary_json(summary)}
        if plot and ensemble is not None:
            from .plots import ensemble_png

            files["ensemble.png"] = ensemble_png(ensemble, f"{problem.aircraft.name}: "
                                                 "the ensemble's spread")
        if plot:
            from .plots import altitude_png, profile_png

            whole = bool(getattr(solution, "phases", ()))
            if getattr(solution, "altitudes", ()):
                files["altitude.png"] = altitude_png(solution, f"{problem.aircraft.name}: "
                                                     "DOC against the cruise altitude",
                                                     ceiling=problem.aircraft.ceiling)
            files["profile.png"] = profile_png(solution, f"{problem.aircraft.name}: "
                                               "minimum-DOC " + ("flight" if whole else
                                                                 "cruise"),
                                               battery=problem.aircraft.battery,
                                               reserve_charge=problem.mission.reserve_charge)
        _finish(folder, files, summary, json_out, quiet, "print_solve_summary")

    run_guarded(body, debug)


@app.command()
def validate(config: Path = ConfigArg, json_out: bool = JsonOpt, quiet: bool = QuietOpt,
             debug: bool = DebugOpt):
    """Validate a config and print it resolved, in SI units (exit 0; 2 when invalid; 3 when
    its city is too large to read under planner.memory_limit)."""

    def body():
        import json

        from ..config import config_model_for, load_config, resolved

        with step(f"reading {config}"):
            model = config_model_for(config)
            cfg = load_config(config, model)
            data = resolved(cfg)
        if not quiet:
            _echo_warnings(cfg.warnings)
        if json_out:
            emit(json.dumps(data, indent=2, allow_nan=False) + "\n")
        elif not quiet:
            import yaml

            emit(f"# {config}: valid {model.__name__} (SI units: m, kg, N, s, C, J, USD)\n"
                 + yaml.safe_dump(data, sort_keys=False).rstrip() + "\n")

    run_guarded(body, debug)


@app.command()
def schema(kind: str = typer.Argument("solve", help="solve, plan or sweep."),
           debug: bool = DebugOpt):
    """Print the JSON Schema (draft 2020-12) of solve, plan or sweep files (for editors)."""

    def body():
        import json

        from ..config.errors import ConfigError
        from ..config.schema import json_schema

        try:
            out = json_schema(kind)
        except ValueError as exc:
            raise ConfigError(f"schema: {exc}") from None
        emit(json.dumps(out, indent=2) + "\n")

    run_guarded(body, debug)


MapOpt = typer.Option(False, "--map", help="Also write map.html: footprints, zones and the "
                                           "route on an offline Leaflet map.")
TilesOpt = typer.Option(None, "--tiles", help="Tile URL template for --map (e.g. "
                                              "https://tile.openstreetmap.org/{z}/{x}/{y}.png); "
                                              "none by default, so the map works offline.")


@app.command()
def plan(config: Path = ConfigArg, out: Optional[Path] = OutOpt, json_out: bool = JsonOpt,
         quiet: bool = QuietOpt, plot: bool = PlotOpt, debug: bool = DebugOpt,
         map_out: bool = MapOpt, tiles: Optional[str] = TilesOpt):
    """Minimum-DOC path through a city (RRT* or exact), then the optimal airspeed along it."""

    def body():
        from ..config import PlanConfig, load_config
        from ..planning.plan import PlanningError
        from ..reports.folder import new_run_id
        from ..reports.formats import (
            lonlat_columns,
            path_csv,
            path_geojson,
            profile_csv,
            route_frame,
            summary_json,
        )
        from ..reports.summary import plan_summary
        from ..runs import run_plan

        if plot:
            from ..reports.figures import pyplot

            pyplot()
        if tiles is not None and not map_out and not quiet:
            _echo_warnings(["--tiles does nothing without --map (no map is written)"])
        with step(f"reading {config}"):
            cfg = load_config(config, PlanConfig)
        show = not (json_out or quiet) and sys.stdout.isatty()
        try:
            with step("planning the route", "see planner.memory_limit"):
                route = _plan(cfg, show, run_plan)
        except PlanningError as exc:
            if json_out:
                emit(summary_json({"success": False, "status": exc.status,
                                   "message": str(exc)}))
            what = "no route" if exc.status == "no_path" else "infeasible mission"
            _fail(f"{what}: {exc}", EXIT_INFEASIBLE, cfg.warnings)
        run_id = new_run_id()
        summary = plan_summary(route, config_path=config, run_id=run_id)
        summary["warnings"] = cfg.warnings + summary.get("warnings", [])
        if cfg.weather is not None:
            from ..weather.run import plan_block

            summary["weather"] = plan_block(cfg)
        if not route.cruise.success:
            if json_out:
                emit(summary_json(summary))
            _fail(f"infeasible mission: {route.cruise.message}", EXIT_INFEASIBLE, cfg.warnings)
        folder = out if out is not None else _default_out(config)
        xy = route.xy
        frame = route_frame(route)
        files: dict[str, str | bytes] = {
            "path.csv": path_csv(route.path.waypoints, run_id=run_id, frame=frame),
            "profile.csv": profile_csv(route.cruise, {"x_m": xy[:, 0], "y_m": xy[:, 1],
                                                      **lonlat_columns(route, xy)},
                                       run_id=run_id),
            "summary.json": summary_json(summary)}
        if frame is not None:
            files["path.geojson"] = path_geojson(route, summary)
        if plot:
            files.update(_plan_figures(route))
        if map_out:
            from .map import map_html

            map_tiles = tiles
            if tiles is not None and frame is None:
                if not quiet:
                    _echo_warnings(["--tiles: this city is in local metres, not longitude "
                                    "and latitude, so the map is drawn without tiles"])
                map_tiles = None
            files["map.html"] = map_html(route, summary, tiles=map_tiles)
        _finish(folder, files, summary, json_out, quiet, "print_plan_summary")

    run_guarded(body, debug)


def _plan_figures(route) -> dict:
    import numpy as np

    from ..units import KILOMETRE
    from .plots import convergence_png, path_png, planner_name, profile_png

    wp = route.path.waypoints
    cum = np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(wp, axis=0).T))])
    ref = route.reference
    optimal = ref.waypoints if ref is not None and ref.success and ref is not route.path else None
    name = route.problem.aircraft.name
    figures = {
        "profile.png": profile_png(route.cruise, f"{name}: minimum-DOC cruise along the path",
                                   cum if len(wp) <= 60 else None,
                                   battery=route.problem.aircraft.battery,
                                   reserve_charge=route.problem.mission.reserve_charge),
        "path.png": path_png(route.city, route.problem.mission.altitude, route.clearance, wp,
                             wp[0], wp[-1], route.path.tree, optimal,
                             f"{planner_name(route.path.planner)}: path of "
                             f"{route.path.length / KILOMETRE:.3f} km"
                             + (f" (exact optimum {ref.optimal_length / KILOMETRE:.3f} km, "
                                "dashed)" if optimal is not None else ""),
                             wind=route.wind),
    }
    if len(route.path.history):
        opt_cost = None if ref is None or not ref.success else \
            ref.optimal_length * route.doc_per_metre
        figures["convergence.png"] = convergence_png(route.path.history, opt_cost,
                                                     samples=route.path.samples,
                                                     title=f"{planner_name(route.path.planner)}: "
                                                           "cost against samples")
    return figures


if __name__ == "__main__":  # pragma: no cover
    from docopt_cli.cli.app import app as registered  # the imported copy, with sweep

    registered()
