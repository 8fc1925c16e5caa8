"""Gaps the fifth audit's companion helper left uncovered (docs/mutation-audit.md, "Round three,
fifth audit"): what a whole flight reports about wind, against docs/solve.md's rule that the
still-air comparison is made in wind only."""

from __future__ import annotations

import yaml

from docopt_cli.config import SolveConfig, load_config
from docopt_cli.runs import run_solve
from tests.problems import CONFIGS


def test_a_whole_flight_in_still_air_has_no_still_air_comparison(monkeypatch, tmp_path):
    """In still air the whole flight is its own still-air flight: no second flight is solved
    (the comparison and the wind-unaware note are for a flight in wind), and the report has
    none of them; in a headwind both are there, the still-air flight cheaper."""
    import docopt_cli.flight as flight

    calls = []
    real = flight.fly
    monkeypatch.setattr(flight, "fly", lambda *a, **k: calls.append(1) or real(*a, **k))
    cfg = load_config(CONFIGS / "e430-whole.yaml", SolveConfig)
    run = run_solve(cfg)
    assert run.solution.success and len(calls) == 1
    assert run.still_air is None and run.wind_unaware_note is None
    data = yaml.safe_load((CONFIGS / "e430-whole.yaml").read_text())
    data["mission"]["wind"] = {"speed": "5 m/s", "direction": "0 deg"}
    data["mission"]["course"] = "0 deg"  # a headwind of 5 m/s
    data["aircraft"] = str(CONFIGS / data["aircraft"]) if isinstance(data["aircraft"], str) \
        else data["aircraft"]
    (tmp_path / "w.yaml").write_text(yaml.safe_dump(data))
    calls.clear()
    run = run_solve(load_config(tmp_path / "w.yaml", SolveConfig))
    assert run.solution.success and len(calls) == 2
    assert run.still_air is not None and run.still_air.doc_usd < run.solution.doc_usd
    assert run.wind_unaware_note

