"""Steady level-flight aerodynamics with a parabolic drag polar (paper eqs. 6-8).

Plain arithmetic, so every function takes floats or numpy arrays alike.
"""

from __future__ import annotations

import math

import numpy as np


def lift_coefficient(airspeed, weight, air_density, wing_area):
    """Lift coefficient in steady level flight, ``C_L = 2 W / (rho S v^2)`` (paper eq. 6).

    Parameters
    ----------
    airspeed : float or ndarray
        True airspeed [m/s].
    weight : float or ndarray
        Aircraft weight, equal to lift [N].
    air_density : float
        Air density [kg/m^3].
    wing_area : float
        Wing reference area [m^2].

    Returns
    -------
    float or ndarray
        Lift coefficient [-].
    """
    return 2.0 * weight / (air_density * wing_area * airspeed * airspeed)


def drag(airspeed, weight, air_density, wing_area, cd0, cd2):
    """Drag in steady level flight (paper eq. 8).

    ``D = 1/2 C_D0 rho S v^2 + 2 C_D2 W^2 / (rho S v^2)``.

    Parameters
    ----------
    airspeed : float or ndarray
        True airspeed [m/s].
    weight : float or ndarray
        Aircraft weight [N].
    air_density : float
        Air density [kg/m^3].
    wing_area : float
        Wing reference area [m^2].
    cd0 : float
        Zero-lift drag coefficient [-].
    cd2 : float
        Induced drag coefficient, ``C_D = C_D0 + C_D2 C_L^2`` [-].

    Returns
    -------
    float or ndarray
        Drag, equal to thrust [N].
    """
    q_s = air_density * wing_area * airspeed * airspeed
    return 0.5 * cd0 * q_s + 2.0 * cd2 * weight * weight / q_s


def drag_weight_derivative(airspeed, weight, air_density, wing_area, cd2):
    """Partial derivative of drag with respect to weight, ``dD/dW = 4 C_D2 W / (rho S v^2)``.

    Parameters
    ----------
    airspeed : float or ndarray
        True airspeed [m/s].
    weight : float or ndarray
        Aircraft weight [N].
    air_density : float
        Air density [kg/m^3].
    wing_area : float
        Wing reference area [m^2].
    cd2 : float
        Induced drag coefficient [-].

    Returns
    -------
    float or ndarray
        ``dD/dW`` [N/N].
    """
    return 4.0 * cd2 * weight / (air_density * wing_area * airspeed * airspeed)


def drag_factors(air_density, wing_area, cd0, cd2):
    """The drag polar as ``D = A v^2 + K W^2 / v^2`` (paper eq. 8): ``(A, K)``.

    ``A = C_D0 rho S / 2`` [kg/m] and ``K = 2 C_D2 / (rho S)`` [m/kg]; the solver and the flight
    envelope work with these two numbers.

    Parameters
    ----------
    air_density : float
        Air density [kg/m^3].
    wing_area : float
        Wing reference area [m^2].
    cd0, cd2 : float
        Zero-lift and induced drag coefficients [-].

    Returns
    -------
    tuple of float
        ``(A, K)``.
    """
    return 0.5 * cd0 * air_density * wing_area, 2.0 * cd2 / (air_density * wing_area)


def stall_speed(weight, air_density, wing_area, cl_max):
    """Stall speed in level flight, ``sqrt(2 W / (rho S C_Lmax))`` (eq. 6 at ``C_L = C_Lmax``).

    Parameters
    ----------
    weight : float or ndarray
        Aircraft weight [N].
    air_density : float
        Air density [kg/m^3].
    wing_area : float
        Wing reference area [m^2].
    cl_max : float
        Maximum lift coefficient [-].

    Returns
    -------
    float or ndarray
        Stall speed [m/s].
    """
    return (2.0 * weight / (air_density * wing_area * cl_max)) ** 0.5


# ------------------------------------------------------------------ compressibility (Korn)

#: The Korn equation's offset from the drag-divergence to the critical Mach number,
#: ``(0.1 / 80)^(1/3)``: where ``dCD = 20 (M - Mcrit)^4`` reaches a slope of 0.1 per Mach.
KORN_OFFSET = (0.1 / 80.0) ** (1.0 / 3.0)


def critical_mach(lift_coefficient, sweep, thickness_ratio, airfoil_factor):
    """Critical Mach number by the Korn equation (Mason's form, as OpenAP uses it).

    ``Mcrit = k_A / cos L - (t/c) / cos^2 L - C_L / (10 cos^3 L) - (0.1 / 80)^(1/3)``.

    Parameters
    ----------
    lift_coefficient : float or ndarray
        Lift coefficient [-].
    sweep : float
        Wing sweep ``L`` (quarter-chord or mid-chord, as the airfoil factor was fitted) [rad].
    thickness_ratio : float
        Thickness-to-chord ratio ``t/c`` [-].
    airfoil_factor : float
        Technology factor ``k_A``: 0.87 for conventional sections, 0.95 for supercritical [-].

    Returns
    -------
    float or ndarray
        [-].
    """
    c = math.cos(sweep)
    return (airfoil_factor / c - thickness_ratio / (c * c) - lift_coefficient / (10.0 * c ** 3)
            - KORN_OFFSET)


def wave_drag_coefficient(mach, lift_coefficient, sweep, thickness_ratio, airfoil_factor):
    """Wave-drag coefficient ``dCD = 20 (M - Mcrit)^4`` above the critical Mach number (Lock's
    rise, with Korn's ``Mcrit``), 0 below it [-].

    The quartic rise is fitted up to about the drag-divergence Mach ``Mcrit + 0.108``; well
    beyond it (``M - Mcrit`` over about 0.2) it is an extrapolation (see docs/physics.md).
    """
    x = mach - critical_mach(lift_coefficient, sweep, thickness_ratio, airfoil_factor)
    return 20.0 * np.maximum(x, 0.0) ** 4


def drag_partials(airspeed: float, weight: float, air_density: float, wing_area: float,
                  cd0: float, cd2: float, speed_of_sound: float, sweep: float,
                  thickness_ratio: float, airfoil_factor: float):
    """Drag with the Korn wave drag, and its partial derivatives, at one point (floats).

    ``D = q S (C_D0 + dCD(M, C_L)) + 2 C_D2 W^2 / (rho S v^2)`` with ``q = rho v^2 / 2``,
    ``M = v / a`` and ``C_L = 2 W / (rho S v^2)``; ``dCD`` from :func:`wave_drag_coefficient`:
    ``d dCD = 80 x^3 dx`` with ``x = M - Mcrit``, ``dx/dv = 1/a - 2 C_L / (10 cos^3 L v)``
    and ``dx/dW = C_L / (10 cos^3 L W)``.

    Returns
    -------
    tuple of float
        ``(D, dD/dv, dD/dW, wave drag)`` [N], [N s/m], [-], [N].
    """
    return korn_drag_partials(airspeed, weight, air_density, wing_area, cd0, cd2,
                              speed_of_sound, *korn_constants(sweep, thickness_ratio,
                                                              airfoil_factor))


def korn_constants(sweep: float, thickness_ratio: float, airfoil_factor: float):
    """``(Mcrit at C_L = 0, 10 cos^3 L)``: the wing's constants of the Korn equation, for
    :func:`korn_drag_partials` (``Mcrit = Mcrit0 - C_L / (10 cos^3 L)``)."""
    return (critical_mach(0.0, sweep, thickness_ratio, airfoil_factor),
            10.0 * math.cos(sweep) ** 3)


def korn_drag_partials(airspeed: float, weight: float, air_density: float, wing_area: float,
                       cd0: float, cd2: float, speed_of_sound: float, mcrit0: float,
                       c3: float):
    """:func:`drag_partials` with the wing's constants :func:`korn_constants` worked out
    once (the solver's inner loop)."""
    qs = 0.5 * air_density * wing_area * airspeed * airspeed
    cl = weight / qs
    induced = cd2 * cl * cl * qs
    x = airspeed / speed_of_sound - mcrit0 + cl / c3
    if x > 0.0:
        dcd = 20.0 * x ** 4
        slope = 80.0 * x ** 3
        dx_dv = 1.0 / speed_of_sound - 2.0 * cl / (c3 * airspeed)
        dx_dw = cl / (c3 * weight)
    else:
        dcd = slope = dx_dv = dx_dw = 0.0
    wave = qs * dcd
    d = qs * cd0 + wave + induced
    d_v = 2.0 * qs * (cd0 + dcd) / airspeed + qs * slope * dx_dv - 2.0 * induced / airspeed
    d_w = qs * slope * dx_dw + 2.0 * induced / weight
    return d, d_v, d_w, wave
