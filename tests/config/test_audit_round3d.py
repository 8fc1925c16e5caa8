"""The fourth audit of round three (docs/mutation-audit.md, "Round three, fourth audit"): the
whole flight's config bounds its first pass left uncovered, each from docs/configs.md's rules
(a list of 2 to 200 candidate altitudes, a choice of at most 200, `min_vertical_rate` and
`arrival` only with `profile: whole`, an arrival a flight time or a window)."""

from __future__ import annotations

import copy

import pytest
import yaml
from pydantic import ValidationError

from docopt_cli.config import SolveConfig
from tests.problems import CONFIGS

BASE = yaml.safe_load((CONFIGS / "air-taxi-whole.yaml").read_text())


def _config(**mission):
    data = copy.deepcopy(BASE)
    data["mission"].update(mission)
    return SolveConfig.model_validate(data)


def test_a_choice_gives_at_most_200_candidates():
    # mutant 24: 0 m to 199 m by 1 m is 200 candidates, to 200 m it is 201
    ok = _config(altitude={"choose": ["100 m", "299 m"], "step": "1 m"})
    assert len(ok.mission.altitude_candidates) == 200
    with pytest.raises(ValidationError, match="more than 200 candidate altitudes"):
        _config(altitude={"choose": ["100 m", "300 m"], "step": "1 m"})


def test_a_list_of_altitudes_has_2_to_200():
    # mutant 25: a list of one is refused (give the altitude itself), 2 and 200 are taken
    with pytest.raises(ValidationError, match="needs 2 to 200 of them"):
        _config(altitude=["300 m"])
    assert _config(altitude=["300 m", "600 m"]).mission.altitude_candidates == (300.0, 600.0)
    many = [f"{300 + k} m" for k in range(200)]
    assert len(_config(altitude=many).mission.altitude_candidates) == 200
    with pytest.raises(ValidationError, match="needs 2 to 200 of them"):
        _config(altitude=[*many, "600 m"])


@pytest.mark.parametrize("key, value", [("min_vertical_rate", "400 ft/min"),
                                        ("arrival", {"flight_time": "20 min"})])
def test_the_whole_flights_keys_need_profile_whole(key, value):
    # mutant 27 (min_vertical_rate accepted with profile: cruise): docs/configs.md's "whole:"
    data = copy.deepcopy(BASE)
    m = data["mission"]
    m["profile"] = "cruise"
    for whole_only in ("hover", "reserve"):
        m.pop(whole_only)
    m["altitude"] = "600 m"
    m[key] = value
    with pytest.raises(ValidationError, match=f"{key}: only with profile: whole"):
        SolveConfig.model_validate(data)


def test_an_arrival_is_a_flight_time_or_a_window():
    # mutant 28 (an empty arrival accepted)
    with pytest.raises(ValidationError, match="give flight_time, or a window of after"):
        _config(arrival={})
    assert _config(arrival={"after": "10 min"}).mission.arrival is not None
