"""Plan configs: where an obstacles file is looked for, and its errors at validation time."""

from __future__ import annotations

import pytest

from docopt_cli.config import ConfigError, PlanConfig, load_config
from tests.problems import CONFIGS

HEAD = (f"aircraft: {CONFIGS / 'aircraft' / 'e430.yaml'}\n"
        "costs: {time: 1.8 USD/h, electricity: 0.06 USD/kWh, fuel: 0}\n"
        "mission: {start: [0, 0], goal: [1000, 0], altitude: 300 m, initial_weight: 4600 N,"
        " initial_charge: 360000 C}\n")
REAL = "x,y,radius,height\n500,0,100,400\n"
DECOY = "x,y,radius,height\n7,7,1,1\n3,3,1,1\n"


def _cylinders(cfg):
    city = cfg.city.to_core()
    return [tuple(map(float, row)) for row in zip(city.x, city.y, city.radius, city.height)]


def test_obstacles_file_named_in_a_city_section_file_is_relative_to_that_file(tmp_path,
                                                                               monkeypatch):
    # main.yaml names city: sections/city.yaml, which names obstacles_file: obs.csv; the file
    # is sections/obs.csv. Decoys of the same name next to main.yaml and in the working folder
    # catch a lookup relative to either.
    (tmp_path / "sections").mkdir()
    (tmp_path / "sections" / "city.yaml").write_text("obstacles_file: obs.csv\n")
    (tmp_path / "sections" / "obs.csv").write_text(REAL)
    (tmp_path / "obs.csv").write_text(DECOY)
    cwd = tmp_path / "elsewhere"
    cwd.mkdir()
    (cwd / "obs.csv").write_text(DECOY)
    monkeypatch.chdir(cwd)
    (tmp_path / "main.yaml").write_text(HEAD + "city: sections/city.yaml\n")
    cfg = load_config(tmp_path / "main.yaml", PlanConfig)
    assert _cylinders(cfg) == [(500.0, 0.0, 100.0, 400.0)]


def test_obstacles_file_inline_is_relative_to_the_config(tmp_path, monkeypatch):
    (tmp_path / "cfg").mkdir()
    (tmp_path / "cfg" / "obs.csv").write_text(REAL)
    (tmp_path / "cfg" / "main.yaml").write_text(HEAD + "city: {obstacles_file: obs.csv}\n")
    (tmp_path / "obs.csv").write_text(DECOY)
    monkeypatch.chdir(tmp_path)
    cfg = load_config("cfg/main.yaml", PlanConfig)
    assert _cylinders(cfg) == [(500.0, 0.0, 100.0, 400.0)]


def test_obstacles_file_missing_from_the_section_folder_names_the_field(tmp_path):
    # Next to main.yaml only: not where a section file's reference points.
    (tmp_path / "sections").mkdir()
    (tmp_path / "sections" / "city.yaml").write_text("obstacles_file: obs.csv\n")
    (tmp_path / "obs.csv").write_text(REAL)
    (tmp_path / "main.yaml").write_text(HEAD + "city: sections/city.yaml\n")
    with pytest.raises(ConfigError) as info:
        load_config(tmp_path / "main.yaml", PlanConfig)
    [problem] = info.value.problems
    assert problem.startswith(f"city.obstacles_file: {tmp_path / 'sections' / 'obs.csv'}")


@pytest.mark.parametrize("text, fragment", [
    ("x,y,radius,height\n500,0,100,400\n1,2,abc,4\n", "radius"),
    ("x,y,radius,height\n500,0,0,400\n", "radius"),
    ("x,y,radius,height\n500,0,10,-1\n", "height"),
    ("x,y,height\n1,2,3\n", "radius"),
    (b"x,y,radius,height\n\xff,0,1,1\n", "UTF-8"),
], ids=["not_a_number", "zero_radius", "negative_height", "missing_column", "not_utf8"])
def test_bad_obstacles_file_is_a_config_error(tmp_path, text, fragment):
    path = tmp_path / "obs.csv"
    path.write_bytes(text if isinstance(text, bytes) else text.encode())
    (tmp_path / "main.yaml").write_text(HEAD + "city: {obstacles_file: obs.csv}\n")
    with pytest.raises(ConfigError) as info:
        load_config(tmp_path / "main.yaml", PlanConfig)
    [problem] = info.value.problems
    assert problem.startswith(f"city.obstacles_file: {path}") and fragment in problem, problem
