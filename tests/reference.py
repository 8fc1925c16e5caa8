"""Independent reference implementations for the tests (not used by the package).

The direct transcription: the route is cut into N equal segments of constant airspeed. For a
constant airspeed the weight equation ``dW/dr = -sigma D / v`` with ``D = A v^2 + K W^2 / v^2``
is a Riccati equation with a closed-form solution, so the DOC of a piecewise-constant airspeed
profile is exact, and minimizing it over the N airspeeds with scipy approaches the continuous
optimum from above as N grows. Everything is written out here from the paper's model
(eqs. 1-9, with ``g`` in the fuel flow) without calling the package's physics.
"""

from __future__ import annotations

import math

import numpy as np
from scipy.optimize import minimize


def segment(v, w0, length, *, rho, S, cd0, cd2, tsfc, beta, eta, g):
    """Exact flight of one constant-airspeed segment.

    ``dW/dr = -(alpha + gamma W^2)`` with ``alpha = sigma A v``, ``gamma = sigma K / v^3``
    integrates to ``W = sqrt(alpha/gamma) tan(theta0 - phi r / L)``, ``phi = sqrt(alpha gamma)
    L``; with the tangent subtraction formula and ``tau = tan(phi) / phi`` this is
    ``W1 = (W0 - alpha L tau) / (1 + W0 gamma L tau)``, well conditioned for every ``phi``
    including 0 (no fuel) and ``gamma = 0`` (no induced drag). ``integral W^2 dr`` follows
    from ``W^2 = -(W' + alpha) / gamma``.

    Returns (final weight [N], time [s], battery energy [J], fuel weight [N]).
    """
    A = 0.5 * cd0 * rho * S
    K = 2.0 * cd2 / (rho * S)
    sigma = g * tsfc * (1.0 - beta)
    alpha = sigma * A * v
    gamma = sigma * K / v**3
    L = length
    phi2 = alpha * gamma * L * L
    if phi2 < 1e-6:
        tau = 1.0 + phi2 / 3.0 + 2.0 * phi2**2 / 15.0
        kappa = 1.0 / 3.0 + 2.0 * phi2 / 15.0 + 17.0 * phi2**2 / 315.0  # (tau - 1) / phi^2
    else:
        phi = math.sqrt(phi2)
        tau = math.tan(phi) / phi
        kappa = (tau - 1.0) / phi2
    den = 1.0 + w0 * gamma * L * tau
    w1 = (w0 - alpha * L * tau) / den
    int_w2 = (w0 * w0 * L * tau + alpha * alpha * L**3 * kappa - alpha * L * L * w0 * tau) / den
    int_drag = A * v * v * L + K / (v * v) * int_w2
    energy = beta / eta * int_drag
    return w1, L / v, energy, w0 - w1


def transcription_doc(speeds, *, distance, w0, rho, S, cd0, cd2, tsfc, beta, eta, g, U,
                      c_time, c_elec, c_fuel, heating_value):
    """DOC [USD] and totals of a piecewise-constant airspeed profile (equal segments)."""
    n = len(speeds)
    dl = distance / n
    w = w0
    t = energy = fuel = 0.0
    for v in speeds:
        w, dt, de, df = segment(v, w, dl, rho=rho, S=S, cd0=cd0, cd2=cd2, tsfc=tsfc, beta=beta,
                                eta=eta, g=g)
        t += dt
        energy += de
        fuel += df
    doc = c_time * t + c_elec * energy + c_fuel * heating_value / g * fuel
    return doc, {"time": t, "energy": energy, "charge": energy / U, "fuel_weight": fuel,
                 "final_weight": w}


def solve_transcription(n, params, v_guess, bounds=None):
    """Minimize the transcribed DOC over n segment airspeeds (L-BFGS-B, scaled variables)."""
    scale = float(v_guess)
    base = transcription_doc([scale] * n, **params)[0]

    def f(x):
        return transcription_doc(x * scale, **params)[0] / base

    x0 = np.ones(n)
    b = None if bounds is None else [(lo / scale, hi / scale) for lo, hi in bounds]
    res = minimize(f, x0, method="L-BFGS-B", bounds=b or [(0.2, 5.0)] * n,
                   options={"ftol": 1e-15, "gtol": 1e-11, "maxiter": 5000, "maxfun": 10**6})
    speeds = res.x * scale
    return transcription_doc(speeds, **params)[0], speeds, res


def params_from_problem(problem):
    """The reference's keyword arguments from a package problem (plain attribute reads)."""
    ac, c, m = problem.aircraft, problem.costs, problem.mission
    return dict(distance=m.distance, w0=m.initial_weight, rho=m.air_density, S=ac.wing_area,
                cd0=ac.cd0, cd2=ac.cd2, tsfc=ac.tsfc, beta=ac.hybridization,
                eta=ac.electrical_efficiency, g=m.gravity, U=ac.battery_voltage,
                c_time=c.time, c_elec=c.electricity, c_fuel=c.fuel,
                heating_value=ac.fuel_heating_value)


def cost_per_metre(v, w, jw, params):
    """The pointwise cost per metre in the distance domain, written from eq. (9) directly:
    (C_t + C_i U i + (C_f e / g - J_W) f) / v, for a bounded 1-D minimization."""
    p = params
    q = p["rho"] * p["S"] * v * v
    D = 0.5 * p["cd0"] * q + 2 * p["cd2"] * w * w / q
    i_power = p["beta"] * D * v / p["eta"]
    f = p["g"] * p["tsfc"] * (1 - p["beta"]) * D
    return (p["c_time"] + p["c_elec"] * i_power
            + (p["c_fuel"] * p["heating_value"] / p["g"] - jw) * f) / v
