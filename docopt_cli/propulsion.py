"""Energy consumption of a hybrid-electric aircraft in steady flight (paper eqs. 1-5).

The thrust equals the drag; the fraction ``hybridization`` of it comes from electric motors
fed by the battery, the rest from fuel-burning engines.
"""

from __future__ import annotations

from .units import KILOWATT_HOUR

#: Lower heating value of kerosene, as in the paper: 11.94 kWh/kg [J/kg].
KEROSENE_HEATING_VALUE = 11.94 * KILOWATT_HOUR


def battery_current(drag, airspeed, hybridization, electrical_efficiency, battery_voltage):
    """Battery current, ``i = beta D v / (eta U)`` (paper eq. 4).

    Parameters
    ----------
    drag : float or ndarray
        Drag, equal to thrust [N].
    airspeed : float or ndarray
        True airspeed [m/s].
    hybridization : float
        Fraction of thrust produced electrically, ``beta`` in [0, 1] [-].
    electrical_efficiency : float
        Battery-to-thrust-power efficiency ``eta`` [-].
    battery_voltage : float
        Supply voltage ``U`` [V].

    Returns
    -------
    float or ndarray
        Current drawn from the battery, ``-dQ/dt`` [A].
    """
    return hybridization * drag * airspeed / (electrical_efficiency * battery_voltage)


def fuel_weight_rate(drag, tsfc, hybridization, gravity):
    """Rate at which burning fuel lowers the weight, ``f = g S_fc (1 - beta) D`` (paper eq. 5).

    The paper prints ``S_fc (1 - beta) D``; with ``S_fc`` in kg/(N s) that is a mass flow, so
    the weight rate needs the factor ``g`` (see docs/paper-notes.md).

    Parameters
    ----------
    drag : float or ndarray
        Drag, equal to thrust [N].
    tsfc : float
        Thrust-specific fuel consumption ``S_fc`` [kg/(N s)].
    hybridization : float
        Fraction of thrust produced electrically, ``beta`` [-].
    gravity : float
        Gravitational acceleration [m/s^2].

    Returns
    -------
    float or ndarray
        ``-dW/dt`` [N/s].
    """
    return gravity * tsfc * (1.0 - hybridization) * drag


def charge_capacity(battery_capacity, battery_voltage):
    """Battery capacity as charge, ``E / U`` [C].

    Parameters
    ----------
    battery_capacity : float
        Usable battery energy [J].
    battery_voltage : float
        Supply voltage ``U`` [V].

    Returns
    -------
    float
        [C].
    """
    return battery_capacity / battery_voltage
