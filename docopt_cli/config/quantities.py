"""Physical quantities at the configuration edge: a number and a unit, converted to SI.

Every physical config field accepts a plain number, taken as SI (with US dollars for money),
or a string such as ``"1800 USD/h"`` or ``"421 A*h"``: one number (a point for decimals, no
thousands separators), then a unit written as names joined by ``*``, ``/``, spaces and
parentheses, with small integer powers (``m^2``, ``s**-1``). Currency is a dimension of its own
(``USD``). This module is the only place where units written in configs are converted; the core
sees SI floats (display units are in :mod:`docopt_cli.units`).

Common units are read from the table :data:`UNITS` (with SI prefixes), so that most configs
never import pint; a unit name the table lacks is looked up in pint's registry. No input is
ever evaluated as arithmetic: ``"9**9**9 m"`` is refused, not computed.
"""

from __future__ import annotations

import math
import re
from functools import lru_cache
from typing import Annotated, Any

from pydantic import BeforeValidator, WithJsonSchema

#: SI unit of each kind of quantity the configs use.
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
    "angle": "rad",
    "resistance": "ohm",
    "current": "A",
    "rate": "1/s",
    "money": "USD",
    "time": "s",
}

#: Base dimensions, in the order of the exponent tuples below.
DIMENSIONS = ("length", "mass", "time", "current", "currency")


def _d(length=0, mass=0, time=0, current=0, currency=0) -> tuple[int, ...]:
    return (length, mass, time, current, currency)


_FORCE = _d(1, 1, -2)
_ENERGY = _d(2, 1, -2)
_POWER = _d(2, 1, -3)

#: Unit name -> (factor to SI, dimension exponents). The factors are the exact definitions
#: (international foot and pound, nautical mile 1852 m); tests check each against pint.
UNITS: dict[str, tuple[float, tuple[int, ...]]] = {
    "m": (1.0, _d(1)), "metre": (1.0, _d(1)), "meter": (1.0, _d(1)),
    "ft": (0.3048, _d(1)), "foot": (0.3048, _d(1)), "feet": (0.3048, _d(1)),
    "mi": (1609.344, _d(1)), "mile": (1609.344, _d(1)),
    "nmi": (1852.0, _d(1)), "nautical_mile": (1852.0, _d(1)),
    "g": (1e-3, _d(mass=1)), "gram": (1e-3, _d(mass=1)),
    "t": (1e3, _d(mass=1)), "tonne": (1e3, _d(mass=1)),
    "lb": (0.45359237, _d(mass=1)), "pound": (0.45359237, _d(mass=1)),
    "s": (1.0, _d(time=1)), "second": (1.0, _d(time=1)),
    "min": (60.0, _d(time=1)), "minute": (60.0, _d(time=1)),
    "h": (3600.0, _d(time=1)), "hr": (3600.0, _d(time=1)), "hour": (3600.0, _d(time=1)),
    "d": (86400.0, _d(time=1)), "day": (86400.0, _d(time=1)),
    "N": (1.0, _FORCE), "newton": (1.0, _FORCE),
    "lbf": (4.4482216152605, _FORCE),
    "J": (1.0, _ENERGY), "joule": (1.0, _ENERGY), "Wh": (3600.0, _ENERGY),
    "W": (1.0, _POWER), "watt": (1.0, _POWER),
    "hp": (745.6998715822702, _POWER), "horsepower": (745.6998715822702, _POWER),
    "V": (1.0, _d(2, 1, -3, -1)), "volt": (1.0, _d(2, 1, -3, -1)),
    "A": (1.0, _d(current=1)), "ampere": (1.0, _d(current=1)),
    "C": (1.0, _d(time=1, current=1)), "coulomb": (1.0, _d(time=1, current=1)),
    "Ah": (3600.0, _d(time=1, current=1)),
    "ohm": (1.0, _d(2, 1, -3, -2)), "Ohm": (1.0, _d(2, 1, -3, -2)),
    "Pa": (1.0, _d(-1, 1, -2)), "pascal": (1.0, _d(-1, 1, -2)),
    "kn": (1852.0 / 3600.0, _d(1, 0, -1)), "kt": (1852.0 / 3600.0, _d(1, 0, -1)),
    "knot": (1852.0 / 3600.0, _d(1, 0, -1)), "mph": (0.44704, _d(1, 0, -1)),
    "USD": (1.0, _d(currency=1)), "usd": (1.0, _d(currency=1)),
    "dollar": (1.0, _d(currency=1)), "cent": (0.01, _d(currency=1)),
    "ct": (0.01, _d(currency=1)),
    "percent": (0.01, _d()), "%": (0.01, _d()),
    "rad": (1.0, _d()), "radian": (1.0, _d()),
    "deg": (math.pi / 180.0, _d()), "degree": (math.pi / 180.0, _d()),
}
#: SI prefixes, allowed on the units in :data:`_PREFIXABLE`.
PREFIXES = {"G": 1e9, "M": 1e6, "k": 1e3, "h": 1e2, "c": 1e-2, "m": 1e-3, "u": 1e-6,
            "\u00b5": 1e-6, "\u03bc": 1e-6}
_PREFIXABLE = {"m", "g", "s", "N", "J", "Wh", "W", "V", "A", "C", "Ah", "Pa", "ohm", "Ohm"}

#: Dimensions of each kind of quantity.
KIND_DIMENSIONS = {
    "length": _d(1), "area": _d(2), "mass": _d(mass=1), "force": _FORCE,
    "density": _d(-3, 1), "acceleration": _d(1, 0, -2), "voltage": _d(2, 1, -3, -1),
    "charge": _d(time=1, current=1), "energy": _ENERGY, "specific_energy": _d(2, 0, -2),
    "tsfc": _d(-1, 0, 1), "time_cost": _d(time=-1, currency=1),
    "energy_price": _d(-2, -1, 2, 0, 1), "dimensionless": _d(), "velocity": _d(1, 0, -1),
    "time": _d(time=1),
    "power": _POWER, "angle": _d(), "resistance": _d(2, 1, -3, -2), "current": _d(current=1),
    "rate": _d(time=-1), "money": _d(currency=1),
}

#: Longest quantity string read [characters].
MAX_QUANTITY_LENGTH = 200
#: Largest power of a unit (``m^3``, ``s^-2``); anything larger is refused, not computed.
MAX_EXPONENT = 4

_NUMBER = re.compile(r"[+-]?(?:\d+(?:\.\d*)?|\.\d+)(?:[eE][+-]?\d{1,3})?")
_TOKEN = re.compile(r"\s*(?:(\*\*|\^)\s*([+-]?\d+)|([*/·()])|([A-Za-z_%\u00b5\u03bc\u00b0]+))")


class UnitError(ValueError):
    """A value that cannot be read as the expected kind of quantity."""


@lru_cache(maxsize=1)
def registry() -> Any:
    """The pint unit registry, with ``USD`` as the base unit of a ``[currency]`` dimension (only
    for unit names that :data:`UNITS` lacks)."""
    import pint

    try:  # the parsed definitions are cached in the user's cache folder: 3x faster starts
        ureg: Any = pint.UnitRegistry(autoconvert_offset_to_baseunit=True, cache_folder=":auto:")
    except Exception:  # an unwritable cache folder must not stop the tool
        ureg = pint.UnitRegistry(autoconvert_offset_to_baseunit=True)
    ureg.define("USD = [currency] = usd = dollar")
    ureg.define("cent = 0.01 USD = ct")
    return ureg


def _pint_unit(name: str) -> tuple[float, tuple[int, ...]]:
    """Factor and dimensions of one unit name from pint (names the table lacks)."""
    import pint

    ureg = registry()
    try:
        q = ureg.Quantity(1.0, ureg.parse_units(name)).to_base_units()
    except (pint.errors.PintError, ValueError, TypeError, AttributeError, KeyError,
            SyntaxError, AssertionError):
        raise UnitError(f"unknown unit {name!r}") from None
    base = {"[length]": 0, "[mass]": 1, "[time]": 2, "[current]": 3, "[currency]": 4}
    dims = [0] * 5
    for dim, power in q.dimensionality.items():
        if dim not in base or power != int(power):
            raise UnitError(f"unit {name!r} has dimensions doc-aero does not use ({dim})")
        dims[base[dim]] = int(power)
    return float(q.magnitude), tuple(dims)


@lru_cache(maxsize=256)
def unit_factor(name: str) -> tuple[float, tuple[int, ...]]:
    """Factor to SI and dimension exponents of one unit name (with an optional SI prefix)."""
    if name in UNITS:
        return UNITS[name]
    for prefix, scale in PREFIXES.items():
        base = name[len(prefix):]
        if name.startswith(prefix) and base in _PREFIXABLE:
            factor, dims = UNITS[base]
            return scale * factor, dims
    return _pint_unit(name)


def _parse_unit(text: str) -> tuple[float, tuple[int, ...]]:
    """Factor and dimensions of a unit expression: names joined by ``*``, ``/``, spaces and
    parentheses, each with an optional small integer power. ``/`` divides by the next factor
    only (``kg/N/s`` is ``kg / (N s)``), as pint reads it."""
    tokens: list[tuple[str, Any]] = []
    pos = 0
    while pos < len(text):
        m = _TOKEN.match(text, pos)
        if m is None or m.end() == pos:
            if text[pos:].strip() == "":
                break
            raise UnitError(f"cannot read the unit {text!r} (at {text[pos:pos + 10]!r})")
        pos = m.end()
        if m.group(1):
            tokens.append(("pow", int(m.group(2))))
        elif m.group(3):
            tokens.append(("op", "*" if m.group(3) == "·" else m.group(3)))
        else:
            tokens.append(("name", m.group(4)))
    at = 0

    def peek():
        return tokens[at] if at < len(tokens) else (None, None)

    def atom():
        nonlocal at
        kind, value = peek()
        if kind == "name":
            at += 1
            result = unit_factor(str(value))
        elif (kind, value) == ("op", "("):
            at += 1
            result = expr()
            if peek() != ("op", ")"):
                raise UnitError(f"cannot read the unit {text!r} (unbalanced parentheses)")
            at += 1
        else:
            raise UnitError(f"cannot read the unit {text!r}")
        kind, value = peek()
        if kind == "pow":
            at += 1
            if abs(int(value)) > MAX_EXPONENT:
                raise UnitError(f"the unit {text!r} has a power above {MAX_EXPONENT}")
            factor, dims = result
            result = (factor ** int(value), tuple(d * int(value) for d in dims))
        return result

    def expr():
        nonlocal at
        factor, dims = atom()
        while True:
            kind, value = peek()
            if (kind, value) == ("op", ")") or kind is None:
                return factor, dims
            sign = 1
            if kind == "op" and value in "*/":
                sign = -1 if value == "/" else 1
                at += 1
            f2, d2 = atom()
            factor = factor * f2 if sign > 0 else factor / f2
            dims = tuple(a + sign * b for a, b in zip(dims, d2))

    if not tokens:
        return 1.0, _d()
    result = expr()
    if at != len(tokens):
        raise UnitError(f"cannot read the unit {text!r}")
    return result


def _dimension_text(dims: tuple[int, ...]) -> str:
    """Dimensions as pint writes them: ``[mass]``, ``[length] ** 2 / [time]``."""
    def part(name, power):
        return f"[{name}]" + (f" ** {abs(power)}" if abs(power) != 1 else "")

    num = [part(n, p) for n, p in zip(DIMENSIONS, dims) if p > 0]
    den = [part(n, p) for n, p in zip(DIMENSIONS, dims) if p < 0]
    if not num and not den:
        return "a plain number"
    return " * ".join(num or ["1"]) + "".join(f" / {d}" for d in den)


def _check_number_end(text: str, rest: str, what: str) -> None:
    """Refuse what follows a number when it continues the number in another syntax: a decimal
    comma or a thousands separator (``0,06``, ``1,800``, ``1_800``, ``1'800``), a space inside it
    (``1 800``), a second point."""
    if rest[:1] in (",", "_", "'") and rest[1:2].isdigit():
        raise UnitError(f"cannot read {text!r}: write numbers with a decimal point and without "
                        "thousands separators (e.g. 0.06, 1800)")
    if rest[:1].isspace() and rest.lstrip()[:1].isdigit():
        raise UnitError(f"cannot read {text!r}: one number{what} (no spaces inside "
                        "the number: write 1800, not 1 800)")
    if rest[:1] == "." or rest[:1].isdigit():
        raise UnitError(f"cannot read {text!r} as a {'quantity' if what else 'number'}")


def _finite(value: int | float) -> float:
    """A YAML or JSON number as a finite float."""
    try:
        number = float(value)
    except OverflowError:
        raise UnitError(f"the number {str(value)[:20]}... is too large") from None
    if not math.isfinite(number):
        raise UnitError("must be a finite number")
    return number


def split_number(text: str) -> tuple[str, str] | None:
    """The number that ``text`` starts with, in the syntax of quantity strings (a point for
    decimals, an optional sign and exponent: ``-1.5e3``), and the rest of ``text``; or None
    when it does not start with one. The one reading of a number's digits that the parsers of
    quantities, plain numbers and memory sizes share."""
    m = _NUMBER.match(text)
    return None if m is None else (m.group(0), text[m.end():])


def number_and_unit(text: str) -> tuple[float, str]:
    """The finite number a quantity string starts with, in the syntax of
    :func:`split_number`, and the unit after it (stripped; empty for a plain number): the
    reading of a sweep range's ends.

    Raises
    ------
    UnitError
        Where ``text`` does not start with a number, continues it in another syntax
        (``1_000 m``, ``30,5 km``, ``1 000 m``) or holds one too large for a float.
    """
    text = text.strip()
    split = split_number(text)
    if split is None:
        raise UnitError(f"{text[:40]!r} is not a number with a unit")
    digits, rest = split
    _check_number_end(text, rest, " with a unit")
    number = float(digits)
    if not math.isfinite(number):
        raise UnitError(f"{text[:40]!r} is not a finite number")
    return number, rest.strip()


def parse_number(value) -> float:
    """One finite number in the syntax of quantity strings: a point for decimals, no thousands
    separators, no spaces inside, an optional exponent (``-1.5e3``); or an int or float (a JSON
    or YAML number). This is how every number in a data file (a CSV cell, a GeoJSON coordinate,
    a NetCDF attribute) is read, so that one cell means the same everywhere.

    Raises
    ------
    UnitError
        For anything else, including ``inf``, ``nan``, booleans and numbers too large for a
        float.
    """
    if isinstance(value, bool):
        raise UnitError("expected a number, not a boolean")
    if isinstance(value, (int, float)):
        return _finite(value)
    if not isinstance(value, str):
        raise UnitError(f"expected a number, got {type(value).__name__}")
    text = value.strip()
    if len(text) > MAX_QUANTITY_LENGTH:
        raise UnitError(f"number is too long (over {MAX_QUANTITY_LENGTH} characters)")
    if text.lower().lstrip("+-") in ("inf", "infinity", "nan", ".inf", ".nan"):
        raise UnitError(f"must be a finite number, not {text!r}")
    split = split_number(text)
    if split is None:
        raise UnitError(f"cannot read {text[:40]!r} as a number")
    digits, rest = split
    if rest:
        _check_number_end(text, rest, "")
        raise UnitError(f"cannot read {text[:40]!r} as a number")
    number = float(digits)
    if not math.isfinite(number):
        raise UnitError(f"{text!r} is not a finite number")
    return number


@lru_cache(maxsize=512)
def _parse(text: str, kind: str) -> float:
    split = split_number(text)
    if split is None:
        raise UnitError(f"cannot read {text!r} as a quantity: it must start with a number")
    digits, rest = split
    _check_number_end(text, rest, ", then its unit")
    number = float(digits)
    if not rest.strip():  # a plain number in a string: already SI, like a YAML number
        if not math.isfinite(number):
            raise UnitError(f"{text!r} is not a finite number")
        return number
    unit = rest.strip()
    if unit.startswith("/"):  # "3 /h": a reciprocal unit
        unit = unit[1:]
        inverse = True
        if "/" in unit:
            raise UnitError(f"cannot read {text!r}: write a reciprocal unit as /h or 1/(h s)")
    else:
        inverse = False
    try:
        factor, dims = _parse_unit(unit)
        if inverse:
            factor, dims = 1.0 / factor, tuple(-d for d in dims)
    except UnitError as exc:
        raise UnitError(f"cannot read {text!r} as a quantity ({exc})") from None
    want = KIND_DIMENSIONS[kind]
    if dims != want:
        example = SI_UNITS[kind] or "a plain number"
        raise UnitError(f"{text!r} has dimensions of {_dimension_text(dims)}; expected "
                        f"{kind.replace('_', ' ')} (e.g. {example})")
    value = number * factor
    if not math.isfinite(value):
        raise UnitError(f"{text!r} is too large")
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
        The magnitude in SI units, always finite.

    Raises
    ------
    UnitError
        When the value is not finite, the string cannot be parsed, or it has the wrong
        dimensions.
    """
    if isinstance(value, bool):
        raise UnitError("expected a number or a string with units, not a boolean")
    if isinstance(value, (int, float)):
        return _finite(value)
    if isinstance(value, str):
        text = value.strip()
        if not text:
            raise UnitError("empty string")
        if len(text) > MAX_QUANTITY_LENGTH:
            raise UnitError(f"quantity string is too long (over {MAX_QUANTITY_LENGTH} "
                            "characters)")
        if text.lower().lstrip("+-") in ("inf", "infinity", "nan", ".inf", ".nan"):
            raise UnitError(f"{text!r} is not a finite number")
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
Resistance = Annotated[float, _to_si("resistance"), _schema("resistance")]
Current = Annotated[float, _to_si("current"), _schema("current")]
Rate = Annotated[float, _to_si("rate"), _schema("rate")]
Money = Annotated[float, _to_si("money"), _schema("money")]


def to_angle(value) -> float:
    """An angle in radians from a config value: a plain number is in degrees (the convention of
    courses and wind directions), a string may carry ``deg`` or ``rad``."""
    if isinstance(value, str) and not _NUMBER.fullmatch(value.strip() or "x"):
        return to_si(value, "angle")
    return math.radians(to_si(value, "angle"))


#: An angle: a plain number in degrees clockwise from north, or a string with ``deg``/``rad``;
#: radians in SI.
Angle = Annotated[float, BeforeValidator(to_angle), WithJsonSchema({
    "anyOf": [{"type": "number"}, {"type": "string"}],
    "description": "number in degrees, or a string with units (deg, rad)"})]


#: A duration as parts that add up, "1 h 10 min", or hours and minutes "1:10" (":ss" too).
_CLOCK = re.compile(r"(\d{1,3}):([0-5]\d)(?::([0-5]\d))?")
_PART = re.compile(r"\s*([0-9][0-9.eE+-]*)\s*([A-Za-z]+)\s*")


def to_duration(value) -> float:
    """A time [s] from a config value: a plain number (seconds), a quantity ``"70 min"``,
    parts that add up, ``"1 h 10 min"``, or a clock reading ``"1:10"`` (hours and minutes)."""
    if isinstance(value, str):
        text = value.strip()
        clock = _CLOCK.fullmatch(text)
        if clock:
            h, mnt, sec = clock.groups()
            return int(h) * 3600.0 + int(mnt) * 60.0 + int(sec or 0)
        if len(text) <= MAX_QUANTITY_LENGTH:
            parts = [(m.group(1), m.group(2), m.end()) for m in _PART.finditer(text)]
            ends = [0] + [p[2] for p in parts]
            whole = len(parts) > 1 and ends[-1] == len(text) and all(
                m.start() == e for m, e in zip(_PART.finditer(text), ends))
            if whole:
                return sum(to_si(f"{n} {u}", "time") for n, u, _ in parts)
    return to_si(value, "time")


#: A duration: seconds, a quantity ("70 min"), parts ("1 h 10 min") or "1:10".
Duration = Annotated[float, BeforeValidator(to_duration), WithJsonSchema({
    "anyOf": [{"type": "number"}, {"type": "string"}],
    "description": "number in s, a string with units (70 min), parts (1 h 10 min) or h:mm"})]

_FLIGHT_LEVEL = re.compile(r"FL\s*(\d{1,3})", re.IGNORECASE)


def to_altitude(value) -> float:
    """An altitude [m]: a length, or a flight level ``FL350`` (hundreds of feet of pressure
    altitude, taken as the ISA altitude)."""
    if isinstance(value, str):
        level = _FLIGHT_LEVEL.fullmatch(value.strip())
        if level:
            return int(level.group(1)) * 30.48
    return to_si(value, "length")


#: An altitude: a length or a flight level (FL100).
Altitude = Annotated[float, BeforeValidator(to_altitude), WithJsonSchema({
    "anyOf": [{"type": "number"}, {"type": "string"}],
    "description": "number in m, a string with units, or a flight level (FL100)"})]


#: Units of a memory size [bytes], by name in lower case (any case is read: ``GB``, ``MiB``).
BYTE_UNITS = {"b": 1.0, "kb": 1e3, "mb": 1e6, "gb": 1e9, "tb": 1e12, "kib": 2.0 ** 10,
              "mib": 2.0 ** 20, "gib": 2.0 ** 30, "tib": 2.0 ** 40}
#: Most digits of a memory size's exponent (``1e15`` is read, ``1e100`` is not).
MEMORY_EXPONENT_DIGITS = 2


def to_memory_size(value) -> float | None:
    """A memory size in bytes from a number (bytes) or a string ``"<number> <unit>"`` (a unit
    of :data:`BYTE_UNITS` or none, for bytes: ``"8 GB"``, ``"512 MiB"``, ``"1.5e9"``); None
    stays None. The number is read by :func:`split_number`, without a sign and with an
    exponent of at most :data:`MEMORY_EXPONENT_DIGITS` digits.

    Raises
    ------
    ValueError
        For anything else: a boolean, a number that is not finite, a string that is not a
        memory size (one message for all of them), another type.
    """
    if value is None:
        return value
    if isinstance(value, bool):
        raise ValueError("expected a number of bytes or a string such as \"8 GB\", not a "
                         "boolean")
    if isinstance(value, (int, float)):
        if not math.isfinite(float(value)):
            raise ValueError("must be a finite number of bytes")
        return float(value)
    if isinstance(value, str):
        size = _memory_size(value)
        if size is None:
            raise ValueError(f"cannot read {value[:40]!r} as a memory size (write e.g. "
                             "\"8 GB\" or \"512 MiB\")")
        return size
    raise ValueError(f"expected a number of bytes or a string such as \"8 GB\", got "
                     f"{type(value).__name__}")


def _memory_size(text: str) -> float | None:
    """The bytes of a memory size string, or None when it is not one."""
    split = split_number(text.strip())
    if split is None:
        return None
    digits, rest = split
    mantissa, _, exponent = digits.lower().partition("e")
    unit = rest.strip()
    if digits[0] in "+-" or len(exponent.lstrip("+-")) > MEMORY_EXPONENT_DIGITS or \
            not unit.isascii() or (unit != "" and unit.lower() not in BYTE_UNITS):
        return None
    # mantissa times a power of ten, as memory sizes have always been read (to the last bit)
    number = float(mantissa) * (10.0 ** int(exponent) if exponent else 1.0)
    return number * BYTE_UNITS.get(unit.lower(), 1.0)
