"""Independent references for the solver in wind (not used by the package).

Everything is written out here from the paper's model (eqs. 1-9, ``g`` in the fuel flow) and
the wind convention of issue 12, without calling the package's physics:

- the cost per ground metre at airspeed ``v``,
  ``g(v) = [C_t + C_i beta D v / eta + (C_f e / g - J_W) g S_fc (1 - beta) D] / V_g`` with
  ``D = C_D0 rho S v^2 / 2 + 2 C_D2 W^2 / (rho S v^2)`` and the ground speed of an aircraft
  that crabs to hold its track, ``V_g = sqrt(v^2 - w_c^2) - w_h`` (``w_h`` against the
  aircraft, ``w_c`` across the track);
- a direct transcription in a constant wind: the route is cut into N equal segments of
  constant airspeed. With a constant wind each segment also has a constant ground speed, so
  the weight equation ``dW/dx = -sigma D / V_g`` is again a Riccati equation
  ``dW/dx = -(alpha + gamma W^2)``, with ``alpha = sigma A v^2 / V_g`` and
  ``gamma = sigma K / (v^2 V_g)`` (in still air ``V_g = v``: tests/reference.py's
  ``alpha = sigma A v``, ``gamma = sigma K / v^3``), and it has the same closed form. The DOC
  of a piecewise-constant airspeed profile is then exact, and its minimum over the N airspeeds
  approaches the continuous optimum from above.
"""

from __future__ import annotations

import math

import numpy as np
from scipy.optimize import minimize

KNOT = 1852.0 / 3600.0  # [m/s], by the definition of the nautical mile (1852 m)


def ground_speed(v, headwind, crosswind):
    """``sqrt(v^2 - w_c^2) - w_h`` [m/s]: the aircraft's heading is turned into the crosswind
    so that its velocity over the ground lies along the track."""
    return math.sqrt(v * v - crosswind * crosswind) - headwind


def least_airspeed_with_headway(headwind, crosswind):
    """The airspeed at which ``V_g`` reaches 0: ``sqrt(w_h^2 + w_c^2)`` against a headwind
    (``v^2 - w_c^2 = w_h^2``), ``|w_c|`` otherwise (``sqrt`` defined) [m/s]."""
    return math.hypot(headwind, crosswind) if headwind > 0 else abs(crosswind)


def drag_force(v, w, p):
    """``D = C_D0 rho S v^2 / 2 + 2 C_D2 W^2 / (rho S v^2)`` [N] (paper eqs. 3-4)."""
    rs = p["rho"] * p["S"]
    return 0.5 * p["cd0"] * rs * v * v + 2.0 * p["cd2"] * w * w / (rs * v * v)


def cost_per_ground_metre(v, w, jw, headwind, crosswind, p):
    """The cost per ground metre to minimize pointwise [USD/m], from eq. (9) directly:
    (time cost + electricity + (fuel price - J_W) fuel weight rate) per second over ``V_g``."""
    d = drag_force(v, w, p)
    electric_power = p["beta"] * d * v / p["eta"]
    fuel_weight_rate = p["g"] * p["tsfc"] * (1.0 - p["beta"]) * d
    per_second = (p["c_time"] + p["c_elec"] * electric_power
                  + (p["c_fuel"] * p["heating_value"] / p["g"] - jw) * fuel_weight_rate)
    return per_second / ground_speed(v, headwind, crosswind)


def segment_in_wind(v, w0, length, headwind, crosswind, *, rho, S, cd0, cd2, tsfc, beta, eta,
                    g):
    """Exact flight of one constant-airspeed segment in a constant wind (``v`` and ``w0`` may
    be arrays of the same shape: many segments at once).

    ``dW/dx = -(alpha + gamma W^2)`` integrates (tangent subtraction formula, ``phi =
    sqrt(alpha gamma) L``, ``tau = tan(phi) / phi``) to
    ``W1 = (W0 - alpha L tau) / (1 + W0 gamma L tau)``; ``integral W^2 dx`` follows from
    ``W^2 = -(W' + alpha) / gamma`` and is written so that ``gamma = 0`` is no special case.

    Returns (final weight [N], time [s], battery energy [J], fuel weight [N]).
    """
    v = np.asarray(v, dtype=float)
    vg = np.sqrt(v * v - crosswind * crosswind) - headwind
    if not np.all(vg > 0):
        raise ValueError("no ground speed")
    A = 0.5 * cd0 * rho * S
    K = 2.0 * cd2 / (rho * S)
    sigma = g * tsfc * (1.0 - beta)
    alpha = sigma * A * v * v / vg
    gamma = sigma * K / (v * v * vg)
    L = length
    phi2 = alpha * gamma * L * L
    small = phi2 < 1e-6
    phi = np.sqrt(np.where(small, 1.0, phi2))
    tau = np.where(small, 1.0 + phi2 / 3.0 + 2.0 * phi2**2 / 15.0, np.tan(phi) / phi)
    # (tau - 1) / phi^2, by its series where phi is small
    kappa = np.where(small, 1.0 / 3.0 + 2.0 * phi2 / 15.0 + 17.0 * phi2**2 / 315.0,
                     (tau - 1.0) / np.where(small, 1.0, phi2))
    den = 1.0 + w0 * gamma * L * tau
    w1 = (w0 - alpha * L * tau) / den
    int_w2 = (w0 * w0 * L * tau + alpha * alpha * L**3 * kappa - alpha * L * L * w0 * tau) / den
    int_drag = A * v * v * L + K / (v * v) * int_w2  # integral of D over ground distance
    # Battery energy: beta / eta * integral of D v dt, and dt = dx / V_g.
    energy = beta / eta * v / vg * int_drag
    return w1, L / vg, energy, w0 - w1


def transcription_doc_wind(speeds, headwind, crosswind, *, distance, w0, rho, S, cd0, cd2,
                           tsfc, beta, eta, g, U, c_time, c_elec, c_fuel, heating_value):
    """DOC [USD] and totals of a piecewise-constant airspeed profile (equal segments, along the
    last axis of ``speeds``; leading axes are independent profiles) in a constant wind."""
    speeds = np.asarray(speeds, dtype=float)
    n = speeds.shape[-1]
    dl = distance / n
    w = np.full(speeds.shape[:-1], float(w0))
    t = energy = fuel = 0.0
    for j in range(n):
        w, dt, de, df = segment_in_wind(speeds[..., j], w, dl, headwind, crosswind, rho=rho,
                                        S=S, cd0=cd0, cd2=cd2, tsfc=tsfc, beta=beta, eta=eta,
                                        g=g)
        t = t + dt
        energy = energy + de
        fuel = fuel + df
    doc = c_time * t + c_elec * energy + c_fuel * heating_value / g * fuel
    return doc, {"time": t, "energy": energy, "charge": energy / U, "fuel_weight": fuel,
                 "final_weight": w}


def solve_transcription_wind(n, params, headwind, crosswind, v_start, bounds=None):
    """Minimize the transcribed DOC in a constant wind over n segment airspeeds, from the
    constant airspeed ``v_start`` [m/s] (L-BFGS-B on airspeeds scaled by ``v_start``, with a
    central-difference gradient evaluated as 2n profiles at once). ``bounds``: a (low, high)
    airspeed pair [m/s] for every segment; by default from just above the least airspeed with
    headway to 5 ``v_start``. Returns (DOC [USD], airspeeds [m/s], scipy's result)."""
    scale = float(v_start)
    lo = least_airspeed_with_headway(headwind, crosswind) * (1.0 + 1e-6) + 1e-6
    if bounds is None:
        bounds = (max(lo, 0.2 * scale), 5.0 * scale)
    base = float(transcription_doc_wind(np.full(n, scale), headwind, crosswind, **params)[0])
    step = 1e-6
    eye = np.eye(n) * step

    def f(x):
        return float(transcription_doc_wind(x * scale, headwind, crosswind, **params)[0]) / base

    def jac(x):
        probes = np.concatenate([x + eye, x - eye]) * scale
        # stay inside the bounds for the probes (the DOC is not defined below headway)
        probes = np.clip(probes, bounds[0], bounds[1])
        docs = transcription_doc_wind(probes, headwind, crosswind, **params)[0] / base
        width = (probes[:n] - probes[n:]).diagonal() / scale
        return (docs[:n] - docs[n:]) / width

    res = minimize(f, np.ones(n), jac=jac, method="L-BFGS-B",
                   bounds=[(bounds[0] / scale, bounds[1] / scale)] * n,
                   options={"ftol": 1e-15, "gtol": 1e-11, "maxiter": 5000, "maxfun": 10**5})
    speeds = res.x * scale
    doc = float(transcription_doc_wind(speeds, headwind, crosswind, **params)[0])
    return doc, speeds, res


def wind_components(speed, direction, course):
    """Headwind and crosswind [m/s] of a wind of ``speed`` [m/s] blowing from ``direction`` on
    a track of ``course`` (both radians clockwise from north), by plane geometry: the
    headwind is the wind's speed times the cosine of the angle between where it comes from and
    where the aircraft goes; the crosswind, positive from the track's left, is the speed times
    the sine of the angle from the course to the wind's origin, negated (a wind from the left,
    90 degrees anticlockwise of the course, has sin = -1)."""
    off = direction - course
    return speed * math.cos(off), -speed * math.sin(off)


def solve_transcription_wind_charge(n, params, headwind, crosswind, v_start, charge_limit):
    """As :func:`solve_transcription_wind`, with the battery charge drawn kept at or below
    ``charge_limit`` [C] (SLSQP; variables are the airspeeds in percent of ``v_start``, the
    objective the DOC in thousandths of the start's, so that the Hessian is of order one).
    Returns (DOC [USD], airspeeds [m/s], charge drawn [C], scipy's result)."""
    scale = float(v_start)
    base = float(transcription_doc_wind(np.full(n, scale), headwind, crosswind, **params)[0])
    step = 1e-4
    eye = np.eye(n) * step

    def speeds(u):
        return scale * (1.0 + np.asarray(u) / 100.0)

    def evaluate(u):
        doc, totals = transcription_doc_wind(speeds(u), headwind, crosswind, **params)
        return (doc / base - 1.0) * 1e3, (charge_limit - totals["charge"]) / charge_limit

    def gradients(u):
        probes = np.concatenate([u + eye, u - eye])
        doc, totals = transcription_doc_wind(speeds(probes), headwind, crosswind, **params)
        f = (doc / base - 1.0) * 1e3
        c = (charge_limit - totals["charge"]) / charge_limit
        return (f[:n] - f[n:]) / (2 * step), (c[:n] - c[n:]) / (2 * step)

    res = minimize(lambda u: evaluate(u)[0], np.zeros(n), jac=lambda u: gradients(u)[0],
                   method="SLSQP",
                   constraints=[{"type": "ineq", "fun": lambda u: evaluate(u)[1],
                                 "jac": lambda u: gradients(u)[1][None, :]}],
                   options={"ftol": 1e-12, "maxiter": 500})
    v = speeds(res.x)
    doc, totals = transcription_doc_wind(v, headwind, crosswind, **params)
    return float(doc), v, float(totals["charge"]), res
