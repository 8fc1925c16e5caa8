"""Independent reference for the minimum-DOC whole flight (not used by the package).

A direct transcription written from the specification alone (it shares no code with the
package): hover (optional), climb, cruise, descent, hover (optional). Entry point:
``whole_flight(p)``; example parameter sets ``e_fan_x()``, ``e430()``, ``air_taxi()``.

Transcription
-------------
* Climb and descent: ``N`` segments of equal altitude change, each flown at its own constant
  airspeed ``v`` and vertical speed ``vz`` (descent: sink rate ``s = -vz > 0``). A segment
  lasts ``dh / |vz|`` and covers ``v cos(gamma) dh / |vz|`` of ground, ``sin(gamma) = vz / v``.
* Cruise: ``M`` segments of equal ground length ``(X - climb distance - descent distance) / M``
  (a derived quantity, constrained ``>= 0``), each at its own constant airspeed.
* Within a segment the controls are constant and the state (weight; battery energy and fuel as
  quadratures) is integrated in time with classical RK4, the density following the altitude
  (which is linear in time): one RK4 step per climb or cruise segment (for an all-electric
  aircraft, whose weight is constant, Simpson's rule in altitude), four per descent segment,
  whose thrust ``max(0, D + W sin gamma)`` has a kink (the glide) inside the segment. Checked
  against an adaptive ODE solver in the tests (climb and cruise to 1e-7, descent to 3e-4 of
  its phase's DOC).
* Path constraints (power, stall; the Mach and airspeed limits and the vertical-rate limits are
  simple bounds). ``path_constraints="mid"`` (default) imposes them at each segment's midpoint
  (altitude and weight; the Mach bound with the midpoint's speed of sound), second-order
  accurate where a limit stays active along the climb (the E-Fan X climbs at full power);
  between midpoints a limit may be exceeded by O(dh) (about 1.3 % of the power at the ends
  of the E-Fan X's 24 climb segments, returned as ``node_constraint_min``). ``"nodes"``
  imposes them at both ends of every segment with the node's weight: for a constant (v, vz)
  the power ``v (a rho + b / rho + W sin gamma)`` is convex in the density, the stall speed
  is largest and the speed of sound least at the top, so that profile is flyable everywhere
  (exactly so at constant weight); its DOC converges from above, but only first order where
  a limit is active.
* The descent's kink: the NLP is solved on the smoothed ``(x + sqrt(x^2 + eps^2)) / 2`` with
  a continuation ``eps = 1e-3 W0 -> 1e-5 W0 -> 1e-7 W0`` (coupled with a refinement of the
  segments 1/4 -> 1/2 -> 1); every returned number is evaluated with the exact ``max``.
* scipy's SLSQP with exact first derivatives (a complex step through each segment, vectorized
  over the segments, and the chain rule along the weight and through the cruise length),
  scaled variables (airspeeds by the cruise guess, vertical rates by the climb guess, the DOC
  by that of the initial guess), ``ftol = 1e-12``; three starts at the coarsest level.

Convergence (measured when written; segments climb/cruise/descent = 2k/k/2k; mid mode)::

    case      k=6           k=12 (default)  k=24          k=48          default vs 2x
    e_fan_x   3209.48411    3207.75780      3207.04615    3206.71936    2.2e-4
    e430      0.6517035     0.6516050       0.6515563     0.6515320     7.5e-5
    air_taxi  102.609983    102.609859      102.609827    102.609820    3.1e-7

The remaining error is first order in the descent's segment length: piecewise-constant
controls cannot follow the glide ``D + W sin gamma = 0`` as the density changes within a
segment, so each segment wastes a little thrust (E-Fan X: about 0.9 kg of fuel at k = 12).
From the halving of the differences the default DOC lies about 0.04 % (e_fan_x), 0.015 %
(e430) and 4e-7 (air_taxi) above the limit of infinitely many segments. The phase split is
less well determined than the DOC: the E-Fan X's climb distance moves by 1 % between k = 12 and
k = 24 (the optimum is flat in it), so compare phase distances and times loosely.
Nodes mode (first order, from above where a limit is active): e_fan_x k=12 3210.6023,
k=24 3208.4560; air_taxi 102.633644, 102.621718; e430 as in mid mode (no path limit active).
"""

from __future__ import annotations

import contextlib
import ctypes
import math

import numpy as np
from scipy.optimize import minimize, minimize_scalar

G0 = 9.80665
R_AIR = 287.05287
R_EARTH = 6356766.0
KWH = 3.6e6


# --------------------------------------------------------------------------- atmosphere, hover


def isa(altitude):
    """ISA density [kg/m^3] and speed of sound [m/s] at a geometric altitude [m] (array-able)."""
    z = np.asarray(altitude, dtype=float)
    H = R_EARTH * z / (R_EARTH + z)
    n = G0 / (0.0065 * R_AIR)
    T_trop = 288.15 - 0.0065 * np.minimum(H, 11000.0)
    p_trop = 101325.0 * (T_trop / 288.15) ** n
    T = np.where(H <= 11000.0, T_trop, 216.65)
    p = np.where(H <= 11000.0, p_trop,
                 p_trop * np.exp(-G0 * (np.maximum(H, 11000.0) - 11000.0) / (R_AIR * 216.65)))
    rho = p / (R_AIR * T)
    a = np.sqrt(1.4 * R_AIR * T)
    if rho.ndim == 0:
        return float(rho), float(a)
    return rho, a


def hover_power(weight, rho, disk_area, figure_of_merit):
    """Momentum-theory hover power [W]: ``W^1.5 / (FM sqrt(2 rho A))``."""
    return weight**1.5 / (figure_of_merit * np.sqrt(2.0 * rho * disk_area))


# --------------------------------------------------------------------------- example cases


def e_fan_x():
    """A hybrid regional airliner like the Airbus E-Fan X (450 km, sea level to sea level)."""
    return dict(
        wing_area=77.3, cd0=0.028, cd2=0.026, tsfc=2.55e-5, eta=0.9, beta=0.25,
        heating_value=11.94 * KWH, max_power=9e6, max_climb_rate=12.0, max_descent_rate=12.0,
        min_vertical_rate=2.54, cl_max=1.6, stall_margin=1.2, max_airspeed=None, max_mach=0.73,
        vtol=None, hover=None,
        time_cost=0.5, electricity=0.06 / KWH, fuel=0.115 / KWH,
        distance=450e3, departure_elevation=0.0, destination_elevation=0.0,
        cruise_altitude=8000.0, initial_mass=430000.0 / 9.8, gravity=9.8,
    )


def e430():
    """A two-seat all-electric aircraft like the Yuneec E430 (30 km at 1500 m)."""
    return dict(
        wing_area=11.37, cd0=0.035, cd2=0.009, tsfc=0.0, eta=0.7, beta=1.0,
        heating_value=11.94 * KWH, max_power=40e3, max_climb_rate=4.0, max_descent_rate=5.0,
        min_vertical_rate=2.54, cl_max=1.4, stall_margin=1.2, max_airspeed=None, max_mach=None,
        vtol=None, hover=None,
        time_cost=0.0005, electricity=0.06 / KWH, fuel=0.0,
        distance=30e3, departure_elevation=0.0, destination_elevation=0.0,
        cruise_altitude=1500.0, initial_mass=4600.0 / 9.8, gravity=9.8,
    )


def air_taxi():
    """An all-electric VTOL air taxi (hover 30 s up to 15 m, 45 s down; 40 km at 600 m)."""
    return dict(
        wing_area=10.0, cd0=0.04, cd2=0.05, tsfc=0.0, eta=0.85, beta=1.0,
        heating_value=11.94 * KWH, max_power=300e3, max_climb_rate=5.0, max_descent_rate=4.0,
        min_vertical_rate=2.54, cl_max=1.5, stall_margin=1.2, max_airspeed=None, max_mach=None,
        vtol={"disk_area": 8.0, "figure_of_merit": 0.7},
        hover={"takeoff_time": 30.0, "landing_time": 45.0, "height": 15.0},
        time_cost=0.2, electricity=0.15 / KWH, fuel=0.0,
        distance=40e3, departure_elevation=0.0, destination_elevation=0.0,
        cruise_altitude=600.0, initial_mass=2200.0, gravity=9.80665,
    )


EXAMPLES = {"e_fan_x": e_fan_x, "e430": e430, "air_taxi": air_taxi}


# --------------------------------------------------------------------------- the model

_DEFAULTS = dict(min_vertical_rate=2.54, stall_margin=1.2, gravity=G0, max_power=None,
                 max_climb_rate=None, max_descent_rate=None, cl_max=None, max_airspeed=None,
                 max_mach=None, vtol=None, hover=None, tsfc=0.0, fuel=0.0, heating_value=1.0)

_SIN_GAMMA_MAX = 0.999  # numerical guard |vz| <= 0.999 v (the spec needs |vz| <= v)
_H = 1e-30  # complex step


def _phi(x):
    """(1 - exp(-x)) / x, well conditioned at 0 (complex-step safe)."""
    if np.all(np.abs(np.real(x)) < 1e-5):
        return 1.0 - x / 2.0 + x * x / 6.0
    return (1.0 - np.exp(-x)) / x


def _tmax(x, eps):
    """max(x, 0) (eps None) or its smoothing (x + sqrt(x^2 + eps^2)) / 2."""
    if eps is None:
        return np.maximum(x, 0.0)
    return 0.5 * (x + (x * x + eps * eps) ** 0.5)


class _Model:
    """The transcribed flight: altitude grids, ISA there, the DOC and constraints of a control
    vector, and their exact first derivatives.

    Variables (scaled): climb airspeeds (N), climb rates (N), cruise airspeeds (M), descent
    airspeeds (Nd), descent sink rates (Nd); airspeeds in units of ``sv``, rates of ``sz``.

    Derivatives: a forward pass gives the weight at the start of every segment; each segment is
    then a function of its own (W, v, vz) or, in the cruise, (W, v, cruise length), whose
    partial derivatives come from a complex step vectorized over all segments; the chain rule
    along the weight (and through the cruise length) assembles the full Jacobian.
    """

    def __init__(self, p, n_climb, n_cruise, n_descent, path_constraints="mid",
                 descent_substeps=4):
        if path_constraints not in ("mid", "nodes"):
            raise ValueError("path_constraints: 'mid' or 'nodes'")
        self.mode = path_constraints
        q = dict(_DEFAULTS)
        q.update({k: v for k, v in p.items() if v is not None or k not in _DEFAULTS})
        self.p = q
        g = q["gravity"]
        self.g = g
        self.W0 = q["initial_mass"] * g
        self.kw = g * q["tsfc"] * (1.0 - q["beta"])          # dW/dt = -kw T
        self.ke = q["electricity"] * q["beta"] / q["eta"]      # USD per J of propulsive work
        self.kf = q["fuel"] * q["heating_value"] * q["tsfc"] * (1.0 - q["beta"])  # USD/(N s)
        hov = q["hover"] if q["vtol"] is not None else None
        self.hover = hov
        height = hov["height"] if hov else 0.0
        h0, h1, hc = q["departure_elevation"], q["destination_elevation"], q["cruise_altitude"]
        if hc < max(h0, h1) + height - 1e-9:
            raise ValueError("cruise altitude below the departure/destination (+ hover height)")
        self.N = n_climb if hc - (h0 + height) > 1e-9 else 0
        self.Nd = n_descent if hc - (h1 + height) > 1e-9 else 0
        self.M = n_cruise
        self.hn_c = np.linspace(h0 + height, hc, self.N + 1)    # climb nodes, upwards
        self.hn_d = np.linspace(hc, h1 + height, self.Nd + 1)   # descent nodes, downwards
        self.dh_c = (hc - h0 - height) / self.N if self.N else 0.0
        self.dh_d = (hc - h1 - height) / self.Nd if self.Nd else 0.0
        self.rn_c, self.an_c = isa(self.hn_c)
        self.rm_c, self.am_c = isa(0.5 * (self.hn_c[:-1] + self.hn_c[1:]))
        self.rn_d, self.an_d = isa(self.hn_d)
        self.rm_d, self.am_d = isa(0.5 * (self.hn_d[:-1] + self.hn_d[1:]))
        # the descent's thrust has a kink (the glide) inside its segments: RK4 substeps
        K = self.K_d = int(descent_substeps)
        frac = np.linspace(0.0, 1.0, 2 * K + 1)
        hs = self.hn_d[:-1, None] + (self.hn_d[1:] - self.hn_d[:-1])[:, None] * frac[None, :]
        rs = isa(hs)[0].reshape(hs.shape).T if self.Nd else np.zeros((2 * K + 1, 0))
        self.rsub_d = (list(rs[0::2]), list(rs[1::2]))
        self.rho_c, self.a_c = isa(hc)
        self.rho0, _ = isa(h0)
        self.rho1, _ = isa(h1)
        self.n = 2 * self.N + self.M + 2 * self.Nd
        N, M, Nd = self.N, self.M, self.Nd
        self.iv_c = np.arange(N)
        self.ir_c = N + np.arange(N)
        self.iv_k = 2 * N + np.arange(M)
        self.iv_d = 2 * N + M + np.arange(Nd)
        self.ir_d = 2 * N + M + Nd + np.arange(Nd)
        self.sv = self.sz = 1.0
        # the take-off hover does not depend on the controls
        if hov:
            self.hover_to = self.hover_phase(self.W0, self.rho0, hov["takeoff_time"],
                                             hov["height"])
        else:
            self.hover_to = (self.W0, 0.0, 0.0, 0.0)

    # ---- physics

    def vmax(self, a):
        lim = math.inf
        if self.p["max_airspeed"] is not None:
            lim = min(lim, self.p["max_airspeed"])
        if self.p["max_mach"] is not None:
            lim = min(lim, self.p["max_mach"] * a)
        return lim

    def stall(self, W, rho):
        p = self.p
        if p["cl_max"] is None:
            return 0.0
        return p["stall_margin"] * math.sqrt(2.0 * W / (rho * p["wing_area"] * p["cl_max"]))

    def drag(self, W, rho, v, cg):
        p = self.p
        qS = 0.5 * rho * v * v * p["wing_area"]
        L = W * cg
        return qS * p["cd0"] + p["cd2"] * L * L / qS

    def hover_phase(self, W, rho, duration, height):
        """Exact hover with thrust W: W(t) = W0 e^{-kw t}. Returns (W1, E [J], fuel kg, doc)."""
        p = self.p
        A, fm = p["vtol"]["disk_area"], p["vtol"]["figure_of_merit"]
        x = self.kw * duration
        # int W^1.5 dt / (FM sqrt(2 rho A)) + (height / duration) int W dt
        work = (W**1.5 * duration * _phi(1.5 * x) / (fm * math.sqrt(2.0 * rho * A))
                + height * W * _phi(x))
        W1 = W * np.exp(-x)
        energy = p["beta"] / p["eta"] * work
        fuel = (W - W1) / self.g
        doc = (p["time_cost"] * duration + p["electricity"] * energy
               + p["fuel"] * p["heating_value"] * fuel)
        return W1, energy, fuel, doc

    def local(self, kind, W, v, r, L, rho0, rhom, rho1, eps, sub=None):
        """One segment at constant controls, one RK4 step in time (any broadcastable shapes).

        kind 'climb' (r = vz), 'cruise' (r unused, L = cruise length), 'descent' (r = sink
        rate). Returns W1, dt, propulsive work [J], doc, ground distance, [constraints >= 0].
        """
        p = self.p
        kw = self.kw
        if kind == "cruise":
            sg, cg = 0.0, 1.0
            dist = L / self.M
            dt = dist / v
        else:
            sg = r / v if kind == "climb" else -r / v
            cg = (1.0 - sg * sg) ** 0.5
            dt = (self.dh_c if kind == "climb" else self.dh_d) / r
            dist = v * cg * dt
        clip = kind == "descent"

        def thrust(Wx, rho):
            raw = self.drag(Wx, rho, v, cg) + Wx * sg
            return (_tmax(raw, eps) if clip else raw), raw

        nodes, mids = sub if sub is not None else ([rho0, rho1], [rhom])
        K = len(mids)
        hs = dt / K
        Wk = W
        Tav = 0.0
        for j in range(K):
            T1, _ = thrust(Wk, nodes[j])
            T2, _ = thrust(Wk - 0.5 * hs * kw * T1, mids[j])
            T3, _ = thrust(Wk - 0.5 * hs * kw * T2, mids[j])
            T4, _ = thrust(Wk - hs * kw * T3, nodes[j + 1])
            Tj = (T1 + 2.0 * T2 + 2.0 * T3 + T4) / 6.0
            Wk = Wk - hs * kw * Tj
            Tav = Tav + Tj / K
        W1 = Wk
        _, raw0 = thrust(W, rho0)
        _, raw1 = thrust(W1, rho1)
        work = Tav * v * dt
        doc = p["time_cost"] * dt + self.ke * work + self.kf * Tav * dt
        cons = []
        if self.mode == "mid":
            Wm = 0.5 * (W + W1)
            pts = [(Wm, rhom, thrust(Wm, rhom)[1])]
        else:
            pts = [(W, rho0, raw0), (W1, rho1, raw1)]
        if p["max_power"] is not None:
            for _, _, raw in pts:
                cons.append(1.0 - raw * v / p["max_power"])
        if p["cl_max"] is not None:
            k = p["wing_area"] * p["cl_max"] / (2.0 * p["stall_margin"] ** 2)
            for Wx, rho, _ in pts:
                cons.append(v * v * rho * k / Wx - 1.0)
        if kind != "cruise":
            cons.append(_SIN_GAMMA_MAX - r / v)
        extra = {"thrust_node0": raw0, "thrust_node1": raw1, "thrust_avg": Tav}
        return W1, dt, work, doc, dist, cons, extra

    def split(self, x):
        return (x[self.iv_c] * self.sv, x[self.ir_c] * self.sz, x[self.iv_k] * self.sv,
                x[self.iv_d] * self.sv, x[self.ir_d] * self.sz)

    def phases_rho(self, kind):
        if kind == "climb":
            return self.rn_c[:-1], self.rm_c, self.rn_c[1:]
        if kind == "descent":
            return self.rn_d[:-1], self.rm_d, self.rn_d[1:]
        r = np.full(self.M, self.rho_c)
        return r, r, r

    def distances(self, vc, zc, vd, sd):
        xc = vc * np.sqrt(1.0 - (zc / vc) ** 2) * self.dh_c / zc
        xd = vd * np.sqrt(1.0 - (sd / vd) ** 2) * self.dh_d / sd
        return xc, xd

    def forward(self, x, eps):
        """Start weight of every segment (climb, cruise, descent) and the end weight."""
        vc, zc, vk, vd, sd = self.split(x)
        xc, xd = self.distances(vc, zc, vd, sd)
        L = self.p["distance"] - xc.sum() - xd.sum()
        S = self.N + self.M + self.Nd
        W = float(self.hover_to[0])
        if self.kw == 0.0:
            return np.full(S + 1, W), L
        Ws = [W]
        for kind, vv, rr in (("climb", vc, zc), ("cruise", vk, vk), ("descent", vd, sd)):
            r0, rm, r1 = self.phases_rho(kind)
            for i in range(len(vv)):
                sub = None
                if kind == "descent":
                    sub = ([float(a[i]) for a in self.rsub_d[0]],
                           [float(a[i]) for a in self.rsub_d[1]])
                W = self.local(kind, W, float(vv[i]), float(rr[i]), L, float(r0[i]),
                               float(rm[i]), float(r1[i]), eps, sub)[0]
                Ws.append(float(W))
        return np.array(Ws), L

    def evaluate(self, x, eps, jac=False):
        """DOC, constraints (and with jac their gradients wrt x), and a per-phase record."""
        x = np.asarray(x, dtype=float)
        Ws, L = self.forward(x, eps)
        vc, zc, vk, vd, sd = self.split(x)
        N, M, Nd, n = self.N, self.M, self.Nd, self.n
        X = self.p["distance"]
        # per-phase inputs: rows = base, d/dW, d/dv, d/d(r or L)
        P = 4 if jac else 1
        h = _H

        def stack(base, k):
            a = np.tile(np.asarray(base, dtype=complex if jac else float), (P, 1))
            if jac:
                a[k] += 1j * h
            return a

        out = {}
        offs = {"climb": 0, "cruise": N, "descent": N + M}
        for kind, vv, rr, nn in (("climb", vc, zc, N), ("cruise", vk, None, M),
                                 ("descent", vd, sd, Nd)):
            o = offs[kind]
            Wb = stack(Ws[o:o + nn], 1)
            vb = stack(vv, 2)
            if kind == "cruise":
                rb = np.ones((P, nn))
                Lb = stack(np.full(nn, L), 3)
            else:
                rb = stack(rr, 3)
                Lb = L
            r0, rm, r1 = self.phases_rho(kind)
            sub = self.rsub_d if kind == "descent" else None
            out[kind] = self.local(kind, Wb, vb, rb, Lb, r0, rm, r1, eps, sub)

        # ---- values
        hov = self.hover_to
        f = hov[3]
        for kind in out:
            f = f + out[kind][3][0].real.sum()
        W_end = Ws[-1]
        if self.hover:
            hl = self.hover_phase(W_end + (1j * h if jac else 0.0), self.rho1,
                                  self.hover["landing_time"], 0.0)
            f = f + np.real(hl[3])
        f = float(np.real(f))
        cons_vals = [np.array([L / X])]
        for kind in out:
            cons_vals += [c[0].real for c in out[kind][5]]
        c = np.concatenate(cons_vals)
        rec = {"Ws": Ws, "L": L, "out": out}
        if not jac:
            return f, c, rec

        # ---- derivatives
        scale_v, scale_r = self.sv, self.sz
        dL = np.zeros(n)
        if N:
            dc = out["climb"][4]
            dL[self.iv_c] = -dc[2].imag / h * scale_v
            dL[self.ir_c] = -dc[3].imag / h * scale_r
        if Nd:
            dd = out["descent"][4]
            dL[self.iv_d] = -dd[2].imag / h * scale_v
            dL[self.ir_d] = -dd[3].imag / h * scale_r

        def partials(kind, q):
            """(d/dW, d/dx_v, d/dx_r, d/dL) of a per-segment quantity."""
            dW = q[1].imag / h
            dv = q[2].imag / h * scale_v
            if kind == "cruise":
                return dW, dv, None, q[3].imag / h
            return dW, dv, q[3].imag / h * scale_r, None

        idx = {"climb": (self.iv_c, self.ir_c), "cruise": (self.iv_k, None),
               "descent": (self.iv_d, self.ir_d)}
        S = N + M + Nd
        DW = np.zeros((S + 1, n))
        if self.kw != 0.0:
            s = 0
            for kind in ("climb", "cruise", "descent"):
                A, Bv, Br, C = partials(kind, out[kind][0])
                iv, ir = idx[kind]
                for i in range(len(iv)):
                    row = A[i] * DW[s]
                    row[iv[i]] += Bv[i]
                    if ir is not None:
                        row[ir[i]] += Br[i]
                    if C is not None:
                        row += C[i] * dL
                    DW[s + 1] = row
                    s += 1

        def total_jac(kind, q):
            """Rows (per segment) of d q / d x for a per-segment quantity q."""
            o = offs[kind]
            nn = q.shape[1]
            dW, dv, dr, dLq = partials(kind, q)
            Jq = dW[:, None] * DW[o:o + nn]
            iv, ir = idx[kind]
            Jq[np.arange(nn), iv] += dv
            if ir is not None:
                Jq[np.arange(nn), ir] += dr
            if dLq is not None:
                Jq += dLq[:, None] * dL[None, :]
            return Jq

        grad = np.zeros(n)
        for kind in out:
            if out[kind][3].shape[1]:
                grad += total_jac(kind, out[kind][3]).sum(axis=0)
        if self.hover:
            grad += (np.imag(hl[3]) / h) * DW[S]
        rows = [dL[None, :] / X]
        for kind in out:
            for q in out[kind][5]:
                if q.shape[1]:
                    rows.append(total_jac(kind, q))
        J = np.concatenate(rows, axis=0)
        return f, c, rec, grad, J

    # ---- bounds and initial guesses

    def level_cost_per_metre(self, v, W, rho):
        D = self.drag(W, rho, v, 1.0)
        return (self.p["time_cost"] + (self.ke * v + self.kf) * D) / v

    def guesses(self):
        """Scaled initial guesses (several starts); sets the variable scales."""
        p = self.p
        W = self.W0
        lo = max(self.stall(W, self.rho_c), 1.0)
        hi = self.vmax(self.a_c)
        hi_search = hi if math.isfinite(hi) else 400.0
        pm = p["max_power"]

        def level_objective(v):
            c = self.level_cost_per_metre(v, W, self.rho_c)
            P = self.drag(W, self.rho_c, v, 1.0) * v
            if pm is not None and P > pm:
                c *= P / pm
            return c

        vgrid = np.linspace(lo, hi_search, 400)
        j = int(np.argmin([level_objective(v) for v in vgrid]))
        a_, b_ = vgrid[max(j - 1, 0)], vgrid[min(j + 1, len(vgrid) - 1)]
        v_cr = float(minimize_scalar(level_objective, bounds=(a_, b_), method="bounded",
                                     options={"xatol": 1e-10}).x)
        self.v_cruise_guess = v_cr
        rmin = p["min_vertical_rate"]
        rmax_c = p["max_climb_rate"] if p["max_climb_rate"] is not None else 20.0
        rmax_d = p["max_descent_rate"] if p["max_descent_rate"] is not None else 20.0
        self.sv = v_cr
        self.sz = max(rmin, min(rmax_c, 0.5 * (rmin + rmax_c)))
        starts = []
        for fv, fz in ((1.0, 0.8), (0.8, 0.5), (1.0, 0.3)):
            vc, zc = [], []
            for i in range(self.N):
                lo_i = self.stall(W, self.rn_c[i + 1]) * 1.02 + 1e-3
                hi_i = self.vmax(self.an_c[i + 1]) * 0.999
                v = min(max(fv * v_cr, lo_i), hi_i)
                vz_ok = rmax_c
                if pm is not None:
                    for rho in (self.rn_c[i], self.rn_c[i + 1]):
                        vz_ok = min(vz_ok, (0.97 * pm - self.drag(W, rho, v, 1.0) * v) / W)
                vz = max(rmin * 1.001, min(rmax_c, fz * vz_ok + (1 - fz) * rmin))
                vc.append(v)
                zc.append(min(vz, 0.9 * v))
            vk = [v_cr] * self.M
            vd, sd = [], []
            for i in range(self.Nd):
                lo_i = self.stall(W, self.rn_d[i]) * 1.02 + 1e-3
                hi_i = self.vmax(self.an_d[i]) * 0.999
                v = min(max(fv * v_cr, lo_i), hi_i)
                glide = v * self.drag(W, self.rn_d[i], v, 1.0) / W
                s = max(rmin * 1.001, min(rmax_d * 0.999, glide))
                vd.append(v)
                sd.append(min(s, 0.9 * v))
            x = np.concatenate([np.array(vc) / self.sv, np.array(zc) / self.sz,
                                np.array(vk) / self.sv, np.array(vd) / self.sv,
                                np.array(sd) / self.sz])
            starts.append(x)
        return starts

    def bounds(self):
        """Simple bounds of the scaled variables (airspeed limits at the nodes, rate limits)."""
        p = self.p
        rmin = p["min_vertical_rate"]
        big = 50.0 * self.sv
        floor = 1e-2 * self.sv

        def vb(a_pair):
            hi = min(self.vmax(a) for a in a_pair)
            return (floor, hi if math.isfinite(hi) else big)

        mid = self.mode == "mid"
        b = [vb((self.am_c[i],) if mid else (self.an_c[i], self.an_c[i + 1]))
             for i in range(self.N)]
        rc = p["max_climb_rate"] if p["max_climb_rate"] is not None else big
        b += [(rmin, rc)] * self.N
        b += [vb((self.a_c,))] * self.M
        b += [vb((self.am_d[i],) if mid else (self.an_d[i], self.an_d[i + 1]))
              for i in range(self.Nd)]
        rd = p["max_descent_rate"] if p["max_descent_rate"] is not None else big
        b += [(rmin, rd)] * self.Nd
        scale = ([self.sv] * self.N + [self.sz] * self.N + [self.sv] * self.M
                 + [self.sv] * self.Nd + [self.sz] * self.Nd)
        return [(lo / s, hi / s) for (lo, hi), s in zip(b, scale)]


# --------------------------------------------------------------------------- the NLP


@contextlib.contextmanager
def _one_blas_thread():
    """Run with the loaded OpenBLAS libraries on one thread, restoring their count after.

    SLSQP's small dense subproblems gain nothing from threads, and on a loaded 2-core machine
    OpenBLAS's threads made a solve four times slower. Linux wheels only (the libraries are
    found in /proc/self/maps); anywhere else this does nothing.
    """
    libs = []
    try:
        with open("/proc/self/maps") as fh:
            paths = {line.split()[-1] for line in fh if "openblas" in line and ".so" in line}
        for path in sorted(paths):
            lib = ctypes.CDLL(path)
            for suffix in ("64_", ""):
                set_ = getattr(lib, "scipy_openblas_set_num_threads" + suffix, None)
                get_ = getattr(lib, "scipy_openblas_get_num_threads" + suffix, None)
                if set_ is not None and get_ is not None:
                    libs.append((set_, int(get_())))
                    set_(1)
                    break
    except (OSError, ValueError):
        pass
    try:
        yield
    finally:
        for set_, n in libs:
            set_(n)



def _solve(model, x0, eps, doc_ref, maxiter):
    cache = {}

    def fill(x):
        key = x.tobytes()
        if key not in cache:
            cache.clear()
            f, c, _, g, J = model.evaluate(x, eps, jac=True)
            cache[key] = (f / doc_ref, g / doc_ref, c, J)
        return cache[key]

    cons = [{"type": "ineq", "fun": lambda x: fill(x)[2], "jac": lambda x: fill(x)[3]}]
    return minimize(lambda x: fill(x)[0], x0, jac=lambda x: fill(x)[1], method="SLSQP",
                    bounds=model.bounds(), constraints=cons,
                    options={"ftol": 1e-12, "maxiter": maxiter})


def _phase_totals(model, rec):
    """Per-phase time, distance, battery energy, fuel and DOC of an evaluated profile."""
    out, Ws, g = rec["out"], rec["Ws"], model.g
    p = model.p
    ph = {}
    if model.hover:
        _, e, fu, d = model.hover_to
        ph["hover_takeoff"] = {"time": float(model.hover["takeoff_time"]), "distance": 0.0,
                               "energy_j": float(e), "fuel_kg": float(fu), "doc": float(d)}
    offs = {"climb": 0, "cruise": model.N, "descent": model.N + model.M}
    for kind in ("climb", "cruise", "descent"):
        _, dt, work, doc, dist, _, _ = out[kind]
        nn = dt.shape[1]
        o = offs[kind]
        ph[kind] = {"time": float(dt[0].sum()), "distance": float(dist[0].sum()),
                    "energy_j": float(work[0].sum() * p["beta"] / p["eta"]),
                    "fuel_kg": float((Ws[o] - Ws[o + nn]) / g) if nn else 0.0,
                    "doc": float(doc[0].sum())}
    if model.hover:
        _, e, fu, d = model.hover_phase(Ws[-1], model.rho1, model.hover["landing_time"], 0.0)
        ph["hover_landing"] = {"time": float(model.hover["landing_time"]), "distance": 0.0,
                               "energy_j": float(e), "fuel_kg": float(fu), "doc": float(d)}
    return ph


def _result(model, x, res):
    f, c, rec = model.evaluate(x, None)
    vc, zc, vk, vd, sd = model.split(x)
    ph = _phase_totals(model, rec)
    tot = {k: sum(v[k] for v in ph.values()) for k in ("time", "energy_j", "fuel_kg", "doc")}
    out = rec["out"]
    segs = {}
    for kind in ("climb", "cruise", "descent"):
        ex = out[kind][6]
        vv = {"climb": vc, "cruise": vk, "descent": vd}[kind]
        segs[kind + "_thrust_node0"] = np.real(ex["thrust_node0"][0])
        segs[kind + "_thrust_node1"] = np.real(ex["thrust_node1"][0])
        segs[kind + "_thrust_avg"] = np.real(ex["thrust_avg"][0])
        segs[kind + "_power_node0"] = segs[kind + "_thrust_node0"] * vv
        segs[kind + "_power_node1"] = segs[kind + "_thrust_node1"] * vv
    cmin = float(c.min()) if c.size else 0.0
    return {
        "doc": float(f),
        "time": float(tot["time"]),
        "fuel_kg": float(tot["fuel_kg"]),
        "energy_j": float(tot["energy_j"]),
        "climb_distance": ph["climb"]["distance"],
        "cruise_distance": ph["cruise"]["distance"],
        "descent_distance": ph["descent"]["distance"],
        "climb_time": ph["climb"]["time"],
        "cruise_time": ph["cruise"]["time"],
        "descent_time": ph["descent"]["time"],
        "climb_airspeed": vc, "climb_rate": zc, "cruise_airspeed": vk,
        "descent_airspeed": vd, "descent_rate": -sd,
        "climb_altitudes": model.hn_c.copy(), "descent_altitudes": model.hn_d.copy(),
        "segment_weights": rec["Ws"].copy(),
        "final_mass": float(rec["Ws"][-1] / model.g) if not model.hover else float(
            (rec["Ws"][-1] - ph["hover_landing"]["fuel_kg"] * model.g) / model.g),
        "phases": ph,
        "segments": segs,
        "min_constraint": cmin,
        "success": bool(res.success) and cmin > -1e-7,
        "message": str(res.message),
        "nit": int(res.nit),
        "x": np.array(x, dtype=float),
    }


def _transfer(src, x, dst):
    """Scaled controls of model ``dst`` interpolated from a solution ``x`` of model ``src``."""
    vc, zc, vk, vd, sd = src.split(x)

    def along(values, n_src, n_dst):
        if n_dst == 0:
            return np.zeros(0)
        if n_src == 0:
            raise ValueError("cannot transfer from an absent phase")
        t_src = (np.arange(n_src) + 0.5) / n_src
        t_dst = (np.arange(n_dst) + 0.5) / n_dst
        return np.interp(t_dst, t_src, values)

    parts = [along(vc, src.N, dst.N) / dst.sv, along(zc, src.N, dst.N) / dst.sz,
             along(vk, src.M, dst.M) / dst.sv, along(vd, src.Nd, dst.Nd) / dst.sv,
             along(sd, src.Nd, dst.Nd) / dst.sz]
    x1 = np.concatenate(parts)
    b = dst.bounds()
    return np.clip(x1, [lo for lo, _ in b], [hi for _, hi in b])


def whole_flight(p: dict, *, climb_segments=24, cruise_segments=12, descent_segments=24,
                 path_constraints="mid", descent_substeps=4, starts=None,
                 maxiter=1000) -> dict:
    """Minimum-DOC whole flight of the specification by direct transcription.

    Parameters
    ----------
    p : the parameter dict of the specification (see the examples ``e_fan_x()`` etc.).
    climb_segments, cruise_segments, descent_segments : segment counts.
    path_constraints : ``"mid"`` (default): power, stall and Mach limits at each segment's
        midpoint (second-order accurate where a limit is active; between the midpoints the
        limits may be exceeded by O(segment)); ``"nodes"``: at both ends of every segment (the
        piecewise-constant profile is flyable everywhere; its DOC converges from above, first
        order where an altitude-dependent limit is active).
    starts : how many of the built-in initial guesses to try at the coarsest level (default
        all); the best is refined.

    Returns a dict with ``doc`` [USD], ``time`` [s], ``fuel_kg``, ``energy_j`` (battery
    energy drawn), ``climb_distance``/``cruise_distance``/``descent_distance`` [m],
    ``climb_time``/``cruise_time``/``descent_time`` [s], per-segment ``climb_airspeed``,
    ``climb_rate`` (vz > 0), ``cruise_airspeed``, ``descent_airspeed``, ``descent_rate``
    (vz < 0), the altitude nodes, ``phases`` (name -> {time, distance, energy_j, fuel_kg,
    doc}), ``segments`` (node thrusts/powers), ``min_constraint`` (of the chosen mode, scaled:
    >= 0 feasible), ``node_constraint_min`` (the same limits checked at every node),
    ``success`` and ``message`` (SLSQP's, last level).

    Solution path: a coarse transcription (about 1/4 of the segments, smoothing 1e-3 W0) from
    each start, then 1/2 (1e-5 W0), then the requested one (1e-7 W0), each warm-started by
    interpolating the previous controls.
    """
    sizes = [(climb_segments, cruise_segments, descent_segments)]
    for div in (2, 4):
        c = tuple(max(1, -(-k // div)) for k in sizes[0])
        if max(sizes[-1]) >= 8 and c != sizes[-1]:
            sizes.append(c)
    sizes = sizes[::-1]
    epss = [1e-3, 1e-5, 1e-7]
    if len(sizes) == 1:
        levels = [(sizes[0], e) for e in epss]
    elif len(sizes) == 2:
        levels = [(sizes[0], 1e-3), (sizes[0], 1e-5), (sizes[1], 1e-7)]
    else:
        levels = list(zip(sizes, epss))

    def make(size):
        m = _Model(p, *size, path_constraints=path_constraints,
                   descent_substeps=descent_substeps)
        m.guesses()
        return m

    with _one_blas_thread():
        return _whole_flight(p, levels, make, starts, maxiter, path_constraints,
                             descent_substeps)


def _whole_flight(p, levels, make, starts, maxiter, path_constraints, descent_substeps):
    model = make(levels[0][0])
    guesses = model.guesses()
    if starts is not None:
        guesses = guesses[:starts]
    best = None
    for x0 in guesses:
        doc_ref = model.evaluate(x0, None)[0]
        res = _solve(model, x0, levels[0][1] * model.W0, doc_ref, maxiter)
        b = model.bounds()
        x = np.clip(res.x, [lo for lo, _ in b], [hi for _, hi in b])
        f, c, _ = model.evaluate(x, None)
        key = (not (res.success and c.min() > -1e-6), f)
        if best is None or key < best[0]:
            best = (key, x, res, doc_ref)
    _, x, res, doc_ref = best
    start_docs = []
    for size, eps in levels[1:]:
        if size != (model.N, model.M, model.Nd) or model.mode != path_constraints:
            new = make(size)
            x = _transfer(model, x, new)
            model = new
        res = _solve(model, x, eps * model.W0, doc_ref, maxiter)
        b = model.bounds()
        x = np.clip(res.x, [lo for lo, _ in b], [hi for _, hi in b])
        start_docs.append(model.evaluate(x, None)[0])
    out = _result(model, x, res)
    check = _Model(p, model.N, model.M, model.Nd, path_constraints="nodes",
                   descent_substeps=descent_substeps)
    check.sv, check.sz = model.sv, model.sz
    cn = check.evaluate(x, None)[1]
    out["node_constraint_min"] = float(cn.min()) if cn.size else 0.0
    out["level_docs"] = start_docs
    return out
