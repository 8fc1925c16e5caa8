"""The third audit of round three (docs/mutation-audit.md, "Round three, third audit"): the
sweep's message for invalid cases, at most ten shown (docs/sweep.md), the rest counted."""

from __future__ import annotations

import pytest
from typer.testing import CliRunner

from docopt_cli.cli import app
from tests.sweep.common import CONFIGS, write_sweep

# --- mutant 45: "... and N more" only when there are more ----------------------------------------

@pytest.mark.parametrize("invalid", [10, 11])
def test_ten_invalid_cases_are_all_shown_and_an_eleventh_is_counted(tmp_path, invalid):
    distances = ", ".join(f'"-{k + 1} km"' for k in range(invalid))
    path = write_sweep(tmp_path, f"base: {CONFIGS / 'efanx.yaml'}\n"
                                 f"vary:\n  mission.distance: [{distances}]\n")
    result = CliRunner().invoke(app, ["sweep", str(path), "--out", str(tmp_path / "out"),
                                      "-w", "0"])
    assert result.exit_code == 2
    lines = result.stderr.strip().splitlines()
    cases = [line for line in lines if "mission.distance: Input should be greater" in line]
    assert len(cases) == 10  # docs/sweep.md: "at most ten cases shown"
    more = [line for line in lines if "more invalid cases" in line]
    if invalid == 10:
        assert more == []
    else:
        assert len(more) == 1 and "and 1 more invalid cases of 11" in more[0]


def test_solve_tasks_are_a_quarter_of_a_workers_share_as_the_docs_say():
    # mutant 44 (the task size rounded down): docs/sweeps.md's rule, ceil(cases / (4 x
    # workers)) solve cases a task, at most 1,024; 9 cases on one worker make three tasks of 3
    import math

    from docopt_cli.sweep.run import task_size

    for cases in range(1, 300):
        for workers in (1, 2, 3, 8):
            want = max(1, min(1024, math.ceil(cases / (4 * workers))))
            assert task_size(cases, workers, "solve") == want, (cases, workers)
    assert task_size(9, 1, "solve") == 3
    assert task_size(10**6, 2, "solve") == 1024
