"""The batched solver against the scalar solve_cruise on random efanx-like cases."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from docopt_cli.config import SolveConfig, load_config
from docopt_cli.cruise import Status, solve_cruise
from docopt_cli.cruise.batch import batchable, solve_batch

from .common import CONFIGS

FIELDS = ("distance", "time", "airspeed", "weight", "charge", "costate", "doc_time",
          "doc_electricity", "doc_fuel")
SCALARS = ("initial_costate", "costate_residual", "quintic_residual", "hamiltonian_max",
           "battery_shadow_price", "infeasible_at")


def random_problems(n, seed):
    """E-Fan X missions with random hybridization (0 and 1 included), drag, weight, prices and
    range: about half run the battery flat (infeasible) at the minimum-DOC airspeed."""
    base = load_config(CONFIGS / "efanx.yaml", SolveConfig).problem()
    rng = np.random.default_rng(seed)
    out = []
    for _ in range(n):
        beta = float(rng.choice([0.0, 1.0, rng.uniform(0, 1), rng.uniform(0, 0.3)]))
        ac = dataclasses.replace(base.aircraft, hybridization=beta,
                                 cd0=base.aircraft.cd0 * rng.uniform(0.8, 1.2),
                                 cd2=base.aircraft.cd2 * rng.uniform(0.8, 1.2))
        m = dataclasses.replace(base.mission, distance=float(rng.uniform(20e3, 900e3)),
                                initial_weight=base.mission.initial_weight * rng.uniform(.9, 1.),
                                air_density=base.mission.air_density * rng.uniform(.8, 1.2))
        c = dataclasses.replace(base.costs, time=base.costs.time * rng.uniform(0.2, 3),
                                electricity=base.costs.electricity * rng.uniform(0.5, 2))
        out.append(dataclasses.replace(base, aircraft=ac, mission=m, costs=c))
    return out


def assert_same(a, b, rtol=1e-9):
    assert a.status == b.status
    assert a.message == b.message
    assert a.has_profile == b.has_profile
    assert a.iterations == b.iterations and a.steps == b.steps
    for name in FIELDS:
        x, y = getattr(a, name), getattr(b, name)
        np.testing.assert_allclose(x, y, rtol=rtol, atol=0, err_msg=name)
    for name in SCALARS:
        x, y = getattr(a, name), getattr(b, name)
        if y is None or (isinstance(y, float) and np.isnan(y)):
            assert x is None or np.isnan(x), name
        else:
            assert x == pytest.approx(y, rel=rtol, abs=1e-300), name


def test_batch_equals_scalar_on_random_cases():
    problems = random_problems(160, seed=7)
    stats = {}
    batched = solve_batch(problems, stats=stats)
    statuses = set()
    for p, sol in zip(problems, batched):
        ref = solve_cruise(p)
        assert_same(sol, ref)
        statuses.add(ref.status)
    # Both feasible and infeasible cases were exercised, most of them through the batch.
    assert Status.OPTIMAL in statuses and Status.BATTERY_DEPLETED in statuses
    assert stats["batched"] > 0.7 * len(problems)


def test_a_case_does_not_depend_on_its_batch():
    problems = random_problems(40, seed=11)
    together = solve_batch(problems)
    for i in (0, 13, 39):
        alone = solve_batch([problems[i]])[0]
        reordered = solve_batch(problems[::-1])[len(problems) - 1 - i]
        for name in FIELDS:
            assert np.array_equal(getattr(alone, name), getattr(together[i], name))
            assert np.array_equal(getattr(reordered, name), getattr(together[i], name))


def test_limits_and_reserves_go_to_the_scalar_solver():
    limited = load_config(CONFIGS / "efanx-limits.yaml", SolveConfig).problem()
    assert not batchable(limited)
    stats = {}
    sol = solve_batch([limited], stats=stats)[0]
    assert stats == {"scalar": 1, "batched": 0}
    assert_same(sol, solve_cruise(limited), rtol=0)


def test_fixed_steps_and_other_options():
    problems = random_problems(12, seed=3)
    for options in ({"steps": 40}, {"points": 17, "rtol": 1e-10}):
        for p, sol in zip(problems, solve_batch(problems, **options)):
            assert_same(sol, solve_cruise(p, **options))


def test_bad_arguments_are_value_errors():
    p = random_problems(1, seed=0)
    with pytest.raises(ValueError, match="steps"):
        solve_batch(p, steps=1)
    with pytest.raises(ValueError, match="points"):
        solve_batch(p, points=1)
