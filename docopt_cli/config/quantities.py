"""Physical quantities at the configuration edge: strings with units, parsed by pint.

Every physical config field accepts a plain number, taken as SI (with US dollars for money),
or a string such as ``"1800 USD/h"`` or ``"421 A*h"``. Currency is a pint dimension of its
own, ``[currency]``, with ``USD`` as its unit. This module is the only place where units written in
configs are converted; the core sees SI floats (display units are in :mod:`docopt_cli.units`).

pint is imported on the first string that needs it, so that configs written in SI numbers do
not pay for its import.
"""

from __future__ import annotations

import math
from functools import lru_cache
from typing import Annotated, Any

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
def registry() -> Any:
    """The unit registry, with ``USD`` as the base unit of a ``[currency]`` dimension."""
    import pint

    try:  # the parsed definitions are cached in the user's cache folder: 3x faster starts
        ureg: Any = pint.UnitRegistry(autoconvert_offset_to_baseunit=True, cache_folder=":auto:")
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
# Each alias is a float field that also takes a string with units, converted to the SI unit
# of its kind before pydantic's own checks (``gt=0`` and so on) run on the float.


def _to_si(kind: str) -> BeforeValidator:
    return BeforeValidator(lambda value: to_si(value, kind))


def _schema(kind: str) -> WithJsonSchema:
    return WithJsonSchema({
        "anyOf": [{"type": "number"}, {"type": "string"}],
        "description": f"number in {SI_UNITS[kind] or '1'}, or a string with units",
    })


Length = Annotated[float, _to_si("length"), _schema("length")]
Area = Annotated[float, _to_si("area"), _schema("area")]
Mass = Annotated[float, _to_si("mass"), _schema("mass")]
Force = Annotated[float, _to_si("force"), _schema("force")]
Density = Annotated[float, _to_si("density"), _schema("density")]
Acceleration = Annotated[float, _to_si("acceleration"), _schema("acceleration")]
Voltage = Annotated[float, _to_si("voltage"), _schema("voltage")]
Charge = Annotated[float, _to_si("charge"), _schema("charge")]
Energy = Annotated[float, _to_si("energy"), _schema("energy")]
SpecificEnergy = Annotated[float, _to_si("specific_energy"), _schema("specific_energy")]
Tsfc = Annotated[float, _to_si("tsfc"), _schema("tsfc")]
TimeCost = Annotated[float, _to_si("time_cost"), _schema("time_cost")]
EnergyPrice = Annotated[float, _to_si("energy_price"), _schema("energy_price")]
Fraction = Annotated[float, _to_si("dimensionless"), _schema("dimensionless")]
Velocity = Annotated[float, _to_si("velocity"), _schema("velocity")]
Power = Annotated[float, _to_si("power"), _schema("power")]
