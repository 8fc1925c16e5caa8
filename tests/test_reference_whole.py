"""Tests of the whole-flight reference (tests/reference_whole.py) against hand derivations.

Nothing here calls the package: these tests check the reference itself, so that it can check
the package.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import quad, solve_ivp
from scipy.optimize import brentq

from tests import reference_whole as R

# --------------------------------------------------------------------------- helpers


def drag(W, rho, v, cos_g, S, cd0, cd2):
    q = 0.5 * rho * v * v
    L = W * cos_g
    return q * S * cd0 + cd2 * L * L / (q * S)


def cruise_closed_form(p, rho, W):
    """Minimizer and minimum of the all-electric cost per metre at constant weight.

    f(v) = (C_t + (C_e / eta) D(v) v) / v = C_t / v + k (A v^2 + B / v^2), with
    k = C_e / eta, A = rho S cd0 / 2, B = 2 cd2 W^2 / (rho S). f'(v) = 0 gives
    -C_t / v^2 + k (2 A v - 2 B / v^3) = 0, i.e. the quartic 2 k A v^4 - C_t v - 2 k B = 0,
    which has exactly one positive root (one sign change), where f is least.
    """
    k = p["electricity"] / p["eta"]
    A = 0.5 * rho * p["wing_area"] * p["cd0"]
    B = 2.0 * p["cd2"] * W * W / (rho * p["wing_area"])
    roots = np.roots([2 * k * A, 0.0, 0.0, -p["time_cost"], -2 * k * B])
    v = max(r.real for r in roots if abs(r.imag) < 1e-9 * abs(r) and r.real > 0)

    def f(v):
        return p["time_cost"] / v + k * (A * v * v + B / (v * v))

    return v, f


def cruise_only(p, altitude):
    q = dict(p)
    q.update(departure_elevation=altitude, destination_elevation=altitude,
             cruise_altitude=altitude)
    return q


@pytest.fixture(scope="module")
def e_fan_x_small():
    """The hybrid E-Fan X case, coarse (8, 4, 8), both constraint modes."""
    p = R.e_fan_x()
    mid = R.whole_flight(p, climb_segments=8, cruise_segments=4, descent_segments=8,
                         starts=1)
    nodes = R.whole_flight(p, climb_segments=8, cruise_segments=4, descent_segments=8,
                           starts=1, path_constraints="nodes")
    return p, mid, nodes


# --------------------------------------------------------------------------- atmosphere


@pytest.mark.parametrize("z, rho, a", [
    (0.0, 1.2250, 340.29), (5000.0, 0.73643, 320.55), (8000.0, 0.52579, 308.11),
    (11000.0, 0.36480, 295.15), (20000.0, 0.088910, 295.07),
])
def test_isa_against_the_1976_table(z, rho, a):
    # U.S. Standard Atmosphere 1976, geometric altitudes
    r, s = R.isa(z)
    assert r == pytest.approx(rho, rel=1e-4)
    assert s == pytest.approx(a, abs=0.01)


# --------------------------------------------------------------------------- (a) cruise only


@pytest.mark.parametrize("case, altitude", [("e430", 1500.0), ("e430", 4000.0)])
def test_all_electric_cruise_is_the_quartic_minimizer(case, altitude):
    p = cruise_only(R.EXAMPLES[case](), altitude)
    p["vtol"] = p["hover"] = None
    rho, _ = R.isa(altitude)
    W = p["initial_mass"] * p["gravity"]
    v_star, f = cruise_closed_form(p, rho, W)
    # the closed form lies inside the limits (so it is the constrained optimum too)
    stall = p["stall_margin"] * math.sqrt(2 * W / (rho * p["wing_area"] * p["cl_max"]))
    assert v_star > stall
    assert drag(W, rho, v_star, 1.0, p["wing_area"], p["cd0"], p["cd2"]) * v_star < p[
        "max_power"]
    r = R.whole_flight(p, cruise_segments=4)
    assert r["success"]
    assert r["climb_distance"] == 0.0 and r["descent_distance"] == 0.0
    np.testing.assert_allclose(r["cruise_airspeed"], v_star, rtol=1e-6)
    assert r["doc"] == pytest.approx(p["distance"] * f(v_star), rel=1e-10)
    assert r["time"] == pytest.approx(p["distance"] / v_star, rel=1e-6)
    assert r["fuel_kg"] == 0.0


def test_power_limited_cruise_flies_at_full_power():
    """The air taxi's quartic minimizer (207 m/s) needs more than 300 kW: f decreases up to
    it, so the optimum is the fastest speed the power allows, D(v) v = max_power."""
    p = cruise_only(R.air_taxi(), 600.0)
    p["vtol"] = p["hover"] = None
    rho, _ = R.isa(600.0)
    W = p["initial_mass"] * p["gravity"]
    v_star, f = cruise_closed_form(p, rho, W)

    def excess(v):
        return drag(W, rho, v, 1.0, p["wing_area"], p["cd0"], p["cd2"]) * v - p["max_power"]

    assert excess(v_star) > 0
    v_p = brentq(excess, 50.0, v_star, xtol=1e-12)
    r = R.whole_flight(p, cruise_segments=3)
    assert r["success"]
    np.testing.assert_allclose(r["cruise_airspeed"], v_p, rtol=1e-8)
    assert r["doc"] == pytest.approx(p["distance"] * f(v_p), rel=1e-9)


def test_cruise_clamps_to_the_airspeed_limit():
    p = cruise_only(R.e430(), 1500.0)
    rho, _ = R.isa(1500.0)
    v_star, f = cruise_closed_form(p, rho, p["initial_mass"] * p["gravity"])
    p["max_airspeed"] = 0.9 * v_star  # f is unimodal: the optimum is the limit
    r = R.whole_flight(p, cruise_segments=3)
    np.testing.assert_allclose(r["cruise_airspeed"], 0.9 * v_star, rtol=1e-9)
    assert r["doc"] == pytest.approx(p["distance"] * f(0.9 * v_star), rel=1e-10)


# --------------------------------------------------------------------------- (b) hover


def test_hover_power_formula():
    W, rho, A, fm = 20000.0, 1.1, 8.0, 0.7
    assert R.hover_power(W, rho, A, fm) == pytest.approx(W**1.5 / (fm * math.sqrt(2 * rho * A)))
    # ideal induced power T v_i, v_i = sqrt(T / (2 rho A)), divided by the figure of merit
    assert R.hover_power(W, rho, A, 1.0) == pytest.approx(W * math.sqrt(W / (2 * rho * A)))


def test_all_electric_hover_energy_is_power_times_time():
    p = R.air_taxi()
    p.update(departure_elevation=100.0, destination_elevation=300.0)
    r = R.whole_flight(p, climb_segments=6, cruise_segments=3, descent_segments=6, starts=1)
    assert r["success"]
    W = p["initial_mass"] * p["gravity"]
    A, fm = p["vtol"]["disk_area"], p["vtol"]["figure_of_merit"]
    h = p["hover"]
    rho0, _ = R.isa(100.0)
    rho1, _ = R.isa(300.0)
    p_to = W**1.5 / (fm * math.sqrt(2 * rho0 * A)) + W * h["height"] / h["takeoff_time"]
    p_la = W**1.5 / (fm * math.sqrt(2 * rho1 * A))
    ph = r["phases"]
    assert ph["hover_takeoff"]["energy_j"] == pytest.approx(p_to * h["takeoff_time"] / p["eta"],
                                                            rel=1e-12)
    assert ph["hover_landing"]["energy_j"] == pytest.approx(p_la * h["landing_time"] / p["eta"],
                                                            rel=1e-12)
    for name, t in (("hover_takeoff", h["takeoff_time"]), ("hover_landing", h["landing_time"])):
        assert ph[name]["time"] == t and ph[name]["distance"] == 0.0
        assert ph[name]["doc"] == pytest.approx(
            p["time_cost"] * t + p["electricity"] * ph[name]["energy_j"], rel=1e-12)
    # the climb starts and the descent ends at the hover height
    assert r["climb_altitudes"][0] == pytest.approx(100.0 + h["height"])
    assert r["descent_altitudes"][-1] == pytest.approx(300.0 + h["height"])
    assert sum(v["distance"] for v in ph.values()) == pytest.approx(p["distance"], rel=1e-12)


def test_hybrid_hover_burns_fuel_at_the_hover_thrust():
    """beta < 1: dW/dt = -g S_fc (1 - beta) W, so W = W0 exp(-k t); energy by quadrature."""
    p = R.air_taxi()
    p.update(beta=0.4, tsfc=2.5e-5, fuel=0.1 / R.KWH, heating_value=11.94 * R.KWH)
    r = R.whole_flight(p, climb_segments=4, cruise_segments=2, descent_segments=4, starts=1)
    assert r["success"]
    g, W0 = p["gravity"], p["initial_mass"] * p["gravity"]
    k = g * p["tsfc"] * (1 - p["beta"])
    A, fm, h = p["vtol"]["disk_area"], p["vtol"]["figure_of_merit"], p["hover"]
    rho0, _ = R.isa(0.0)
    tau = h["takeoff_time"]

    def power(t):
        W = W0 * math.exp(-k * t)
        return W**1.5 / (fm * math.sqrt(2 * rho0 * A)) + W * h["height"] / tau

    ph = r["phases"]["hover_takeoff"]
    assert ph["fuel_kg"] == pytest.approx(W0 * (1 - math.exp(-k * tau)) / g, rel=1e-10)
    assert ph["energy_j"] == pytest.approx(p["beta"] / p["eta"] * quad(power, 0, tau)[0],
                                           rel=1e-10)
    # landing: from the weight at the end of the descent
    W_l = r["segment_weights"][-1]
    tl = h["landing_time"]
    e_l = quad(lambda t: (W_l * math.exp(-k * t)) ** 1.5 / (fm * math.sqrt(2 * 1.225 * A)),
               0, tl)[0]
    ph = r["phases"]["hover_landing"]
    assert ph["fuel_kg"] == pytest.approx(W_l * (1 - math.exp(-k * tl)) / g, rel=1e-10)
    assert ph["energy_j"] == pytest.approx(p["beta"] / p["eta"] * e_l, rel=1e-5)


# --------------------------------------------------------------------------- bookkeeping


def test_totals_are_consistent(e_fan_x_small):
    p, r, _ = e_fan_x_small
    assert r["success"]
    ph = r["phases"]
    g = p["gravity"]
    for key in ("time", "energy_j", "fuel_kg", "doc"):
        assert sum(v[key] for v in ph.values()) == pytest.approx(
            r[key if key != "doc" else "doc"], rel=1e-12)
    assert r["doc"] == pytest.approx(
        p["time_cost"] * r["time"] + p["electricity"] * r["energy_j"]
        + p["fuel"] * p["heating_value"] * r["fuel_kg"], rel=1e-12)
    assert r["fuel_kg"] == pytest.approx(p["initial_mass"] - r["final_mass"], rel=1e-12)
    assert r["fuel_kg"] * g == pytest.approx(r["segment_weights"][0] - r["segment_weights"][-1])
    assert (r["climb_distance"] + r["cruise_distance"] + r["descent_distance"]
            == pytest.approx(p["distance"], rel=1e-12))
    assert r["cruise_distance"] >= 0


def test_profile_reintegrated_with_an_adaptive_ode_solver(e_fan_x_small):
    """The returned piecewise-constant profile flown again with solve_ivp (rtol 1e-11)."""
    p, r, _ = e_fan_x_small
    S, cd0, cd2, g = p["wing_area"], p["cd0"], p["cd2"], p["gravity"]
    beta, eta, sfc = p["beta"], p["eta"], p["tsfc"]

    def fly(W, v, vz, h_start, duration, clip):
        sg = vz / v
        cg = math.sqrt(1 - sg * sg)

        def rhs(t, y):
            rho, _ = R.isa(h_start + vz * t)
            T = drag(y[0], rho, v, cg, S, cd0, cd2) + y[0] * sg
            if clip:
                T = max(T, 0.0)
            mdot = sfc * (1 - beta) * T
            return [-g * mdot, beta * T * v / eta, mdot]

        sol = solve_ivp(rhs, (0, duration), [W, 0.0, 0.0], rtol=1e-11, atol=1e-9,
                        method="DOP853")
        return sol.y[:, -1]

    W = p["initial_mass"] * g
    hc, hd = r["climb_altitudes"], r["descent_altitudes"]
    Lseg = r["cruise_distance"] / len(r["cruise_airspeed"])
    phases = {
        "climb": [(v, vz, hc[i], (hc[i + 1] - hc[i]) / vz, False)
                  for i, (v, vz) in enumerate(zip(r["climb_airspeed"], r["climb_rate"]))],
        "cruise": [(v, 0.0, p["cruise_altitude"], Lseg / v, False) for v in r["cruise_airspeed"]],
        "descent": [(v, vz, hd[i], (hd[i + 1] - hd[i]) / vz, True)
                    for i, (v, vz) in enumerate(zip(r["descent_airspeed"], r["descent_rate"]))],
    }
    total = 0.0
    for name, segs in phases.items():
        t = E = F = 0.0
        for v, vz, h0, dt, clip in segs:
            W, e, f = fly(W, v, vz, h0, dt, clip)
            t, E, F = t + dt, E + e, F + f
        doc = p["time_cost"] * t + p["electricity"] * E + p["fuel"] * p["heating_value"] * F
        ph = r["phases"][name]
        assert t == pytest.approx(ph["time"], rel=1e-12)
        # one RK4 step per climb/cruise segment is all but exact; the descent's thrust has a
        # kink (the glide) inside its segments, where its 4 RK4 steps are less accurate
        tol = 1e-7 if name != "descent" else 3e-4
        assert doc == pytest.approx(ph["doc"], rel=tol)
        assert F == pytest.approx(ph["fuel_kg"], rel=tol, abs=0.1)
        assert E == pytest.approx(ph["energy_j"], rel=tol, abs=1e-4 * r["energy_j"])
        total += doc
    assert total == pytest.approx(r["doc"], rel=2e-5)


# --------------------------------------------------------------------------- (c) convergence


@pytest.mark.parametrize("case", ["e430", "air_taxi"])
def test_refinement_converges(case):
    p = R.EXAMPLES[case]()
    coarse = R.whole_flight(p, climb_segments=12, cruise_segments=6, descent_segments=12)
    fine = R.whole_flight(p)
    assert coarse["success"] and fine["success"]
    assert fine["doc"] == pytest.approx(coarse["doc"], rel=5e-4)
    # more segments can only help (up to the integration error)
    assert fine["doc"] <= coarse["doc"] * (1 + 1e-9)


@pytest.mark.slow
@pytest.mark.parametrize("case", ["e_fan_x", "e430", "air_taxi"])
def test_default_agrees_with_twice_the_segments(case):
    p = R.EXAMPLES[case]()
    base = R.whole_flight(p)
    fine = R.whole_flight(p, climb_segments=48, cruise_segments=24, descent_segments=48)
    assert base["success"] and fine["success"]
    assert fine["doc"] == pytest.approx(base["doc"], rel=5e-4)
    assert fine["doc"] <= base["doc"] * (1 + 1e-9)


# --------------------------------------------------------------------------- (d) limits


def _check_limits(p, r, points):
    """Every limit at the given points of each segment ('nodes' or 'mid'), computed here."""
    S, cd0, cd2 = p["wing_area"], p["cd0"], p["cd2"]
    Ws = r["segment_weights"]
    nc = len(r["climb_airspeed"])
    nk = len(r["cruise_airspeed"])
    segs = []
    hn = r["climb_altitudes"]
    for i, (v, vz) in enumerate(zip(r["climb_airspeed"], r["climb_rate"])):
        segs.append((v, vz, hn[i], hn[i + 1], Ws[i], Ws[i + 1]))
    hd = r["descent_altitudes"]
    for i, (v, vz) in enumerate(zip(r["descent_airspeed"], r["descent_rate"])):
        segs.append((v, vz, hd[i], hd[i + 1], Ws[nc + nk + i], Ws[nc + nk + i + 1]))
    for v, vz, h0, h1, W0, W1 in segs:
        pts = [(h0, W0), (h1, W1)] if points == "nodes" else [(0.5 * (h0 + h1), 0.5 * (W0 + W1))]
        sg = vz / v
        for h, W in pts:
            rho, a = R.isa(h)
            T = drag(W, rho, v, math.sqrt(1 - sg * sg), S, cd0, cd2) + W * sg
            assert T * v <= p["max_power"] * (1 + 1e-7)
            assert v >= p["stall_margin"] * math.sqrt(2 * W / (rho * S * p["cl_max"])) * (
                1 - 1e-7)
            assert v <= p["max_mach"] * a * (1 + 1e-9)
    for v in r["cruise_airspeed"]:
        rho, a = R.isa(p["cruise_altitude"])
        assert v <= p["max_mach"] * a * (1 + 1e-9)
        assert drag(Ws[nc], rho, v, 1.0, S, cd0, cd2) * v <= p["max_power"] * (1 + 1e-7)
    rate = r["climb_rate"]
    assert np.all(rate >= p["min_vertical_rate"] - 1e-9)
    assert np.all(rate <= p["max_climb_rate"] + 1e-9)
    sink = -r["descent_rate"]
    assert np.all(sink >= p["min_vertical_rate"] - 1e-9)
    assert np.all(sink <= p["max_descent_rate"] + 1e-9)


def test_limits_hold_at_every_node_in_nodes_mode(e_fan_x_small):
    p, _, r = e_fan_x_small
    assert r["success"]
    _check_limits(p, r, "nodes")
    assert r["node_constraint_min"] > -1e-7
    # the E-Fan X climbs at full power: the limit is active, not just respected
    assert np.max(r["segments"]["climb_power_node0"]) == pytest.approx(p["max_power"],
                                                                       rel=1e-6)


def test_limits_hold_at_the_midpoints_in_mid_mode(e_fan_x_small):
    p, r, nodes = e_fan_x_small
    assert r["success"]
    _check_limits(p, r, "mid")
    # mid mode relaxes the limits between the midpoints: never a worse DOC than nodes mode
    assert r["doc"] <= nodes["doc"]


def test_descent_glides_with_zero_thrust_where_its_rate_is_free():
    p = R.e430()
    r = R.whole_flight(p, climb_segments=12, cruise_segments=6, descent_segments=12)
    S, cd0, cd2 = p["wing_area"], p["cd0"], p["cd2"]
    W = p["initial_mass"] * p["gravity"]
    hd = r["descent_altitudes"]
    free = 0
    for i, (v, vz) in enumerate(zip(r["descent_airspeed"], r["descent_rate"])):
        s = -vz
        if not (p["min_vertical_rate"] + 1e-6 < s < p["max_descent_rate"] - 1e-6):
            continue
        free += 1
        rho, _ = R.isa(0.5 * (hd[i] + hd[i + 1]))
        sg = vz / v
        D = drag(W, rho, v, math.sqrt(1 - sg * sg), S, cd0, cd2)
        # the thrust D + W sin(gamma) at the segment's middle is (nearly) zero: a glide
        assert abs(D + W * sg) < 1e-2 * D
    assert free == len(r["descent_rate"])  # E430 glides all the way down
    # and the descent draws next to no energy (a tiny surplus straddling the kink)
    ph = r["phases"]["descent"]
    drag_work = W * (hd[0] - hd[-1])  # the potential energy released, for scale
    assert ph["energy_j"] < 1e-2 * drag_work


# --------------------------------------------------------------------------- (e) brute force


def _constant_phase_table(p, h_start, h_end, vs, rates, descent):
    """Cost, ground distance and feasibility of a constant (v, |vz|) climb or descent at
    constant weight (beta = 1), by fine composite quadrature in altitude."""
    S, cd0, cd2 = p["wing_area"], p["cd0"], p["cd2"]
    W = p["initial_mass"] * p["gravity"]
    k = p["electricity"] / p["eta"]
    V, Z = np.meshgrid(vs, rates, indexing="ij")
    n = 100 if descent else 25  # panels of 4 Gauss points (the descent's kink: more)
    edges = np.linspace(h_start, h_end, n + 1)
    xg, wg = np.polynomial.legendre.leggauss(4)
    mids = 0.5 * (edges[:-1] + edges[1:])
    half = 0.5 * (edges[1:] - edges[:-1])
    hq = (mids[:, None] + half[:, None] * xg[None, :]).ravel()
    wq = (np.abs(half)[:, None] * wg[None, :]).ravel()
    rho_q, _ = R.isa(hq)
    sg = (-Z if descent else Z) / V
    cg = np.sqrt(1 - sg * sg)
    dh = abs(h_end - h_start)
    # integral over altitude of the thrust
    int_T = np.zeros_like(V)
    for rho, w in zip(rho_q, wq):
        T = drag(W, rho, V, cg, S, cd0, cd2) + W * sg
        int_T += w * (np.maximum(T, 0.0) if descent else T)
    # dt = dh / |vz|: cost = C_t dh/|vz| + k v int(T) / |vz|
    cost = p["time_cost"] * dh / Z + k * V * int_T / Z
    dist = V * cg * dh / Z
    ok = np.ones_like(V, dtype=bool)
    for h in np.linspace(h_start, h_end, 41):
        rho, _ = R.isa(h)
        T = drag(W, rho, V, cg, S, cd0, cd2) + W * sg
        ok &= T * V <= p["max_power"] * (1 + 1e-9)
        ok &= V >= p["stall_margin"] * np.sqrt(2 * W / (rho * S * p["cl_max"])) * (1 - 1e-9)
    return cost, dist, ok


def _cruise_optimum(p):
    """The all-electric cruise at constant weight: the quartic's minimizer clamped into the
    feasible speeds (f is unimodal), the upper end from D(v) v = max_power."""
    rho, _ = R.isa(p["cruise_altitude"])
    W = p["initial_mass"] * p["gravity"]
    v_star, f = cruise_closed_form(p, rho, W)

    def excess(v):
        return drag(W, rho, v, 1.0, p["wing_area"], p["cd0"], p["cd2"]) * v - p["max_power"]

    if excess(v_star) > 0:
        v_star = brentq(excess, 30.0, v_star, xtol=1e-12)
    stall = p["stall_margin"] * math.sqrt(2 * W / (rho * p["wing_area"] * p["cl_max"]))
    assert v_star > stall
    return v_star, f


def _brute_force(p, vs, climb_rates, sink_rates):
    v_star, f = _cruise_optimum(p)
    fstar = f(v_star)
    cc, xc, okc = _constant_phase_table(p, p["departure_elevation"], p["cruise_altitude"],
                                        vs, climb_rates, False)
    cd, xd, okd = _constant_phase_table(p, p["cruise_altitude"], p["destination_elevation"],
                                        vs, sink_rates, True)
    # DOC = climb + descent + f* (X - x_climb - x_descent): separable
    jc = np.where(okc, cc - fstar * xc, np.inf)
    jd = np.where(okd, cd - fstar * xd, np.inf)
    ic = np.unravel_index(np.argmin(jc), jc.shape)
    id_ = np.unravel_index(np.argmin(jd), jd.shape)
    assert xc[ic] + xd[id_] <= p["distance"]  # the cruise exists at the grid optimum
    return jc[ic] + jd[id_] + fstar * p["distance"], v_star


@pytest.mark.parametrize("case", ["e430", "air_taxi"])
def test_nlp_is_not_worse_than_a_grid_search(case):
    p = R.EXAMPLES[case]()
    p.update(vtol=None, hover=None, distance=100e3)
    vs = np.linspace(15.0, 140.0, 626)
    climb_rates = np.linspace(p["min_vertical_rate"], p["max_climb_rate"], 41)
    sink_rates = np.linspace(p["min_vertical_rate"], p["max_descent_rate"], 41)
    grid, v_star = _brute_force(p, vs, climb_rates, sink_rates)
    # one constant-control segment per phase, limits at both ends: the grid's own space
    # (its descent's glide kink integrated finely: 64 RK4 steps)
    one = R.whole_flight(p, climb_segments=1, cruise_segments=1, descent_segments=1,
                         path_constraints="nodes", descent_substeps=64)
    assert one["success"]
    assert one["cruise_airspeed"][0] == pytest.approx(v_star, rel=1e-6)
    # the NLP's constant controls flown with the grid's own (fine) quadrature
    cc, xc, okc = _constant_phase_table(p, p["departure_elevation"], p["cruise_altitude"],
                                        one["climb_airspeed"], one["climb_rate"], False)
    cd, xd, okd = _constant_phase_table(p, p["cruise_altitude"], p["destination_elevation"],
                                        one["descent_airspeed"], -one["descent_rate"], True)
    assert okc[0, 0] and okd[0, 0]
    x_cruise = p["distance"] - xc[0, 0] - xd[0, 0]
    assert x_cruise == pytest.approx(one["cruise_distance"], rel=1e-9)
    flown = cc[0, 0] + cd[0, 0] + x_cruise * _cruise_optimum(p)[1](one["cruise_airspeed"][0])
    assert one["doc"] == pytest.approx(flown, rel=1e-7)
    assert flown <= grid * (1 + 1e-6)  # not worse than the grid's best
    assert flown >= grid * (1 - 3e-4)  # and the grid is fine enough to come close
    full = R.whole_flight(p, climb_segments=12, cruise_segments=4, descent_segments=12)
    assert full["success"]
    assert full["doc"] <= one["doc"] * (1 + 1e-9)
