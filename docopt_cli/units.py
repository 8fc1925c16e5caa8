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
