"""A battery pack with an open-circuit voltage and an internal resistance that depend on the
state of charge, and the current, losses and power limits that follow (issue 22).

The paper's battery is a constant voltage ``U`` with no losses: the current is ``P / U``. Here
the pack is a voltage source ``V_oc(soc)`` behind a resistance ``R(soc)`` (the equivalent
circuit of FAST-OAD-CS23-HE's and most sizing tools' battery models): the power ``P`` at the
terminals is ``(V_oc - I R) I``, the chemical power drawn from the cells ``V_oc I``, and the
difference ``I^2 R`` is lost as heat.

Plain functions on SI floats (scalars; the solver's inner loop calls them one point at a time).
"""

from __future__ import annotations

import bisect
import math
from dataclasses import dataclass


@dataclass(frozen=True)
class Table:
    """A function of the state of charge, linear between increasing breakpoints covering
    [0, 1] (one value: a constant).

    Attributes
    ----------
    soc : tuple of float
        States of charge, increasing, from 0 to 1 [-] (``(0.0,)`` for a constant).
    values : tuple of float
        The function's values there.
    """

    soc: tuple[float, ...]
    values: tuple[float, ...]

    @classmethod
    def constant(cls, value: float) -> Table:
        """The same value at every state of charge."""
        return cls((0.0,), (float(value),))

    @property
    def is_constant(self) -> bool:
        """Whether the function does not depend on the state of charge."""
        return len(set(self.values)) == 1

    def at(self, soc: float, piece: float | None = None) -> tuple[float, float]:
        """The value at ``soc`` and its slope ``d value / d soc``; beyond [0, 1] the end
        pieces go on (so that a trial of the solver that overdraws the battery stays smooth;
        such a flight is infeasible anyway), but never below a tenth of the end value.

        ``piece``: a state of charge whose linear piece is used (extended past its ends), for
        the rates on one side of a corner at a state of charge near it."""
        x, y = self.soc, self.values
        if len(x) == 1:
            return y[0], 0.0
        key = soc if piece is None else piece
        i = min(max(bisect.bisect_right(x, key) - 1, 0), len(x) - 2)
        slope = (y[i + 1] - y[i]) / (x[i + 1] - x[i])
        value = y[i] + slope * (soc - x[i])
        end = y[0] if soc < x[0] else y[-1] if soc > x[-1] else None
        if end is not None and value < 0.1 * end:
            return 0.1 * end, 0.0
        return value, slope

    def mean(self) -> float:
        """The mean over [0, 1] (trapezoid rule: exact for the linear pieces)."""
        x, y = self.soc, self.values
        if len(x) == 1:
            return y[0]
        return sum(0.5 * (y[i] + y[i + 1]) * (x[i + 1] - x[i]) for i in range(len(x) - 1))


@dataclass(frozen=True)
class Battery:
    """A pack's open-circuit voltage, resistance and limits.

    Attributes
    ----------
    open_circuit_voltage : Table
        ``V_oc(soc)`` [V].
    resistance : Table
        Internal resistance ``R(soc)`` [ohm].
    charge_capacity : float
        Charge from empty to full [C]: the state of charge is the charge over it.
    max_current : float or None
        Largest discharge current [A].
    min_voltage : float or None
        Lowest terminal voltage ``V_oc - I R`` [V] (a cut-off: the pack's minimum cell voltage
        times its cells in series).
    """

    open_circuit_voltage: Table
    resistance: Table
    charge_capacity: float
    max_current: float | None = None
    min_voltage: float | None = None

    @property
    def is_ideal(self) -> bool:
        """The paper's battery: a constant voltage, no resistance and no current limit."""
        return (self.open_circuit_voltage.is_constant and self.resistance.values == (0.0,)
                * len(self.resistance.values) and self.max_current is None
                and self.min_voltage is None)

    @property
    def breakpoints(self) -> tuple[float, ...]:
        """The charges [C] where the voltage or resistance table has a corner (inside it)."""
        inner = set(self.open_circuit_voltage.soc[1:-1]) | set(self.resistance.soc[1:-1])
        return tuple(sorted(s * self.charge_capacity for s in inner))

    def state(self, charge: float, piece: float | None = None):
        """``(V_oc, dV_oc/dQ, R, dR/dQ)`` at ``charge`` [C]: volts and ohms, and their slopes
        per coulomb; ``piece`` [C], if given, picks the tables' linear pieces (see
        :meth:`Table.at`)."""
        soc = charge / self.charge_capacity
        at = None if piece is None else piece / self.charge_capacity
        v, dv = self.open_circuit_voltage.at(soc, at)
        r, dr = self.resistance.at(soc, at)
        return v, dv / self.charge_capacity, r, dr / self.charge_capacity


def charge_capacity_from_energy(energy: float, open_circuit_voltage: Table) -> float:
    """The charge capacity [C] of a pack whose energy from empty to full is ``energy`` [J]: the
    integral of ``V_oc`` over the charge, ``Q_cap * mean(V_oc)``."""
    return energy / open_circuit_voltage.mean()


def discharge_current(power: float, voltage: float, resistance: float) -> float:
    """The current [A] that delivers ``power`` [W] at the terminals of a source of open-circuit
    ``voltage`` [V] behind ``resistance`` [ohm]: the smaller root of ``P = (V - I R) I``,
    ``I = 2 P / (V + sqrt(V^2 - 4 R P))`` (the same root, without the cancellation of
    ``(V - sqrt(V^2 - 4 R P)) / 2R`` at small ``R P``); ``P / V`` when ``R`` is 0.

    The larger root draws the same power at a terminal voltage below ``V / 2``, with more loss
    than power delivered: no controller runs a pack there.

    Raises
    ------
    ValueError
        Where ``P`` exceeds the pack's maximum ``V^2 / 4R``.
    """
    disc = voltage * voltage - 4.0 * resistance * power
    if disc < 0.0:
        if disc < -1e-9 * voltage * voltage:
            raise ValueError("power beyond the battery's maximum V^2 / 4R")
        disc = 0.0  # at the maximum, to rounding
    return 2.0 * power / (voltage + math.sqrt(disc))


def current_partials(current: float, voltage: float, resistance: float):
    """``(dI/dP, dI/dV, dI/dR)`` of :func:`discharge_current` at ``current`` [A]: from
    ``P = V I - R I^2``, ``dI = (dP - I dV + I^2 dR) / (V - 2 R I)``."""
    den = voltage - 2.0 * resistance * current
    return 1.0 / den, -current / den, current * current / den


def power_limit(battery: Battery, voltage: float, resistance: float, d_voltage: float = 0.0,
                d_resistance: float = 0.0):
    """The largest terminal power [W] the pack may deliver at this charge, its slope per
    coulomb, and the name of the limit: the current limit, the terminal-voltage floor, or the
    maximum ``V^2 / 4R`` (the matched load), whichever is lowest; ``(inf, 0, None)`` for a
    pack without resistance or limits.

    ``voltage``, ``resistance`` and their slopes per coulomb are :meth:`Battery.state`'s."""
    best: tuple[float, float, str | None] = (math.inf, 0.0, None)
    currents = []
    if battery.max_current is not None:
        currents.append((battery.max_current, 0.0, "max_battery_current"))
    if resistance > 0.0:
        # At the matched load I = V / 2R the power V^2 / 4R is the most the pack can deliver.
        currents.append((0.5 * voltage / resistance,
                         0.5 * (d_voltage * resistance - voltage * d_resistance) /
                         (resistance * resistance), "battery_max_power"))
        if battery.min_voltage is not None:
            i = (voltage - battery.min_voltage) / resistance
            di = (d_voltage * resistance - (voltage - battery.min_voltage) * d_resistance) / \
                (resistance * resistance)
            currents.append((max(i, 0.0), di if i > 0.0 else 0.0, "min_battery_voltage"))
    elif battery.min_voltage is not None and voltage < battery.min_voltage:
        currents.append((0.0, 0.0, "min_battery_voltage"))
    for i, di, name in currents:
        if resistance > 0.0 and i > 0.5 * voltage / resistance:
            continue  # past the matched load: the pack's maximum binds first
        p = (voltage - resistance * i) * i
        dp = d_voltage * i - d_resistance * i * i + (voltage - 2.0 * resistance * i) * di
        if p < best[0]:
            best = (p, dp, name)
    return best
