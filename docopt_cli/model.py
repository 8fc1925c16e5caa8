"""The aircraft, its operating costs, a cruise mission and the problem they make, as frozen
dataclasses in SI units.

These are the core's inputs. The configuration layer (``docopt_cli.config``) builds them from
YAML after validation and unit conversion; nothing here parses units or checks ranges beyond
what the physics needs.
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class Aircraft:
    """Airframe, drag polar and powertrain.

    Attributes
    ----------
    name : str
        Display name.
    wing_area : float
        Wing reference area ``S`` [m^2].
    cd0 : float
        Zero-lift drag coefficient ``C_D0`` [-].
    cd2 : float
        Induced drag coefficient ``C_D2`` in ``C_D = C_D0 + C_D2 C_L^2`` [-].
    tsfc : float
        Thrust-specific fuel consumption ``S_fc`` [kg/(N s)].
    battery_voltage : float
        Battery supply voltage ``U`` [V].
    battery_capacity : float
        Usable battery energy [J].
    electrical_efficiency : float
        Battery-to-thrust-power efficiency ``eta`` [-].
    hybridization : float
        Fraction of thrust produced electrically, ``beta`` in [0, 1] [-].
    fuel_heating_value : float
        Lower heating value of the fuel ``e`` [J/kg].
    empty_mass : float or None
        Empty mass [kg]; the weight may not fall below it.
    max_takeoff_mass : float or None
        Maximum take-off mass [kg].
    cl_max : float or None
        Maximum lift coefficient (clean); with ``stall_margin`` it sets a weight-dependent
        minimum airspeed ``stall_margin * sqrt(2 W / (rho S cl_max))`` [-].
    stall_margin : float
        Multiple of the stall speed that is the minimum airspeed [-].
    max_mach : float or None
        Maximum operating Mach number [-].
    max_airspeed : float or None
        Maximum true airspeed [m/s].
    max_power : float or None
        Largest propulsive power, drag times airspeed, electric and thermal together [W].
    zero_fuel_mass : float or None
        Mass without usable fuel [kg]; the weight may not fall below it.
    """

    name: str
    wing_area: float
    cd0: float
    cd2: float
    tsfc: float
    battery_voltage: float
    battery_capacity: float
    electrical_efficiency: float
    hybridization: float
    fuel_heating_value: float
    empty_mass: float | None = None
    max_takeoff_mass: float | None = None
    cl_max: float | None = None
    stall_margin: float = 1.2
    max_mach: float | None = None
    max_airspeed: float | None = None
    max_power: float | None = None
    zero_fuel_mass: float | None = None

    @property
    def battery_charge_capacity(self) -> float:
        """Battery capacity as charge, ``capacity / U`` [C]."""
        from .propulsion import charge_capacity

        return charge_capacity(self.battery_capacity, self.battery_voltage)


@dataclass(frozen=True)
class Costs:
    """Direct-operating-cost coefficients of paper eq. (9), in US dollars and SI units.

    Attributes
    ----------
    time : float
        Time-related cost ``C_t`` [USD/s].
    electricity : float
        Price of battery energy ``C_i kappa_i`` [USD/J].
    fuel : float
        Price of fuel energy ``C_f`` [USD/J].
    """

    time: float
    electricity: float
    fuel: float


@dataclass(frozen=True)
class CruiseMission:
    """A constant-altitude cruise over a fixed ground distance in still air.

    Attributes
    ----------
    distance : float
        Route length ``r_f - r_0`` [m].
    air_density : float
        Air density at the cruise altitude [kg/m^3].
    initial_weight : float
        Weight at the start of cruise ``W_0`` [N].
    initial_charge : float
        Battery charge at the start of cruise ``Q_0`` [C].
    gravity : float
        Gravitational acceleration ``g`` [m/s^2].
    altitude : float or None
        Cruise altitude [m], used for the speed of sound (Mach number) when given.
    reserve_charge : float
        Charge that must remain at the destination [C].
    fuel_reserve : float
        Fuel mass that must remain at the destination, above the zero-fuel mass [kg].
    """

    distance: float
    air_density: float
    initial_weight: float
    initial_charge: float
    gravity: float = 9.80665
    altitude: float | None = None
    reserve_charge: float = 0.0
    fuel_reserve: float = 0.0


@dataclass(frozen=True)
class CruiseProblem:
    """An aircraft, its costs and a cruise mission: everything the optimum depends on."""

    aircraft: Aircraft
    costs: Costs
    mission: CruiseMission
