"""The documentation cannot drift from the code: the generated config reference covers every
field of every model, the hand-written config table names them all too, the API reference
names every public name, the commands shown as runnable run and print what the pages say,
and the README's set-up commands are the ones CI runs.

Runnable blocks are ```console blocks (``$ command`` lines, then what it prints) preceded by
an HTML comment ``<!-- doc-test -->``, optionally with ``exit=N`` (the expected exit code, 0
by default) and ``ignore=REGEX`` (lines whose numbers are not compared: timings). Each runs
in a fresh folder holding copies of ``configs/`` and ``tests/data/``; its exit code must match
and every number it prints must match the page's within 0.1 % (1e-9 absolute for residuals).
"""

from __future__ import annotations

import importlib
import importlib.util
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pydantic
import pytest

from docopt_cli.config import battery as cb
from docopt_cli.config import plan as cp
from docopt_cli.config import solve as cs
from tests.problems import ROOT

DOCS = ROOT / "docs"
README = (ROOT / "README.md").read_text()
#: The hand-written field table of "Writing configs" (the old README section "Configs").
CONFIGS = (DOCS / "configs.md").read_text()
PAGES = [ROOT / "README.md", *sorted(DOCS.glob("*.md"))]


def _load(name: str):
    spec = importlib.util.spec_from_file_location(name, DOCS / "gen" / f"{name}.py")
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


reference = _load("config_reference")
hooks = _load("hooks")
GENERATED = reference.markdown()


# --- the hand-written table of docs/configs.md (moved from tests/test_readme.py) ------------

@pytest.mark.parametrize("model", [cs.AircraftConfig, cs.CostsConfig, cs.SolveMission,
                                   cp.PlanMission, cs.SolverConfig, cp.CityConfig,
                                   cp.PlannerConfig])
def test_every_field_is_documented(model):
    missing = [f for f in model.model_fields if f"`{f}`" not in CONFIGS]
    assert not missing, f"{model.__name__}: docs/configs.md lacks {missing}"


@pytest.mark.parametrize("model", [cp.RandomCityConfig, cp.ObstacleConfig, cb.VoltageRange,
                                   cb.VoltageTable, cb.ResistanceTable, cb.WaveDragConfig,
                                   cb.WoehlerConfig, cb.Capacity])
def test_nested_fields_are_documented(model):
    missing = [f for f in model.model_fields if not re.search(rf"\b{f}\b", CONFIGS)]
    assert not missing, f"{model.__name__}: docs/configs.md lacks {missing}"


# --- the generated config reference ---------------------------------------------------------

def _section(name: str) -> str:
    start = GENERATED.index(f"### {name}\n")
    end = GENERATED.find("\n### ", start + 1)
    return GENERATED[start:end if end != -1 else None]


def test_generated_reference_covers_every_model_of_the_config_modules():
    # Every model defined in the four modules is a section of its own, but the private
    # helpers, MissionBase and FlightMission, whose fields are rows of SolveMission and
    # PlanMission, and MissionConfig, whose fields are rows of SolveConfig and PlanConfig.
    modules = ["docopt_cli.config.solve", "docopt_cli.config.plan", "docopt_cli.config.battery",
               "docopt_cli.sweep.spec"]
    expected = {n for m in modules for n, c in vars(importlib.import_module(m)).items()
                if isinstance(c, type) and issubclass(c, pydantic.BaseModel)
                and c.__module__ == m and not n.startswith("_")
                and n not in ("MissionBase", "FlightMission", "MissionConfig")}
    assert {"SolveConfig", "PlanConfig", "SweepFile", "AircraftConfig", "WoehlerConfig",
            "Range", "Routes"} <= expected
    missing = sorted(n for n in expected if f"### {n}\n" not in GENERATED)
    assert not missing, f"the generated reference lacks {missing}"


@pytest.mark.parametrize("name", sorted(reference.models()))
def test_generated_reference_has_a_row_per_field(name):
    model = reference.models()[name]
    section = _section(name)
    missing = [f for f, info in model.model_fields.items()
               if f"| `{info.alias or f}` |" not in section]
    assert not missing, f"{name}: the generated reference lacks {missing}"


def _row(model: str, field: str) -> list[str]:
    line = next(x for x in _section(model).splitlines() if x.startswith(f"| `{field}` |"))
    return [c.strip() for c in re.split(r"(?<!\\)\|", line)[1:-1]]


def test_generated_rows_give_type_unit_default_and_bounds():
    # Read off the models (config/solve.py): wing_area is a required area > 0; the solver's
    # points default to 301 within [2, 100000]; the altitude lies in [-500 m, 20 km];
    # hybridization is a fraction in [0, 1].
    assert _row("AircraftConfig", "wing_area")[1:4] == ["quantity \\[m^2\\]", "required", "> 0"]
    assert _row("SolverConfig", "points")[1:4] == ["int", "`301`", ">= 2, <= 100000"]
    assert _row("PlanMission", "altitude")[3] == ">= -500, <= 20000"
    # a solve's altitude may also be a list or a choice: its bounds are in its description
    assert "-500 m to 20 km" in _row("SolveMission", "altitude")[4]
    assert _row("AircraftConfig", "hybridization")[3] == ">= 0, <= 1"
    assert "Fraction of thrust produced electrically" in _row("AircraftConfig",
                                                              "hybridization")[4]
    # A nested model is a link to its own section.
    assert "[VoltageTable](#voltagetable)" in _row("AircraftConfig", "battery_voltage")[1]


def test_the_hook_fills_the_reference_page_at_build_time():
    page = (DOCS / "config-reference.md").read_text()
    assert hooks.CONFIG_MARKER in page and "| `wing_area` |" not in page  # nothing pasted
    built = hooks.on_page_markdown(page, page=None, config=None, files=None)
    assert hooks.CONFIG_MARKER not in built and GENERATED in built


# --- the Python API reference ---------------------------------------------------------------

def test_api_reference_documents_every_public_name():
    import docopt_cli

    page = (DOCS / "api.md").read_text()
    assert hooks.API_MARKER in page
    built = hooks.on_page_markdown(page, page=None, config=None, files=None)
    for name in docopt_cli.__all__:
        if name == "__version__":
            continue
        target = f"{docopt_cli._EXPORTS[name]}.{name}"
        assert f"::: {target}\n" in built, name
        module, attr = target.rsplit(".", 1)
        assert getattr(importlib.import_module(module), attr) is getattr(docopt_cli, name)


def test_python_api_example_runs_and_prints_what_it_says():
    page = (DOCS / "api.md").read_text()
    code = page[page.index("```python\n") + 10:page.index("```", page.index("```python\n") + 10)]
    expected = [line[2:] for line in code.splitlines() if line.startswith("# ")]
    result = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True,
                            text=True, timeout=120)
    assert result.returncode == 0, result.stderr
    assert result.stdout.splitlines()[0] == expected[0]
    # The DOC printed is the paper-scenario figure at the printed density (2,509.27 USD, see
    # docs/paper.md "Reproducing the paper"), so the example and the table cannot drift apart.
    assert "2509.27" in expected[0] and "2,509.27 USD" in (DOCS / "paper.md").read_text()


# --- set-up commands: the README's, the getting-started page's and CI's ---------------------

TEST_COMMAND = ("python3 -m venv .venv && . .venv/bin/activate && pip install '.[test,docs]' "
                "&& ruff check . && mypy && mkdocs build --strict && python -m pytest -n auto")


def test_quick_start_commands_match_ci():
    ci = (ROOT / ".ci" / "run").read_text()
    assert TEST_COMMAND in README and TEST_COMMAND in ci
    assert TEST_COMMAND in (DOCS / "getting-started.md").read_text()
    run = "pip install . && doc-aero solve configs/efanx.yaml"
    assert run in README and run in (DOCS / "getting-started.md").read_text()


def test_the_suite_prints_why_each_skipped_test_was_skipped():
    pyproject = (ROOT / "pyproject.toml").read_text()
    addopts = re.search(r"^addopts = (.*)$", pyproject, re.M)
    assert addopts and "-rs" in addopts.group(1).split()


def test_docs_extra_installs_what_the_build_needs():
    pyproject = (ROOT / "pyproject.toml").read_text()
    docs = re.search(r"^docs = \[(.*)\]$", pyproject, re.M)
    assert docs and "mkdocs-material" in docs.group(1) and "mkdocstrings-python" in docs.group(1)


def test_the_site_is_built_offline():
    # No web fonts and no plugin that downloads at build time (social cards, analytics).
    config = (ROOT / "mkdocs.yml").read_text()
    assert re.search(r"^\s*font: false", config, re.M)
    assert "social" not in config and "analytics" not in config


def test_readme_stays_short_and_inside_the_repository():
    assert 150 <= len(README.splitlines()) <= 250
    assert "../shared" not in README


@pytest.mark.parametrize("page", PAGES, ids=lambda p: p.name)
def test_relative_links_point_at_files_that_exist(page):
    text = re.sub(r"```.*?```", "", page.read_text(), flags=re.S)
    for target in re.findall(r"\]\(([^)#\s]+)(?:#[^)]*)?\)", text):
        if re.match(r"[a-z]+:", target):
            continue
        assert (page.parent / target).exists(), f"{page.name}: {target} does not exist"


# --- runnable console blocks ----------------------------------------------------------------

BLOCK = re.compile(r"<!-- doc-test(?P<opts>[^>]*)-->\s*\n```console\n(?P<body>.*?)```", re.S)
NUMBER = re.compile(r"-?\d[\d,]*(?:\.\d+)?(?:e[-+]?\d+)?")


def _blocks():
    out = []
    for page in PAGES:
        text = page.read_text()
        shown = text.count("```console\n")
        found = list(BLOCK.finditer(text))
        # Every console block on a page is tested: none is shown as runnable unchecked.
        assert len(found) == shown, f"{page.name}: a ```console block lacks <!-- doc-test -->"
        for i, match in enumerate(found):
            out.append(pytest.param(match.group("opts"), match.group("body"),
                                    id=f"{page.name}-{i}"))
    return out


def _commands(body: str) -> list[tuple[str, str]]:
    commands: list[tuple[str, list[str]]] = []
    for line in body.splitlines():
        if line.startswith("$ "):
            commands.append((line[2:], []))
        else:
            assert commands, "a console block starts with a $ command"
            commands[-1][1].append(line)
    return [(cmd, "\n".join(lines)) for cmd, lines in commands]


def _numbers(text: str, ignore: str | None) -> list[float]:
    lines = [x for x in text.splitlines() if not (ignore and re.search(ignore, x))]
    return [float(n.replace(",", "")) for n in NUMBER.findall("\n".join(lines))]


@pytest.mark.parametrize(("opts", "body"), _blocks())
def test_console_block_runs_and_prints_what_the_page_says(opts, body, tmp_path):
    exit_code = int(m.group(1)) if (m := re.search(r"exit=(\d+)", opts)) else 0
    ignore = m.group(1).strip() if (m := re.search(r"ignore=(.+)$", opts.strip())) else None
    shutil.copytree(ROOT / "configs", tmp_path / "configs")
    shutil.copytree(ROOT / "tests" / "data", tmp_path / "tests" / "data")
    env = {**os.environ, "COLUMNS": "100", "PYTHONIOENCODING": "utf-8",
           "PATH": f"{Path(sys.executable).parent}{os.pathsep}{os.environ.get('PATH', '')}"}
    env.pop("FORCE_COLOR", None)
    for command, expected in _commands(body):
        result = subprocess.run(["bash", "-c", command], cwd=tmp_path, env=env,
                                stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                                timeout=300)
        assert result.returncode == exit_code, f"{command}: exit {result.returncode}\n" \
            f"{result.stdout}"
        want, got = _numbers(expected, ignore), _numbers(result.stdout, ignore)
        assert len(want) == len(got), f"{command}: printed\n{result.stdout}"
        for a, b in zip(want, got):
            assert abs(a - b) <= max(1e-3 * abs(a), 1e-9), \
                f"{command}: {b} where the page says {a}\n{result.stdout}"


# --- every other command the pages show ------------------------------------------------------

USAGE = re.compile(r"```text\n(doc-aero (\w+) [^`]*?)```", re.S)


def _usages():
    return [pytest.param(m.group(2), m.group(1), id=f"{page.name}-{m.group(2)}")
            for page in PAGES for m in USAGE.finditer(page.read_text())]


@pytest.mark.parametrize(("command", "usage"), _usages())
def test_each_command_page_shows_the_options_the_command_has(command, usage):
    import typer.main

    from docopt_cli.cli import app

    cmd = typer.main.get_command(app).commands[command]  # type: ignore[attr-defined]
    options = {name for p in cmd.params if p.param_type_name == "option" for name in p.opts
               if name.startswith("--") and name != "--help"}
    shown = set(re.findall(r"\[(--[\w-]+)", usage))
    # the page's usage line names every long option of the command, and no other
    assert shown == {o for o in options if not _is_alias(cmd, o)}, (shown, options)


def _is_alias(cmd, name: str) -> bool:
    # "--no-x" of a boolean "--x/--no-x" flag is not shown separately
    return any(name in p.secondary_opts for p in cmd.params if hasattr(p, "secondary_opts"))


INLINE = re.compile(r"`(doc-aero(?: [^`]*)?)`")


def _inline_commands():
    seen: dict[str, str] = {}
    for page in PAGES:
        if page.name in ("changelog.md", "mutation-audit.md"):
            continue  # history: commands of earlier versions, as they were
        text = re.sub(r"```.*?```", "", page.read_text(), flags=re.S)
        for command in INLINE.findall(text):
            # runnable as written: no placeholder (CONFIG, SWEEP.yaml, DIR) and, when it names
            # a config, one that is shipped
            if re.search(r"\b[A-Z]{3,}\b|[\[\n]", command) or command == "doc-aero":
                continue
            words = command.split()
            if len(words) < 2 or (len(words) == 2 and words[1] in ("plan", "solve", "sweep",
                                                                   "validate")):
                continue
            seen.setdefault(command, page.name)
    return [pytest.param(c, id=f"{p}: {c}") for c, p in seen.items()]


def test_the_inline_commands_are_found():
    commands = {p.values[0] for p in _inline_commands()}
    assert "doc-aero plan configs/city.yaml" in commands
    assert "doc-aero schema solve > solve.schema.json" in commands


@pytest.mark.parametrize("command", _inline_commands())
def test_each_command_written_in_a_page_runs_as_written(command, tmp_path):
    shutil.copytree(ROOT / "configs", tmp_path / "configs")
    env = {**os.environ, "PATH": f"{Path(sys.executable).parent}{os.pathsep}"
           f"{os.environ.get('PATH', '')}"}
    result = subprocess.run(["bash", "-c", command], cwd=tmp_path, env=env,
                            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                            timeout=300)
    assert result.returncode == 0, f"{command}: exit {result.returncode}\n{result.stdout}"


def test_the_scripting_example_of_the_solve_page_runs(tmp_path):
    if shutil.which("jq") is None:
        pytest.skip("jq is not installed (the solve page's shell example uses it)")
    text = (DOCS / "solve.md").read_text()
    script = re.search(r"```sh\n(if summary=.*?)```", text, re.S)
    assert script, "the solve page's scripting example"
    shutil.copytree(ROOT / "configs", tmp_path / "configs")
    env = {**os.environ, "PATH": f"{Path(sys.executable).parent}{os.pathsep}"
           f"{os.environ.get('PATH', '')}"}
    result = subprocess.run(["bash", "-c", script.group(1)], cwd=tmp_path, env=env,
                            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                            timeout=300)
    from docopt_cli.config import load_config
    from docopt_cli.runs import run_solve

    ours = run_solve(load_config(ROOT / "configs" / "e430.yaml")).solution
    m = re.fullmatch(r"DOC: (\S+) USD in (\S+) s\n", result.stdout)
    assert m, result.stdout
    assert float(m.group(1)) == pytest.approx(ours.doc_usd, rel=1e-9)
    assert float(m.group(2)) == pytest.approx(ours.flight_time, rel=1e-9)
