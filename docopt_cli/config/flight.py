"""Config models of the whole flight (issue 23): VTOL rotors, hover, the cruise altitude as a
choice, the arrival time and reserves by rule."""

from __future__ import annotations

import math
from typing import Annotated, Any, Literal

from pydantic import BeforeValidator, Field, WithJsonSchema, model_validator

from ..atmosphere import MAX_ALTITUDE, MIN_ALTITUDE
from .base import Model as _Model
from .quantities import Altitude, Area, Duration, Fraction, Length, UnitError, Velocity, to_altitude

#: Most candidate altitudes an altitude choice may have.
MAX_CANDIDATES = 200


class VtolConfig(_Model):
    """Rotors that lift the aircraft in hover (momentum theory)."""

    disk_area: Area = Field(gt=0, le=1e4, description="Total rotor disk area A [m^2].")
    figure_of_merit: Fraction = Field(gt=0, le=1, description="Figure of merit FM: ideal "
                                      "over actual hover power, in (0, 1] [-].")


class HoverConfig(_Model):
    """Hover phases at take-off and landing (aircraft.vtol needed)."""

    takeoff: Duration = Field(ge=0, le=3600, description="Hover time at take-off, rising to "
                              "the hover height [s].")
    landing: Duration = Field(ge=0, le=3600, description="Hover time at landing [s].")
    height: Length = Field(0.0, ge=0, le=1000, description="Hover height above the pad, where "
                           "the climb starts and the descent ends [m].")


class AltitudeChoice(_Model):
    """Candidate cruise altitudes: every ``step`` from the first to the second of ``choose``."""

    choose: tuple[Altitude, Altitude] = Field(description="Lowest and highest cruise altitude "
                                              "[m] (lengths or flight levels).")
    step: Length = Field(gt=0, description="Spacing of the candidates [m].")

    @model_validator(mode="after")
    def _range(self):
        low, high = self.choose
        if not low < high:
            raise ValueError("choose: the first altitude must be below the second")
        if (high - low) / self.step + 1 > MAX_CANDIDATES:
            raise ValueError(f"step: more than {MAX_CANDIDATES} candidate altitudes")
        return self

    @property
    def candidates(self) -> tuple[float, ...]:
        """The candidate altitudes, from low to high (high included) [m]."""
        low, high = self.choose
        n = math.floor((high - low) / self.step * (1 + 1e-12)) + 1
        out = [low + i * self.step for i in range(n)]
        if high - out[-1] > 1e-9 * self.step:
            out.append(high)
        return tuple(out)


def _altitude(value: Any):
    """The cruise altitude: a length or flight level, a list of them, or a choice."""
    if isinstance(value, dict):
        return AltitudeChoice.model_validate(value)
    if isinstance(value, (list, tuple)):
        if not 2 <= len(value) <= MAX_CANDIDATES:
            raise ValueError(f"a list of cruise altitudes needs 2 to {MAX_CANDIDATES} of them")
        out = []
        for i, v in enumerate(value):
            try:
                out.append(_one_altitude(v))
            except (UnitError, ValueError) as exc:
                raise ValueError(f"[{i}]: {exc}") from None
        if len(set(out)) != len(out):
            raise ValueError("the list of cruise altitudes repeats one")
        return tuple(sorted(out))
    return _one_altitude(value)


def _one_altitude(value) -> float:
    h = to_altitude(value)
    if not MIN_ALTITUDE <= h <= MAX_ALTITUDE:
        raise ValueError(f"{h:g} m is outside the ISA's {MIN_ALTITUDE:g} to {MAX_ALTITUDE:g} m")
    return h


#: The cruise altitude of a mission: one altitude, a list of candidates, or a choice.
AltitudeField = Annotated[float | tuple[float, ...] | AltitudeChoice,
                          BeforeValidator(_altitude), WithJsonSchema({
                              "anyOf": [
                                  {"type": "number"}, {"type": "string"},
                                  {"type": "array", "items": {"anyOf": [{"type": "number"},
                                                                        {"type": "string"}]}},
                                  {"type": "object", "properties": {
                                      "choose": {"type": "array", "minItems": 2,
                                                 "maxItems": 2},
                                      "step": {"anyOf": [{"type": "number"},
                                                         {"type": "string"}]}},
                                   "required": ["choose", "step"],
                                   "additionalProperties": False}],
                              "description": "Cruise altitude [m] (a length or flight level "
                                             "FL100), a list of candidates, or {choose: [low, "
                                             "high], step} (whole flights choose the cheapest)"})]


class ArrivalConfig(_Model):
    """The flight time to meet: exactly, or within a window."""

    flight_time: Duration | None = Field(None, gt=0, le=7 * 86400, description="Flight time "
                                         "to meet, take-off to landing [s].")
    after: Duration | None = Field(None, ge=0, le=7 * 86400, description="Earliest flight "
                                   "time of a window [s].")
    before: Duration | None = Field(None, gt=0, le=7 * 86400, description="Latest flight "
                                    "time of a window [s].")

    @model_validator(mode="after")
    def _one_form(self):
        window = self.after is not None or self.before is not None
        if (self.flight_time is not None) == window:
            raise ValueError("give flight_time, or a window of after and/or before")
        if self.after is not None and self.before is not None and \
                not self.after < self.before:
            raise ValueError("after must be earlier than before")
        return self


#: The reserve rules: minutes, the speed flown, and their source.
RULES = ("faa-vfr-day", "faa-vfr-night", "faa-ifr", "faa-vfr-helicopter",
         "easa-nco-aeroplane-day", "easa-nco-aeroplane-night", "easa-nco-helicopter",
         "easa-nco-helicopter-ifr", "custom")


class ReserveConfig(_Model):
    """A reserve by rule, flown after landing: the alternate leg, then the rule's minutes."""

    rule: Literal["faa-vfr-day", "faa-vfr-night", "faa-ifr", "faa-vfr-helicopter",
                  "easa-nco-aeroplane-day", "easa-nco-aeroplane-night", "easa-nco-helicopter",
                  "easa-nco-helicopter-ifr", "custom"] = Field(description=(
                      "The regulation the reserve follows (docs/whole-flight.md cites each)."))
    alternate: Length = Field(0.0, ge=0, le=5e6, description="Distance from the destination "
                              "to the alternate [m] (faa-ifr; any rule may add one).")
    contingency: Fraction = Field(0.0, ge=0, le=0.5, description="Extra energy and fuel as a "
                                  "fraction of the trip's [-].")
    holding_altitude: Length = Field(457.2, ge=0, le=6000, description="Height above the "
                                     "destination of a holding reserve [m] (1,500 ft).")
    minutes: Duration | None = Field(None, gt=0, le=86400, description="custom: the reserve "
                                     "time [s].")
    hybridization: Fraction | None = Field(None, ge=0, le=1, description=(
        "Electric share of the reserve's power (default the aircraft's): 0 flies a hybrid's "
        "reserve on its engines alone."))
    speed: Literal["cruise", "holding"] | None = Field(None, description=(
        "custom: fly the reserve at the flight's final cruise airspeed and altitude "
        "(cruise) or at the best-endurance airspeed at holding_altitude (holding)."))

    @model_validator(mode="after")
    def _custom(self):
        if self.rule == "custom":
            if self.minutes is None or self.speed is None:
                raise ValueError("custom: give minutes and speed (cruise or holding)")
        elif self.minutes is not None or self.speed is not None:
            raise ValueError(f"minutes and speed are the rule's for {self.rule} (use rule: "
                             "custom to set them)")
        if self.rule == "faa-ifr" and self.alternate == 0:
            raise ValueError("faa-ifr: give the alternate's distance (alternate: 40 km)")
        return self


class FlightFields(_Model):
    """The whole-flight keys of a mission (mixed into the solve mission)."""

    profile: Literal["cruise", "whole"] = Field("cruise", description=(
        "cruise: the paper's level cruise (default); whole: take-off, hover, climb, cruise, "
        "descent and landing."))
    departure_elevation: Length = Field(0.0, ge=MIN_ALTITUDE, le=6000, description=(
        "Elevation of the departure [m] (profile: whole)."))
    destination_elevation: Length = Field(0.0, ge=MIN_ALTITUDE, le=6000, description=(
        "Elevation of the destination [m] (profile: whole)."))
    hover: HoverConfig | None = Field(None, description="Hover phases {takeoff, landing, "
                                      "height} (profile: whole; aircraft.vtol needed).")
    min_vertical_rate: Velocity = Field(500 * 0.3048 / 60, gt=0, le=50, description=(
        "Least vertical speed of the climb and the descent [m/s] (500 ft/min)."))
    arrival: ArrivalConfig | None = Field(None, description="Flight time to meet "
                                          "{flight_time} or {after, before} (profile: whole).")
    reserve: ReserveConfig | None = Field(None, description="Reserve by rule {rule, "
                                          "alternate, contingency, ...} (profile: whole).")


def check_profile(mission) -> None:
    """The whole flight's keys only with ``profile: whole``, and consistent with the mission
    (a solve's or a plan's)."""
    from ..units import readable

    whole_only = ("departure_elevation", "destination_elevation", "hover", "arrival",
                  "reserve", "min_vertical_rate")
    if mission.profile == "cruise":
        given = [k for k in whole_only if k in mission.model_fields_set]
        if given:
            raise ValueError(f"{given[0]}: only with profile: whole (the level cruise "
                             "has no take-off or landing)")
        if not isinstance(mission.altitude, float):
            raise ValueError("altitude: a choice of altitudes needs profile: whole (the "
                             "climb is what makes altitudes differ in price)")
        return
    if mission.air_density is not None:
        raise ValueError("air_density: a whole flight takes the ISA's density at each "
                         "altitude; give the altitude only")
    rise = mission.hover.height if mission.hover is not None else 0.0
    floor = max(mission.departure_elevation, mission.destination_elevation) + rise
    if isinstance(mission.altitude, float):
        if mission.altitude < floor:
            raise ValueError(f"altitude: {readable(mission.altitude)} m is below the "
                             f"departure or destination ({readable(floor)} m with the "
                             "hover height)")
    elif max(mission.altitude_candidates) < floor:
        raise ValueError(f"altitude: every candidate is below the departure or destination "
                         f"({readable(floor)} m with the hover height)")
