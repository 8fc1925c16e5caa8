"""Gaps of the sweep's retries found by a mutation audit: a task that fails is submitted exactly
:data:`MAX_ATTEMPTS` (3) times, then its cases one by one, each as many times; a broken pool
is renewed once per break and the tasks it held are retried; results reach ``on_done`` once.

The reference is a count kept by the test's own executor (every submission recorded), against
the numbers the contract states (README, "Using sweep"; the module's docstring).
"""

from __future__ import annotations

from collections import Counter
from concurrent.futures import Future
from concurrent.futures.process import BrokenProcessPool

import pytest

from docopt_cli.sweep import execute
from docopt_cli.sweep.execute import run_tasks


class CountingExecutor:
    """Runs each submission at once in the caller, recording it; ``fails(task, n)`` (n the
    submission number of that task, from 1) says what the task raises, if anything."""

    def __init__(self, fails):
        self.fails = fails
        self.calls: Counter = Counter()
        self.order: list[tuple] = []

    def submit(self, fn, ctx, task):
        key = tuple(task)
        self.calls[key] += 1
        self.order.append(key)
        f: Future = Future()
        exc = self.fails(key, self.calls[key])
        if exc is not None:
            f.set_exception(exc)
        else:
            f.set_result(fn(ctx, task))
        return f


class CountingPool:
    slots = 2

    def __init__(self, executor):
        self.executor = executor
        self.renewed = 0

    def renew(self):
        self.renewed += 1


def _run(fails, tasks):
    pool = CountingPool(CountingExecutor(fails))
    done, failed = [], []
    run_tasks(pool, lambda ctx, task: [c * 10 for c in task], None, tasks,
              lambda task, result: done.append((tuple(task), result)),
              lambda task, exc: failed.append((tuple(task), str(exc))))
    return pool, done, failed


def test_the_contract_is_three_attempts():
    assert execute.MAX_ATTEMPTS == 3


def test_a_task_that_always_fails_is_tried_three_times_then_case_by_case():
    pool, done, failed = _run(lambda key, n: RuntimeError("lost") if 5 in key else None,
                              [[3, 4, 5], [6]])
    calls = pool.executor.calls
    assert calls[(3, 4, 5)] == 3  # the whole task, exactly three times
    assert calls[(3,)] == 1 and calls[(4,)] == 1  # then its cases, the good ones once
    assert calls[(5,)] == 3  # the bad case alone, three times
    assert calls[(6,)] == 1
    assert sorted(done) == [((3,), [30]), ((4,), [40]), ((6,), [60])]
    assert failed == [((5,), "lost")]
    assert pool.renewed == 0  # an ordinary exception is not a broken pool
    # The case-by-case runs come only after the third failure of the whole task.
    third = [k for k, key in enumerate(pool.executor.order) if key == (3, 4, 5)][-1]
    assert all(k > third for k, key in enumerate(pool.executor.order)
               if key in ((3,), (4,), (5,)))


@pytest.mark.parametrize("fail_times", [1, 2])
def test_a_task_that_fails_fewer_times_succeeds_whole(fail_times):
    pool, done, failed = _run(lambda key, n: RuntimeError("lost") if n <= fail_times else None,
                              [[0, 1], [2]])
    assert pool.executor.calls == Counter({(0, 1): fail_times + 1, (2,): fail_times + 1})
    assert sorted(done) == [((0, 1), [0, 10]), ((2,), [20])]
    assert failed == []


def test_a_task_failing_exactly_three_times_is_split():
    pool, done, failed = _run(lambda key, n: RuntimeError("lost") if len(key) > 1 and n <= 3
                              else None, [[0, 1, 2]])
    assert pool.executor.calls == Counter({(0, 1, 2): 3, (0,): 1, (1,): 1, (2,): 1})
    assert sorted(done) == [((0,), [0]), ((1,), [10]), ((2,), [20])]
    assert not failed


def test_a_single_case_task_fails_after_three_attempts():
    pool, done, failed = _run(lambda key, n: RuntimeError(f"attempt {n}"), [[7]])
    assert pool.executor.calls == Counter({(7,): 3})
    assert failed == [((7,), "attempt 3")] and not done


def test_a_broken_pool_is_renewed_and_its_tasks_retried():
    # The first submission of task (0,) breaks the pool: it is renewed once and retried.
    pool, done, failed = _run(lambda key, n: BrokenProcessPool("died") if key == (0,) and n == 1
                              else None, [[0], [1]])
    assert pool.renewed == 1
    assert pool.executor.calls[(0,)] == 2
    assert sorted(done) == [((0,), [0]), ((1,), [10])]
    assert not failed


def test_a_pool_that_always_breaks_on_a_case_fails_it_alone():
    pool, done, failed = _run(lambda key, n: BrokenProcessPool("died") if 2 in key else None,
                              [[1, 2], [3]])
    calls = pool.executor.calls
    assert calls[(1, 2)] == 3 and calls[(2,)] == 3 and calls[(1,)] == 1 and calls[(3,)] == 1
    assert pool.renewed == 6  # once for each break
    assert [t for t, _ in failed] == [(2,)]
    assert sorted(t for t, _ in done) == [(1,), (3,)]
