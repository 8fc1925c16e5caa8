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


def test_the_wind_unaware_profile_that_breaks_the_reserve_has_no_doc(tmp_path):
    """The still-air optimum flown in the wind (what ignoring the wind costs) counts only if it
    keeps what the mission must keep: the E-Fan X's still-air profile leaves 86.8 kC; in a
    5 m/s headwind (flown here through the exact segments of tests/cruise/test_wind.py) it
    leaves more than nothing but less than a 70 kC reserve, so there is no wind-unaware DOC,
    and the note says the reserve (the wind optimum keeps it, with its shadow price)."""
    import yaml

    from docopt_cli.config import SolveConfig, load_config
    from docopt_cli.runs import run_solve
    from tests.cruise.test_wind import fly_reference
    from tests.problems import CONFIGS

    data = yaml.safe_load((CONFIGS / "efanx.yaml").read_text())
    data["aircraft"] = str(CONFIGS / data["aircraft"])
    data["mission"].update(course="0 deg", wind={"speed": "5 m/s", "direction": "0 deg"},
                           reserve_charge="70000 C")
    (tmp_path / "c.yaml").write_text(yaml.safe_dump(data))
    run = run_solve(load_config(tmp_path / "c.yaml", SolveConfig))
    assert run.solution.success and run.solution.charge[-1] >= 70000.0 - 1e-3
    m = run.problem.mission
    hw, cw = m.wind.at(0.0)
    assert (hw, cw) == pytest.approx((5.0, 0.0), abs=1e-12)
    _, tot = fly_reference(run.problem, run.still_air.distance, run.still_air.airspeed, hw, cw)
    left = m.initial_charge - tot["charge"]
    assert 0.0 < left < 70000.0
    assert run.wind_unaware_doc is None
    assert "reserve" in run.wind_unaware_note
