"""Unit factors of the core and of the reports: the one place where a display unit is defined.

Everything the core computes is in SI (and US dollars); these factors convert for display
(``charge / AMPERE_HOUR`` in Ah, ``airspeed / KILOMETRE_PER_HOUR`` in km/h) and name the
non-SI units that the paper's tables use. Parsing units written in configs is the config
layer's job (:mod:`docopt_cli.config.quantities`).
"""

from __future__ import annotations

#: One kilometre [m].
KILOMETRE = 1000.0
#: One hour [s].
HOUR = 3600.0
#: One ampere-hour [C].
AMPERE_HOUR = 3600.0
#: One kilowatt-hour [J].
KILOWATT_HOUR = 3.6e6
#: One kilometre per hour [m/s].
KILOMETRE_PER_HOUR = KILOMETRE / HOUR


def readable(value: float, decimals: int = 1) -> str:
    """A number for a message: fixed-point with ``decimals`` in the range people read
    (1e-3 to 1e9), else three significant digits in exponent form, never hundreds of
    digits."""
    if value == 0 or 1e-3 <= abs(value) < 1e9:
        return f"{value:.{decimals}f}"
    return f"{value:.3g}"
