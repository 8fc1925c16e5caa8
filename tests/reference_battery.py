"""Independent reference for cruise with a battery model (not used by the package).

Level cruise at constant altitude over a fixed ground distance in still air, with the
airspeed ``v(r)`` along the route (``r`` = distance flown) as the control and the weight
``W`` [N] and the battery charge ``Q`` [C] as the states. Everything is written out here
from the model statement, without calling the package's physics:

- lift = weight, ``CL = 2 W / (rho S v^2)``; drag ``D = rho S v^2 / 2 (cd0 + dCD_wave +
  cd2 CL^2)``; optional Korn wave drag ``dCD_wave = 20 (M - Mcrit)^4`` for ``M > Mcrit``
  with ``Mcrit = kA/cos L - tc/cos^2 L - CL/(10 cos^3 L) - (0.1/80)^(1/3)``, ``M = v / a``;
- a fraction ``beta`` of the thrust power is electric: terminal power ``P = beta D v / eta``;
  the fuel burns weight at ``dW/dt = -g tsfc (1 - beta) D``;
- battery: ``soc = Q / q_capacity``, open-circuit voltage ``V_oc(soc)`` and internal
  resistance ``R(soc)`` by linear interpolation of tables (linear extrapolation outside
  them; a one-value table is a constant), current = the smaller root of ``P = (V_oc - I R)
  I``, written as ``I = 2 P / (V_oc + sqrt(V_oc^2 - 4 R P))`` (stable, and ``P / V_oc`` at
  ``R = 0``), ``dQ/dt = -I``, chemical power ``P_chem = V_oc I`` (loss ``I^2 R = P_chem -
  P``);
- DOC = integral of ``c_time + (c_elec + wear_per_joule) P_chem + c_fuel e / g (fuel weight
  rate)`` over time + the Woehler term ``pack_price (d / at_depth)^exponent / cycle_life``,
  ``d = max(soc(0) - soc(final), 0)``.

How it works. The profile is piecewise linear in distance: ``n + 1`` airspeeds at the nodes
of ``n`` equal segments (``kind="linear"``, the default). A smooth optimum is then
approximated to O(h^2) in the airspeeds, so the DOC (stationary at the optimum) is in error
by O(h^4): much better per unknown than a piecewise-constant profile (``kind="constant"``,
``n`` airspeeds, one per segment, O(h^2) in the DOC), which is kept for comparison with
tests/reference.py's exact piecewise-constant transcription. Inside each segment ``W``,
``Q``, the time and the energies are integrated in distance with ``substeps`` classical RK4
steps (``dy/dr = rate / v``); the states vary slowly, so this is exact to ~1e-12 relative.

The solver minimizes the DOC over the airspeeds with SLSQP. The gradients (of the DOC and
of every constraint) are exact to rounding, by the complex step: the model is written with
analytic operations only (branches are taken on real parts), so a batch of profiles, each
with an imaginary perturbation ``1e-30 i`` of one airspeed, is integrated at once as one
vectorized complex computation, and ``Im(f) / 1e-30`` is the derivative. Path constraints
are imposed at every RK4 point (segment ends and substep ends: the weight falls and, at the
same power, the current rises as the charge falls, so the binding point can be anywhere on
the route):

- stall: ``v >= stall_margin sqrt(2 W / (rho S cl_max))`` at the local weight;
- ``v <= v_max`` (a bound on the node airspeeds, exact for a linear profile);
- current ``I <= max_current``;
- power: ``4 R P <= V_oc^2`` (checked whenever ``R > 0`` somewhere);
- reserve: final charge ``>= reserve_charge`` (always imposed, default 0).

Accuracy and cost: the optima of these cruise problems are nearly linear in distance, so the
piecewise-linear DOC agrees to ~1e-12 relative from n = 4 to 128 (tests/cruise/
test_reference_battery.py shows the piecewise-constant optima converging as 1/n^2 onto it);
with a current limit binding part-way (a kink in the profile) the error is still < 1e-8 at
n = 16. The airspeeds are limited by the optimizer's tolerance on a flat optimum, ~1e-6
relative. A solve takes ~0.2-1.5 s at the default n = 32 on one core (it is O(n^2): n
profiles integrated over n segments per gradient).

The keys of the problem dict ``p`` (SI units, USD for money; ``None`` switches a feature off):

=================  ==========================================================================
distance           ground distance [m]
w0                 initial weight [N]
q0                 initial battery charge [C]
q_capacity         charge capacity [C] (soc = Q / q_capacity); see capacity_from_energy
rho                air density [kg/m^3]
S                  wing area [m^2]
cd0, cd2           zero-lift and induced drag coefficients [-] (CD = cd0 + cd2 CL^2)
tsfc               thrust-specific fuel consumption [kg/(N s)]
beta               hybridization: electric fraction of the thrust power [-], 0..1
eta                electrical efficiency, thrust power / terminal power [-]
g                  gravity [m/s^2]
heating_value      fuel heating value [J/kg]
ocv_soc            soc points of the open-circuit voltage table [-], increasing (or one value)
ocv_volts          open-circuit voltages at those points [V]
resistance         internal resistance [ohm]: a float, or (soc list, ohm list); default 0
max_current        current limit [A] or None (default)
wave               None (default) or dict(sweep [rad], tc [-], ka [-], speed_of_sound [m/s])
c_time             time cost [USD/s]
c_elec             electricity price [USD/J of chemical energy drawn]
c_fuel             fuel price [USD/J of fuel energy]
wear_per_joule     battery wear [USD/J of chemical throughput]; default 0
woehler            None (default) or dict(pack_price [USD], cycle_life [cycles at at_depth],
                   at_depth [-], exponent [-])
cl_max             maximum lift coefficient [-] or None (default: no stall limit)
stall_margin       minimum airspeed / stall speed [-]; default 1.2
v_max              maximum airspeed [m/s] or None (default)
reserve_charge     minimum final charge [C]; default 0
=================  ==========================================================================
"""

from __future__ import annotations

import math

import numpy as np
from scipy.optimize import minimize, minimize_scalar

KWH = 3.6e6  # [J]
AH = 3600.0  # [C]
STEP = 1e-30  # complex-step size (relative to the scaled airspeeds, which are ~1)

DEFAULTS = dict(resistance=0.0, max_current=None, wave=None, wear_per_joule=0.0, woehler=None,
                cl_max=None, stall_margin=1.2, v_max=None, reserve_charge=0.0, c_fuel=0.0,
                heating_value=0.0, tsfc=0.0)


def _params(p):
    q = dict(DEFAULTS)
    q.update(p)
    return q


def capacity_from_energy(energy_J, ocv_soc, ocv_volts):
    """Charge capacity [C] such that the integral of V_oc over the charge, from empty to full,
    equals ``energy_J``: energy / (mean of the piecewise-linear V_oc over soc in [0, 1]), the
    mean by the trapezoid rule on the table's points (exact for a piecewise-linear table)."""
    xs = np.asarray(ocv_soc, dtype=float).ravel()
    vs = np.asarray(ocv_volts, dtype=float).ravel()
    if vs.size == 1:
        return float(energy_J) / float(vs[0])
    grid = np.unique(np.concatenate([[0.0, 1.0], xs[(xs > 0.0) & (xs < 1.0)]]))
    vals = _interp_real(grid, xs, vs)
    mean = float(np.sum(0.5 * (vals[1:] + vals[:-1]) * np.diff(grid)))
    return float(energy_J) / mean


def _interp_real(x, xs, fs):
    return np.real(_interp(np.asarray(x, dtype=float), xs, fs))


def _interp(x, xs, fs):
    """Linear interpolation of the table (xs, fs) at x (complex allowed: the segment is chosen
    by the real part, and the value is affine in x), extrapolated linearly beyond the ends."""
    if len(xs) == 1:
        return float(fs[0])
    if len(xs) == 2:
        return fs[0] + (fs[1] - fs[0]) / (xs[1] - xs[0]) * (x - xs[0])
    k = np.searchsorted(xs, np.real(x), side="right") - 1
    k = np.minimum(np.maximum(k, 0), len(xs) - 2)
    slope = (fs[k + 1] - fs[k]) / (xs[k + 1] - xs[k])
    return fs[k] + slope * (x - xs[k])


def _current(power, voc, resistance):
    """The smaller root of ``power = (voc - I R) I``. Where the power exceeds ``voc^2 / (4 R)``
    (no real root: not drawable) the discriminant is clipped to 0, giving ``I = 2 P / voc``,
    continuous and still increasing with the power, so that a solver that steps there sees a
    higher cost and the power constraint; the power ratio reported flags such profiles. A seam
    for the planted-bug tests."""
    disc = voc * voc - 4.0 * resistance * power
    disc = np.where(np.real(disc) > 0.0, disc, 1e-300)
    return 2.0 * power / (voc + np.sqrt(disc))


def _wear_power(p_terminal, p_chem):
    """The power that the throughput wear is charged on (chemical). A planted-bug seam."""
    return p_chem


def _elec_power(p_terminal, p_chem):
    """The power that the electricity is charged on (chemical). A planted-bug seam."""
    return p_chem


class _Model:
    """The problem's constants, and the vectorized rates over a batch of profiles."""

    def __init__(self, p):
        p = _params(p)
        self.p = p
        self.A = 0.5 * p["rho"] * p["S"]
        self.ocv_x = np.atleast_1d(np.asarray(p["ocv_soc"], dtype=float))
        self.ocv_f = np.atleast_1d(np.asarray(p["ocv_volts"], dtype=float))
        res = p["resistance"]
        if isinstance(res, (int, float)):
            self.res_x, self.res_f = np.array([0.0]), np.array([float(res)])
        else:
            self.res_x = np.atleast_1d(np.asarray(res[0], dtype=float))
            self.res_f = np.atleast_1d(np.asarray(res[1], dtype=float))
        self.has_r = bool(np.any(self.res_f > 0.0))
        self.sigma = p["g"] * p["tsfc"] * (1.0 - p["beta"])
        w = p["wave"]
        if w is not None:
            c = math.cos(w["sweep"])
            self.korn0 = w["ka"] / c - w["tc"] / c**2 - (0.1 / 80.0) ** (1.0 / 3.0)
            self.korn1 = 1.0 / (10.0 * c**3)
            self.a_sound = w["speed_of_sound"]

    def point(self, v, W, Q):
        """Everything at one point: drag, terminal power, current, OCV, R, fuel weight rate."""
        p = self.p
        qS = self.A * v * v
        cl = W / qS
        cd = p["cd0"] + p["cd2"] * cl * cl
        if p["wave"] is not None:
            x = v / self.a_sound - (self.korn0 - self.korn1 * cl)
            xp = np.where(np.real(x) > 0.0, x, 0.0)
            cd = cd + 20.0 * xp**4
        D = qS * cd
        P = p["beta"] * D * v / p["eta"]
        soc = Q / p["q_capacity"]
        voc = _interp(soc, self.ocv_x, self.ocv_f)
        R = _interp(soc, self.res_x, self.res_f)
        I = _current(P, voc, R)
        if not isinstance(voc, np.ndarray):
            voc = voc + 0.0 * P
        if not isinstance(R, np.ndarray):
            R = R + 0.0 * P
        return dict(D=D, P=P, I=I, voc=voc, R=R, soc=soc, fuel=self.sigma * D)

    def rates(self, v, y):
        """d/dr of (W, Q, t, E_chem, E_terminal, E_elec_priced, E_wear_priced)."""
        pt = self.point(v, y[0], y[1])
        pc = pt["voc"] * pt["I"]
        inv = 1.0 / v
        out = np.empty_like(y)
        out[0] = -pt["fuel"] * inv
        out[1] = -pt["I"] * inv
        out[2] = inv
        out[3] = pc * inv
        out[4] = pt["P"] * inv
        out[5] = _elec_power(pt["P"], pc) * inv
        out[6] = _wear_power(pt["P"], pc) * inv
        return out


def _speed_fn(speeds, kind, k, dl):
    """v(s) inside segment k, s in [0, dl], for a batch of profiles (rows)."""
    if kind == "linear":
        v0, v1 = speeds[:, k], speeds[:, k + 1]
        return lambda s: v0 + (v1 - v0) * (s / dl)
    vk = speeds[:, k]
    return lambda s: vk


def _integrate(model, speeds, kind, substeps):
    """Integrate a batch of profiles (shape (B, nodes)); returns the final state and the
    state and airspeed at every RK4 point (segment and substep ends)."""
    p = model.p
    B = speeds.shape[0]
    n = speeds.shape[1] - 1 if kind == "linear" else speeds.shape[1]
    dl = p["distance"] / n
    h = dl / substeps
    y = np.zeros((7, B), dtype=speeds.dtype)
    y[0] = p["w0"]
    y[1] = p["q0"]
    pts_y, pts_v, pts_r = [], [], []
    for k in range(n):
        vf = _speed_fn(speeds, kind, k, dl)
        for j in range(substeps):
            s = j * h
            pts_y.append(y[:2].copy())
            pts_v.append(vf(s))
            pts_r.append(k * dl + s)
            k1 = model.rates(vf(s), y)
            k2 = model.rates(vf(s + h / 2), y + (h / 2) * k1)
            k3 = model.rates(vf(s + h / 2), y + (h / 2) * k2)
            k4 = model.rates(vf(s + h), y + h * k3)
            y = y + (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4)
        if kind == "constant":  # the left limit at the segment's end is a point of its own
            pts_y.append(y[:2].copy())
            pts_v.append(vf(dl))
            pts_r.append((k + 1) * dl)
    if kind == "linear":
        pts_y.append(y[:2].copy())
        pts_v.append(speeds[:, -1])
        pts_r.append(p["distance"])
    return y, np.array(pts_y), np.array(pts_v), np.array(pts_r)


def _totals(model, y, pts_y, pts_v):
    """The DOC breakdown, the path-point quantities, for a batch (arrays over the batch)."""
    p = model.p
    W, Q, t, e_chem, e_term, e_elec, e_wear = y
    doc_time = p["c_time"] * t
    doc_energy = p["c_elec"] * e_elec
    doc_wear = p["wear_per_joule"] * e_wear
    fuel_weight = p["w0"] - W
    doc_fuel = p["c_fuel"] * p["heating_value"] / p["g"] * fuel_weight
    wo = p["woehler"]
    if wo is None:
        doc_woehler = 0.0 * W
    else:
        d = (p["q0"] - Q) / p["q_capacity"]
        d = np.where(np.real(d) > 0.0, d, 1e-300)
        doc_woehler = wo["pack_price"] * (d / wo["at_depth"]) ** wo["exponent"] / wo["cycle_life"]
    doc = doc_time + doc_energy + doc_wear + doc_fuel + doc_woehler
    pt = model.point(pts_v, pts_y[:, 0], pts_y[:, 1])  # shape (points, B)
    return dict(doc=doc, doc_time=doc_time, doc_energy=doc_energy, doc_wear_throughput=doc_wear,
                doc_wear_woehler=doc_woehler, doc_fuel=doc_fuel, time=t, final_weight=W,
                final_charge=Q, chem_energy=e_chem, terminal_energy=e_term,
                loss_energy=e_chem - e_term, fuel_weight=fuel_weight), pt


def doc_of_profile(speeds, p, *, kind="linear", substeps=2):
    """DOC [USD] and totals of an airspeed profile.

    ``kind="linear"``: ``speeds`` are the n + 1 node airspeeds [m/s] of n equal segments, v
    linear in distance in between; ``kind="constant"``: n airspeeds, one per segment.
    Returns floats doc, doc_time, doc_energy (electricity, on chemical energy),
    doc_wear_throughput, doc_wear_woehler, doc_fuel [USD], time [s], final_weight [N],
    final_charge [C], chem_energy, terminal_energy, loss_energy [J], fuel_weight [N],
    max_current [A], min_voltage (terminal, V_oc - I R) [V], max_power_ratio (4 R P / V_oc^2,
    <= 1 to be drawable), and arrays over the RK4 points (segment and substep ends; for a
    constant profile both limits at each node): r [m], v [m/s], weight [N], charge [C], soc,
    current [A], voltage (terminal) [V], ocv [V], power (terminal) [W], power_ratio; and
    speeds (the input).
    """
    model = _Model(p)
    sp = np.asarray(speeds, dtype=float)[None, :]
    y, pts_y, pts_v, pts_r = _integrate(model, sp, kind, substeps)
    tot, pt = _totals(model, y, pts_y, pts_v)
    out = {k: float(v[0]) for k, v in tot.items()}
    cur = pt["I"][:, 0]
    volt = (pt["voc"] - pt["I"] * pt["R"])[:, 0]
    ratio = np.real(4.0 * pt["R"] * pt["P"] / pt["voc"] ** 2)[:, 0]
    out.update(max_current=float(cur.max()), min_voltage=float(volt.min()),
               max_power_ratio=float(ratio.max()), power_ratio=ratio,
               r=pts_r, v=pts_v[:, 0], weight=pts_y[:, 0, 0], charge=pts_y[:, 1, 0],
               soc=pt["soc"][:, 0], current=cur, voltage=volt, ocv=pt["voc"][:, 0],
               power=pt["P"][:, 0], speeds=np.asarray(speeds, dtype=float))
    return out


def _point_cost_per_metre(model, v, W, Q):
    """The instantaneous cost per metre at (W, Q), Woehler left out: for the initial guess."""
    p = model.p
    pt = model.point(np.atleast_1d(v), np.atleast_1d(W), np.atleast_1d(Q))
    pc = pt["voc"] * pt["I"]
    c = (p["c_time"] + (p["c_elec"] + p["wear_per_joule"]) * pc
         + p["c_fuel"] * p["heating_value"] / p["g"] * pt["fuel"]) / v
    return float(np.real(c[0]))


def _stall_speed(p, W):
    return p["stall_margin"] * math.sqrt(2.0 * W / (p["rho"] * p["S"] * p["cl_max"]))


def solve_reference(p, n=32, v_guess=None, *, kind="linear", substeps=2, ftol=1e-13,
                    maxiter=400):
    """Minimize the DOC over the airspeed profile (n segments) with SLSQP.

    ``v_guess``: a scalar or an array of the profile's length [m/s]; default: the minimizer
    of the instantaneous cost per metre at the initial state, within the airspeed limits.
    Returns doc_of_profile's dict of the optimum, plus ``speeds`` (the optimal profile),
    ``nodes_r`` (the node or segment-centre distances [m]), ``binding`` (the active
    constraints: for stall, v_max, current and power, the list of the route points r [m]
    where they bind to 1e-6 relative; for the reserve, a bool), ``result`` (scipy's), ``n``,
    ``kind``. The solve is checked: it raises RuntimeError if SLSQP did not converge.
    """
    pp = _params(p)
    model = _Model(pp)
    nv = n + 1 if kind == "linear" else n
    lo = 1e-3
    if pp["cl_max"] is not None:
        lo = max(lo, _stall_speed(pp, pp["w0"]) * 0.5)
    hi = pp["v_max"] if pp["v_max"] is not None else np.inf
    if v_guess is None:
        top = hi if np.isfinite(hi) else 2000.0
        bot = _stall_speed(pp, pp["w0"]) if pp["cl_max"] is not None else 1.0
        r = minimize_scalar(lambda v: _point_cost_per_metre(model, v, pp["w0"], pp["q0"]),
                            bounds=(bot, top), method="bounded", options={"xatol": 1e-6})
        v_guess = float(r.x)
    guess = np.broadcast_to(np.asarray(v_guess, dtype=float), (nv,)).copy()
    scale = float(np.mean(guess))
    base = doc_of_profile(guess, pp, kind=kind, substeps=substeps)["doc"]
    base = abs(base) if base != 0 else 1.0
    qscale = pp["q_capacity"]

    cache = {}

    def evaluate(x):
        key = x.tobytes()
        if key in cache:
            return cache[key]
        sp = np.tile(x.astype(complex), (nv, 1)) + 1j * STEP * np.eye(nv)
        sp = sp * scale
        y, pts_y, pts_v, _ = _integrate(model, sp, kind, substeps)
        tot, pt = _totals(model, y, pts_y, pts_v)
        cons = []
        if pp["cl_max"] is not None:
            vs = pp["stall_margin"] * np.sqrt(2.0 * pts_y[:, 0] / (pp["rho"] * pp["S"]
                                                                  * pp["cl_max"]))
            cons.append(pts_v / vs - 1.0)
        if pp["max_current"] is not None:
            cons.append(1.0 - pt["I"] / pp["max_current"])
        if model.has_r:
            cons.append(1.0 - 4.0 * pt["R"] * pt["P"] / pt["voc"] ** 2)
        cons.append(((y[1] - pp["reserve_charge"]) / qscale)[None, :])
        c = np.concatenate(cons, axis=0)  # shape (m, nv)
        f = tot["doc"] / base
        out = (float(np.real(f[0])), np.imag(f) / STEP, np.real(c[:, 0]), np.imag(c) / STEP)
        cache.clear()
        cache[key] = out
        return out

    x0 = guess / scale
    bounds = [(lo / scale, hi / scale if np.isfinite(hi) else None)] * nv
    res = minimize(lambda x: evaluate(x)[0], x0, jac=lambda x: evaluate(x)[1],
                   method="SLSQP", bounds=bounds,
                   constraints=[dict(type="ineq", fun=lambda x: evaluate(x)[2],
                                     jac=lambda x: evaluate(x)[3])],
                   options=dict(ftol=ftol, maxiter=maxiter))
    if not res.success:
        raise RuntimeError(f"SLSQP did not converge: {res.message}")
    speeds = res.x * scale
    out = doc_of_profile(speeds, pp, kind=kind, substeps=substeps)
    out["result"] = res
    out["n"] = n
    out["kind"] = kind
    dl = pp["distance"] / n
    out["nodes_r"] = (np.arange(nv) * dl if kind == "linear" else (np.arange(nv) + 0.5) * dl)
    tol = 1e-6
    binding = {}
    if pp["cl_max"] is not None:
        ratio = out["v"] / (pp["stall_margin"] * np.sqrt(2.0 * out["weight"] / (
            pp["rho"] * pp["S"] * pp["cl_max"]))) - 1.0
        binding["stall"] = list(out["r"][ratio < tol])
    if pp["v_max"] is not None:
        binding["v_max"] = list(out["nodes_r"][speeds > pp["v_max"] * (1 - tol)])
    if pp["max_current"] is not None:
        binding["current"] = list(out["r"][out["current"] > pp["max_current"] * (1 - tol)])
    if model.has_r:
        binding["power"] = list(out["r"][out["power_ratio"] > 1.0 - tol])
    binding["reserve"] = bool(out["final_charge"] < pp["reserve_charge"] + tol * qscale)
    out["binding"] = binding
    return out
