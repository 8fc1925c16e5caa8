"""Round three mutation audit (docs/mutation-audit.md): the whole flight's config keys where
the first pass left planted bugs alive. Each expectation is written from the docs and by hand
(clock readings, candidate lists by a plain loop), not from the package's formulas."""

from __future__ import annotations

import copy

import pytest
import yaml
from pydantic import ValidationError

from docopt_cli.config import SolveConfig
from docopt_cli.config.flight import AltitudeChoice, ArrivalConfig
from docopt_cli.config.quantities import to_duration
from tests.problems import CONFIGS

BASE = yaml.safe_load((CONFIGS / "air-taxi-whole.yaml").read_text())


def _config(**mission):
    data = copy.deepcopy(BASE)
    data["mission"].update(mission)
    return SolveConfig.model_validate(data)


@pytest.mark.parametrize("text, seconds", [
    ("1:10", 1 * 3600 + 10 * 60),          # hours and minutes
    ("0:45", 45 * 60),
    ("2:05:30", 2 * 3600 + 5 * 60 + 30),    # and seconds
    ("12:00", 12 * 3600),
])
def test_a_clock_reading_is_hours_and_minutes(text, seconds):
    # mutant 31 (an hour of 360 s)
    assert to_duration(text) == seconds


@pytest.mark.parametrize("low, high, step", [(0.0, 1000.0, 300.0), (300.0, 1500.0, 250.0),
                                             (100.0, 200.0, 30.0), (0.0, 1000.0, 500.0)])
def test_altitude_candidates_are_every_step_then_the_top(low, high, step):
    # mutant 33 (one candidate short where the step does not divide the range)
    expected, h = [], low
    while h <= high + 1e-9:
        expected.append(h)
        h += step
    if expected[-1] < high - 1e-9:
        expected.append(high)
    got = AltitudeChoice(choose=(low, high), step=step).candidates
    assert len(got) == len(expected)
    assert got == pytest.approx(tuple(expected), abs=1e-9)


def test_an_arrival_window_must_have_room():
    # mutant 34 (a window of no width accepted): "after must be earlier than before"
    with pytest.raises(ValidationError, match="after must be earlier than before"):
        ArrivalConfig(after="1 h", before="1 h")
    assert ArrivalConfig(after="59 min", before="1 h").before == 3600.0


@pytest.mark.parametrize("ends", [(0.0, 1000.0), (1000.0, 0.0)])
def test_a_cruise_below_either_end_is_refused(ends):
    # mutant 35 (the floor was the lower of the two ends): the docs say the cruise altitude
    # may not be below the departure or the destination (with the hover height)
    dep, dest = ends
    with pytest.raises(ValidationError, match="below the departure or destination"):
        _config(departure_elevation=dep, destination_elevation=dest, altitude="800 m")
    with pytest.raises(ValidationError, match="every candidate is below"):
        _config(departure_elevation=dep, destination_elevation=dest,
                altitude=["500 m", "900 m"])
    ok = _config(departure_elevation=dep, destination_elevation=dest, altitude="1100 m")
    assert ok.mission.altitude == 1100.0


def test_the_hover_times_reach_the_flight_plan_in_their_places():
    # mutant 37 (take-off and landing times swapped on the way to the core)
    cfg = _config(hover={"takeoff": "20 s", "landing": "1 min", "height": "12 m"})
    hover = cfg.flight_plan().hover
    assert (hover.takeoff, hover.landing, hover.height) == (20.0, 60.0, 12.0)


def test_a_netcdf_count_is_bounded_by_the_bytes_its_items_take():
    # mutant 45 (the bound counted items, not bytes): a CDF-1 header, built by hand from the
    # classic format's specification, whose dimension list declares 10 dimensions (each at
    # least 8 bytes: a name length and a dimension length) where only 20 bytes follow
    import struct
    from pathlib import Path

    from docopt_cli.config.netcdf import HeaderError, read_header

    tail = b"\x00" * 20
    data = b"CDF\x01" + struct.pack(">I", 0) + struct.pack(">ii", 0x0A, 10) + tail
    with pytest.raises(HeaderError, match="declares 10 items where the file cannot hold them"):
        read_header(Path("damaged.nc"), data)
    # the same list with room for its 10 dimensions (name "x", length 3, padded) reads
    one = struct.pack(">i", 1) + b"x\x00\x00\x00" + struct.pack(">i", 3)
    names = b"".join(struct.pack(">i", 1) + bytes([97 + k]) + b"\x00\x00\x00" +
                     struct.pack(">i", 3) for k in range(10))
    absent = struct.pack(">ii", 0, 0)
    good = b"CDF\x01" + struct.pack(">I", 0) + struct.pack(">ii", 0x0A, 10) + names + \
        absent + absent
    assert len(one) == 12
    header = read_header(Path("good.nc"), good)
    assert header.dims == {chr(97 + k): 3 for k in range(10)}


@pytest.mark.parametrize("limit", [2 ** 20, 3 * 2 ** 20, 1000])
def test_a_file_one_byte_over_the_limit_is_refused_whatever_the_limit(tmp_path, limit):
    # mutant 46 (reading stopped at the limit): where the limit is a whole number of the
    # reader's 1 MiB chunks, a larger file was cut to the limit and read as if whole
    from docopt_cli.config.files import FileProblem, read_limited

    exact, over = tmp_path / "exact.bin", tmp_path / "over.bin"
    exact.write_bytes(b"a" * limit)
    over.write_bytes(b"a" * (limit + 1))
    assert read_limited(exact, limit, "tests") == b"a" * limit
    with pytest.raises(FileProblem, match=f"limited to {limit} bytes"):
        read_limited(over, limit, "tests")


def test_a_duplicate_key_names_the_line_of_its_first_use(tmp_path):
    # mutant 47 (the first use's line off by one): lines counted from 1, as editors do
    from docopt_cli.config.errors import ConfigError
    from docopt_cli.config.files import read_yaml

    path = tmp_path / "dup.yaml"
    path.write_text("# a comment\nmission:\n  distance: 40 km\n  altitude: 600 m\n"
                    "  distance: 50 km\n")
    with pytest.raises(ConfigError) as err:
        read_yaml(path)
    text = str(err.value)
    assert "duplicate key 'distance' (first at line 3)" in text
    assert "at line 5" in text
