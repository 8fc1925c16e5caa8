"""The whole flight against the direct transcription of tests/reference_whole.py (written from
the specification alone, sharing no code with the package): the DOC to 0.1 % (the issue asks
0.5 %), on the reference's three example aircraft and on random ones."""

from __future__ import annotations

import numpy as np
import pytest

from tests import reference_whole as ref
from tests.flight.against_reference import solve_dict

#: The reference's DOC at its default segments lies up to 0.04 % above its own limit (its
#: docstring); the solver's layers and costates held over each phase cost less than that on
#: flights with a cruise, and up to 0.05 % where the climb and descent meet with no cruise.
RTOL = 1e-3


@pytest.mark.parametrize("name", sorted(ref.EXAMPLES))
def test_the_reference_examples(name):
    p = ref.EXAMPLES[name]()
    ours, theirs = solve_dict(p), ref.whole_flight(p)
    assert ours.success and theirs["success"]
    assert ours.doc_usd == pytest.approx(theirs["doc"], rel=RTOL)
    assert ours.flight_time == pytest.approx(theirs["time"], rel=5e-3)
    # the direct transcription is an upper bound of the true optimum (a feasible profile,
    # its limits at segment midpoints aside): the solver is no worse than it beyond the
    # transcription's own error
    assert ours.doc_usd <= theirs["doc"] * (1 + 5e-4)


def _random_aircraft(seed: int) -> dict:
    """A random aircraft and mission around the reference's examples: hybrid or electric, a
    climb long enough to matter, limits that bind somewhere."""
    rng = np.random.default_rng(seed)
    base = ref.e_fan_x() if seed % 2 else ref.e430()
    p = dict(base)
    p["cd0"] *= rng.uniform(0.8, 1.25)
    p["cd2"] *= rng.uniform(0.8, 1.25)
    p["max_power"] *= rng.uniform(0.9, 1.4)
    p["max_climb_rate"] *= rng.uniform(0.7, 1.2)
    p["time_cost"] *= rng.uniform(0.5, 2.0)
    p["distance"] *= rng.uniform(1.0, 1.6)
    p["cruise_altitude"] *= rng.uniform(0.7, 1.1)
    p["departure_elevation"] = float(rng.uniform(0.0, 300.0))
    p["destination_elevation"] = float(rng.uniform(0.0, 300.0))
    return p


@pytest.mark.parametrize("seed", [1, 2, 3, 4])
def test_random_aircraft(seed):
    p = _random_aircraft(seed)
    ours, theirs = solve_dict(p), ref.whole_flight(p)
    assert ours.success and theirs["success"], (ours.message, theirs["message"])
    assert ours.doc_usd == pytest.approx(theirs["doc"], rel=RTOL)
