"""Sweeps: many solve or plan runs from one base config, on local worker processes or a Dask
cluster, checkpointed and resumable, into one table of results.

``spec`` reads the sweep file and expands its cases, ``cases`` turns a case into a validated
config, ``worker`` runs a task of cases (plain cruises through the batched solver of
:mod:`docopt_cli.cruise.batch`), ``execute`` drives an executor with retries, ``checkpoint``
appends finished rows, ``table`` writes the results, ``run`` ties them together and ``plots``
draws the figures::

    from docopt_cli.sweep import load_sweep, run_sweep
    result = run_sweep(load_sweep("configs/sweep-hybridization.yaml"), "outputs/hyb")
    print(result.counts)
"""

from __future__ import annotations

from .run import SweepResult, default_folder, run_sweep
from .spec import Case, Sweep, load_sweep

__all__ = ["Case", "Sweep", "SweepResult", "default_folder", "load_sweep", "run_sweep"]
