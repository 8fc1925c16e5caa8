"""Heights of buildings from their properties: a height (a number of metres or a string such as
``"18 m"`` or ``"60 ft"``), else a number of levels times a level height."""

from __future__ import annotations

import math
import re

_NUMBER = re.compile(r"^\s*([0-9]+(?:\.[0-9]+)?)\s*(m|metres|meters|metre|meter|ft|feet|')?\s*$",
                     re.IGNORECASE)
_FOOT = 0.3048


def parse_height(value) -> float | None:
    """Metres from a height property, or None when missing or not a plain length.

    Numbers are metres; strings may carry ``m`` or ``ft`` (OpenStreetMap's conventions).
    Negative, infinite or unparsable values give None (the building then needs levels or the
    default height).
    """
    if value is None or isinstance(value, bool):
        return None
    if isinstance(value, (int, float)):
        v = float(value)
    else:
        m = _NUMBER.match(str(value)[:40])
        if not m:
            return None
        v = float(m.group(1))
        unit = (m.group(2) or "m").lower()
        if unit in ("ft", "feet", "'"):
            v *= _FOOT
    return v if math.isfinite(v) and v >= 0 else None


def parse_levels(value) -> float | None:
    """A number of levels (``building:levels``) as a float >= 0, or None."""
    if value is None or isinstance(value, bool):
        return None
    try:
        v = float(str(value).strip()[:20])
    except ValueError:
        return None
    return v if math.isfinite(v) and 0 <= v <= 500 else None
