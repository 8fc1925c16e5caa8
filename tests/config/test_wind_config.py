"""mission.wind, mission.course and mission.wind_file: the wind components that reach the core,
by plane geometry written in the test, and bad wind files as one-line errors (exit 2)."""

from __future__ import annotations

import csv
import io
import math

import numpy as np
import pytest
from typer.testing import CliRunner

from docopt_cli.cli import app
from docopt_cli.config import ConfigError, SolveConfig, load_config
from docopt_cli.model import Wind
from tests.reference_wind import KNOT, wind_components

runner = CliRunner()

# The E430 of configs/e430.yaml (paper Tables III-IV), inline so that the file stands alone.
CONFIG = """\
aircraft: {{name: E430, wing_area: 11.37 m^2, cd0: 0.035, cd2: 0.009, battery_voltage: 133.2 V,
           battery_capacity: 13.32 kWh, electrical_efficiency: 0.7, hybridization: 1}}
costs: {{time: 1.8 USD/h, electricity: 0.06 USD/kWh, fuel: 0 USD/kWh}}
mission:
  distance: 10.73 km
  altitude: 300 m
  air_density: 1.2 kg/m^3
  initial_weight: 4600 N
  initial_charge: 360000 C
  gravity: 9.8
{wind}
"""


def write(tmp_path, wind, files=None):
    for name, text in (files or {}).items():
        (tmp_path / name).write_text(text)
    path = tmp_path / "c.yaml"
    path.write_text(CONFIG.format(wind=wind))
    return path


def core_wind(tmp_path, wind, files=None) -> Wind:
    return load_config(write(tmp_path, wind, files), SolveConfig).problem().mission.wind


def at(wind, x):
    return np.array(wind.at(x))


def test_headwind_and_crosswind_components(tmp_path):
    wind = core_wind(tmp_path, '  wind: {headwind: "20 kn", crosswind: "5 kn"}')
    # 1 kn = 1852 m / 3600 s: 20 kn = 10.289 m/s, 5 kn = 2.572 m/s, the same everywhere.
    for x in (0.0, 5e3, 1e6):
        np.testing.assert_allclose(at(wind, x), [20 * KNOT, 5 * KNOT], rtol=1e-12)
    tail = core_wind(tmp_path, "  wind: {headwind: -12 m/s}")  # crosswind optional
    assert tuple(at(tail, 0.0)) == (-12.0, 0.0)


def test_a_wind_from_270_on_course_90_is_a_pure_tailwind(tmp_path):
    # From the west, flying east: 30 kn = 15.433 m/s behind the aircraft, nothing across.
    wind = core_wind(tmp_path, '  course: "90 deg"\n  wind: {speed: "30 kn", direction: '
                               '"270 deg"}')
    head, cross = wind.at(0.0)
    assert head == pytest.approx(-15.4333333, abs=1e-6)
    assert head == pytest.approx(-30 * KNOT, rel=1e-12)
    assert cross == pytest.approx(0.0, abs=1e-12)


def test_a_wind_from_north_on_course_90_blows_from_the_left(tmp_path):
    # Flying east, north is on the aircraft's left: a wind from 0 deg blows from the track's
    # left to its right, a positive crosswind by the convention; no headwind. Plain numbers
    # are degrees.
    wind = core_wind(tmp_path, "  course: 90\n  wind: {speed: 20 kn, direction: 0}")
    head, cross = wind.at(0.0)
    assert head == pytest.approx(0.0, abs=1e-12)
    assert cross == pytest.approx(+20 * KNOT, rel=1e-12)
    # ... and from the south it blows from the right: negative.
    wind = core_wind(tmp_path, "  course: 90\n  wind: {speed: 20 kn, direction: 180 deg}")
    assert wind.at(0.0)[1] == pytest.approx(-20 * KNOT, rel=1e-12)


def test_speed_and_direction_match_plane_geometry_for_every_course():
    # tests/reference_wind.py: headwind = speed cos(direction - course), crosswind =
    # -speed sin(direction - course), from the angles alone.
    for course in np.radians(np.arange(0, 360, 45.0)):
        for direction in np.radians(np.arange(0, 360, 15.0)):
            wind = Wind.from_speed_direction([0.0], 17.0, direction, course)
            np.testing.assert_allclose(at(wind, 0.0), wind_components(17.0, direction, course),
                                       rtol=1e-12, atol=1e-12)


def test_speed_and_direction_without_course_is_exit_2_naming_the_course(tmp_path):
    path = write(tmp_path, "  wind: {speed: 30 kn, direction: 270 deg}")
    result = runner.invoke(app, ["solve", str(path), "-q", "--out", str(tmp_path / "out")])
    assert result.exit_code == 2
    assert "mission.course" in result.stderr and "Traceback" not in result.output
    # The same for a wind file by speed and direction.
    path = write(tmp_path, "  wind_file: w.csv",
                 {"w.csv": "distance_m,speed_kn,direction_deg\n0,20,350\n4000,20,10\n"})
    result = runner.invoke(app, ["validate", str(path)])
    assert result.exit_code == 2 and "mission.course" in result.stderr


def test_wind_file_by_components_in_km_and_knots(tmp_path):
    wind = core_wind(tmp_path, "  wind_file: w.csv",
                     {"w.csv": "distance_km,headwind_kn,crosswind_mps\n1,10,2\n3,-6,-4\n5,4,0\n"})
    np.testing.assert_allclose(wind.distance, [1000.0, 3000.0, 5000.0], rtol=1e-12)
    # Linear between rows: at 2 km half-way from 10 to -6 kn, and from 2 to -4 m/s.
    np.testing.assert_allclose(at(wind, 2000.0), [2 * KNOT, -1.0], rtol=1e-12)
    np.testing.assert_allclose(at(wind, 4500.0), [1.5 * KNOT, -1.0], rtol=1e-12)
    # End values hold beyond the file's range, on both sides.
    np.testing.assert_allclose(at(wind, 0.0), [10 * KNOT, 2.0], rtol=1e-12)
    np.testing.assert_allclose(at(wind, 10730.0), [4 * KNOT, 0.0], rtol=1e-12, atol=1e-15)


def test_wind_file_through_the_solver_holds_the_end_values(tmp_path):
    # The profile.csv of a solve: its wind column is the file's, interpolated, and the first
    # and last rows (0 and 10.73 km, outside the file's 1.34 to 5.37 km) have the end values.
    # (The rows lie at 1/8, 3/8 and 1/2 of the route, RK4 nodes of the automatic step
    # doubling, which otherwise goes to 4096 steps for the kinks.)
    path = write(tmp_path, "  wind_file: w.csv",
                 {"w.csv": "distance_m,headwind_kn\n1341.25,10\n4023.75,-6\n5365,4\n"})
    out = tmp_path / "out"
    result = runner.invoke(app, ["solve", str(path), "-q", "--out", str(out)])
    assert result.exit_code == 0, result.output
    rows = list(csv.DictReader(io.StringIO((out / "profile.csv").read_text())))
    x = np.array([float(r["distance_m"]) for r in rows])
    head = np.array([float(r["headwind_mps"]) for r in rows])
    # profile.csv holds 12 significant digits
    expected = np.interp(x, [1341.25, 4023.75, 5365.0], [10 * KNOT, -6 * KNOT, 4 * KNOT])
    np.testing.assert_allclose(head, expected, rtol=1e-10, atol=1e-10)
    assert head[-1] == pytest.approx(4 * KNOT, rel=1e-10)
    assert head[0] == pytest.approx(10 * KNOT, rel=1e-10)
    assert not any(float(r["crosswind_mps"]) for r in rows)


def test_wind_file_by_direction_interpolates_through_north_not_through_south(tmp_path):
    # From 350 deg at 0 m to 10 deg at 4 km, 20 kn both: half-way the east components
    # (+20 sin 10, -20 sin 10) cancel and the north components (both -20 cos 10) stay: a wind
    # from 0 deg of 20 cos 10 = 19.70 kn. Interpolating the angle (350 -> 180 -> 10) would
    # give a wind from 180 deg instead.
    text = "distance_m,speed_kn,direction_deg\n0,20,350\n4000,20,10\n"
    speed = 20 * KNOT * math.cos(math.radians(10))
    east = core_wind(tmp_path, "  course: 90\n  wind_file: w.csv", {"w.csv": text})
    # Flying east, a wind from north is all crosswind, from the left.
    np.testing.assert_allclose(at(east, 2000.0), [0.0, speed], rtol=1e-12, atol=1e-12)
    north = core_wind(tmp_path, "  course: 0\n  wind_file: w.csv", {"w.csv": text})
    # Flying north, it is all headwind.
    np.testing.assert_allclose(at(north, 2000.0), [speed, 0.0], rtol=1e-12, atol=1e-12)
    # The ends (and beyond them) are the rows themselves, by plane geometry.
    for x, direction in ((0.0, 350.0), (4000.0, 10.0), (1e5, 10.0)):
        np.testing.assert_allclose(at(east, x), wind_components(20 * KNOT, math.radians(
            direction), math.radians(90.0)), rtol=1e-12, atol=1e-12)
    # At a quarter: the vector 3/4 of the first plus 1/4 of the second.
    e = -20 * KNOT * (0.75 * math.sin(math.radians(350)) + 0.25 * math.sin(math.radians(10)))
    n = -20 * KNOT * (0.75 * math.cos(math.radians(350)) + 0.25 * math.cos(math.radians(10)))
    # course 0: the headwind is minus the north component, the crosswind the east one
    np.testing.assert_allclose(at(north, 1000.0), [-n, e], rtol=1e-12)


BAD_FILES = {
    "non-increasing distances": "distance_km,headwind_kn\n0,10\n2,5\n2,4\n",
    "decreasing distances": "distance_m,headwind_mps\n100,1\n50,2\n",
    "unknown unit suffix": "distance_km,headwind_furlongs\n0,10\n",
    "suffix of the wrong kind": "distance_kn,headwind_kn\n0,10\n",
    "missing column": "distance_km\n0\n1\n",
    "direction without speed": "distance_km,direction_deg\n0,10\n",
    "both forms": "distance_km,headwind_kn,speed_kn,direction_deg\n0,10,20,30\n",
    "not a number": "distance_km,headwind_kn\n0,ten\n",
    "no rows": "distance_km,headwind_kn\n",
}


@pytest.mark.parametrize("case", list(BAD_FILES))
def test_bad_wind_files_are_exit_2_naming_mission_wind_file(tmp_path, case):
    path = write(tmp_path, "  course: 90\n  wind_file: w.csv", {"w.csv": BAD_FILES[case]})
    with pytest.raises(ConfigError) as info:
        load_config(path, SolveConfig)
    assert any(line.startswith("mission.wind_file:") for line in info.value.problems), \
        info.value.problems
    result = runner.invoke(app, ["solve", str(path), "-q", "--out", str(tmp_path / "out")])
    assert result.exit_code == 2
    assert "mission.wind_file" in result.stderr and "Traceback" not in result.output
    assert len(result.stderr.strip().splitlines()) == 1
    assert not (tmp_path / "out").exists()


def test_a_missing_wind_file_and_wind_with_wind_file_are_exit_2(tmp_path):
    result = runner.invoke(app, ["validate", str(write(tmp_path, "  wind_file: nowhere.csv"))])
    assert result.exit_code == 2 and "mission.wind_file" in result.stderr
    both = write(tmp_path, "  wind: {headwind: 5 kn}\n  wind_file: w.csv",
                 {"w.csv": "distance_km,headwind_kn\n0,10\n"})
    result = runner.invoke(app, ["validate", str(both)])
    assert result.exit_code == 2 and "wind_file" in result.stderr


def test_a_calm_config_wind_is_still_air(tmp_path):
    # wind: {headwind: 0 kn} solves the still-air mission: the golden E430 DOC of
    # tests/cruise/test_golden.py (doc-aero's own, commit 03e5572), nothing for the wind.
    import json

    path = write(tmp_path, "  wind: {headwind: 0 kn, crosswind: 0 kn}")
    result = runner.invoke(app, ["solve", str(path), "--json", "--out", str(tmp_path / "o")])
    assert result.exit_code == 0, result.output
    summary = json.loads(result.stdout)
    assert summary["doc_usd"] == pytest.approx(0.23358296196219375, rel=1e-12)
    assert summary["still_air_doc_usd"] == summary["doc_usd"]
    assert summary["wind_unaware_doc_usd"] == summary["doc_usd"]
    assert summary["warnings"] == []
