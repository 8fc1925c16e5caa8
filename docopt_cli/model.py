"""The aircraft, its operating costs, a cruise mission and the problem they make, as frozen
dataclasses in SI units.

These are the core's inputs. The configuration layer (``docopt_cli.config``) builds them from
YAML after validation and unit conversion; nothing here parses units or checks ranges beyond
what the physics needs.
"""

from __future__ import annotations

import bisect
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

    def scalar(self, x: float, time: float) -> tuple[float, float]:
        """``(headwind, crosswind)`` at one distance ``x`` [m]; ``time`` [s] is read by a
        wind that changes in time (:class:`TimedWind`), not by this one."""
        head, cross = self.at(float(x))
        return float(head), float(cross)

    @property
    def timed(self) -> bool:
        """Whether the wind changes in time as well (:class:`TimedWind`)."""
        return False

    @property
    def joints(self) -> tuple[float, ...]:
        """Distances where the wind's components jump or kink, where an integration in
        distance puts a node: the breaks, or the given distances of a profile interpolated
        linearly between them (none for a constant wind) [m]."""
        if self.breaks:
            return tuple(self.breaks)
        return tuple(float(x) for x in self.distance) if len(self.distance) > 1 else ()


#: Degree of :class:`TimedWind`'s splines in distance: quintic, four times continuously
#: differentiable, so that RK4 keeps its order across the samples without a node at each.
SPLINE_DEGREE = 5


@dataclass(frozen=True)
class TimedWind(Wind):
    """A wind along a route that changes in time too: head- and crosswind components at given
    distances for each of given times, the times counted from the start of the cruise.

    In distance the components are interpolated by splines through the given distances, one
    spline a piece between the ``kinks`` (where the field itself kinks, such as a weather
    grid's lines, which the integrations in distance take as nodes): each of odd degree, up to
    :data:`SPLINE_DEGREE`, with not-a-knot ends (scipy's ``make_interp_spline``), smooth
    enough that RK4 keeps its order without a node at each sample. In time, linear between the
    given times. Beyond the given distances and times the end values hold.

    Attributes
    ----------
    distance : ndarray
        Distances along the route, increasing [m]; at least two, and each kink among them.
    headwind, crosswind : ndarray
        The components, shape ``(len(time), len(distance))`` [m/s].
    time : ndarray
        Times since the start of the cruise, increasing [s]; one or more.
    kinks : tuple of float
        Distances strictly between the first and the last where the pieces meet [m].
    """

    time: np.ndarray = field(default_factory=lambda: np.zeros(1))
    kinks: tuple[float, ...] = ()
    _table: tuple = field(init=False, repr=False, compare=False, default=())

    def __post_init__(self):
        from scipy.interpolate import make_interp_spline

        d, t = np.asarray(self.distance, dtype=float), np.asarray(self.time, dtype=float)
        shape = (len(t), len(d))
        if d.ndim != 1 or len(d) < 2 or np.any(np.diff(d) <= 0):
            raise ValueError("timed wind: distance must increase, with two values or more")
        if t.ndim != 1 or len(t) < 1 or np.any(np.diff(t) <= 0):
            raise ValueError("timed wind: time must increase, with one value or more")
        values = []
        for name in ("headwind", "crosswind"):
            a = np.asarray(getattr(self, name), dtype=float)
            if a.shape != shape or not np.all(np.isfinite(a)):
                raise ValueError(f"timed wind: {name} must be finite, of shape {shape}")
            values.append(a)
        if self.breaks:
            raise ValueError("timed wind: no breaks (its components are continuous)")
        ends = [0, *(int(np.searchsorted(d, k)) for k in self.kinks), len(d) - 1]
        if any(not (0 < ends[i] < len(d) - 1) or d[ends[i]] != self.kinks[i - 1]
               for i in range(1, len(ends) - 1)) or np.any(np.diff(ends) <= 0):
            raise ValueError("timed wind: each kink must be one of the distances, inside")
        # The polynomial pieces of every spline, highest power first, padded to one degree:
        # coeffs[component, time, interval] on [edges[j], edges[j+1]], in x - edges[j]: from
        # each piece's spline of all the components and times at once, its derivatives at
        # the left end of each interval (the spline there is that interval's polynomial).
        nt = len(t)
        columns = np.concatenate(values, axis=0).T  # (distance, component * time)
        edges: list[float] = []
        blocks = []
        for lo, hi in zip(ends[:-1], ends[1:]):
            xs = d[lo:hi + 1]
            degree = next(k for k in (SPLINE_DEGREE, 3, 1) if len(xs) > k)
            spline = make_interp_spline(xs, columns[lo:hi + 1], k=degree)
            knots = np.unique(spline.t)
            left = knots[:-1][np.diff(knots) > 0]
            coef = np.zeros((len(left), 2 * nt, SPLINE_DEGREE + 1))
            for m in range(degree + 1):
                coef[:, :, SPLINE_DEGREE - m] = spline(left, nu=m) / math.factorial(m)
            blocks.append(coef)
            edges.extend(left.tolist())
        edges.append(float(d[-1]))
        # (interval, component * time, power) -> (component, time, interval, power)
        coeffs = np.concatenate(blocks).reshape(-1, 2, nt, SPLINE_DEGREE + 1) \
            .transpose(1, 2, 0, 3).copy()
        lists = [[[tuple(row) for row in coeffs[c, k].tolist()] for k in range(nt)]
                 for c in range(2)]
        object.__setattr__(self, "_table", (coeffs, lists, edges, t.tolist()))

    @property
    def timed(self) -> bool:
        """True: the wind changes in time."""
        return True

    def shifted(self, distance: float, time: float) -> TimedWind:
        """The same wind met by a cruise that starts ``distance`` [m] along the route and
        ``time`` [s] after this one's start (a whole flight's cruise, after its climb)."""
        return TimedWind(np.asarray(self.distance) - distance, self.headwind, self.crosswind,
                         time=np.asarray(self.time) - time,
                         kinks=tuple(k - distance for k in self.kinks))

    @property
    def joints(self) -> tuple[float, ...]:
        """The kinks between the pieces [m]."""
        return tuple(float(k) for k in self.kinks)

    def at(self, distance, time=None):
        """``(headwind, crosswind)`` at ``distance`` [m] and ``time`` [s since the start of
        the cruise] (floats, or arrays that broadcast) [m/s]."""
        if time is None:
            raise ValueError("a wind that changes in time needs the time to be read")
        if np.ndim(distance) == 0 and np.ndim(time) == 0:
            return self.scalar(float(distance), float(time))
        coeffs, _, edges, t = self._table
        x, tt = np.broadcast_arrays(np.asarray(distance, dtype=float),
                                    np.asarray(time, dtype=float))
        x = np.clip(x, edges[0], edges[-1])
        e = np.asarray(edges)
        j = np.clip(np.searchsorted(e, x, side="right") - 1, 0, len(e) - 2)
        u = x - e[j]
        times = np.asarray(t)
        k = np.clip(np.searchsorted(times, tt, side="right") - 1, 0, len(t) - 1)
        k1 = np.minimum(k + 1, len(t) - 1)
        span = times[k1] - times[k]
        f = np.clip((tt - times[k]) / np.where(span > 0, span, 1.0), 0.0, 1.0) * (span > 0)

        def poly(c, kk):
            out = np.zeros(x.shape)
            for p in range(SPLINE_DEGREE + 1):
                out = out * u + coeffs[c, kk, j, p]
            return out

        head, cross = ((1.0 - f) * poly(c, k) + f * poly(c, k1) for c in range(2))
        return head, cross

    def scalar(self, x: float, time: float) -> tuple[float, float]:
        """:meth:`at` for one distance [m] and time [s], in plain Python (the integrators'
        inner loop: Horner's rule written out for the quintic)."""
        _, lists, d, t = self._table
        x = d[0] if x < d[0] else d[-1] if x > d[-1] else x
        j = bisect.bisect_right(d, x) - 1
        if j > len(d) - 2:
            j = len(d) - 2
        u = x - d[j]
        heads, crosses = lists
        if time <= t[0] or len(t) == 1:
            k, f = 0, 0.0
        elif time >= t[-1]:
            k, f = len(t) - 1, 0.0
        else:
            k = bisect.bisect_right(t, time) - 1
            f = (time - t[k]) / (t[k + 1] - t[k])
        c0, c1, c2, c3, c4, c5 = heads[k][j]
        head = ((((c0 * u + c1) * u + c2) * u + c3) * u + c4) * u + c5
        c0, c1, c2, c3, c4, c5 = crosses[k][j]
        cross = ((((c0 * u + c1) * u + c2) * u + c3) * u + c4) * u + c5
        if f:
            c0, c1, c2, c3, c4, c5 = heads[k + 1][j]
            head += f * (((((c0 * u + c1) * u + c2) * u + c3) * u + c4) * u + c5 - head)
            c0, c1, c2, c3, c4, c5 = crosses[k + 1][j]
            cross += f * (((((c0 * u + c1) * u + c2) * u + c3) * u + c4) * u + c5 - cross)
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
