"""Physical quantities at the configuration edge: strings with units, parsed by pint.

Every physical config field accepts a plain number, taken as SI (with US dollars for money),
or a string such as ``"1800 USD/h"`` or ``"421 A*h"``. Currency is a pint dimension of its
own, ``[currency]``, with ``USD`` as its unit. This module is the only place where units are
converted; the core sees SI floats.

pint is imported on the first string that needs it, so that configs written in SI numbers do
not pay for its import.
"""

from __future__ import annotations

import math
from functools import lru_cache
from typing import Annotated

from pydantic import BeforeValidator, WithJsonSchema

#: SI unit of each kind of quantity the configs use, as pint understands it.
SI_UNITS = {
    "length": "m",
    "area": "m^2",
    "mass": "kg",
    "force": "N",
    "density": "kg/m^3",
    "acceleration": "m/s^2",
    "voltage": "V",
    "charge": "C",
    "energy": "J",
    "specific_energy": "J/kg",
    "tsfc": "kg/(N*s)",
    "time_cost": "USD/s",
    "energy_price": "USD/J",
    "dimensionless": "",
    "velocity": "m/s",
    "power": "W",
}


@lru_cache(maxsize=1)
def registry():
    """The unit registry, with ``USD`` as the base unit of a ``[currency]`` dimension."""
    import pint

    try:  # the parsed definitions are cached in the user's cache folder: 3x faster starts
        ureg = pint.UnitRegistry(autoconvert_offset_to_baseunit=True, cache_folder=":auto:")
    except Exception:  # an unwritable cache folder must not stop the tool
        ureg = pint.UnitRegistry(autoconvert_offset_to_baseunit=True)
    ureg.define("USD = [currency] = usd = dollar")
    ureg.define("cent = 0.01 USD = ct")
    return ureg


class UnitError(ValueError):
    """A value that cannot be read as the expected kind of quantity."""


@lru_cache(maxsize=512)
def _parse(text: str, kind: str) -> float:
    import pint

    ureg = registry()
    unit = SI_UNITS[kind]
    try:
        quantity = ureg.Quantity(text)
    except (pint.errors.PintError, ValueError, TypeError, AttributeError, SyntaxError,
            KeyError, IndexError, ZeroDivisionError, OverflowError) as exc:
        raise UnitError(f"cannot read {text!r} as a quantity ({_reason(exc)})") from None
    target = ureg.Quantity(1.0, unit) if unit else ureg.Quantity(1.0)
    if quantity.dimensionality != target.dimensionality:
        got = str(quantity.dimensionality) if not quantity.unitless else "a plain number"
        want = unit or "a plain number"
        raise UnitError(f"{text!r} has dimensions of {got}; expected {kind.replace('_', ' ')} "
                        f"(e.g. {want})")
    value = float(quantity.to(unit).magnitude) if unit else float(quantity.to("").magnitude)
    if not math.isfinite(value):
        raise UnitError(f"{text!r} is not a finite number")
    return value


def _reason(exc: Exception) -> str:
    text = str(exc).strip().splitlines()[0] if str(exc).strip() else type(exc).__name__
    return text[:120]


def to_si(value, kind: str) -> float:
    """Convert a config value to a float in the SI unit of ``kind``.

    Parameters
    ----------
    value : int, float or str
        A plain number (already SI) or a string with units, e.g. ``"77.3 m^2"``.
    kind : str
        A key of :data:`SI_UNITS`.

    Returns
    -------
    float
        The magnitude in SI units.

    Raises
    ------
    UnitError
        When the string cannot be parsed or has the wrong dimensions.
    """
    if isinstance(value, bool):
        raise UnitError("expected a number or a string with units, not a boolean")
    if isinstance(value, (int, float)):
        value = float(value)
        if not math.isfinite(value):
            raise UnitError("must be a finite number")
        return value
    if isinstance(value, str):
        text = value.strip()
        if not text:
            raise UnitError("empty string")
        if len(text) > 200:
            raise UnitError("quantity string is too long")
        try:
            return float(text)
        except ValueError:
            pass
        return _parse(text, kind)
    raise UnitError(f"expected a number or a string with units, got {type(value).__name__}")


# --------------------------------------------------------------------------- typed fields

KWH = 3.6e6  # J


def _quantity(kind: str):
    unit = SI_UNITS[kind] or "1"

    def convert(value):
        return to_si(value, kind)

    return Annotated[
        float,
        BeforeValidator(convert),
        WithJsonSchema({
            "anyOf": [{"type": "number"}, {"type": "string"}],
            "description": f"number in {unit}, or a string with units",
        }),
    ]


Length = _quantity("length")
Area = _quantity("area")
Mass = _quantity("mass")
Force = _quantity("force")
Density = _quantity("density")
Acceleration = _quantity("acceleration")
Voltage = _quantity("voltage")
Charge = _quantity("charge")
Energy = _quantity("energy")
SpecificEnergy = _quantity("specific_energy")
Tsfc = _quantity("tsfc")
TimeCost = _quantity("time_cost")
EnergyPrice = _quantity("energy_price")
Fraction = _quantity("dimensionless")
Velocity = _quantity("velocity")
Power = _quantity("power")
