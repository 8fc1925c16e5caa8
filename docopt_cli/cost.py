"""Direct operating cost rates (paper eq. 9).

``DOC = integral of (C_t + C_i kappa_i U i + C_f kappa_f f) dt`` with ``kappa_f = e / g``.
Prices are in SI: electricity and fuel in USD/J, so ``kappa_i`` is 1.
"""

from __future__ import annotations


def doc_rates(time_cost, electricity_price, fuel_price, electric_power, fuel_weight_rate,
              fuel_heating_value, gravity):
    """The three terms of the DOC integrand (paper eq. 9).

    Parameters
    ----------
    time_cost : float
        Time-related cost ``C_t`` [USD/s].
    electricity_price : float
        Price of battery energy [USD/J].
    fuel_price : float
        Price of fuel energy [USD/J].
    electric_power : float or ndarray
        Power drawn from the battery, ``U i`` [W].
    fuel_weight_rate : float or ndarray
        Rate of weight loss from burning fuel, ``f`` [N/s].
    fuel_heating_value : float
        Lower heating value of the fuel ``e`` [J/kg].
    gravity : float
        Gravitational acceleration ``g`` [m/s^2].

    Returns
    -------
    tuple of (float or ndarray)
        Time, electricity and fuel cost rates [USD/s].
    """
    return (
        time_cost + 0.0 * electric_power,
        electricity_price * electric_power,
        fuel_weight_price(fuel_price, fuel_heating_value, gravity) * fuel_weight_rate,
    )


def fuel_weight_price(fuel_price, fuel_heating_value, gravity):
    """The price of one newton of fuel, ``c_w = C_f e / g`` [USD/N] (``C_f kappa_f``, eq. 9).

    Parameters
    ----------
    fuel_price : float
        Price of fuel energy ``C_f`` [USD/J].
    fuel_heating_value : float
        Lower heating value ``e`` [J/kg].
    gravity : float
        Gravitational acceleration ``g`` [m/s^2].

    Returns
    -------
    float
        [USD/N].
    """
    return fuel_price * fuel_heating_value / gravity


def woehler_wear(depth, pack_price, cycle_life, at_depth, exponent):
    """Battery wear of one flight by a Woehler curve: the pack price times the fraction of its
    life that a discharge of ``depth`` uses, ``(depth / at_depth)^exponent / cycle_life``
    [USD], and its derivative in the depth [USD per unit depth]. No wear for a depth <= 0.

    Parameters
    ----------
    depth : float
        Depth of discharge: the fraction of the charge capacity drawn [-].
    pack_price : float
        Price of a new pack [USD].
    cycle_life : float
        Cycles to end of life at ``at_depth`` [-].
    at_depth : float
        Depth of discharge of the rated cycle life [-].
    exponent : float
        Woehler exponent [-].

    Returns
    -------
    tuple of float
        ``(wear, d wear / d depth)``.
    """
    if depth <= 0.0:
        return 0.0, 0.0
    ratio = depth / at_depth
    wear = pack_price * ratio ** exponent / cycle_life
    return wear, exponent * wear / depth
