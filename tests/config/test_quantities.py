"""Quantities with units (pint) converted to SI, and the messages for bad ones."""

from __future__ import annotations

import pytest

from docopt_cli.config.quantities import UnitError, to_si


@pytest.mark.parametrize("text, kind, expected", [
    # Each expected value is the textbook conversion factor.
    ("1800 USD/h", "time_cost", 0.5),
    ("0.06 USD/kWh", "energy_price", 0.06 / 3.6e6),
    ("450 km", "length", 450e3),
    ("2.55e-5 kg/N/s", "tsfc", 2.55e-5),
    ("25.5 mg/N/s", "tsfc", 2.55e-5),
    ("77.3 m^2", "area", 77.3),
    ("1516000 C", "charge", 1516000.0),
    ("421 A*h", "charge", 421 * 3600.0),
    ("1560 kWh", "energy", 1560 * 3.6e6),
    ("11.94 kWh/kg", "specific_energy", 11.94 * 3.6e6),
    ("10000 ft", "length", 3048.0),
    ("0.4135 kg/m^3", "density", 0.4135),
    ("3 kV", "voltage", 3000.0),
    (42, "length", 42.0),
    ("7", "length", 7.0),
])
def test_quantities_convert_to_si(text, kind, expected):
    assert to_si(text, kind) == pytest.approx(expected, rel=1e-12)


@pytest.mark.parametrize("text, kind, phrase", [
    ("77 kg", "area", "expected area"),
    ("0.06 EUR/kWh", "energy_price", "cannot read"),
    ("1800 USD", "time_cost", "expected time cost"),
    ("fast", "length", "cannot read"),
    (True, "length", "boolean"),
    (float("nan"), "length", "finite"),
    ([1, 2], "length", "got list"),
])
def test_bad_quantities(text, kind, phrase):
    with pytest.raises(UnitError, match=phrase):
        to_si(text, kind)
