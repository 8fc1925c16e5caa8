"""Tests written for the second audit of round three (docs/mutation-audit.md, "Round three,
second audit"): each against a reference of its own, for a mutant of
bench/mutation_audit_round3b.py the suite missed."""

from __future__ import annotations

import math
from types import SimpleNamespace

import pytest

import docopt_cli.sweep.run as run

# --- mutant 38: a sweep under LOCAL_VALIDATION cases is validated in the parent --------------

@pytest.mark.parametrize("slots", [1, 2, 8])
@pytest.mark.parametrize("cases", [1, 6, 499, 1200, 5000])
def test_a_small_sweep_is_validated_in_the_parent_whatever_the_workers(monkeypatch, slots,
                                                                        cases):
    checked = []
    monkeypatch.setattr(run, "validate_cases",
                        lambda ctx, batch: checked.append(len(batch)) or
                        [(c, ["bad"] if c % 7 == 0 else []) for c in batch])

    def no_workers(*args, **kw):
        raise AssertionError("validated in the workers")

    monkeypatch.setattr(run, "run_tasks", no_workers)
    events = []
    pool = SimpleNamespace(slots=slots)
    problems = run._validate(pool, None, list(range(cases)), lambda d, t: events.append((d, t)))
    assert problems == {c: ["bad"] for c in range(0, cases, 7)}
    # the docs' batches of a tenth of LOCAL_VALIDATION (500 cases), by hand
    assert checked == [500] * (cases // 500) + ([cases % 500] if cases % 500 else [])
    assert events == [(0, cases)] + [(min(500 * (k + 1), cases), cases)
                                     for k in range(math.ceil(cases / 500))]
