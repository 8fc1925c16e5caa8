"""Shared problem builders: the paper's two aircraft and scenarios, built directly in SI (not
from the shipped YAML, so that the physics tests do not depend on the config layer)."""

from __future__ import annotations

import dataclasses
from pathlib import Path

from docopt_cli.model import Aircraft, Costs, CruiseMission, CruiseProblem

KWH = 3.6e6
ROOT = Path(__file__).resolve().parent.parent
CONFIGS = ROOT / "configs"

# Paper Table I.
EFANX = Aircraft(name="E-Fan X", wing_area=77.3, cd0=0.028, cd2=0.026, tsfc=2.55e-5,
                 battery_voltage=3000.0, battery_capacity=1560 * KWH, electrical_efficiency=0.9,
                 hybridization=0.25, fuel_heating_value=11.94 * KWH, empty_mass=25645.0,
                 max_takeoff_mass=44225.0)
EFANX_COSTS = Costs(time=0.5, electricity=0.06 / KWH, fuel=0.115 / KWH)
# Paper Table III.
E430 = Aircraft(name="E430", wing_area=11.37, cd0=0.035, cd2=0.009, tsfc=0.0,
                battery_voltage=133.2, battery_capacity=13.32 * KWH, electrical_efficiency=0.7,
                hybridization=1.0, fuel_heating_value=11.94 * KWH, empty_mass=302.0,
                max_takeoff_mass=472.0)
E430_COSTS = Costs(time=0.0005, electricity=0.06 / KWH, fuel=0.0)


def efanx_problem(air_density=0.4135, **mission):
    """Paper Table II, g = 9.8 as in the paper."""
    m = dict(distance=450e3, air_density=air_density, initial_weight=430000.0,
             initial_charge=1516000.0, gravity=9.8, altitude=10000.0)
    m.update(mission)
    return CruiseProblem(EFANX, EFANX_COSTS, CruiseMission(**m))


def e430_problem(distance=10730.0, **mission):
    """Paper Table IV over a straight leg of the flown length (docs/paper-notes.md)."""
    m = dict(distance=distance, air_density=1.2, initial_weight=4600.0, initial_charge=360000.0,
             gravity=9.8, altitude=300.0)
    m.update(mission)
    return CruiseProblem(E430, E430_COSTS, CruiseMission(**m))


def e430_kerosene_problem(distance=10730.0):
    """Paper Section V-B's comparison: the same airframe on kerosene only."""
    ac = dataclasses.replace(E430, hybridization=0.0, tsfc=1.1e-5, empty_mass=None)
    costs = Costs(time=0.0005, electricity=0.06 / KWH, fuel=0.115 / KWH)
    return CruiseProblem(ac, costs, CruiseMission(distance=distance, air_density=1.2,
                                                  initial_weight=4600.0, initial_charge=0.0,
                                                  gravity=9.8, altitude=300.0))
