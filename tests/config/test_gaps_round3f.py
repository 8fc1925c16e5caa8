"""Gaps before the sixth audit in the config models' bounds (mutants planted by hand, each
survived the suite): every expectation is the documented rule (docs/configs.md,
docs/config-reference.md, the models' field bounds), checked at the edge that a one-character
slip (``<`` for ``<=``) would move."""

from __future__ import annotations

import copy

import pytest
import yaml
from pydantic import ValidationError

from docopt_cli.config import SolveConfig
from docopt_cli.config.flight import AltitudeChoice
from tests.problems import CONFIGS

BASE = yaml.safe_load((CONFIGS / "air-taxi-whole.yaml").read_text())


def _config(**mission):
    data = copy.deepcopy(BASE)
    data["mission"].update(mission)
    return SolveConfig.model_validate(data)


def test_an_altitude_choice_of_one_altitude_is_refused():
    # "choose: the first altitude must be below the second": equal ends are no range
    with pytest.raises(ValidationError, match="the first altitude must be below the second"):
        AltitudeChoice(choose=(1000.0, 1000.0), step=100.0)
    with pytest.raises(ValidationError, match="the first altitude must be below the second"):
        _config(altitude={"choose": ["600 m", "600 m"], "step": "100 m"})
    # a range of one step is two candidates
    assert AltitudeChoice(choose=(1000.0, 1100.0), step=100.0).candidates == (1000.0, 1100.0)


def test_the_isa_range_of_candidate_altitudes_is_inclusive_at_both_ends():
    # docs/configs.md: "altitude ... geometric; -500 m to 20 km": both ends are altitudes,
    # a centimetre beyond either is not
    assert _config(altitude=["-500 m", "300 m"]).mission.altitude_candidates == (-500.0, 300.0)
    assert _config(altitude=["300 m", "20 km"]).mission.altitude_candidates == (300.0, 20e3)
    for beyond in ("-500.01 m", "20000.01 m"):
        with pytest.raises(ValidationError, match="outside the ISA's -500 to 20000 m"):
            _config(altitude=[beyond, "300 m"])
