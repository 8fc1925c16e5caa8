"""Gaps in the CSV readers' tests found before the fifth audit, each against a reference of its
own: the units' definitions (the international nautical mile is 1,852 m, the mile 1,609.344 m,
the knot a nautical mile an hour), the documented limits ("within 200 m/s", "at least 1 m
apart", radius > 0 and height >= 0 as in a config) and the line numbers of the file as written
(the header is line 1)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from docopt_cli.config.readers import read_obstacles_csv, read_wind_field, read_wind_file

NMI, MILE, HOUR = 1852.0, 1609.344, 3600.0


def _csv(tmp_path, text, name="w.csv"):
    path = tmp_path / name
    path.write_text(text)
    return path


@pytest.mark.parametrize(("column", "factor"), [
    ("distance", 1.0), ("distance_m", 1.0), ("distance_km", 1000.0), ("distance_nmi", NMI)])
def test_wind_file_distances_in_each_unit(tmp_path, column, factor):
    got = read_wind_file(_csv(tmp_path, f"{column},headwind\n0,1\n2.5,1\n"))
    assert got["distance"].tolist() == [0.0, pytest.approx(2.5 * factor, rel=1e-15)]


@pytest.mark.parametrize(("column", "factor"), [
    ("headwind", 1.0), ("headwind_mps", 1.0), ("headwind_ms", 1.0),
    ("headwind_kmh", 1000.0 / HOUR), ("headwind_kn", NMI / HOUR), ("headwind_kt", NMI / HOUR),
    ("headwind_mph", MILE / HOUR)])
def test_wind_file_speeds_in_each_unit(tmp_path, column, factor):
    got = read_wind_file(_csv(tmp_path, f"distance,{column}\n0,10\n1000,-20\n"))
    np.testing.assert_allclose(got["headwind"], [10 * factor, -20 * factor], rtol=1e-12)


@pytest.mark.parametrize(("column", "value", "radians"), [
    ("direction", 90.0, math.pi / 2), ("direction_deg", 180.0, math.pi),
    ("direction_rad", 1.0, 1.0)])
def test_wind_file_directions_are_degrees_unless_said(tmp_path, column, value, radians):
    got = read_wind_file(_csv(tmp_path, f"distance,speed,{column}\n0,5,{value}\n1,5,{value}\n"))
    assert got["direction"].tolist() == [pytest.approx(radians)] * 2


def test_wind_file_limits_are_inclusive_where_the_docs_say_within(tmp_path):
    # a distance from 0, a calm (speed 0) and 200 m/s exactly are all allowed
    got = read_wind_file(_csv(tmp_path, "distance,speed,direction\n0,0,0\n10,200,90\n"))
    assert got["speed"].tolist() == [0.0, 200.0]
    got = read_wind_file(_csv(tmp_path, "distance,headwind,crosswind\n0,-200,200\n5,0,0\n",
                              "h.csv"))
    assert got["headwind"][0] == -200.0
    for text, words in (("distance,headwind\n0,200.001\n5,0\n", "headwind values must be "
                         "within 200 m/s"),
                        ("distance,speed,direction\n0,-0.5,0\n5,1,0\n", "wind speeds must "
                         "be >= 0"),
                        ("distance,headwind\n-1,0\n5,0\n", "distances must start at 0 or "
                         "more"),
                        ("distance,headwind\n0,0\n0,0\n", "increase from row to row")):
        with pytest.raises(ValueError, match=words):
            read_wind_file(_csv(tmp_path, text, "bad.csv"))


def test_wind_file_problems_name_the_line_as_written(tmp_path):
    # the header is line 1; a blank line is still a line of the file
    path = _csv(tmp_path, "distance,headwind\n0,1\n\n5\n")
    with pytest.raises(ValueError, match=r"line 4 has 1 values, expected 2"):
        read_wind_file(path)
    path = _csv(tmp_path, "distance,headwind\n0,1\n5,fast\n", "b.csv")
    with pytest.raises(ValueError, match=r"line 3: headwind: "):
        read_wind_file(path)


def test_obstacle_tables_refuse_a_zero_radius_and_keep_a_zero_height(tmp_path):
    # as the config's obstacles: radius > 0, height >= 0
    got = read_obstacles_csv(_csv(tmp_path, "x,y,radius,height\n0,0,10,0\n5 km,1,2 m,30 ft\n"))
    np.testing.assert_allclose(got, [[0.0, 0.0, 10.0, 0.0], [5000.0, 1.0, 2.0, 9.144]])
    with pytest.raises(ValueError, match=r"line 3: radius: must be > 0, not 0"):
        read_obstacles_csv(_csv(tmp_path, "x,y,radius,height\n0,0,10,0\n1,1,0,5\n", "r.csv"))
    with pytest.raises(ValueError, match=r"line 4: height: must be >= 0, not -1"):
        read_obstacles_csv(_csv(tmp_path, "x,y,radius,height\n0,0,10,0\n\n1,1,1,-1\n",
                                "h.csv"))


def test_obstacle_rows_of_the_wrong_width_name_their_line(tmp_path):
    path = _csv(tmp_path, "x,y,radius,height\r\n0,0,1,1\r\n1,1,1\r\n")
    with pytest.raises(ValueError, match=r"line 3 has 3 values, expected 4"):
        read_obstacles_csv(path)


def _field(tmp_path, rows, name="f.csv"):
    return _csv(tmp_path, "x,y,u,v\n" + "".join(f"{x},{y},{u},{v}\n" for x, y, u, v in rows),
                name)


def test_a_wind_field_of_exactly_200_m_s_and_lines_1_m_apart_is_read(tmp_path):
    # 120 and 160 m/s make 200 m/s exactly (a 3-4-5 triangle)
    rows = [(x, y, 120.0, 160.0) for x in (0.0, 1.0) for y in (0.0, 1.0)]
    field = read_wind_field(_field(tmp_path, rows))
    assert np.hypot(field.east, field.north).max() == 200.0
    assert field.x.tolist() == [0.0, 1.0]
    fast = [(x, y, 120.0, 160.01) for x in (0.0, 1.0) for y in (0.0, 1.0)]
    with pytest.raises(ValueError, match=r"wind speeds must be within 200 m/s"):
        read_wind_field(_field(tmp_path, fast, "fast.csv"))
    close = [(x, y, 1.0, 0.0) for x in (0.0, 0.5) for y in (0.0, 10.0)]
    with pytest.raises(ValueError, match=r"has x values only 0.5 m apart"):
        read_wind_field(_field(tmp_path, close, "close.csv"))


def test_a_wind_field_point_given_twice_is_refused(tmp_path):
    rows = [(x, y, 1.0, 0.0) for x in (0.0, 100.0) for y in (0.0, 100.0)]
    with pytest.raises(ValueError, match=r"gives the point x=100 m, y=0 m more than once"):
        read_wind_field(_field(tmp_path, rows + [(100.0, 0.0, 2.0, 0.0)]))


# --- the mission's checks across fields, at their edges ---------------------------------------
# The E430 (configs/aircraft/e430.yaml): 13.32 kWh at 133.2 V is 100 Ah, 360,000 C; empty mass
# 302 kg, maximum take-off mass 472 kg.

import yaml  # noqa: E402

from docopt_cli.config import ConfigError, SolveConfig, load_config  # noqa: E402

CONFIGS = __import__("pathlib").Path(__file__).resolve().parents[2] / "configs"
E430 = yaml.safe_load((CONFIGS / "aircraft" / "e430.yaml").read_text())
EFANX = yaml.safe_load((CONFIGS / "aircraft" / "efanx.yaml").read_text())


def _e430(tmp_path, aircraft=None, **mission):
    data = {"aircraft": {**E430, **(aircraft or {})},
            "costs": {"time": "1.8 USD/h", "electricity": "0.06 USD/kWh", "fuel": 0},
            "mission": {"distance": "10 km", "altitude": "300 m", "air_density": 1.2,
                        "initial_mass": "460 kg", "initial_charge": "360000 C",
                        "gravity": 9.8, **mission}}
    path = tmp_path / "c.yaml"
    path.write_text(yaml.safe_dump(data))
    return load_config(path, SolveConfig)


def _refused(tmp_path, words, **kwargs):
    with pytest.raises(ConfigError) as info:
        _e430(tmp_path, **kwargs)
    assert any(words in line for line in info.value.problems), info.value.problems


def test_a_full_battery_and_a_reserve_of_all_of_it_are_valid(tmp_path):
    cfg = _e430(tmp_path, initial_charge="100 Ah", reserve_charge="100 Ah")
    m = cfg.cruise_mission(10e3)
    assert m.initial_charge == pytest.approx(360000.0) and m.reserve_charge == m.initial_charge
    _refused(tmp_path, "exceeds the battery capacity", initial_charge="101 Ah")
    _refused(tmp_path, "the battery reserve (50.1 Ah) exceeds the initial charge (50.0 Ah)",
             initial_charge="50 Ah", reserve_charge="50.1 Ah")


def test_a_reserve_by_state_of_charge_is_that_share_of_the_capacity(tmp_path):
    cfg = _e430(tmp_path, reserve_soc=0.2, initial_soc=0.9, initial_charge=None)
    m = cfg.cruise_mission(10e3)
    assert m.reserve_charge == pytest.approx(0.2 * 360000.0)
    assert m.initial_charge == pytest.approx(0.9 * 360000.0)


def test_the_mass_may_be_the_empty_or_the_maximum_take_off_mass(tmp_path):
    for mass in ("302 kg", "472 kg"):
        cfg = _e430(tmp_path, initial_mass=mass)
        assert cfg.cruise_mission(1e3).initial_weight == pytest.approx(float(mass[:3]) * 9.8)
    _refused(tmp_path, "initial mass 472.5 kg exceeds the maximum take-off mass of 472.0 kg",
             initial_mass="472.5 kg")
    _refused(tmp_path, "initial mass 301.5 kg is below the empty mass of 302.0 kg",
             initial_mass="301.5 kg")


def _efanx(tmp_path, **mission):
    data = {"aircraft": EFANX,
            "costs": {"time": "1800 USD/h", "electricity": "0.06 USD/kWh",
                      "fuel": "0.115 USD/kWh"},
            "mission": {"distance": "450 km", "altitude": "10 km", "air_density": 0.4135,
                        "initial_weight": "430000 N", "initial_charge": "1516000 C",
                        "gravity": 9.8, **mission}}
    path = tmp_path / "x.yaml"
    path.write_text(yaml.safe_dump(data))
    return load_config(path, SolveConfig)


def test_the_fuel_on_board_may_be_the_fuel_reserve_and_sets_the_zero_fuel_mass(tmp_path):
    # 430,000 N at g = 9.8 is 43,877.55 kg; with 3,000 kg of fuel the zero-fuel mass is the rest
    cfg = _efanx(tmp_path, fuel_mass="3000 kg", fuel_reserve="3000 kg")
    assert cfg.core_aircraft().zero_fuel_mass == pytest.approx(430000.0 / 9.8 - 3000.0)
    with pytest.raises(ConfigError, match=r"the fuel on board \(3000\.0 kg\) is less than the "
                                          r"fuel reserve \(3000\.5 kg\)"):
        _efanx(tmp_path, fuel_mass="3000 kg", fuel_reserve="3000.5 kg")
    with pytest.raises(ConfigError, match=r"mission\.fuel_mass: 43877\.6 kg is not less than "
                                          r"the initial mass"):
        _efanx(tmp_path, fuel_mass=f"{430000.0 / 9.8!r} kg")


# --- NetCDF wind fields: order and units of the coordinates and winds -------------------------

def _netcdf_field(path, xs, ys, x_units="m", speed_units="m s-1"):
    """u = x_km + 10 y_km and v = -u / 2 (in m/s), on a grid of x and y given in x_units, the
    winds written in speed_units."""
    xr = pytest.importorskip("xarray")
    scale = {"m": 1.0, "km": 1000.0, "kilometers": 1000.0}[x_units]
    speed = {"m s-1": 1.0, "km h-1": 1.0 / 3.6, "knots": 1852.0 / 3600.0}[speed_units]
    X, Y = np.meshgrid(np.asarray(xs) * scale, np.asarray(ys) * scale)  # (y, x)
    u = (X / 1000 + 10 * Y / 1000) / speed
    ds = xr.Dataset({"u": (("y", "x"), u, {"units": speed_units}),
                     "v": (("y", "x"), -u / 2, {"units": speed_units})},
                    coords={"x": ("x", np.asarray(xs, float), {"units": x_units}),
                            "y": ("y", np.asarray(ys, float), {"units": x_units})})
    ds.to_netcdf(path, engine="netcdf4")
    return path


@pytest.mark.parametrize(("xs", "ys", "x_units", "speed_units"), [
    ([0, 1000, 2000], [0, 500], "m", "m s-1"),
    ([2000, 1000, 0], [500, 0], "m", "m s-1"),          # both decreasing
    ([0, 1000, 2000], [1500, 500, 0], "m", "km h-1"),   # y decreasing, km/h
    ([3, 2, 1, 0], [0, 1.5], "kilometers", "knots"),    # x decreasing, in kilometres
])
def test_a_netcdf_wind_field_is_the_function_it_was_written_from(tmp_path, xs, ys, x_units,
                                                                  speed_units):
    pytest.importorskip("netCDF4")
    from docopt_cli.config.readers import read_wind_field_netcdf

    field = read_wind_field_netcdf(_netcdf_field(tmp_path / "f.nc", xs, ys, x_units,
                                                 speed_units))
    scale = 1000.0 if x_units != "m" else 1.0
    assert field.x.tolist() == sorted(float(x) * scale for x in xs)
    assert field.y.tolist() == sorted(float(y) * scale for y in ys)
    X, Y = np.meshgrid(field.x, field.y)
    np.testing.assert_allclose(field.east, X / 1000 + 10 * Y / 1000, rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(field.north, -(X / 1000 + 10 * Y / 1000) / 2, rtol=1e-12,
                               atol=1e-12)
