"""The aircraft, its operating costs, a cruise mission and the problem they make, as frozen
dataclasses in SI units.

These are the core's inputs. The configuration layer (``docopt_cli.config``) builds them from
YAML after validation and unit conversion; nothing here parses units or checks ranges beyond
what the physics needs.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from .battery import Battery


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
        Fraction of thrust produced electrically, ``beta`` in ``[0, 1]`` [-].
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
    battery : Battery or None
        The pack's open-circuit voltage and resistance by state of charge and its limits; None
        for the paper's constant ``battery_voltage`` without losses.
    wave_drag : WaveDrag or None
        Compressibility drag by the Korn equation; None for the paper's parabolic polar.
    max_climb_rate, max_descent_rate : float or None
        Largest vertical speed up and down in a whole flight's climb and descent [m/s].
    vtol : Vtol or None
        Rotors for vertical take-off and landing (hover phases of a whole flight).
    ceiling : float or None
        Highest altitude the aircraft may fly at [m] (its service ceiling or maximum
        operating altitude): a whole flight's candidate cruise altitudes above it are not
        flown. ``max_power`` does not lapse with altitude, so without a ceiling the thin air
        high up looks cheaper than it is.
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
    battery: Battery | None = None
    wave_drag: WaveDrag | None = None
    max_climb_rate: float | None = None
    max_descent_rate: float | None = None
    vtol: Vtol | None = None
    ceiling: float | None = None

    @property
    def battery_charge_capacity(self) -> float:
        """Battery capacity as charge [C]: ``capacity / U``, or the pack's charge from empty
        to full."""
        if self.battery is not None:
            return self.battery.charge_capacity
        from .propulsion import charge_capacity

        return charge_capacity(self.battery_capacity, self.battery_voltage)

    @property
    def is_paper_model(self) -> bool:
        """Whether the aircraft is the paper's: a constant-voltage battery without losses or
        limits, and a parabolic polar."""
        return (self.battery is None or self.battery.is_ideal) and self.wave_drag is None


@dataclass(frozen=True)
class Vtol:
    """Rotors that lift the aircraft in hover, for momentum theory's hover power
    ``P = W^1.5 / (FM sqrt(2 rho A))``.

    Attributes
    ----------
    disk_area : float
        Total rotor disk area ``A`` [m^2].
    figure_of_merit : float
        Ideal over actual hover power, ``FM`` in (0, 1] [-].
    """

    disk_area: float
    figure_of_merit: float


@dataclass(frozen=True)
class WaveDrag:
    """The wing's compressibility, for the Korn equation
    (:func:`~docopt_cli.aerodynamics.critical_mach`).

    Attributes
    ----------
    sweep : float
        Wing sweep [rad].
    thickness_ratio : float
        Thickness-to-chord ratio [-].
    airfoil_factor : float
        Korn's technology factor ``k_A`` [-].
    """

    sweep: float
    thickness_ratio: float
    airfoil_factor: float = 0.87


@dataclass(frozen=True)
class Woehler:
    """Battery wear by depth of discharge: one flight of depth ``d`` (the fraction of the
    charge capacity drawn) uses ``(d / at_depth)^exponent / cycle_life`` of the pack.

    Attributes
    ----------
    pack_price : float
        Price of a new pack [USD].
    cycle_life : float
        Cycles to end of life at the depth ``at_depth`` [-].
    at_depth : float
        Depth of discharge of the rated cycle life [-].
    exponent : float
        Woehler exponent: how much faster deeper cycles wear the pack [-].
    """

    pack_price: float
    cycle_life: float
    at_depth: float = 0.8
    exponent: float = 1.5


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
    battery_wear : float
        Battery wear per joule of chemical energy drawn (pack price over lifetime throughput)
        [USD/J].
    woehler : Woehler or None
        Battery wear by depth of discharge, a cost on the flight's final charge.
    """

    time: float
    electricity: float
    fuel: float
    battery_wear: float = 0.0
    woehler: Woehler | None = None

    @property
    def is_paper_model(self) -> bool:
        """Whether the costs are the paper's three terms (no battery wear)."""
        return self.battery_wear == 0.0 and self.woehler is None


def head_cross(east, north, course):
    """``(headwind, crosswind)`` [m/s] of a wind of velocity ``(east, north)`` [m/s] (where the
    air goes) met on ``course`` [rad, clockwise from north]: the component against the track
    and the one to its right (arrays broadcast)."""
    east, north = np.asarray(east, dtype=float), np.asarray(north, dtype=float)
    along = east * np.sin(course) + north * np.cos(course)
    right = east * np.cos(course) - north * np.sin(course)
    # Rounding of sin and cos leaves ~1e-16 of the speed where a component is zero.
    tiny = 1e-12 * np.hypot(east, north)
    along = np.where(np.abs(along) <= tiny, 0.0, along)
    right = np.where(np.abs(right) <= tiny, 0.0, right)
    return -along, right


@dataclass(frozen=True)
class Wind:
    """The wind along a route, as components relative to the track.

    ``headwind`` is positive against the aircraft (negative for a tailwind); ``crosswind`` is
    positive when the wind blows from the track's left to its right (the aircraft crabs into
    it to hold the track). Between the given distances the components are interpolated
    linearly (from east and north components when the wind was given as speed and direction);
    beyond them the end values hold.

    Attributes
    ----------
    distance : ndarray
        Distances along the route, increasing [m]; one value for a constant wind.
    headwind, crosswind : ndarray
        The components at those distances [m/s].
    breaks : tuple of float
        Distances where the wind jumps (a path's turns, where each segment has its own
        components); the integration never steps across one [m].
    """

    distance: np.ndarray
    headwind: np.ndarray
    crosswind: np.ndarray
    breaks: tuple[float, ...] = ()

    @classmethod
    def constant(cls, headwind: float, crosswind: float = 0.0) -> Wind:
        """The same wind everywhere."""
        return cls(np.zeros(1), np.array([float(headwind)]), np.array([float(crosswind)]))

    @classmethod
    def from_speed_direction(cls, distance, speed, direction, course) -> Wind:
        """From wind speeds [m/s] and the directions they blow from [rad, clockwise from north]
        on a route flown on ``course`` [rad], interpolated through east and north components."""
        distance = np.atleast_1d(np.asarray(distance, dtype=float))
        speed = np.atleast_1d(np.asarray(speed, dtype=float))
        direction = np.atleast_1d(np.asarray(direction, dtype=float))
        # The air moves toward direction + pi: east and north components of its velocity.
        east, north = -speed * np.sin(direction), -speed * np.cos(direction)
        return cls.from_components(distance, east, north, course)

    @classmethod
    def from_components(cls, distance, east, north, course) -> Wind:
        """From the east and north components of the wind velocity [m/s] at ``distance`` on a
        route flown on ``course`` [rad] (one course, or the local course at each distance);
        kept as (east, north) for interpolation."""
        distance = np.atleast_1d(np.asarray(distance, dtype=float))
        east = np.atleast_1d(np.asarray(east, dtype=float))
        north = np.atleast_1d(np.asarray(north, dtype=float))
        # (head, cross) are linear in (east, north), so interpolating them is interpolating
        # the vector.
        return cls(distance, *head_cross(east, north, course))

    @property
    def is_calm(self) -> bool:
        """True when there is no wind anywhere (still air)."""
        return not (np.any(self.headwind) or np.any(self.crosswind))

    def at(self, distance):
        """``(headwind, crosswind)`` at ``distance`` [m] (floats or arrays) [m/s]."""
        if len(self.distance) == 1:
            shape = np.shape(distance)
            if shape == ():
                return float(self.headwind[0]), float(self.crosswind[0])
            return (np.full(shape, self.headwind[0]), np.full(shape, self.crosswind[0]))
        head = np.interp(distance, self.distance, self.headwind)
        cross = np.interp(distance, self.distance, self.crosswind)
        if np.ndim(distance) == 0:
            return float(head), float(cross)
        return head, cross


@dataclass(frozen=True)
class UniformWind:
    """The same wind everywhere over a city, as east and north components of the air's
    velocity [m/s] (x east, y north in the city frame).

    Attributes
    ----------
    east, north : float
        Components of the wind velocity (where the air goes) [m/s].
    """

    east: float
    north: float

    def __post_init__(self):
        from .checks import number

        number(self.east, "wind.east")
        number(self.north, "wind.north")

    @classmethod
    def from_speed_direction(cls, speed: float, direction: float) -> UniformWind:
        """A wind of ``speed`` [m/s] blowing from ``direction`` [rad, clockwise from north]."""
        return cls(-speed * math.sin(direction), -speed * math.cos(direction))

    @property
    def speed(self) -> float:
        """Wind speed [m/s]."""
        return math.hypot(self.east, self.north)

    def along(self, course):
        """``(headwind, crosswind)`` on a track of ``course`` [rad, clockwise from north]
        (floats or arrays) [m/s]: see :class:`Wind` for the signs."""
        along = self.east * np.sin(course) + self.north * np.cos(course)
        right = self.east * np.cos(course) - self.north * np.sin(course)
        return -along, right


@dataclass(frozen=True)
class WindField:
    """A wind that varies over a city: east and north components of the air's velocity on a
    regular grid, interpolated bilinearly between the grid points (each component on its own,
    never through angles) and held at the edge values beyond the grid.

    Attributes
    ----------
    x, y : ndarray
        Grid coordinates in the city frame (x east, y north), increasing [m]; at least two each.
    east, north : ndarray
        Components of the wind velocity (where the air goes) at ``(y[j], x[i])``, shape
        ``(len(y), len(x))`` [m/s].
    """

    x: np.ndarray
    y: np.ndarray
    east: np.ndarray
    north: np.ndarray
    _both: np.ndarray = field(init=False, repr=False, compare=False)

    def __post_init__(self):
        for name in ("x", "y"):
            c = getattr(self, name)
            if c.ndim != 1 or len(c) < 2 or np.any(np.diff(c) <= 0):
                raise ValueError(f"wind field: {name} must increase, with two values or more")
        shape = (len(self.y), len(self.x))
        if self.east.shape != shape or self.north.shape != shape:
            raise ValueError(f"wind field: components must have shape {shape}")
        # Both components of each grid point side by side, for one gather per corner.
        object.__setattr__(self, "_both", np.stack([self.east, self.north], axis=-1))

    @classmethod
    def uniform(cls, wind: UniformWind, extent) -> WindField:
        """The same wind on a 2 x 2 grid over ``extent = (xmin, ymin, xmax, ymax)`` [m]."""
        xmin, ymin, xmax, ymax = extent
        return cls(np.array([xmin, xmax], dtype=float), np.array([ymin, ymax], dtype=float),
                   np.full((2, 2), wind.east), np.full((2, 2), wind.north))

    @property
    def speed_max(self) -> float:
        """The strongest wind on the grid, and so anywhere (bilinear interpolation mixes the
        grid's vectors convexly) [m/s]."""
        return float(np.hypot(self.east, self.north).max())

    @property
    def spacing(self) -> float:
        """The smallest grid spacing [m]."""
        return float(min(np.diff(self.x).min(), np.diff(self.y).min()))

    def covers(self, point) -> bool:
        """Whether ``point`` [m] lies on the grid (beyond it the edge values hold)."""
        return bool(self.x[0] <= point[0] <= self.x[-1] and self.y[0] <= point[1] <= self.y[-1])

    def at(self, points) -> tuple[np.ndarray, np.ndarray]:
        """``(east, north)`` at ``points`` (shape ``(..., 2)`` [m]) [m/s]."""
        p = np.asarray(points, dtype=float)
        i, tx = _cell(self.x, p[..., 0])
        j, ty = _cell(self.y, p[..., 1])
        f = self._both  # both components at once: the four corners of each point's cell
        low = f[j, i] + tx[..., None] * (f[j, i + 1] - f[j, i])
        high = f[j + 1, i] + tx[..., None] * (f[j + 1, i + 1] - f[j + 1, i])
        out = low + ty[..., None] * (high - low)
        return out[..., 0], out[..., 1]


def _cell(grid: np.ndarray, value) -> tuple[np.ndarray, np.ndarray]:
    """The cell of an increasing grid holding each value (held at the ends) and the fraction
    across it."""
    v = np.minimum(np.maximum(value, grid[0]), grid[-1])
    i = np.searchsorted(grid, v, side="right") - 1
    i = np.minimum(np.maximum(i, 0), len(grid) - 2)
    return i, (v - grid[i]) / (grid[i + 1] - grid[i])


@dataclass(frozen=True)
class CruiseMission:
    """A constant-altitude cruise over a fixed ground distance, in still air or in wind.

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
    wind : Wind or None
        The wind along the route; None for still air.
    depth_from : float or None
        The charge the Woehler depth of discharge counts from [C]: the flight's first charge
        where this cruise is one phase of a whole flight (None: ``initial_charge``).
    speed_of_sound : float or None
        Speed of sound for the Mach limit and the wave drag [m/s] (a weather file's
        temperature); None: ISA's at ``altitude``.
    """

    distance: float
    air_density: float
    initial_weight: float
    initial_charge: float
    gravity: float = 9.80665
    altitude: float | None = None
    reserve_charge: float = 0.0
    fuel_reserve: float = 0.0
    wind: Wind | None = field(default=None, compare=False)
    depth_from: float | None = None
    speed_of_sound: float | None = None

    @property
    def sound_speed(self) -> float | None:
        """The speed of sound [m/s]: given, or ISA's at the altitude (None without one)."""
        if self.speed_of_sound is not None:
            return self.speed_of_sound
        if self.altitude is None:
            return None
        from .atmosphere import speed_of_sound

        return float(speed_of_sound(self.altitude))

    @property
    def depth_origin(self) -> float:
        """The charge the depth of discharge counts from [C]."""
        return self.initial_charge if self.depth_from is None else self.depth_from


@dataclass(frozen=True)
class CruiseProblem:
    """An aircraft, its costs and a cruise mission: everything the optimum depends on."""

    aircraft: Aircraft
    costs: Costs
    mission: CruiseMission
