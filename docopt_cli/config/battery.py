"""Config models of the battery's voltage, resistance and capacity, of battery wear and of
wave drag (issue 22): the forms a user may write, validated and turned into the core's
:class:`~docopt_cli.battery.Table`, :class:`~docopt_cli.model.Woehler` and
:class:`~docopt_cli.model.WaveDrag`."""

from __future__ import annotations

from typing import Annotated, Any, Union

from pydantic import (
    BaseModel,
    BeforeValidator,
    Discriminator,
    Field,
    Tag,
    WithJsonSchema,
    model_serializer,
    model_validator,
)

from ..battery import Table
from ..model import WaveDrag, Woehler
from .base import Model as _Model
from .quantities import (
    Angle,
    EnergyPrice,
    Fraction,
    Money,
    Resistance,
    UnitError,
    Voltage,
    to_si,
)

#: Most breakpoints of a voltage or resistance table.
MAX_TABLE_POINTS = 1000


def _check_soc(soc: list[float], values: list[float], what: str) -> None:
    if len(soc) != len(values):
        raise ValueError(f"state_of_charge has {len(soc)} values and {what} {len(values)}: "
                         "they must pair up")
    if len(soc) < 2:
        raise ValueError("a table needs two points or more (a single value is a number)")
    if soc[0] != 0.0 or soc[-1] != 1.0:
        raise ValueError("state_of_charge must run from 0 to 1")
    if any(b <= a for a, b in zip(soc, soc[1:])):
        raise ValueError("state_of_charge must increase")


class VoltageRange(_Model):
    """An open-circuit voltage affine in the state of charge, from ``empty`` to ``full``."""

    full: Voltage = Field(gt=0, le=1e5, description="Open-circuit voltage when full [V].")
    empty: Voltage = Field(gt=0, le=1e5, description="Open-circuit voltage when empty [V].")

    @model_validator(mode="after")
    def _order(self):
        if self.empty > self.full:
            raise ValueError("empty must not exceed full")
        return self

    def table(self) -> Table:
        """The core's table."""
        return Table((0.0, 1.0), (self.empty, self.full))


class VoltageTable(_Model):
    """An open-circuit voltage by state of charge, linear between the points."""

    state_of_charge: list[Fraction] = Field(max_length=MAX_TABLE_POINTS, description=(
        "States of charge, increasing from 0 to 1 [-]."))
    volts: list[Voltage] = Field(max_length=MAX_TABLE_POINTS, description=(
        "Open-circuit voltages at those states of charge [V]."))

    @model_validator(mode="after")
    def _table(self):
        _check_soc(self.state_of_charge, self.volts, "volts")
        if any(not 0 < v <= 1e5 for v in self.volts):
            raise ValueError("volts must lie in (0, 100 kV]")
        return self

    def table(self) -> Table:
        """The core's table."""
        return Table(tuple(self.state_of_charge), tuple(self.volts))


class ResistanceTable(_Model):
    """A pack resistance by state of charge, linear between the points."""

    state_of_charge: list[Fraction] = Field(max_length=MAX_TABLE_POINTS, description=(
        "States of charge, increasing from 0 to 1 [-]."))
    ohms: list[Resistance] = Field(max_length=MAX_TABLE_POINTS, description=(
        "Pack resistances at those states of charge [ohm]."))

    @model_validator(mode="after")
    def _table(self):
        _check_soc(self.state_of_charge, self.ohms, "ohms")
        if any(not 0 <= r <= 1e3 for r in self.ohms):
            raise ValueError("ohms must lie in [0, 1000]")
        return self

    def table(self) -> Table:
        """The core's table."""
        return Table(tuple(self.state_of_charge), tuple(self.ohms))


def _capacity(value: Any) -> Any:
    """A battery capacity as ``{"energy": J}`` or ``{"charge": C}``: a number is an energy in
    J; a string may carry energy units (kWh) or charge units (Ah)."""
    if isinstance(value, dict):
        return value
    try:
        return {"energy": to_si(value, "energy")}
    except UnitError as energy_error:
        try:
            return {"charge": to_si(value, "charge")}
        except UnitError:
            pass
        raise ValueError(f"{energy_error}, or a charge (e.g. 100 Ah)") from None


class Capacity(_Model):
    """The battery's capacity: the energy from empty to full, or its charge."""

    energy: float | None = Field(None, gt=0, description="[J]")
    charge: float | None = Field(None, gt=0, description="[C]")

    @model_validator(mode="after")
    def _one(self):
        if (self.energy is None) == (self.charge is None):
            raise ValueError("give the capacity as an energy or a charge")
        return self

    @model_serializer
    def _dump(self):
        """An energy as its number of joules (the form configs had before charges); a charge
        as a string in coulombs, which reads back as a charge."""
        return self.energy if self.energy is not None else f"{self.charge!r} C"


#: ``battery_capacity``: ``1560 kWh`` (energy) or ``520 Ah`` (charge).
CapacityField = Annotated[Capacity, BeforeValidator(_capacity), WithJsonSchema({
    "anyOf": [{"type": "number"}, {"type": "string"}],
    "description": "energy from empty to full (number in J, or a string such as 13.32 kWh), "
                   "or a charge (a string such as 100 Ah)"})]


class WaveDragConfig(_Model):
    """The wing's compressibility for the Korn equation (wave drag above the critical Mach)."""

    sweep: Angle = Field(description="Wing sweep (a number in degrees, or 15 deg).")
    thickness_ratio: Fraction = Field(gt=0, lt=0.5, description="Thickness-to-chord ratio "
                                      "t/c [-].")
    airfoil_factor: Fraction = Field(0.87, gt=0.5, le=1.2, description=(
        "Korn's technology factor k_A: 0.87 conventional sections, 0.95 supercritical [-]."))

    @model_validator(mode="after")
    def _sweep(self):
        import math

        if not 0 <= self.sweep < math.radians(60):
            raise ValueError("sweep must lie in [0, 60) degrees")
        return self

    def to_core(self) -> WaveDrag:
        """The core's wave-drag model."""
        return WaveDrag(self.sweep, self.thickness_ratio, self.airfoil_factor)


class WoehlerConfig(_Model):
    """Battery wear by depth of discharge (a Woehler curve)."""

    pack_price: Money = Field(gt=0, le=1e9, description="Price of a new pack [USD].")
    cycle_life: float = Field(gt=0, le=1e7, description="Cycles to end of life at at_depth.")
    at_depth: Fraction = Field(0.8, gt=0, le=1, description="Depth of discharge of the rated "
                                                            "cycle life [-].")
    exponent: float = Field(1.5, ge=1, le=5, description="Woehler exponent: how much faster "
                                                         "deeper cycles wear the pack [-].")

    def to_core(self) -> Woehler:
        """The core's Woehler curve."""
        return Woehler(self.pack_price, self.cycle_life, self.at_depth, self.exponent)


def _by_keys(*forms: tuple[str, str]):
    """A discriminator: the tag of the first form whose key the mapping has, ``number`` for
    anything that is not a mapping."""
    def pick(value: Any) -> str:
        if isinstance(value, BaseModel):  # when serializing: the model's own fields
            value = dict.fromkeys(type(value).model_fields)
        if not isinstance(value, dict):
            return "{number}"
        for key, tag in forms:
            if key in value:
                return tag
        return forms[0][1]
    return Discriminator(pick)


#: ``battery_voltage``: a number (constant, the paper's), ``{full, empty}`` (affine in the state
#: of charge) or ``{state_of_charge, volts}`` (a table).
VoltageField = Annotated[Union[
    Annotated[Voltage, Field(ge=1, le=1e5), Tag("{number}")],
    Annotated[VoltageRange, Tag("{full, empty}")],
    Annotated[VoltageTable, Tag("{state_of_charge, volts}")],
], _by_keys(("full", "{full, empty}"), ("empty", "{full, empty}"),
            ("state_of_charge", "{state_of_charge, volts}"),
            ("volts", "{state_of_charge, volts}"))]

#: ``battery_resistance``: a number or ``{state_of_charge, ohms}``.
ResistanceField = Annotated[Union[
    Annotated[Resistance, Field(ge=0, le=1e3), Tag("{number}")],
    Annotated[ResistanceTable, Tag("{state_of_charge, ohms}")],
], _by_keys(("state_of_charge", "{state_of_charge, ohms}"), ("ohms", "{state_of_charge, ohms}"))]

#: ``costs.battery_wear``: a price per kWh of throughput, or a Woehler curve.
WearField = Annotated[Union[
    Annotated[EnergyPrice, Field(ge=0), Tag("{number}")],
    Annotated[WoehlerConfig, Tag("{pack_price, cycle_life}")],
], _by_keys(("pack_price", "{pack_price, cycle_life}"), ("cycle_life", "{pack_price, cycle_life}"),
            ("at_depth", "{pack_price, cycle_life}"), ("exponent", "{pack_price, cycle_life}"))]
