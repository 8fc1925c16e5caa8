"""Tests of tests/reference_battery.py, each against something independent of it.

- constant voltage, R = 0: tests/reference.py's exact piecewise-constant transcription
  (an older, independent implementation of the paper's model), and the closed-form optimum
  of the all-electric case, ``v^4 - c_t v / (2 a A) - K W^2 / A = 0``;
- an affine open-circuit voltage at R = 0: the final charge from ``integral V_oc dQ = E``;
- R > 0: the current is the smaller root of ``P = (V - I R) I``, losses = chemical -
  terminal energy, the optimum against a scalar minimization written here, and the power
  limit ``V^2 / (4 R)`` binding where only time is paid for;
- the wave drag, the wear terms and capacity_from_energy against formulas written here;
- convergence in n (piecewise-constant O(h^2) with Richardson extrapolation onto the
  piecewise-linear optimum), with a current limit that binds part-way;
- planted bugs (wrong root, wear on terminal energy, losses ignored) move the DOC by far
  more than the reference's accuracy.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import quad, solve_ivp
from scipy.optimize import brentq, minimize_scalar

import tests.reference_battery as rb
from tests.reference import solve_transcription, transcription_doc
from tests.reference_battery import KWH, capacity_from_energy, doc_of_profile, solve_reference

WAVE = dict(sweep=math.radians(15.0), tc=0.13, ka=0.87, speed_of_sound=299.5)
WOEHLER = dict(pack_price=20000.0, cycle_life=2000.0, at_depth=0.8, exponent=1.5)


def efanx(**kw):
    """The paper's E-Fan X case (hybrid, constant 3000 V, R = 0)."""
    p = dict(distance=450e3, w0=430e3, q0=1.516e6, q_capacity=1560 * KWH / 3000.0,
             rho=0.4135, S=77.3, cd0=0.028, cd2=0.026, tsfc=2.55e-5, beta=0.25, eta=0.9,
             g=9.8, heating_value=11.94 * KWH, ocv_soc=[0.0], ocv_volts=[3000.0],
             resistance=0.0, c_time=0.5, c_elec=0.06 / KWH, c_fuel=0.115 / KWH)
    p.update(kw)
    return p


def e430(**kw):
    """Yuneec E430, all-electric, affine OCV 118 -> 142 V, R = 0.08 ohm."""
    p = dict(distance=10.73e3, w0=4600.0, q0=360000.0,
             q_capacity=capacity_from_energy(13.32 * KWH, [0.0, 1.0], [118.0, 142.0]),
             rho=1.2, S=11.37, cd0=0.035, cd2=0.009, tsfc=0.0, beta=1.0, eta=0.7, g=9.8,
             heating_value=0.0, ocv_soc=[0.0, 1.0], ocv_volts=[118.0, 142.0],
             resistance=0.08, c_time=0.0005, c_elec=0.06 / KWH, c_fuel=0.0)
    p.update(kw)
    return p


def transcription_params(p):
    return {k: p[k] for k in ("distance", "w0", "rho", "S", "cd0", "cd2", "tsfc", "beta", "eta",
                              "g", "c_time", "c_elec", "c_fuel", "heating_value")} | {
        "U": p["ocv_volts"][0]}


# --- 1. constant voltage, R = 0 -------------------------------------------------------------


def test_constant_profile_matches_the_exact_transcription():
    p = efanx()
    speeds = np.linspace(270.0, 240.0, 12) + 5.0 * np.sin(np.arange(12))
    mine = doc_of_profile(speeds, p, kind="constant")
    doc, tot = transcription_doc(speeds, **transcription_params(p))
    assert mine["doc"] == pytest.approx(doc, rel=1e-12)
    assert mine["final_weight"] == pytest.approx(tot["final_weight"], rel=1e-13)
    assert mine["time"] == pytest.approx(tot["time"], rel=1e-13)
    assert mine["chem_energy"] == pytest.approx(tot["energy"], rel=1e-12)
    assert p["q0"] - mine["final_charge"] == pytest.approx(tot["charge"], rel=1e-12)
    assert mine["loss_energy"] == pytest.approx(0.0, abs=1e-6 * tot["energy"])


def test_hybrid_optimum_matches_the_transcription_extrapolated():
    """The old transcription converges as 1/n^2 from above; its Richardson extrapolation
    from n = 10, 20 and the piecewise-linear optimum agree to ~1e-9."""
    p = efanx()
    par = transcription_params(p)
    d10, _, _ = solve_transcription(10, par, 258.0)
    d20, s20, _ = solve_transcription(20, par, 258.0)
    extrapolated = d20 + (d20 - d10) / 3.0
    ref = solve_reference(p, n=16)
    assert ref["doc"] < d20 < d10
    assert ref["doc"] == pytest.approx(extrapolated, rel=1e-8)
    assert ref["doc"] == pytest.approx(2509.27143879, rel=1e-10)
    # the segment-centre airspeeds of the transcription lie on the reference's line
    centres = (np.arange(20) + 0.5) / 20 * p["distance"]
    line = np.interp(centres, ref["nodes_r"], ref["speeds"])
    assert np.max(np.abs(s20 / line - 1.0)) < 2e-4


def test_all_electric_constant_voltage_closed_form():
    # R = 0 and a constant voltage: the optimum is constant and solves the quartic
    p = e430(ocv_soc=[0.0], ocv_volts=[130.0], resistance=0.0, q_capacity=4e5)
    A = 0.5 * p["cd0"] * p["rho"] * p["S"]
    K = 2.0 * p["cd2"] / (p["rho"] * p["S"])
    a = p["c_elec"] * p["beta"] / p["eta"]
    W = p["w0"]
    v = brentq(lambda v: v**4 - p["c_time"] / (2 * a * A) * v - K * W * W / A, 1.0, 300.0)
    doc = p["distance"] * (p["c_time"] / v + a * (A * v * v + K * W * W / (v * v)))
    ref = solve_reference(p, n=4)
    assert np.max(np.abs(ref["speeds"] / v - 1.0)) < 1e-5
    assert ref["doc"] == pytest.approx(doc, rel=1e-11)
    # an affine OCV does not change the optimum at R = 0 (the energy is priced, not charge),
    # and the final charge solves integral V_oc dQ = E
    q = capacity_from_energy(13.32 * KWH, [0.0, 1.0], [118.0, 142.0])
    affine = solve_reference(dict(p, ocv_soc=[0.0, 1.0], ocv_volts=[118.0, 142.0],
                                  q_capacity=q), n=4)
    assert np.max(np.abs(affine["speeds"] / v - 1.0)) < 1e-5
    assert affine["doc"] == pytest.approx(doc, rel=1e-11)
    E = affine["chem_energy"]
    k = 24.0 / q
    C = 118.0 * p["q0"] + 0.5 * k * p["q0"] ** 2 - E
    qf = (-118.0 + math.sqrt(118.0**2 + 2.0 * k * C)) / k
    assert affine["final_charge"] == pytest.approx(qf, rel=1e-11)


def test_verdict_case_efanx_expensive_electricity():
    ref = solve_reference(efanx(c_elec=5000.0 / KWH, cl_max=1.6, stall_margin=1.2), n=8)
    assert ref["doc"] == pytest.approx(3.9748e6, rel=1e-4)
    assert ref["speeds"][0] == pytest.approx(159.9, abs=0.05)
    assert ref["speeds"][-1] == pytest.approx(158.8, abs=0.05)
    assert ref["final_charge"] / 3600.0 == pytest.approx(156.3, abs=0.05)
    assert ref["binding"]["stall"] == []


def test_stall_limit_binding_all_along_closed_form():
    """At v = m v_stall(W) the lift coefficient is constant, CL = cl_max / m^2, so D = W / (L/D)
    and sqrt(W) falls linearly with distance: weight, time and energy in closed form."""
    p = efanx(c_elec=5000.0 / KWH, cl_max=1.3, stall_margin=1.2)
    ref = solve_reference(p, n=8)
    assert len(ref["binding"]["stall"]) == len(ref["r"])
    cl = p["cl_max"] / 1.2**2
    ld = cl / (p["cd0"] + p["cd2"] * cl * cl)
    c = 1.2 * math.sqrt(2.0 / (p["rho"] * p["S"] * p["cl_max"]))  # v = c sqrt(W)
    sigma = p["g"] * p["tsfc"] * (1 - p["beta"])
    k = sigma / (2 * ld * c)  # d sqrt(W) / dr = -k
    s0 = math.sqrt(p["w0"])
    sf = s0 - k * p["distance"]
    t = math.log(s0 / sf) / (c * k)
    energy = p["beta"] / (p["eta"] * ld) * (s0**3 - sf**3) / (3 * k)
    doc = (p["c_time"] * t + p["c_elec"] * energy
           + p["c_fuel"] * p["heating_value"] / p["g"] * (p["w0"] - sf * sf))
    assert ref["final_weight"] == pytest.approx(sf * sf, rel=1e-12)
    assert ref["time"] == pytest.approx(t, rel=1e-10)
    assert ref["chem_energy"] == pytest.approx(energy, rel=1e-10)
    assert ref["doc"] == pytest.approx(doc, rel=1e-10)
    np.testing.assert_allclose(ref["speeds"][[0, -1]], [c * s0, c * sf], rtol=1e-9)


def test_v_max_binding_with_wave_drag():
    """With wave drag the E-Fan X optimum is near 201 m/s; a v_max of 190 m/s binds all along,
    and the DOC is that of constant 190 m/s, integrated here with solve_ivp."""
    p = efanx(wave=WAVE, v_max=190.0)
    ref = solve_reference(p, n=4)
    np.testing.assert_allclose(ref["speeds"], 190.0, rtol=1e-12)
    assert len(ref["binding"]["v_max"]) == 5
    v, c = 190.0, math.cos(WAVE["sweep"])

    def rhs(r, y):
        cl = 2 * y[0] / (p["rho"] * p["S"] * v * v)
        dm = v / WAVE["speed_of_sound"] - (WAVE["ka"] / c - WAVE["tc"] / c**2
                                           - cl / (10 * c**3) - (0.1 / 80) ** (1 / 3))
        cd = p["cd0"] + p["cd2"] * cl * cl + 20 * max(dm, 0.0) ** 4
        D = 0.5 * p["rho"] * p["S"] * v * v * cd
        return [-p["g"] * p["tsfc"] * (1 - p["beta"]) * D / v, p["beta"] * D / p["eta"]]

    sol = solve_ivp(rhs, (0, p["distance"]), [p["w0"], 0.0], method="DOP853", rtol=1e-13,
                    atol=1e-9)
    wf, energy = sol.y[:, -1]
    doc = (p["c_time"] * p["distance"] / v + p["c_elec"] * energy
           + p["c_fuel"] * p["heating_value"] / p["g"] * (p["w0"] - wf))
    assert ref["doc"] == pytest.approx(doc, rel=1e-11)
    free = solve_reference(efanx(wave=WAVE), n=4)
    assert 195.0 < free["speeds"][-1] < free["speeds"][0] < 205.0
    assert free["doc"] < ref["doc"]


# --- 2. internal resistance -----------------------------------------------------------------


def test_current_is_the_smaller_root_and_losses_add_up():
    p = e430(ocv_soc=[0.0], ocv_volts=[130.0], resistance=0.15)
    out = doc_of_profile([40.0, 40.0], p)
    V, R = 130.0, 0.15
    assert 0.7 < out["max_power_ratio"] < 1.0  # a strong sag, still drawable
    I, P = out["current"], out["power"]
    np.testing.assert_allclose((V - I * R) * I, P, rtol=1e-12)
    big = (V + np.sqrt(V * V - 4 * R * P)) / (2 * R)  # the other root, also solves it
    np.testing.assert_allclose((V - big * R) * big, P, rtol=1e-9)
    assert np.all(I < V / (2 * R)) and np.all(big > V / (2 * R))
    np.testing.assert_allclose(out["voltage"], V - I * R, rtol=1e-14)
    assert out["min_voltage"] > V / 2
    # constant speed and weight: everything constant along the route
    t = p["distance"] / 40.0
    assert out["time"] == pytest.approx(t, rel=1e-13)
    assert out["chem_energy"] == pytest.approx(V * I[0] * t, rel=1e-12)
    assert out["loss_energy"] == pytest.approx(I[0] ** 2 * R * t, rel=1e-9)
    assert out["loss_energy"] == pytest.approx(out["chem_energy"] - P[0] * t, rel=1e-9)
    assert out["doc_energy"] == pytest.approx(p["c_elec"] * V * I[0] * t, rel=1e-12)


def test_resistance_optimum_against_a_scalar_minimization():
    V, R = 130.0, 0.15
    p = e430(ocv_soc=[0.0], ocv_volts=[V], resistance=R)
    A = 0.5 * p["rho"] * p["S"]

    def cost_per_metre(v):
        D = A * v * v * (p["cd0"] + p["cd2"] * (p["w0"] / (A * v * v)) ** 2)
        P = D * v / p["eta"]
        disc = V * V - 4 * R * P
        if disc < 0:
            return math.inf
        I = (V - math.sqrt(disc)) / (2 * R)
        return (p["c_time"] + p["c_elec"] * V * I) / v

    v_lim = brentq(lambda v: V * V - 4 * R * A * v**3 * (
        p["cd0"] + p["cd2"] * (p["w0"] / (A * v * v)) ** 2) / p["eta"], 30.0, 300.0)
    best = minimize_scalar(cost_per_metre, bounds=(10.0, v_lim), method="bounded",
                           options={"xatol": 1e-9})
    ref = solve_reference(p, n=4)
    assert np.max(np.abs(ref["speeds"] / best.x - 1.0)) < 1e-5
    assert ref["doc"] == pytest.approx(best.fun * p["distance"], rel=1e-11)
    assert ref["loss_energy"] > 0.0
    # the losses slow the optimum down (the R = 0 optimum is faster)
    fast = solve_reference(dict(p, resistance=0.0), n=4)
    assert fast["speeds"][0] > ref["speeds"][0] * 1.01


def test_power_limit_binds_when_only_time_is_paid():
    # no energy cost: fly as fast as the battery can deliver, P = V^2 / (4 R) all along
    V, R = 130.0, 0.25
    p = e430(ocv_soc=[0.0], ocv_volts=[V], resistance=R, c_elec=0.0)
    A = 0.5 * p["rho"] * p["S"]

    def power(v):
        return A * v**3 * (p["cd0"] + p["cd2"] * (p["w0"] / (A * v * v)) ** 2) / p["eta"]

    v_lim = brentq(lambda v: power(v) - V * V / (4 * R), 30.0, 300.0)
    ref = solve_reference(p, n=4, v_guess=40.0)
    np.testing.assert_allclose(ref["speeds"], v_lim, rtol=1e-8)
    assert len(ref["binding"]["power"]) == len(ref["r"])
    assert doc_of_profile([1.01 * v_lim] * 5, p)["max_power_ratio"] > 1.0


# --- the other model terms against formulas written here ------------------------------------


def test_wave_drag_korn():
    p = efanx(beta=1.0, eta=1.0, wave=WAVE)
    for v in (150.0, 210.0, 260.0):
        out = doc_of_profile([v, v], p)
        W = p["w0"]
        cl = 2 * W / (p["rho"] * p["S"] * v * v)
        c = math.cos(WAVE["sweep"])
        mcrit = (WAVE["ka"] / c - WAVE["tc"] / c**2 - cl / (10 * c**3)
                 - (0.1 / 80) ** (1 / 3))
        mach = v / WAVE["speed_of_sound"]
        cd = p["cd0"] + p["cd2"] * cl * cl + (20 * (mach - mcrit) ** 4 if mach > mcrit else 0)
        drag = 0.5 * p["rho"] * p["S"] * v * v * cd
        assert out["power"][0] == pytest.approx(drag * v, rel=1e-13)
    # slow enough: no wave drag at all
    slow = [150.0, 150.0]
    assert doc_of_profile(slow, p)["doc"] == doc_of_profile(slow, efanx(beta=1.0, eta=1.0))["doc"]


def test_wear_terms():
    p = e430(ocv_soc=[0.0], ocv_volts=[130.0], resistance=0.1, q_capacity=4e5,
             wear_per_joule=0.96 / KWH, woehler=WOEHLER)
    out = doc_of_profile([30.0, 30.0], p)
    assert out["doc_wear_throughput"] == pytest.approx(0.96 / KWH * out["chem_energy"], 1e-14)
    depth = out["chem_energy"] / 130.0 / 4e5  # constant V: charge = chemical energy / V
    assert out["doc_wear_woehler"] == pytest.approx(20000 * (depth / 0.8) ** 1.5 / 2000, 1e-11)
    total = (out["doc_time"] + out["doc_energy"] + out["doc_wear_throughput"]
             + out["doc_wear_woehler"] + out["doc_fuel"])
    assert out["doc"] == pytest.approx(total, rel=1e-15)
    assert out["doc_time"] == pytest.approx(p["c_time"] * p["distance"] / 30.0, rel=1e-13)


def test_capacity_from_energy():
    assert capacity_from_energy(13.32 * KWH, [0, 1], [118, 142]) == pytest.approx(
        13.32 * KWH / 130.0, rel=1e-15)
    assert capacity_from_energy(1000.0, [0.5], [100.0]) == pytest.approx(10.0)
    xs, vs = [0.0, 0.1, 0.8, 1.0], [100.0, 120.0, 130.0, 140.0]
    q = capacity_from_energy(5e6, xs, vs)
    assert quad(lambda Q: np.interp(Q / q, xs, vs), 0.0, q, points=[0.1 * q, 0.8 * q],
                epsabs=0, epsrel=1e-12)[0] == pytest.approx(5e6, rel=1e-10)


# --- 3. convergence in n --------------------------------------------------------------------


def test_convergence_in_n_constant_richardson_linear():
    """Piecewise-constant optima converge as 1/n^2 (the error falls 4x per doubling), and
    their Richardson extrapolation lands on the piecewise-linear optimum, which is converged
    to ~1e-12 already at small n for these smooth optima."""
    p = e430(woehler=WOEHLER)
    lin = [solve_reference(p, n=n)["doc"] for n in (4, 16)]
    assert lin[0] == pytest.approx(lin[1], rel=1e-11)
    const = [solve_reference(p, n=n, kind="constant")["doc"] for n in (2, 4, 8)]
    errors = [c - lin[1] for c in const]
    assert all(e > 0 for e in errors)
    ratios = [errors[0] / errors[1], errors[1] / errors[2]]
    assert ratios == pytest.approx([4.0, 4.0], rel=0.02)
    extrapolated = const[2] + (const[2] - const[1]) / 3.0
    assert extrapolated == pytest.approx(lin[1], rel=1e-11)


def test_convergence_with_a_current_limit_binding_part_way():
    """I_max = 113 A binds from ~3.9 km to the end of the E430 route (the current rises as
    the charge falls): the profile has a kink, and the piecewise-linear optimum still
    converges fast (errors shrinking as n doubles) to within 1e-8 at the default n."""
    free = solve_reference(e430(), n=8)
    assert free["current"][0] < 113.0 < free["max_current"]
    p = e430(max_current=113.0)
    sols = {n: solve_reference(p, n=n) for n in (4, 8, 16, 32)}
    best = sols[32]["doc"]
    errors = [sols[n]["doc"] - best for n in (4, 8, 16)]
    assert errors[0] > errors[1] > errors[2] > 0
    assert errors[2] < 1e-8 * best
    assert best > free["doc"]
    for s in sols.values():
        assert s["max_current"] < 113.0 * (1 + 1e-8)
    bind = sols[32]["binding"]["current"]
    assert 3000.0 < bind[0] < 4500.0 and bind[-1] == pytest.approx(p["distance"])
    assert sols[32]["speeds"][-1] < free["speeds"][-1] - 0.05


# --- 4. planted bugs ------------------------------------------------------------------------


def test_planted_bugs_are_detected(monkeypatch):
    """Each planted bug moves the DOC of the optimal profile, and the optimum of the buggy
    model, by far more than the reference's accuracy (its change from n = 8 to 16)."""
    p = e430(wear_per_joule=0.96 / KWH)
    good = solve_reference(p, n=8)
    accuracy = abs(good["doc"] - solve_reference(p, n=16)["doc"]) + 1e-10 * good["doc"]

    def larger_root(power, voc, resistance):
        return (voc + np.sqrt(voc * voc - 4.0 * resistance * power)) / (2.0 * resistance)

    def losses_ignored(power, voc, resistance):
        return power / voc

    bugs = {
        "wrong root": ("_current", larger_root, False),
        "losses ignored": ("_current", losses_ignored, True),
        "wear on terminal energy": ("_wear_power", lambda pt, pc: pt, True),
        "electricity on terminal energy": ("_elec_power", lambda pt, pc: pt, True),
    }
    for name, (seam, fn, solve) in bugs.items():
        with monkeypatch.context() as m:
            m.setattr(rb, seam, fn)
            same_profile = doc_of_profile(good["speeds"], p)["doc"]
            assert abs(same_profile - good["doc"]) > 1e4 * accuracy, name
            if solve:  # the buggy optimum is off too (the wrong root has none: no test)
                assert abs(solve_reference(p, n=8)["doc"] - good["doc"]) > 1e4 * accuracy, name
    # and with the seams restored, the reference is back
    assert doc_of_profile(good["speeds"], p)["doc"] == good["doc"]
