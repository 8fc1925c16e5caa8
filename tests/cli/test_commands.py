"""validate, schema, --version, --plot, and every sub-command through a real subprocess."""

from __future__ import annotations

import json
import os
import struct
import subprocess
import sys

import pytest
import yaml
from typer.testing import CliRunner

from docopt_cli.cli import app
from tests.problems import CONFIGS, ROOT

runner = CliRunner()


def png_size(path):
    """Width and height from a PNG's IHDR chunk (checks the signature too)."""
    data = path.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    assert data[12:16] == b"IHDR"
    return struct.unpack(">II", data[16:24])


def test_validate_prints_si(tmp_path):
    result = runner.invoke(app, ["validate", str(CONFIGS / "efanx.yaml")])
    assert result.exit_code == 0
    data = yaml.safe_load(result.stdout)
    assert data["costs"]["time"] == 0.5                      # 1800 USD/h
    assert data["aircraft"]["battery_capacity"] == 1560 * 3.6e6  # 1560 kWh
    assert data["mission"]["distance"] == 450e3
    result = runner.invoke(app, ["validate", str(CONFIGS / "city.yaml"), "--json"])
    assert result.exit_code == 0
    assert json.loads(result.stdout)["city"]["random"]["buildings"] == 500


def test_validate_invalid_exits_2():
    bad = ROOT / "tests" / "data" / "bad" / "wrong_units.yaml"
    result = runner.invoke(app, ["validate", str(bad)])
    assert result.exit_code == 2 and "aircraft.wing_area" in result.stderr


@pytest.mark.parametrize("kind", ["solve", "plan", "sweep"])
def test_schema_is_valid_and_accepts_every_shipped_config(kind):
    """The schema is valid draft 2020-12 (checked by the jsonschema package), accepts every
    shipped config of its kind (sections as file references too) and refuses what
    doc-aero refuses: unknown keys, values out of a field's bounds, a wrong type."""
    jsonschema = pytest.importorskip("jsonschema")
    result = runner.invoke(app, ["schema", kind])
    assert result.exit_code == 0
    schema = json.loads(result.stdout)
    assert schema["$schema"] == "https://json-schema.org/draft/2020-12/schema"
    jsonschema.Draft202012Validator.check_schema(schema)
    text = json.dumps(schema)
    assert '"gt"' not in text and '"le"' not in text  # pydantic's keys, not JSON Schema's
    validator = jsonschema.Draft202012Validator(schema)
    shipped = 0
    for path in sorted(CONFIGS.glob("*.yaml")):
        data = yaml.safe_load(path.read_text())
        is_kind = ("base" in data) if kind == "sweep" else \
            ("base" not in data and ("city" in data) == (kind == "plan"))
        if is_kind:
            shipped += 1
            assert not list(validator.iter_errors(data)), path
    assert shipped >= 2
    if kind == "sweep":
        assert list(validator.iter_errors({"base": "x.yaml", "vary": {}, "typo": 1}))
        return
    data = yaml.safe_load((CONFIGS / ("city.yaml" if kind == "plan" else "efanx.yaml"))
                          .read_text())
    aircraft = yaml.safe_load((CONFIGS / "aircraft" / ("e430.yaml" if kind == "plan"
                                                       else "efanx.yaml")).read_text())
    inline = {**data, "aircraft": aircraft}
    assert not list(validator.iter_errors(inline))
    for bad in ({**aircraft, "wing_area": -1.0}, {**aircraft, "hybridization": 2},
                {**aircraft, "wing_aera": 77.3}, {**aircraft, "cd0": [0.02]}):
        assert list(validator.iter_errors({**data, "aircraft": bad})), bad


def test_plot_files_are_pngs(tmp_path):
    result = runner.invoke(app, ["plan", str(CONFIGS / "city.yaml"), "--plot", "-q", "--out",
                                 str(tmp_path)])
    assert result.exit_code == 0, result.output
    for name in ("profile.png", "path.png", "convergence.png"):
        w, h = png_size(tmp_path / name)
        assert 400 <= w <= 3000 and 300 <= h <= 3000
        assert (tmp_path / name).stat().st_size > 10_000
    result = runner.invoke(app, ["solve", str(CONFIGS / "e430.yaml"), "--plot", "-q", "--out",
                                 str(tmp_path / "s")])
    assert result.exit_code == 0
    png_size(tmp_path / "s" / "profile.png")


def test_plot_without_matplotlib_says_how_to_install(tmp_path):
    # A real subprocess in which importing matplotlib fails.
    code = ("import sys; sys.modules['matplotlib'] = None; from docopt_cli.cli import app; "
            "sys.argv = ['doc-aero', 'solve', sys.argv[1], '--plot', '--out', sys.argv[2]]; app()")
    result = subprocess.run([sys.executable, "-c", code, str(CONFIGS / "e430.yaml"),
                             str(tmp_path / "o")], capture_output=True, text=True, cwd=ROOT)
    assert result.returncode == 2
    assert "pip install 'doc-aero[plot]'" in result.stderr
    assert not (tmp_path / "o").exists()


@pytest.mark.parametrize("args", [
    ["--version"], ["--help"], ["solve", "--help"], ["schema", "plan"],
    ["validate", "configs/e430.yaml"], ["solve", "configs/e430.yaml", "-q", "--out", "{tmp}"],
    ["plan", "configs/city.yaml", "--json", "--out", "{tmp}"],
])
def test_every_subcommand_in_a_subprocess(args, tmp_path):
    args = [a.replace("{tmp}", str(tmp_path)) for a in args]
    result = subprocess.run([sys.executable, "-m", "docopt_cli", *args], capture_output=True,
                            text=True, cwd=ROOT, env=dict(os.environ), timeout=120)
    assert result.returncode == 0, result.stderr
    assert "Traceback" not in result.stderr
    if "--json" in args:
        json.loads(result.stdout)
    if args == ["--version"]:
        # The installed distribution's version (the package metadata, which pyproject.toml
        # takes from docopt_cli/_version.py): one source, the same in both.
        from importlib.metadata import version

        assert result.stdout == f"doc-aero {version('doc-aero')}\n"


def test_installed_console_script_has_every_subpackage(tmp_path):
    # Run the installed `doc-aero` away from the source tree, so that a subpackage missing
    # from the installed distribution (not from the checkout) is caught.
    import shutil

    # The script of the environment running the tests (next to its python), else PATH.
    exe = shutil.which("doc-aero", path=os.path.dirname(sys.executable)) or \
        shutil.which("doc-aero")
    if exe is None:  # never skip: CI installs it, and a skip would hide a packaging bug
        pytest.fail("the console script doc-aero is not installed (neither next to "
                    f"{sys.executable} nor on PATH): install the package with "
                    "pip install '.[test]' (as .ci/run does) and run pytest from that "
                    "environment", pytrace=False)
    cfg = tmp_path / "city.yaml"
    cfg.write_text((CONFIGS / "city.yaml").read_text().replace(
        "aircraft/e430.yaml", str(CONFIGS / "aircraft" / "e430.yaml")))
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    result = subprocess.run([exe, "plan", str(cfg), "--json", "--out", str(tmp_path / "o")],
                            capture_output=True, text=True, cwd=tmp_path, env=env, timeout=120)
    assert result.returncode == 0, result.stderr
    assert json.loads(result.stdout)["planner"] == "rrt_star"


SHIPPED = sorted(p for p in CONFIGS.glob("*.yaml") if not p.name.startswith("sweep-"))


@pytest.mark.parametrize("path", SHIPPED, ids=lambda p: p.stem)
def test_every_shipped_config_validates(path):
    result = runner.invoke(app, ["validate", str(path), "-q"])
    assert result.exit_code == 0, result.stderr
