"""The fifth audit of round three (docs/mutation-audit.md, "Round three, fifth audit"): what the
cruise's tests missed, each against a reference of its own."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from docopt_cli.cruise import solve_cruise
from docopt_cli.model import CruiseMission
from tests.problems import efanx_problem


@pytest.mark.parametrize("sound", [280.0, 310.0])
def test_a_given_speed_of_sound_is_the_mach_limits_not_the_isas_at_the_altitude(sound):
    """A mission's ``speed_of_sound`` (from a weather file's temperature) is the one its Mach
    limit uses, even where the mission has an altitude (whose ISA speed of sound at 10,000 m is
    299.5 m/s): the Mach-bound airspeed is max_mach times the given speed, by hand."""
    problem = efanx_problem(speed_of_sound=sound)
    assert problem.mission.sound_speed == sound
    isa = CruiseMission(**{**dataclasses.asdict(problem.mission), "speed_of_sound": None})
    assert abs(isa.sound_speed - 299.53) < 0.01
    problem = dataclasses.replace(problem, aircraft=dataclasses.replace(problem.aircraft,
                                                                        max_mach=0.5))
    sol = solve_cruise(problem)
    assert sol.success
    bound = sol.active_limit == "max_mach"
    assert bound.any()
    np.testing.assert_allclose(sol.airspeed[bound], 0.5 * sound, rtol=1e-12)
    assert sol.airspeed.max() <= 0.5 * sound * (1 + 1e-12)
