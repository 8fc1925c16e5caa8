"""Gaps of unit parsing found by a mutation audit: negative powers of units with a factor, the
reciprocal form ``3 /h``, the exponent limit, the pint fallback, and a property test against
pint on random unit expressions.

The reference is pint itself, through a registry made here (with the currency defined as the
package defines it), never the package's own table or registry; the fixed numbers are the
units' definitions (1 km = 1000 m, 1 h = 3600 s, 1 kWh = 3.6e6 J, 1 inch = 0.0254 m).
"""

from __future__ import annotations

import math

import pint
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from docopt_cli.config import quantities
from docopt_cli.config.quantities import MAX_EXPONENT, UnitError, _parse_unit, to_si
from docopt_cli.units import AMPERE_HOUR, HOUR, KILOMETRE, KILOMETRE_PER_HOUR, KILOWATT_HOUR


@pytest.fixture(scope="module")
def ureg():
    u = pint.UnitRegistry()
    u.define("USD = [currency] = usd = dollar")
    return u


BASE = {"[length]": 0, "[mass]": 1, "[time]": 2, "[current]": 3, "[currency]": 4}


def _pint(ureg, text):
    """Factor to SI and exponents of (length, mass, time, current, currency), by pint."""
    q = ureg.Quantity(1.0, ureg.parse_units(text)).to_base_units()
    dims = [0] * 5
    for dim, power in q.dimensionality.items():
        dims[BASE[dim]] = int(power)
    return float(q.magnitude), tuple(dims)


# --------------------------------------------------------------------------- fixed cases


def test_display_factors_are_the_definitions():
    assert KILOMETRE == 1000.0 and HOUR == 3600.0
    assert AMPERE_HOUR == 3600.0  # 1 A for 3600 s
    assert KILOWATT_HOUR == 1000.0 * 3600.0
    assert KILOMETRE_PER_HOUR == pytest.approx(1 / 3.6, rel=1e-15)


@pytest.mark.parametrize("text, kind, expected", [
    ("1 km^-1 * m", "dimensionless", 1e-3),  # (1/1000 m) * m
    ("2 km**-2 * m^3", "length", 2e-6),  # 2 (1e-3 /m)^2 m^3
    ("3 /h", "rate", 3 / 3600),
    ("3 h^-1", "rate", 3 / 3600),
    ("3 1/h", "rate", None),  # a second number is not a unit
    ("0.3 USD/kWh", "energy_price", 0.3 / 3.6e6),
    ("0.3 USD*kWh^-1", "energy_price", 0.3 / 3.6e6),
    ("0.3 USD kW^-1 h^-1", "energy_price", 0.3 / 3.6e6),
    ("1800 USD/h", "time_cost", 0.5),
    ("1800 USD*h^-1", "time_cost", 0.5),
    ("5 /min", "rate", 5 / 60),
    ("2 /ms", "rate", 2000.0),  # 2 / (1e-3 s)
    ("4 mi/h", "velocity", 4 * 1609.344 / 3600),
    ("4 mi h^-1", "velocity", 4 * 1609.344 / 3600),
    ("1 km/h^-1", "velocity", None),  # km h: a length times a time
    ("2 kg/(N*s)", "tsfc", 2.0),
    ("2 g/kN/s", "tsfc", 2e-3 / 1e3),  # / divides by the next factor only
    ("1 kWh/kg", "specific_energy", 3.6e6),
    ("1 Wh/g", "specific_energy", 3600 / 1e-3),
    ("7 (m/s)^2/m", "acceleration", 7.0),
    ("1 ft^2", "area", 0.3048 ** 2),
    ("1 ft^-2 * ft^4", "area", 0.3048 ** 2),
])
def test_negative_powers_and_reciprocals(text, kind, expected):
    if expected is None:
        with pytest.raises(UnitError):
            to_si(text, kind)
    else:
        assert to_si(text, kind) == pytest.approx(expected, rel=1e-12)


@pytest.mark.parametrize("power", range(-MAX_EXPONENT - 2, MAX_EXPONENT + 3))
def test_the_exponent_limit(power):
    assert MAX_EXPONENT == 4
    text = f"1 m^{power} * m^{2 - power}"  # always an area
    if abs(power) > 4 or abs(2 - power) > 4:
        with pytest.raises(UnitError, match="power above 4"):
            to_si(text, "area")
    else:
        assert to_si(text, "area") == 1.0
    # Each power alone, either sign: a power below -4 is refused as one above 4 is.
    if abs(power) > 4:
        with pytest.raises(UnitError, match="power above 4"):
            _parse_unit(f"s^{power}")
    # The factor of a prefixed unit is raised to the power (1 km^p = 1000^p m^p).
    if abs(power) <= 4:
        factor, dims = _parse_unit(f"km^{power}")
        assert factor == pytest.approx(1000.0 ** power, rel=1e-12)
        assert dims == (power, 0, 0, 0, 0)


def test_a_reciprocal_of_a_quotient_is_refused_not_misread():
    with pytest.raises(UnitError, match="reciprocal"):
        to_si("3 /h/s", "rate")


@pytest.mark.parametrize("text, kind, expected", [
    ("3 inch", "length", 3 * 0.0254),
    ("1 yd", "length", 0.9144),
    ("2 dm", "length", 0.2),  # deci is not a prefix of the table: pint's
    ("1 hectare", "area", 1e4),
    ("1 psi", "dimensionless", None),  # a pressure: wrong dimensions
    ("60 rpm", "rate", 2 * math.pi),  # revolutions (2 pi rad, dimensionless) per minute
    ("1 kcal/kg", "specific_energy", 4184.0),
    ("2 USD/TWh", "energy_price", 2 / 3.6e15),  # tera is not a prefix of the table
    ("1 EUR", "money", None),  # unknown to pint and to the table
    ("1 K", "length", None),  # a temperature: a dimension doc-aero does not use
    ("1 mol", "dimensionless", None),
])
def test_the_pint_fallback(text, kind, expected, monkeypatch):
    calls = []
    real = quantities._pint_unit

    def spy(name):
        calls.append(name)
        return real(name)

    monkeypatch.setattr(quantities, "_pint_unit", spy)
    quantities.unit_factor.cache_clear()
    quantities._parse.cache_clear()
    try:
        if expected is None:
            with pytest.raises(UnitError):
                to_si(text, kind)
        else:
            assert to_si(text, kind) == pytest.approx(expected, rel=1e-12)
        assert calls, "the unit should have been looked up in pint"
    finally:
        quantities.unit_factor.cache_clear()
        quantities._parse.cache_clear()


def test_table_units_do_not_reach_pint(monkeypatch):
    def refuse(name):
        raise AssertionError(f"{name} went to pint")

    monkeypatch.setattr(quantities, "_pint_unit", refuse)
    quantities.unit_factor.cache_clear()
    quantities._parse.cache_clear()
    try:
        assert to_si("0.06 USD/kWh", "energy_price") == pytest.approx(0.06 / 3.6e6, rel=1e-12)
        assert to_si("421 mA*h", "charge") == pytest.approx(0.421 * 3600, rel=1e-12)
    finally:
        quantities.unit_factor.cache_clear()
        quantities._parse.cache_clear()


# --------------------------------------------------------------------------- against pint

# Names pint reads as the table does ("ct" is a carat to pint, "Ohm" unknown to it: left out).
NAMES = ["m", "km", "cm", "mm", "ft", "mi", "nmi", "g", "kg", "t", "lb", "s", "ms", "min", "h",
         "hr", "d", "N", "kN", "lbf", "J", "kJ", "MJ", "Wh", "kWh", "W", "kW", "MW", "hp", "V",
         "kV", "A", "mA", "C", "Ah", "mAh", "ohm", "Pa", "hPa", "kn", "mph", "USD", "percent",
         "inch", "yd", "dm"]


@st.composite
def unit_expressions(draw, depth=0):
    parts = []
    for k in range(draw(st.integers(1, 3))):
        if depth < 1 and draw(st.integers(0, 4)) == 0:
            atom = "(" + draw(unit_expressions(depth=depth + 1)) + ")"
        else:
            atom = draw(st.sampled_from(NAMES))
        if draw(st.booleans()):
            power = draw(st.sampled_from([-3, -2, -1, 1, 2, 3]))  # pint fails on 0 powers
            atom += draw(st.sampled_from(["^", "**"])) + str(power)
        if k:
            parts.append(draw(st.sampled_from(["*", "/", " * ", " / "])))
        parts.append(atom)
    return "".join(parts)


@settings(derandomize=True, max_examples=150, deadline=None)
@given(unit_expressions())
def test_random_unit_expressions_read_as_pint_reads_them(ureg, text):
    factor, dims = _parse_unit(text)
    want_factor, want_dims = _pint(ureg, text)
    assert dims == want_dims, text
    assert factor == pytest.approx(want_factor, rel=1e-9), text


@settings(derandomize=True, max_examples=60, deadline=None)
@given(st.sampled_from(NAMES), st.sampled_from([-4, -3, -2, -1, 1, 2, 3, 4]), st.floats(0.01, 1e4))
def test_quantities_with_a_power_match_pint(ureg, name, power, number):
    factor, dims = _pint(ureg, f"{name}^{power}")
    if dims == (0, 0, -1, 0, 0):
        kind = "rate"
    elif dims == (0, 0, 0, 0, 0):
        kind = "dimensionless"
    else:
        kind = None
    text = f"{number!r} {name}^{power}"
    if kind is None:
        assert _parse_unit(f"{name}^{power}") == (pytest.approx(factor, rel=1e-9), dims)
    else:
        assert to_si(text, kind) == pytest.approx(number * factor, rel=1e-9)
