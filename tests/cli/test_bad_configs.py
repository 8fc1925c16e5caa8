"""The corpus of bad configs (tests/data/bad/): each file's first line says the exit code and
the fragments the one-line message must contain (``# expect: CODE | fragment | ...``). The
real CLI runs on each; no traceback, no reports; ``doc-aero validate`` refuses each invalid
one (exit 2) with the same message. Plus fuzzing of the loader: it raises nothing but the
tool's own ConfigError."""

from __future__ import annotations

from pathlib import Path

import pytest
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from typer.testing import CliRunner

from docopt_cli.cli import app
from docopt_cli.config import ConfigError, PlanConfig, SolveConfig, load_config

BAD = Path(__file__).parent.parent / "data" / "bad"
FILES = sorted(BAD.glob("*.yaml"))
runner = CliRunner()


def test_corpus_is_large_enough():
    assert len(FILES) >= 50
    assert sum(_expected(p)[0] == 2 for p in FILES) >= 30


def _expected(path):
    header = path.read_text().splitlines()[0]
    assert header.startswith("# expect: ")
    code, *fragments = header[len("# expect: "):].split(" | ")
    assert fragments, header
    return int(code), fragments


def _check_error(result, code, fragments):
    assert result.exit_code == code, (result.stdout, result.stderr)
    for fragment in fragments:
        assert fragment in result.stderr, (fragment, result.stderr)
    assert "Traceback" not in result.output and "Traceback" not in result.stderr
    assert result.stderr.startswith("doc-aero: error: ")


@pytest.mark.parametrize("path", FILES, ids=lambda p: p.stem)
def test_bad_config(path, tmp_path):
    code, fragments = _expected(path)
    command = "plan" if path.stem.startswith("plan_") else "solve"
    out = tmp_path / "out"
    result = runner.invoke(app, [command, str(path), "--out", str(out)])
    _check_error(result, code, fragments)
    assert not out.exists() or not any(out.iterdir())
    if code == 2:
        # What the command refuses as invalid, `doc-aero validate` refuses with the same words.
        checked = runner.invoke(app, ["validate", str(path)])
        _check_error(checked, code, fragments)
        assert checked.stderr == result.stderr


def test_oversized_file_is_rejected(tmp_path):
    big = tmp_path / "big.yaml"
    big.write_text("a: [" + ",".join(["1"] * 600_000) + "]\n")
    with pytest.raises(ConfigError, match="configs are limited to"):
        load_config(big)


scalars = st.one_of(st.none(), st.booleans(), st.integers(), st.floats(allow_nan=True),
                    st.text(max_size=30))
keys = st.one_of(st.sampled_from(["aircraft", "costs", "mission", "solver", "city", "planner",
                                  "wing_area", "cd0", "time", "distance", "start", "obstacles",
                                  "random", "x"]), st.text(max_size=10))
documents = st.recursive(scalars, lambda inner: st.one_of(
    st.lists(inner, max_size=4), st.dictionaries(keys, inner, max_size=6)), max_leaves=30)


@settings(max_examples=150, deadline=None,
          suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(documents, st.sampled_from([SolveConfig, PlanConfig]))
def test_loader_fuzz_mappings(tmp_path, doc, model):
    path = tmp_path / "fuzz.yaml"
    path.write_text(yaml.safe_dump(doc))
    try:
        load_config(path, model)
    except ConfigError as exc:
        assert exc.problems and all(isinstance(p, str) and p for p in exc.problems)


@settings(max_examples=150, deadline=None,
          suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(st.text(max_size=200))
def test_loader_fuzz_text(tmp_path, text):
    path = tmp_path / "fuzz.yaml"
    path.write_text(text, encoding="utf-8")
    try:
        load_config(path)
    except ConfigError as exc:
        assert exc.problems


def test_an_unknown_key_that_looks_like_a_union_tag_is_named(tmp_path):
    """A key such as "{" (the fuzzer found it) is the user's, not a tag of a discriminated
    union to drop from the path: it is named like any unknown key (was an IndexError)."""
    from docopt_cli.config import ConfigError, SolveConfig, load_config

    path = tmp_path / "c.yaml"
    path.write_text("'{': null\n")
    with pytest.raises(ConfigError) as info:
        load_config(path, SolveConfig)
    assert "{: unknown key; valid keys: aircraft, mission, costs, solver, weather" in \
        info.value.problems
