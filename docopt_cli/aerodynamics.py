"""Steady level-flight aerodynamics with a parabolic drag polar (paper eqs. 6-8).

Plain arithmetic, so every function takes floats or numpy arrays alike.
"""

from __future__ import annotations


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
