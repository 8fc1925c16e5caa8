"""Heights of buildings from their properties: a height (a number of metres or a string such as
``"18 m"`` or ``"60 ft"``), else a number of levels times a level height.

Numbers are read by the config's quantity parser (:mod:`docopt_cli.config.quantities`), so a
height in a data file has the syntax of a length in a config: ``"30,5 m"`` is refused, not
read as something else.
"""

from __future__ import annotations

from ..config.quantities import UnitError, parse_number, to_si

_FOOT = 0.3048
#: Most levels a building may have.
MAX_LEVELS = 500


class Unreadable(ValueError):
    """A height or a number of levels that is given but cannot be read (the message says why)."""


def _missing(value) -> bool:
    return value is None or (isinstance(value, str) and not value.strip())


def parse_height(value) -> float | None:
    """Metres from a height property; None when it is missing (absent or an empty string).

    Numbers are metres; strings are lengths as in a config (``"18"``, ``"18 m"``, ``"60 ft"``,
    and OpenStreetMap's ``60'`` for feet).

    Raises
    ------
    Unreadable
        For a value that is given but is not a finite length >= 0 (``"30,5 m"``, ``"tall"``,
        ``-3``, ``True``).
    """
    if _missing(value):
        return None
    try:
        if isinstance(value, str) and value.strip().endswith("'"):
            v = parse_number(value.strip()[:-1]) * _FOOT
        elif isinstance(value, str):
            v = to_si(value, "length")
        else:
            v = parse_number(value)
    except UnitError as exc:
        raise Unreadable(str(exc)) from None
    if v < 0:
        raise Unreadable(f"{str(value)[:30]!r} is negative")
    return v


def parse_levels(value) -> float | None:
    """A number of levels (``building:levels``), from 0 to :data:`MAX_LEVELS`; None when
    missing.

    Raises
    ------
    Unreadable
        For a value that is given but is not such a number.
    """
    if _missing(value):
        return None
    try:
        v = parse_number(value)
    except UnitError as exc:
        raise Unreadable(str(exc)) from None
    if not 0 <= v <= MAX_LEVELS:
        raise Unreadable(f"{v:g} levels is not between 0 and {MAX_LEVELS}")
    return v
