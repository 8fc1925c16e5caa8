"""Planning in a wind field: shortening that keeps a detour that pays, informed RRT* never worse
than the exact still-air route it starts from, a uniform field planning like a uniform wind,
the shipped sheltered corridor, and the planner's cost against the solver's DOC.

The field's edge costs themselves are checked against an independent quadrature in
``test_wind_field_reference.py``."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

import docopt_cli as d
from docopt_cli.cli import app
from docopt_cli.model import CruiseMission, CruiseProblem, UniformWind, WindField
from docopt_cli.planning.cities import City
from docopt_cli.planning.costs import LengthCost
from docopt_cli.planning.obstacles.disks import Disks
from docopt_cli.planning.paths import path_length
from docopt_cli.planning.plan import PlannerSettings, PlanningError, plan_route
from docopt_cli.planning.sampling.rrt import rrt_star
from docopt_cli.planning.sampling.shortcut import shortcut
from docopt_cli.planning.wind import FieldCost, HeadingCost
from tests.problems import E430, E430_COSTS

ROOT = Path(__file__).resolve().parents[2]
NO_DISKS = Disks(np.empty((0, 2)), np.empty(0), np.empty(0, dtype=int))


def leg(distance=10_000.0):
    return CruiseProblem(E430, E430_COSTS, CruiseMission(
        distance=distance, air_density=1.2, initial_weight=4600.0, initial_charge=360000.0,
        gravity=9.8, altitude=300.0))


def stream(speed=12.0, width=1000.0, centre=0.0):
    """Air moving west at up to ``speed`` along y = centre (a headwind for eastbound
    flights), calm far from it, on a 250 m grid."""
    x = np.arange(-1000.0, 11001.0, 500.0)
    y = np.arange(-4000.0, 4001.0, 250.0)
    east = -speed * np.exp(-((y[:, None] - centre) / width) ** 2) * np.ones_like(x)
    return WindField(x, y, east, np.zeros_like(east))


def field_cost(field, problem=None):
    return FieldCost(problem or leg(), field, 4600.0, 0.0)


def test_shortcut_in_wind_keeps_a_detour_that_pays_and_lengths_straighten_it():
    cost = field_cost(stream())
    straight = np.array([[0.0, 0.0], [10_000.0, 0.0]])
    detour = np.array([[0.0, 0.0], [1500.0, 2500.0], [8500.0, 2500.0], [10_000.0, 0.0]])
    # Measured: the detour costs 0.927 of the straight line through the stream.
    assert cost(detour[:-1], detour[1:]).sum() < 0.95 * cost(straight[0], straight[1])
    by_cost = shortcut(detour, NO_DISKS, edge_cost=cost)
    assert cost(by_cost[:-1], by_cost[1:]).sum() <= cost(detour[:-1], detour[1:]).sum()
    # Still out of the stream's core (12 m/s at y = 0, 4.4 at 1 km): the optimal detour is a
    # curve at about 1.2 km, which shortening and pulling approach from the box.
    assert by_cost[:, 1].max() > 1000.0
    by_length = shortcut(detour, NO_DISKS)
    assert path_length(by_length) == pytest.approx(10_000.0)  # lengths pull it straight


def test_shortcut_with_a_length_cost_is_the_length_shortcut():
    rng = np.random.default_rng(4)
    w = np.column_stack([np.linspace(0, 5000, 9), rng.uniform(-800, 800, 9)])
    w[[0, -1], 1] = 0.0
    disks = Disks(np.array([[2500.0, 0.0]]), np.array([300.0]), np.array([0]))
    np.testing.assert_array_equal(shortcut(w, disks), shortcut(w, disks, edge_cost=None))


def test_rrt_star_is_never_worse_than_its_initial_path():
    cost = field_cost(stream())
    detour = np.array([[0.0, 0.0], [1500.0, 2500.0], [8500.0, 2500.0], [10_000.0, 0.0]])
    start, goal = detour[0], detour[-1]
    area = (-1000.0, -4000.0, 11_000.0, 4000.0)
    few = rrt_star(start, goal, NO_DISKS, area, samples=3, rng=np.random.default_rng(0),
                   informed=True, edge_cost=cost, initial_path=detour, steer=100.0)
    np.testing.assert_array_equal(few.waypoints, detour)  # the tree reached nothing
    assert few.cost == pytest.approx(cost(detour[:-1], detour[1:]).sum())
    more = rrt_star(start, goal, NO_DISKS, area, samples=400, rng=np.random.default_rng(0),
                    informed=True, edge_cost=cost, initial_path=detour, do_shortcut=True)
    assert more.cost <= few.cost * (1 + 1e-12)
    assert more.cost < cost(start, goal)  # better than the straight line through the stream


def test_uniform_field_plans_like_the_uniform_wind():
    cfg = d.load_config(ROOT / "configs/city.yaml")
    args = (cfg.core_aircraft(), cfg.costs.to_core(), cfg.cruise_mission(1.0),
            cfg.mission.start, cfg.mission.goal, cfg.city.to_core())
    wind = UniformWind.from_speed_direction(8.0, math.radians(250.0))
    exact = plan_route(*args, PlannerSettings(algorithm="visibility"), wind=wind)
    field = WindField.uniform(wind, (-5000.0, -5000.0, 15000.0, 10000.0))
    sampled = plan_route(*args, PlannerSettings(algorithm="informed_rrt_star", samples=300,
                                                shortcut=True, seed=1), wind=field)
    # The exact directed planner is optimal in a uniform wind; informed RRT* in the same wind
    # as a field starts from the still-air route and cannot beat it (beyond the two tables'
    # interpolation, ~1e-5), and stays close.
    # Measured 2026-12-15: the two DOCs agree to 4e-16 (informed RRT* keeps its seed, which
    # is the exact directed path here); the bounds allow the tables' ~1e-5 and a better or
    # worse sampled route on another machine's numpy.
    assert sampled.cruise.doc_usd >= exact.cruise.doc_usd * (1 - 1e-4)
    assert sampled.cruise.doc_usd <= exact.cruise.doc_usd * (1 + 5e-3)
    assert sampled.still_air_route_doc == pytest.approx(exact.still_air_route_doc, rel=1e-4)
    # Flying one path in the uniform wind or in the uniform field: the same DOC.
    w = exact.path.waypoints
    p = exact.problem
    heading_cost = HeadingCost(p, wind, 4600.0, 0.0)
    fc = FieldCost(p, field, 4600.0, 0.0)
    docs = []
    for profile in (heading_cost.path_wind(w), fc.path_wind(w)):
        m = CruiseMission(distance=exact.path.length, air_density=1.2, initial_weight=4600.0,
                          initial_charge=360000.0, gravity=9.8, altitude=300.0, wind=profile)
        docs.append(d.solve_cruise(CruiseProblem(p.aircraft, p.costs, m)).doc_usd)
    assert docs[1] == pytest.approx(docs[0], rel=1e-9)


def test_no_obstacles_and_a_uniform_field_the_route_is_straight():
    p = leg()
    city = City(np.array([50000.0]), np.array([50000.0]), np.array([10.0]), np.array([1.0]))
    wind = UniformWind.from_speed_direction(10.0, math.radians(30.0))
    field = WindField.uniform(wind, (-1000.0, -1000.0, 6000.0, 6000.0))
    route = plan_route(p.aircraft, p.costs, p.mission, [0.0, 0.0], [3000.0, 4000.0], city,
                       PlannerSettings(algorithm="informed_rrt_star", samples=300,
                                       shortcut=True), wind=field)
    assert route.path.length == pytest.approx(5000.0, rel=1e-9)


def test_a_field_no_heading_can_beat_is_a_planning_error():
    import dataclasses

    p = leg()
    p = dataclasses.replace(p, aircraft=dataclasses.replace(p.aircraft, max_airspeed=40.0))
    strong = stream(speed=60.0, width=1e6)  # everywhere faster than it may fly
    city = City(np.array([50000.0]), np.array([50000.0]), np.array([10.0]), np.array([1.0]))
    with pytest.raises(PlanningError, match="headway"):
        plan_route(p.aircraft, p.costs, p.mission, [0.0, 0.0], [5000.0, 0.0], city,
                   PlannerSettings(algorithm="rrt_star", samples=50), wind=strong)


@pytest.fixture(scope="module")
def corridor(tmp_path_factory):
    """The shipped sheltered-corridor example, with fewer samples, through the CLI."""
    import yaml

    data = yaml.safe_load((ROOT / "configs/city-wind-field.yaml").read_text())
    data["aircraft"] = str(ROOT / "configs/aircraft/e430.yaml")
    data["mission"]["wind_field"] = str(ROOT / "configs" / data["mission"]["wind_field"])
    data["planner"]["samples"] = 1000
    folder = tmp_path_factory.mktemp("corridor")
    path = folder / "corridor.yaml"
    path.write_text(yaml.safe_dump(data))
    result = CliRunner().invoke(app, ["plan", str(path), "--out", str(folder / "out"),
                                      "--quiet"])
    assert result.exit_code == 0, result.output
    summary = json.loads((folder / "out" / "summary.json").read_text())
    path_csv = np.genfromtxt(folder / "out" / "path.csv", delimiter=",", names=True,
                             comments="#")
    return summary, path_csv


def test_sheltered_corridor_the_route_leaves_the_stream_and_saves(corridor):
    summary, path = corridor
    assert summary["wind_field_max_speed_mps"] == pytest.approx(12.0)
    assert summary["wind_field_grid"] == [41, 33]
    # The still-air route (the straight line through the stream, bent round buildings) flown
    # in this wind costs over 15 % more than the route planned in the wind (measured with
    # 3,000 samples: 21 %, the route 2.6 km out of the stream; docs/wind.md, Wind fields).
    assert summary["doc_usd"] < 0.85 * summary["still_air_route_doc_usd"]
    assert np.abs(path["y_m"] - 4000.0).max() > 1500.0
    assert any("informed RRT* starts from the exact still-air route" in w
               for w in summary["warnings"])


def test_planner_cost_is_the_solver_doc_for_an_all_electric_aircraft():
    # All-electric: the weight never changes, so the cost per metre the planner tabulates is
    # the solver's pointwise optimum, and the planned cost equals the DOC of the cruise along
    # the path (up to the table and the two quadratures).
    field = stream(speed=10.0)
    p = leg()
    city = City(np.array([5000.0]), np.array([0.0]), np.array([400.0]), np.array([400.0]))
    route = plan_route(p.aircraft, p.costs, p.mission, [0.0, 0.0], [10_000.0, 0.0], city,
                       PlannerSettings(algorithm="informed_rrt_star", samples=300,
                                       shortcut=True), wind=field)
    # Measured: 1.9e-6 (the table's bilinear interpolation against the solver's pointwise
    # optimum, and Gauss-Legendre against the cruise's midpoint pieces).
    assert route.path.cost == pytest.approx(route.cruise.doc_usd, rel=2e-5)
    assert route.still_air_route_doc is not None
    assert route.cruise.doc_usd < route.still_air_route_doc


def test_length_cost_never_takes_the_cost_aware_path():
    # A LengthCost compares paths by length: rrt_star is unchanged by the wind code.
    disks = Disks(np.array([[2500.0, 0.0]]), np.array([300.0]), np.array([0]))
    area = (-500.0, -2000.0, 5500.0, 2000.0)
    runs = [rrt_star([0.0, 0.0], [5000.0, 0.0], disks, area, samples=300, do_shortcut=True,
                     rng=np.random.default_rng(3), edge_cost=c)
            for c in (None, LengthCost(1.0))]
    np.testing.assert_array_equal(runs[0].waypoints, runs[1].waypoints)


def test_a_wind_file_too_long_is_refused_before_it_is_parsed(tmp_path, monkeypatch):
    from docopt_cli.config import readers

    path = tmp_path / "w.csv"
    path.write_text("x,y,u,v\n" + "0,0,1,0\n" * 50)
    parsed = []
    monkeypatch.setattr("csv.reader", lambda *a, **k: parsed.append(1) or iter(()))
    with pytest.raises(ValueError, match="has more than 10 rows"):
        readers.read_unit_csv(path, "wind_field", {"x": "length"}, "x", max_rows=10)
    assert not parsed


def test_short_pieces_keep_the_wind_profile_increasing():
    from docopt_cli.planning.wind import _piecewise

    wind = _piecewise(np.array([1e4, 1e4 + 1e-3, 2e4]), np.array([1.0, 2.0, 3.0]),
                      np.zeros(3))
    assert np.all(np.diff(wind.distance) > 0)
    assert wind.at(1e4 + 5e-4)[0] == pytest.approx(2.0)  # the short piece's own wind


def test_a_grid_that_misses_the_start_is_said_and_its_edge_wind_holds():
    p = leg()
    field = WindField(np.array([2000.0, 3000.0]), np.array([-500.0, 500.0]),
                      np.full((2, 2), -5.0), np.zeros((2, 2)))
    city = City(np.array([50000.0]), np.array([50000.0]), np.array([10.0]), np.array([1.0]))
    route = plan_route(p.aircraft, p.costs, p.mission, [0.0, 0.0], [2500.0, 0.0], city,
                       PlannerSettings(algorithm="informed_rrt_star", samples=50),
                       wind=field)
    assert any("does not cover the start" in n for n in route.notes)
    np.testing.assert_allclose(route.cruise.headwind, 5.0)  # held beyond the grid


def test_gauss_edges_agree_with_a_fine_midpoint_rule():
    cost = field_cost(stream(width=600.0))
    fine = FieldCost(leg(), stream(width=600.0), 4600.0, 0.0, step=1.0)
    rng = np.random.default_rng(11)
    a = rng.uniform([-2000, -5000], [12000, 5000], (200, 2))
    b = rng.uniform([-2000, -5000], [12000, 5000], (200, 2))
    np.testing.assert_allclose(cost(a, b), fine(a, b), rtol=2e-6)  # measured 6.0e-7


def test_the_exact_planner_gives_up_at_its_time_limit(monkeypatch):
    # A fake clock that jumps 10 s at every reading: the first round check is past 1 s.
    import itertools

    from docopt_cli.planning import exact as v

    cfg = d.load_config(ROOT / "configs/city.yaml")
    city = cfg.city.to_core()
    from docopt_cli.planning.cities import blocking_disks

    disks = blocking_disks(city, 300.0)
    clock = itertools.count(0.0, 10.0)
    monkeypatch.setattr(v.time, "perf_counter", lambda: next(clock))
    result = v.visibility_path(np.array(cfg.mission.start, float),
                               np.array(cfg.mission.goal, float), disks, time_limit=1.0,
                               check_separation=False)
    assert not result.success
    assert "gave up after 1 s" in result.message and "planner.time_limit" in result.message


def _limited(max_airspeed):
    import dataclasses

    p = leg()
    return dataclasses.replace(p, aircraft=dataclasses.replace(p.aircraft,
                                                               max_airspeed=max_airspeed))


def test_the_envelope_binds_in_a_field_as_in_a_uniform_wind():
    # With max_airspeed below the optimum, the tabulated cost is that of the capped airspeed:
    # a uniform field equals the uniform wind's heading cost, and costs more than unlimited.
    wind = UniformWind.from_speed_direction(10.0, math.radians(80.0))
    field = WindField.uniform(wind, (-1000.0, -1000.0, 6000.0, 6000.0))
    rng = np.random.default_rng(5)
    a = rng.uniform(0, 5000, (50, 2))
    b = rng.uniform(0, 5000, (50, 2))
    capped = FieldCost(_limited(30.0), field, 4600.0, 0.0)(a, b)
    # Measured: 2.8e-5, the heading table's one-degree interpolation against the field's
    # headwind-crosswind table.
    np.testing.assert_allclose(capped, HeadingCost(_limited(30.0), wind, 4600.0, 0.0)(a, b),
                               rtol=5e-5)
    assert np.all(capped > FieldCost(leg(), field, 4600.0, 0.0)(a, b))


def test_headings_past_one_without_headway_are_still_tabulated():
    # A 45 m/s wind from the north against a 40 m/s airspeed limit: no headway northward,
    # and each other heading's cost equals an independent bounded minimization.
    from scipy.optimize import minimize_scalar

    p = _limited(40.0)
    table = HeadingCost(p, UniformWind.from_speed_direction(45.0, 0.0), 4600.0, 0.0)
    ac, c, m = p.aircraft, p.costs, p.mission

    def independent(course):
        tail = -45.0 * math.cos(course)
        cross = 45.0 * math.sin(course)

        def per_metre(v):
            q = m.air_density * ac.wing_area * v * v
            drag = 0.5 * ac.cd0 * q + 2.0 * ac.cd2 * 4600.0 ** 2 / q
            ground = math.sqrt(max(v * v - cross * cross, 0.0)) + tail
            return (c.time + c.electricity * drag * v / ac.electrical_efficiency) / ground \
                if ground > 0 else math.inf

        lo = abs(cross) + 1e-6
        return minimize_scalar(per_metre, bounds=(lo, 40.0), method="bounded",
                               options={"xatol": 1e-10}).fun

    assert math.isinf(table.per_metre_at(0.0))
    for deg in (120.0, 180.0, 215.0):
        # The one-degree heading table, as in test_wind_plan's comparison.
        assert table.per_metre_at(math.radians(deg)) == pytest.approx(
            independent(math.radians(deg)), rel=2e-4)


def test_a_field_edge_without_headway_costs_inf_and_the_other_way_is_finite():
    field = WindField.uniform(UniformWind.from_speed_direction(45.0, math.radians(90.0)),
                              (-1000.0, -1000.0, 6000.0, 6000.0))  # from the east
    cost = FieldCost(_limited(40.0), field, 4600.0, 0.0)
    east = cost(np.array([0.0, 0.0]), np.array([3000.0, 0.0]))
    west = cost(np.array([3000.0, 0.0]), np.array([0.0, 0.0]))
    assert math.isinf(east) and np.isfinite(west)


@pytest.mark.parametrize("shape, convex", [
    (lambda th: 1.0 + 0.0 * th, True),                      # calm: a circle
    (lambda th: 1.0 / (1.0 + 0.3 * np.cos(th)), True),      # 1/c a circle off the centre
    (lambda th: 1.0 + 0.5 * np.cos(4 * th), False),         # a four-lobed star: dents
    (lambda th: 1.0 + 0.2 * np.cos(2 * th) ** 8, False),    # flat sides pushed in
])
def test_convexity_check_of_the_unit_ball(shape, convex):
    from docopt_cli.planning.wind import HEADINGS, _convex

    theta = np.arange(HEADINGS) * (2 * math.pi / HEADINGS)
    assert _convex(theta, shape(theta)) is convex


def test_edges_crossing_many_grid_lines_are_cut_into_equal_pieces():
    # 600 grid lines 10 m apart: more than the 256 pieces an edge may have, so long edges are
    # integrated in 256 equal pieces; still close to a fine midpoint rule on a smooth field.
    x = np.arange(0.0, 6001.0, 10.0)
    y = np.array([-3000.0, 0.0, 3000.0])
    east = -8.0 * np.sin(x / 900.0)[None, :] * np.ones((3, 1))
    field = WindField(x, y, east, np.zeros_like(east))
    pieces = FieldCost(leg(), field, 4600.0, 0.0)
    fine = FieldCost(leg(), field, 4600.0, 0.0, step=0.5)
    a = np.array([[0.0, 0.0], [100.0, -2000.0], [5900.0, 1000.0]])
    b = np.array([[6000.0, 0.0], [5800.0, 2500.0], [50.0, -100.0]])
    np.testing.assert_allclose(pieces(a, b), fine(a, b), rtol=1e-6)  # measured 1.2e-8
    short = (np.array([0.0, 0.0]), np.array([95.0, 0.0]))  # nine lines: piece by piece
    assert pieces(*short) == pytest.approx(fine(*short), rel=1e-7)  # measured 4e-9


def test_plan_route_refuses_the_exact_planner_in_a_field():
    # The config refuses it first (tests/data/bad/plan_wind_field_with_visibility.yaml); the
    # API says the same in a PlanningError.
    p = leg()
    city = City(np.array([5000.0]), np.array([0.0]), np.array([400.0]), np.array([400.0]))
    with pytest.raises(PlanningError, match="the exact planner does not take a wind field"):
        plan_route(p.aircraft, p.costs, p.mission, [0.0, 0.0], [10_000.0, 0.0], city,
                   PlannerSettings(algorithm="visibility"), wind=stream())


def _fake_exact(monkeypatch, seconds, waypoints=None):
    """The exact still-air run replaced by one that reports ``seconds`` of planning (and
    returns ``waypoints`` if given); the sampling runs' settings are recorded."""
    import dataclasses

    from docopt_cli.planning import plan as plan_module

    real = plan_module.run_planner
    sampled = []

    def fake(s, g, disks, area, settings, *args, **kwargs):
        result = real(s, g, disks, area, settings, *args, **kwargs)
        if settings.algorithm == "visibility":
            wp = result.waypoints if waypoints is None else np.asarray(waypoints, float)
            return dataclasses.replace(result, planning_time=seconds, waypoints=wp)
        sampled.append(settings)
        return result
    monkeypatch.setattr(plan_module, "run_planner", fake)
    return sampled


def test_the_exact_still_air_run_counts_in_the_budget_and_the_planning_time(monkeypatch):
    p = leg()
    city = City(np.array([5000.0]), np.array([0.0]), np.array([400.0]), np.array([400.0]))
    args = (p.aircraft, p.costs, p.mission, [0.0, 0.0], [10_000.0, 0.0], city)
    sampled = _fake_exact(monkeypatch, 5.0)
    route = plan_route(*args, PlannerSettings(algorithm="informed_rrt_star", samples=50,
                                              time_limit=6.0), wind=stream())
    assert sampled[0].time_limit == pytest.approx(1.0)  # 6 s less the 5 s already spent
    assert route.path.planning_time >= 5.0
    assert not any("little or none" in n for n in route.notes)
    route = plan_route(*args, PlannerSettings(algorithm="rrt_star", samples=50,
                                              time_limit=5.2), wind=stream())
    assert sampled[-1].time_limit == pytest.approx(0.2)
    assert any("took 5.00 s of the 5.2 s budget" in n for n in route.notes)


def test_a_still_air_route_the_field_cannot_fly_is_said_and_not_used(monkeypatch):
    # Air moving west at 45 m/s everywhere, 40 m/s at most: no eastbound headway. A still-air
    # route that starts east cannot be flown; the westbound goal can be reached without it.
    field = WindField.uniform(UniformWind.from_speed_direction(45.0, math.radians(90.0)),
                              (-7000.0, -2000.0, 2000.0, 2000.0))
    p = _limited(40.0)
    city = City(np.array([50000.0]), np.array([50000.0]), np.array([10.0]), np.array([1.0]))
    _fake_exact(monkeypatch, 0.01, [[0.0, 0.0], [1000.0, 0.0], [-5000.0, 0.0]])
    route = plan_route(p.aircraft, p.costs, p.mission, [0.0, 0.0], [-5000.0, 0.0], city,
                       PlannerSettings(algorithm="informed_rrt_star", samples=100),
                       wind=field)
    assert any("cannot be flown in this wind field" in n for n in route.notes)
    assert not any("starts from the exact still-air route" in n for n in route.notes)
    assert route.path.waypoints[:, 0].max() < 1000.0  # not the eastward seed
    assert np.isfinite(route.path.cost)


def test_solve_never_imports_the_plan_models(tmp_path):
    # Fast start: `doc-aero solve` builds only the solve config's pydantic models.
    import subprocess
    import sys

    code = ("import runpy, sys\n"
            f"sys.argv = ['doc-aero', 'solve', 'configs/efanx.yaml', '-q', '--out', "
            f"{str(tmp_path / 'o')!r}]\n"
            "try:\n    runpy.run_module('docopt_cli', run_name='__main__')\n"
            "except SystemExit:\n    pass\n"
            "print('docopt_cli.config.plan' in sys.modules, 'docopt_cli.planning' in "
            "sys.modules)\n")
    out = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True,
                         text=True, timeout=120)
    assert out.returncode == 0, out.stderr
    assert out.stdout.split() == ["False", "False"]
