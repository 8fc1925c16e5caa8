"""Wind fields and their edge costs against an independent reference.

The reference shares no method with the package: the wind is interpolated by scipy's
``RegularGridInterpolator`` on coordinates clamped to the grid (the package gathers the cell
corners itself); the cost per ground metre is minimized over the airspeed at every quadrature
point with ``scipy.optimize.minimize_scalar`` (the package tabulates it once against headwind
and crosswind and interpolates the table), with the pointwise cost transcribed from the paper
in ``tests/reference_wind.py`` (eq. 9 over the ground speed ``sqrt(v^2 - w_c^2) - w_h``, the
costate term included; no package physics, not even ``_rates``); and edges are integrated by
composite Gauss-Legendre on the pieces between the grid lines they cross, where the wind is a
polynomial of the distance and the integrand smooth (the package uses the midpoint rule in
fixed steps). The quadrature's convergence is checked by halving its order.
"""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path

import numpy as np
import pytest
from scipy.interpolate import RegularGridInterpolator
from scipy.optimize import minimize_scalar

from docopt_cli.config import load_config
from docopt_cli.cruise import solve_cruise
from docopt_cli.model import CruiseProblem, UniformWind, WindField
from docopt_cli.planning.wind import FieldCost, HeadingCost
from tests.reference import params_from_problem
from tests.reference_wind import cost_per_ground_metre

ROOT = Path(__file__).resolve().parents[2]


# ----------------------------------------------------------------------------------------------
# The reference


class Pointwise:
    """The optimal cost per ground metre at a fixed weight and costate, by bounded Brent
    minimization over the airspeed, with the paper's pointwise cost transcribed in
    tests/reference_wind.py (no package physics; not ``_rates``).

    The airspeed is the pointwise optimum of the solver (it minimizes the cost per ground metre
    with the costate term, ``[C_t + C_i U i + (C_f e / g - J_W) f] / V_g``), and the cost is
    the DOC per ground metre flown at it (``J_W = 0`` in the same formula), as docs/wind.md
    defines an edge's cost ("the DOC of flying it ... with the airspeed that is optimal").
    All-electric, ``f = 0`` and both are the same. For the E-Fan X the DOC so flown is within
    1.3e-6 of the smallest DOC per ground metre over the airspeed (the optimum moves the
    airspeed by 0.1 %, a second-order change); the costate's term itself is 0.44 % of it.
    """

    def __init__(self, problem, weight, costate):
        self.p = params_from_problem(problem)
        self.weight, self.costate = weight, costate
        res = minimize_scalar(lambda v: self._cost(v, 0.0, 0.0, costate), bounds=(1.0, 2000.0),
                              method="bounded", options={"xatol": 1e-9})
        assert 2.0 < res.x < 1900.0
        self.v_still = float(res.x)

    def _cost(self, v, headwind, crosswind, costate):
        return cost_per_ground_metre(v, self.weight, costate, headwind, crosswind, self.p)

    def airspeed(self, headwind, crosswind):
        """The pointwise optimum [m/s]."""
        h, c = float(headwind), abs(float(crosswind))
        lo = (math.hypot(h, c) if h > 0 else c) * (1.0 + 1e-9) + 1e-9  # V_g > 0 above it
        hi = 4.0 * self.v_still
        res = minimize_scalar(lambda v: self._cost(v, h, c, self.costate), bounds=(lo, hi),
                              method="bounded", options={"xatol": 1e-9})
        margin = 1e-3 * self.v_still
        assert lo + margin < res.x < hi - margin, "the optimum is on the bracket"
        return float(res.x)

    def __call__(self, headwind, crosswind):
        """The DOC per ground metre at the pointwise optimum [USD/m]."""
        v = self.airspeed(headwind, crosswind)
        return self._cost(v, float(headwind), abs(float(crosswind)), 0.0)

    def many(self, headwind, crosswind):
        return np.array([self(h, c) for h, c in zip(np.ravel(headwind), np.ravel(crosswind))])


def ref_wind(x, y, east, north, points):
    """Bilinear wind at points (..., 2), held at the edge values beyond the grid."""
    p = np.asarray(points, dtype=float)
    q = np.stack([np.clip(p[..., 1], y[0], y[-1]), np.clip(p[..., 0], x[0], x[-1])], axis=-1)
    e = RegularGridInterpolator((y, x), east, method="linear")(q)
    n = RegularGridInterpolator((y, x), north, method="linear")(q)
    return e, n


def ref_edge(pointwise, x, y, east, north, a, b, order=6):
    """Integral along a -> b of the optimal cost per ground metre [USD]: composite
    Gauss-Legendre of ``order`` nodes on each piece between grid-line crossings."""
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    d = b - a
    length = math.hypot(d[0], d[1])
    if length == 0:
        return 0.0
    ux, uy = d / length
    cuts = [0.0, 1.0]
    for grid, k in ((x, 0), (y, 1)):
        if d[k] != 0:
            t = (grid - a[k]) / d[k]
            cuts.extend(t[(t > 0) & (t < 1)])
    cuts = np.unique(cuts)
    nodes, weights = np.polynomial.legendre.leggauss(order)
    lo, hi = cuts[:-1, None], cuts[1:, None]
    t = (0.5 * (lo + hi) + 0.5 * (hi - lo) * nodes).ravel()
    w = (0.5 * (hi - lo) * weights).ravel()
    e, n = ref_wind(x, y, east, north, a + t[:, None] * d)
    head = -(e * ux + n * uy)  # minus the wind along the track
    cross = e * uy - n * ux  # along the track's right-hand normal (uy, -ux)
    return length * float(np.dot(w, pointwise.many(head, cross)))


def ref_edges(pointwise, field, edges, order=6):
    return np.array([ref_edge(pointwise, field.x, field.y, field.east, field.north, a, b, order)
                     for a, b in edges])


# ----------------------------------------------------------------------------------------------
# Problems, fields and edges


def e430_leg():
    """Configs/city.yaml's Yuneec E430 (all-electric), its weight and costate at the start."""
    cfg = load_config(ROOT / "configs" / "city.yaml")
    problem = CruiseProblem(cfg.core_aircraft(), cfg.costs.to_core(),
                            dataclasses.replace(cfg.cruise_mission(1.0), distance=10_000.0))
    sol = solve_cruise(problem)
    return problem, float(sol.weight[0]), float(sol.costate[0])


def efanx_leg():
    """Configs/efanx.yaml's E-Fan X (hybrid, beta = 0.25: the costate weighs the fuel), 450 km."""
    problem = load_config(ROOT / "configs" / "efanx.yaml").problem()
    sol = solve_cruise(problem)
    assert sol.success
    return problem, float(sol.weight[0]), float(sol.costate[0])


def smooth_field(rng, extent, nx, ny, top):
    """A random smooth wind on a random non-uniform grid over ``extent``, strongest ``top``."""
    xmax, ymax = extent
    def axis(top, count):  # a regular grid moved by up to 30 % of its spacing
        c = np.linspace(0.0, top, count)
        c[1:-1] += rng.uniform(-0.3, 0.3, count - 2) * (top / (count - 1))
        return c

    x, y = axis(xmax, nx), axis(ymax, ny)
    X, Y = np.meshgrid(x / xmax, y / ymax)
    comps = []
    for _ in range(2):
        f = rng.normal() * np.ones_like(X)
        for _ in range(4):
            kx, ky, phase = rng.uniform(-5, 5), rng.uniform(-5, 5), rng.uniform(0, 2 * np.pi)
            f = f + rng.normal() * np.sin(kx * X + ky * Y + phase)
        comps.append(f)
    scale = top / np.hypot(*comps).max()
    return WindField(x, y, comps[0] * scale, comps[1] * scale)


def stream_field(top):
    """Air moving west at up to ``top`` in a band 2400 < y < 2600 m, jumping to calm across
    one 50 m cell on each side and varying along x (a sharp headwind for eastbound flights)."""
    x = np.linspace(0.0, 10_000.0, 11)
    y = np.array([0, 1000, 2000, 2300, 2350, 2400, 2450, 2500, 2550, 2600, 2650, 2700, 3000,
                  4000, 5000], dtype=float)
    X, Y = np.meshgrid(x, y)
    band = ((Y >= 2400) & (Y <= 2600)).astype(float)
    east = -top * band * (0.8 + 0.2 * np.cos(X / 2000.0))
    north = 0.1 * top * band * np.sin(X / 3000.0)
    return WindField(x, y, east, north)


def random_edges(rng, extent, count, beyond=0.1):
    """Edges of all headings, short and long, some reaching beyond the grid."""
    xmax, ymax = extent
    a = rng.uniform([-beyond * xmax, -beyond * ymax], [(1 + beyond) * xmax, (1 + beyond) * ymax],
                    (count, 2))
    lengths = np.exp(rng.uniform(math.log(0.005 * xmax), math.log(1.2 * xmax), count))
    theta = rng.uniform(0, 2 * np.pi, count)
    b = a + lengths[:, None] * np.column_stack([np.sin(theta), np.cos(theta)])
    return a, b


CITY = (10_000.0, 5_000.0)
WIDE = (200_000.0, 100_000.0)


@pytest.fixture(scope="module")
def e430():
    problem, weight, costate = e430_leg()
    return problem, weight, costate, Pointwise(problem, weight, costate)


@pytest.fixture(scope="module")
def efanx():
    problem, weight, costate = efanx_leg()
    return problem, weight, costate, Pointwise(problem, weight, costate)


def _case(pointwise, field, a, b):
    """A field, its edges, and their reference costs (order 6, and order 3 for the
    convergence check)."""
    edges = list(zip(a, b))
    return field, a, b, ref_edges(pointwise, field, edges), ref_edges(pointwise, field, edges, 3)


@pytest.fixture(scope="module")
def smooth(e430):
    """The E430 in a smooth field of winds up to 40 % of its still-air optimum: the field,
    20 edges, and their reference costs (order 6, and order 3 for the convergence)."""
    pointwise = e430[-1]
    rng = np.random.default_rng(20240611)
    field = smooth_field(rng, CITY, 13, 9, 0.4 * pointwise.v_still)
    a, b = random_edges(rng, CITY, 20)
    return _case(pointwise, field, a, b)


@pytest.fixture(scope="module")
def stream(e430):
    pointwise = e430[-1]
    rng = np.random.default_rng(7)
    field = stream_field(0.4 * pointwise.v_still)
    a, b = random_edges(rng, CITY, 12)
    # Eastbound through the band, along it, and across it at a slant.
    a = np.vstack([a, [[500.0, 2500.0], [9500.0, 2450.0], [1000.0, 1000.0], [3000.0, 4000.0]]])
    b = np.vstack([b, [[9500.0, 2500.0], [500.0, 2450.0], [6000.0, 4000.0], [3500.0, 1500.0]]])
    return _case(pointwise, field, a, b)


@pytest.fixture(scope="module")
def hybrid(efanx):
    pointwise = efanx[-1]
    rng = np.random.default_rng(99)
    field = smooth_field(rng, WIDE, 9, 7, 0.4 * pointwise.v_still)
    a, b = random_edges(rng, WIDE, 12)
    return _case(pointwise, field, a, b)


# ----------------------------------------------------------------------------------------------
# 1. Interpolation


def test_at_is_bilinear_and_held_beyond_the_grid():
    rng = np.random.default_rng(3)
    x = np.sort(rng.uniform(-500.0, 3000.0, 7))
    y = np.sort(rng.uniform(100.0, 900.0, 5))
    east, north = rng.normal(0, 8, (5, 7)), rng.normal(0, 8, (5, 7))
    field = WindField(x, y, east, north)
    inside = np.column_stack([rng.uniform(x[0], x[-1], 500), rng.uniform(y[0], y[-1], 500)])
    beyond = np.column_stack([rng.uniform(x[0] - 2000, x[-1] + 2000, 500),
                              rng.uniform(y[0] - 800, y[-1] + 800, 500)])
    nodes = np.stack(np.meshgrid(x, y), axis=-1)  # (ny, nx, 2): exactly the grid values
    for pts in (inside, beyond, nodes):
        e, n = field.at(pts)
        re, rn = ref_wind(x, y, east, north, pts)
        assert e.shape == pts.shape[:-1] and n.shape == pts.shape[:-1]
        np.testing.assert_allclose(e, re, rtol=0, atol=1e-12)
        np.testing.assert_allclose(n, rn, rtol=0, atol=1e-12)
    e, n = field.at(nodes)
    np.testing.assert_allclose(e, east, rtol=0, atol=1e-12)
    np.testing.assert_allclose(n, north, rtol=0, atol=1e-12)
    # Beyond each corner: the corner's value; beyond an edge: the edge's interpolation.
    far = 1e6
    for (px, i), (py, j) in [((x[0] - far, 0), (y[0] - far, 0)), ((x[-1] + far, -1),
                                                                  (y[-1] + far, -1)),
                             ((x[0] - far, 0), (y[-1] + far, -1))]:
        e, n = field.at(np.array([px, py]))
        assert e == pytest.approx(east[j, i], abs=1e-12)
        assert n == pytest.approx(north[j, i], abs=1e-12)
    xm = 0.3 * x[2] + 0.7 * x[3]
    e, n = field.at(np.array([xm, y[-1] + 50.0]))
    assert e == pytest.approx(0.3 * east[-1, 2] + 0.7 * east[-1, 3], abs=1e-12)
    assert n == pytest.approx(0.3 * north[-1, 2] + 0.7 * north[-1, 3], abs=1e-12)


# ----------------------------------------------------------------------------------------------
# 2. Edge costs against the quadrature


def test_reference_quadrature_converged(smooth, stream, hybrid):
    for _, _, _, fine, coarse in (smooth, stream, hybrid):
        np.testing.assert_allclose(coarse, fine, rtol=1e-7)


# Relative tolerances of FieldCost against the reference, about twice the largest error
# measured (the table's bilinear interpolation dominates; the midpoint rule at the default step
# adds little): smooth field 1.5e-5 (9.5e-6 at an explicit step of a 40th of the spacing), sharp
# stream 8.9e-6 (the same at 5 m steps), the E-Fan X 9.2e-6, one midpoint per edge 6.3e-6, a
# uniform field 8.8e-6.
FIELD_RTOL = 3e-5
# A uniform field against HeadingCost (its own table, one degree apart): measured 1.9e-5.
UNIFORM_RTOL = 4e-5
# An edge split in two against the whole in the smooth field (the midpoint rule samples the
# halves elsewhere): measured 8.4e-6. In a uniform field the sum is exact: measured 7.8e-16.
ADDITIVE_RTOL = 2e-5
CALM_RTOL = 1e-8


def test_field_cost_smooth(e430, smooth):
    problem, weight, costate, _ = e430
    field, a, b, ref, _ = smooth
    cost = FieldCost(problem, field, weight, costate)
    got = cost(a, b)
    np.testing.assert_allclose(got, ref, rtol=FIELD_RTOL)
    # One edge at a time (shape (2,)) as in the batch; a point costs nothing.
    assert float(cost(a[3], b[3])) == pytest.approx(got[3], rel=1e-12)
    assert float(cost(a[3], a[3])) == 0.0


def test_field_cost_smooth_small_step(e430, smooth):
    problem, weight, costate, _ = e430
    field, a, b, ref, _ = smooth
    got = FieldCost(problem, field, weight, costate, step=field.spacing / 40)(a, b)
    np.testing.assert_allclose(got, ref, rtol=FIELD_RTOL)


def test_field_cost_sharp_stream(e430, stream):
    problem, weight, costate, _ = e430
    field, a, b, ref, _ = stream
    got = FieldCost(problem, field, weight, costate)(a, b)
    np.testing.assert_allclose(got, ref, rtol=FIELD_RTOL)
    got = FieldCost(problem, field, weight, costate, step=5.0)(a, b)
    np.testing.assert_allclose(got, ref, rtol=FIELD_RTOL)


def test_field_cost_hybrid(efanx, hybrid):
    problem, weight, costate, _ = efanx
    field, a, b, ref, _ = hybrid
    assert costate > 0
    got = FieldCost(problem, field, weight, costate)(a, b)
    np.testing.assert_allclose(got, ref, rtol=FIELD_RTOL)



def test_calm_field_hybrid_is_the_doc_at_the_pointwise_optimum(efanx):
    # In calm air the table spans a negligible wind, so its interpolation is exact and the
    # cost per metre can be checked tightly (measured 1.9e-14): the DOC at the airspeed that
    # minimizes the cost with the costate term, not the cost with that term (0.44 % less),
    # nor the least DOC per metre (1.3e-6 less: the airspeed chosen without the costate).
    problem, weight, costate, pointwise = efanx
    zero = np.zeros((3, 4))
    field = WindField(np.linspace(0.0, WIDE[0], 4), np.linspace(0.0, WIDE[1], 3), zero, zero)
    cost = FieldCost(problem, field, weight, costate)
    a, b = random_edges(np.random.default_rng(4), WIDE, 10)
    expected = np.hypot(*(b - a).T) * pointwise(0.0, 0.0)
    np.testing.assert_allclose(cost(a, b), expected, rtol=CALM_RTOL)

def test_step_longer_than_the_edge_is_one_midpoint_sample(e430, stream):
    # The midpoint rule with one step: the edge's length times the cost at its middle.
    problem, weight, costate, pointwise = e430
    field, a, b, _, _ = stream
    got = FieldCost(problem, field, weight, costate, step=1e9)(a, b)
    d = b - a
    length = np.hypot(d[:, 0], d[:, 1])
    u = d / length[:, None]
    e, n = ref_wind(field.x, field.y, field.east, field.north, 0.5 * (a + b))
    expected = length * pointwise.many(-(e * u[:, 0] + n * u[:, 1]), e * u[:, 1] - n * u[:, 0])
    np.testing.assert_allclose(got, expected, rtol=FIELD_RTOL)


# ----------------------------------------------------------------------------------------------
# 3. Signs and conventions


def grid_city():
    x, y = np.linspace(0.0, 10_000.0, 6), np.linspace(0.0, 5_000.0, 4)
    return x, y, *np.meshgrid(x, y)


def test_headwind_costs_more_than_tailwind_and_calm(e430):
    problem, weight, costate, pointwise = e430
    x, y, X, _ = grid_city()
    zero = np.zeros_like(X)
    west = -(8.0 + 4.0 * np.sin(X / 3000.0) ** 2)  # the air moves west everywhere
    calm = FieldCost(problem, WindField(x, y, zero, zero), weight, costate)
    wind = FieldCost(problem, WindField(x, y, west, zero), weight, costate)
    a, b = np.array([1000.0, 2500.0]), np.array([9000.0, 2500.0])  # eastbound
    still = float(calm(a, b))
    eastbound, westbound = float(wind(a, b)), float(wind(b, a))
    assert eastbound > 1.2 * still
    assert westbound < 0.85 * still
    assert eastbound > westbound
    # The calm cost is the still-air optimum's DOC per metre (all-electric: no weight change).
    sol = solve_cruise(problem)
    assert still == pytest.approx(8000.0 * sol.doc_usd / problem.mission.distance, rel=1e-5)
    assert still == pytest.approx(8000.0 * pointwise(0.0, 0.0), rel=1e-5)
    # Northbound and southbound: a crosswind from the left or from the right, the same cost,
    # more than in calm air, less than into the wind.
    c, d = np.array([5000.0, 500.0]), np.array([5000.0, 4500.0])
    north, south = float(wind(c, d)), float(wind(d, c))
    assert north == pytest.approx(south, rel=1e-12)
    assert 1.01 * float(calm(c, d)) < north < float(wind(c + [-2000, 2000], c + [2000, 2000]))


def test_crosswind_from_either_side_costs_the_same(e430):
    problem, weight, costate, _ = e430
    x, y, X, _ = grid_city()
    zero = np.zeros_like(X)
    gust = 6.0 + 4.0 * np.cos(X / 2500.0)
    calm = FieldCost(problem, WindField(x, y, zero, zero), weight, costate)
    to_north = FieldCost(problem, WindField(x, y, zero, gust), weight, costate)
    to_south = FieldCost(problem, WindField(x, y, zero, -gust), weight, costate)
    a, b = np.array([[500.0, 2000.0], [9500.0, 3000.0]]), np.array([[9500.0, 2000.0],
                                                                   [500.0, 3000.0]])
    left, right = to_north(a, b), to_south(a, b)
    np.testing.assert_allclose(left, right, rtol=1e-12)
    assert np.all(left > 1.01 * calm(a, b))


def test_east_and_north_are_not_swapped(e430):
    problem, weight, costate, pointwise = e430
    x, y, X, Y = grid_city()
    east = -10.0 - 2.0 * np.sin(X / 4000.0)
    north = 3.0 + np.cos(Y / 2000.0)
    fields = WindField(x, y, east, north), WindField(x, y, north, east)
    a, b = np.array([[800.0, 1200.0], [300.0, 4000.0]]), np.array([[9100.0, 1500.0],
                                                                   [2000.0, 600.0]])
    got = [FieldCost(problem, f, weight, costate)(a, b) for f in fields]
    ref = [ref_edges(pointwise, f, list(zip(a, b))) for f in fields]
    for g, r in zip(got, ref):
        np.testing.assert_allclose(g, r, rtol=FIELD_RTOL)
    assert np.all(np.abs(ref[0] / ref[1] - 1) > 0.05)  # the swap is far outside the tolerance


# ----------------------------------------------------------------------------------------------
# 4. The lower bound


def test_per_metre_bounds_every_edge_and_is_tight(e430, smooth):
    problem, weight, costate, pointwise = e430
    field, a_ref, b_ref, ref, _ = smooth
    cost = FieldCost(problem, field, weight, costate)
    rng = np.random.default_rng(5)
    a, b = random_edges(rng, CITY, 3000)
    # Edges in a pure tailwind of the strongest wind: at its grid point, along the wind.
    j, i = np.unravel_index(np.argmax(np.hypot(field.east, field.north)), field.east.shape)
    node = np.array([field.x[i], field.y[j]])
    along = np.array([field.east[j, i], field.north[j, i]]) / field.speed_max
    tail_a = np.array([node, node - along, node - 0.5 * along, node - 10 * along])
    tail_b = np.array([node + along, node, node + 0.5 * along, node + 10 * along])
    a, b = np.vstack([a, tail_a]), np.vstack([b, tail_b])
    length = np.hypot(*(b - a).T)
    ratio = cost(a, b) / length
    assert np.all(cost.per_metre <= ratio)
    # The cheapest edge is within 3.2e-10 of the bound (measured), the cheapest random one
    # within 0.57 %.
    assert ratio.min() <= cost.per_metre * (1 + 1e-4)
    assert ratio[:-4].min() <= cost.per_metre * 1.02
    assert np.argmin(ratio) >= len(ratio) - 4  # a tailwind edge is the cheapest
    # Below the true costs too, and within the table's error of the true least cost per metre.
    assert np.all(cost.per_metre <= ref / np.hypot(*(b_ref - a_ref).T))
    least = pointwise(-field.speed_max, 0.0)
    assert least * (1 - 1e-4) <= cost.per_metre <= least * (1 + 1e-9)


# ----------------------------------------------------------------------------------------------
# 5. A uniform field


def test_uniform_field_equals_heading_cost_and_is_additive(e430):
    problem, weight, costate, pointwise = e430
    speed, direction = 12.0, 1.0  # from 57 degrees east of north
    wind = UniformWind.from_speed_direction(speed, direction)
    field = WindField.uniform(wind, (0.0, 0.0) + CITY)
    cost = FieldCost(problem, field, weight, costate)
    heading_cost = HeadingCost(problem, wind, weight, costate)
    rng = np.random.default_rng(11)
    a, b = random_edges(rng, CITY, 300)
    got = cost(a, b)
    np.testing.assert_allclose(got, heading_cost(a, b), rtol=UNIFORM_RTOL)
    # Against the reference: the air moves toward direction + pi.
    e, n = -speed * math.sin(direction), -speed * math.cos(direction)
    d = b[:20] - a[:20]
    length = np.hypot(d[:, 0], d[:, 1])
    u = d / length[:, None]
    expected = length * pointwise.many(-(e * u[:, 0] + n * u[:, 1]), e * u[:, 1] - n * u[:, 0])
    np.testing.assert_allclose(got[:20], expected, rtol=FIELD_RTOL)
    # Split anywhere: the halves cost the whole.
    t = rng.uniform(0, 1, (len(a), 1))
    m = a + t * (b - a)
    halves = cost(a, m) + cost(m, b)
    np.testing.assert_allclose(halves, got, rtol=1e-12)


def test_field_cost_is_additive(e430, smooth):
    problem, weight, costate, _ = e430
    field, a, b, _, _ = smooth
    cost = FieldCost(problem, field, weight, costate)
    rng = np.random.default_rng(12)
    t = rng.uniform(0, 1, (len(a), 1))
    m = a + t * (b - a)
    whole, halves = cost(a, b), cost(a, m) + cost(m, b)
    np.testing.assert_allclose(halves, whole, rtol=ADDITIVE_RTOL)
