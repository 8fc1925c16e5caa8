"""Config models of ``doc-aero solve``: the aircraft, its costs, a cruise of given length and
the solver's settings."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np
from pydantic import (
    ConfigDict,
    Field,
    PrivateAttr,
    ValidationError,
    ValidationInfo,
    model_validator,
)

from ..atmosphere import MAX_ALTITUDE, MIN_ALTITUDE
from ..battery import Battery, Table, charge_capacity_from_energy
from ..model import Aircraft, Costs, CruiseMission, Vtol, Wind
from ..propulsion import KEROSENE_HEATING_VALUE
from ..units import AMPERE_HOUR, HOUR, KILOWATT_HOUR, readable
from ..weather.config import RouteConfig, WeatherConfig, check_weather
from .base import Model as _Model
from .battery import CapacityField, ResistanceField, VoltageField, WaveDragConfig, WearField
from .flight import AltitudeChoice, AltitudeField, FlightFields, VtolConfig, check_profile
from .quantities import (
    Acceleration,
    Altitude,
    Angle,
    Area,
    Charge,
    Current,
    Density,
    EnergyPrice,
    Force,
    Fraction,
    Length,
    Mass,
    Power,
    Rate,
    SpecificEnergy,
    TimeCost,
    Tsfc,
    Velocity,
    Voltage,
)
from .readers import read_wind_file

#: Energy prices doc-aero solves, when not zero [USD/J]: 1e-6 to 1e4 USD/kWh.
ENERGY_PRICE_RANGE = (1e-6 / KILOWATT_HOUR, 1e4 / KILOWATT_HOUR)
#: Largest time cost [USD/s]: 1e8 USD/h.
MAX_TIME_COST = 1e8 / HOUR


class AircraftConfig(_Model):
    """An aircraft: airframe, drag polar, powertrain."""

    name: str = Field("aircraft", description="Display name.", max_length=200)
    wing_area: Area = Field(gt=0, description="Wing reference area S [m^2].")
    cd0: Fraction = Field(gt=0, description="Zero-lift drag coefficient C_D0 [-].")
    cd2: Fraction = Field(ge=0, description="Induced drag coefficient C_D2 [-].")
    tsfc: Tsfc = Field(0.0, ge=0, description="Thrust-specific fuel consumption [kg/(N s)].")
    battery_voltage: VoltageField = Field(description=(
        "Battery voltage [V]: a number (constant, the paper's model, 1 V to 100 kV), "
        "{full, empty} (open-circuit voltage affine in the state of charge) or "
        "{state_of_charge: [...], volts: [...]} (a table, linear between points)."))
    battery_capacity: CapacityField = Field(description=(
        "Usable battery energy from empty to full [J] (the integral of the open-circuit "
        "voltage over the charge), or its charge (e.g. 100 Ah)."))
    battery_resistance: ResistanceField | None = Field(None, description=(
        "Pack internal resistance [ohm]: a number or {state_of_charge, ohms}; none for the "
        "paper's lossless battery."))
    max_battery_current: Current | None = Field(None, gt=0, le=1e6, description=(
        "Largest discharge current [A]."))
    max_c_rate: Rate | None = Field(None, gt=0, description=(
        "Largest discharge current as a C-rate, e.g. 3 /h (instead of max_battery_current)."))
    min_battery_voltage: Voltage | None = Field(None, gt=0, le=1e5, description=(
        "Lowest terminal voltage V_oc - I R [V] (cells in series times the minimum cell "
        "voltage)."))
    wave_drag: WaveDragConfig | None = Field(None, description=(
        "Compressibility drag by the Korn equation: {sweep, thickness_ratio, "
        "airfoil_factor}."))
    electrical_efficiency: Fraction = Field(
        gt=0, le=1, description="Battery-to-thrust-power efficiency eta, in (0, 1] [-].")
    hybridization: Fraction = Field(
        ge=0, le=1, description="Fraction of thrust produced electrically, beta in [0, 1] [-].")
    fuel_heating_value: SpecificEnergy = Field(
        KEROSENE_HEATING_VALUE, gt=0,
        description="Fuel lower heating value [J/kg]; default 11.94 kWh/kg (kerosene, paper).")
    empty_mass: Mass | None = Field(None, gt=0, description="Empty mass [kg].")
    max_takeoff_mass: Mass | None = Field(None, gt=0, description="Maximum take-off mass [kg].")
    cl_max: Fraction | None = Field(None, gt=0, description="Maximum lift coefficient (clean); "
                                    "sets the stall speed [-].")
    stall_margin: Fraction = Field(1.2, ge=1, description="Minimum airspeed as a multiple of "
                                   "the stall speed [-].")
    max_mach: Fraction | None = Field(None, gt=0, description="Maximum operating Mach number.")
    max_airspeed: Velocity | None = Field(None, gt=0, description="Maximum true airspeed "
                                          "[m/s].")
    max_power: Power | None = Field(None, gt=0, description="Largest propulsive power, drag "
                                    "times airspeed, electric and thermal together [W].")
    zero_fuel_mass: Mass | None = Field(None, gt=0, description="Mass without usable fuel "
                                        "[kg].")
    max_climb_rate: Velocity | None = Field(None, gt=0, le=100, description=(
        "Largest vertical speed of a whole flight's climb [m/s]."))
    max_descent_rate: Velocity | None = Field(None, gt=0, le=100, description=(
        "Largest vertical speed of a whole flight's descent [m/s] (without it the descent is "
        "no steeper than the idle glide)."))
    vtol: VtolConfig | None = Field(None, description="Rotors for hover {disk_area, "
                                    "figure_of_merit} (a whole flight's hover phases).")
    ceiling: Altitude | None = Field(None, gt=0, description=(
        "Highest altitude the aircraft may fly at [m] (service ceiling or maximum operating "
        "altitude; a length or a flight level such as FL310): a cruise altitude above it is "
        "refused, and a whole flight's candidates above it are not flown."))

    @model_validator(mode="after")
    def _masses(self):
        if (self.empty_mass is not None and self.max_takeoff_mass is not None
                and self.empty_mass >= self.max_takeoff_mass):
            raise ValueError("empty_mass must be below max_takeoff_mass")
        if self.hybridization < 1 and self.tsfc == 0:
            raise ValueError("tsfc: must be > 0 when hybridization < 1 (the engines burn fuel)")
        if self.max_battery_current is not None and self.max_c_rate is not None:
            raise ValueError("give at most one of max_battery_current and max_c_rate")
        if self.min_battery_voltage is not None and \
                self.min_battery_voltage >= self.open_circuit_voltage().values[-1]:
            raise ValueError("min_battery_voltage: must be below the full battery's voltage")
        return self

    def open_circuit_voltage(self) -> Table:
        """The open-circuit voltage by state of charge."""
        v = self.battery_voltage
        return Table.constant(v) if isinstance(v, float) else v.table()

    def charge_capacity(self) -> float:
        """The charge from empty to full [C]."""
        cap = self.battery_capacity
        if cap.charge is not None:
            return cap.charge
        assert cap.energy is not None
        return charge_capacity_from_energy(cap.energy, self.open_circuit_voltage())

    def to_core(self) -> Aircraft:
        """The core's aircraft, in SI."""
        fields = self.model_dump(exclude={"battery_voltage", "battery_capacity",
                                          "battery_resistance", "max_battery_current",
                                          "max_c_rate", "min_battery_voltage", "wave_drag",
                                          "vtol"})
        ocv = self.open_circuit_voltage()
        q_cap = self.charge_capacity()
        energy = q_cap * ocv.mean()
        if self.battery_capacity.energy is not None:
            energy = self.battery_capacity.energy
        r = self.battery_resistance
        resistance = Table.constant(0.0) if r is None else \
            Table.constant(r) if isinstance(r, float) else r.table()
        max_current = self.max_battery_current
        if self.max_c_rate is not None:
            max_current = self.max_c_rate * q_cap
        battery = Battery(ocv, resistance, q_cap, max_current=max_current,
                          min_voltage=self.min_battery_voltage)
        return Aircraft(**fields, battery_voltage=ocv.mean(), battery_capacity=energy,
                        battery=None if battery.is_ideal else battery,
                        wave_drag=None if self.wave_drag is None else self.wave_drag.to_core(),
                        vtol=None if self.vtol is None else Vtol(self.vtol.disk_area,
                                                                 self.vtol.figure_of_merit))


class CostsConfig(_Model):
    """Direct-operating-cost coefficients (paper eq. 9)."""

    time: TimeCost = Field(ge=0, description="Time-related cost C_t [USD/s].")
    electricity: EnergyPrice = Field(ge=0, description="Electricity price C_i [USD/J], on the "
                                     "chemical energy drawn from the cells (losses are paid).")
    fuel: EnergyPrice = Field(ge=0, description="Fuel energy price C_f [USD/J].")
    battery_wear: WearField | None = Field(None, description=(
        "Battery wear: a price per kWh of chemical energy drawn (e.g. 0.96 USD/kWh, pack "
        "price over lifetime throughput), or a Woehler curve {pack_price, cycle_life, "
        "at_depth, exponent}."))

    @model_validator(mode="before")
    @classmethod
    def _bare_numbers(cls, data, info):
        """A bare number is read in SI (USD/s, USD/J), which is seldom what was meant: warn,
        naming the unit assumed and what it comes to per hour or per kWh."""
        warnings = (info.context or {}).get("warnings")
        if not isinstance(data, dict) or warnings is None:
            return data
        per = {"time": (HOUR, "USD/s", "USD/h"), "electricity": (KILOWATT_HOUR, "USD/J",
               "USD/kWh"), "fuel": (KILOWATT_HOUR, "USD/J", "USD/kWh"),
               "battery_wear": (KILOWATT_HOUR, "USD/J", "USD/kWh")}
        for name, (factor, si, usual) in per.items():
            value = data.get(name)
            if not isinstance(value, (int, float)) or isinstance(value, bool):
                continue
            try:
                value = float(value)
            except OverflowError:  # refused by the field's own check, with its message
                continue
            if value and math.isfinite(value):
                warnings.append(f"costs.{name}: the bare number {value:g} is read in SI units, "
                                f"{value:g} {si} ({_amount(value * factor)} {usual}); write the "
                                f"unit to mean otherwise (e.g. '{value:g} {usual}')")
        return data

    @model_validator(mode="after")
    def _some_energy_price(self):
        lo, hi = ENERGY_PRICE_RANGE
        for name in ("electricity", "fuel"):
            price = getattr(self, name)
            if price != 0 and not lo <= price <= hi:
                raise ValueError(f"{name}: {price * KILOWATT_HOUR:.3g} USD/kWh is outside the "
                                 f"range doc-aero solves: 0, or {lo * KILOWATT_HOUR:g} to "
                                 f"{hi * KILOWATT_HOUR:g} USD/kWh")
        if self.time > MAX_TIME_COST:
            raise ValueError(f"time: {self.time * HOUR:.3g} USD/h is above the "
                             f"{MAX_TIME_COST * HOUR:g} USD/h that doc-aero solves")
        wear = self.battery_wear
        if isinstance(wear, float) and not 0 <= wear <= hi:
            raise ValueError(f"battery_wear: {wear * KILOWATT_HOUR:.3g} USD/kWh is outside the "
                             f"range doc-aero solves: 0 to {hi * KILOWATT_HOUR:g} USD/kWh")
        if self.electricity == 0 and self.fuel == 0:
            raise ValueError("electricity and fuel prices are both zero: the cheapest flight "
                             "would be infinitely fast; give at least one energy price")
        return self

    def to_core(self) -> Costs:
        """The core's costs, in SI and USD."""
        wear = self.battery_wear
        return Costs(time=self.time, electricity=self.electricity, fuel=self.fuel,
                     battery_wear=wear if isinstance(wear, float) else 0.0,
                     woehler=None if wear is None or isinstance(wear, float) else wear.to_core())


def _amount(x: float) -> str:
    """Money for a message: cents, or three digits when smaller."""
    return f"{x:,.2f}" if abs(x) >= 0.01 else f"{x:.3g}"


class MissionBase(_Model):
    """What every mission has: altitude, air, initial weight and charge."""

    altitude: Length = Field(ge=MIN_ALTITUDE, le=MAX_ALTITUDE,
                             description="Cruise altitude [m].")
    air_density: Density | None = Field(
        None, gt=0, description="Air density [kg/m^3]; ISA density at the altitude if omitted.")
    initial_weight: Force | None = Field(None, gt=0, description="Initial weight W_0 [N].")
    initial_mass: Mass | None = Field(None, gt=0, description="Initial mass [kg] (instead of "
                                                              "initial_weight).")
    initial_charge: Charge | None = Field(None, ge=0, description="Initial battery charge "
                                          "Q_0 [C].")
    initial_soc: Fraction | None = Field(None, ge=0, le=1, description="Initial state of "
                                         "charge (instead of initial_charge) [-].")
    reserve_soc: Fraction | None = Field(None, ge=0, lt=1, description="State of charge that "
                                         "must remain at the destination [-].")
    reserve_charge: Charge | None = Field(None, ge=0, description="Charge that must remain "
                                          "at the destination (instead of reserve_soc) [C].")
    fuel_mass: Mass | None = Field(None, ge=0, description="Usable fuel on board [kg] (else "
                                   "initial mass minus aircraft.zero_fuel_mass).")
    fuel_reserve: Mass = Field(0.0, ge=0, description="Fuel that must remain at the "
                                                      "destination [kg].")
    gravity: Acceleration = Field(9.80665, gt=0, description="Gravitational acceleration "
                                                             "[m/s^2]; the paper uses 9.8.")

    @model_validator(mode="after")
    def _one_weight(self):
        if (self.initial_weight is None) == (self.initial_mass is None):
            raise ValueError("give exactly one of initial_weight and initial_mass")
        if (self.initial_charge is None) == (self.initial_soc is None):
            raise ValueError("give exactly one of initial_charge and initial_soc")
        if self.reserve_soc is not None and self.reserve_charge is not None:
            raise ValueError("give at most one of reserve_soc and reserve_charge")
        return self

    @property
    def weight(self) -> float:
        """Initial weight [N]."""
        if self.initial_weight is not None:
            return self.initial_weight
        assert self.initial_mass is not None  # one of the two, by _one_weight
        return self.initial_mass * self.gravity

    @property
    def cruise_altitude(self) -> float:
        """The cruise altitude [m]: the one given, or the lowest candidate of a choice."""
        h = self.altitude
        if isinstance(h, AltitudeChoice):
            return h.candidates[0]
        if isinstance(h, tuple):
            return h[0]
        return h

    @property
    def density(self) -> float:
        """Air density [kg/m^3], given or from ISA."""
        if self.air_density is not None:
            return self.air_density
        from ..atmosphere import air_density

        return air_density(self.cruise_altitude)


class WindConfig(_Model):
    """A constant wind: components along and across the track, or a speed and the direction it
    blows from (with ``mission.course``)."""

    headwind: Velocity | None = Field(None, ge=-200, le=200, description="Wind against the "
                                      "aircraft along the track [m/s]; negative for a tailwind.")
    crosswind: Velocity | None = Field(None, ge=-200, le=200, description="Wind across the "
                                       "track, positive from its left to its right [m/s].")
    speed: Velocity | None = Field(None, ge=0, le=200, description="Wind speed [m/s].")
    direction: Angle | None = Field(None, description="Where the wind blows from, degrees "
                                    "clockwise from north.")

    @model_validator(mode="after")
    def _one_form(self):
        track = self.headwind is not None or self.crosswind is not None
        polar = self.speed is not None or self.direction is not None
        if track == polar:
            raise ValueError("give headwind (and optionally crosswind), or speed and direction")
        if polar and (self.speed is None or self.direction is None):
            raise ValueError("give both speed and direction")
        return self


class FlightMission(MissionBase, FlightFields):
    """A mission with the whole flight's keys (``profile: whole``): a solve's or a plan's."""


class SolveMission(FlightMission):
    """A cruise over a fixed distance, in still air or in wind; or the whole flight
    (``profile: whole``)."""

    altitude: AltitudeField = Field(description=(  # type: ignore[assignment]
        "Cruise altitude [m], from -500 m to 20 km (a length or flight level FL100); with "
        "profile: whole also a list of candidates or {choose: [low, high], step}: the "
        "cheapest is flown."))
    distance: Length = Field(gt=0, le=40_075_000, description="Route length [m] (the ground "
                             "distance of a whole flight); from mission.route when given.")
    wind: WindConfig | None = Field(None, description="A constant wind: {headwind, crosswind} "
                                    "or {speed, direction} (with course).")
    wind_file: str | None = Field(None, description="CSV of the wind along the route: distance "
                                  "and headwind[, crosswind] or speed and direction.")
    course: Angle | None = Field(None, description="True course of the route, degrees "
                                 "clockwise from north (for winds given by direction).")
    route: RouteConfig | None = Field(None, description="{from: {lon, lat}, to: {lon, lat}} "
                                      "[deg]: the great circle sets the distance (then not "
                                      "given) and, with weather, the local course.")
    _wind_table: Any = PrivateAttr(None)
    # distance or route: the schema requires neither (the validator requires one)
    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False,
                              json_schema_extra=lambda schema: schema.update(required=[
                                  r for r in schema.get("required", []) if r != "distance"]))

    @model_validator(mode="before")
    @classmethod
    def _route_distance(cls, data):
        """The distance of ``route``, which may not be given as well."""
        if not isinstance(data, dict) or data.get("route") is None:
            return data
        try:
            distance = RouteConfig.model_validate(data["route"]).distance
        except ValidationError:  # reported by the field itself, with its path
            distance = 1.0
        given = data.get("distance")
        # the route's own distance in SI is accepted back (a config dumped and re-read, as a
        # sweep's cases are)
        if "distance" in data and not (isinstance(given, float) and
                                       math.isclose(given, distance, rel_tol=1e-12)):
            raise ValueError("give mission.distance or mission.route, not both (the route's "
                             "great circle sets the distance)")
        return {**data, "distance": distance}

    @model_validator(mode="after")
    def _wind(self, info: ValidationInfo):
        if self.wind is not None and self.wind_file is not None:
            raise ValueError("give at most one of wind and wind_file")
        if self.wind_file is not None:
            base = (info.context or {}).get("base_dirs", {}).get("mission", Path("."))
            self._wind_table = read_wind_file(Path(base) / self.wind_file)
        polar = (self.wind is not None and self.wind.speed is not None) or \
            (self._wind_table is not None and "speed" in self._wind_table)
        if polar and self.course is None:
            raise ValueError("course: required when the wind is given by speed and direction "
                             "(the route's true course, degrees clockwise from north)")
        self._check_profile()
        return self

    def _check_profile(self):
        check_profile(self)

    @property
    def altitude_candidates(self) -> tuple[float, ...]:
        """The cruise altitudes to choose from (one for a fixed altitude) [m]."""
        h = self.altitude
        if isinstance(h, AltitudeChoice):
            return h.candidates
        if isinstance(h, tuple):
            return h
        return (h,)

    def core_wind(self) -> Wind | None:
        """The wind as the core's :class:`~docopt_cli.model.Wind`, or None for still air."""
        if self.wind is not None:
            w = self.wind
            if w.speed is not None:
                assert w.direction is not None and self.course is not None
                return Wind.from_speed_direction([0.0], w.speed, w.direction, self.course)
            return Wind.constant(w.headwind or 0.0, w.crosswind or 0.0)
        table = self._wind_table
        if table is None:
            return None
        if "speed" in table:
            assert self.course is not None
            return Wind.from_speed_direction(table["distance"], table["speed"],
                                             table["direction"], self.course)
        return Wind(table["distance"], table["headwind"],
                    table.get("crosswind", np.zeros_like(table["headwind"])))


class SolverConfig(_Model):
    """Numerical settings of the minimum-DOC solver."""

    steps: int | None = Field(None, ge=2, le=4096,
                              description="RK4 steps along the route; automatic if omitted.")
    points: int = Field(301, ge=2, le=100_000, description="Samples in profile.csv.")
    rtol: float = Field(1e-12, gt=0, lt=1e-3, description="Relative tolerance of the shooting "
                                                          "method and the integration.")
    maxiter: int = Field(50, ge=2, le=1000, description="Largest number of shooting iterations.")


class MissionConfig(_Model):
    """What a solve and a plan config share: the aircraft, its costs, the mission and the
    solver's settings, and the checks of the mission against the aircraft."""

    aircraft: AircraftConfig
    mission: FlightMission
    costs: CostsConfig
    solver: SolverConfig = SolverConfig()
    #: Warnings of the file as read (likely mistakes that are valid input), set by load_config.
    _warnings: list = PrivateAttr(default_factory=list)

    @property
    def warnings(self) -> list[str]:
        """Likely mistakes in the file that are valid input (a bare number read in SI where
        another unit is usual)."""
        return list(self._warnings)

    def _charges(self, mission: MissionBase):
        """Initial and reserve charge [C], from charges or states of charge."""
        capacity = self.aircraft.charge_capacity()
        if mission.initial_charge is not None:
            q0 = mission.initial_charge
        else:
            assert mission.initial_soc is not None  # one of the two, by _one_weight
            q0 = mission.initial_soc * capacity
        reserve = mission.reserve_charge if mission.reserve_charge is not None else \
            (mission.reserve_soc or 0.0) * capacity
        return q0, reserve

    def _zero_fuel_mass(self, mission: MissionBase):
        if mission.fuel_mass is not None:
            return mission.weight / mission.gravity - mission.fuel_mass
        return self.aircraft.zero_fuel_mass

    def _check_mission(self, mission: MissionBase):
        problems = []
        ac = self.aircraft
        capacity = ac.charge_capacity()
        q0, reserve = self._charges(mission)
        if reserve > q0:
            problems.append(f"mission: the battery reserve ({readable(reserve / AMPERE_HOUR)} "
                            f"Ah) exceeds the initial charge ({readable(q0 / AMPERE_HOUR)} Ah)")
        zfm = self._zero_fuel_mass(mission)
        mass0 = mission.weight / mission.gravity
        if zfm is not None and zfm <= 0:
            fuel = readable(mission.fuel_mass or 0.0)
            problems.append(f"mission.fuel_mass: {fuel} kg is not less than the initial mass "
                            f"of {readable(mass0)} kg")
        elif zfm is not None and zfm + mission.fuel_reserve > mass0:
            problems.append(f"mission: the fuel on board ({readable(mass0 - zfm)} kg) is less "
                            f"than the fuel reserve ({readable(mission.fuel_reserve)} kg)")
        if q0 > capacity * (1 + 1e-9):
            problems.append(
                f"mission.initial_charge: {q0:.6g} C "
                f"({readable(q0 / AMPERE_HOUR)} Ah) exceeds the battery capacity of "
                f"{capacity:.6g} C ({readable(capacity / AMPERE_HOUR)} Ah at "
                f"{ac.open_circuit_voltage().mean():g} V)")
        mass = mission.weight / mission.gravity
        if ac.max_takeoff_mass is not None and mass > ac.max_takeoff_mass * (1 + 1e-9):
            problems.append(f"mission: initial mass {readable(mass)} kg exceeds the maximum "
                            f"take-off mass of {readable(ac.max_takeoff_mass)} kg")
        if ac.empty_mass is not None and mass < ac.empty_mass:
            problems.append(f"mission: initial mass {readable(mass)} kg is below the empty mass of "
                            f"{readable(ac.empty_mass)} kg")
        if problems:
            raise ValueError("\n".join(problems))

    def cruise_mission(self, distance: float) -> CruiseMission:
        """The core's cruise mission over ``distance`` [m], in SI."""
        m = self.mission
        q0, reserve = self._charges(m)
        wind = m.core_wind() if isinstance(m, SolveMission) else None
        return CruiseMission(distance=distance, air_density=m.density, initial_weight=m.weight,
                             initial_charge=q0, gravity=m.gravity,
                             altitude=m.cruise_altitude,
                             reserve_charge=reserve, fuel_reserve=m.fuel_reserve, wind=wind)

    def core_aircraft(self):
        """The core aircraft, with the zero-fuel mass implied by ``mission.fuel_mass``."""
        import dataclasses

        return dataclasses.replace(self.aircraft.to_core(),
                                   zero_fuel_mass=self._zero_fuel_mass(self.mission))

    def _check_ceiling(self):
        """The cruise altitude (or some candidate) at or under the aircraft's ceiling."""
        m, ceiling = self.mission, self.aircraft.ceiling
        if ceiling is None:
            return
        heights: tuple[float, ...] = (m.cruise_altitude,)
        if m.profile == "whole":  # SolveMission's and PlanMission's candidates
            heights = m.altitude_candidates  # type: ignore[attr-defined]
        if heights and min(heights) > ceiling:
            what = "every candidate cruise altitude is" if len(heights) > 1 else \
                f"the cruise altitude ({heights[0]:,.0f} m) is"
            raise ValueError(f"mission.altitude: {what} above aircraft.ceiling "
                             f"({ceiling:,.0f} m)")

    def _check_whole(self):
        """The whole flight's keys against the aircraft (profile: whole)."""
        m, ac = self.mission, self.aircraft
        self._check_ceiling()
        if m.profile != "whole":
            return
        if m.hover is not None and ac.vtol is None:
            raise ValueError("mission.hover: the aircraft has no rotors to hover on (give "
                             "aircraft.vtol: {disk_area, figure_of_merit})")
        if ac.max_power is None and ac.max_climb_rate is None and \
                ac.max_battery_current is None and ac.max_c_rate is None and \
                ac.battery_resistance is None:
            raise ValueError("aircraft: a whole flight's climb needs a bound on its rate: "
                             "give aircraft.max_power or aircraft.max_climb_rate")
        r = m.reserve
        if r is not None and r.hybridization is not None and r.hybridization < 1 and \
                ac.tsfc == 0:
            raise ValueError("mission.reserve.hybridization: below 1 the reserve burns fuel, "
                             "but the aircraft has no engines (aircraft.tsfc is 0)")

    @property
    def whole(self) -> bool:
        """Whether the mission is the whole flight."""
        return self.mission.profile == "whole"

    def core_arrival(self):
        """The core's :class:`~docopt_cli.flight.Arrival`, or None."""
        a = self.mission.arrival
        if a is None:
            return None
        from ..flight import Arrival

        return Arrival(a.flight_time, a.after, a.before)

    def core_reserve(self):
        """The core's :class:`~docopt_cli.flight.Reserve` of the rule, or None."""
        r = self.mission.reserve
        if r is None:
            return None
        from ..flight import Reserve

        return Reserve.by_rule(r.rule, r.alternate, r.contingency, r.holding_altitude,
                               r.minutes, r.speed, r.hybridization)

    def flight_plan(self):
        """The core's :class:`~docopt_cli.flight.FlightPlan` of a whole flight."""
        from ..flight import FlightPlan, Hover

        m = self.mission
        hover = None if m.hover is None else Hover(m.hover.takeoff, m.hover.landing,
                                                    m.hover.height)
        return FlightPlan(m.departure_elevation, m.destination_elevation, hover,
                          m.min_vertical_rate)

    @property
    def constrained(self) -> bool:
        """Whether limits or reserves may change the paper's unconstrained optimum."""
        ac, m = self.aircraft, self.mission
        return any(x is not None for x in (ac.cl_max, ac.max_mach, ac.max_airspeed,
                                           ac.max_power, ac.zero_fuel_mass, m.fuel_mass,
                                           m.reserve_soc, m.reserve_charge)) or \
            m.fuel_reserve > 0


class SolveConfig(MissionConfig):
    """``doc-aero solve``: an aircraft, its costs and a cruise of given length."""

    mission: SolveMission
    weather: WeatherConfig | None = Field(None, description=(
        "Winds and temperatures from a GRIB or NetCDF file along mission.route: {file, "
        "departure, member | members: all, hold_edges}."))

    @model_validator(mode="after")
    def _consistent(self):
        if self.weather is not None:
            check_weather(self)
        self._check_mission(self.mission)
        self._check_whole()
        if self.whole and self.mission.wind_file is not None:
            raise ValueError("mission.wind_file: a whole flight takes a constant wind "
                             "(mission.wind) for now")
        return self

    def problem(self):
        """The core problem, in SI."""
        from ..model import CruiseProblem

        return CruiseProblem(self.core_aircraft(), self.costs.to_core(),
                             self.cruise_mission(self.mission.distance))


SECTIONS = ("aircraft", "costs", "mission", "solver")
