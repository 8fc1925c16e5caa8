"""The weight costate (paper eq. 12) and the Hamiltonian."""

from __future__ import annotations

from ..aerodynamics import drag, drag_weight_derivative
from ..cost import doc_rates
from ..model import CruiseProblem
from ..propulsion import battery_current, fuel_weight_rate
from .optimality import _Constants, _constants


def costate_rate(airspeed, weight, costate, problem: CruiseProblem):
    """Time derivative of the weight costate (paper eq. 12).

    ``dJ_W/dt = -(a v + (c_w - J_W) s) dD/dW`` with ``dD/dW = 4 C_D2 W / (rho S v^2)``.

    Parameters
    ----------
    airspeed : float or ndarray
        True airspeed [m/s].
    weight : float or ndarray
        Aircraft weight [N].
    costate : float or ndarray
        Weight costate ``J_W`` [USD/N].
    problem : CruiseProblem
        Aircraft, costs and mission.

    Returns
    -------
    float or ndarray
        ``dJ_W/dt`` [USD/(N s)].
    """
    return _costate_rate(_constants(problem), airspeed, weight, costate)


def _costate_rate(k: _Constants, v, w, lam):
    return -(k.a * v + (k.c_w - lam) * k.s) * drag_weight_derivative(v, w, k.rho, k.wing_area,
                                                                      k.cd2)


def _rates(k: _Constants, v, w, lam):
    """Everything along the route per unit time: the ODE right-hand sides and the DOC terms."""
    d = drag(v, w, k.rho, k.wing_area, k.cd0, k.cd2)
    current = battery_current(d, v, k.beta, k.eta, k.voltage)
    f = fuel_weight_rate(d, k.tsfc, k.beta, k.gravity)
    rt, re, rf = doc_rates(k.time_cost, k.electricity_price, k.fuel_price, k.voltage * current,
                           f, k.heating_value, k.gravity)
    return d, current, f, _costate_rate(k, v, w, lam), rt, re, rf


def hamiltonian(airspeed, weight, costate, position_costate, problem: CruiseProblem):
    """Time-domain Hamiltonian ``H = L + lambda_r v - J_W f`` (zero on a free-time optimum).

    ``L`` is the DOC integrand (USD/s) and ``lambda_r`` the constant costate of position; the
    battery charge has a zero costate because its final value is free.

    Parameters
    ----------
    airspeed, weight, costate : float or ndarray
        [m/s], [N], [USD/N].
    position_costate : float
        ``lambda_r`` [USD/m].
    problem : CruiseProblem
        Aircraft, costs and mission.

    Returns
    -------
    float or ndarray
        ``H`` [USD/s].
    """
    k = _constants(problem)
    _, _, f, _, rt, re, rf = _rates(k, airspeed, weight, costate)
    return rt + re + rf + position_costate * airspeed - costate * f
