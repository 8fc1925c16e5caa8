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


def test_an_arrival_flight_time_of_zero_is_refused():
    # docs/config-reference.md: flight_time is a flight time to meet, > 0 (take-off to landing
    # takes time); a window's "after" may be 0 (no earliest time)
    with pytest.raises(ValidationError, match="greater than 0"):
        _config(arrival={"flight_time": 0})
    assert _config(arrival={"flight_time": "1 s"}).mission.arrival.flight_time == 1.0
    assert _config(arrival={"after": 0, "before": "1 h"}).mission.arrival.after == 0.0


def test_the_contingency_is_at_most_half_the_trip():
    # ReserveConfig: contingency in [0, 0.5] of the trip's energy and fuel
    rule = {"rule": "easa-nco-helicopter"}
    assert _config(reserve={**rule, "contingency": 0.5}).mission.reserve.contingency == 0.5
    assert _config(reserve={**rule, "contingency": "50 %"}).mission.reserve.contingency == 0.5
    with pytest.raises(ValidationError, match=r"less than or equal to 0\.5"):
        _config(reserve={**rule, "contingency": 0.51})


def test_a_holding_reserve_holds_1500_ft_above_the_destination_by_default():
    # docs/whole-flight.md: "holding_altitude above the destination (1,500 ft by default,
    # EASA's height)"; 1,500 ft is 457.2 m (the international foot, 0.3048 m); NCO.OP.126's
    # helicopter reserve is 20 min at holding speed
    cfg = _config(reserve={"rule": "easa-nco-helicopter"})
    assert cfg.mission.reserve.holding_altitude == pytest.approx(1500 * 0.3048, abs=1e-12)
    r = cfg.core_reserve()
    assert (r.rule, r.minutes, r.speed) == ("easa-nco-helicopter", 20 * 60.0, "holding")
    assert r.holding_altitude == pytest.approx(1500 * 0.3048, abs=1e-12)
    assert (r.alternate, r.contingency, r.hybridization) == (0.0, 0.0, None)
    # and what a config sets goes through
    r = _config(reserve={"rule": "easa-nco-helicopter", "holding_altitude": "1000 ft",
                         "contingency": "5 %", "alternate": "12 km"}).core_reserve()
    assert r.holding_altitude == pytest.approx(304.8, abs=1e-9)
    assert (r.contingency, r.alternate) == (pytest.approx(0.05), 12e3)
