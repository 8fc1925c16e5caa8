"""International Standard Atmosphere (ISA, ICAO Doc 7488), troposphere and lower stratosphere.

Plain functions on SI floats or numpy arrays. Altitudes are geometric (height above mean sea
level, what a config means by "10 km"); they are converted to geopotential altitude, in which
the ISA layers are defined: the linear troposphere (lapse rate -6.5 K/km up to 11 km
geopotential) and the isothermal layer above it. Valid from -500 m to 20 km.
"""

from __future__ import annotations

import numpy as np

#: Standard gravity [m/s^2] (used by ISA's definition of geopotential altitude).
STANDARD_GRAVITY = 9.80665
#: Specific gas constant of dry air [J/(kg K)].
GAS_CONSTANT_AIR = 287.05287
#: Ratio of specific heats of air [-].
HEAT_CAPACITY_RATIO = 1.4
#: Sea-level temperature [K], pressure [Pa].
SEA_LEVEL_TEMPERATURE = 288.15
SEA_LEVEL_PRESSURE = 101_325.0
#: Tropospheric lapse rate [K/m].
LAPSE_RATE = -0.0065
#: Earth radius used by the geopotential altitude (U.S. Standard Atmosphere 1976) [m].
EARTH_RADIUS = 6_356_766.0
#: Tropopause geopotential altitude [m]; lowest and highest geometric altitudes covered [m].
TROPOPAUSE_ALTITUDE = 11_000.0
MIN_ALTITUDE = -500.0
MAX_ALTITUDE = 20_000.0

_TROPOPAUSE_TEMPERATURE = SEA_LEVEL_TEMPERATURE + LAPSE_RATE * TROPOPAUSE_ALTITUDE
_TROPOPAUSE_PRESSURE = SEA_LEVEL_PRESSURE * (_TROPOPAUSE_TEMPERATURE / SEA_LEVEL_TEMPERATURE) ** (
    -STANDARD_GRAVITY / (LAPSE_RATE * GAS_CONSTANT_AIR)
)


def geopotential_altitude(altitude):
    """Geopotential altitude ``H = R z / (R + z)`` of a geometric altitude ``z``.

    Parameters
    ----------
    altitude : float or array_like
        Geometric altitude above mean sea level [m].

    Returns
    -------
    float or ndarray
        Geopotential altitude [m].
    """
    return _scalar_or_array(_geopotential(np.asarray(altitude, dtype=float)))


def _geopotential(z):
    return EARTH_RADIUS * z / (EARTH_RADIUS + z)


def _check_altitude(altitude):
    """Geopotential altitude of a geometric one, after checking it is in the model's range."""
    z = np.asarray(altitude, dtype=float)
    if np.any(~np.isfinite(z)) or np.any(z < MIN_ALTITUDE) or np.any(z > MAX_ALTITUDE):
        raise ValueError(f"altitude must be within [{MIN_ALTITUDE:.0f}, {MAX_ALTITUDE:.0f}] m for "
                         "the ISA model")
    return _geopotential(z)


def _scalar_or_array(x):
    return float(x) if np.ndim(x) == 0 else x


def temperature(altitude):
    """ISA static temperature.

    Parameters
    ----------
    altitude : float or array_like
        Geometric altitude above mean sea level [m].

    Returns
    -------
    float or ndarray
        Static temperature [K].
    """
    h = _check_altitude(altitude)
    t = np.where(
        h <= TROPOPAUSE_ALTITUDE, SEA_LEVEL_TEMPERATURE + LAPSE_RATE * h, _TROPOPAUSE_TEMPERATURE
    )
    return _scalar_or_array(t)


def pressure(altitude):
    """ISA static pressure.

    Parameters
    ----------
    altitude : float or array_like
        Geometric altitude above mean sea level [m].

    Returns
    -------
    float or ndarray
        Static pressure [Pa].
    """
    h = _check_altitude(altitude)
    t = SEA_LEVEL_TEMPERATURE + LAPSE_RATE * np.minimum(h, TROPOPAUSE_ALTITUDE)
    troposphere = SEA_LEVEL_PRESSURE * (t / SEA_LEVEL_TEMPERATURE) ** (
        -STANDARD_GRAVITY / (LAPSE_RATE * GAS_CONSTANT_AIR)
    )
    stratosphere = _TROPOPAUSE_PRESSURE * np.exp(
        -STANDARD_GRAVITY
        * (np.maximum(h, TROPOPAUSE_ALTITUDE) - TROPOPAUSE_ALTITUDE)
        / (GAS_CONSTANT_AIR * _TROPOPAUSE_TEMPERATURE)
    )
    return _scalar_or_array(np.where(h <= TROPOPAUSE_ALTITUDE, troposphere, stratosphere))


def air_density(altitude):
    """ISA air density, from the ideal-gas law ``rho = p / (R T)``.

    Parameters
    ----------
    altitude : float or array_like
        Geometric altitude above mean sea level [m].

    Returns
    -------
    float or ndarray
        Air density [kg/m^3].
    """
    return _scalar_or_array(
        np.asarray(pressure(altitude)) / (GAS_CONSTANT_AIR * np.asarray(temperature(altitude)))
    )


def speed_of_sound(altitude):
    """ISA speed of sound ``a = sqrt(gamma R T)``.

    Parameters
    ----------
    altitude : float or array_like
        Geometric altitude above mean sea level [m].

    Returns
    -------
    float or ndarray
        Speed of sound [m/s].
    """
    return _scalar_or_array(
        np.sqrt(HEAT_CAPACITY_RATIO * GAS_CONSTANT_AIR * np.asarray(temperature(altitude)))
    )
