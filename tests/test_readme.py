"""The README's config reference cannot drift from the models, and its commands exist."""

from __future__ import annotations

import re

import pytest

from docopt_cli.config import battery as cb
from docopt_cli.config import plan as cp
from docopt_cli.config import solve as cs
from tests.problems import ROOT

README = (ROOT / "README.md").read_text()
REFERENCE = README[README.index("## Configs"):README.index("## Reproducing the paper")]


@pytest.mark.parametrize("model", [cs.AircraftConfig, cs.CostsConfig, cs.SolveMission,
                                   cp.PlanMission, cs.SolverConfig, cp.CityConfig,
                                   cp.PlannerConfig])
def test_every_field_is_documented(model):
    missing = [f for f in model.model_fields if f"`{f}`" not in REFERENCE]
    assert not missing, f"{model.__name__}: README config reference lacks {missing}"


@pytest.mark.parametrize("model", [cp.RandomCityConfig, cp.ObstacleConfig, cb.VoltageRange,
                                   cb.VoltageTable, cb.ResistanceTable, cb.WaveDragConfig,
                                   cb.WoehlerConfig, cb.Capacity])
def test_nested_fields_are_documented(model):
    missing = [f for f in model.model_fields if not re.search(rf"\b{f}\b", REFERENCE)]
    assert not missing, f"{model.__name__}: README config reference lacks {missing}"


def test_quick_start_commands_match_ci():
    ci = (ROOT / ".ci" / "run").read_text()
    test_cmd = ("python3 -m venv .venv && . .venv/bin/activate && pip install '.[test]' && "
                "ruff check . && mypy && python -m pytest")
    assert test_cmd in README and test_cmd in ci
    assert "pip install . && doc-aero solve configs/efanx.yaml" in README


def test_python_api_example_runs_and_prints_what_it_says():
    import subprocess
    import sys

    section = README[README.index("### Python API"):]
    code = section[section.index("```python\n") + 10:section.index("```", section.index(
        "```python\n") + 10)]
    expected = [line[2:] for line in code.splitlines() if line.startswith("# ")]
    result = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True,
                            text=True, timeout=120)
    assert result.returncode == 0, result.stderr
    assert result.stdout.splitlines()[0] == expected[0]
    # The DOC printed is the paper-scenario figure at the printed density (2,509.27 USD, see
    # "Reproducing the paper"), so the example and the table cannot drift apart.
    assert "2509.27" in expected[0] and "2,509.27 USD" in README
